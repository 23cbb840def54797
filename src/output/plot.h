/* Pictures through PLplot's pngcairo driver. */
#ifndef SC_PLOT_H
#define SC_PLOT_H

#include <stddef.h>

typedef struct sc_plot_series {
  const char *label;
  int n;
  const double *x, *y; /* positive: both axes are logarithmic */
} sc_plot_series;

/* A log-log line plot with one labelled line per series. Returns 0, or -1
 * with err set (no pngcairo driver, file not writable). PLplot ends the
 * process on its own internal errors, so everything it could refuse is
 * checked first. */
int sc_plot_loglog(const char *path, const char *title, const char *xlabel, const char *ylabel,
                   const sc_plot_series *series, int nseries, char *err, size_t errlen);

#endif
