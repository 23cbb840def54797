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

#include "cli/batch_args.h"
#include "cli/signals.h"
#include "fit/fit.h"
#include "fit/fit_mpi_module.h"
#include "output/module.h"
#include "sweep/mpi_module.h"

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
  sc_cli_batch_args args;
  const int parsed = sc_cli_batch_args_parse(argc, argv, "fit", "fit file", "docs/fit.md", 64, &args);
  const char **sets = args.sets;
  if (parsed) {
    free(sets);
    return parsed;
  }
  const char *path = args.path;
  const int jobs_given = args.jobs_given;
  o.out_dir = args.out, o.jobs = args.jobs, o.plot = args.plot, o.quiet = args.quiet;
  const sc_mpi_module *mpi = NULL;
  if (sc_cli_under_mpirun()) {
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
    if (sc_cli_mpi_missing("fit")) {
      free(sets);
      return 2;
    }
#endif
  }
  o.sets = sets, o.nsets = args.nsets;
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
