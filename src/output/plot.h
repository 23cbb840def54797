/* Pictures through PLplot's pngcairo driver. */
#ifndef SC_PLOT_H
#define SC_PLOT_H

#include <stddef.h>

#include "config/config.h"

typedef struct sc_plot_series {
  const char *label;
  int n;
  const double *x, *y;               /* positive: both axes are logarithmic */
  const char *const *point_labels;   /* NULL, or n short texts written beside the points */
} sc_plot_series;

/* A log-log line plot with one labelled line per series (Okabe-Ito colours,
 * each line its own dash pattern and symbol, the legend outside the axes). Returns 0, or -1
 * with err set (no pngcairo driver, file not writable). PLplot ends the
 * process on its own internal errors, so everything it could refuse is
 * checked first. */
int sc_plot_loglog(const char *path, const char *title, const char *xlabel, const char *ylabel,
                   const sc_plot_series *series, int nseries, char *err, size_t errlen);

/* The same with a linear y axis (log x), e.g. cumulative distributions. */
int sc_plot_semilogx(const char *path, const char *title, const char *xlabel, const char *ylabel,
                     const sc_plot_series *series, int nseries, char *err, size_t errlen);

/* The same on linear axes, e.g. a sweep's outcome against a varied key;
 * with xnames (else NULL), x = 0 .. nxnames-1 are places named by them. */
int sc_plot_linear(const char *path, const char *title, const char *xlabel, const char *ylabel,
                   const sc_plot_series *series, int nseries, const char *const *xnames, int nxnames, char *err,
                   size_t errlen);

typedef struct sc_plot_options {
  /* 0 (the default): every map's colour bar spans that species' own range
   * (differences: +-its own largest); 1: one shared bar, 0-1 (differences:
   * +-the largest over all species) */
  int common_range;
  /* the velocity profile u(z, t) of the run (the core's sc_velocity_u, which
   * may evaluate a scene's expression: the module does not link the
   * physics), for the plate velocity in each snapshot's heading; set by the
   * core's loader */
  double (*velocity_u)(const sc_velocity *v, double z, double t);
} sc_plot_options;

/* Pictures of a run directory (its column.csv, and sizes.csv if there),
 * whose run description cfg the caller read from its scene.resolved.yaml:
 * heat maps of phi_nu(z, t), out_dir/phi_<name>.png per species and
 * out_dir/all_species.png with every species in descending size, t across,
 * z up, viridis, colour bar over each species' own range (opt->common_range:
 * 0-1), titles naming the case, D, P0 and pressure form; out_dir/terminal_profiles.png, every
 * species' phi(z) at the last output (the first dashed; thesis Fig. 4.8);
 * and for a breakage run (with sizes.csv) out_dir/sizes_cdf.png, the
 * cumulative volume over grain size, one curve per distinct distribution
 * (thesis Fig. 5.5). With other (other_dir's description), only the
 * difference run - other (species matched by name, so runs in another
 * species order compare) with a symmetric colour bar: diff_<name>.png and
 * all_species_diff.png. opt may be NULL (the defaults). Returns 0; 2 when a
 * run directory cannot be read or the runs do not match (nothing written);
 * 3 when writing fails. */
int sc_plot_run(const char *run_dir, const sc_config *cfg, const char *other_dir, const sc_config *other,
                const char *out_dir, const sc_plot_options *opt, char *err, size_t errlen);

/* x-z snapshots of a 2D run from its field.csv (output.field: true): for
 * each time, the output nearest it as out_dir/snapshot_t<T>.png, every
 * species' map over x (across, the box's [0, lx]) and z (up), the top
 * plate's velocity u_s(t) in the heading; with frames = K > 0, every K-th
 * output as out_dir/frames/frame_NNNN.png (numbered from 0) and all of them
 * as out_dir/frames/animation.gif (libgd; 0.1 s a frame, looping). Colour
 * ranges over all outputs, per species (opt->common_range: 0-1). Same
 * return codes as sc_plot_run. */
int sc_plot_snapshots(const char *run_dir, const sc_config *cfg, const double *times, int ntimes, int frames,
                      const sc_plot_options *opt, const char *out_dir, char *err, size_t errlen);

/* The triangle model's picture (out_dir/cdf.png) again from a tribreak
 * directory's cdf.csv. Same return codes. */
int sc_plot_tribreak(const char *dir, const char *out_dir, char *err, size_t errlen);

/* The pictures of a fit directory (docs/fit.md) into out_dir, drawn from
 * its files alone: fit_t<T>.png per observed time, the data (residuals.csv:
 * value, sigma bars) and the best run's profile (best/column.csv, or
 * best/field.csv's column of each datum on a 2D grid) over z per species,
 * the model as the cell values it compares (steps); for observables data
 * fit_observables.png, data and best/observables.csv over t; residuals.png,
 * residuals.csv's residual over z (or t), one colour per time (or
 * observable); chi2.png, fit.csv's chi2 of every run over its evaluation
 * with the best so far. Returns 0; 2 when a file cannot be read (nothing
 * written); 3 when writing fails. */
int sc_plot_fit(const char *fit_dir, const char *out_dir, char *err, size_t errlen);

/* The work-precision picture (out_dir/workprec.png) from a workprec
 * directory's workprec.csv. Same return codes. */
int sc_plot_workprec(const char *dir, const char *out_dir, char *err, size_t errlen);
/* One panel of a page of small multiples: a run directory, its description,
 * its place (row, col from 0) and its title. */
typedef struct sc_plot_panel {
  const char *run_dir;
  const sc_config *cfg;
  int row, col;
  const char *title;
} sc_plot_panel;

/* One species' heat map phi(z, t) per run on one page (png) of rows x cols
 * panels, one colour range over all of them (viridis), titled title (a
 * sweep's small multiples: thesis Fig. 3.7, Appendix D). Returns 0; 2 when
 * a run cannot be read or lacks the species (nothing written); 3 when the
 * picture cannot be written. */
int sc_plot_small_multiples(const char *png, const char *title, const char *species, const sc_plot_panel *panels,
                            int npanels, int rows, int cols, char *err, size_t errlen);
#endif
