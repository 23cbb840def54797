#include "plot.h"

#include <math.h>
#include <plplot/plplot.h>
#include <stdio.h>
#include <string.h>

static int have_pngcairo(void) {
  const char *menu_store[128], *dev_store[128];
  const char **menu = menu_store, **devs = dev_store;
  int n = 128;
  plgDevs(&menu, &devs, &n); /* fills the arrays, n in: capacity, out: count */
  for (int i = 0; i < n; i++)
    if (strcmp(devs[i], "pngcairo") == 0) return 1;
  return 0;
}

static int plot_lines(const char *path, const char *title, const char *xlabel, const char *ylabel,
                      const sc_plot_series *series, int nseries, int logy, char *err, size_t errlen) {
  if (!have_pngcairo()) {
    snprintf(err, errlen, "%s: PLplot has no pngcairo driver (install plplot-driver-cairo)", path);
    return -1;
  }
  FILE *probe = fopen(path, "wb");
  if (!probe) {
    snprintf(err, errlen, "%s: cannot write", path);
    return -1;
  }
  fclose(probe);
  double xmin = INFINITY, xmax = -INFINITY, ymin = INFINITY, ymax = -INFINITY;
  for (int s = 0; s < nseries; s++)
    for (int i = 0; i < series[s].n; i++) {
      if (!(series[s].x[i] > 0) || !(series[s].y[i] > 0 || !logy) || !isfinite(series[s].x[i]) || !isfinite(series[s].y[i]))
        continue;
      xmin = fmin(xmin, log10(series[s].x[i]));
      xmax = fmax(xmax, log10(series[s].x[i]));
      ymin = fmin(ymin, logy ? log10(series[s].y[i]) : series[s].y[i]);
      ymax = fmax(ymax, logy ? log10(series[s].y[i]) : series[s].y[i]);
    }
  if (!(xmin <= xmax) || !(ymin <= ymax)) {
    snprintf(err, errlen, "%s: nothing to plot (no positive finite points)", path);
    return -1;
  }
  /* whole decades around the data (linear y: a margin) */
  xmin = floor(xmin - 0.05), xmax = ceil(xmax + 0.05);
  if (logy) ymin = floor(ymin - 0.05), ymax = ceil(ymax + 0.05);
  else {
    const double pad = 0.05 * (ymax - ymin > 0 ? ymax - ymin : 1);
    ymin -= pad, ymax += pad;
  }

  plsdev("pngcairo");
  plsfnam(path);
  plsetopt("geometry", "1000x720");
  plscol0(0, 255, 255, 255); /* white background, black axes */
  plscol0(15, 0, 0, 0);
  plinit();
  plcol0(15);
  plenv(xmin, xmax, ymin, ymax, 0, logy ? 30 : 10); /* 30: log x and log y; 10: log x */
  pllab(xlabel, ylabel, title);
  static const int colours[] = {1, 3, 9, 4, 8, 12, 13, 10};
  static const char *const marks[] = {"#(840)", "#(841)", "#(842)", "#(844)", "#(851)", "#(852)", "#(853)", "#(854)"};
  int opt[16], tcol[16], lcol[16], lsty[16], scol[16], snum[16];
  double lwid[16], sscale[16];
  const char *text[16], *sym[16];
  const int nl = nseries < 16 ? nseries : 16;
  for (int s = 0; s < nl; s++) {
    double lx[256], ly[256];
    int k = 0;
    for (int i = 0; i < series[s].n && k < 256; i++)
      if (series[s].x[i] > 0 && (series[s].y[i] > 0 || !logy) && isfinite(series[s].x[i]) && isfinite(series[s].y[i])) {
        lx[k] = log10(series[s].x[i]);
        ly[k++] = logy ? log10(series[s].y[i]) : series[s].y[i];
      }
    const int colour = colours[s % 8];
    plcol0(colour);
    plwidth(2);
    if (k > 1) plline(k, lx, ly);
    plstring(k, lx, ly, marks[s % 8]);
    opt[s] = PL_LEGEND_LINE | PL_LEGEND_SYMBOL;
    tcol[s] = 15;
    lcol[s] = scol[s] = colour;
    lsty[s] = 1;
    lwid[s] = 2;
    sscale[s] = 1;
    snum[s] = 1;
    text[s] = series[s].label;
    sym[s] = marks[s % 8];
  }
  plcol0(15);
  plwidth(1);
  double lw, lh;
  pllegend(&lw, &lh, PL_LEGEND_BACKGROUND | PL_LEGEND_BOUNDING_BOX, PL_POSITION_TOP | PL_POSITION_RIGHT | PL_POSITION_INSIDE,
           0.02, 0.02, 0.08, 0, 15, 1, 0, 0, nl, opt, 1.0, 1.0, 2.0, 0.0, tcol, text, NULL, NULL, NULL, NULL, lcol,
           lsty, lwid, scol, sscale, snum, sym);
  plend();
  return 0;
}

int sc_plot_loglog(const char *path, const char *title, const char *xlabel, const char *ylabel,
                   const sc_plot_series *series, int nseries, char *err, size_t errlen) {
  return plot_lines(path, title, xlabel, ylabel, series, nseries, 1, err, errlen);
}

int sc_plot_semilogx(const char *path, const char *title, const char *xlabel, const char *ylabel,
                     const sc_plot_series *series, int nseries, char *err, size_t errlen) {
  return plot_lines(path, title, xlabel, ylabel, series, nseries, 0, err, errlen);
}

/* ---- heat maps of a run ---- */

#include <stdlib.h>

#include "output/writer.h"
#include "scene/scene.h"

typedef struct run_data {
  int n, nz, nt;
  double *t;   /* nt */
  double *phi; /* nt x nz x n */
} run_data;

static int read_column(const char *path, const sc_config *c, run_data *d, char *err, size_t errlen) {
  FILE *f = fopen(path, "r");
  if (!f) {
    snprintf(err, errlen, "%s: cannot open (is this a run directory?)", path);
    return 2;
  }
  const size_t linecap = 64 + (size_t)c->n * 32;
  char *line = malloc(linecap);
  size_t cap = 64;
  d->n = c->n;
  d->nz = c->nz;
  d->nt = 0;
  d->t = malloc(cap * sizeof *d->t);
  d->phi = malloc(cap * (size_t)c->nz * c->n * sizeof *d->phi);
  int rc = 0;
  if (!line || !d->t || !d->phi || !fgets(line, (int)linecap, f) || strncmp(line, "t,z,", 4)) {
    snprintf(err, errlen, "%s: not a segcrush column.csv (header t,z,<names>)", path);
    rc = 2;
  }
  long row = 0;
  while (!rc && fgets(line, (int)linecap, f)) {
    const long k = row / c->nz, i = row % c->nz;
    if (k >= (long)cap) {
      cap *= 2;
      double *nt = realloc(d->t, cap * sizeof *d->t);
      double *np = nt ? realloc(d->phi, cap * (size_t)c->nz * c->n * sizeof *d->phi) : NULL;
      if (nt) d->t = nt;
      if (!np) {
        snprintf(err, errlen, "out of memory reading %s", path);
        rc = 3;
        break;
      }
      d->phi = np;
    }
    char *p = line, *end;
    const double t = strtod(p, &end);
    if (end == p || *end != ',') rc = 2;
    d->t[k] = t;
    p = end + 1;
    strtod(p, &end); /* z */
    if (end == p || *end != ',') rc = 2;
    for (int q = 0; !rc && q < c->n; q++) {
      p = end + 1;
      d->phi[((size_t)k * c->nz + (size_t)i) * c->n + q] = strtod(p, &end);
      if (end == p) rc = 2;
    }
    if (rc) snprintf(err, errlen, "%s:%ld: malformed row", path, row + 2);
    row++;
  }
  if (!rc && (row == 0 || row % c->nz)) {
    snprintf(err, errlen, "%s: %ld rows is not a whole number of output times of %d cells", path, row, c->nz);
    rc = 2;
  }
  d->nt = (int)(row / c->nz);
  free(line);
  fclose(f);
  return rc;
}

static void viridis(void) {
  /* viridis at nine stops (matplotlib's map), interpolated in RGB */
  static const double pos[9] = {0, 0.125, 0.25, 0.375, 0.5, 0.625, 0.75, 0.875, 1};
  static const double r[9] = {68, 71, 59, 44, 33, 39, 92, 170, 253};
  static const double g[9] = {1, 44, 81, 113, 144, 173, 200, 220, 231};
  static const double b[9] = {84, 122, 139, 142, 141, 129, 99, 50, 37};
  double rr[9], gg[9], bb[9];
  for (int i = 0; i < 9; i++) rr[i] = r[i] / 255, gg[i] = g[i] / 255, bb[i] = b[i] / 255;
  plscmap1n(256);
  plscmap1l(1, 9, pos, rr, gg, bb, NULL);
}

/* One map in the current subpage: t across, z up, phi in [0, 1]. */
/* blue - white - red for signed differences */
static void diverging(void) {
  static const double pos[3] = {0, 0.5, 1}, r[3] = {0.13, 1, 0.70}, g[3] = {0.40, 1, 0.09}, b[3] = {0.67, 1, 0.17};
  plscmap1n(256);
  plscmap1l(1, 3, pos, r, g, b, NULL);
}

typedef struct map_style {
  double vmin, vmax;
  const char *label;   /* colour-bar label */
  void (*colours)(void);
} map_style;

/* One map in the current subpage: t across, z up, values in [vmin, vmax]. */
/* vp: the map's viewport in normalised page coordinates {x0, x1, y0, y1}. One
 * page with explicit viewports, not PLplot subpages: plcolorbar placed every
 * bar of a subpage layout at the same spot. */
static void draw_map(const run_data *d, int species, const char *title, double char_scale, const map_style *st,
                     const double vp[4]) {
  const int nt = d->nt, nz = d->nz;
  double **img = malloc((size_t)nt * sizeof *img);
  double *cells = malloc((size_t)nt * nz * sizeof *cells);
  if (!img || !cells) {
    free(img);
    free(cells);
    return;
  }
  for (int k = 0; k < nt; k++) {
    img[k] = cells + (size_t)k * nz;
    for (int i = 0; i < nz; i++) img[k][i] = d->phi[((size_t)k * nz + (size_t)i) * d->n + species];
  }
  const double t0 = d->t[0], t1 = nt > 1 ? d->t[nt - 1] : d->t[0] + 1;
  plschr(0, char_scale);
  plvpor(vp[0], vp[1], vp[2], vp[3]);
  plwind(t0, t1, 0, 1);
  plimagefr((const double *const *)img, nt, nz, t0, t1, 0, 1, st->vmin, st->vmax, st->vmin, st->vmax, NULL, NULL);
  plcol0(15);
  plbox("bcnst", 0, 0, "bcnstv", 0, 0);
  pllab("t", "z", title);
  /* the colour bar beside the map */
  const char *axis_opts[] = {"bcvtm"};
  const char *labels[] = {st->label};
  int label_opts[] = {PL_COLORBAR_LABEL_TOP};
  double ticks[] = {(st->vmax - st->vmin) / 5};
  int sub_ticks[] = {5};
  int n_values[] = {2};
  const double range[] = {st->vmin, st->vmax};
  const double *values[] = {range};
  double w, h;
  plcolorbar(&w, &h, PL_COLORBAR_IMAGE, PL_POSITION_RIGHT | PL_POSITION_VIEWPORT | PL_POSITION_OUTSIDE, 0.03, 0,
             0.04, 1.0, 0, 15, 1, 0, 0, 0, 0, 1, label_opts, labels, 1, axis_opts, ticks, sub_ticks, n_values,
             values);
  plschr(0, 1);
  free(img);
  free(cells);
}

static int begin_page(const char *path, int nx, int ny, int width, int height, const map_style *st, char *err,
                      size_t errlen) {
  FILE *probe = fopen(path, "wb");
  if (!probe) {
    snprintf(err, errlen, "%s: cannot write", path);
    return 3;
  }
  fclose(probe);
  char geometry[32];
  snprintf(geometry, sizeof geometry, "%dx%d", width, height);
  plsdev("pngcairo");
  plsfnam(path);
  plsetopt("geometry", geometry);
  plscol0(0, 255, 255, 255);
  plscol0(15, 0, 0, 0);
  plssub(nx, ny);
  plinit();
  st->colours();
  return 0;
}

/* prefix_<name>.png per species and prefix_all_species.png (or all_species.png) */
static int draw_set(const run_data *d, const sc_config *c, const char *out_dir, const char *prefix,
                    const char *what, const map_style *st, char *err, size_t errlen) {
  char path[4096];
  int rc = 0;
  for (int k = 0; !rc && k < c->n; k++) {
    char name[512], title[256];
    snprintf(name, sizeof name, "%s_%s.png", prefix, c->names[k]);
    if (sc_path_join(path, sizeof path, out_dir, name)) {
      snprintf(err, errlen, "%s: path too long", out_dir);
      return 3;
    }
    rc = begin_page(path, 1, 1, 900, 600, st, err, errlen);
    if (rc) break;
    pladv(0);
    snprintf(title, sizeof title, "%s: %s of %s (d = %g)", c->name, what, c->names[k], c->sizes[k]);
    const double vp[4] = {0.14, 0.78, 0.16, 0.88};
    draw_map(d, k, title, 1.0, st, vp);
    plend();
  }
  if (rc) return rc;
  /* the panel, in descending size (thesis Figs. D.1-D.25) */
  int *order = malloc((size_t)c->n * sizeof *order);
  if (!order) {
    snprintf(err, errlen, "out of memory");
    return 3;
  }
  sc_species_by_size(c, order, 1);
  const int cols = c->n <= 3 ? c->n : (c->n <= 8 ? 2 : 3), rows = (c->n + cols - 1) / cols;
  char name[512];
  snprintf(name, sizeof name, "%s.png", strcmp(prefix, "phi") ? "all_species_diff" : "all_species");
  sc_path_join(path, sizeof path, out_dir, name);
  rc = begin_page(path, 1, 1, 600 * cols, 400 * rows, st, err, errlen);
  if (!rc) pladv(0);
  for (int p = 0; !rc && p < c->n; p++) {
    char title[256];
    snprintf(title, sizeof title, "(%c) %s, d = %g", p < 26 ? 'a' + p : '?', c->names[order[p]], c->sizes[order[p]]);
    const int col = p % cols, row = p / cols;
    const double x0 = (double)col / cols, y0 = 1 - (double)(row + 1) / rows;
    const double vp[4] = {x0 + 0.14 / cols, x0 + 0.74 / cols, y0 + 0.20 / rows, y0 + 0.84 / rows};
    /* characters scale with the page: shrink them with the grid */
    const double chars = fmin(0.9, fmax(0.35, 1.3 / (cols > rows ? cols : rows)));
    draw_map(d, order[p], title, chars, st, vp);
  }
  if (!rc) plend();
  free(order);
  return rc;
}

static int load_run(const char *run_dir, sc_scene **scene, run_data *d, char *err, size_t errlen) {
  char path[4096];
  if (sc_path_join(path, sizeof path, run_dir, "scene.resolved.yaml")) {
    snprintf(err, errlen, "%s: path too long", run_dir);
    return 2;
  }
  if (sc_scene_load(path, NULL, 0, scene, err, errlen)) return 2;
  sc_path_join(path, sizeof path, run_dir, "column.csv");
  return read_column(path, sc_scene_config(*scene), d, err, errlen);
}

int sc_plot_run(const char *run_dir, const char *other_dir, const char *out_dir, char *err, size_t errlen) {
  sc_scene *scene = NULL, *other = NULL;
  run_data d = {0}, e = {0};
  int rc = load_run(run_dir, &scene, &d, err, errlen);
  if (!rc && other_dir) rc = load_run(other_dir, &other, &e, err, errlen);
  const sc_config *c = scene ? sc_scene_config(scene) : NULL;
  double dmax = 0;
  if (!rc && other) {
    /* the difference run - other, species matched by name */
    const sc_config *o = sc_scene_config(other);
    if (o->nz != c->nz || o->n != c->n || e.nt != d.nt) {
      snprintf(err, errlen, "%s and %s differ in cells, species or output times (%d/%d, %d/%d, %d/%d)", run_dir,
               other_dir, c->nz, o->nz, c->n, o->n, d.nt, e.nt);
      rc = 2;
    }
    for (int k = 0; !rc && k < d.nt; k++)
      if (d.t[k] != e.t[k]) {
        snprintf(err, errlen, "%s and %s have different output times (%.17g and %.17g)", run_dir, other_dir, d.t[k],
                 e.t[k]);
        rc = 2;
      }
    for (int q = 0; !rc && q < c->n; q++) {
      int r = -1;
      for (int j = 0; j < o->n; j++)
        if (!strcmp(c->names[q], o->names[j])) r = j;
      if (r < 0) {
        snprintf(err, errlen, "species %s of %s is not in %s", c->names[q], run_dir, other_dir);
        rc = 2;
        break;
      }
      for (size_t cell = 0; cell < (size_t)d.nt * c->nz; cell++) {
        d.phi[cell * c->n + q] -= e.phi[cell * o->n + r];
        dmax = fmax(dmax, fabs(d.phi[cell * c->n + q]));
      }
    }
  }
  if (!rc && !have_pngcairo()) {
    snprintf(err, errlen, "PLplot has no pngcairo driver (install plplot-driver-cairo)");
    rc = 3;
  }
  if (!rc && sc_mkdir_p(out_dir, err, errlen)) rc = 3;
  if (!rc) {
    if (other) {
      const double m = dmax > 0 ? dmax : 1e-300;
      const map_style st = {-m, m, "#gDφ", diverging};
      rc = draw_set(&d, c, out_dir, "diff", "difference of #gf", &st, err, errlen);
    } else {
      const map_style st = {0, 1, "#gf", viridis};
      rc = draw_set(&d, c, out_dir, "phi", "#gf", &st, err, errlen);
    }
  }
  free(d.t), free(d.phi), free(e.t), free(e.phi);
  sc_scene_free(&scene);
  sc_scene_free(&other);
  return rc;
}

int sc_plot_workprec(const char *dir, const char *out_dir, char *err, size_t errlen) {
  static const char *const methods[] = {"heun", "erk", "imex", "bdf"};
  char path[4096];
  if (sc_path_join(path, sizeof path, dir, "workprec.csv")) {
    snprintf(err, errlen, "%s: path too long", dir);
    return 2;
  }
  FILE *f = fopen(path, "r");
  if (!f) {
    snprintf(err, errlen, "%s: cannot open", path);
    return 2;
  }
  double xs[4][64], ys[4][64];
  int counts[4] = {0};
  char line[512];
  int rc = 0;
  if (!fgets(line, sizeof line, f) || strncmp(line, "method,setting,err_max,err_rms,wall_s", 37)) {
    snprintf(err, errlen, "%s: not a segcrush workprec.csv", path);
    rc = 2;
  }
  while (!rc && fgets(line, sizeof line, f)) {
    char method[16] = "", setting[64] = "";
    double emax, erms, wall;
    if (sscanf(line, "%15[^,],%63[^,],%lf,%lf,%lf", method, setting, &emax, &erms, &wall) != 5) {
      snprintf(err, errlen, "%s: malformed row '%.60s'", path, line);
      rc = 2;
      break;
    }
    for (int m = 0; m < 4; m++)
      if (!strcmp(method, methods[m]) && counts[m] < 64) {
        xs[m][counts[m]] = wall;
        ys[m][counts[m]++] = emax;
      }
  }
  fclose(f);
  if (rc) return rc;
  sc_plot_series series[4];
  int ns = 0;
  for (int m = 0; m < 4; m++)
    if (counts[m]) {
      series[ns] = (sc_plot_series){methods[m], counts[m], xs[m], ys[m]};
      ns++;
    }
  if (!ns) {
    snprintf(err, errlen, "%s: no rows", path);
    return 2;
  }
  if (sc_mkdir_p(out_dir, err, errlen)) return 3;
  sc_path_join(path, sizeof path, out_dir, "workprec.png");
  return sc_plot_loglog(path, "max error against wall time", "wall time [s]", "max error over t, z, species", series,
                        ns, err, errlen)
             ? 3
             : 0;
}
