/* Convergence order of each IMEX ARK pair at fixed steps.
 *
 * The Kurganov-Tadmor convective part is not smooth in time: the minmod
 * limiter switches branch and the local speed takes a max, so on a real
 * segregation run the observed order falls to about 2-2.5 for every pair
 * (printed here for the record, not asserted). The nominal orders are
 * measured on smooth cases:
 *  (a) the model's stiff nonlinear implicit part alone (diffusion and
 *      total-form pressure diffusion, B = 0 so the convective part vanishes),
 *      which exercises the DIRK tables;
 *  (b) the same implicit part with a smooth explicit breakage-like exchange
 *      S_large = -k phi_L (1 + phi_L), S_small = -S_large (sum S = 0), which
 *      exercises the explicit tables and their coupling.
 * Bi-disperse, C = 2, D = 0.05, P0 = 0 (overburden 1 - z), nz = 20,
 * t in [0, 0.2], from phi_L = 0.1 + 0.25 z^2; error at
 * t = 0.2 against ARK5(4)8L at 1/16 of the finest step. */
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
    "solver: {method: imex, rtol: 1e-10, atol: 1e-12}\n";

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

static double *run_fixed(sc_scene *s, const char *table, long nsteps, int smooth_explicit) {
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
  if (smooth_explicit) ode.explicit_part = exchange;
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

static void orders(const char *label, const char *const *sets, size_t nsets, int smooth_explicit, int assert) {
  sc_scene *s = t_scene(scene_text, sets, nsets);
  sc_config *c = &s->cfg;
  for (int i = 0; i < c->nz; i++) {
    const double z = (i + 0.5) / c->nz;
    c->phi0[2 * i] = 0.1 + 0.25 * z * z;
    c->phi0[2 * i + 1] = 1 - c->phi0[2 * i];
  }
  const size_t neq = (size_t)c->nz * 2;
  const long steps[4] = {10, 20, 40, 80};
  double *ref = run_fixed(s, "ark548", 16 * steps[3], smooth_explicit);
  const char *tables[3] = {"ark324", "ark436", "ark548"};
  const int nominal[3] = {3, 4, 5};
  for (int k = 0; k < 3; k++) {
    double err[4];
    for (int j = 0; j < 4; j++) {
      double *y = run_fixed(s, tables[k], steps[j], smooth_explicit);
      err[j] = t_maxdiff(y, ref, neq);
      free(y);
    }
    const double o1 = log2(err[0] / err[1]), o2 = log2(err[1] / err[2]), o3 = log2(err[2] / err[3]);
    printf("%s, %s: errors %.3e %.3e %.3e %.3e at 10..80 steps; observed orders %.2f %.2f %.2f (nominal %d)\n", label,
           tables[k], err[0], err[1], err[2], err[3], o1, o2, o3, nominal[k]);
    if (!assert) continue;
    /* the finest pair whose errors stand clear of round-off */
    const double order = err[3] > 1e-12 ? o3 : o2;
    EXPECT(fabs(order - nominal[k]) <= 0.3, "%s, %s: observed order %.2f, nominal %d", label, tables[k], order,
           nominal[k]);
  }
  free(ref);
  sc_scene_free(&s);
}

int main(void) {
  const char *no_segregation[] = {"species.B=[[0, 0], [0, 0]]"};
  orders("(a) implicit part alone", no_segregation, 1, 0, 1);
  orders("(b) implicit part + smooth explicit exchange", no_segregation, 1, 1, 1);
  orders("segregation (limiter, not smooth)", NULL, 0, 0, 0);
  return t_finish("test_ark_order");
}
