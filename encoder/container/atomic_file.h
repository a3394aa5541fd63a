/*
 * atomic_file.h - all-or-nothing output files: write a temporary file in
 * the destination's directory, fsync it, rename it over the destination,
 * fsync the directory. A crash or an error at any point leaves either the
 * old destination or the complete new one, never a partial file.
 */
#ifndef PTLF_ATOMIC_FILE_H
#define PTLF_ATOMIC_FILE_H

#include <stddef.h>
#include <stdint.h>

typedef struct atomic_file {
    int fd;
    char *tmp_path;
    char *dest_path;
} atomic_file;

/* Returns 0, or -1 with a message in err. */
int atomic_file_open(atomic_file *f, const char *dest, char *err, size_t cap);
/* pwrite all of buf at offset; 0 or -1 with message. */
int atomic_file_write_at(atomic_file *f, uint64_t offset, const void *buf,
                         size_t len, char *err, size_t cap);
/* fsync, rename, fsync dir; 0 or -1 (then the temporary is removed). */
int atomic_file_commit(atomic_file *f, char *err, size_t cap);
/* Remove the temporary file. Safe to call after a failed commit. */
void atomic_file_abort(atomic_file *f);

/* The directory dest's temporary file will be made in, into dir (dcap
 * bytes), checked to be writable: for commands that work a long time
 * before they open their output, to refuse a hopeless destination first.
 * 0, or -1 with a message. */
int atomic_file_check_dir(const char *dest, char *dir, size_t dcap, char *err,
                          size_t cap);

/* Whole buffer to path, atomically. */
int atomic_file_write_all(const char *dest, const void *buf, size_t len,
                          char *err, size_t cap);

#endif
