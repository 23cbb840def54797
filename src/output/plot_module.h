/* The table of segcrush_plot.so (module.h): the pictures (plot.c, lines.c:
 * every PLplot call of segcrush). The core's functions of the same names
 * (plot_load.c) load the module and call these. */
#ifndef SC_PLOT_MODULE_H
#define SC_PLOT_MODULE_H

#include "output/lines.h"
#include "output/module.h"
#include "output/plot.h"

typedef struct sc_plot_module {
  sc_module_header header;
  int (*loglog)(const char *path, const char *title, const char *xlabel, const char *ylabel,
                const sc_plot_series *series, int nseries, char *err, size_t errlen);
  int (*semilogx)(const char *path, const char *title, const char *xlabel, const char *ylabel,
                  const sc_plot_series *series, int nseries, char *err, size_t errlen);
  int (*run)(const char *run_dir, const sc_config *cfg, const char *other_dir, const sc_config *other,
             const char *out_dir, const sc_plot_options *opt, char *err, size_t errlen);
  int (*snapshots)(const char *run_dir, const sc_config *cfg, const double *times, int ntimes, int frames,
                   const sc_plot_options *opt, const char *out_dir, char *err, size_t errlen);
  int (*tribreak)(const char *dir, const char *out_dir, char *err, size_t errlen);
  int (*workprec)(const char *dir, const char *out_dir, char *err, size_t errlen);
  int (*small_multiples)(const char *png, const char *title, const char *species, const sc_plot_panel *panels,
                         int npanels, int rows, int cols, char *err, size_t errlen);
  int (*distance)(const char *png, const char *const *dirs, int ndirs, char *err, size_t errlen);
  int (*sweep_distance)(const char *png, const char *title, const char *const *dirs, const char *const *labels,
                        int ndirs, char *err, size_t errlen);
  int (*linear)(const char *path, const char *title, const char *xlabel, const char *ylabel,
                const sc_plot_series *series, int nseries, const char *const *xnames, int nxnames, char *err,
                size_t errlen);
  int (*fit)(const char *fit_dir, const char *out_dir, char *err, size_t errlen);
} sc_plot_module;

#endif
