/*
 * main.c - the ptlf command line tool: dispatch to subcommands.
 */
#include <signal.h>
#include <stdio.h>
#include <string.h>

#include "commands.h"
#include "ptlf.h"

static void usage(FILE *f)
{
    fprintf(f,
            "usage: ptlf COMMAND [ARGS]\n"
            "\n"
            "commands:\n"
            "  info FILE [--json]                 header, cameras, metadata, index\n"
            "  verify FILE...                     check every rule of the format\n"
            "  import IN.ptm -o OUT.ptlf          HP PTM into a PTM_2D container\n"
            "  export IN.ptlf [--camera N] -o OUT.ptm   a camera as an HP PTM\n"
            "  fit --lp CAPTURES.lp -o OUT.ptlf   a PTM from photographs\n"
            "  relight FILE --light X,Y,Z -o OUT.png    relight a camera or a 2D PTM\n"
            "  encode [MESH] -o OUT.ptlf          light field of a PTM-textured mesh\n"
            "                                     (--part K/N: a part of it)\n"
            "  merge PART... -o OUT.ptlf          parts into the one-run container\n"
            "  merge --status PART...             which cameras the parts hold\n"
            "  render-mesh MESH --eye X,Y,Z --light X,Y,Z -o OUT.png\n"
            "                                     3D PTM render of the mesh itself\n"
            "  synth -o OUT.ptlf                  light field of the built-in scene\n"
            "  view FILE --eye X,Y,Z --light X,Y,Z -o OUT.png   a novel view\n"
            "  rti IN [-o OUT]                    a .rti file or relight folder,\n"
            "                                     described or converted\n"
            "\n"
            "  ptlf COMMAND --help    options of a command\n"
            "  ptlf --version         versions of the tool and the format\n"
            "\n"
            "exit codes: 0 success, 1 invalid input or failed operation,\n"
            "2 usage error.\n");
}

int main(int argc, char **argv)
{
    /* A file size limit (a full quota) should fail a write with EFBIG and
     * a message, not kill the process. */
    signal(SIGXFSZ, SIG_IGN);
    if (argc < 2) {
        usage(stderr);
        return 2;
    }
    if (!strcmp(argv[1], "--help") || !strcmp(argv[1], "-h") ||
        !strcmp(argv[1], "help")) {
        usage(stdout);
        return 0;
    }
    if (!strcmp(argv[1], "--version")) {
        printf("ptlf %s (container format %d.%d)\n", PTLF_LIBRARY_VERSION,
               PTLF_VERSION_MAJOR, PTLF_VERSION_MINOR);
        return 0;
    }
    if (!strcmp(argv[1], "info"))
        return cmd_info(argc - 2, argv + 2);
    if (!strcmp(argv[1], "verify"))
        return cmd_verify(argc - 2, argv + 2);
    if (!strcmp(argv[1], "view"))
        return cmd_view(argc - 2, argv + 2);
    if (!strcmp(argv[1], "fit"))
        return cmd_fit(argc - 2, argv + 2);
    if (!strcmp(argv[1], "relight"))
        return cmd_relight(argc - 2, argv + 2);
    if (!strcmp(argv[1], "import"))
        return cmd_import(argc - 2, argv + 2);
    if (!strcmp(argv[1], "export"))
        return cmd_export(argc - 2, argv + 2);
    if (!strcmp(argv[1], "encode"))
        return cmd_encode(argc - 2, argv + 2);
    if (!strcmp(argv[1], "merge"))
        return cmd_merge(argc - 2, argv + 2);
    if (!strcmp(argv[1], "render-mesh"))
        return cmd_render_mesh(argc - 2, argv + 2);
    if (!strcmp(argv[1], "synth"))
        return cmd_synth(argc - 2, argv + 2);
    if (!strcmp(argv[1], "rti"))
        return cmd_rti(argc - 2, argv + 2);
    fprintf(stderr, "ptlf: unknown command '%s'\n", argv[1]);
    usage(stderr);
    return 2;
}
