#include "plot.h"
#include "plot_looks.h"
#include "plot_text.h"

#include <math.h>
#include <plplot/plplot.h>
#include <stdio.h>
#include <stdlib.h>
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

/* ---- line plots ---- */

enum { LEGEND_TOP_RIGHT, LEGEND_BOTTOM_RIGHT, LEGEND_OUTSIDE };

/* How one line is drawn; colour is a cmap0 index. */
typedef struct line_style {
  int colour, dashes; /* dashes: pllsty 1 (solid) .. 8 */
  double width;
  const char *mark;   /* NULL: no symbols */
  int in_legend;
  int points;         /* a symbol at every point and no line (SC_PLOT_POINTS) */
  const double *yerr; /* NULL, or error bars (sc_plot_look) */
} line_style;

typedef struct line_axes {
  int logx, logy;
  int fixed_x, fixed_y; /* use x0..x1 / y0..y1 instead of the data's range */
  double x0, x1, y0, y1;
  int legend;
  int width, height;
  const char *const *xnames; /* NULL, or nxnames names written under x = 0, 1, ... instead of numbers */
  int nxnames;
} line_axes;

static const char *const marks[] = {"#(840)", "#(841)", "#(842)", "#(844)", "#(851)", "#(852)", "#(853)", "#(854)"};

static int usable(const line_axes *a, double x, double y) {
  return isfinite(x) && isfinite(y) && (!a->logx || x > 0) && (!a->logy || y > 0);
}

/* The generic picture behind every line plot: probes the file first because
 * PLplot ends the process on its own errors. palette: n extra cmap0 colours
 * from index 16 on (r, g, b in 0-255), or NULL. */
static int draw_lines(const char *path, const char *title, const char *xlabel, const char *ylabel,
                      const sc_plot_series *series, const line_style *style, int nseries, const line_axes *a,
                      const unsigned char (*palette)[3], int npalette, char *err, size_t errlen) {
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
      const double x = series[s].x[i], y = series[s].y[i];
      if (!usable(a, x, y)) continue;
      xmin = fmin(xmin, a->logx ? log10(x) : x), xmax = fmax(xmax, a->logx ? log10(x) : x);
      ymin = fmin(ymin, a->logy ? log10(y) : y), ymax = fmax(ymax, a->logy ? log10(y) : y);
      if (style[s].yerr && !a->logy && isfinite(style[s].yerr[i])) /* the error bars inside the axes */
        ymin = fmin(ymin, y - style[s].yerr[i]), ymax = fmax(ymax, y + style[s].yerr[i]);
    }
  if (!(xmin <= xmax) || !(ymin <= ymax)) {
    snprintf(err, errlen, "%s: nothing to plot (no %sfinite points)", path, a->logx || a->logy ? "positive " : "");
    return -1;
  }
  /* log axes: whole decades around the data; linear: a 5 % margin */
  double *lo[2] = {&xmin, &ymin}, *hi[2] = {&xmax, &ymax};
  const int logs[2] = {a->logx, a->logy};
  for (int k = 0; k < 2; k++) {
    if (logs[k]) {
      *lo[k] = floor(*lo[k] - 0.05), *hi[k] = ceil(*hi[k] + 0.05);
    } else {
      const double pad = 0.05 * (*hi[k] - *lo[k] > 0 ? *hi[k] - *lo[k] : fmax(fabs(*hi[k]), 1));
      *lo[k] -= pad, *hi[k] += pad;
    }
  }
  if (a->fixed_x) xmin = a->logx ? log10(a->x0) : a->x0, xmax = a->logx ? log10(a->x1) : a->x1;
  if (a->fixed_y) ymin = a->logy ? log10(a->y0) : a->y0, ymax = a->logy ? log10(a->y1) : a->y1;

  char geometry[32];
  snprintf(geometry, sizeof geometry, "%dx%d", a->width, a->height);
  plsdev("pngcairo");
  plsfnam(path);
  plsetopt("geometry", geometry);
  if (npalette > 0) plscmap0n(16 + npalette);
  plscol0(0, 255, 255, 255); /* white background, black axes */
  plscol0(15, 0, 0, 0);
  for (int k = 0; k < npalette; k++) plscol0(16 + k, palette[k][0], palette[k][1], palette[k][2]);
  plinit();
  pladv(0);
  plcol0(15);
  /* an outside legend needs room on the right of the axes */
  plvpor(a->logy ? 0.10 : 0.13, a->legend == LEGEND_OUTSIDE ? 0.66 : 0.92, 0.12, 0.90);
  plwind(xmin, xmax, ymin, ymax);
  if (a->logy) {
    plbox(a->logx ? "bclnst" : "bcnst", 0, 0, "bclnstv", 0, 0);
    pt_lab(xlabel, ylabel, title);
  } else {
    /* f: fixed-point tick labels, without the (x10^k) factor above the
     * axis that the page's top edge clips; the y label clear of them */
    plbox(a->xnames ? "bct" : a->logx ? "bclnst" : "bcnstf", a->xnames ? 1 : 0, 0, "bcnstvf", 0, 0);
    pt_lab(xlabel, NULL, title);
    pt_ylabel_at(ylabel, 6.5);
    if (a->xnames) {
      /* each name under its place, within the room between its neighbours */
      double vx0, vx1, vy0, vy1;
      pt_viewport(&vx0, &vx1, &vy0, &vy1);
      const double room = 0.95 * (vx1 - vx0) / (xmax - xmin);
      for (int k = 0; k < a->nxnames; k++) {
        char out[PT_MAX];
        pt_shorten(a->xnames[k], room, out);
        plmtex("b", 1.6, (k - xmin) / (xmax - xmin), 0.5, out);
        pt_log(room, pt_strl(out), "xtick", out);
      }
    }
  }
  enum { MAX_LEGEND = 32 };
  int opt[MAX_LEGEND], tcol[MAX_LEGEND], lcol[MAX_LEGEND], lsty[MAX_LEGEND], scol[MAX_LEGEND], snum[MAX_LEGEND];
  double lwid[MAX_LEGEND], sscale[MAX_LEGEND];
  const char *text[MAX_LEGEND], *sym[MAX_LEGEND];
  int nl = 0;
  double *lx, *ly;
  int rc = 0;
  for (int s = 0; s < nseries && !rc; s++) {
    const line_style *ls = &style[s];
    lx = malloc(sizeof *lx * (size_t)(series[s].n + 1));
    ly = malloc(sizeof *ly * (size_t)(series[s].n + 1));
    if (!lx || !ly) {
      snprintf(err, errlen, "%s: out of memory", path);
      rc = -1;
    }
    int k = 0;
    for (int i = 0; !rc && i < series[s].n; i++)
      if (usable(a, series[s].x[i], series[s].y[i])) {
        lx[k] = a->logx ? log10(series[s].x[i]) : series[s].x[i];
        ly[k++] = a->logy ? log10(series[s].y[i]) : series[s].y[i];
      }
    plcol0(ls->colour);
    plwidth(ls->width);
    pllsty(ls->dashes);
    if (k > 1 && !ls->points) plline(k, lx, ly);
    pllsty(1);
    if (ls->yerr && !a->logy && k == series[s].n) {
      plwidth(1);
      for (int i = 0; i < k; i++) {
        PLFLT x1 = lx[i], lo = ly[i] - ls->yerr[i], hi = ly[i] + ls->yerr[i];
        if (isfinite(ls->yerr[i])) plerry(1, &x1, &lo, &hi);
      }
      plwidth(ls->width);
    }
    if (ls->mark && ls->points) {
      plstring(k, lx, ly, ls->mark);
    } else if (ls->mark) {
      /* at most about 12 symbols a line, staggered from line to line: on a
       * fine grid, or where lines lie on one another, they would pile up */
      const int stride = k > 12 ? (k + 11) / 12 : 1;
      for (int i = nl % stride; i < k; i += stride) plstring(1, &lx[i], &ly[i], ls->mark);
    }
    if (series[s].point_labels && k == series[s].n) {
      /* each point's text just right of it and a little above, smaller than the axis labels */
      PLFLT xmin, xmax, ymin, ymax;
      plgvpw(&xmin, &xmax, &ymin, &ymax);
      plschr(0, 0.55);
      for (int i = 0; i < k; i++) {
        /* near the right-hand edge the text goes left of the point, where the axes do not clip it */
        const int left = lx[i] > xmax - 0.15 * (xmax - xmin);
        plptex(lx[i] + (left ? -0.012 : 0.012) * (xmax - xmin), ly[i] + 0.012 * (ymax - ymin), 1, 0, left ? 1 : 0,
               series[s].point_labels[i]);
      }
      plschr(0, 1.0);
    }
    free(lx), free(ly);
    if (ls->in_legend && nl < MAX_LEGEND) {
      opt[nl] = (ls->points ? 0 : PL_LEGEND_LINE) | (ls->mark ? PL_LEGEND_SYMBOL : 0);
      tcol[nl] = 15;
      lcol[nl] = scol[nl] = ls->colour;
      lsty[nl] = ls->dashes;
      lwid[nl] = ls->width;
      sscale[nl] = 1;
      snum[nl] = 1;
      text[nl] = series[s].label;
      sym[nl] = ls->mark ? ls->mark : "";
      nl++;
    }
  }
  plcol0(15);
  plwidth(1);
  if (nl && !rc) {
    double lw, lh;
    char fitted[MAX_LEGEND][PT_MAX];
    if (a->legend == LEGEND_OUTSIDE) pt_legend_texts(text, fitted, nl, 0.02, 0.05, 0.9);
    /* outside: in the page's free right-hand strip, level with the top of
     * the axes (PLplot's own outside corner placement puts it above them) */
    const int pos = a->legend == LEGEND_OUTSIDE       ? PL_POSITION_RIGHT | PL_POSITION_TOP | PL_POSITION_SUBPAGE
                    : a->legend == LEGEND_BOTTOM_RIGHT ? PL_POSITION_RIGHT | PL_POSITION_BOTTOM | PL_POSITION_INSIDE
                                                       : PL_POSITION_RIGHT | PL_POSITION_TOP | PL_POSITION_INSIDE;
    pllegend(&lw, &lh, PL_LEGEND_BACKGROUND | PL_LEGEND_BOUNDING_BOX, pos, 0.02, a->legend == LEGEND_OUTSIDE ? 0.10 : 0.02,
             a->legend == LEGEND_OUTSIDE ? 0.05 : 0.08, 0, 15, 1, 0, 0, nl, opt, 1.0,
             a->legend == LEGEND_OUTSIDE ? 0.9 : 1.0, 2.0, 0.0, tcol, text, NULL, NULL, NULL, NULL, lcol, lsty, lwid,
             scol, sscale, snum, sym);
  }
  plend();
  return rc;
}

/* the workprec and triangle pictures: Okabe-Ito colours (colour-blind safe,
 * no yellow), and each line its own dash pattern and symbol as well, so they
 * stay apart in grey; the legend outside the axes */
static int plot_lines(const char *path, const char *title, const char *xlabel, const char *ylabel,
                      const sc_plot_series *series, const sc_plot_look *looks, int nseries, int logx, int logy,
                      const char *const *xnames, int nxnames, char *err, size_t errlen) {
  static const unsigned char okabe_ito[7][3] = {{0, 0, 0},     {230, 159, 0}, {86, 180, 233}, {0, 158, 115},
                                                {0, 114, 178}, {213, 94, 0},  {204, 121, 167}};
  line_style style[32];
  const int n = nseries < 32 ? nseries : 32;
  for (int s = 0; s < n; s++) {
    const sc_plot_look lk = looks ? looks[s] : (sc_plot_look){SC_PLOT_LINE, 0, NULL};
    const int c = lk.colour > 0 ? lk.colour - 1 : s;
    style[s] = (line_style){16 + c % 7, lk.look == SC_PLOT_LINE ? 1 + s % 4 : 1, 2,
                            lk.look == SC_PLOT_PLAIN ? NULL : marks[c % 8], !looks || (series[s].label && *series[s].label),
                            lk.look == SC_PLOT_POINTS, lk.yerr};
  }
  const line_axes a = {.logx = logx, .logy = logy, .legend = LEGEND_OUTSIDE, .width = 1000, .height = 720,
                       .xnames = xnames, .nxnames = nxnames};
  return draw_lines(path, title, xlabel, ylabel, series, style, n, &a, okabe_ito, 7, err, errlen);
}

int sc_plot_loglog(const char *path, const char *title, const char *xlabel, const char *ylabel,
                   const sc_plot_series *series, int nseries, char *err, size_t errlen) {
  return plot_lines(path, title, xlabel, ylabel, series, NULL, nseries, 1, 1, NULL, 0, err, errlen);
}

int sc_plot_semilogx(const char *path, const char *title, const char *xlabel, const char *ylabel,
                     const sc_plot_series *series, int nseries, char *err, size_t errlen) {
  return plot_lines(path, title, xlabel, ylabel, series, NULL, nseries, 1, 0, NULL, 0, err, errlen);
}

int sc_plot_looks(const char *path, const char *title, const char *xlabel, const char *ylabel, const sc_plot_series *series,
                  const sc_plot_look *looks, int nseries, int logy, char *err, size_t errlen) {
  return plot_lines(path, title, xlabel, ylabel, series, looks, nseries, 0, logy, NULL, 0, err, errlen);
}

int sc_plot_linear(const char *path, const char *title, const char *xlabel, const char *ylabel,
                   const sc_plot_series *series, int nseries, const char *const *xnames, int nxnames, char *err,
                   size_t errlen) {
  return plot_lines(path, title, xlabel, ylabel, series, NULL, nseries, 0, 0, xnames, nxnames, err, errlen);
}

/* n colours along viridis, dark to light, stopping short of its pale yellow
 * end, which would vanish on white */
static void viridis_steps(int n, unsigned char (*rgb)[3]) {
  static const double r[9] = {68, 71, 59, 44, 33, 39, 92, 170, 253};
  static const double g[9] = {1, 44, 81, 113, 144, 173, 200, 220, 231};
  static const double b[9] = {84, 122, 139, 142, 141, 129, 99, 50, 37};
  for (int k = 0; k < n; k++) {
    const double u = (n > 1 ? 0.82 * k / (n - 1) : 0) * 8;
    const int i = u >= 8 ? 7 : (int)u;
    const double f = u - i;
    rgb[k][0] = (unsigned char)lround(r[i] + f * (r[i + 1] - r[i]));
    rgb[k][1] = (unsigned char)lround(g[i] + f * (g[i + 1] - g[i]));
    rgb[k][2] = (unsigned char)lround(b[i] + f * (b[i + 1] - b[i]));
  }
}

/* ---- heat maps of a run ---- */

#include "config/config.h"
#include "output/gif.h"
#include "output/paths.h"
#include "physics/velocity.h"

typedef struct run_data {
  int n, nz, nt;
  double *z;   /* nz cell centres, as column.csv gives them */
  double *t;   /* nt */
  double *phi; /* nt x nz x n */
  const char *xlabel; /* the maps' horizontal axis: NULL is t */
  double x_lo, x_hi;  /* with xlabel: that axis' span (the box's walls, not the first and last cell centres) */
} run_data;

/* Doubles the room for output times: t (cap) and a frame of `frame` values per time. 0 or -1. */
static int grow_times(size_t *cap, double **t, double **frames, size_t frame) {
  const size_t nc = 2 * *cap;
  double *nt = realloc(*t, nc * sizeof *nt);
  if (!nt) return -1;
  *t = nt;
  double *nf = realloc(*frames, nc * frame * sizeof *nf);
  if (!nf) return -1;
  *frames = nf;
  *cap = nc;
  return 0;
}

static int read_column(const char *path, const sc_config *c, run_data *d, char *err, size_t errlen) {
  FILE *f = fopen(path, "r");
  if (!f) {
    snprintf(err, errlen, "%s: cannot open (is this a run directory?)", path);
    return 2;
  }
  const size_t linecap = 160 + (size_t)c->n * 32; /* t, z, n fractions and a physical scene's t_s, z_m */
  char *line = malloc(linecap);
  size_t cap = 64;
  d->n = c->n;
  d->nz = c->nz;
  d->nt = 0;
  d->t = malloc(cap * sizeof *d->t);
  d->z = malloc((size_t)c->nz * sizeof *d->z);
  d->phi = malloc(cap * (size_t)c->nz * c->n * sizeof *d->phi);
  int rc = 0;
  if (!line || !d->t || !d->z || !d->phi || !fgets(line, (int)linecap, f) || strncmp(line, "t,z,", 4)) {
    snprintf(err, errlen, "%s: not a segcrush column.csv (header t,z,<names>)", path);
    rc = 2;
  }
  long row = 0;
  while (!rc && fgets(line, (int)linecap, f)) {
    const long k = row / c->nz, i = row % c->nz;
    if (k >= (long)cap && grow_times(&cap, &d->t, &d->phi, (size_t)c->nz * c->n)) {
      snprintf(err, errlen, "out of memory reading %s", path);
      rc = 3;
      break;
    }
    /* each field is read only after a comma ended the one before: a row cut
     * short (at the end of the buffer, too) never reads past its end */
    char *p = line, *end;
    const double t = strtod(p, &end);
    if (end == p || *end != ',') rc = 2;
    d->t[k] = t;
    double z = 0;
    if (!rc) {
      p = end + 1;
      z = strtod(p, &end);
      if (end == p || *end != ',') rc = 2;
    }
    if (k == 0) d->z[i] = z;
    for (int q = 0; !rc && q < c->n; q++) {
      if (q > 0 && *end != ',') {
        rc = 2;
        break;
      }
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

/* blue - white - red for signed differences */
static void diverging(void) {
  static const double pos[3] = {0, 0.5, 1}, r[3] = {0.13, 1, 0.70}, g[3] = {0.40, 1, 0.09}, b[3] = {0.67, 1, 0.17};
  plscmap1n(256);
  plscmap1l(1, 3, pos, r, g, b, NULL);
}

/* 1, 2 or 5 times a power of ten near r: colour-bar ticks that read well
 * whatever the range */
static double nice_step(double r) {
  if (!(r > 0) || !isfinite(r)) return 0; /* PLplot chooses */
  const double m = pow(10, floor(log10(r))), f = r / m;
  return (f < 1.5 ? 1 : f < 3.5 ? 2 : f < 7.5 ? 5 : 10) * m;
}

typedef struct map_style {
  double vmin, vmax;
  const char *label;   /* colour-bar label */
  void (*colours)(void);
  int per_species;     /* each map's own range instead of vmin..vmax */
} map_style;

/* A line of text centred across the whole page at height y (normalised page
 * coordinates), characters scaled by char_scale. */
static void figure_heading(const char *text, double y, double char_scale) {
  plvpor(0, 1, 0, 1);
  plwind(0, 1, 0, 1);
  plcol0(15);
  pt_heading(text, y, char_scale); /* smaller or on two lines when it would run off the page */
}

/* One map in the current subpage: t across, z up, values in [vmin, vmax]. */
/* vp: the map's viewport in normalised page coordinates {x0, x1, y0, y1}. One
 * page with explicit viewports, not PLplot subpages: plcolorbar placed every
 * bar of a subpage layout at the same spot. */
static void draw_map(const run_data *d, int species, const char *title, double char_scale, const map_style *st,
                     const double vp[4]) {
  /* plimagefr takes its nx x ny values as the corners of (nx - 1) x (ny - 1)
   * quads, each filled with its lower-left corner's value: cells (z, and x
   * across the box) get one more corner, a copy of the last, so that cell i
   * fills [i, i + 1] dz and no cell is dropped. Outputs are instants: output
   * k fills [t_k, t_k+1]. */
  const int walls = d->xlabel && d->x_hi > d->x_lo;
  const int nt = d->nt, nz = d->nz, ni = nt + walls, nj = nz + 1;
  double **img = malloc((size_t)ni * sizeof *img);
  double *cells = malloc((size_t)ni * nj * sizeof *cells);
  if (!img || !cells) {
    free(img);
    free(cells);
    return;
  }
  for (int k = 0; k < ni; k++) {
    const int kk = k < nt ? k : nt - 1;
    img[k] = cells + (size_t)k * nj;
    for (int i = 0; i < nj; i++) img[k][i] = d->phi[((size_t)kk * nz + (size_t)(i < nz ? i : nz - 1)) * d->n + species];
  }
  /* t spans the first to the last output; x the box, cells being [x_i - dx/2, x_i + dx/2] */
  const double t0 = walls ? d->x_lo : d->t[0], t1 = walls ? d->x_hi : nt > 1 ? d->t[nt - 1] : d->t[0] + 1;
  plschr(0, char_scale);
  plvpor(vp[0], vp[1], vp[2], vp[3]);
  plwind(t0, t1, 0, 1);
  plimagefr((const double *const *)img, ni, nj, t0, t1, 0, 1, st->vmin, st->vmax, st->vmin, st->vmax, NULL, NULL);
  plcol0(15);
  plbox("bcnst", 0, 0, "bcnstv", 0, 0);
  pt_axis_labels(d->xlabel ? d->xlabel : "t", "z");
  /* within the map's column of the page: its neighbour's colour bar is beyond */
  double pw, ph;
  pt_page(&pw, &ph);
  pt_title(title, 1.35 * (vp[1] - vp[0]) * pw);
  /* the colour bar beside the map */
  /* f: fixed point, no (x10^k) label crowding the title; but round-off-sized
   * ranges (a parity difference of 1e-15) need the exponent */
  const int tiny = fmax(fabs(st->vmin), fabs(st->vmax)) < 1e-3;
  const char *axis_opts[] = {tiny ? "bcvtm" : "bcvtmf"};
  /* the bar's label starts at the map's right edge: within the gap to the
   * next column (a third of the map's width on every page drawn here) */
  char bar_label[PT_MAX];
  const double bar_room = (vp[1] - vp[0]) * pw / 3 - 2;
  pt_shorten(st->label ? st->label : "", bar_room, bar_label);
  pt_log(bar_room, pt_strl(bar_label), "colourbar", bar_label);
  const char *labels[] = {bar_label};
  int label_opts[] = {PL_COLORBAR_LABEL_TOP};
  double ticks[] = {nice_step((st->vmax - st->vmin) / 5)};
  int sub_ticks[] = {5};
  int n_values[] = {2};
  const double range[] = {st->vmin, st->vmax};
  const double *values[] = {range};
  double w, h;
  plcolorbar(&w, &h, PL_COLORBAR_IMAGE, PL_POSITION_RIGHT | PL_POSITION_VIEWPORT | PL_POSITION_OUTSIDE, 0.045, 0,
             0.04, 1.0, 0, 15, 1, 0, 0, 0, 0, 1, label_opts, labels, 1, axis_opts, ticks, sub_ticks, n_values,
             values);
  plschr(0, 1);
  free(img);
  free(cells);
}

/* A species' own colour range (per_species): its min..max, or for a signed
 * difference a symmetric +-max, so that a class that hardly moves, or a
 * difference far below the largest one, still shows its pattern. */
static map_style species_style(const run_data *d, int q, const map_style *st) {
  map_style s = *st;
  if (!st->per_species) return s;
  double lo = INFINITY, hi = -INFINITY;
  for (size_t cell = 0; cell < (size_t)d->nt * d->nz; cell++) {
    lo = fmin(lo, d->phi[cell * d->n + q]);
    hi = fmax(hi, d->phi[cell * d->n + q]);
  }
  if (st->vmin < 0) { /* signed */
    const double m = fmax(fabs(lo), fabs(hi));
    lo = -(m > 0 ? m : 1e-300), hi = -lo;
  } else if (!(hi - lo > 1e-12 * fmax(1, fabs(hi)))) {
    /* a constant field: a small band around it */
    const double w = fmax(1e-6, 1e-3 * fabs(hi));
    lo -= w, hi += w;
  }
  s.vmin = lo, s.vmax = hi;
  return s;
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

/* "NAME (D 0.1, P0 0.1, thesis pressure form)": what every picture of a run names */
static void case_label(const sc_config *c, char *buf, size_t len) {
  const char *form = c->pressure == SC_PRESSURE_THESIS ? "thesis pressure form"
                     : c->pressure == SC_PRESSURE_TOTAL ? "total pressure form"
                                                        : "no pressure term";
  if (c->D_text)
    snprintf(buf, len, "%s (D = %s, P0 %g, %s)", c->name, c->D_text, c->P0, form);
  else
    snprintf(buf, len, "%s (D %g, P0 %g, %s)", c->name, c->D, c->P0, form);
}

/* prefix_<name>.png per species and prefix_all_species.png (or all_species.png) */
static int draw_set(const run_data *d, const sc_config *c, const char *out_dir, const char *prefix,
                    const char *what, const char *figure_title, const map_style *st, char *err, size_t errlen) {
  char path[4096];
  int rc = 0;
  for (int k = 0; !rc && k < c->n; k++) {
    char name[512], title[768];
    snprintf(name, sizeof name, "%s_%s.png", prefix, c->names[k]);
    if (sc_path_join(path, sizeof path, out_dir, name)) {
      snprintf(err, errlen, "%s: path too long", out_dir);
      return 3;
    }
    rc = begin_page(path, 1, 1, 900, 600, st, err, errlen);
    if (rc) break;
    pladv(0);
    snprintf(title, sizeof title, "%s of %s (d = %g)", what, c->names[k], c->sizes[k]);
    const double vp[4] = {0.14, 0.78, 0.16, 0.84};
    figure_heading(figure_title, 0.955, 0.8);
    const map_style sk = species_style(d, k, st);
    draw_map(d, k, title, 1.0, &sk, vp);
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
  rc = begin_page(path, 1, 1, 600 * cols, 400 * rows + 60, st, err, errlen);
  /* the panels below a 60-pixel band that names the case */
  const double top = (400.0 * rows) / (400.0 * rows + 60);
  if (!rc) {
    pladv(0);
    figure_heading(figure_title, top + 0.4 * (1 - top), 1.6 * fmin(0.9, fmax(0.35, 1.3 / (cols > rows ? cols : rows))));
  }
  for (int p = 0; !rc && p < c->n; p++) {
    char title[256];
    snprintf(title, sizeof title, "(%c) %s, d = %g", p < 26 ? 'a' + p : '?', c->names[order[p]], c->sizes[order[p]]);
    const int col = p % cols, row = p / cols;
    const double x0 = (double)col / cols, y0 = top * (1 - (double)(row + 1) / rows);
    const double vp[4] = {x0 + 0.14 / cols, x0 + 0.74 / cols, y0 + top * 0.20 / rows, y0 + top * 0.84 / rows};
    /* characters scale with the page: shrink them with the grid */
    const double chars = fmin(0.9, fmax(0.35, 1.3 / (cols > rows ? cols : rows)));
    const map_style sk = species_style(d, order[p], st);
    draw_map(d, order[p], title, chars, &sk, vp);
  }
  if (!rc) plend();
  free(order);
  return rc;
}

static int load_run(const char *run_dir, const sc_config *c, run_data *d, char *err, size_t errlen) {
  char path[4096];
  if (sc_path_join(path, sizeof path, run_dir, "column.csv")) {
    snprintf(err, errlen, "%s: path too long", run_dir);
    return 2;
  }
  return read_column(path, c, d, err, errlen);
}

/* ---- terminal profiles (thesis Fig. 4.8) ---- */

/* Every species' phi(z) at the last output time, z up, one line per species
 * in descending size coloured along viridis, with the first output dashed
 * in the same colours for comparison. */
static int draw_profiles(const run_data *d, const sc_config *c, const char *path, char *err, size_t errlen) {
  const int n = c->n, nz = d->nz, last = d->nt - 1;
  const int dashed = d->nt > 1;
  const int ns = n * (1 + dashed) + dashed;
  sc_plot_series *series = calloc((size_t)ns, sizeof *series);
  line_style *style = calloc((size_t)ns, sizeof *style);
  double *x = malloc((size_t)nz * (n * (1 + dashed)) * sizeof *x);
  int *order = malloc((size_t)n * sizeof *order);
  char (*labels)[96] = malloc((size_t)(n + 1) * sizeof *labels);
  unsigned char (*palette)[3] = malloc((size_t)n * sizeof *palette);
  if (!series || !style || !x || !order || !labels || !palette) {
    free(series), free(style), free(x), free(order), free(labels), free(palette);
    snprintf(err, errlen, "out of memory");
    return 3;
  }
  sc_species_by_size(c, order, 1);
  viridis_steps(n, palette);
  double lo = INFINITY, hi = -INFINITY;
  int s = 0;
  for (int p = 0; p < n; p++) {
    const int q = order[p];
    for (int pass = 0; pass < 1 + dashed; pass++) {
      const int k = pass ? 0 : last; /* solid: the end; dashed: the start */
      double *xs = x + (size_t)s * nz;
      for (int i = 0; i < nz; i++) {
        xs[i] = d->phi[((size_t)k * nz + (size_t)i) * d->n + q];
        lo = fmin(lo, xs[i]), hi = fmax(hi, xs[i]);
      }
      if (!pass) snprintf(labels[p], sizeof labels[p], "%s, d = %g", c->names[q], c->sizes[q]);
      series[s] = (sc_plot_series){labels[p], nz, xs, d->z, NULL};
      style[s] = pass ? (line_style){16 + p, 2, 1, NULL, 0, 0, NULL} : (line_style){16 + p, 1, 2, marks[p % 8], 1, 0, NULL};
      s++;
    }
  }
  if (dashed) {
    /* a legend entry only: what the dashed lines are */
    snprintf(labels[n], sizeof labels[n], "dashed: t = %g", d->t[0]);
    series[s] = (sc_plot_series){labels[n], 0, x, d->z, NULL};
    style[s] = (line_style){15, 2, 1, NULL, 1, 0, NULL};
  }
  char title[768], label[512];
  case_label(c, label, sizeof label);
  snprintf(title, sizeof title, "%s: #gf(z) at t = %g", label, d->t[last]);
  /* the data's range with a margin, but not below 0 when no fraction is:
   * fractions near 0.5 would otherwise hug the right-hand edge */
  const double pad = 0.05 * (hi - lo > 0 ? hi - lo : fmax(fabs(hi), 0.01));
  const double x0 = lo >= 0 && lo - pad < 0 ? 0 : lo - pad;
  const line_axes a = {.fixed_x = 1, .x0 = x0, .x1 = hi + pad, .fixed_y = 1, .y0 = 0, .y1 = 1,
                       .legend = LEGEND_OUTSIDE, .width = 1000, .height = 720};
  const int rc = draw_lines(path, title, "volume fraction #gf", "z", series, style, ns, &a,
                            (const unsigned char(*)[3])palette, n, err, errlen);
  free(series), free(style), free(x), free(order), free(labels), free(palette);
  return rc ? 3 : 0;
}

/* ---- size distributions of a breakage run (thesis Fig. 5.5) ---- */

typedef struct sizes_data {
  int n, nt;
  double *t;    /* nt */
  double *size; /* n, ascending, as sizes.csv lists the classes */
  double *cdf;  /* nt x n */
} sizes_data;

/* run_dir/sizes.csv (t,species,size,volume,cdf; n rows per output, classes
 * in ascending size). Returns 0, 1 when the file is absent (not a breakage
 * run), 2 when it is malformed. */
static int read_sizes(const char *run_dir, int n, sizes_data *sz, char *err, size_t errlen) {
  char path[4096];
  if (sc_path_join(path, sizeof path, run_dir, "sizes.csv")) return 1;
  FILE *f = fopen(path, "r");
  if (!f) return 1;
  char line[1024];
  size_t cap = 64;
  sz->n = n, sz->nt = 0;
  sz->t = malloc(cap * sizeof *sz->t);
  sz->size = malloc((size_t)n * sizeof *sz->size);
  sz->cdf = malloc(cap * (size_t)n * sizeof *sz->cdf);
  int rc = 0;
  if (!sz->t || !sz->size || !sz->cdf || !fgets(line, sizeof line, f) || strncmp(line, "t,species,size,volume,cdf", 25)) {
    snprintf(err, errlen, "%s: not a segcrush sizes.csv (header t,species,size,volume,cdf)", path);
    rc = 2;
  }
  long row = 0;
  while (!rc && fgets(line, sizeof line, f)) {
    const long k = row / n, j = row % n;
    if (k >= (long)cap && grow_times(&cap, &sz->t, &sz->cdf, (size_t)n)) {
      snprintf(err, errlen, "out of memory reading %s", path);
      rc = 3;
      break;
    }
    char *p = line, *end;
    const double t = strtod(p, &end);
    const char *name_end = *end == ',' ? strchr(end + 1, ',') : NULL;
    double size = NAN, cdf = NAN;
    if (end != p && name_end) {
      p = (char *)name_end + 1;
      size = strtod(p, &end);
      if (end != p && *end == ',') strtod(end + 1, &end); /* volume */
      if (*end == ',') cdf = strtod(end + 1, &end);
    }
    if (!isfinite(t) || !isfinite(size) || !isfinite(cdf)) {
      snprintf(err, errlen, "%s:%ld: malformed row", path, row + 2);
      rc = 2;
      break;
    }
    if (j == 0) sz->t[k] = t;
    if (k == 0) sz->size[j] = size;
    /* one time per block, the same classes in every block */
    if (t != sz->t[k] || size != sz->size[j] || (k == 0 && j > 0 && size < sz->size[j - 1])) {
      snprintf(err, errlen, "%s:%ld: rows out of order (expected %d classes per output, in ascending size)", path,
               row + 2, n);
      rc = 2;
      break;
    }
    sz->cdf[(size_t)k * n + j] = cdf;
    row++;
  }
  if (!rc && (row == 0 || row % n)) {
    snprintf(err, errlen, "%s: %ld rows is not a whole number of outputs of %d classes", path, row, n);
    rc = 2;
  }
  sz->nt = (int)(row / n);
  fclose(f);
  return rc;
}

/* One curve per distinct distribution: between events the depth-integrated
 * volumes do not change (transport conserves each class), so consecutive
 * outputs with the same CDF are one curve labelled with their time span.
 * More than max_curves distributions (continuous rates): max_curves of them
 * evenly spread, the first and the last always among them. */
static int draw_sizes_cdf(const sizes_data *sz, const sc_config *c, const char *path, char *err, size_t errlen) {
  enum { max_curves = 8 };
  const int n = sz->n;
  int *first = malloc((size_t)sz->nt * sizeof *first); /* output where each distribution begins */
  if (!first) {
    snprintf(err, errlen, "out of memory");
    return 3;
  }
  int ngroups = 0;
  for (int k = 0; k < sz->nt; k++) {
    double dmax = k ? 0 : INFINITY;
    for (int j = 0; k && j < n; j++)
      dmax = fmax(dmax, fabs(sz->cdf[(size_t)k * n + j] - sz->cdf[(size_t)first[ngroups - 1] * n + j]));
    if (dmax > 1e-9) first[ngroups++] = k;
  }
  const int ncurves = ngroups < max_curves ? ngroups : max_curves;
  sc_plot_series series[max_curves];
  line_style style[max_curves];
  char labels[max_curves][96];
  unsigned char palette[max_curves][3];
  viridis_steps(ncurves, palette);
  for (int s = 0; s < ncurves; s++) {
    const int g = ncurves > 1 ? (int)lround((double)s * (ngroups - 1) / (ncurves - 1)) : 0;
    const int k0 = first[g], k1 = g + 1 < ngroups ? first[g + 1] - 1 : sz->nt - 1;
    if (k1 > k0) snprintf(labels[s], sizeof labels[s], "t = %g to %g", sz->t[k0], sz->t[k1]);
    else snprintf(labels[s], sizeof labels[s], "t = %g", sz->t[k0]);
    series[s] = (sc_plot_series){labels[s], n, sz->size, sz->cdf + (size_t)k0 * n, NULL};
    style[s] = (line_style){16 + s, 1, 2, marks[s % 8], 1, 0, NULL};
  }
  free(first);
  /* a log size axis only when the classes span more than two decades;
   * the thesis' sizes 1 and 10-19 read better on a linear one */
  const int logx = sz->size[n - 1] > 100 * sz->size[0] && sz->size[0] > 0;
  char title[768], label[512];
  case_label(c, label, sizeof label);
  snprintf(title, sizeof title, "%s: cumulative volume by grain size%s", label,
           ngroups > max_curves ? " (evenly spread outputs)" : "");
  const line_axes a = {.logx = logx, .fixed_y = 1, .y0 = -0.02, .y1 = 1.02, .legend = LEGEND_OUTSIDE, .width = 1000,
                       .height = 720};
  return draw_lines(path, title, "grain size d", "volume fraction of grains of size <= d", series, style, ncurves, &a,
                    (const unsigned char(*)[3])palette, ncurves, err, errlen)
             ? 3
             : 0;
}

int sc_plot_run(const char *run_dir, const sc_config *c, const char *other_dir, const sc_config *o,
                const char *out_dir, const sc_plot_options *opt, char *err, size_t errlen) {
  const int per_species = !(opt && opt->common_range);
  char label[512], heading[1100];
  case_label(c, label, sizeof label);
  run_data d = {0}, e = {0};
  sizes_data sz = {0};
  int have_sizes = 0;
  int rc = load_run(run_dir, c, &d, err, errlen);
  if (!rc && o) rc = load_run(other_dir, o, &e, err, errlen);
  if (!rc && !o) {
    /* read before anything is drawn: a bad sizes.csv leaves nothing behind */
    const int src = read_sizes(run_dir, c->n, &sz, err, errlen);
    if (src == 0) have_sizes = 1;
    else if (src != 1) rc = src;
  }
  double dmax = 0;
  if (!rc && o) {
    /* the difference run - other, species matched by name */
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
    if (o) {
      const double m = dmax > 0 ? dmax : 1e-300;
      char other_label[512];
      case_label(o, other_label, sizeof other_label);
      if (strcmp(label, other_label)) snprintf(heading, sizeof heading, "%s minus %s", label, other_label);
      else snprintf(heading, sizeof heading, "%s: %.280s minus %.280s", label, run_dir, other_dir);
      const map_style st = {-m, m, "#gDφ", diverging, per_species};
      rc = draw_set(&d, c, out_dir, "diff", "difference of #gf", heading, &st, err, errlen);
    } else {
      snprintf(heading, sizeof heading, "%s%s", label, per_species ? ", each map on its own colour range" : "");
      const map_style st = {0, 1, "#gf", viridis, per_species};
      rc = draw_set(&d, c, out_dir, "phi", "#gf", heading, &st, err, errlen);
    }
  }
  char path[4096];
  if (!rc && !o) {
    if (sc_path_join(path, sizeof path, out_dir, "terminal_profiles.png")) {
      snprintf(err, errlen, "%s: path too long", out_dir);
      rc = 3;
    } else {
      rc = draw_profiles(&d, c, path, err, errlen);
    }
  }
  if (!rc && have_sizes) {
    if (sc_path_join(path, sizeof path, out_dir, "sizes_cdf.png")) {
      snprintf(err, errlen, "%s: path too long", out_dir);
      rc = 3;
    } else {
      rc = draw_sizes_cdf(&sz, c, path, err, errlen);
    }
  }
  free(d.t), free(d.z), free(d.phi), free(e.t), free(e.z), free(e.phi);
  free(sz.t), free(sz.size), free(sz.cdf);
  return rc;
}

/* dir/name opened for reading (its path in path), or NULL with err set */
static FILE *open_in(const char *dir, const char *name, char *path, size_t pathlen, char *err, size_t errlen) {
  if (sc_path_join(path, pathlen, dir, name)) {
    snprintf(err, errlen, "%s: path too long", dir);
    return NULL;
  }
  FILE *f = fopen(path, "r");
  if (!f) snprintf(err, errlen, "%s: cannot open", path);
  return f;
}

int sc_plot_workprec(const char *dir, const char *out_dir, char *err, size_t errlen) {
  static const char *const methods[] = {"heun", "erk", "imex", "bdf"};
  static const char *const legend[] = {"heun (labels: dt)", "erk (labels: rtol)", "imex (labels: rtol)",
                                       "bdf (labels: rtol)"};
  char path[4096];
  FILE *f = open_in(dir, "workprec.csv", path, sizeof path, err, errlen);
  if (!f) return 2;
  double xs[4][64], ys[4][64];
  char settings[4][64][24];
  const char *point_labels[4][64];
  int counts[4] = {0}, near = 0;
  char line[512];
  int rc = 0;
  if (!fgets(line, sizeof line, f) || strncmp(line, "method,setting,err_max,err_rms,wall_s", 37)) {
    snprintf(err, errlen, "%s: not a segcrush workprec.csv", path);
    rc = 2;
  }
  while (!rc && fgets(line, sizeof line, f)) {
    char method[16] = "", setting[64] = "";
    double emax, erms, wall;
    long rhs, steps, newton;
    int near_reference = 0; /* the last column; a table written before it had none */
    const int got = sscanf(line, "%15[^,],%63[^,],%lf,%lf,%lf,%ld,%ld,%ld,%d", method, setting, &emax, &erms, &wall,
                           &rhs, &steps, &newton, &near_reference);
    if (got < 5) {
      snprintf(err, errlen, "%s: malformed row '%.60s'", path, line);
      rc = 2;
      break;
    }
    for (int m = 0; m < 4; m++)
      if (!strcmp(method, methods[m]) && counts[m] < 64) {
        xs[m][counts[m]] = wall;
        /* "rtol=1e-05" -> "1e-05", "dt=0.000555556" -> "0.000556": the text beside the point */
        const char *eq = strchr(setting, '=');
        snprintf(settings[m][counts[m]], sizeof settings[m][0], "%.3g%s", eq ? atof(eq + 1) : 0.0,
                 got == 9 && near_reference ? " *" : "");
        near += got == 9 && near_reference;
        point_labels[m][counts[m]] = settings[m][counts[m]];
        ys[m][counts[m]++] = emax;
      }
  }
  fclose(f);
  if (rc) return rc;
  sc_plot_series series[4];
  int ns = 0;
  for (int m = 0; m < 4; m++)
    if (counts[m]) {
      series[ns] = (sc_plot_series){legend[m], counts[m], xs[m], ys[m], point_labels[m]};
      ns++;
    }
  if (!ns) {
    snprintf(err, errlen, "%s: no rows", path);
    return 2;
  }
  if (sc_mkdir_p(out_dir, err, errlen)) return 3;
  /* the scene's name from the directory's scene.resolved.yaml, when it has one */
  char name[128] = "", title[256];
  FILE *y = open_in(dir, "scene.resolved.yaml", path, sizeof path, title, sizeof title);
  while (y && fgets(line, sizeof line, y))
    if (sscanf(line, "name: %127[^\n]", name) == 1) break;
  if (y) fclose(y);
  snprintf(title, sizeof title, "%s%smax error against wall time%s", name, *name ? ": " : "",
           near ? " (*: within 10x of the reference's own error)" : "");
  sc_path_join(path, sizeof path, out_dir, "workprec.png");
  return sc_plot_loglog(path, title, "wall time [s]", "max error over t, z, species", series, ns, err, errlen)
             ? 3
             : 0;
}

int sc_plot_tribreak(const char *dir, const char *out_dir, char *err, size_t errlen) {
  enum { max_steps = 16 };
  char path[4096];
  FILE *f = open_in(dir, "cdf.csv", path, sizeof path, err, errlen);
  if (!f) return 2;
  static const int max_points = 256;
  double(*xs)[256] = malloc(max_steps * sizeof *xs), (*ys)[256] = malloc(max_steps * sizeof *ys);
  long steps[max_steps];
  int counts[max_steps] = {0}, ns = 0, rc = 0;
  char line[256];
  if (!xs || !ys) {
    snprintf(err, errlen, "out of memory");
    rc = 3;
  } else if (!fgets(line, sizeof line, f) || strncmp(line, "step,size,cdf", 13)) {
    snprintf(err, errlen, "%s: not a segcrush tribreak cdf.csv (header step,size,cdf)", path);
    rc = 2;
  }
  for (long row = 2; !rc && fgets(line, sizeof line, f); row++) {
    long step;
    double size, cdf;
    if (sscanf(line, "%ld,%lf,%lf", &step, &size, &cdf) != 3) {
      snprintf(err, errlen, "%s:%ld: malformed row", path, row);
      rc = 2;
      break;
    }
    if (!ns || steps[ns - 1] != step) {
      if (ns == max_steps) break; /* the picture shows the first 16 steps asked for */
      steps[ns] = step, counts[ns++] = 0;
    }
    if (counts[ns - 1] < max_points) xs[ns - 1][counts[ns - 1]] = size, ys[ns - 1][counts[ns - 1]++] = cdf;
  }
  fclose(f);
  if (!rc && !ns) {
    snprintf(err, errlen, "%s: no rows", path);
    rc = 2;
  }
  sc_plot_series series[max_steps];
  char labels[max_steps][32];
  for (int s = 0; !rc && s < ns; s++) {
    snprintf(labels[s], sizeof labels[s], "step %ld", steps[s]);
    series[s] = (sc_plot_series){labels[s], counts[s], xs[s], ys[s], NULL};
  }
  if (!rc && sc_mkdir_p(out_dir, err, errlen)) rc = 3;
  if (!rc && sc_path_join(path, sizeof path, out_dir, "cdf.png")) {
    snprintf(err, errlen, "%s: path too long", out_dir);
    rc = 3;
  }
  if (!rc && sc_plot_semilogx(path, "triangle breakage (from cdf.csv)", "size", "area passing (CDF)", series, ns, err,
                              errlen))
    rc = 3;
  free(xs), free(ys);
  return rc;
}

/* ---- x-z snapshots of a 2D run (field.csv) ---- */

/* One page: every species' x-z map at output k of field (nt x nx x nz x n). */
static int draw_snapshot(const double *field, const double *t, int k, const sc_config *c,
                         double (*velocity_u)(const sc_velocity *, double, double), const double *lo, const double *hi,
                         const char *label, const char *path, char *err, size_t errlen) {
  const int n = c->n, nx = c->nx, nz = c->nz;
  const int cols = n <= 3 ? n : 3, rows = (n + cols - 1) / cols;
  const map_style base = {0, 1, "#gf", viridis, 0};
  int rc = begin_page(path, 1, 1, 600 * cols, 400 * rows + 60, &base, err, errlen);
  if (rc) return rc;
  const double top = (400.0 * rows) / (400.0 * rows + 60);
  const double chars = fmin(0.9, fmax(0.35, 1.3 / (cols > rows ? cols : rows)));
  pladv(0);
  char heading[768];
  /* the top plate's velocity at this time: where the cycle of shear is */
  snprintf(heading, sizeof heading, "%s, t = %g, plate velocity u#ds#u = %.3g", label, t[k],
           velocity_u ? velocity_u(&c->velocity, 1.0, t[k]) : 0.0);
  figure_heading(heading, top + 0.4 * (1 - top), 1.6 * chars);
  double *xs = malloc((size_t)nx * sizeof *xs), *slice = malloc((size_t)nx * nz * n * sizeof *slice);
  if (!xs || !slice) {
    free(xs), free(slice);
    plend();
    snprintf(err, errlen, "out of memory");
    return 3;
  }
  for (int ix = 0; ix < nx; ix++) xs[ix] = (ix + 0.5) * c->lx / nx;
  memcpy(slice, field + (size_t)k * nx * nz * n, (size_t)nx * nz * n * sizeof *slice);
  /* draw_map's run_data with x in place of t: "outputs" are the columns */
  const run_data d = {n, nz, nx, NULL, xs, slice, "x", 0, c->lx};
  int *order = malloc((size_t)n * sizeof *order);
  if (order) sc_species_by_size(c, order, 1);
  for (int p = 0; order && p < n; p++) {
    char title[256];
    snprintf(title, sizeof title, "(%c) %s, d = %g", p < 26 ? 'a' + p : '?', c->names[order[p]], c->sizes[order[p]]);
    const int col = p % cols, row = p / cols;
    const double x0 = (double)col / cols, y0 = top * (1 - (double)(row + 1) / rows);
    const double vp[4] = {x0 + 0.14 / cols, x0 + 0.74 / cols, y0 + top * 0.20 / rows, y0 + top * 0.84 / rows};
    map_style sk = base;
    sk.vmin = lo[order[p]], sk.vmax = hi[order[p]];
    draw_map(&d, order[p], title, chars, &sk, vp);
  }
  plend();
  free(order), free(xs), free(slice);
  return 0;
}

int sc_plot_snapshots(const char *run_dir, const sc_config *c, const double *times, int ntimes, int frames,
                      const sc_plot_options *opt, const char *out_dir, char *err, size_t errlen) {
  const int n = c->n, nx = c->nx, nz = c->nz;
  char path[4096];
  if (sc_path_join(path, sizeof path, run_dir, "field.csv")) {
    snprintf(err, errlen, "%s: path too long", run_dir);
    return 2;
  }
  FILE *f = fopen(path, "r");
  if (!f) {
    snprintf(err, errlen, "%s: cannot open (snapshots need a 2D run with output.field: true)", path);
    return 2;
  }
  /* header t,column,cell,x,z,<names in order> */
  char line[8192];
  int rc = 0;
  if (!fgets(line, sizeof line, f) || strncmp(line, "t,column,cell,x,z,", 18)) {
    snprintf(err, errlen, "%s: not a segcrush field.csv (header t,column,cell,x,z,...)", path);
    rc = 2;
  } else {
    char *p = line + 18;
    for (int q = 0; q < n && !rc; q++) {
      const size_t len = strlen(c->names[q]);
      if (strncmp(p, c->names[q], len) || (p[len] != ',' && p[len] != '\n' && p[len] != '\r' && p[len])) {
        snprintf(err, errlen, "%s: species columns do not match the run's scene (expected %s)", path, c->names[q]);
        rc = 2;
      }
      p += len + 1;
    }
  }
  size_t cap = 0, rows = 0, frame = (size_t)nx * nz;
  double *field = NULL, *t = NULL;
  while (!rc && fgets(line, sizeof line, f)) {
    if (rows % frame == 0 && rows / frame >= cap) {
      cap = cap ? 2 * cap : 64;
      double *nf = realloc(field, cap * frame * n * sizeof *nf), *nt = nf ? realloc(t, cap * sizeof *nt) : NULL;
      if (nf) field = nf;
      if (!nf || !nt) {
        snprintf(err, errlen, "out of memory reading %s", path);
        rc = 3;
        break;
      }
      t = nt;
    }
    char *p = line, *end;
    const double tv = strtod(p, &end);
    long col = -1, cell = -1;
    if (*end == ',') col = strtol(end + 1, &end, 10);
    if (*end == ',') cell = strtol(end + 1, &end, 10);
    if (*end == ',') strtod(end + 1, &end); /* x */
    if (*end == ',') strtod(end + 1, &end); /* z */
    const size_t k = rows / frame, r = rows % frame;
    if (col != (long)(r / nz) || cell != (long)(r % nz) || !isfinite(tv) || (r && tv != t[k])) {
      snprintf(err, errlen, "%s:%zu: malformed or out-of-order row", path, rows + 2);
      rc = 2;
      break;
    }
    if (r == 0) t[k] = tv;
    for (int q = 0; q < n; q++) {
      const double v = *end == ',' ? strtod(end + 1, &end) : NAN;
      if (!isfinite(v)) {
        snprintf(err, errlen, "%s:%zu: malformed row", path, rows + 2);
        rc = 2;
        break;
      }
      /* stored as (output, column, cell, species): column after column, the layout draw_map reads */
      field[(k * frame + r) * n + q] = v;
    }
    rows++;
  }
  fclose(f);
  if (!rc && (rows == 0 || rows % frame)) {
    snprintf(err, errlen, "%s: %zu rows is not a whole number of outputs of %zu cells", path, rows, frame);
    rc = 2;
  }
  const int nt = (int)(rows / frame);
  double *lo = malloc((size_t)n * sizeof *lo), *hi = malloc((size_t)n * sizeof *hi);
  if (!rc && (!lo || !hi)) {
    snprintf(err, errlen, "out of memory");
    rc = 3;
  }
  /* colour ranges over every output (so frames and snapshots compare): own per species, or 0-1 */
  for (int q = 0; !rc && q < n; q++) {
    lo[q] = INFINITY, hi[q] = -INFINITY;
    for (size_t cell = 0; cell < (size_t)nt * frame; cell++) {
      lo[q] = fmin(lo[q], field[cell * n + q]);
      hi[q] = fmax(hi[q], field[cell * n + q]);
    }
    if (opt && opt->common_range) lo[q] = 0, hi[q] = 1;
    else if (!(hi[q] - lo[q] > 1e-12 * fmax(1, fabs(hi[q])))) {
      const double w = fmax(1e-6, 1e-3 * fabs(hi[q]));
      lo[q] -= w, hi[q] += w;
    }
  }
  if (!rc && !have_pngcairo()) {
    snprintf(err, errlen, "PLplot has no pngcairo driver (install plplot-driver-cairo)");
    rc = 3;
  }
  char label[512];
  case_label(c, label, sizeof label);
  if (!rc && sc_mkdir_p(out_dir, err, errlen)) rc = 3;
  for (int s = 0; !rc && s < ntimes; s++) {
    int best = 0; /* the output nearest the time asked for */
    for (int k = 1; k < nt; k++)
      if (fabs(t[k] - times[s]) < fabs(t[best] - times[s])) best = k;
    char name[128];
    snprintf(name, sizeof name, "snapshot_t%g.png", t[best]);
    if (sc_path_join(path, sizeof path, out_dir, name)) rc = 3, snprintf(err, errlen, "%s: path too long", out_dir);
    else rc = draw_snapshot(field, t, best, c, opt ? opt->velocity_u : NULL, lo, hi, label, path, err, errlen);
  }
  if (!rc && frames > 0) {
    /* every `frames`-th output as frame_NNNN.png (numbered 0, 1, 2, ... for ffmpeg), then all of them as one GIF */
    char dir[4096];
    const int nframes = (nt + frames - 1) / frames;
    char(*names)[4096] = malloc((size_t)nframes * sizeof *names);
    const char **pngs = malloc((size_t)nframes * sizeof *pngs);
    if (!names || !pngs) snprintf(err, errlen, "out of memory"), rc = 3;
    if (!rc && (sc_path_join(dir, sizeof dir, out_dir, "frames") || sc_mkdir_p(dir, err, errlen))) rc = 3;
    for (int j = 0; !rc && j < nframes; j++) {
      char name[64];
      snprintf(name, sizeof name, "frame_%04d.png", j);
      pngs[j] = names[j];
      if (sc_path_join(names[j], sizeof names[j], dir, name)) rc = 3, snprintf(err, errlen, "%s: path too long", dir);
      else rc = draw_snapshot(field, t, j * frames, c, opt ? opt->velocity_u : NULL, lo, hi, label, names[j], err, errlen);
    }
    if (!rc && sc_path_join(path, sizeof path, dir, "animation.gif"))
      rc = 3, snprintf(err, errlen, "%s: path too long", dir);
    if (!rc) rc = sc_gif_from_pngs(pngs, nframes, 10, path, err, errlen);
    free(names), free(pngs);
  }
  free(field), free(t), free(lo), free(hi);
  return rc;
}

/* ---- small multiples of one species over several runs (sweeps; thesis
 * Fig. 3.7, Appendix D) ---- */

int sc_plot_small_multiples(const char *png, const char *title, const char *species, const sc_plot_panel *panels,
                            int npanels, int rows, int cols, char *err, size_t errlen) {
  if (rows < 1 || cols < 1 || npanels < 1) {
    snprintf(err, errlen, "%s: nothing to draw", png);
    return 2;
  }
  run_data *d = calloc((size_t)npanels, sizeof *d);
  int *q = calloc((size_t)npanels, sizeof *q);
  if (!d || !q) {
    free(d);
    free(q);
    snprintf(err, errlen, "out of memory");
    return 3;
  }
  int rc = 0;
  /* one colour range for every panel, so that they compare */
  double lo = INFINITY, hi = -INFINITY;
  for (int p = 0; !rc && p < npanels; p++) {
    const sc_config *c = panels[p].cfg;
    q[p] = -1;
    for (int k = 0; k < c->n; k++)
      if (!strcmp(c->names[k], species)) q[p] = k;
    if (q[p] < 0) {
      snprintf(err, errlen, "%s: no species '%s' (its species: %s, ...)", panels[p].run_dir, species, c->names[0]);
      rc = 2;
      break;
    }
    rc = load_run(panels[p].run_dir, c, &d[p], err, errlen);
    for (size_t cell = 0; !rc && cell < (size_t)d[p].nt * d[p].nz; cell++) {
      lo = fmin(lo, d[p].phi[cell * d[p].n + q[p]]);
      hi = fmax(hi, d[p].phi[cell * d[p].n + q[p]]);
    }
  }
  if (!rc && !have_pngcairo()) {
    snprintf(err, errlen, "PLplot has no pngcairo driver (install plplot-driver-cairo)");
    rc = 3;
  }
  if (!rc && !(hi - lo > 1e-12)) lo -= 1e-6, hi += 1e-6;
  char label[96];
  snprintf(label, sizeof label, "#gf %s", species);
  const map_style st = {lo, hi, label, viridis, 0};
  const int width = cols * 460 < 8000 ? cols * 460 : 8000, height = rows * 330 < 8000 ? rows * 330 + 80 : 8000;
  if (!rc) rc = begin_page(png, 1, 1, width, height, &st, err, errlen);
  if (!rc) {
    pladv(0);
    const double top = 1 - 80.0 / height; /* room for the page title */
    const double chars = fmin(0.8, fmax(0.35, 1.2 / (cols > rows ? cols : rows)));
    figure_heading(title, top + 0.3 * (1 - top), fmin(1.0, 1.5 * chars));
    for (int p = 0; p < npanels; p++) {
      const int r = panels[p].row, c = panels[p].col;
      if (r < 0 || r >= rows || c < 0 || c >= cols) continue;
      const double x0 = (double)c / cols, y0 = top - (double)(r + 1) / rows * top;
      const double vp[4] = {x0 + 0.15 / cols, x0 + 0.74 / cols, y0 + 0.20 * top / rows, y0 + 0.82 * top / rows};
      draw_map(&d[p], q[p], panels[p].title, chars, &st, vp);
    }
    plend();
  }
  for (int p = 0; p < npanels; p++) free(d[p].t), free(d[p].z), free(d[p].phi);
  free(d);
  free(q);
  return rc;
}
