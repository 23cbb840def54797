/* Benchmark (not a test): the 2D x-sweep of the KT operator on a 512 x 512
 * grid (bi-disperse, cyclic velocity, segregation only otherwise). Times
 * sc_operator_rhs with and without the x-transport (SC_PART_ALL against
 * SC_PART_NO_X) on a fixed layered state with a patch; the difference is the
 * sweep. Best of `repeat` batches (argument 1, default 5) of 10 evaluations;
 * also prints a checksum of ydot so that runs can be compared. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "numerics/kt.h"
#include "scene/scene.h"
#include "simulate.h"

static double now(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static const char *scene_text =
    "name: bench_xsweep\n"
    "species: {sizes: [1.5, 1.0], names: [large, small], B: [[0, 0.5], [-0.5, 0]]}\n"
    "params: {C: 2, D: 0, P0: 0}\n"
    "grid: {nz: 512, nx: 512, lx: 1}\n"
    "initial: {layers: [{top: 0.5, phi: [0.8, 0.2]}, {top: 1, phi: [0.2, 0.8]}],\n"
    "          patches: [{x: [0.2, 0.6], z: [0.3, 0.7], phi: [0.5, 0.5]}]}\n"
    "velocity: {profile: cyclic, U: 0.5, T: 1}\n"
    "time: {t_end: 1}\n"
    "solver: {method: erk}\n";

int main(int argc, char **argv) {
  const int repeat = argc > 1 ? atoi(argv[1]) : 5;
  char err[1024];
  sc_scene *s = NULL;
  if (sc_scene_load_text(scene_text, strlen(scene_text), "<bench>", NULL, 0, &s, err, sizeof err)) {
    fprintf(stderr, "%s\n", err);
    return 2;
  }
  const sc_config *c = sc_scene_config(s);
  sc_operator op;
  if (sc_operator_init(&op, c)) return 1;
  const size_t neq = (size_t)sc_operator_size(&op);
  double *y = malloc(neq * sizeof *y), *ydot = malloc(neq * sizeof *ydot);
  sc_initial_state(&op, c, y);
  const int evals = 10;
  double best[2] = {1e300, 1e300};
  const int parts[2] = {SC_PART_ALL, SC_PART_EXPLICIT | SC_PART_NO_X};
  for (int r = 0; r < repeat; r++)
    for (int p = 0; p < 2; p++) {
      const double t0 = now();
      for (int k = 0; k < evals; k++) sc_operator_rhs(&op, 0.01 * k, y, ydot, parts[p]);
      const double dt = (now() - t0) / evals;
      if (dt < best[p]) best[p] = dt;
    }
  sc_operator_rhs(&op, 0.3, y, ydot, SC_PART_ALL);
  double sum = 0, asum = 0;
  for (size_t i = 0; i < neq; i++) {
    sum += ydot[i] * (double)(i % 7 + 1);
    asum += ydot[i] < 0 ? -ydot[i] : ydot[i];
  }
  printf("512 x 512, bi-disperse, best of %d x %d: rhs with x-sweep %.2f ms, without %.2f ms, x-sweep %.2f ms; "
         "checksum %.17g %.17g\n",
         repeat, evals, 1e3 * best[0], 1e3 * best[1], 1e3 * (best[0] - best[1]), sum, asum);
  free(y);
  free(ydot);
  sc_operator_free(&op);
  sc_scene_free(&s);
  return 0;
}
