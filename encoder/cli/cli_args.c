/*
 * cli_args.c - see cli_args.h.
 */
#include "cli_args.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

int parse_vec3(const char *s, double v[3])
{
    char *end;
    int i;
    for (i = 0; i < 3; i++) {
        v[i] = strtod(s, &end);
        if (end == s || !isfinite(v[i]))
            return -1;
        s = end;
        if (i < 2) {
            if (*s != ',')
                return -1;
            s++;
        }
    }
    return *s ? -1 : 0;
}

int cli_parse_num(const char *cmd, const char *opt, const char *s, double lo,
                  double hi, double *out)
{
    char *end;
    double v;
    errno = 0;
    v = strtod(s, &end);
    if (errno || end == s || *end || !(v >= lo && v <= hi)) {
        fprintf(stderr, "ptlf %s: %s '%s': expected a number %g..%g\n", cmd,
                opt, s, lo, hi);
        return -1;
    }
    *out = v;
    return 0;
}
