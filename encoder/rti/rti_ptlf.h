/*
 * rti_ptlf.h - an rti_image (a .rti file or a relight folder, in memory)
 * into a profile 4 IMAGE_MODEL container (spec 1.2 §16) and back.
 *
 * Into the container: the planes keep their codes; each basis is mapped
 * onto §16.5's table (PTM's terms reordered into HP's order, relight's
 * orthonormal SH folded into the table's functions by plane order and
 * QLIN), the scales and biases become QLIN's linear form, and the source's
 * own header is kept in the ancillary srcf chunk, so a .rti comes back
 * byte for byte. Out of the container: a .rti (HSH RGB only, as RTIViewer
 * reads) or a relight folder (any basis openlime shows).
 */
#ifndef PTLF_RTI_PTLF_H
#define PTLF_RTI_PTLF_H

#include <stddef.h>
#include <stdint.h>

#include "ptlf.h"
#include "rti_image.h"
#include "writer.h"

/* The elevation below which the HSH viewers hold the light, in radians:
 * RTIViewer theta <= pi/2 - 0.04 (.rti files), openlime pi/2 - 0.15
 * (relight folders). */
#define RTI_HSH_MIN_ELEVATION_RTIVIEWER 0.04
#define RTI_HSH_MIN_ELEVATION_OPENLIME 0.15

/* Write im to path as a profile 4 file. min_elevation < 0 picks the
 * viewer's of the source (above); source_name goes to META "source".
 * 0, or -1 with a message naming the field in err. */
int rti_image_write_ptlf(const rti_image *im, const char *path,
                         const ptlfw_options *opt, double min_elevation,
                         const char *source_name, char *err, size_t cap);

/* The image of an open profile 4 file (d opened on data, size bytes in
 * memory), with scale/bias in the convention q (RTI_QUANT_RTI for a .rti
 * writer, RTI_QUANT_RELIGHT for a relight folder). 0, or -1 with a
 * message; free with rti_image_free. */
int rti_image_from_ptlf(ptlf_decoder *d, rti_quant q, rti_image *out,
                        char *err, size_t cap);

/* The .rti bytes of an open profile 4 file: its srcf header (when it came
 * from a .rti) followed by the codes, so an imported .rti comes back
 * byte-identical; otherwise rti_file_serialise's header. *data is
 * malloc'ed. 0, or -1 with a message. */
int rti_file_bytes_from_ptlf(ptlf_decoder *d, uint8_t **data, size_t *size,
                             char *err, size_t cap);

#endif
