/* The time loop's monitors (PETSc TS's TSMonitor, in our terms): the output
 * schedule, the hand-over of each output to the sinks (tables, run.nc,
 * triggers.csv), the checks of model.md section 8 on every output (heun:
 * every step), and the progress line. */
#ifndef SC_MONITORS_H
#define SC_MONITORS_H

#include <stddef.h>

#include "events.h"
#include "observables.h"
#include "numerics/kt.h"
#include "output/checkpoint.h"

/* Receives each output: time and the recorded column phi (nz x n,
 * cell-major: the central column of a 2D grid, model.md section 5), and on
 * a 2D grid the whole field (nx * nz x n, column after column; else NULL).
 * Nonzero stops the run as an I/O failure (err set). */
typedef int (*sc_output_sink)(void *ctx, double t, const double *phi, const double *field, char *err, size_t errlen);
/* Receives every trigger's state at each output (nrows rows, see
 * sc_trigger_row). Nonzero stops the run as an I/O failure. */
typedef int (*sc_trigger_sink)(void *ctx, double t, const sc_trigger_row *rows, int nrows, char *err, size_t errlen);

/* An output sink that keeps every output in memory: set frame = nz * n and
 * the rest to zero; each output appends a frame and counts it. */
typedef struct sc_history {
  double *data;
  size_t len, cap, frame;
  long count;
} sc_history;
int sc_history_sink(void *ctx, double t, const double *phi, const double *field, char *err, size_t errlen);

/* The recorded column of a full field (ncells x n) into col (nz x n): the
 * middle column for odd nx, the mean of columns nx/2 - 1 and nx/2 for even. */
void sc_central_column(const sc_config *cfg, const double *field, double *col);

/* The output times: output k at t_base + (k - k_base) output_dt for k up to
 * nout, then t_end when it is not one of them (extra). A resume keeps the
 * series, or starts a new one at its time when the interval changed. */
typedef struct sc_output_schedule {
  double t_base, dt;
  long k_base;
  long k;        /* the next output's index */
  long nout;     /* the last index of the series */
  int extra;     /* t_end follows the series as output nout + 1 */
  double t_end;
} sc_output_schedule;

void sc_output_schedule_init(sc_output_schedule *s, const sc_config *cfg, const sc_checkpoint *ck);
/* The next output's time; HUGE_VAL after the last. */
double sc_output_next_time(const sc_output_schedule *s);
/* 1 when the next output is the run's last. */
int sc_output_is_last(const sc_output_schedule *s);

/* Where the outputs go (each sink may be NULL), and their one context. */
typedef struct sc_monitor_sinks {
  sc_output_sink output;
  sc_trigger_sink triggers;
  sc_observable_sink observables;
  void *ctx;
} sc_monitor_sinks;

typedef struct sc_monitors {
  const sc_config *cfg;
  sc_operator *op;
  double *phi; /* ncells x n full states: the operator's scratch */
  double *col; /* nz x n: the recorded column (2D: its own buffer; 1D: phi) */
  sc_trigger_row *rows; /* the triggers' states, when the scene has triggers and a trigger sink */
  sc_monitor_sinks sinks;
  int *by_size_desc;   /* observables: the species in descending size */
  double *values;      /* observables: their values at one output */
  char failure[512]; /* what the last failed state check found */
  int progress;
  double wall0, last_progress;
  double t_start; /* where this process started: 0, or a checkpoint's time */
} sc_monitors;

/* 0, or -1 when memory runs out. */
int sc_monitors_init(sc_monitors *mon, const sc_config *cfg, sc_operator *op, int nroots, const sc_monitor_sinks *sinks,
                     int progress, double t_start);
void sc_monitors_free(sc_monitors *mon);

/* Finite and within [-phi_tol, 1 + phi_tol] in every cell of the evolved
 * state y; 1 with mon->failure naming the time, cell and species when not. */
int sc_monitors_check_state(sc_monitors *mon, double t, const double *y);
/* The output at t of the evolved state y: the sinks, the triggers'
 * states and the observables (ev may be NULL without triggers), and the largest |sum phi - 1| into *sum_error.
 * 0, or -1 with err set (an I/O failure). */
int sc_monitors_output(sc_monitors *mon, const sc_events *ev, double t, const double *y, double *sum_error, char *err,
                       size_t errlen);
/* The progress line (on a terminal only): the time reached, the steps, the
 * wall time, the simulated time per wall second, the ETA and the last checkpoint. */
void sc_monitors_progress(sc_monitors *mon, double t, long steps, double t_checkpoint, int final);
/* Seconds on the monotonic clock. */
double sc_monitors_now(void);

/* The per-species volume (mean over the cells) of full states phi. */
void sc_species_mass(const sc_config *cfg, const double *phi, double *mass);

#endif
