/* Invariants of model.md section 8 and the order (in)dependence of the two
 * pressure forms (section 3):
 *  - total form: permuting the species permutes the output (<= 1e-12);
 *  - sum phi = 1 in every cell (<= 1e-13) and per-species mass (<= 1e-12
 *    relative) over the 2400-step 10-species default run, heun and erk;
 *  - thesis form: the same permutation changes the result; measured, printed;
 *  - B from sizes equals the same run with B given explicitly (thesis 4.3
 *    bi- and tri-disperse cases);
 *  - the right-hand side does not depend on the z-sweep's block size. */
#include <stdlib.h>
#include <string.h>

#include "support.h"

static const char *five =
    "name: five\n"
    "species: {sizes: [1.0, 1.3, 1.6, 1.15, 1.9]}\n"
    "params: {C: 2, D: 0.1, P0: 0.5}\n"
    "grid: {nz: 16}\n"
    "initial: {layers: [{top: 0.25, phi: [0.1, 0.2, 0.3, 0.15, 0.25]}, {top: 0.6, phi: [0.4, 0.05, 0.05, 0.3, 0.2]},"
    " {top: 1, phi: [0.05, 0.35, 0.2, 0.1, 0.3]}]}\n"
    "time: {t_end: 1}\n"
    "solver: {method: heun, dt: 0.001}\n";

/* the same scene with the species listed in the order perm */
static const char *five_perm =
    "name: five\n"
    "species: {sizes: [1.9, 1.6, 1.0, 1.15, 1.3]}\n"
    "params: {C: 2, D: 0.1, P0: 0.5}\n"
    "grid: {nz: 16}\n"
    "initial: {layers: [{top: 0.25, phi: [0.25, 0.3, 0.1, 0.15, 0.2]}, {top: 0.6, phi: [0.2, 0.05, 0.4, 0.3, 0.05]},"
    " {top: 1, phi: [0.3, 0.2, 0.05, 0.1, 0.35]}]}\n"
    "time: {t_end: 1}\n"
    "solver: {method: heun, dt: 0.001}\n";
static const int perm[5] = {4, 2, 0, 3, 1}; /* permuted species k is original perm[k] */

static double permuted_diff(const char *form, const char *speed) {
  char a[64], b[64];
  snprintf(a, sizeof a, "flux.pressure=%s", form);
  snprintf(b, sizeof b, "solver.local_speed=%s", speed);
  const char *sets[] = {a, b};
  sc_scene *s1 = t_scene(five, sets, 2), *s2 = t_scene(five_perm, sets, 2);
  double *p1 = t_run(s1, NULL, NULL), *p2 = t_run(s2, NULL, NULL);
  for (int j = 0; j < 16 * 5; j++)
    EXPECT(p1[j] >= -1e-9 && p1[j] <= 1 + 1e-9 && p2[j] >= -1e-9 && p2[j] <= 1 + 1e-9,
           "%s form: fraction out of [0,1]: %.17g / %.17g", form, p1[j], p2[j]);
  double d = 0;
  for (int i = 0; i < 16; i++)
    for (int k = 0; k < 5; k++) d = fmax(d, fabs(p2[i * 5 + k] - p1[i * 5 + perm[k]]));
  free(p1);
  free(p2);
  sc_scene_free(&s1);
  sc_scene_free(&s2);
  return d;
}

static void conservation(const char *method) {
  char a[64];
  snprintf(a, sizeof a, "solver.method=%s", method);
  const char *sets[] = {a, "solver.rtol=1e-8", "solver.atol=1e-11"};
  char err[1024];
  sc_scene *s = NULL;
  EXPECT(sc_scene_load(NULL, sets, 3, &s, err, sizeof err) == 0, "%s", err);
  const sc_config *c = sc_scene_config(s);
  double *p = t_run(s, NULL, NULL);
  double sum_err = 0, drift = 0;
  for (int i = 0; i < c->nz; i++) {
    double sum = 0;
    for (int k = 0; k < c->n; k++) sum += p[i * c->n + k];
    sum_err = fmax(sum_err, fabs(sum - 1));
  }
  for (int k = 0; k < c->n; k++) {
    double m0 = 0, m1 = 0;
    for (int i = 0; i < c->nz; i++) {
      m0 += c->phi0[i * c->n + k];
      m1 += p[i * c->n + k];
    }
    drift = fmax(drift, fabs(m1 - m0) / m0);
  }
  printf("default 10-species scene, %s to t = %g: max |sum phi - 1| %.3g, max relative mass drift %.3g\n", method,
         c->t_end, sum_err, drift);
  EXPECT(sum_err <= 1e-13, "sum phi - 1 = %.3g", sum_err);
  EXPECT(drift <= 1e-12, "mass drift %.3g", drift);
  /* the run did something: the largest species (s10) has moved up, the dust (s1) down */
  const double *top = p + (c->nz - 1) * c->n;
  EXPECT(top[9] > p[9] + 0.03, "largest species top %.3g bottom %.3g", top[9], p[9]);
  EXPECT(p[0] > top[0] + 0.03, "dust top %.3g bottom %.3g", top[0], p[0]);
  free(p);
  sc_scene_free(&s);
}

static double explicit_vs_sizes(const char *by_sizes, const char *by_B) {
  sc_scene *s1 = t_scene(by_sizes, NULL, 0), *s2 = t_scene(by_B, NULL, 0);
  const sc_config *c = sc_scene_config(s1);
  double *p1 = t_run(s1, NULL, NULL), *p2 = t_run(s2, NULL, NULL);
  const double d = t_maxdiff(p1, p2, (size_t)c->nz * c->n);
  free(p1);
  free(p2);
  sc_scene_free(&s1);
  sc_scene_free(&s2);
  return d;
}

/* The operator's z-sweep goes in blocks (kt.c); the right-hand side must not
 * depend on their size, bit for bit: one cell per block (every face carried
 * over), odd sizes, one whole column, several columns per block. 2D with
 * x-transport and shear-rate B, four species, diffusion and pressure. */
static const char *blocks_scene =
    "name: blocks\n"
    "species: {sizes: [1.0, 1.3, 1.6, 1.15], B: [[0, -0.3, -0.5, -0.1], [0.3, 0, -0.2, 0.15], [0.5, 0.2, 0, 0.4],"
    " [0.1, -0.15, -0.4, 0]]}\n"
    "flux: {shear_rate_B: {B0: 0.3}}\n"
    "params: {C: 2, D: 0.3, P0: 0.5}\n"
    "grid: {nz: 37, nx: 5, lx: 2}\n"
    "velocity: {profile: cyclic, U: 0.3, T: 1}\n"
    "initial: {layers: [{top: 0.3, phi: [0.1, 0.2, 0.3, 0.4]}, {top: 0.6, phi: [0.4, 0.05, 0.25, 0.3]},"
    " {top: 1, phi: [0.05, 0.35, 0.2, 0.4]}]}\n"
    "time: {t_end: 1}\n"
    "solver: {method: heun, dt: 1e-4}\n";

static void block_independence(const char *form, const char *nz) {
  char fset[64], zset[64];
  snprintf(fset, sizeof fset, "flux.pressure=%s", form);
  snprintf(zset, sizeof zset, "grid.nz=%s", nz);
  const char *sets[] = {fset, zset};
  sc_scene *s = t_scene(blocks_scene, sets, 2);
  const sc_config *c = sc_scene_config(s);
  sc_operator op;
  EXPECT(sc_operator_init(&op, c) == 0, "operator");
  const int m = op.phys.m;
  const long neq = sc_operator_size(&op);
  double *y = malloc((size_t)neq * sizeof *y), *ref = malloc(3 * (size_t)neq * sizeof *ref);
  double *f = malloc((size_t)neq * sizeof *f);
  for (long q = 0; q < c->ncells; q++)
    for (int k = 0; k < m; k++) y[q * m + k] = c->phi0[q * c->n + k] * (1 + 0.1 * sin(1.7 * (double)q + k));
  const int parts[3] = {SC_PART_ALL, SC_PART_EXPLICIT, SC_PART_IMPLICIT};
  for (int p = 0; p < 3; p++) EXPECT(sc_operator_rhs(&op, 0.3, y, ref + p * neq, parts[p]) == 0, "rhs");
  const int sizes[] = {1, 2, 5, 36, c->nz, c->nz + 1, 2 * c->nz, 3 * c->nz + 7, 1000};
  int same = 0, tried = 0;
  for (size_t b = 0; b < sizeof sizes / sizeof sizes[0]; b++) {
    EXPECT(sc_operator_set_zblock(&op, sizes[b]) == 0, "blocks of %d", sizes[b]);
    for (int p = 0; p < 3; p++) {
      EXPECT(sc_operator_rhs(&op, 0.3, y, f, parts[p]) == 0, "rhs");
      const int eq = memcmp(f, ref + p * neq, (size_t)neq * sizeof *f) == 0;
      EXPECT(eq, "%s form, nz %s, blocks of %d cells, parts %d: max difference %.3g", form, nz, sizes[b], parts[p],
             t_maxdiff(f, ref + p * neq, (size_t)neq));
      same += eq, tried++;
    }
  }
  printf("%s form, nz %s x nx %d: the right-hand side with z-blocks of 1 .. 1000 cells is bit-identical in %d of %d\n",
         form, nz, c->nx, same, tried);
  free(y), free(ref), free(f);
  sc_operator_free(&op);
  sc_scene_free(&s);
}

#define PARITY_TAIL "params: {C: 2, D: 0.2, P0: 0.5}\ngrid: {nz: 20}\ntime: {t_end: 5}\nsolver: {method: heun, dt: 0.001}\n"

int main(void) {
  const char *speeds[] = {"eigen", "gershgorin", "field"};
  for (int k = 0; k < 3; k++) {
    const double dt = permuted_diff("total", speeds[k]);
    printf("total form, %s speed: species permutation changes the result by %.3g\n", speeds[k], dt);
    EXPECT(dt <= 1e-12, "total form is order dependent: %.3g", dt);
  }
  const double dth = permuted_diff("thesis", "eigen");
  printf("thesis form: species permutation changes the result by %.3g (the order dependence of thesis 4.5)\n", dth);
  EXPECT(dth > 1e-4, "the thesis form should depend on the species order, got %.3g", dth);
  const double doff = permuted_diff("off", "eigen");
  EXPECT(doff <= 1e-12, "off form is order dependent: %.3g", doff);

  block_independence("total", "37");
  block_independence("thesis", "37");
  block_independence("total", "3");
  block_independence("thesis", "2500");

  conservation("heun");
  conservation("erk");

  const double d2 = explicit_vs_sizes(
      "name: bi\nspecies: {sizes: [1.5, 1.0]}\ninitial: {phi: [0.5, 0.5]}\n" PARITY_TAIL,
      "name: bi\nspecies: {sizes: [1.5, 1.0], B: [[0, 0.625], [-0.625, 0]]}\ninitial: {phi: [0.5, 0.5]}\n" PARITY_TAIL);
  const double d3 = explicit_vs_sizes(
      "name: tri\nspecies: {sizes: [1.5, 1.2, 1.0]}\ninitial: {phi: [0.3333333333333333, 0.3333333333333333, 0.3333333333333334]}\n" PARITY_TAIL,
      "name: tri\nspecies: {sizes: [1.5, 1.2, 1.0], B: [[0, 0.378125, 0.625], [-0.378125, 0, 0.3136], [-0.625, -0.3136, 0]]}\n"
      "initial: {phi: [0.3333333333333333, 0.3333333333333333, 0.3333333333333334]}\n" PARITY_TAIL);
  printf("thesis 4.3 parity scenes, B from sizes vs explicit B over 5000 steps: bi %.3g, tri %.3g\n", d2, d3);
  EXPECT(d2 <= 1e-13, "bi-disperse %.3g", d2);
  EXPECT(d3 <= 1e-12, "tri-disperse %.3g", d3);
  return t_finish("test_invariants");
}
