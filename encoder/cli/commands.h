/*
 * commands.h - the subcommands of the ptlf tool. Each takes the arguments
 * after its name and returns the process exit code: 0 success, 1 invalid
 * input or failed operation, 2 usage error.
 */
#ifndef PTLF_COMMANDS_H
#define PTLF_COMMANDS_H

int cmd_info(int argc, char **argv);
int cmd_verify(int argc, char **argv);
int cmd_synth(int argc, char **argv);
int cmd_import(int argc, char **argv);
int cmd_export(int argc, char **argv);
int cmd_relight(int argc, char **argv);
int cmd_fit(int argc, char **argv);
int cmd_view(int argc, char **argv);
int cmd_render_mesh(int argc, char **argv);
int cmd_encode(int argc, char **argv);
int cmd_merge(int argc, char **argv);
int cmd_rti(int argc, char **argv);

#endif
