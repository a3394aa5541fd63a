/*
 * cli_args.c - see cli_args.h.
 */
#include "cli_args.h"

#include <math.h>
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
