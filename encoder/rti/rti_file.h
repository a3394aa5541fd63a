/*
 * rti_file.h - CHI "universal" .rti files as RTIBuilder/hshfitter write
 * them and RTIViewer reads them: hemispherical harmonics, 3 colour bands,
 * 4, 9 or 16 terms, 1 byte per term.
 *
 *   #HSH1.2            comment lines ('#'), any number, kept verbatim
 *   3                  RTI type: 1 PTM, 2 SH, 3 HSH, 4 adaptive basis
 *   W H 3              width, height, colour bands
 *   T 2 1              terms, basis type (2: RGB bands separate), bytes/term
 *   float32 LE scale[T], float32 LE bias[T]
 *   W*H*3*T bytes      rows top first; per pixel R's T terms, then G, B
 *
 * A term is c/255 * scale + bias (RTI_QUANT_RTI). Types other than 3, band
 * counts other than 3, terms other than 4/9/16, element sizes other than 1
 * and basis types other than 2 are refused: no reader defines them.
 * Parsing then serialising gives back the same bytes (header text and line
 * endings included).
 */
#ifndef PTLF_RTI_FILE_H
#define PTLF_RTI_FILE_H

#include <stddef.h>
#include <stdint.h>

#include "rti_image.h"

/* Parse a whole .rti held in memory into *out (zeroed first; freed on
 * failure). 0, or -1 with a message. */
int rti_file_parse(const uint8_t *data, size_t size, rti_image *out,
                   char *err, size_t cap);
/* Read and parse a file; messages start with the path. */
int rti_file_read(const char *path, rti_image *out, char *err, size_t cap);
/* Serialise an HSH RGB image into a malloc'd buffer: the source header if
 * it came from a .rti of the same size and terms, else "#HSH1.2\n3\n..."
 * (relight's saveUniversal form). Scales and biases must be shared by the
 * three channels of each term; relight-convention ones are converted as
 * relight does (bias_rti = -bias * scale). */
int rti_file_serialise(const rti_image *im, uint8_t **data, size_t *size,
                       char *err, size_t cap);
/* Serialise and write atomically (nothing is written on error). */
int rti_file_write(const char *path, const rti_image *im, char *err,
                   size_t cap);

#endif
