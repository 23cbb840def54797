/* The one interface to the time integrators. This module is the only place
 * that includes SUNDIALS (ARKODE; CVODE will sit beside it). */
#ifndef SC_INTEGRATOR_H
#define SC_INTEGRATOR_H

#include <stddef.h>

#include "scene/scene.h"

/* 0 success, > 0 recoverable (retry with a smaller step), < 0 fatal. */
typedef int (*sc_ode_rhs)(double t, const double *y, double *ydot, void *ctx);
/* Called after every accepted fixed step (heun); nonzero stops the run. */
typedef int (*sc_step_check)(double t, const double *y, void *ctx);

typedef struct sc_integrator_config {
  sc_method method;
  double dt;            /* heun: the step; erk: the first step, 0 to estimate */
  double rtol, atol;
  const char *erk_table;
  long max_steps;
} sc_integrator_config;

typedef struct sc_integrator_stats {
  long steps, failed_steps, rhs_evals;
  double last_step;
} sc_integrator_stats;

typedef struct sc_integrator sc_integrator;

int sc_integrator_create(const sc_integrator_config *cfg, long neq, double t0, const double *y0,
                         sc_ode_rhs rhs, void *ctx, sc_integrator **out, char *err, size_t errlen);
/* Advances to tout exactly: heun takes whole steps up to step number
 * round((tout - t0)/dt), calling check after each; erk stops at tout as its
 * stop time (no interpolation). On failure returns nonzero with err set. */
int sc_integrator_advance(sc_integrator *it, double tout, sc_step_check check, void *check_ctx,
                          char *err, size_t errlen);
const double *sc_integrator_state(const sc_integrator *it);
double sc_integrator_time(const sc_integrator *it);
void sc_integrator_get_stats(const sc_integrator *it, sc_integrator_stats *stats);
void sc_integrator_free(sc_integrator **it);

#endif
