/*
 * cli_args.c - see cli_args.h.
 */
#include "cli_args.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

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

int cli_parse_rgb(const char *cmd, const char *opt, const char *s,
                  unsigned char rgb[3])
{
    unsigned r, g, b;
    char tail;
    if (sscanf(s, "%u,%u,%u%c", &r, &g, &b, &tail) != 3 || r > 255 ||
        g > 255 || b > 255) {
        fprintf(stderr, "ptlf %s: %s takes R,G,B (0..255)\n", cmd, opt);
        return -1;
    }
    rgb[0] = (unsigned char)r;
    rgb[1] = (unsigned char)g;
    rgb[2] = (unsigned char)b;
    return 0;
}

const cli_opt *cli_find(const cli_opt *table, const char *a)
{
    for (; table->name; table++)
        if (!strcmp(a, table->name) || (table->alias && !strcmp(a, table->alias)))
            return table;
    return NULL;
}

const cli_opt *cli_find_value(const cli_opt *table, int argc, char **argv,
                              int i)
{
    const cli_opt *o = cli_find(table, argv[i]);
    return o && o->takes_value && i + 1 >= argc ? NULL : o;
}

int cli_need_value(const char *cmd, const char *opt, const char *val)
{
    if (val)
        return 0;
    fprintf(stderr, "ptlf %s: %s needs a value\n", cmd, opt);
    return -1;
}
