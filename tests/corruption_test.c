/*
 * corruption_test.c - exhaustive damage to every valid conformance file:
 * every truncation length must give a defined failure (never success), and
 * every single-bit flip anywhere in the file must be caught by the full
 * check (open, verify, decode every chunk). Files over 16 KiB are probed at
 * every byte of their first 8 KiB and last 4 KiB and 4096 offsets between
 * (probed()). Built with ASan+UBSan by
 * `make test`, so any read outside the buffer fails the run.
 *
 * usage: corruption_test DIR...   (directories of *.ptlf)
 */
#define _POSIX_C_SOURCE 200809L
#include <dirent.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ptlf.h"

static void *ws;
static size_t ws_size;

/* Which byte offsets of a file of len bytes to cut at and flip: every one
 * for files up to 16 KiB (all the vectors but the block-limit ones); for
 * larger files every byte of the first 8 KiB (header, index, the global
 * chunks and the first planes) and of the last 4 KiB, and 4096 offsets
 * spread over the rest. A full sweep of the 130 KiB vector is 1.1 million
 * full checks that each CRC 130 KiB: hours under ASan. */
static int probed(size_t i, size_t len)
{
    size_t stride;
    if (len <= 16384 || i < 8192 || i + 4096 >= len)
        return 1;
    stride = (len - 12288) / 4096 + 1;
    return (i - 8192) % stride == 0;
}

/* Open, verify, decode every chunk: the status of the first failure. */
static ptlf_status full_check(const uint8_t *data, size_t size)
{
    ptlf_limits lim;
    ptlf_decoder d;
    ptlf_info in;
    uint32_t i;
    ptlf_status s;
    ptlf_limits_default(&lim);
    s = ptlf_open_memory(&d, data, size, &lim, ws, ws_size);
    if (s == PTLF_OK)
        s = ptlf_verify(&d);
    if (s == PTLF_OK)
        s = ptlf_get_info(&d, &in);
    for (i = 0; s == PTLF_OK && i < in.chunk_count; i++) {
        ptlf_chunk c;
        uint8_t *buf;
        s = ptlf_get_chunk(&d, i, &c);
        if (s != PTLF_OK)
            break;
        buf = malloc((size_t)c.raw_length + 1);
        s = ptlf_decode_chunk(&d, &c, buf, (size_t)c.raw_length, 0);
        free(buf);
    }
    return s;
}

static int known(ptlf_status s)
{
    return strcmp(ptlf_status_name(s), "PTLF_E_?") != 0;
}

int main(int argc, char **argv)
{
    ptlf_limits lim;
    int a, files = 0, skipped = 0;
    unsigned long truncations = 0, flips = 0, failures = 0;
    ptlf_limits_default(&lim);
    ws_size = ptlf_workspace_size(&lim);
    ws = aligned_alloc(64, (ws_size + 63) & ~(size_t)63);
    for (a = 1; a < argc; a++) {
        DIR *dir = opendir(argv[a]);
        struct dirent *e;
        if (!dir) {
            fprintf(stderr, "corruption: cannot read %s\n", argv[a]);
            return 1;
        }
        while ((e = readdir(dir))) {
            char path[4096];
            FILE *f;
            uint8_t *data, *copy;
            long n;
            size_t len, i;
            size_t l = strlen(e->d_name);
            if (l < 6 || strcmp(e->d_name + l - 5, ".ptlf"))
                continue;
            snprintf(path, sizeof path, "%s/%s", argv[a], e->d_name);
            f = fopen(path, "rb");
            if (!f || fseek(f, 0, SEEK_END) || (n = ftell(f)) < 0 ||
                fseek(f, 0, SEEK_SET)) {
                fprintf(stderr, "corruption: cannot read %s\n", path);
                return 1;
            }
            len = (size_t)n;
            data = malloc(len);
            if (fread(data, 1, len, f) != len)
                return 1;
            fclose(f);
            if (full_check(data, len) == PTLF_E_UNSUPPORTED) {
                skipped++; /* needs zstd, compiled out in this build */
                free(data);
                continue;
            }
            if (full_check(data, len) != PTLF_OK) {
                fprintf(stderr, "FAIL %s: the valid file does not pass\n", path);
                failures++;
                continue;
            }
            files++;
            for (i = 0; i < len; i++) { /* every truncation, exactly sized */
                ptlf_status s;
                if (!probed(i, len))
                    continue;
                copy = malloc(i ? i : 1);
                memcpy(copy, data, i);
                s = full_check(i ? copy : NULL, i);
                truncations++;
                if (s == PTLF_OK || !known(s)) {
                    fprintf(stderr, "FAIL %s cut to %zu bytes: %s\n", path, i,
                            ptlf_status_name(s));
                    failures++;
                }
                free(copy);
            }
            copy = malloc(len);
            for (i = 0; i < 8 * len; i++) { /* every single-bit flip */
                ptlf_status s;
                if (!probed(i / 8, len))
                    continue;
                memcpy(copy, data, len);
                copy[i / 8] ^= (uint8_t)(1u << (i % 8));
                s = full_check(copy, len);
                flips++;
                if (s == PTLF_OK || !known(s)) {
                    fprintf(stderr, "FAIL %s bit %zu flipped: %s\n", path, i,
                            ptlf_status_name(s));
                    failures++;
                }
            }
            free(copy);
            free(data);
        }
        closedir(dir);
    }
    printf("corruption: %d files (%d skipped: not in this build: zstd or profile 3), %lu truncations "
           "and %lu bit flips\n",
           files, skipped, truncations, flips);
    printf("%lu passed, %lu failed\n", truncations + flips - failures, failures);
    free(ws);
    return failures ? 1 : 0;
}
