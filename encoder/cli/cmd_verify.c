/*
 * cmd_verify.c - `ptlf verify FILE`: every rule of spec §10, including a
 * full decode of every chunk (R29), which the runtime's ptlf_verify leaves
 * to the caller because it needs a buffer of the plane's size.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli_args.h"
#include "commands.h"
#include "open_container.h"

static int verify(container *c, int quiet)
{
    ptlf_info in;
    ptlf_status s;
    uint32_t i;
    uint8_t *buf = NULL;
    size_t cap = 0;
    ptlf_get_info(&c->dec, &in);
    s = ptlf_verify(&c->dec);
    if (s != PTLF_OK) {
        report_status(c, "invalid", s);
        return 1;
    }
    for (i = 0; i < in.chunk_count; i++) {
        ptlf_chunk ch;
        s = ptlf_get_chunk(&c->dec, i, &ch);
        if (s == PTLF_OK && ch.camera == PTLF_GLOBAL)
            continue; /* checked by open */
        if (s == PTLF_OK && ch.raw_length > cap) {
            free(buf);
            cap = (size_t)ch.raw_length;
            buf = malloc(cap);
            if (!buf) {
                fprintf(stderr, "ptlf: out of memory\n");
                return 1;
            }
        }
        if (s == PTLF_OK)
            s = ptlf_decode_chunk(&c->dec, &ch, buf, cap, 0);
        if (s != PTLF_OK) {
            free(buf);
            report_status(c, "invalid", s);
            return 1;
        }
    }
    free(buf);
    if (!quiet)
        printf("%s: valid (%u cameras, %u chunks, %llu bytes)\n", c->path,
               in.camera_count, in.chunk_count,
               (unsigned long long)in.file_size);
    return 0;
}

enum { O_QUIET, O_HELP };
static const cli_opt verify_opts[] = {{"--quiet", "-q", O_QUIET, 0},
                                      {"--help", "-h", O_HELP, 0},
                                      {NULL, NULL, 0, 0}};

int cmd_verify(int argc, char **argv)
{
    int quiet = 0, i, rc = 0, files = 0;
    for (i = 0; i < argc; i++) {
        const cli_opt *o = cli_find(verify_opts, argv[i]);
        int id = o ? o->id : -1;
        if (id == O_QUIET)
            quiet = 1;
        else if (id == O_HELP) {
            printf("usage: ptlf verify [--quiet] FILE...\n"
                   "Check every rule of the format; exit 0 when all files "
                   "are valid, 1 otherwise.\n");
            return 0;
        } else if (argv[i][0] == '-' && argv[i][1]) {
            fprintf(stderr, "ptlf verify: unknown option '%s'\n", argv[i]);
            return 2;
        }
    }
    for (i = 0; i < argc; i++) {
        container c;
        if (argv[i][0] == '-' && argv[i][1])
            continue;
        files++;
        if (container_open(&c, argv[i]) != 0)
            rc = 1;
        else if (verify(&c, quiet) != 0)
            rc = 1;
        container_close(&c);
    }
    if (!files) {
        fprintf(stderr, "usage: ptlf verify [--quiet] FILE...\n");
        return 2;
    }
    return rc;
}
