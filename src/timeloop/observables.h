/* A monitor of the time loop: the observe: list of a scene (config.h,
 * sc_observable) evaluated at every output, and the reductions of each
 * series that summary.json and sweep.csv carry (docs/verification.md,
 * "Observables"). */
#ifndef SC_OBSERVABLES_H
#define SC_OBSERVABLES_H

#include <stddef.h>

#include "config/config.h"
#include "events.h"
#include "output/writer.h"

/* Receives the observables' values at each output (cfg->nobservables, in
 * the observe: list's order). Nonzero stops the run as an I/O failure. */
typedef int (*sc_observable_sink)(void *ctx, double t, const double *values, int n, char *err, size_t errlen);

/* The segregation distance (thesis Fig. 3.8; docs/verification.md): half the
 * L1 distance of the recorded column col (nz x n) from the fully segregated
 * state with the same volumes, the species stacked by size, largest on top
 * (by_size_desc: the species in descending size). */
double sc_segregation_distance(const sc_config *cfg, const int *by_size_desc, const double *col);

/* Every observable at t into values: col the recorded column (nz x n),
 * field the whole grid (ncells x n; col itself on one column), ev the
 * event part (for kind: trigger), by_size_desc as above. */
void sc_observables_eval(const sc_config *cfg, const int *by_size_desc, const sc_events *ev, double t,
                         const double *col, const double *field, double *values);

/* The reductions of a series of count outputs: times t[k], values
 * v[k * stride] (the first output taken as the start). */
void sc_observable_reduce(const double *t, const double *v, size_t count, size_t stride, sc_observable_reduction *r);

#endif
