#include "stepper.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "simulate.h"

/* heun's limit is re-checked on the state as the run goes: the speeds of the
 * states it reaches can exceed those of its start. A step below the
 * convective limit of the speed bound over the whole simplex can only lose
 * stability through the (slowly changing) diffusivity: every 16 steps; a
 * step above it relies on the state's speeds staying small: every step. One
 * check costs about half an RHS evaluation (every 16 steps: some 1.5 %). */
enum { HEUN_RECHECK = 16 };

static void add_stats(sc_integrator_stats *a, const sc_integrator_stats *b) {
  a->steps += b->steps;
  a->error_test_fails += b->error_test_fails;
  a->conv_fails += b->conv_fails;
  a->rhs_explicit += b->rhs_explicit;
  a->rhs_implicit += b->rhs_implicit;
  a->newton_iters += b->newton_iters;
  a->lin_setups += b->lin_setups;
  a->jac_evals += b->jac_evals;
  a->klu_factorizations += b->klu_factorizations;
}

int sc_stepper_create(sc_stepper *s, const sc_config *c, sc_operator *op, double t0, const double *y0,
                      const sc_integrator_stats *earlier, char *err, size_t errlen) {
  *s = (sc_stepper){.cfg = c, .op = op, .earlier = *earlier};
  sc_integrator_config_from(c, &s->icfg);
  sc_ode_from_operator(op, &s->ode);
  if (c->method == SC_METHOD_HEUN) {
    double ldiff, lconv;
    sc_operator_explicit_limits(op, y0, &ldiff, &lconv);
    const double lbound = sc_operator_convective_step_bound(op, c->shear_rate_B ? c->bscale_max : 1) / 2;
    s->heun_recheck = c->dt > 1 / (1 / ldiff + 1 / lbound) ? 1 : HEUN_RECHECK;
  }
  return sc_integrator_create(&s->icfg, &s->ode, t0, y0, &s->it, err, errlen);
}

int sc_stepper_restart(sc_stepper *s, double t, const double *phi, char *err, size_t errlen) {
  const sc_config *c = s->cfg;
  const int m = sc_operator_m(s->op);
  sc_integrator_stats old;
  sc_integrator_get_stats(s->it, &old);
  add_stats(&s->earlier, &old);
  sc_integrator_free(&s->it);
  double *y0 = malloc((size_t)c->ncells * m * sizeof *y0);
  if (!y0) {
    snprintf(err, errlen, "out of memory restarting the integrator at t = %.17g", t);
    return -1;
  }
  for (long i = 0; i < c->ncells; i++) memcpy(y0 + (size_t)i * m, phi + (size_t)i * c->n, (size_t)m * sizeof *y0);
  const int rc = sc_integrator_create(&s->icfg, &s->ode, t, y0, &s->it, err, errlen);
  free(y0);
  return rc;
}

int sc_stepper_advance(sc_stepper *s, double target, sc_step_check check, void *ctx, char *err, size_t errlen) {
  return sc_integrator_advance(s->it, target, check, ctx, err, errlen);
}

int sc_stepper_heun_unstable(sc_stepper *s, double t, const double *y, char *why, size_t whylen) {
  if (++s->heun_steps < s->heun_recheck) return 0;
  s->heun_steps = 0;
  const sc_config *c = s->cfg;
  double ldiff, lconv;
  /* the factors of shear-rate B as the last RHS left them */
  sc_operator_explicit_limits(s->op, y, &ldiff, &lconv);
  if (lconv == HUGE_VAL) lconv = sc_operator_convective_step_bound(s->op, c->shear_rate_B ? c->bscale_max : 1) / 2;
  const double limit = 1 / (1 / ldiff + 1 / lconv);
  if (!(c->dt > limit * (1 + 1e-9))) return 0;
  snprintf(why, whylen,
           "heun's step dt = %g exceeds its explicit %s limit %.3g at t = %.17g (estimated on the state reached: "
           "diffusion %.3g, convection %.3g; the states of the run need a smaller step than its start did); use a "
           "dt below it, or solver.method: %s",
           c->dt, ldiff < lconv ? "diffusion" : "convective", limit, t, ldiff, lconv, ldiff < lconv ? "imex" : "erk");
  return 1;
}

void sc_stepper_stats(const sc_stepper *s, sc_integrator_stats *total) {
  memset(total, 0, sizeof *total);
  if (s->it) sc_integrator_get_stats(s->it, total);
  const double last = total->last_step;
  add_stats(total, &s->earlier);
  total->last_step = last;
}

void sc_stepper_report(const sc_stepper *s, sc_run_report *r) {
  sc_integrator_stats st;
  sc_stepper_stats(s, &st);
  r->steps = st.steps;
  r->error_test_fails = st.error_test_fails;
  r->conv_fails = st.conv_fails;
  r->failed_steps = st.error_test_fails + st.conv_fails;
  r->rhs_explicit = st.rhs_explicit;
  r->rhs_implicit = st.rhs_implicit;
  r->rhs_evals = st.rhs_explicit + st.rhs_implicit;
  r->newton_iters = st.newton_iters;
  r->lin_setups = st.lin_setups;
  r->jac_evals = st.jac_evals;
  r->klu_factorizations = st.klu_factorizations;
  r->last_step = st.last_step;
}

double sc_stepper_time(const sc_stepper *s) { return sc_integrator_time(s->it); }
const double *sc_stepper_state(const sc_stepper *s) { return sc_integrator_state(s->it); }
void sc_stepper_free(sc_stepper *s) { sc_integrator_free(&s->it); }
