/*
 * relight_dir.h - relight's web folders (cnr-isti-vclab/relight's
 * RtiBuilder::save, read by openlime's ShaderRTI): info.json, plane_k.jpg
 * (k < ceil(nplanes/3), plane 3k + c in colour channel c, rows top first)
 * and, for mrgb/mycc, materials.bin, the uint8 PCA basis of (nplanes + 1)
 * x ndim x 3 bytes (row 0 the mean, byte/255; row p + 1 plane p's,
 * (byte - 127) / range[p]).
 *
 * info.json: width, height, format ("jpg"), type (ptm, hsh, sh, rbf,
 * bilinear), colorspace (rgb, lrgb, ycc, mrgb, mycc), nplanes (mycc:
 * yccplanes[3]), lights (flat x y z list), sigma (rbf), resolution
 * (bilinear), quality, materials[0] {scale[], bias[], range[]}; a value
 * is (c/255 - bias) * scale (RTI_QUANT_RELIGHT).
 */
#ifndef PTLF_RELIGHT_DIR_H
#define PTLF_RELIGHT_DIR_H

#include <stddef.h>
#include <stdint.h>

#include "rti_image.h"

#define RELIGHT_MAX_JSON (16u << 20)

/* Parse info.json text (n bytes, not necessarily NUL-terminated) into *out
 * (zeroed first): every field checked, scale/bias/lights/range allocated,
 * an inline "basis" decoded; planes are not read. On failure *out is
 * freed. 0, or -1 with a message naming the field. */
int relight_info_parse(const char *json, size_t n, rti_image *out, char *err,
                       size_t cap);

/* Decode basis_u8 into basis_f with range[] (allocates basis_f). */
int relight_basis_decode(rti_image *im, char *err, size_t cap);

/* Read a whole folder: info.json, materials.bin, every plane_k.jpg. A
 * folder holding more plane files than nplanes implies, a JPEG of another
 * size, a missing or corrupt file is refused naming the file. */
int relight_dir_read(const char *dir, rti_image *out, char *err, size_t cap);

/* The info.json the writer would write for im (a malloc'd NUL-terminated
 * string; planes not needed), or NULL with a message. */
char *relight_info_serialise(const rti_image *im, int quality, char *err,
                             size_t cap);

/* Write a folder openlime reads: info.json, plane_k.jpg at quality (1..100;
 * 0: the source's quality, else 95), materials.bin when the image has a
 * basis table (or carried one from its source); a basis table is also
 * written inline as info.json "basis" (what openlime's ShaderRTI.init and
 * relight's Rti::loadJSON read). .rti-convention scales and
 * biases are converted (bias = -bias_rti / scale_rti, relight's own
 * LRti::loadHSH rule). Built in a temporary folder beside dir and renamed
 * into place: dir must not exist or be empty. Nothing is left on error. */
int relight_dir_write(const char *dir, const rti_image *im, int quality,
                      char *err, size_t cap);

#endif
