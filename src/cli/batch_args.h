/* The command line that segcrush sweep and segcrush fit share:
 * CMD FILE [--out DIR] [-j N] [--set key.path=value]... [--plot] [--quiet],
 * and how either tells it was started by mpirun. */
#ifndef SC_CLI_BATCH_ARGS_H
#define SC_CLI_BATCH_ARGS_H

#include <stddef.h>

typedef struct sc_cli_batch_args {
  const char *path, *out;  /* the file; --out (NULL: not given) */
  const char **sets;       /* the --set values in order (the caller frees the array) */
  size_t nsets;
  int jobs, jobs_given;    /* -j (1 when not given) */
  int plot, quiet;
} sc_cli_batch_args;

/* Reads argv[2 ..] into a. noun names the file ("sweep file"), doc where it
 * is described; -j takes 1 .. max_jobs. 0, or 2 with the reason printed as
 * "segcrush: CMD: ...", or 1 out of memory; a->sets is allocated either way. */
int sc_cli_batch_args_parse(int argc, char **argv, const char *cmd, const char *noun, const char *doc, int max_jobs,
                            sc_cli_batch_args *a);

/* started by mpirun (Open MPI's or a PMI launcher's environment) */
int sc_cli_under_mpirun(void);

/* For a segcrush built without MPI: 2, with the reason printed, when
 * mpirun started more than one rank; 0 otherwise. */
int sc_cli_mpi_missing(const char *cmd);

#endif
