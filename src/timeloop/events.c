#include "events.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "physics/breakage.h"
#include "physics/velocity.h"
#include "times.h"

/* rounds at one event time end by themselves (a trigger fires at most once
 * per event time); this many more than the roots is a bug, reported */
enum { EXTRA_ROUNDS = 2 };

/* Root r (a load trigger's species): the largest load per grain over the
 * cells of the full state phi, and the cell holding it. */
static double load_max(const sc_events *ev, int r, const double *phi, long *where) {
  const sc_config *c = ev->cfg;
  const int nu = c->triggers[ev->trig[r]].species[ev->slot[r]];
  double lmax = -HUGE_VAL;
  long at = 0;
  for (long q = 0; q < c->ncells; q++) {
    const double l = sc_grain_load(c, phi + (size_t)q * c->n, (int)(q % c->nz), nu);
    if (l > lmax) lmax = l, at = q;
  }
  *where = at;
  return lmax;
}

static double strength(const sc_events *ev, int r) { return ev->cfg->triggers[ev->trig[r]].sigma[ev->slot[r]]; }

/* Root r's criterion on the full state phi: load triggers
 * (max over cells of the load per grain - sigma) / sigma, scaled to O(1) as
 * the rootfinding wants it; reversal the top plate's velocity. */
static double criterion(const sc_events *ev, int r, double t, const double *phi) {
  const sc_config *c = ev->cfg;
  if (c->triggers[ev->trig[r]].reversal) return sc_velocity_u(&c->velocity, 1, t);
  long at;
  const double sigma = strength(ev, r);
  return (load_max(ev, r, phi, &at) - sigma) / sigma;
}

/* the integrators' root function, on the evolved state y */
static int trigger_roots(double t, const double *y, double *g, void *ctx) {
  sc_events *ev = ctx;
  sc_operator_full_state(ev->op, y, ev->phi);
  for (int r = 0; r < ev->nroots; r++) g[r] = criterion(ev, r, t, ev->phi);
  return 0;
}

static int is_reversal(const sc_events *ev, int r) { return ev->cfg->triggers[ev->trig[r]].reversal; }

int sc_events_init(sc_events *ev, const sc_config *c, sc_operator *op, double *phi, const sc_checkpoint *ck,
                   sc_run_report *report, sc_event_sink sink, void *ctx) {
  *ev = (sc_events){.cfg = c, .op = op, .phi = phi, .report = report, .sink = sink, .ctx = ctx};
  if (ck) ev->next_event = ck->next_event;
  if (!c->nevents && !c->ntriggers) return 0;
  ev->moved = malloc((size_t)c->n * sizeof *ev->moved);
  if (!ev->moved) return -1;
  for (int t = 0; t < c->ntriggers; t++) ev->nroots += c->triggers[t].reversal ? 1 : c->triggers[t].nspecies;
  if (!ev->nroots) return 0;
  const size_t nr = (size_t)ev->nroots;
  ev->trig = malloc(5 * nr * sizeof *ev->trig);
  ev->g = malloc(2 * nr * sizeof *ev->g);
  if (!ev->trig || !ev->g) return -1;
  ev->slot = ev->trig + nr, ev->armed = ev->slot + nr, ev->dirs = ev->armed + nr, ev->info = ev->dirs + nr;
  ev->gprev = ev->g + nr;
  int r = 0;
  for (int t = 0; t < c->ntriggers; t++)
    for (int k = 0; k < (c->triggers[t].reversal ? 1 : c->triggers[t].nspecies); k++, r++) ev->trig[r] = t, ev->slot[r] = k;
  /* a fresh run starts with every trigger armed: the rounds at t = 0 fire
   * those already at or above their thresholds; a resumed run takes the
   * flags and last values it had */
  for (r = 0; r < ev->nroots; r++) ev->armed[r] = ck ? ck->armed[r] : 1;
  return 0;
}

void sc_events_free(sc_events *ev) {
  free(ev->trig);
  free(ev->g);
  free(ev->moved);
  ev->trig = NULL;
  ev->g = ev->moved = NULL;
}

double sc_events_next_time(const sc_events *ev) {
  return ev->next_event < ev->cfg->nevents ? ev->cfg->events[ev->next_event].t : HUGE_VAL;
}

/* An event's parents break everywhere: counted, and each handed to the sink. */
static int apply_everywhere(sc_events *ev, const sc_event *e, const char *kind, double t, double *phi, char *err,
                            size_t errlen) {
  const sc_config *c = ev->cfg;
  sc_breakage_apply(c, e, phi, ev->moved);
  ev->report->events++;
  for (int q = 0; q < e->nparents; q++) {
    ev->report->volume_moved += ev->moved[q];
    if (ev->sink && ev->sink(ev->ctx, t, kind, e->parents[q], (int)c->ncells, ev->moved[q], err, errlen)) return -1;
  }
  return 0;
}

/* Load root r fires: its species breaks in the cells at or above its strength. */
static int fire_load(sc_events *ev, int r, double t, double *phi, char *err, size_t errlen) {
  const sc_trigger *tr = &ev->cfg->triggers[ev->trig[r]];
  const int nu = tr->species[ev->slot[r]];
  int cells;
  const double v = sc_breakage_apply_loaded(ev->cfg, nu, tr->fractions[ev->slot[r]], tr->sigma[ev->slot[r]], phi, &cells);
  ev->report->events++;
  ev->report->volume_moved += v;
  ev->armed[r] = 0;
  return ev->sink && ev->sink(ev->ctx, t, "load", nu, cells, v, err, errlen) ? -1 : 0;
}

int sc_events_apply_scheduled(sc_events *ev, double t_event, double t, double *phi, char *err, size_t errlen) {
  const sc_config *c = ev->cfg;
  int applied = 0;
  for (; ev->next_event < c->nevents && sc_time_same(c->events[ev->next_event].t, t_event); ev->next_event++, applied++)
    if (apply_everywhere(ev, &c->events[ev->next_event], "scheduled", t, phi, err, errlen)) return -1;
  return applied;
}

int sc_events_rounds(sc_events *ev, double t, double *phi, char *err, size_t errlen) {
  int changed = 0;
  for (int round = 0;; round++) {
    if (round > ev->nroots + EXTRA_ROUNDS) {
      snprintf(err, errlen, "the trigger rounds at t = %.17g did not settle after %d rounds", t, round);
      return -1;
    }
    int fired = 0;
    for (int r = 0; r < ev->nroots; r++) /* in listing order, each on the state the ones before it left */
      if (!is_reversal(ev, r) && ev->armed[r] && criterion(ev, r, t, phi) >= 0) {
        if (fire_load(ev, r, t, phi, err, errlen)) return -1;
        fired = changed = 1;
      }
    if (!fired) break;
  }
  /* hysteresis: a criterion the jumps took below zero re-arms */
  for (int r = 0; r < ev->nroots; r++)
    if (!is_reversal(ev, r) && !ev->armed[r] && criterion(ev, r, t, phi) < 0) ev->armed[r] = 1;
  return changed;
}

int sc_events_apply_roots(sc_events *ev, double t, double *phi, char *err, size_t errlen) {
  const sc_config *c = ev->cfg;
  int changed = 0;
  for (int r = 0; r < ev->nroots; r++) {
    const sc_trigger *tr = &c->triggers[ev->trig[r]];
    if (tr->reversal) {
      if (!ev->info[r]) continue;
      /* the top plate reverses: every parent breaks its fraction everywhere */
      const sc_event e = {t, tr->listed, tr->nspecies, tr->species, tr->fractions};
      if (apply_everywhere(ev, &e, "reversal", t, phi, err, errlen)) return -1;
      changed = 1;
    } else if (ev->armed[r] && ev->info[r] > 0) {
      if (fire_load(ev, r, t, phi, err, errlen)) return -1;
      changed = 1;
    } else if (!ev->armed[r] && ev->info[r] < 0) {
      ev->armed[r] = 1;
    }
  }
  if (!changed) return 0;
  return sc_events_rounds(ev, t, phi, err, errlen) < 0 ? -1 : 1;
}

int sc_events_arm(sc_events *ev, sc_stepper *s, char *err, size_t errlen) {
  if (!ev->nroots) return 0;
  trigger_roots(sc_stepper_time(s), sc_stepper_state(s), ev->gprev, ev);
  for (int r = 0; r < ev->nroots; r++) ev->dirs[r] = is_reversal(ev, r) ? 0 : ev->armed[r] ? 1 : -1;
  if (ev->cfg->method == SC_METHOD_HEUN) return 0;
  return sc_integrator_set_roots(s->it, ev->nroots, trigger_roots, ev, ev->dirs, err, errlen);
}

int sc_events_heun_crossed(sc_events *ev, double t, const double *y) {
  if (!ev->nroots) return 0;
  trigger_roots(t, y, ev->g, ev);
  int hit = 0;
  for (int r = 0; r < ev->nroots; r++) {
    ev->info[r] = 0;
    if (is_reversal(ev, r)) {
      /* a sign change of u_s since the last step (not the start at u_s = 0) */
      if (ev->gprev[r] != 0 && ev->gprev[r] * ev->g[r] <= 0) ev->info[r] = ev->g[r] >= 0 ? 1 : -1, hit = 1;
      if (ev->g[r] != 0 || ev->gprev[r] == 0) ev->gprev[r] = ev->g[r];
      continue;
    }
    if (ev->armed[r] && ev->gprev[r] < 0 && ev->g[r] >= 0) ev->info[r] = 1, hit = 1;
    if (!ev->armed[r] && ev->gprev[r] >= 0 && ev->g[r] < 0) ev->info[r] = -1, hit = 1;
    ev->gprev[r] = ev->g[r];
  }
  return hit;
}

/* the diagnosed criterion of root r */
static double reported(const sc_events *ev, int r, double t, const double *phi, long *cell) {
  const sc_config *c = ev->cfg;
  *cell = -1;
  if (c->triggers[ev->trig[r]].reversal) return sc_velocity_u(&c->velocity, 1, t);
  return load_max(ev, r, phi, cell) / strength(ev, r);
}

double sc_events_criterion(const sc_events *ev, int trigger, int slot, double t, const double *phi) {
  long cell;
  for (int r = 0; r < ev->nroots; r++)
    if (ev->trig[r] == trigger && ev->slot[r] == slot) return reported(ev, r, t, phi, &cell);
  return NAN;
}

void sc_events_diagnose(const sc_events *ev, double t, const double *phi, sc_trigger_row *rows) {
  const sc_config *c = ev->cfg;
  for (int r = 0; r < ev->nroots; r++) {
    const sc_trigger *tr = &c->triggers[ev->trig[r]];
    sc_trigger_row *row = &rows[r];
    row->event = tr->listed;
    row->kind = tr->reversal ? "reversal" : "load";
    row->species = tr->reversal ? -1 : tr->species[ev->slot[r]];
    row->criterion = reported(ev, r, t, phi, &row->cell);
    row->armed = ev->armed[r];
  }
}
