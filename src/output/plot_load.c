/* The pictures on the core's side: each function of plot.h and lines.h
 * loads segcrush_plot.so (module.h) and calls its own there, so a process
 * loads PLplot only when it draws. A module that cannot be loaded is a
 * picture that cannot be written: -1 for the line plots, 3 for the others
 * (their "cannot write" code). */
#include "output/plot_module.h"
#include "physics/velocity.h"

static const sc_plot_module *plot_module(const char *what, char *err, size_t errlen) {
  return sc_module_load("plot", what, sizeof(sc_plot_module), NULL, err, errlen);
}

int sc_plot_loglog(const char *path, const char *title, const char *xlabel, const char *ylabel,
                   const sc_plot_series *series, int nseries, char *err, size_t errlen) {
  const sc_plot_module *m = plot_module(path, err, errlen);
  return m ? m->loglog(path, title, xlabel, ylabel, series, nseries, err, errlen) : -1;
}

int sc_plot_semilogx(const char *path, const char *title, const char *xlabel, const char *ylabel,
                     const sc_plot_series *series, int nseries, char *err, size_t errlen) {
  const sc_plot_module *m = plot_module(path, err, errlen);
  return m ? m->semilogx(path, title, xlabel, ylabel, series, nseries, err, errlen) : -1;
}

int sc_plot_linear(const char *path, const char *title, const char *xlabel, const char *ylabel,
                   const sc_plot_series *series, int nseries, const char *const *xnames, int nxnames, char *err,
                   size_t errlen) {
  const sc_plot_module *m = plot_module(path, err, errlen);
  return m ? m->linear(path, title, xlabel, ylabel, series, nseries, xnames, nxnames, err, errlen) : -1;
}

int sc_plot_fit(const char *fit_dir, const char *out_dir, char *err, size_t errlen) {
  const sc_plot_module *m = plot_module(out_dir, err, errlen);
  return m ? m->fit(fit_dir, out_dir, err, errlen) : 3;
}

int sc_plot_run(const char *run_dir, const sc_config *cfg, const char *other_dir, const sc_config *other,
                const char *out_dir, const sc_plot_options *opt, char *err, size_t errlen) {
  const sc_plot_module *m = plot_module(out_dir, err, errlen);
  return m ? m->run(run_dir, cfg, other_dir, other, out_dir, opt, err, errlen) : 3;
}

int sc_plot_snapshots(const char *run_dir, const sc_config *cfg, const double *times, int ntimes, int frames,
                      const sc_plot_options *opt, const char *out_dir, char *err, size_t errlen) {
  const sc_plot_module *m = plot_module(out_dir, err, errlen);
  sc_plot_options with = opt ? *opt : (sc_plot_options){0};
  with.velocity_u = sc_velocity_u;
  return m ? m->snapshots(run_dir, cfg, times, ntimes, frames, &with, out_dir, err, errlen) : 3;
}

int sc_plot_tribreak(const char *dir, const char *out_dir, char *err, size_t errlen) {
  const sc_plot_module *m = plot_module(out_dir, err, errlen);
  return m ? m->tribreak(dir, out_dir, err, errlen) : 3;
}

int sc_plot_workprec(const char *dir, const char *out_dir, char *err, size_t errlen) {
  const sc_plot_module *m = plot_module(out_dir, err, errlen);
  return m ? m->workprec(dir, out_dir, err, errlen) : 3;
}

int sc_plot_small_multiples(const char *png, const char *title, const char *species, const sc_plot_panel *panels,
                            int npanels, int rows, int cols, char *err, size_t errlen) {
  const sc_plot_module *m = plot_module(png, err, errlen);
  return m ? m->small_multiples(png, title, species, panels, npanels, rows, cols, err, errlen) : 3;
}

int sc_plot_distance(const char *png, const char *const *dirs, int ndirs, char *err, size_t errlen) {
  const sc_plot_module *m = plot_module(png, err, errlen);
  return m ? m->distance(png, dirs, ndirs, err, errlen) : 3;
}

int sc_plot_sweep_distance(const char *png, const char *title, const char *const *dirs, const char *const *labels,
                           int ndirs, char *err, size_t errlen) {
  const sc_plot_module *m = plot_module(png, err, errlen);
  return m ? m->sweep_distance(png, title, dirs, labels, ndirs, err, errlen) : 3;
}
