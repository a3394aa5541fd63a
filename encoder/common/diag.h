/*
 * diag.h - the two helpers every encoder file needs: an error message into
 * a caller buffer, and a monotonic clock for stage timings.
 */
#ifndef PTLF_DIAG_H
#define PTLF_DIAG_H

#include <stddef.h>

/* printf into err (cap bytes); nothing when err is NULL or cap is 0. */
#if defined(__GNUC__)
__attribute__((format(printf, 3, 4)))
#endif
void msg(char *err, size_t cap, const char *fmt, ...);

/* Seconds of CLOCK_MONOTONIC. */
double now(void);

#endif
