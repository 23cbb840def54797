/* Convergence order of each IMEX ARK pair at fixed steps.
 *
 * The Kurganov-Tadmor convective part is not smooth in time: the minmod
 * limiter switches branch and the local speed takes a max, so on a real
 * segregation run the observed order falls to about 2-2.5 for every pair
 * (printed here for the record, not asserted). The nominal orders are
 * measured on smooth cases:
 *  (a) the model's stiff nonlinear implicit part alone (diffusion and
 *      total-form pressure diffusion with B_LS = 0.3, so f = phi (1 + B phi)
 *      is nonlinear), the explicit part set to zero: the DIRK tables and
 *      the Newton path;
 *  (b) the same implicit part with a smooth explicit breakage-like exchange
 *      S_large = -k phi_L (1 + phi_L), S_small = -S_large (sum S = 0) in
 *      place of the convective part: the explicit tables and their coupling.
 * Bi-disperse, C = 2, D = 0.05, P0 = 0 (overburden 1 - z), nz = 20,
 * t in [0, 0.2], from phi_L = 0.1 + 0.25 z^2; 5 to 80 fixed steps, error at
 * t = 0.2 against ARK5(4)8L at 1280 steps; the order is read from the finest
 * pair whose errors stay above 1e-10, clear of the Newton tolerance. */
#include <stdlib.h>
#include <string.h>

#include "simulate.h"
#include "support.h"

static const char *scene_text =
    "name: order\n"
    "species: {sizes: [1.5, 1.0]}\n"
    "params: {C: 2, D: 0.05, P0: 0}\n"
    "grid: {nz: 20}\n"
    "initial: {phi: [0.5, 0.5]}\n"
    "time: {t_end: 0.2}\n"
    "solver: {method: imex, rtol: 1e-12, atol: 1e-14}\n";

/* (a): no explicit part */
static int no_explicit(double t, const double *y, double *ydot, void *ctx) {
  const sc_operator *op = ctx;
  (void)t, (void)y;
  memset(ydot, 0, (size_t)op->nz * 2 * sizeof *ydot);
  return 0;
}

/* (b): the smooth explicit exchange instead of the convective part */
static int exchange(double t, const double *y, double *ydot, void *ctx) {
  const sc_operator *op = ctx;
  (void)t;
  for (int i = 0; i < op->nz; i++) {
    const double s = -3.0 * y[2 * i] * (1 + y[2 * i]);
    ydot[2 * i] = s;
    ydot[2 * i + 1] = -s;
  }
  return 0;
}

enum { CONVECTIVE, EXCHANGE, NONE }; /* the explicit part */

static double *run_fixed(sc_scene *s, const char *table, long nsteps, int explicit_part) {
  const sc_config *c = sc_scene_config(s);
  sc_operator op;
  sc_operator_init(&op, c);
  const long neq = sc_operator_size(&op);
  double *y0 = malloc((size_t)neq * sizeof *y0), *out = malloc((size_t)neq * sizeof *out);
  memcpy(y0, c->phi0, (size_t)neq * sizeof *y0); /* total form: all n evolved */
  sc_integrator_config icfg;
  sc_integrator_config_from(c, &icfg);
  icfg.imex_table = table;
  icfg.fixed_step = 1;
  icfg.dt = c->t_end / (double)nsteps;
  icfg.max_newton_iters = 10; /* at fixed steps Newton cannot fall back on a smaller step */
  sc_ode ode;
  sc_ode_from_operator(&op, &ode);
  if (explicit_part == EXCHANGE) ode.explicit_part = exchange;
  if (explicit_part == NONE) ode.explicit_part = no_explicit;
  sc_integrator *it = NULL;
  char err[1024];
  if (sc_integrator_create(&icfg, &ode, 0, y0, &it, err, sizeof err) ||
      sc_integrator_advance(it, c->t_end, NULL, NULL, err, sizeof err)) {
    fprintf(stderr, "FAIL: %s with %ld steps: %s\n", table, nsteps, err);
    exit(1);
  }
  memcpy(out, sc_integrator_state(it), (size_t)neq * sizeof *out);
  sc_integrator_free(&it);
  sc_operator_free(&op);
  free(y0);
  return out;
}

static void orders(const char *label, const char *const *sets, size_t nsets, int explicit_part, int assert) {
  sc_scene *s = t_scene(scene_text, sets, nsets);
  sc_config *c = &s->cfg;
  for (int i = 0; i < c->nz; i++) {
    const double z = (i + 0.5) / c->nz;
    c->phi0[2 * i] = 0.1 + 0.25 * z * z;
    c->phi0[2 * i + 1] = 1 - c->phi0[2 * i];
  }
  const size_t neq = (size_t)c->nz * 2;
  const long steps[5] = {5, 10, 20, 40, 80};
  double *ref = run_fixed(s, "ark548", 16 * steps[4], explicit_part);
  const char *tables[3] = {"ark324", "ark436", "ark548"};
  const int nominal[3] = {3, 4, 5};
  for (int k = 0; k < 3; k++) {
    double err[5], ord[4];
    for (int j = 0; j < 5; j++) {
      double *y = run_fixed(s, tables[k], steps[j], explicit_part);
      err[j] = t_maxdiff(y, ref, neq);
      free(y);
    }
    for (int j = 0; j < 4; j++) ord[j] = log2(err[j] / err[j + 1]);
    printf("%s, %s: errors %.2e %.2e %.2e %.2e %.2e at 5..80 steps; observed orders %.2f %.2f %.2f %.2f (nominal %d)\n",
           label, tables[k], err[0], err[1], err[2], err[3], err[4], ord[0], ord[1], ord[2], ord[3], nominal[k]);
    if (!assert) continue;
    /* the finest pair whose errors stand clear of the Newton tolerance (1e-12) */
    int j = 3;
    while (j > 0 && err[j + 1] < 1e-10) j--;
    EXPECT(fabs(ord[j] - nominal[k]) <= 0.3, "%s, %s: observed order %.2f (steps %ld -> %ld), nominal %d", label,
           tables[k], ord[j], steps[j], steps[j + 1], nominal[k]);
  }
  free(ref);
  sc_scene_free(&s);
}

int main(void) {
  const char *mild_b[] = {"species.B=[[0, 0.3], [-0.3, 0]]"};
  orders("(a) implicit part alone", mild_b, 1, NONE, 1);
  orders("(b) implicit part + smooth explicit exchange", mild_b, 1, EXCHANGE, 1);
  orders("segregation (limiter, not smooth)", NULL, 0, CONVECTIVE, 0);
  return t_finish("test_ark_order");
}
