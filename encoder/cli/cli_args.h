/*
 * cli_args.h - argument parsing shared by the ptlf subcommands.
 */
#ifndef PTLF_CLI_ARGS_H
#define PTLF_CLI_ARGS_H

/* "X,Y,Z" of finite numbers into v; 0, or -1 when malformed. */
int parse_vec3(const char *s, double v[3]);

/* A number in [lo, hi]; otherwise prints "ptlf CMD: OPT 'S': expected a
 * number LO..HI" and returns -1. */
int cli_parse_num(const char *cmd, const char *opt, const char *s, double lo,
                  double hi, double *out);

/* "R,G,B" of 0..255 into rgb; otherwise prints "ptlf CMD: OPT takes
 * R,G,B (0..255)" and returns -1. */
int cli_parse_rgb(const char *cmd, const char *opt, const char *s,
                  unsigned char rgb[3]);

/* 0 when val (the argument after option opt) exists; otherwise prints
 * "ptlf CMD: OPT needs a value" and returns -1. */
int cli_need_value(const char *cmd, const char *opt, const char *val);

/* One option of a command, for a table the command declares once: its
 * spellings, whether it takes a value, and the id the command's switch
 * handles. A table ends with an entry whose name is NULL. */
typedef struct cli_opt {
    const char *name;  /* "--output" */
    const char *alias; /* "-o", or NULL */
    int id;
    int takes_value;
} cli_opt;

/* The entry of table spelled a, or NULL. */
const cli_opt *cli_find(const cli_opt *table, const char *a);

/* The entry of table spelled argv[i], or NULL also when it takes a value
 * and argv[i] is the last argument (commands that report a missing value
 * as an unknown option). */
const cli_opt *cli_find_value(const cli_opt *table, int argc, char **argv,
                              int i);

#endif
