/* KLU on imex's Newton matrix I - gamma J (J: the analytic implicit
 * Jacobian through the public sc_system_* API, at the scene's initial state
 * after a few explicit steps, so that every block is populated), in the
 * settings KLU offers: BTF on or off, ordering (AMD, COLAMD, natural),
 * scaling (none, sum, max), 32- or 64-bit indices (klu_* or klu_l_*, the
 * latter what SUNDIALS' wrapper calls). For each: the entries of L and U, a
 * full factorisation, a refactorisation on the same pattern (what a Newton
 * matrix update costs) and a solve, each the best of many.
 *   klu_newton SCENE.yaml [gamma]
 * Times depend on the machine's load (docs/performance.md). */
#define _POSIX_C_SOURCE 199309L /* clock_gettime */
#include <klu.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "segcrush/segcrush.h"

static double now(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

typedef struct csc {
  long n, nnz;
  long *p, *i;
  int *p32, *i32;
  double *x;
} csc;

#define BEST(expr, reps, out)                 \
  do {                                        \
    out = INFINITY;                           \
    for (int r_ = 0; r_ < (reps); r_++) {     \
      const double t0_ = now();               \
      expr;                                   \
      out = fmin(out, now() - t0_);           \
    }                                         \
  } while (0)

static void run64(const csc *A, const double *b, double *x, int btf, int ordering, int scale, const char *oname) {
  klu_l_common c;
  klu_l_defaults(&c);
  c.btf = btf;
  c.ordering = ordering == 2 ? 2 : ordering; /* 2 with no given permutation: natural */
  c.scale = scale;
  klu_l_symbolic *S = ordering == 2 ? klu_l_analyze_given(A->n, A->p, A->i, NULL, NULL, &c)
                                    : klu_l_analyze(A->n, A->p, A->i, &c);
  klu_l_numeric *N = klu_l_factor(A->p, A->i, A->x, S, &c);
  if (!S || !N) {
    printf("64-bit %s btf %d scale %d: failed (status %ld)\n", oname, btf, scale, (long)c.status);
    return;
  }
  double tf, trf, ts;
  BEST(klu_l_free_numeric(&N, &c); N = klu_l_factor(A->p, A->i, A->x, S, &c), 10, tf);
  BEST(klu_l_refactor(A->p, A->i, A->x, S, N, &c), 30, trf);
  BEST(memcpy(x, b, (size_t)A->n * sizeof *x); klu_l_solve(S, N, A->n, 1, x, &c), 200, ts);
  printf("64-bit %-7s btf %d scale %d: L %7ld U %7ld blocks %3ld  factor %7.1f us  refactor %7.1f us  solve %6.1f us\n",
         oname, btf, scale, (long)N->lnz, (long)N->unz, (long)S->nblocks, 1e6 * tf, 1e6 * trf, 1e6 * ts);
  klu_l_free_numeric(&N, &c);
  klu_l_free_symbolic(&S, &c);
}

static void run32(const csc *A, const double *b, double *x, int btf, int ordering, int scale, const char *oname) {
  klu_common c;
  klu_defaults(&c);
  c.btf = btf;
  c.ordering = ordering;
  c.scale = scale;
  const int n = (int)A->n;
  klu_symbolic *S = ordering == 2 ? klu_analyze_given(n, A->p32, A->i32, NULL, NULL, &c)
                                  : klu_analyze(n, A->p32, A->i32, &c);
  klu_numeric *N = klu_factor(A->p32, A->i32, A->x, S, &c);
  if (!S || !N) {
    printf("32-bit %s btf %d scale %d: failed (status %d)\n", oname, btf, scale, c.status);
    return;
  }
  double tf, trf, ts;
  BEST(klu_free_numeric(&N, &c); N = klu_factor(A->p32, A->i32, A->x, S, &c), 10, tf);
  BEST(klu_refactor(A->p32, A->i32, A->x, S, N, &c), 30, trf);
  BEST(memcpy(x, b, (size_t)A->n * sizeof *x); klu_solve(S, N, n, 1, x, &c), 200, ts);
  printf("32-bit %-7s btf %d scale %d: L %7d U %7d blocks %3d  factor %7.1f us  refactor %7.1f us  solve %6.1f us\n",
         oname, btf, scale, N->lnz, N->unz, S->nblocks, 1e6 * tf, 1e6 * trf, 1e6 * ts);
  klu_free_numeric(&N, &c);
  klu_free_symbolic(&S, &c);
}

int main(int argc, char **argv) {
  if (argc < 2) {
    fprintf(stderr, "usage: klu_newton SCENE.yaml [gamma]\n");
    return 2;
  }
  const double gamma = argc > 2 ? atof(argv[2]) : 1e-3;
  char err[2048];
  sc_scene *scene = NULL;
  sc_system *sys = NULL;
  if (sc_scene_load(argv[1], NULL, 0, &scene, err, sizeof err) != SC_OK ||
      sc_system_create(scene, &sys, err, sizeof err) != SC_OK) {
    fprintf(stderr, "%s\n", err);
    return 2;
  }
  const long N = sc_system_size(sys), nnz = sc_system_jacobian_nnz(sys);
  double *y = malloc((size_t)N * sizeof *y), *f = malloc((size_t)N * sizeof *f);
  sc_system_initial_state(sys, y);
  /* a short way into the run (forward Euler at a stable step): smooth layers, every block nonzero */
  for (int s = 0; s < 200; s++) {
    if (sc_system_rhs(sys, 0, y, f, SC_RHS_FULL, err, sizeof err)) {
      fprintf(stderr, "%s\n", err);
      return 1;
    }
    for (long k = 0; k < N; k++) y[k] += 1e-8 * f[k];
  }
  long *rp = malloc((size_t)(N + 1) * sizeof *rp), *ci = malloc((size_t)nnz * sizeof *ci);
  double *v = malloc((size_t)nnz * sizeof *v);
  sc_system_jacobian_pattern(sys, rp, ci);
  if (sc_system_implicit_jacobian(sys, 0, y, v, err, sizeof err)) {
    fprintf(stderr, "%s\n", err);
    return 1;
  }
  /* CSR of I - gamma J into CSC (the pattern is structurally symmetric: transpose the values) */
  csc A = {.n = N, .nnz = nnz};
  A.p = calloc((size_t)N + 1, sizeof *A.p);
  A.i = malloc((size_t)nnz * sizeof *A.i);
  A.x = malloc((size_t)nnz * sizeof *A.x);
  A.p32 = malloc((size_t)(N + 1) * sizeof *A.p32);
  A.i32 = malloc((size_t)nnz * sizeof *A.i32);
  for (long q = 0; q < nnz; q++) A.p[ci[q] + 1]++;
  for (long c = 0; c < N; c++) A.p[c + 1] += A.p[c];
  long *next = malloc((size_t)N * sizeof *next);
  memcpy(next, A.p, (size_t)N * sizeof *next);
  for (long r = 0; r < N; r++)
    for (long q = rp[r]; q < rp[r + 1]; q++) {
      const long k = next[ci[q]]++;
      A.i[k] = r;
      A.x[k] = -gamma * v[q] + (ci[q] == r ? 1 : 0);
    }
  for (long k = 0; k <= N; k++) A.p32[k] = (int)A.p[k];
  for (long k = 0; k < nnz; k++) A.i32[k] = (int)A.i[k];
  double *b = malloc((size_t)N * sizeof *b), *x = malloc((size_t)N * sizeof *x);
  for (long k = 0; k < N; k++) b[k] = sin(0.1 * (double)k);
  printf("%s: Newton matrix I - %g J, %ld x %ld, %ld entries\n", sc_scene_name(scene), gamma, N, N, nnz);
  const char *onames[3] = {"AMD", "COLAMD", "natural"};
  for (int o = 0; o < 3; o++)
    for (int btf = 1; btf >= 0; btf--)
      for (int sc = 0; sc <= 2; sc++) run64(&A, b, x, btf, o, sc, onames[o]);
  for (int o = 0; o < 3; o++) run32(&A, b, x, 0, o, 0, onames[o]);
  for (int o = 0; o < 3; o++) run32(&A, b, x, 1, o, 2, onames[o]);
  sc_system_free(&sys);
  sc_scene_free(&scene);
  free(y), free(f), free(rp), free(ci), free(v), free(next), free(b), free(x);
  free(A.p), free(A.i), free(A.x), free(A.p32), free(A.i32);
  return 0;
}
