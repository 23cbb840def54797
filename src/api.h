/* What the public API's implementation (src/api.c) shares with the rest:
 * sc_run with every output and event also handed to a caller's sinks (the
 * in-memory path when files are asked for as well), and the validation of
 * a sweep member that the command line and sc_sweep_run both make. */
#ifndef SC_API_H
#define SC_API_H

#include "simulate.h"

typedef struct sc_run_tee {
  sc_output_sink sink;        /* after the files took the output; may be NULL */
  sc_event_sink event_sink;   /* before events.csv takes the event; may be NULL */
  sc_observable_sink observable_sink; /* after observables.csv took them; may be NULL */
  void *ctx;
} sc_run_tee;

/* sc_run, outputs and events also to tee (NULL: sc_run itself). */
sc_status sc_run_teed(const sc_scene *scene, const sc_run_options *options, const sc_run_tee *tee,
                      sc_run_report *report, char *err, size_t errlen);

/* A sweep member's validation beyond its keys: solver.dt: auto resolved,
 * then the pre-flight checks of a run (heun's stability limit). */
sc_status sc_sweep_prepare_member(sc_scene **scene, char *err, size_t errlen);

#endif
