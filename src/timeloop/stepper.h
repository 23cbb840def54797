/* The time loop's stepping part (PETSc TS's TSAdapt and step, in our
 * terms): the integrator of src/integrate/ over the operator's ODE, created
 * at the start, restarted from a full state after every jump, its counters
 * kept across restarts; and heun's stability re-check on the states it
 * reaches. No SUNDIALS call here: src/integrate/ holds them all. */
#ifndef SC_STEPPER_H
#define SC_STEPPER_H

#include "integrate/integrator.h"
#include "numerics/kt.h"
#include "segcrush/segcrush.h"

typedef struct sc_stepper {
  const sc_config *cfg;
  sc_operator *op;
  sc_integrator_config icfg;
  sc_ode ode;
  sc_integrator *it;
  sc_integrator_stats earlier; /* the counters of the integrators before the last restart */
  long heun_steps;             /* heun: steps since the last stability re-check */
  long heun_recheck;           /* heun: re-check every this many steps */
} sc_stepper;

/* The integrator at t0 from the evolved state y0 (ncells x m), the counters
 * starting from earlier (a checkpoint's, or zero). 0, or -1 with err set. */
int sc_stepper_create(sc_stepper *s, const sc_config *cfg, sc_operator *op, double t0, const double *y0,
                      const sc_integrator_stats *earlier, char *err, size_t errlen);
/* A fresh integrator at t from the full state phi (ncells x n), as a resume
 * from a checkpoint at t makes it; the old one goes first, so that its
 * vectors make room. 0, or -1 with err set (the stepper then has none). */
int sc_stepper_restart(sc_stepper *s, double t, const double *phi, char *err, size_t errlen);
/* sc_integrator_advance on the current integrator. */
int sc_stepper_advance(sc_stepper *s, double target, sc_step_check check, void *ctx, char *err, size_t errlen);
/* heun: counts a step and, every heun_recheck steps, checks dt against the
 * explicit limit on the state y at t; 1 with why set when dt exceeds it. */
int sc_stepper_heun_unstable(sc_stepper *s, double t, const double *y, char *why, size_t whylen);
/* All counters so far, of this integrator and the earlier ones. */
void sc_stepper_stats(const sc_stepper *s, sc_integrator_stats *total);
/* The report's counters (steps, failures, evaluations, Newton, KLU) from them. */
void sc_stepper_report(const sc_stepper *s, sc_run_report *report);
double sc_stepper_time(const sc_stepper *s);
const double *sc_stepper_state(const sc_stepper *s);
void sc_stepper_free(sc_stepper *s);

#endif
