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

int sc_plot_loglog(const char *path, const char *title, const char *xlabel, const char *ylabel,
                   const sc_plot_series *series, int nseries, char *err, size_t errlen) {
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
      if (!(series[s].x[i] > 0) || !(series[s].y[i] > 0) || !isfinite(series[s].x[i]) || !isfinite(series[s].y[i]))
        continue;
      xmin = fmin(xmin, log10(series[s].x[i]));
      xmax = fmax(xmax, log10(series[s].x[i]));
      ymin = fmin(ymin, log10(series[s].y[i]));
      ymax = fmax(ymax, log10(series[s].y[i]));
    }
  if (!(xmin <= xmax) || !(ymin <= ymax)) {
    snprintf(err, errlen, "%s: nothing to plot (no positive finite points)", path);
    return -1;
  }
  /* whole decades around the data */
  xmin = floor(xmin - 0.05), xmax = ceil(xmax + 0.05), ymin = floor(ymin - 0.05), ymax = ceil(ymax + 0.05);

  plsdev("pngcairo");
  plsfnam(path);
  plsetopt("geometry", "1000x720");
  plscol0(0, 255, 255, 255); /* white background, black axes */
  plscol0(15, 0, 0, 0);
  plinit();
  plcol0(15);
  plenv(xmin, xmax, ymin, ymax, 0, 30); /* 30: log x and log y */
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
      if (series[s].x[i] > 0 && series[s].y[i] > 0 && isfinite(series[s].x[i]) && isfinite(series[s].y[i])) {
        lx[k] = log10(series[s].x[i]);
        ly[k++] = log10(series[s].y[i]);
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
