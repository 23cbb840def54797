/* What a run is built from, before its time loop: the operator of the
 * terms the scene enables, the ODE the integrators see, the evolved initial
 * state, and the pre-flight checks (heun's explicit stability limit). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "simulate.h"

void sc_integrator_config_from(const sc_config *c, sc_integrator_config *icfg) {
  *icfg = (sc_integrator_config){
      .method = c->method,
      .dt = c->dt,
      .rtol = c->rtol,
      .atol = c->atol,
      .erk_table = c->erk_table,
      .imex_table = c->imex_table,
      .max_order = c->bdf_max_order,
      .predictor = c->predictor,
      .lsetup_frequency = c->lsetup_frequency,
      .jacobian_frequency = c->jacobian_frequency,
      .adaptivity = c->adaptivity,
      .adaptivity_order = c->adaptivity_order,
      .max_growth = c->max_growth,
      .step_hold = c->step_hold,
      .error_bias = c->error_bias,
      .safety = c->safety,
      .max_efail_growth = c->max_efail_growth,
      .max_cfail_growth = c->max_cfail_growth,
      .max_newton_iters = c->max_newton_iters,
      .newton_conv_coef = c->newton_conv_coef,
      .max_steps = c->max_steps,
  };
}

static int ode_full(double t, const double *y, double *ydot, void *ctx) {
  return sc_operator_rhs(ctx, t, y, ydot, SC_PART_ALL);
}
static int ode_explicit(double t, const double *y, double *ydot, void *ctx) {
  return sc_operator_rhs(ctx, t, y, ydot, SC_PART_EXPLICIT);
}
static int ode_explicit_z(double t, const double *y, double *ydot, void *ctx) {
  return sc_operator_rhs(ctx, t, y, ydot, SC_PART_EXPLICIT | SC_PART_NO_X);
}
static int ode_implicit(double t, const double *y, double *ydot, void *ctx) {
  return sc_operator_rhs(ctx, t, y, ydot, SC_PART_IMPLICIT);
}
static double ode_diffusive_step(const double *y, void *ctx) { return sc_operator_diffusive_step(ctx, y); }
static int ode_jacobian(double t, const double *y, int w, double *blocks, void *ctx) {
  return sc_operator_implicit_jacobian(ctx, t, y, w, blocks);
}


void sc_ode_from_operator(sc_operator *op, sc_ode *ode) {
  const int implicit = op->ndiffusive > 0;
  *ode = (sc_ode){
      .ncells = (int)sc_operator_cells(op),
      .m = op->phys.m,
      .full = ode_full,
      .explicit_part = ode_explicit,
      .jacobian_explicit_part = op->has_x ? ode_explicit_z : ode_explicit,
      .implicit_part = implicit ? ode_implicit : NULL,
      .implicit_jacobian = implicit ? ode_jacobian : NULL,
      .diffusive_step = implicit ? ode_diffusive_step : NULL,
      .ctx = op,
  };
}

void sc_initial_state(const sc_operator *op, const sc_config *c, double *y0) {
  const int m = op->phys.m;
  for (long i = 0; i < c->ncells; i++)
    for (int k = 0; k < m; k++) y0[(size_t)i * m + k] = c->phi0[(size_t)i * c->n + k];
}

/* both act at once: 1/limit = 1/diffusion + 1/convection. Where the
 * state's own speeds are all zero (a uniform bi-disperse mixture sits at the
 * flux's maximum) they say nothing about the states to come: then the
 * convective part comes from the speed bound over the whole simplex. */
static double heun_limit(sc_operator *op, const sc_config *c, const double *y0, double *ldiff, double *lconv,
                         int *bound_used) {
  sc_operator_worst_bscale(op, c->bscale_max); /* shear-rate B: its largest factor over the run */
  sc_operator_explicit_limits(op, y0, ldiff, lconv);
  *bound_used = *lconv == HUGE_VAL;
  if (*bound_used) *lconv = sc_operator_convective_step_bound(op, c->shear_rate_B ? c->bscale_max : 1) / 2;
  return 1 / (1 / *ldiff + 1 / *lconv);
}

double sc_scene_heun_limit(const sc_config *c, double *ldiff, double *lconv) {
  sc_operator op;
  if (sc_operator_init(&op, c)) return -1;
  double *y0 = malloc((size_t)sc_operator_size(&op) * sizeof *y0);
  double limit = -1;
  if (y0) {
    sc_initial_state(&op, c, y0);
    int bound_used;
    limit = heun_limit(&op, c, y0, ldiff, lconv, &bound_used);
  }
  free(y0);
  sc_operator_free(&op);
  return limit;
}

double sc_scene_heun_bound(const sc_config *c, double *ldiff, double *lconv) {
  sc_operator op;
  if (sc_operator_init(&op, c)) return -1;
  const double limit = sc_operator_explicit_bound(&op, c->shear_rate_B ? c->bscale_max : 1, ldiff, lconv);
  sc_operator_free(&op);
  return limit;
}

/* Heun's explicit stability limit against its dt, on the initial state;
 * other methods pass. A scene error (file:line:col) or SC_OK. */
static sc_status preflight(const sc_scene *scene, sc_operator *op, const double *y0, double *heun_limit_out, char *err,
                           size_t errlen) {
  const sc_config *c = sc_scene_config(scene);
  *heun_limit_out = HUGE_VAL;
  if (c->method != SC_METHOD_HEUN) return SC_OK;
  if (c->dt_auto)
    return sc_scene_error_at(scene, "solver.dt", err, errlen, "solver.dt: auto is resolved before a run (sc_scene_resolve_dt)");
  double ldiff, lconv;
  int setup_bound_used;
  const double limit = heun_limit(op, c, y0, &ldiff, &lconv, &setup_bound_used);
  *heun_limit_out = limit;
  if (isnan(limit))
    return sc_scene_error_at(scene, "species", err, errlen,
                             "the local speed cannot be computed on the initial state (LAPACK dgeev failed, its module segcrush_lapack.so "
                             "could not be loaded, or a value is "
                             "not finite); check the sizes, the law and B");
  if (c->dt <= limit) return SC_OK;
  const int diffusive = ldiff < lconv;
  return sc_scene_error_at(scene, "solver.dt", err, errlen,
                           "dt = %g exceeds the explicit %s limit %.3g of heun at P0 = %g, nz = %d (estimated on the "
                           "initial state: diffusion %.3g, convection %.3g%s); use a dt below it, or solver.method: %s",
                           c->dt, diffusive ? "diffusion" : "convective", limit, c->P0, c->nz, ldiff, lconv,
                           setup_bound_used ? ", from the speed bound over all states, as the initial one's are zero" : "",
                           diffusive ? "imex" : "erk");
}

sc_status sc_setup_init(sc_setup *setup, const sc_scene *scene, char *err, size_t errlen) {
  const sc_config *c = sc_scene_config(scene);
  *setup = (sc_setup){.cfg = c, .heun_limit = HUGE_VAL};
  if (sc_operator_init(&setup->op, c)) {
    snprintf(err, errlen, "out of memory setting up the operator");
    return SC_ERR_RUN;
  }
  setup->have_op = 1;
  setup->y0 = malloc((size_t)sc_operator_size(&setup->op) * sizeof *setup->y0);
  if (!setup->y0) {
    snprintf(err, errlen, "out of memory");
    return SC_ERR_RUN;
  }
  sc_initial_state(&setup->op, c, setup->y0);
  return preflight(scene, &setup->op, setup->y0, &setup->heun_limit, err, errlen);
}

void sc_setup_free(sc_setup *setup) {
  if (setup->have_op) sc_operator_free(&setup->op);
  setup->have_op = 0;
  free(setup->y0);
  setup->y0 = NULL;
}

sc_status sc_scene_check(const sc_scene *scene, double *limit, char *err, size_t errlen) {
  sc_setup setup;
  const sc_status st = sc_setup_init(&setup, scene, err, errlen);
  *limit = setup.heun_limit;
  sc_setup_free(&setup);
  return st;
}

