/* segcrush fit FIT.yaml [--out DIR] [-j N] [--set key=value]... [--quiet] */
#ifndef SC_CLI_FIT_H
#define SC_CLI_FIT_H

int sc_cli_fit(int argc, char **argv);

#endif
