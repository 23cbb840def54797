/* What the RHS benchmarks share: the best time of one sc_operator_rhs over
 * `repeat` batches of `evals` evaluations at the initial state of the
 * operator's scene, the time moving by t_step per evaluation. */
#ifndef SC_BENCH_RHS_TIMING_H
#define SC_BENCH_RHS_TIMING_H

#include <stdlib.h>
#include <time.h>

#include "numerics/kt.h"
#include "simulate.h"

static inline double sc_bench_now(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static inline double sc_bench_rhs_seconds(sc_operator *op, const sc_config *c, int evals, int repeat, double t_step) {
  const size_t neq = (size_t)sc_operator_size(op);
  double *y = malloc(neq * sizeof *y), *ydot = malloc(neq * sizeof *ydot);
  if (!y || !ydot) exit(1);
  sc_initial_state(op, c, y);
  double best = 1e300;
  for (int r = 0; r < repeat; r++) {
    const double t0 = sc_bench_now();
    for (int k = 0; k < evals; k++) sc_operator_rhs(op, t_step * k, y, ydot, SC_PART_ALL);
    const double dt = (sc_bench_now() - t0) / evals;
    if (dt < best) best = dt;
  }
  free(y);
  free(ydot);
  return best;
}

#endif
