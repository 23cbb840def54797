/* Line pictures whose series are drawn in more ways than the plain line
 * plots of plot.h: measurements as symbols with error bars, lines without
 * symbols, and series that share a colour (a species' data and its model).
 * Inside the plot module only (plot.c draws, fitplot.c uses it). */
#ifndef SC_PLOT_LOOKS_H
#define SC_PLOT_LOOKS_H

#include <stddef.h>

#include "output/plot.h"

/* SC_PLOT_LINE: a line with a symbol at some points (about 12); POINTS: a
 * symbol at every point and no line (measurements); PLAIN: a line alone */
enum { SC_PLOT_LINE, SC_PLOT_POINTS, SC_PLOT_PLAIN };

typedef struct sc_plot_look {
  int look;           /* SC_PLOT_LINE, SC_PLOT_POINTS or SC_PLOT_PLAIN */
  int colour;         /* 0: the series' own by its place; k > 0: the k-th colour, shared by series that belong together */
  const double *yerr; /* NULL, or n half-lengths of error bars (y - yerr to y + yerr; linear y only) */
} sc_plot_look;

/* sc_plot_linear (logy 0) or linear x and logarithmic y (logy 1) with each
 * series drawn as looks[s] says (a series with an empty label has no legend
 * entry). Same return values as sc_plot_linear. */
int sc_plot_looks(const char *path, const char *title, const char *xlabel, const char *ylabel, const sc_plot_series *series,
                  const sc_plot_look *looks, int nseries, int logy, char *err, size_t errlen);

#endif
