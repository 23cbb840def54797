/* segcrush sweep SWEEP.yaml [--out DIR] [-j N] [--set key=value]... [--plot] [--quiet] */
#ifndef SC_CLI_SWEEP_H
#define SC_CLI_SWEEP_H

int sc_cli_sweep(int argc, char **argv);

#endif
