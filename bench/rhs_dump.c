/* Benchmark support (not a test): prints, at full precision (%.17g), the
 * semi-discrete problem segcrush integrates for a scene, so that an
 * independent implementation (bench/scipy_column.py) can be checked against
 * it to round-off: the scene's sizes and B matrix, and for two states the
 * state y and the right-hand side f(t, y) of model.md section 5
 * (sc_operator_rhs, all parts):
 *   y0    the scene's initial state at t = 0;
 *   mixed (1 - eps) y0 + eps q at t = 0.125, q a random point of the simplex
 *         in every cell (Dirichlet(1) from splitmix64 with the given seed),
 *         so every fraction is in [0, 1] and the cell sums stay 1: an
 *         admissible state that takes every branch of minmod;
 *   smooth (1 - eps) y0 + eps q(z) at t = 0.25, q_k(z) proportional to
 *         1 + 0.5 sin(2 pi (k + 1) z_i) (positive, normalised per cell):
 *         smooth profiles, where the limited slopes are mostly not zero.
 *
 * usage: rhs_dump SCENE.yaml [--set key=value]... [--eps E] [--seed S]
 * Output, one item a line:
 *   scene NAME / n N / m M / nz NZ / nx NX / C c / D d / P0 p
 *   size K d_K            (n lines)
 *   B NU MU b             (n x n lines)
 *   state NAME T          then ncells x m lines "cell nu y f" */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "numerics/kt.h"
#include "scene/scene.h"
#include "simulate.h"

/* splitmix64 (Steele, Lea, Flood 2014); the state is the caller's */
static uint64_t splitmix64(uint64_t *s) {
  uint64_t z = (*s += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

/* uniform in (0, 1] */
static double uniform(uint64_t *s) { return ((double)(splitmix64(s) >> 11) + 1) * 0x1.0p-53; }

static int dump_state(sc_operator *op, const char *name, double t, const double *y, double *f) {
  const int m = sc_operator_m(op);
  const long size = sc_operator_size(op);
  const int rc = sc_operator_rhs(op, t, y, f, SC_PART_ALL);
  if (rc) {
    fprintf(stderr, "rhs_dump: the right-hand side at state '%s' failed: %s\n", name, op->failure);
    return -1;
  }
  printf("state %s %.17g\n", name, t);
  for (long k = 0; k < size; k++) printf("%ld %ld %.17g %.17g\n", k / m, k % m, y[k], f[k]);
  return 0;
}

int main(int argc, char **argv) {
  const char *path = NULL;
  const char **sets = calloc((size_t)argc, sizeof *sets);
  size_t nsets = 0;
  double eps = 0.5;
  uint64_t seed = 14;
  if (!sets) return 1;
  for (int a = 1; a < argc; a++) {
    if (!strcmp(argv[a], "--set") && a + 1 < argc) sets[nsets++] = argv[++a];
    else if (!strcmp(argv[a], "--eps") && a + 1 < argc) eps = atof(argv[++a]);
    else if (!strcmp(argv[a], "--seed") && a + 1 < argc) seed = strtoull(argv[++a], NULL, 10);
    else if (!path && argv[a][0] != '-') path = argv[a];
    else {
      fprintf(stderr, "usage: rhs_dump SCENE.yaml [--set key=value]... [--eps E] [--seed S]\n");
      free(sets);
      return 2;
    }
  }
  if (!path || !(eps >= 0 && eps <= 1)) {
    fprintf(stderr, "rhs_dump: %s\n", path ? "--eps must be in [0, 1]" : "a scene file is needed");
    free(sets);
    return 2;
  }
  char err[2048];
  sc_scene *scene = NULL;
  if (sc_scene_load(path, sets, nsets, &scene, err, sizeof err)) {
    fprintf(stderr, "%s\n", err);
    free(sets);
    return 2;
  }
  free(sets);
  const sc_config *c = sc_scene_config(scene);
  sc_operator op;
  if (sc_operator_init(&op, c)) {
    fprintf(stderr, "rhs_dump: %s: out of memory building the operator\n", path);
    sc_scene_free(&scene);
    return 1;
  }
  const int n = c->n, m = sc_operator_m(&op);
  const size_t size = (size_t)sc_operator_size(&op);
  double *y = malloc(size * sizeof *y), *f = malloc(size * sizeof *f), *q = malloc((size_t)n * sizeof *q);
  int rc = 1;
  if (!y || !f || !q) {
    fprintf(stderr, "rhs_dump: out of memory\n");
    goto done;
  }
  printf("scene %s\nn %d\nm %d\nnz %d\nnx %d\nC %.17g\nD %.17g\nP0 %.17g\n", c->name, n, m, c->nz, c->nx, c->C, c->D,
         c->P0);
  for (int k = 0; k < n; k++) printf("size %d %.17g\n", k, c->sizes ? c->sizes[k] : NAN);
  for (int k = 0; k < n * n; k++) printf("B %d %d %.17g\n", k / n, k % n, c->B[k]);
  sc_initial_state(&op, c, y);
  if (dump_state(&op, "y0", 0, y, f)) goto done;
  /* mixed: (1 - eps) y0 + eps q, q ~ Dirichlet(1) over all n species per cell */
  uint64_t rng = seed;
  for (long i = 0; i < sc_operator_cells(&op); i++) {
    double s = 0;
    for (int k = 0; k < n; k++) s += q[k] = -log(uniform(&rng));
    for (int k = 0; k < m; k++) y[(size_t)i * m + k] = (1 - eps) * y[(size_t)i * m + k] + eps * q[k] / s;
  }
  if (dump_state(&op, "mixed", 0.125, y, f)) goto done;
  sc_initial_state(&op, c, y);
  for (long i = 0; i < sc_operator_cells(&op); i++) {
    const double pi = 3.14159265358979323846, z = ((double)(i % c->nz) + 0.5) / c->nz;
    double s = 0;
    for (int k = 0; k < n; k++) s += q[k] = 1 + 0.5 * sin(2 * pi * (k + 1) * z);
    for (int k = 0; k < m; k++) y[(size_t)i * m + k] = (1 - eps) * y[(size_t)i * m + k] + eps * q[k] / s;
  }
  if (dump_state(&op, "smooth", 0.25, y, f)) goto done;
  rc = 0;
done:
  free(y);
  free(f);
  free(q);
  sc_operator_free(&op);
  sc_scene_free(&scene);
  return rc;
}
