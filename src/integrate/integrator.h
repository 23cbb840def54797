/* The one interface to the time integrators. Only src/integrate/ includes
 * SUNDIALS: ARKStep (heun, erk, imex) and CVODE (bdf), with KLU for the
 * Newton systems. */
#ifndef SC_INTEGRATOR_H
#define SC_INTEGRATOR_H

#include <stddef.h>

#include "config/config.h"

/* 0 success, > 0 recoverable (retry with a smaller step), < 0 fatal. */
typedef int (*sc_ode_rhs)(double t, const double *y, double *ydot, void *ctx);
/* Called after every accepted step: heun's state and criteria check (1
 * stops the run as failed, 2 reports a criterion crossing at this step);
 * for the adaptive methods only 4 counts, and means the caller asks to
 * stop here (a signal): sc_integrator_advance then returns 4. */
typedef int (*sc_step_check)(double t, const double *y, void *ctx);

/* The ODE as the integrators see it: nz cells of m unknowns, cell-major. */
typedef struct sc_ode {
  int ncells, m;
  sc_ode_rhs full;         /* the whole right-hand side */
  sc_ode_rhs explicit_part; /* convective and source terms (imex, bdf) */
  sc_ode_rhs jacobian_explicit_part; /* the explicit part the bdf Newton matrix is built from (2D: without x-transport) */
  sc_ode_rhs implicit_part; /* diffusive terms; NULL when the scene has none */
  /* d(implicit part)/dy as banded blocks of half width w (see
   * sc_operator_implicit_jacobian); NULL when there is no implicit part */
  int (*implicit_jacobian)(double t, const double *y, int w, double *blocks, void *ctx);
  /* forward Euler's stable step for the diffusive terms at y (NULL without
   * them): erk keeps its steps inside its table's stability interval */
  double (*diffusive_step)(const double *y, void *ctx);
  void *ctx;
} sc_ode;

typedef struct sc_integrator_config {
  sc_method method;
  double dt;            /* heun: the step; others: the first step, 0 to estimate */
  int fixed_step;       /* imex/erk at the fixed step dt (convergence studies) */
  double rtol, atol;
  const char *erk_table;
  const char *imex_table;
  int max_order;        /* bdf */
  int predictor;        /* imex: ARKODE implicit predictor 0..3 */
  long lsetup_frequency; /* steps between Newton-matrix/KLU updates (0: 20, for both imex and bdf) */
  long jacobian_frequency; /* steps a Jacobian is kept over those updates (0: imex 1, bdf CVODE's 51) */
  int max_newton_iters;  /* imex: per stage; bdf: per step (0: SUNDIALS default, 3) */
  /* step control (erk, imex; 0: ARKODE's default): controller 0..5 as
   * ARKStepSetAdaptivityMethod numbers them (0 PID, 1 PI, 2 I, 3-5 Gustafsson) */
  int adaptivity;
  int adaptivity_order; /* 1: exponents over the method's order q, 0: over the embedding's p (ARKODE's default) */
  double max_growth, step_hold; /* ARKStepSetMaxGrowth; ARKStepSetFixedStepBounds(1, step_hold) (0: defaults) */
  double error_bias, safety, max_efail_growth, max_cfail_growth;
  double newton_conv_coef; /* imex, bdf: 0: imex 0.01 (stage_conv_test), bdf CVODE's 0.1 */
  long max_steps;
} sc_integrator_config;

typedef struct sc_integrator_stats {
  long steps, error_test_fails, conv_fails;
  long rhs_explicit, rhs_implicit; /* heun/erk/bdf: all evaluations count as explicit */
  long newton_iters, lin_setups, jac_evals;
  long klu_factorizations;         /* = linear-solver setups: each refactors */
  double last_step;
} sc_integrator_stats;

typedef struct sc_integrator sc_integrator;

/* The erk table NAME's stages (ARKStep evaluates each, FSAL or not) and its
 * real-axis stability interval, as erk bounds its steps by it (NULL: the
 * default table). 0, or -1 for an unknown table. */
int sc_integrator_erk_table_info(const char *name, int *stages, double *interval);

int sc_integrator_create(const sc_integrator_config *cfg, const sc_ode *ode, double t0, const double *y0,
                         sc_integrator **out, char *err, size_t errlen);
/* Advances to tout exactly: heun takes whole steps up to step number
 * round((tout - t0)/dt), calling check after each; the others stop at tout as
 * their stop time (no interpolation), calling check (if not NULL) after each
 * step. Returns 0 at tout, 2 at a root or crossing, 4 when check asked to
 * stop; on failure another nonzero value with err naming the time, the step
 * size and what failed. */
int sc_integrator_advance(sc_integrator *it, double tout, sc_step_check check, void *check_ctx,
                          char *err, size_t errlen);
/* Rootfinding on nroots functions g (erk, imex, bdf; heun has none, its
 * caller checks after each step). directions[k]: +1 only rising crossings,
 * -1 only falling, 0 both. A root stops sc_integrator_advance, which then
 * returns 2 at the root time; sc_integrator_root_info says which fired. */
typedef int (*sc_root_fn)(double t, const double *y, double *g, void *ctx);
int sc_integrator_set_roots(sc_integrator *it, int nroots, sc_root_fn g, void *ctx, int *directions, char *err,
                            size_t errlen);
void sc_integrator_root_info(const sc_integrator *it, int *info);

/* Whether the integrator's last failure came from the right-hand side. */
int sc_integrator_rhs_failed(const sc_integrator *it);

const double *sc_integrator_state(const sc_integrator *it);
double sc_integrator_time(const sc_integrator *it);
void sc_integrator_get_stats(const sc_integrator *it, sc_integrator_stats *stats);
void sc_integrator_free(sc_integrator **it);

#endif
