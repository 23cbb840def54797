/* The time loop's checkpoint part (PETSc TS's TSTrajectory, in our terms):
 * when a checkpoint is due, and the record of where the run stands handed
 * to the checkpoint sink (run.c adds what its files hold and writes it). */
#ifndef SC_CHECKPOINTS_H
#define SC_CHECKPOINTS_H

#include "events.h"
#include "monitors.h"
#include "stepper.h"

/* Receives a checkpoint record filled with where the run stands (its
 * arrays valid for the call only); the receiver adds what its files hold
 * and writes it. Nonzero stops the run as an I/O failure (err set). */
typedef int (*sc_checkpoint_sink)(void *ctx, sc_checkpoint *ck, char *err, size_t errlen);

typedef struct sc_checkpoints {
  const sc_config *cfg;
  sc_checkpoint_sink sink; /* NULL: no checkpoints */
  void *ctx;
  double next;             /* the next multiple of output.checkpoint_every */
  const sc_checkpoint *resumed; /* the record this run resumed from, or NULL */
  const double *mass0;     /* n: the initial volumes */
} sc_checkpoints;

void sc_checkpoints_init(sc_checkpoints *cp, const sc_config *cfg, sc_checkpoint_sink sink, void *ctx, double t0,
                         const sc_checkpoint *resumed, const double *mass0);
/* At the output at t: due at the first output at or after each multiple of
 * checkpoint_every, and at the last; a stop asked for makes one due anyway.
 * A due checkpoint moves the next multiple on. */
int sc_checkpoints_due(sc_checkpoints *cp, double t, int last, int stop);
/* Writes the record: the stepper's time and state, the event part's arming,
 * the next output's index next_k of the schedule, the counters in report
 * (updated: checkpoints, t_checkpoint), signal (0 or the one asking).
 * 0, or -1 with err set. */
int sc_checkpoints_take(sc_checkpoints *cp, const sc_stepper *s, const sc_events *ev, const sc_output_schedule *out,
                        long next_k, sc_run_report *report, int signal, double wall0, char *err, size_t errlen);

#endif
