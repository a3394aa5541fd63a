/*
 * lp_file.c - see lp_file.h.
 */
#define _POSIX_C_SOURCE 200809L
#include "lp_file.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* Next line of text into buf (without the newline); -1 at the end. */
static int next_line(const char *t, size_t n, size_t *pos, char *buf,
                     size_t cap, int *too_long)
{
    size_t k = 0;
    *too_long = 0;
    if (*pos >= n)
        return -1;
    while (*pos < n && t[*pos] != '\n') {
        if (k + 1 < cap)
            buf[k++] = t[*pos];
        else
            *too_long = 1;
        (*pos)++;
    }
    if (*pos < n)
        (*pos)++;
    while (k > 0 && (buf[k - 1] == '\r' || buf[k - 1] == ' ' ||
                     buf[k - 1] == '\t'))
        k--;
    buf[k] = 0;
    return 0;
}

int lp_parse(const char *text, size_t len, const char *dir, lp_file *lp,
             char *err, size_t cap)
{
    char line[4096];
    size_t pos = 0;
    long count;
    char *end;
    uint32_t i, lineno = 1;
    int too_long;
    memset(lp, 0, sizeof *lp);
    if (memchr(text, 0, len)) {
        snprintf(err, cap, "line 1: not a text file");
        return -1;
    }
    do {
        if (next_line(text, len, &pos, line, sizeof line, &too_long) != 0) {
            snprintf(err, cap, "empty .lp file");
            return -1;
        }
    } while (line[0] == 0 && ++lineno);
    errno = 0;
    count = strtol(line, &end, 10);
    while (*end == ' ' || *end == '\t')
        end++;
    if (*end || errno || count < 1 || count > LP_MAX_LIGHTS) {
        snprintf(err, cap, "line %u: expected the number of images (1..%d), "
                           "got '%.40s'",
                 lineno, LP_MAX_LIGHTS, line);
        return -1;
    }
    lp->paths = calloc((size_t)count, sizeof *lp->paths);
    lp->dir = calloc((size_t)count, sizeof *lp->dir);
    if (!lp->paths || !lp->dir) {
        lp_free(lp);
        snprintf(err, cap, "out of memory");
        return -1;
    }
    for (i = 0; i < (uint32_t)count; i++) {
        char *name, *p, *q;
        double v[3], n;
        int k;
        lineno++;
        if (next_line(text, len, &pos, line, sizeof line, &too_long) != 0) {
            snprintf(err, cap, "line %u: file ends after %u of %ld images",
                     lineno, i, count);
            lp_free(lp);
            return -1;
        }
        if (too_long) {
            snprintf(err, cap, "line %u: too long", lineno);
            lp_free(lp);
            return -1;
        }
        if (line[0] == 0) { /* blank lines are not entries */
            i--;
            continue;
        }
        /* The path is everything before the last three numbers, so that
         * names with spaces work. */
        p = line + strlen(line);
        for (k = 2; k >= 0; k--) {
            while (p > line && p[-1] != ' ' && p[-1] != '\t')
                p--;
            errno = 0;
            v[k] = strtod(p, &q);
            if (q == p || (*q && *q != ' ' && *q != '\t') || errno ||
                !isfinite(v[k]) || p == line) {
                snprintf(err, cap, "line %u: expected 'image lx ly lz', got "
                                   "'%.60s'",
                         lineno, line);
                lp_free(lp);
                return -1;
            }
            while (p > line && (p[-1] == ' ' || p[-1] == '\t'))
                p--;
            if (k > 0)
                *p = 0;
        }
        *p = 0;
        name = line;
        /* Scale by the largest component first: the squares of huge
         * components would overflow to infinity. */
        n = fmax(fabs(v[0]), fmax(fabs(v[1]), fabs(v[2])));
        if (!(n > 1e-6)) {
            snprintf(err, cap, "line %u: light direction is zero", lineno);
            lp_free(lp);
            return -1;
        }
        for (k = 0; k < 3; k++)
            v[k] /= n;
        n = sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
        for (k = 0; k < 3; k++)
            lp->dir[i][k] = v[k] / n;
        {
            size_t l = (dir ? strlen(dir) : 0) + strlen(name) + 2;
            lp->paths[i] = malloc(l);
            if (!lp->paths[i]) {
                lp_free(lp);
                snprintf(err, cap, "out of memory");
                return -1;
            }
            if (name[0] == '/' || !dir || !dir[0])
                snprintf(lp->paths[i], l, "%s", name);
            else
                snprintf(lp->paths[i], l, "%s/%s", dir, name);
        }
        lp->count = i + 1;
    }
    lp->count = (uint32_t)count;
    return 0;
}

int lp_read(const char *path, lp_file *lp, char *err, size_t cap)
{
    FILE *f = fopen(path, "rb");
    char *text, *dir, *slash, sub[512];
    long n;
    int rc;
    memset(lp, 0, sizeof *lp);
    if (!f) {
        snprintf(err, cap, "%s: cannot open: %s", path, strerror(errno));
        return -1;
    }
    if (fseek(f, 0, SEEK_END) || (n = ftell(f)) < 0 || n > (1 << 24) ||
        fseek(f, 0, SEEK_SET)) {
        snprintf(err, cap, "%s: not a readable .lp file", path);
        fclose(f);
        return -1;
    }
    text = malloc((size_t)n + 1);
    if (!text || fread(text, 1, (size_t)n, f) != (size_t)n) {
        snprintf(err, cap, "%s: cannot read", path);
        free(text);
        fclose(f);
        return -1;
    }
    fclose(f);
    dir = strdup(path);
    slash = dir ? strrchr(dir, '/') : NULL;
    if (slash)
        *slash = 0;
    rc = lp_parse(text, (size_t)n, slash ? dir : ".", lp, sub, sizeof sub);
    if (rc)
        snprintf(err, cap, "%s: %s", path, sub);
    free(dir);
    free(text);
    return rc;
}

void lp_free(lp_file *lp)
{
    uint32_t i;
    if (lp->paths)
        for (i = 0; i < lp->count; i++)
            free(lp->paths[i]);
    free(lp->paths);
    free(lp->dir);
    memset(lp, 0, sizeof *lp);
}
