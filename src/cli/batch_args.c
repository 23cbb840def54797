#include "batch_args.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

int sc_cli_batch_args_parse(int argc, char **argv, const char *cmd, const char *noun, const char *doc, int max_jobs,
                            sc_cli_batch_args *a) {
  *a = (sc_cli_batch_args){.jobs = 1};
  a->sets = calloc((size_t)argc + 1, sizeof *a->sets);
  if (!a->sets) return 1;
  for (int i = 2; i < argc; i++) {
    const char *s = argv[i];
    if (!strcmp(s, "--quiet") || !strcmp(s, "-q")) {
      a->quiet = 1;
    } else if (!strcmp(s, "--plot")) {
      a->plot = 1;
    } else if (!strcmp(s, "--set") || !strcmp(s, "--out") || !strcmp(s, "-j")) {
      if (i + 1 >= argc) {
        fprintf(stderr, "segcrush: %s: %s needs a value\n", cmd, s);
        return 2;
      }
      const char *v = argv[++i];
      if (!strcmp(s, "--set")) {
        a->sets[a->nsets++] = v;
      } else if (!strcmp(s, "--out")) {
        a->out = v;
      } else {
        char *end;
        const long j = strtol(v, &end, 10);
        if (end == v || *end || j < 1 || j > max_jobs) {
          fprintf(stderr, "segcrush: %s: -j takes a whole number of workers from 1 to %d (got '%s')\n", cmd, max_jobs, v);
          return 2;
        }
        a->jobs = (int)j, a->jobs_given = 1;
      }
    } else if (s[0] == '-' && s[1]) {
      fprintf(stderr, "segcrush: %s: unknown option '%s' (allowed: --out DIR, -j N, --set key=value, --plot, --quiet)\n",
              cmd, s);
      return 2;
    } else if (!a->path) {
      a->path = s;
    } else {
      fprintf(stderr, "segcrush: %s: more than one %s given ('%s' and '%s')\n", cmd, noun, a->path, s);
      return 2;
    }
  }
  if (!a->path) {
    fprintf(stderr, "segcrush: %s needs a %s (see %s)\n", cmd, noun, doc);
    return 2;
  }
  return 0;
}

int sc_cli_under_mpirun(void) { return getenv("OMPI_COMM_WORLD_SIZE") || getenv("PMI_SIZE") || getenv("PMIX_RANK"); }

int sc_cli_mpi_missing(const char *cmd) {
  const char *n = getenv("OMPI_COMM_WORLD_SIZE");
  if (!n || !strcmp(n, "1")) return 0;
  fprintf(stderr, "segcrush: %s: started by mpirun, but this segcrush was built without MPI (install libopenmpi-dev and rebuild)\n",
          cmd);
  return 2;
}
