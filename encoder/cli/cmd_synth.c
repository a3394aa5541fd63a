#include "commands.h"
#include <stdio.h>
int cmd_synth(int argc, char **argv) { (void)argc; (void)argv; fprintf(stderr, "ptlf synth: not built yet\n"); return 1; }
