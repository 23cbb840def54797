/* The simulation shared by `run` (files) and `workprec` (memory): scene ->
 * operator -> integrator, and the time loop that drives its parts
 * (src/timeloop/: stepping, events, monitors, checkpoints) from one time to
 * the next. */
#ifndef SC_SIMULATE_H
#define SC_SIMULATE_H

#include "integrate/integrator.h"
#include "numerics/kt.h"
#include "output/checkpoint.h"
#include "scene/scene.h"
#include "segcrush/segcrush.h"
#include "timeloop/checkpoints.h"
#include "timeloop/events.h"
#include "timeloop/monitors.h"

/* Where a simulation's results go, and where it starts. */
typedef struct sc_sim_io {
  sc_output_sink sink;                 /* may be NULL */
  sc_event_sink event_sink;            /* may be NULL */
  sc_checkpoint_sink checkpoint_sink;  /* NULL: no checkpoints */
  sc_trigger_sink trigger_sink;        /* may be NULL: every trigger's state at each output */
  sc_observable_sink observable_sink;  /* may be NULL: the observe: list's values at each output */
  void *ctx;                           /* handed to all five */
  const sc_checkpoint *resume;         /* continue from this record (its state, time, counters), not t = 0 */
} sc_sim_io;

/* The integrator settings a scene asks for. */
void sc_integrator_config_from(const sc_config *cfg, sc_integrator_config *icfg);
/* The ODE seen by the integrators, backed by the operator (ctx = op). */
void sc_ode_from_operator(sc_operator *op, sc_ode *ode);

/* The evolved initial state of the scene (ncells x m). */
void sc_initial_state(const sc_operator *op, const sc_config *cfg, double *y0);
/* Heun's estimated explicit stability limit for the scene's initial state
 * (and its diffusion and convection parts). HUGE_VAL without terms; a
 * negative value when memory runs out. */
double sc_scene_heun_limit(const sc_config *cfg, double *diffusion, double *convection);
/* Heun's explicit limit over every state the run can reach
 * (sc_operator_explicit_bound), for solver.dt: auto; a negative value when
 * memory runs out. */
double sc_scene_heun_bound(const sc_config *cfg, double *diffusion, double *convection);
/* What a run is built from, once per run: the operator of the terms the
 * scene enables, its evolved initial state, and the pre-flight checks
 * (heun's explicit stability limit against its dt). One setup serves one
 * simulation, which takes y0 over (it is freed as soon as the integrator
 * holds the state, and setup->y0 is NULL after sc_simulate_setup) and uses
 * the operator's scratch (sc_operator_scratch) for its own full states. */
typedef struct sc_setup {
  const sc_config *cfg;
  sc_operator op;
  int have_op;       /* op was built (sc_setup_free frees it) */
  double *y0;        /* ncells x m */
  double heun_limit; /* heun: the estimated limit checked against dt; else HUGE_VAL */
} sc_setup;

/* Builds the setup and runs the pre-flight checks: SC_OK; SC_ERR_SCENE with
 * file:line:col (nothing is written); SC_ERR_RUN when memory runs out. Free
 * it with sc_setup_free in every case. */
sc_status sc_setup_init(sc_setup *setup, const sc_scene *scene, char *err, size_t errlen);
void sc_setup_free(sc_setup *setup);

/* The pre-flight checks on their own, before any output exists. */
sc_status sc_scene_check(const sc_scene *scene, double *heun_limit, char *err, size_t errlen);

/* Runs a prepared setup. terms (may be NULL) receives the active terms,
 * mass_drift (may be NULL) n relative drifts. The report is always filled.
 * Checkpoints go to io->checkpoint_sink at the first output time at or
 * after each multiple of output.checkpoint_every and at the end, and
 * whenever options->stop asks to stop (then SC_INTERRUPTED). */
sc_status sc_simulate_setup(sc_setup *setup, const sc_run_options *options, const sc_sim_io *io,
                            sc_run_report *report, char *terms, size_t terms_len, double *mass_drift, char *err,
                            size_t errlen);

/* sc_setup_init, sc_simulate_setup and sc_setup_free in one, for runs kept in memory. */
sc_status sc_simulate(const sc_scene *scene, const sc_run_options *options, sc_output_sink sink,
                      sc_event_sink event_sink, void *sink_ctx, sc_run_report *report, char *terms, size_t terms_len,
                      double *mass_drift, char *err, size_t errlen);

#endif
