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

/* The same with a linear y axis (log x), e.g. cumulative distributions. */
int sc_plot_semilogx(const char *path, const char *title, const char *xlabel, const char *ylabel,
                     const sc_plot_series *series, int nseries, char *err, size_t errlen);

/* Heat maps of phi_nu(z, t) from a run directory (its column.csv and
 * scene.resolved.yaml): out_dir/phi_<name>.png per species and
 * out_dir/all_species.png with every species in descending size, t across,
 * z up, viridis, colour bar 0-1. With other_dir, the difference run - other
 * (species matched by name, so runs in another species order compare) with
 * a symmetric colour bar: diff_<name>.png and all_species_diff.png. Returns
 * 0; 2 when a run directory cannot be read or the runs do not match (nothing
 * written); 3 when writing fails. */
int sc_plot_run(const char *run_dir, const char *other_dir, const char *out_dir, char *err, size_t errlen);

/* The work-precision picture (out_dir/workprec.png) from a workprec
 * directory's workprec.csv. Same return codes. */
int sc_plot_workprec(const char *dir, const char *out_dir, char *err, size_t errlen);
#endif
