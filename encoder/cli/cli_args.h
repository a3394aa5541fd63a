/*
 * cli_args.h - argument parsing shared by the ptlf subcommands.
 */
#ifndef PTLF_CLI_ARGS_H
#define PTLF_CLI_ARGS_H

/* "X,Y,Z" of finite numbers into v; 0, or -1 when malformed. */
int parse_vec3(const char *s, double v[3]);

#endif
