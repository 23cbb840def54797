#include "lines.h"

#include <math.h>
#include <plplot/plplot.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef struct {
  double *t, *d;
  int n;
  char label[64];
} curve;

static int read_curve(const char *dir, curve *c, char *err, size_t errlen) {
  char path[4096];
  snprintf(path, sizeof path, "%s/segregation.csv", dir);
  FILE *f = fopen(path, "r");
  if (!f) {
    snprintf(err, errlen, "%s: cannot read (a directory that segcrush run wrote?)", path);
    return -1;
  }
  char line[256];
  int cap = 0;
  c->n = 0;
  c->t = c->d = NULL;
  if (!fgets(line, sizeof line, f)) line[0] = 0; /* header */
  while (fgets(line, sizeof line, f)) {
    double t, d;
    if (sscanf(line, "%lf,%lf", &t, &d) != 2 || !isfinite(t) || !isfinite(d)) continue;
    if (c->n == cap) {
      cap = cap ? 2 * cap : 256;
      double *nt = realloc(c->t, (size_t)cap * sizeof *nt), *nd = nt ? realloc(c->d, (size_t)cap * sizeof *nd) : NULL;
      if (!nt || !nd) {
        if (nt) c->t = nt;
        fclose(f);
        snprintf(err, errlen, "out of memory");
        return -1;
      }
      c->t = nt;
      c->d = nd;
    }
    c->t[c->n] = t;
    c->d[c->n++] = d;
  }
  fclose(f);
  if (c->n < 2) {
    snprintf(err, errlen, "%s: fewer than two outputs", path);
    return -1;
  }
  const char *slash = strrchr(dir, '/');
  while (slash && !slash[1] && slash > dir) { /* a trailing slash */
    const char *p = slash - 1;
    while (p > dir && *p != '/') p--;
    slash = *p == '/' ? p : NULL;
  }
  snprintf(c->label, sizeof c->label, "%s", slash ? slash + 1 : dir);
  char *ts = strchr(c->label, '/');
  if (ts) *ts = 0;
  return 0;
}

int sc_plot_distance(const char *png, const char *const *dirs, int ndirs, char *err, size_t errlen) {
  curve *cv = calloc((size_t)ndirs, sizeof *cv);
  if (!cv) return 3;
  int rc = 0;
  double tmax = 0, dmax = -HUGE_VAL, dmin = HUGE_VAL;
  for (int k = 0; k < ndirs && !rc; k++) {
    if (read_curve(dirs[k], &cv[k], err, errlen)) rc = 2;
    for (int i = 0; !rc && i < cv[k].n; i++)
      tmax = fmax(tmax, cv[k].t[i]), dmax = fmax(dmax, cv[k].d[i]), dmin = fmin(dmin, cv[k].d[i]);
  }
  /* the data's range with a margin; from 0 when that is near */
  const double pad = 0.05 * (dmax - dmin > 1e-3 ? dmax - dmin : 1e-3);
  const double ylo = dmin - pad < 0.25 * dmax ? 0 : dmin - pad, yhi = dmax + pad;
  FILE *probe = rc ? NULL : fopen(png, "wb");
  if (!rc && !probe) {
    snprintf(err, errlen, "%s: cannot write", png);
    rc = 3;
  }
  if (probe) fclose(probe);
  if (!rc) {
    plsdev("pngcairo");
    plsfnam(png);
    plsetopt("geometry", "1000x720");
    plscol0(0, 255, 255, 255);
    plscol0(15, 0, 0, 0);
    plinit();
    plcol0(15);
    /* the plot on the left, the legend outside it on the right: any curve may be anywhere */
    pladv(0);
    plvpor(0.11, 0.72, 0.1, 0.92);
    plwind(0, tmax > 0 ? tmax : 1, ylo, yhi);
    plbox("bcnst", 0, 0, "bcnstv", 0, 0);
    pllab("t", "segregation distance", "distance from the fully segregated state");
    static const int colours[] = {1, 3, 9, 4, 8, 12, 13, 10, 2, 6, 7, 11};
    enum { MAXL = 24 };
    int opt[MAXL], tcol[MAXL], lcol[MAXL], lsty[MAXL];
    double lwid[MAXL];
    const char *text[MAXL];
    const int nl = ndirs < MAXL ? ndirs : MAXL;
    for (int k = 0; k < nl; k++) {
      plcol0(colours[k % 12]);
      pllsty(1 + (k / 12) % 8);
      plwidth(2);
      plline(cv[k].n, cv[k].t, cv[k].d);
      opt[k] = PL_LEGEND_LINE;
      tcol[k] = 15;
      lcol[k] = colours[k % 12];
      lsty[k] = 1 + (k / 12) % 8;
      lwid[k] = 2;
      text[k] = cv[k].label;
    }
    pllsty(1);
    plwidth(1);
    plcol0(15);
    double lw, lh;
    pllegend(&lw, &lh, PL_LEGEND_BACKGROUND | PL_LEGEND_BOUNDING_BOX, PL_POSITION_RIGHT | PL_POSITION_OUTSIDE,
             0.02, 0.0, 0.06, 0, 15, 1, 0, 0, nl, opt, 0.8, 0.8, 1.6, 0.0, tcol, text, NULL, NULL, NULL, NULL, lcol, lsty,
             lwid, NULL, NULL, NULL, NULL);
    plend();
  }
  for (int k = 0; k < ndirs; k++) free(cv[k].t), free(cv[k].d);
  free(cv);
  return rc;
}

/* The segregation distance of a sweep's members: Okabe & Ito's
 * colour-blind-safe palette (without its yellow, too pale on white), and
 * each curve also its own dash pattern and marker, so that the curves stay
 * apart in grey and for every kind of colour vision. */
int sc_plot_sweep_distance(const char *png, const char *title, const char *const *dirs, const char *const *labels,
                           int ndirs, char *err, size_t errlen) {
  static const unsigned char okabe_ito[7][3] = {{0, 0, 0},     {230, 159, 0}, {86, 180, 233}, {0, 158, 115},
                                                {0, 114, 178}, {213, 94, 0},  {204, 121, 167}};
  static const char *const marks[] = {"#(840)", "#(841)", "#(842)", "#(844)", "#(851)", "#(852)", "#(853)", "#(854)"};
  if (ndirs < 1) {
    snprintf(err, errlen, "%s: no runs to draw", png);
    return 2;
  }
  curve *cv = calloc((size_t)ndirs, sizeof *cv);
  if (!cv) return 3;
  int rc = 0;
  double tmax = 0, dmax = -HUGE_VAL, dmin = HUGE_VAL;
  for (int k = 0; k < ndirs && !rc; k++) {
    if (read_curve(dirs[k], &cv[k], err, errlen)) rc = 2;
    for (int i = 0; !rc && i < cv[k].n; i++)
      tmax = fmax(tmax, cv[k].t[i]), dmax = fmax(dmax, cv[k].d[i]), dmin = fmin(dmin, cv[k].d[i]);
    if (!rc && labels && labels[k]) snprintf(cv[k].label, sizeof cv[k].label, "%s", labels[k]);
  }
  const double pad = 0.05 * (dmax - dmin > 1e-3 ? dmax - dmin : 1e-3);
  const double ylo = dmin - pad < 0.25 * dmax ? 0 : dmin - pad, yhi = dmax + pad;
  FILE *probe = rc ? NULL : fopen(png, "wb");
  if (!rc && !probe) {
    snprintf(err, errlen, "%s: cannot write", png);
    rc = 3;
  }
  if (probe) fclose(probe);
  enum { MAXL = 64 };
  const int nl = ndirs < MAXL ? ndirs : MAXL;
  if (!rc) {
    char geometry[32];
    snprintf(geometry, sizeof geometry, "1100x%d", nl > 24 ? 720 + 18 * (nl - 24) : 720);
    plsdev("pngcairo");
    plsfnam(png);
    plsetopt("geometry", geometry);
    plscol0(0, 255, 255, 255);
    plscol0(15, 0, 0, 0);
    for (int c = 0; c < 7; c++) plscol0(1 + c, okabe_ito[c][0], okabe_ito[c][1], okabe_ito[c][2]);
    plinit();
    plcol0(15);
    pladv(0);
    plvpor(0.09, 0.66, 0.1, 0.92);
    plwind(0, tmax > 0 ? tmax : 1, ylo, yhi);
    plbox("bcnst", 0, 0, "bcnstv", 0, 0);
    pllab("t", "segregation distance", title);
    int opt[MAXL], tcol[MAXL], lcol[MAXL], lsty[MAXL], mcol[MAXL], mnum[MAXL];
    double lwid[MAXL], mscale[MAXL];
    const char *text[MAXL], *msym[MAXL];
    for (int k = 0; k < nl; k++) {
      const int colour = 1 + k % 7, dash = 1 + (k + k / 7) % 8;
      const char *mark = marks[k % 8];
      plcol0(colour);
      pllsty(dash);
      plwidth(2);
      plline(cv[k].n, cv[k].t, cv[k].d);
      /* about eight markers per curve, shifted per curve so they do not pile up */
      const int every = cv[k].n / 8 > 1 ? cv[k].n / 8 : 1;
      plschr(0, 0.8);
      for (int i = (k * every) / nl; i < cv[k].n; i += every) plstring(1, &cv[k].t[i], &cv[k].d[i], mark);
      plschr(0, 1);
      opt[k] = PL_LEGEND_LINE | PL_LEGEND_SYMBOL;
      tcol[k] = 15;
      lcol[k] = mcol[k] = colour;
      lsty[k] = dash;
      lwid[k] = 2;
      msym[k] = mark;
      mscale[k] = 0.8;
      mnum[k] = 2;
      text[k] = cv[k].label;
    }
    pllsty(1);
    plwidth(1);
    plcol0(15);
    double lw, lh;
    pllegend(&lw, &lh, PL_LEGEND_BACKGROUND | PL_LEGEND_BOUNDING_BOX, PL_POSITION_RIGHT | PL_POSITION_OUTSIDE, 0.02,
             0.0, 0.08, 0, 15, 1, 0, 0, nl, opt, 0.7, 0.7, 1.4, 0.0, tcol, text, NULL, NULL, NULL, NULL, lcol, lsty,
             lwid, mcol, mscale, mnum, msym);
    plend();
  }
  for (int k = 0; k < ndirs; k++) free(cv[k].t), free(cv[k].d);
  free(cv);
  return rc;
}
