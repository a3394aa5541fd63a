/*
 * lp_file.h - RTIBuilder light position files (.lp): a count line, then
 * one line per image: `image_path lx ly lz`. Image paths are relative to
 * the .lp file's directory unless absolute.
 */
#ifndef PTLF_LP_FILE_H
#define PTLF_LP_FILE_H

#include <stddef.h>
#include <stdint.h>

#define LP_MAX_LIGHTS 4096

typedef struct lp_file {
    uint32_t count;
    char **paths;       /* resolved image paths */
    double (*dir)[3];   /* unit light directions */
} lp_file;

/* Parse text (the file's bytes) with base directory dir for relative
 * paths. Returns 0, or -1 with a message naming the line. */
int lp_parse(const char *text, size_t len, const char *dir, lp_file *lp,
             char *err, size_t cap);
int lp_read(const char *path, lp_file *lp, char *err, size_t cap);
void lp_free(lp_file *lp);

#endif
