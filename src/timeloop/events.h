/* The time loop's event part (PETSc TS's TSEvent, in our terms): the
 * scheduled breakage events, the state triggers' root functions and their
 * arming, and the jumps (model.md section 6; docs/numerics.md, "Events").
 *
 * The rule for triggers: at t = 0 and after every jump, scheduled or
 * triggered, every armed load trigger's criterion is evaluated in every cell
 * and fires at once where it is at or above its threshold, in rounds until
 * none fires (each fires at most once per event time, so the rounds end);
 * a disarmed one whose criterion has fallen below zero re-arms. Between
 * jumps the integrator's rootfinding (heun: the check after each step)
 * finds the crossings. */
#ifndef SC_EVENTS_H
#define SC_EVENTS_H

#include "numerics/kt.h"
#include "output/checkpoint.h"
#include "segcrush/segcrush.h"
#include "stepper.h"

/* Receives each applied breakage event and parent: the time reached, the
 * kind ("scheduled", "load", "reversal"), the parent, the number of cells
 * and the volume moved. Nonzero stops the run as an I/O failure. */
typedef int (*sc_event_sink)(void *ctx, double t, const char *kind, int species, int cells, double volume,
                             char *err, size_t errlen);

/* One trigger's state at an output (triggers.csv): the breakage event's
 * index in breakage.events, its kind and watched species (-1 for reversal),
 * the criterion (load: the largest load per grain over the cells divided by
 * the strength, firing at 1; reversal: the top plate's velocity u(1, t),
 * firing at each sign change), the cell holding the largest load (-1 for
 * reversal) and whether the trigger is armed. */
typedef struct sc_trigger_row {
  int event;
  const char *kind;
  int species;
  double criterion;
  long cell;
  int armed;
} sc_trigger_row;

typedef struct sc_events {
  const sc_config *cfg;
  sc_operator *op;
  double *phi;        /* ncells x n: the operator's scratch */
  sc_run_report *report;
  sc_event_sink sink; /* may be NULL */
  void *ctx;
  int next_event;     /* the next scheduled event (cfg->events is sorted by time) */
  int nroots;         /* root functions: one per reversal trigger, one per watched species of a load trigger */
  int *trig, *slot;   /* root r: its trigger and species slot */
  int *armed, *dirs, *info;
  double *g, *gprev;
  double *moved;      /* n: volume moved per parent of one event */
} sc_events;

/* The event part at the run's start; a resumed run (ck) takes its next
 * event, arming flags and last criteria. 0, or -1 when memory runs out. */
int sc_events_init(sc_events *ev, const sc_config *cfg, sc_operator *op, double *phi, const sc_checkpoint *ck,
                   sc_run_report *report, sc_event_sink sink, void *ctx);
void sc_events_free(sc_events *ev);

/* The time of the next scheduled event, HUGE_VAL when none is left. */
double sc_events_next_time(const sc_events *ev);
/* Applies every scheduled event at the time t_event (listed order), to the
 * full state phi, reported at t (the time the integrator reached). The
 * count applied, or -1 when the sink failed (err set). */
int sc_events_apply_scheduled(sc_events *ev, double t_event, double t, double *phi, char *err, size_t errlen);
/* The trigger rounds on phi at t (after a jump, or at t = 0): 1 when a
 * trigger fired (phi changed), 0 when none did, -1 when the sink failed. */
int sc_events_rounds(sc_events *ev, double t, double *phi, char *err, size_t errlen);
/* The roots the integrator stopped at (heun: the crossing its check found):
 * reversal parents break everywhere, load triggers where their load is at
 * or above their strength, fallen criteria re-arm; then the rounds. 1 when
 * phi changed, 0 when not, -1 when the sink failed. */
int sc_events_apply_roots(sc_events *ev, double t, double *phi, char *err, size_t errlen);
/* Hands the root functions and their directions (armed: rising; disarmed:
 * falling; reversal: both) to the stepper's integrator, and records every
 * criterion on its state for heun's crossing test. 0, or -1 with err set. */
int sc_events_arm(sc_events *ev, sc_stepper *s, char *err, size_t errlen);
/* heun, after each step: 1 when a criterion crossed zero since the last
 * step (info says which), else 0. */
int sc_events_heun_crossed(sc_events *ev, double t, const double *y);
/* The criterion of trigger (cfg->triggers index) at its watched species'
 * slot, as triggers.csv reports it, on the full state phi at t. */
double sc_events_criterion(const sc_events *ev, int trigger, int slot, double t, const double *phi);
/* Every root's state on the full state phi at t into rows (nroots). */
void sc_events_diagnose(const sc_events *ev, double t, const double *phi, sc_trigger_row *rows);

#endif
