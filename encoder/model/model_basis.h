/*
 * model_basis.h - the per-pixel model of spec 1.1 §15 in real numbers:
 * the QUAD9 basis (§15.5's monomials: the 9 real spherical-harmonic
 * polynomials of bands 0-2, unnormalised) and the octahedral coding of
 * the horizon normal (§15.5, informative mapping for writers).
 */
#ifndef PTLF_MODEL_BASIS_H
#define PTLF_MODEL_BASIS_H

#include <stdint.h>

#define MODEL_K 9 /* QUAD9: coef_count */

/* The nine functions at the unit camera-frame light l, in LUMQ order:
 * 1, x, y, z, xy, yz, zx, x^2 - y^2, (3 z^2 - 1) / 2. A pixel's luminance
 * (1.0 = its chromaticity bytes, spec §9.4) is sum_j a_j b_j. */
void model_quad9(const double l[3], double b[MODEL_K]);

/* The (cu, cv) codes of the unit normal n (camera frame; any length > 0
 * works: the mapping divides by the L1 norm). */
void model_oct_encode(const double n[3], uint8_t uv[2]);

#endif
