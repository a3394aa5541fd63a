/*
 * quantize.h - 8-bit coding of PTM coefficient planes (spec §6.1).
 *
 * A plane (one coefficient k of one hemisphere, over the pixels of one
 * camera) gets an integer scale s = scale_q24 >= 1 and bias b (i16); a
 * coefficient a is stored as the code c = clamp(floor(a*2^24/s + b + 1/2),
 * 0, 255) and read back as a' = s*(c - b)/2^24. quant_choose picks the
 * smallest s (hence the smallest error, |a - a'| <= s/2^25) for which some
 * bias makes the plane's whole range [lo, hi] land on codes 0..255 and
 * rule C5 holds: s*(255 + |b|) <= 2^27.
 *
 * C5 caps more than |a| <= 8: a plane spanning both signs needs
 * hi + 2|lo| <= 8 (about; the code span 255*s plus the bias's reach), an
 * all-negative one 2|lo| - |hi| <= 8. So the range is first clamped to
 * |a| <= 8 and, if no (s, b) exists even then, shrunk towards zero until
 * one does; both cases are reported as clamping.
 */
#ifndef PTLF_QUANTIZE_H
#define PTLF_QUANTIZE_H

#include <stdint.h>

#define QUANT_LIMIT 8.0 /* |a| <= 8 (rule C5) */
#define QUANT_C5 (1u << 27)

typedef struct quant_param {
    uint32_t scale_q24;
    int16_t bias;
} quant_param;

/* Running range of a plane. */
typedef struct quant_range {
    double lo, hi;
    uint64_t count;
} quant_range;

void quant_range_init(quant_range *r);
void quant_range_add(quant_range *r, double a);
void quant_range_merge(quant_range *r, const quant_range *other);

/* Parameters for values in [lo, hi] (lo > hi or NaN: treated as the empty
 * plane, coded as zeros). Returns 0 when the whole range is representable,
 * 1 when it had to be clamped (values outside [*clo, *chi] will saturate;
 * clo/chi may be NULL). Always gives parameters that satisfy C5. */
int quant_choose(double lo, double hi, quant_param *q, double *clo,
                 double *chi);

/* Code of a (saturating at 0 and 255; NaN gives the code of 0). */
uint8_t quant_encode(double a, quant_param q);
/* Value of a code. */
double quant_decode(uint8_t c, quant_param q);
/* Rule C5 for q. */
int quant_c5_ok(quant_param q);

#endif
