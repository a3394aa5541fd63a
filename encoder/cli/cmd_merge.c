/*
 * cmd_merge.c - `ptlf merge`: part files of `ptlf encode --part K/N` into
 * the one container a single run makes (merge.h), or --status: which
 * cameras are done.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli_args.h"
#include "commands.h"
#include "merge.h"

static void usage(FILE *f)
{
    fprintf(f,
            "usage: ptlf merge PART... -o OUT.ptlf\n"
            "       ptlf merge --status PART...\n"
            "\n"
            "Check that the parts of a sharded `ptlf encode --part K/N` (or\n"
            "--cameras-range A:B) belong together (encoder version, mesh and\n"
            "texture, options, rig, lights) and hold every camera exactly\n"
            "once, and write the container one `ptlf encode` run writes, byte\n"
            "for byte. Streams: memory does not grow with the file sizes.\n"
            "\n"
            "  -o, --output FILE   destination (written atomically)\n"
            "  --status            say which cameras the parts hold; exit 0\n"
            "                      when they are complete, 1 otherwise\n"
            "  -q, --quiet         no summary on stderr\n");
}

enum { O_HELP, O_QUIET, O_STATUS, O_OUTPUT };
static const cli_opt merge_opts[] = {
    {"--help", "-h", O_HELP, 0},    {"--quiet", "-q", O_QUIET, 0},
    {"--status", NULL, O_STATUS, 0}, {"--output", "-o", O_OUTPUT, 1},
    {NULL, NULL, 0, 0}};

int cmd_merge(int argc, char **argv)
{
    const char **parts = calloc((size_t)argc + 1, sizeof *parts);
    const char *out = NULL;
    uint32_t n = 0;
    int i, quiet = 0, status = 0, rc;
    merge_stats st;
    char err[4096];
    if (!parts) {
        fprintf(stderr, "ptlf merge: out of memory\n");
        return 1;
    }
    for (i = 0; i < argc; i++) {
        const cli_opt *o = cli_find(merge_opts, argv[i]);
        if (!o && argv[i][0] == '-' && argv[i][1]) {
            fprintf(stderr, "ptlf merge: unknown option '%s'\n", argv[i]);
            usage(stderr);
            free(parts);
            return 2;
        }
        if (!o) {
            parts[n++] = argv[i];
            continue;
        }
        switch (o->id) {
        case O_HELP:
            usage(stdout);
            free(parts);
            return 0;
        case O_QUIET:
            quiet = 1;
            break;
        case O_STATUS:
            status = 1;
            break;
        default:
            if (cli_need_value("merge", argv[i], i + 1 < argc ? argv[i + 1]
                                                              : NULL)) {
                free(parts);
                return 2;
            }
            out = argv[++i];
        }
    }
    if (n == 0 || (!status && !out) || (status && out)) {
        fprintf(stderr, "ptlf merge: %s\n",
                n == 0 ? "no part files given"
                       : status ? "--status writes nothing (no -o)"
                                : "no output file (-o FILE)");
        usage(stderr);
        free(parts);
        return 2;
    }
    if (status) {
        rc = ptlf_merge_status(parts, n, stdout);
        free(parts);
        return rc;
    }
    rc = ptlf_merge(parts, n, out, &st, err, sizeof err);
    free(parts);
    if (rc != 0) {
        fprintf(stderr, "ptlf merge: %s\n", err);
        return 1;
    }
    if (!quiet)
        fprintf(stderr, "ptlf merge: %u parts, %u cameras -> %s: %llu bytes "
                        "in %.2f s (%.0f MB/s)\n", st.parts, st.cameras, out,
                (unsigned long long)st.bytes, st.seconds,
                st.seconds > 0 ? (double)st.bytes / st.seconds / 1e6 : 0.0);
    return 0;
}
