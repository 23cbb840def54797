/* segcrush fit FIT.yaml (docs/fit.md): free scene keys fitted to measured
 * profiles or observables by MINPACK's Levenberg-Marquardt (cminpack's
 * lmder), the Jacobian by finite differences of whole runs dealt to forked
 * workers. Every evaluation runs in process (sc_run_collect, no files). */
#ifndef SC_FIT_H
#define SC_FIT_H

#include <signal.h>
#include <stddef.h>

typedef struct sc_fit_options {
  const char *out_dir;           /* NULL: out/NAME (NAME: the fit file's name: or its stem) */
  const char *const *sets;       /* --set overrides of the scene */
  size_t nsets;
  int jobs;                      /* workers for the Jacobian's columns (>= 1) */
  int quiet;
  int plot;                      /* draw DIR/plots/ at the end (sc_plot_fit) */
  const volatile sig_atomic_t *stop; /* nonzero: stop after the current evaluation; NULL: never */
  /* under mpirun (NULL, 0, 1: not): the batches of runs dealt to the ranks;
   * rank 0 searches and writes, the others only run their share */
  const struct sc_fit_mpi_module *mpi;
  int mpi_rank, mpi_size;
  int (*allreduce_max)(int value); /* under mpirun: the largest value over the ranks (the checks' agreement) */
} sc_fit_options;

enum { SC_FIT_CONVERGED, SC_FIT_MAX_EVALS, SC_FIT_FAILED, SC_FIT_INTERRUPTED };

#define SC_FIT_MAX_FREE 16

typedef struct sc_fit_result {
  int nfree;
  char names[SC_FIT_MAX_FREE][128];
  double value[SC_FIT_MAX_FREE];
  double stderr_[SC_FIT_MAX_FREE];     /* NaN when not determined or at a bound */
  int at_bound[SC_FIT_MAX_FREE];
  int determined[SC_FIT_MAX_FREE];     /* 0: near-singular J^T J or |correlation| > 0.99 with another */
  double correlation[SC_FIT_MAX_FREE][SC_FIT_MAX_FREE];
  int singular;                        /* J^T J near-singular */
  double chi2;
  long dof, evaluations, rejected;
  int status;
  char why[512];
  char dir[4096];
} sc_fit_result;

/* Runs the fit; fills *res (may be NULL) and returns the exit status: 0
 * converged, 1 failed or max_evals, 2 bad fit file, data or scene (err
 * holds file:line:col; nothing written), 3 the output could not be
 * written, 128 + N stopped by signal N (*stop) after an evaluation (the
 * best so far written). */
int sc_fit_run(const char *fit_path, const sc_fit_options *o, sc_fit_result *res, char *err, size_t errlen);

#endif
