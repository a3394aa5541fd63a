/*
 * model_quant.h - a camera's QUAN record of one coefficient plane (spec
 * 1.1 §15.2): scale s >= 1 and bias b with rule Q1, s (255 + |b|) <=
 * 2^27, and the LUMQ codes c = clamp(floor(a 2^24 / s + b + 1/2), 0, 255)
 * (quantize.h's coding, whose C5 is Q1).
 *
 * Profile 1 takes the plane's whole range (quant_choose). A QUAD9 plane
 * has long tails: pixels lit from a few directions only, at silhouettes,
 * fit large higher-order terms, and holding their extremes costs every
 * other pixel precision. So the range is chosen among trimmed ones (the
 * plane's values between its q and 1 - q quantiles, for a few q from 0
 * up), keeping the one whose codes have the smallest summed squared
 * error over the plane, saturation included: the error minimised is the
 * coefficient's, which the relight scales by a basis function of at
 * most 1 in magnitude. (Under that squared error a saturated value costs
 * far more than a coarser step spread over the plane, so the whole range
 * wins unless it cannot be held under Q1 anyway.)
 */
#ifndef PTLF_MODEL_QUANT_H
#define PTLF_MODEL_QUANT_H

#include <stddef.h>

#include "quantize.h"

/* Parameters for the n values v (sorted in place). Returns 1 when the
 * plane's whole range cannot be held under Q1 (as quant_choose: |a| > 8
 * or so), 0 otherwise (trimmed tails saturate by choice). Always Q1. */
int model_quant_choose(float *v, size_t n, quant_param *q);

/* Summed squared error of coding v[0..n-1] with q. */
double model_quant_error(const float *v, size_t n, quant_param q);

#endif
