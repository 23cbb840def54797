/* The time loop's driver: it asks each part for its next time and advances
 * to the earliest. The stepper (timeloop/stepper.c) integrates and restarts;
 * the event part (timeloop/events.c) applies scheduled events, finds and
 * applies trigger crossings and runs the trigger rounds after every jump;
 * the monitors (timeloop/monitors.c) take every output; the checkpoint
 * part (timeloop/checkpoints.c) writes where the run stands. Times within
 * a few ulps of each other are one time (timeloop/times.h): the event first,
 * then the output. */
#include "simulate.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "output/paths.h"
#include "timeloop/times.h"

typedef struct loop {
  const sc_config *cfg;
  const sc_run_options *options;
  sc_operator *op;
  sc_stepper stepper;
  sc_events events;
  sc_monitors mon;
  char *err; /* the caller's message buffer, for sink failures */
  size_t errlen;
} loop;

static int stop_asked(const loop *L) { return L->options->stop && *L->options->stop; }

/* After every accepted step: heun's state check, stability re-check and
 * trigger crossings; for every method whether a signal asks to stop. The
 * adaptive methods always go step by step with it, so that every run,
 * stoppable or not, takes one path (same steps, same messages). */
static int step_check(double t, const double *y, void *ctx) {
  loop *L = ctx;
  if (L->cfg->method == SC_METHOD_HEUN) {
    if (sc_monitors_check_state(&L->mon, t, y)) return 1;
    if (sc_stepper_heun_unstable(&L->stepper, t, y, L->mon.failure, sizeof L->mon.failure)) return 1;
    if (sc_events_heun_crossed(&L->events, t, y)) return 2;
  }
  return stop_asked(L) ? 4 : 0;
}

/* A fresh integrator at t from the full state in mon.phi, its roots armed. */
static int restart(loop *L, double t, char *ierr, size_t ierrlen) {
  if (sc_stepper_restart(&L->stepper, t, L->mon.phi, ierr, ierrlen)) return -1;
  return sc_events_arm(&L->events, &L->stepper, ierr, ierrlen);
}

/* Advances to target; a trigger crossing on the way is applied (with the
 * rounds it sets off) and the integrator restarted there. A crossing within
 * a few ulps of target counts as reaching it. 0; 3 when a sink failed
 * (L->err set); 4 when a signal asks to stop; another nonzero failure
 * (ierr set). */
static int advance(loop *L, double target, char *ierr, size_t ierrlen) {
  for (;;) {
    const int rc = sc_stepper_advance(&L->stepper, target, step_check, L, ierr, ierrlen);
    if (rc != 2) return rc;
    const double t = sc_stepper_time(&L->stepper);
    if (L->cfg->method != SC_METHOD_HEUN) sc_integrator_root_info(L->stepper.it, L->events.info);
    sc_operator_full_state(L->op, sc_stepper_state(&L->stepper), L->mon.phi);
    if (sc_events_apply_roots(&L->events, t, L->mon.phi, L->err, L->errlen) < 0) return 3;
    if (restart(L, t, ierr, ierrlen)) return -1;
    if (!sc_time_before(t, target)) return 0;
  }
}

/* The scheduled events at t_event, applied at the time t the integrator
 * reached (the same time), the rounds they set off, and the restart. As
 * advance's return values. */
static int jump(loop *L, double t_event, char *ierr, size_t ierrlen) {
  const double t = sc_stepper_time(&L->stepper);
  if (sc_monitors_check_state(&L->mon, t, sc_stepper_state(&L->stepper))) return 1;
  sc_operator_full_state(L->op, sc_stepper_state(&L->stepper), L->mon.phi);
  if (sc_events_apply_scheduled(&L->events, t_event, t, L->mon.phi, L->err, L->errlen) < 0 ||
      sc_events_rounds(&L->events, t, L->mon.phi, L->err, L->errlen) < 0)
    return 3;
  return restart(L, t, ierr, ierrlen) ? -1 : 0;
}

/* Where the run starts: t = 0 (the trigger rounds on the initial state,
 * then its output) or a checkpoint's record. */
static sc_status start(loop *L, const sc_checkpoint *ck, sc_run_report *report, char *err, size_t errlen) {
  char ierr[768];
  if (ck) {
    if (sc_events_arm(&L->events, &L->stepper, err, errlen)) return SC_ERR_RUN;
    if (L->events.nroots) memcpy(L->events.gprev, ck->gprev, (size_t)L->events.nroots * sizeof *ck->gprev);
    return SC_OK;
  }
  sc_operator_full_state(L->op, sc_stepper_state(&L->stepper), L->mon.phi);
  const int fired = sc_events_rounds(&L->events, 0, L->mon.phi, err, errlen);
  if (fired < 0) return SC_ERR_IO;
  if (fired ? restart(L, 0, ierr, sizeof ierr) : sc_events_arm(&L->events, &L->stepper, ierr, sizeof ierr)) {
    snprintf(err, errlen, "%s", ierr);
    return SC_ERR_RUN;
  }
  double e;
  if (sc_monitors_output(&L->mon, &L->events, 0.0, sc_stepper_state(&L->stepper), &e, err, errlen)) return SC_ERR_IO;
  report->max_sum_error = e;
  return SC_OK;
}

/* The reason a failed advance gives, into the report. */
static void failure_reason(const loop *L, const char *ierr, sc_run_report *report) {
  const sc_operator *op = L->op;
  if (L->mon.failure[0])
    snprintf(report->reason, sizeof report->reason, "%s", L->mon.failure);
  else if (op->failed == 1 || (op->failed == 2 && L->stepper.it && sc_integrator_rhs_failed(L->stepper.it)))
    /* a recoverable implicit failure is named only when the integrator gave up on it */
    snprintf(report->reason, sizeof report->reason, "%.*s; %.*s", sc_utf8_prefix(op->failure, 200), op->failure,
             sc_utf8_prefix(ierr, 300), ierr);
  else
    snprintf(report->reason, sizeof report->reason, "%s", ierr);
}

/* The loop from the start to t_end: each turn advances to the earlier of
 * the next scheduled event and the next output (one time when they are the
 * same), applies the event, then takes the output, a due checkpoint and a
 * requested stop. */
static sc_status run_loop(loop *L, sc_output_schedule *out, sc_checkpoints *cps, sc_run_report *report, char *err,
                          size_t errlen) {
  for (;;) {
    const double t_out = sc_output_next_time(out);
    if (t_out == HUGE_VAL) return SC_OK;
    const double t_ev = sc_events_next_time(&L->events);
    const int event_due = !sc_time_before(t_out, t_ev); /* before the output, or at its time */
    const double target = event_due ? fmin(t_ev, t_out) : t_out;
    const int output_due = sc_time_same(target, t_out);
    char ierr[768];
    int rc = advance(L, target, ierr, sizeof ierr);
    if (rc == 0 && event_due) rc = jump(L, t_ev, ierr, sizeof ierr);
    if (rc == 3) {
      snprintf(report->reason, sizeof report->reason, "%s", err);
      return SC_ERR_IO;
    }
    if (!L->stepper.it) {
      snprintf(report->reason, sizeof report->reason, "%s", ierr);
      return SC_ERR_RUN;
    }
    report->t_final = sc_stepper_time(&L->stepper);
    if (rc == 4) {
      /* a signal between two outputs: the step is done, the state is whole */
      if (cps->sink && sc_checkpoints_take(cps, &L->stepper, &L->events, out, out->k, report,
                                           (int)*L->options->stop, L->mon.wall0, err, errlen))
        return SC_ERR_IO;
      return SC_INTERRUPTED;
    }
    if (rc != 0) {
      failure_reason(L, ierr, report);
      return SC_ERR_RUN;
    }
    if (!output_due) continue;
    const double *y = sc_stepper_state(&L->stepper);
    if (sc_monitors_check_state(&L->mon, t_out, y)) {
      snprintf(report->reason, sizeof report->reason, "%s", L->mon.failure);
      return SC_ERR_RUN;
    }
    report->t_final = t_out;
    double e;
    if (sc_monitors_output(&L->mon, &L->events, t_out, y, &e, err, errlen)) {
      snprintf(report->reason, sizeof report->reason, "%s", err);
      return SC_ERR_IO;
    }
    if (e > report->max_sum_error) report->max_sum_error = e;
    sc_stepper_report(&L->stepper, report);
    const int last = sc_output_is_last(out), stop = stop_asked(L);
    if (sc_checkpoints_due(cps, t_out, last, stop) &&
        sc_checkpoints_take(cps, &L->stepper, &L->events, out, out->k <= out->nout ? out->k + 1 : out->nout + 1, report,
                            stop ? (int)*L->options->stop : 0, L->mon.wall0, err, errlen)) {
      snprintf(report->reason, sizeof report->reason, "%s", err);
      return SC_ERR_IO;
    }
    out->k++;
    /* --restart-at: the integrator restarted here exactly as a resume from a checkpoint here starts it */
    if (L->options->restart_at > 0 && sc_time_same(t_out, L->options->restart_at) && !last) {
      sc_operator_full_state(L->op, y, L->mon.phi);
      if (restart(L, sc_stepper_time(&L->stepper), ierr, sizeof ierr)) {
        snprintf(report->reason, sizeof report->reason, "%s", ierr);
        return SC_ERR_RUN;
      }
    }
    if (stop && !last) return SC_INTERRUPTED;
    sc_monitors_progress(&L->mon, t_out, report->steps, report->t_checkpoint, 0);
  }
}

/* The relative drift of each species' volume from mass0 to the evolved state y (mass1: n scratch). */
static void species_drift(sc_operator *op, const sc_config *c, const double *y, const double *mass0, double *mass1,
                          double *drift) {
  double *phi = sc_operator_scratch(op);
  sc_operator_full_state(op, y, phi);
  sc_species_mass(c, phi, mass1);
  for (int k = 0; k < c->n; k++) drift[k] = mass0[k] > 0 ? (mass1[k] - mass0[k]) / mass0[k] : mass1[k];
}

/* The active RHS terms and their shares of the RHS time, into the report. */
static void term_shares(const sc_operator *op, sc_run_report *report) {
  const char *names[2 * SC_MAX_TERMS + 3];
  double share[2 * SC_MAX_TERMS + 3];
  const int k = sc_operator_time_shares(op, names, share, &report->rhs_seconds_per_eval);
  report->nterms = k < 16 ? k : 16;
  for (int q = 0; q < report->nterms; q++) {
    snprintf(report->term_names[q], sizeof report->term_names[q], "%s", names[q]);
    report->term_share[q] = share[q];
  }
}

sc_status sc_simulate_setup(sc_setup *setup, const sc_run_options *options, const sc_sim_io *io,
                            sc_run_report *report, char *terms, size_t terms_len, double *mass_drift, char *err,
                            size_t errlen) {
  static const sc_run_options no_options;
  static const sc_sim_io no_io;
  if (!options) options = &no_options;
  if (!io) io = &no_io;
  const sc_checkpoint *ck = io->resume;
  const sc_config *c = setup->cfg;
  const int n = c->n;
  memset(report, 0, sizeof *report);
  report->heun_dt_limit = setup->heun_limit;
  report->t_checkpoint = ck ? ck->t : -1;
  loop L = {.cfg = c, .options = options, .op = &setup->op, .err = err, .errlen = errlen};
  L.op->hook = options->rhs_hook;
  L.op->hook_data = options->hook_data;
  if (terms) sc_operator_terms(L.op, terms, terms_len);
  /* the initial state is the run's from here on: freed once the integrator holds it */
  double *y0 = setup->y0;
  setup->y0 = NULL;
  double *mass0 = malloc(2 * (size_t)n * sizeof *mass0), *mass1 = mass0 ? mass0 + n : NULL;
  const double t0 = ck ? ck->t : 0;
  sc_status st = SC_OK;
  if (!mass0 || sc_events_init(&L.events, c, L.op, sc_operator_scratch(L.op), ck, report, io->event_sink, io->ctx) ||
      sc_monitors_init(&L.mon, c, L.op, L.events.nroots,
                       &(sc_monitor_sinks){io->sink, io->trigger_sink, io->observable_sink, io->ctx},
                       !options->quiet && isatty(STDERR_FILENO), t0)) {
    snprintf(err, errlen, "out of memory setting up the run");
    st = SC_ERR_RUN;
    goto done;
  }

  /* where the run starts: t = 0, or a checkpoint with its state and counters */
  sc_integrator_stats earlier = {0};
  if (ck) {
    memcpy(y0, ck->y, (size_t)ck->ncells * ck->m * sizeof *y0);
    memcpy(mass0, ck->mass0, (size_t)n * sizeof *mass0);
    earlier = (sc_integrator_stats){ck->steps, ck->error_test_fails, ck->conv_fails, ck->rhs_explicit, ck->rhs_implicit,
                                    ck->newton_iters, ck->lin_setups, ck->jac_evals, ck->klu_factorizations,
                                    ck->last_step};
    report->events = ck->events;
    report->volume_moved = ck->volume_moved;
    report->max_sum_error = ck->max_sum_error;
    report->checkpoints = ck->checkpoints;
  } else {
    sc_species_mass(c, c->phi0, mass0);
  }
  report->t_final = t0;
  if (sc_stepper_create(&L.stepper, c, L.op, t0, y0, &earlier, err, errlen)) {
    st = SC_ERR_RUN;
    goto done;
  }
  free(y0);
  y0 = NULL;
  st = start(&L, ck, report, err, errlen);
  if (st == SC_OK) {
    sc_output_schedule out;
    sc_output_schedule_init(&out, c, ck);
    sc_checkpoints cps;
    sc_checkpoints_init(&cps, c, io->checkpoint_sink, io->ctx, t0, ck, mass0);
    st = run_loop(&L, &out, &cps, report, err, errlen);
  }
  if (L.stepper.it) sc_stepper_report(&L.stepper, report);
  sc_monitors_progress(&L.mon, report->t_final, report->steps, report->t_checkpoint, 1);

done:
  if (st == SC_OK) snprintf(report->reason, sizeof report->reason, "completed");
  else if (st == SC_INTERRUPTED)
    snprintf(report->reason, sizeof report->reason, "interrupted by signal %d at t = %.17g", (int)*options->stop,
             report->t_final);
  else if (!report->reason[0]) snprintf(report->reason, sizeof report->reason, "%s", err);
  if (st == SC_INTERRUPTED) report->signal = (int)*options->stop;
  if (mass_drift) {
    const double *yend = L.stepper.it ? sc_stepper_state(&L.stepper) : y0;
    if (yend && mass0) species_drift(L.op, c, yend, mass0, mass1, mass_drift);
    else memset(mass_drift, 0, (size_t)n * sizeof *mass_drift);
  }
  if (st == SC_ERR_RUN && report->reason[0]) snprintf(err, errlen, "%s", report->reason);
  report->wall_seconds = sc_monitors_now() - L.mon.wall0 + (ck ? ck->wall_seconds : 0);
  report->status = st;
  term_shares(L.op, report);
  sc_stepper_free(&L.stepper);
  sc_events_free(&L.events);
  sc_monitors_free(&L.mon);
  free(y0);
  free(mass0);
  return st;
}

sc_status sc_simulate(const sc_scene *scene, const sc_run_options *options, sc_output_sink sink,
                      sc_event_sink event_sink, void *sink_ctx, sc_run_report *report, char *terms, size_t terms_len,
                      double *mass_drift, char *err, size_t errlen) {
  sc_setup setup;
  sc_status st = sc_setup_init(&setup, scene, err, errlen);
  if (st == SC_OK) {
    const sc_sim_io io = {.sink = sink, .event_sink = event_sink, .ctx = sink_ctx};
    st = sc_simulate_setup(&setup, options, &io, report, terms, terms_len, mass_drift, err, errlen);
  } else {
    memset(report, 0, sizeof *report);
    report->status = st;
    report->heun_dt_limit = setup.heun_limit;
    snprintf(report->reason, sizeof report->reason, "%s", err);
    if (mass_drift) memset(mass_drift, 0, (size_t)sc_scene_config(scene)->n * sizeof *mass_drift);
  }
  sc_setup_free(&setup);
  return st;
}
