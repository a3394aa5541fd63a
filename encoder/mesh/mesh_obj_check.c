/*
 * mesh_obj_check.c - see mesh_obj_check.h. Only counts and index ranges
 * are checked; parsing the geometry stays draco's job.
 */
#include "mesh_obj_check.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

static int is_obj(const char *path)
{
    size_t n = strlen(path);
    return n >= 4 && !strcasecmp(path + n - 4, ".obj");
}

/* One "a/b/c" group: indices into v, vt, vn. *form gets which of the
 * three are present (bits 0..2). */
static int check_ref(const char *tok, const long count[3], long line,
                     int *form, char *err, size_t cap)
{
    static const char *what[3] = {"vertex", "texture coordinate", "normal"};
    const char *p = tok;
    int k;
    *form = 0;
    for (k = 0; k < 3 && *p; k++) {
        char *end;
        long i;
        if (*p == '/') { /* empty field */
            p++;
            continue;
        }
        i = strtol(p, &end, 10);
        if (end == p) {
            snprintf(err, cap, "line %ld: malformed face element '%.32s'", line,
                     tok);
            return -1;
        }
        if (i == 0 || (i > 0 && i > count[k]) || (i < 0 && -i > count[k])) {
            snprintf(err, cap, "line %ld: face refers to %s %ld, but the file "
                               "has %ld",
                     line, what[k], i, count[k]);
            return -1;
        }
        *form |= 1 << k;
        p = end;
        if (*p == '/')
            p++;
        else if (*p) { /* a number must be followed by '/' or the end */
            snprintf(err, cap, "line %ld: malformed face element '%.32s'",
                     line, tok);
            return -1;
        }
    }
    if (*p) {
        snprintf(err, cap, "line %ld: malformed face element '%.32s'", line,
                 tok);
        return -1;
    }
    if (!(*form & 1)) {
        snprintf(err, cap, "line %ld: face element '%.32s' has no vertex", line,
                 tok);
        return -1;
    }
    return 0;
}

int mesh_obj_check(const char *path, char *err, size_t cap)
{
    FILE *f;
    char buf[4096];
    long count[3] = {0, 0, 0}, line = 0;
    int first_form = -1;
    if (!is_obj(path))
        return 0;
    f = fopen(path, "rb");
    if (!f)
        return 0; /* the reader reports it */
    /* One pass: a face may use only what the lines before it defined,
     * and negative indices count back from there. */
    while (fgets(buf, sizeof buf, f)) {
        char *s = buf, *tok, *save = NULL;
        line++;
        while (*s == ' ' || *s == '\t')
            s++;
        if (s[0] == 'v' && (s[1] == ' ' || s[1] == '\t'))
            count[0]++;
        else if (s[0] == 'v' && s[1] == 't' && (s[2] == ' ' || s[2] == '\t'))
            count[1]++;
        else if (s[0] == 'v' && s[1] == 'n' && (s[2] == ' ' || s[2] == '\t'))
            count[2]++;
        else if (s[0] == 'f' && (s[1] == ' ' || s[1] == '\t'))
            for (tok = strtok_r(s + 1, " \t\r\n", &save); tok;
                 tok = strtok_r(NULL, " \t\r\n", &save)) {
                int form;
                if (check_ref(tok, count, line, &form, err, cap) != 0) {
                    fclose(f);
                    return -1;
                }
                /* draco maps attributes per corner and assumes every
                 * corner of every face has the same fields */
                if (first_form < 0)
                    first_form = form;
                else if (form != first_form) {
                    snprintf(err, cap, "line %ld: face element '%.32s' mixes "
                                       "v, v/vt, v//vn and v/vt/vn forms",
                             line, tok);
                    fclose(f);
                    return -1;
                }
            }
    }
    fclose(f);
    return 0;
}
