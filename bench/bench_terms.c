/* Benchmark (not a test): what each RHS term costs, and that a term the
 * scene does not enable costs nothing. On one grid (bi-disperse, nz = 100,
 * nx = 32, lx = 1) it times sc_operator_rhs on a fixed layered state (large
 * below small, with a patch so that x-transport has work) for
 *   pairwise  segregation alone (no velocity: no x-transport, no pressure);
 *   full      segregation + diffusion + pressure + shear-rate B + cyclic
 *             x-transport;
 * and a single column (nx = 1) of the pairwise scene, 32 times, to show
 * that the 1D path pays no 2D cost. Prints microseconds per evaluation
 * (best of `repeat` batches of 2000, argument 1, default 5), the ratio, and
 * the full scene's per-term shares. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "numerics/kt.h"
#include "scene/scene.h"
#include "rhs_timing.h"
#include "simulate.h"

static const char *scene_text =
    "name: bench_terms\n"
    "species: {sizes: [1.5, 1.0], names: [large, small], B: [[0, 0.5], [-0.5, 0]]}\n"
    "params: {C: 2, D: 0.2, P0: 0.5}\n"
    "grid: {nz: 100, nx: 32, lx: 1}\n"
    "initial: {layers: [{top: 0.5, phi: [0.8, 0.2]}, {top: 1, phi: [0.2, 0.8]}],\n"
    "          patches: [{x: [0.2, 0.6], z: [0.3, 0.7], phi: [0.5, 0.5]}]}\n"
    "time: {t_end: 1}\n"
    "solver: {method: erk}\n";

static double per_eval(const char *const *sets, size_t nsets, int repeat, sc_operator *keep) {
  char err[1024];
  sc_scene *s = NULL;
  if (sc_scene_load_text(scene_text, strlen(scene_text), "<bench>", sets, nsets, &s, err, sizeof err)) {
    fprintf(stderr, "%s\n", err);
    exit(2);
  }
  const sc_config *c = sc_scene_config(s);
  sc_operator op;
  if (sc_operator_init(&op, c)) exit(1);
  const double best = sc_bench_rhs_seconds(&op, c, 2000, repeat, 0.01);
  if (keep) *keep = op;
  else sc_operator_free(&op);
  sc_scene_free(&s);
  return best;
}

int main(int argc, char **argv) {
  const int repeat = argc > 1 ? atoi(argv[1]) : 5;
  const char *pairwise[] = {"flux.pressure=off", "params.D=0"};
  const char *full[] = {"velocity={profile: cyclic, U: 0.5, T: 1}", "flux.shear_rate_B={B0: 0.3}"};
  const char *column[] = {"flux.pressure=off", "params.D=0", "grid={nz: 100, nx: 1}"};
  sc_operator op;
  const double tp = per_eval(pairwise, 2, repeat, NULL);
  const double tf = per_eval(full, 2, repeat, &op);
  const double tc = per_eval(column, 3, repeat, NULL);
  printf("grid nz 100 x nx 32, 2 species, best of %d x 2000 RHS evaluations\n", repeat);
  printf("pairwise only                : %8.2f us per RHS\n", 1e6 * tp);
  printf("full (+D, pressure, shear-rate B, cyclic x-transport): %8.2f us per RHS\n", 1e6 * tf);
  printf("ratio full / pairwise        : %.2f\n", tf / tp);
  printf("one column (nx 1) x 32       : %8.2f us (pairwise 2D per column-equivalent: ratio %.3f)\n", 1e6 * tc * 32,
         tp / (32 * tc));
  const char *names[2 * SC_MAX_TERMS + 3];
  double share[2 * SC_MAX_TERMS + 3], spe;
  const int k = sc_operator_time_shares(&op, names, share, &spe);
  printf("full scene, shares of the sampled RHS time:");
  for (int q = 0; q < k; q++) printf(" %s %.3f", names[q], share[q]);
  printf("\n");
  sc_operator_free(&op);
  return 0;
}
