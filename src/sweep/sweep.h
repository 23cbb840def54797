/* Running a sweep (src/scene/sweep.h describes its members): every member
 * an ordinary run directory DIR/members/NAME written by sc_run, then
 * DIR/sweep.csv and DIR/sweep.json from the members' summary.json and
 * segregation.csv. How the members are executed is a separate choice that
 * never changes what they write (style.md, DifferentialEquations.jl
 * ensembles): in this process one after another (-j 1), in N forked
 * children dealt one member at a time (-j N), or dealt to MPI ranks by
 * rank 0 (sweep_mpi.c). */
#ifndef SC_SWEEP_RUN_H
#define SC_SWEEP_RUN_H

#include <signal.h>

#include "scene/sweep.h"

typedef struct sc_sweep_options {
  int jobs;     /* members at a time on this machine (1: in this process) */
  int quiet;    /* no progress line */
  int plot;     /* the sweep's pictures into DIR/plots */
  int mpi_rank, mpi_size; /* mpi_size > 1: deal through MPI (sweep_mpi.c) */
  const struct sc_mpi_module *mpi; /* the loaded MPI module when mpi_size > 1 (mpi_module.h) */
  const char *const *sets; /* the command line's --set, recorded in sweep.json */
  size_t nsets;
  /* a signal's number once one asks the sweep to stop (NULL: never): the
   * running members finish their step, checkpoint and stop; no new one
   * starts; a later run of the sweep resumes the interrupted ones */
  const volatile sig_atomic_t *stop;
} sc_sweep_options;

/* What a member's run is recorded as. */
enum { SC_MEMBER_NOT_RUN = -1 };
/* a member's status when a signal killed its process: SC_MEMBER_KILLED + the signal */
enum { SC_MEMBER_KILLED = 1000 };

/* Runs the sweep. Returns 0 when every member completed, 1 when any
 * failed (recorded in sweep.csv; the others ran), 3 when the sweep's own
 * files cannot be written, 128 + N when signal N stopped it. */
int sc_sweep_execute(const sc_sweep *sweep, const sc_sweep_options *options, char *err, size_t errlen);

/* ---- shared with the MPI dealer ---- */

/* Runs member i in this process (resuming it when a signal interrupted it
 * before with the same scene); its exit status (0, 1, 3, 128 + N; 2 cannot
 * happen after validation). */
int sc_sweep_run_member(const sc_sweep *sweep, size_t i, const volatile sig_atomic_t *stop);

/* The progress line: done, running and failed of the total. */
typedef struct sc_sweep_progress {
  size_t total, done, running, failed, skipped;
  double t0, last; /* start; the last line shown */
  int quiet, tty;
  const char *name;
} sc_sweep_progress;
void sc_sweep_progress_show(sc_sweep_progress *p, int final);
double sc_sweep_now(void);


#endif
