/* segcrush fit: the command line of src/fit/. Exit status: 0 converged, 1
 * failed or max_evals reached (fit.json says which), 2 bad fit file, data,
 * scene or command line (nothing written), 3 the output could not be
 * written, 128 + N stopped by signal N after the current evaluation (the
 * best so far written). */
#include "fit_cmd.h"

#include <dirent.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli/signals.h"
#include "fit/fit.h"
#include "fit/fit_mpi_module.h"
#include "output/module.h"
#include "sweep/mpi_module.h"

static int under_mpirun(void) { return getenv("OMPI_COMM_WORLD_SIZE") || getenv("PMI_SIZE") || getenv("PMIX_RANK"); }

static int by_name(const void *a, const void *b) { return strcmp(*(char *const *)a, *(char *const *)b); }

/* the pictures --plot drew, as they are in DIR/plots */
static void list_plots(const char *dir) {
  char path[4200];
  snprintf(path, sizeof path, "%s/plots", dir);
  DIR *d = opendir(path);
  char *names[256];
  int n = 0;
  for (struct dirent *e; d && n < 256 && (e = readdir(d));)
    if (strlen(e->d_name) > 4 && !strcmp(e->d_name + strlen(e->d_name) - 4, ".png")) names[n] = strdup(e->d_name), n += names[n] != NULL;
  if (d) closedir(d);
  qsort(names, (size_t)n, sizeof *names, by_name);
  fprintf(stderr, "segcrush: fit: drew %s/:", path);
  for (int k = 0; k < n; k++) fprintf(stderr, " %s", names[k]), free(names[k]);
  fprintf(stderr, "\n");
}

int sc_cli_fit(int argc, char **argv) {
  sc_fit_options o = {.jobs = 1, .mpi_size = 1};
  int jobs_given = 0;
  const char *path = NULL;
  const char **sets = calloc((size_t)argc + 1, sizeof *sets);
  if (!sets) return 1;
  size_t nsets = 0;
  for (int i = 2; i < argc; i++) {
    const char *a = argv[i];
    if (!strcmp(a, "--quiet") || !strcmp(a, "-q")) {
      o.quiet = 1;
    } else if (!strcmp(a, "--plot")) {
      o.plot = 1;
    } else if (!strcmp(a, "--set") || !strcmp(a, "--out") || !strcmp(a, "-j")) {
      if (i + 1 >= argc) {
        fprintf(stderr, "segcrush: fit: %s needs a value\n", a);
        free(sets);
        return 2;
      }
      const char *v = argv[++i];
      if (!strcmp(a, "--set")) {
        sets[nsets++] = v;
      } else if (!strcmp(a, "--out")) {
        o.out_dir = v;
      } else {
        char *end;
        const long j = strtol(v, &end, 10);
        if (end == v || *end || j < 1 || j > 64) {
          fprintf(stderr, "segcrush: fit: -j '%s' is not a whole number of workers in 1..64\n", v);
          free(sets);
          return 2;
        }
        o.jobs = (int)j;
        jobs_given = 1;
      }
    } else if (a[0] == '-' && a[1]) {
      fprintf(stderr, "segcrush: fit: unknown option '%s' (allowed: --out DIR, -j N, --set key=value, --plot, --quiet)\n", a);
      free(sets);
      return 2;
    } else if (!path) {
      path = a;
    } else {
      fprintf(stderr, "segcrush: fit: more than one fit file ('%s' and '%s')\n", path, a);
      free(sets);
      return 2;
    }
  }
  if (!path) {
    fprintf(stderr, "segcrush: fit needs a fit file (docs/fit.md)\n");
    free(sets);
    return 2;
  }
  const sc_mpi_module *mpi = NULL;
  if (under_mpirun()) {
#ifdef SC_HAVE_MPI
    /* MPI is loaded here, for this command under mpirun only: MPI_Init from
     * the sweep's module, the dealing of runs from the fit's */
    char merr[4096];
    mpi = sc_module_load("mpi", "segcrush fit under mpirun", sizeof(sc_mpi_module), NULL, merr, sizeof merr);
    o.mpi = mpi ? sc_module_load("fitmpi", "segcrush fit under mpirun", sizeof(sc_fit_mpi_module), NULL, merr, sizeof merr) : NULL;
    if (!o.mpi || mpi->init(&argc, &argv, &o.mpi_rank, &o.mpi_size)) {
      fprintf(stderr, "segcrush: fit: %s\n", o.mpi ? "MPI_Init failed" : merr);
      free(sets);
      return 2;
    }
#else
    const char *n = getenv("OMPI_COMM_WORLD_SIZE");
    if (n && strcmp(n, "1")) {
      fprintf(stderr, "segcrush: fit: started by mpirun, but this segcrush was built without MPI (install libopenmpi-dev and rebuild)\n");
      free(sets);
      return 2;
    }
#endif
  }
  o.sets = sets, o.nsets = nsets;
  char err[4096] = "";
  sc_fit_result res;
  int rc = 0;
  if (o.mpi_size > 1 && jobs_given && o.jobs > 1) {
    if (o.mpi_rank == 0) fprintf(stderr, "segcrush: fit: -j and mpirun do not combine; start more ranks instead\n");
    rc = 2;
  } else {
    /* under mpirun the launcher has the signals; the other ranks print nothing */
    if (o.mpi_size <= 1) o.stop = sc_cli_catch_stop_signals();
    if (mpi) o.allreduce_max = mpi->allreduce_max;
    if (o.mpi_rank != 0) o.quiet = 1;
    rc = sc_fit_run(path, &o, &res, err, sizeof err);
    if (o.mpi_rank != 0) {
      if (err[0]) fprintf(stderr, "%s\n", err); /* a refusal rank 0 also made is said by rank 0 alone (fit.c) */
    } else if (rc == 2 || rc == 3 || (rc == 1 && err[0])) {
      fprintf(stderr, "%s\n", err);
    } else {
      fprintf(stderr, "segcrush: fit: wrote %s/fit.json, %s/fit.csv, %s/residuals.csv and %s/best\n", res.dir, res.dir, res.dir,
              res.dir);
      if (o.plot) list_plots(res.dir);
    }
  }
  free(sets);
  if (mpi) {
    rc = mpi->allreduce_max(rc); /* every rank leaves with the fit's status */
    mpi->finalize();
  }
  return rc;
}
