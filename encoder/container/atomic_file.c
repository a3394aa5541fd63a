/*
 * atomic_file.c - see atomic_file.h.
 */
#define _POSIX_C_SOURCE 200809L
#include "atomic_file.h"

#include <errno.h>
#include <fcntl.h>
#include <libgen.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

static void set_err(char *err, size_t cap, const char *what, const char *path)
{
    if (err && cap)
        snprintf(err, cap, "%s '%s': %s", what, path, strerror(errno));
}

int atomic_file_check_dir(const char *dest, char *dir, size_t dcap, char *err,
                          size_t cap)
{
    const char *slash = strrchr(dest, '/'), *from = slash ? dest : ".";
    size_t len = 1; /* ".", or "/" for a file in the root */
    if (slash && slash > dest)
        len = (size_t)(slash - dest);
    if (len >= dcap) {
        if (err && cap)
            snprintf(err, cap, "%s: path too long", dest);
        return -1;
    }
    memcpy(dir, from, len);
    dir[len] = 0;
    if (access(dir, W_OK) != 0) {
        if (err && cap)
            snprintf(err, cap, "%s: cannot write into %s: %s", dest, dir,
                     strerror(errno));
        return -1;
    }
    return 0;
}

int atomic_file_open(atomic_file *f, const char *dest, char *err, size_t cap)
{
    size_t n = strlen(dest);
    f->fd = -1;
    f->dest_path = strdup(dest);
    f->tmp_path = malloc(n + 16);
    if (!f->dest_path || !f->tmp_path) {
        free(f->dest_path);
        free(f->tmp_path);
        f->dest_path = f->tmp_path = NULL;
        if (err && cap)
            snprintf(err, cap, "out of memory");
        return -1;
    }
    /* Same directory as the destination, so rename() cannot cross file
     * systems; the .tmp. infix marks it for people and for .gitignore. */
    snprintf(f->tmp_path, n + 16, "%s.tmp.XXXXXX", dest);
    f->fd = mkstemp(f->tmp_path);
    if (f->fd < 0) {
        set_err(err, cap, "cannot create temporary file for", dest);
        free(f->dest_path);
        free(f->tmp_path);
        f->dest_path = f->tmp_path = NULL;
        return -1;
    }
    /* mkstemp makes 0600; give the file the usual permissions. */
    {
        mode_t um = umask(0);
        umask(um);
        (void)fchmod(f->fd, (mode_t)(0666 & ~um));
    }
    return 0;
}

int atomic_file_write_at(atomic_file *f, uint64_t offset, const void *buf,
                         size_t len, char *err, size_t cap)
{
    const uint8_t *p = buf;
    while (len > 0) {
        ssize_t w = pwrite(f->fd, p, len, (off_t)offset);
        if (w < 0 && errno == EINTR)
            continue;
        if (w <= 0) {
            if (w == 0)
                errno = ENOSPC;
            set_err(err, cap, "cannot write", f->dest_path);
            return -1;
        }
        p += w;
        len -= (size_t)w;
        offset += (uint64_t)w;
    }
    return 0;
}

int atomic_file_commit(atomic_file *f, char *err, size_t cap)
{
    char *dir_copy;
    int dfd, rc = 0;
    if (fsync(f->fd) != 0) {
        set_err(err, cap, "cannot flush", f->dest_path);
        atomic_file_abort(f);
        return -1;
    }
    if (close(f->fd) != 0) {
        f->fd = -1;
        set_err(err, cap, "cannot close", f->dest_path);
        atomic_file_abort(f);
        return -1;
    }
    f->fd = -1;
    if (rename(f->tmp_path, f->dest_path) != 0) {
        set_err(err, cap, "cannot rename temporary file onto", f->dest_path);
        atomic_file_abort(f);
        return -1;
    }
    /* Make the rename itself durable. */
    dir_copy = strdup(f->dest_path);
    if (dir_copy) {
        dfd = open(dirname(dir_copy), O_RDONLY | O_DIRECTORY);
        if (dfd >= 0) {
            (void)fsync(dfd);
            close(dfd);
        }
        free(dir_copy);
    }
    free(f->tmp_path);
    free(f->dest_path);
    f->tmp_path = f->dest_path = NULL;
    return rc;
}

void atomic_file_abort(atomic_file *f)
{
    if (f->fd >= 0)
        close(f->fd);
    f->fd = -1;
    if (f->tmp_path)
        unlink(f->tmp_path);
    free(f->tmp_path);
    free(f->dest_path);
    f->tmp_path = f->dest_path = NULL;
}

int atomic_file_write_all(const char *dest, const void *buf, size_t len,
                          char *err, size_t cap)
{
    atomic_file f;
    if (atomic_file_open(&f, dest, err, cap) != 0)
        return -1;
    if (atomic_file_write_at(&f, 0, buf, len, err, cap) != 0) {
        atomic_file_abort(&f);
        return -1;
    }
    return atomic_file_commit(&f, err, cap);
}
