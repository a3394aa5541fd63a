/*
 * file_name.h - the last component of a path. Metadata records the names
 * of the files a container was made from, never their directories: files
 * that people share must not carry their author's directory layout.
 */
#ifndef PTLF_FILE_NAME_H
#define PTLF_FILE_NAME_H

#include <string.h>

static inline const char *file_name_of(const char *path)
{
    const char *slash = strrchr(path, '/');
    return slash ? slash + 1 : path;
}

#endif
