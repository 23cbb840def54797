#include "lines.h"
#include "plot_text.h"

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

/* The legend text: the last `parts` components of the directory's path (1: its name). */
static void set_label(curve *c, const char *dir, int parts) {
  size_t end = strlen(dir);
  while (end > 1 && dir[end - 1] == '/') end--; /* trailing slashes */
  size_t start = end;
  for (int k = 0; k < parts; k++) {
    if (k) start--; /* step over the slash */
    while (start > 0 && dir[start - 1] != '/') start--;
    if (start == 0) break;
  }
  snprintf(c->label, sizeof c->label, "%.*s", (int)(end - start), dir + start);
}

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
  set_label(c, dir, 1);
  return 0;
}

/* Every run's segregation.csv into cv, and the ranges over all of them; 0, or 2 with err set. */
static int read_curves(const char *const *dirs, int ndirs, curve *cv, double *tmax, double *dmin, double *dmax,
                       char *err, size_t errlen) {
  *tmax = 0, *dmax = -HUGE_VAL, *dmin = HUGE_VAL;
  for (int k = 0; k < ndirs; k++) {
    if (read_curve(dirs[k], &cv[k], err, errlen)) return 2;
    for (int i = 0; i < cv[k].n; i++)
      *tmax = fmax(*tmax, cv[k].t[i]), *dmax = fmax(*dmax, cv[k].d[i]), *dmin = fmin(*dmin, cv[k].d[i]);
  }
  return 0;
}

/* The y range of a distance picture: the data's with a margin, from 0 when
 * that is near. And, unless rc already says the curves failed, whether png
 * can be written at all (PLplot would only warn): rc, or 3 with err set. */
static int y_range_and_probe(const char *png, double dmin, double dmax, int rc, double *ylo, double *yhi, char *err,
                             size_t errlen) {
  *ylo = *yhi = 0;
  if (rc) return rc; /* dmin, dmax were not set */
  const double pad = 0.05 * (dmax - dmin > 1e-3 ? dmax - dmin : 1e-3);
  *ylo = dmin - pad < 0.25 * dmax ? 0 : dmin - pad;
  *yhi = dmax + pad;
  FILE *probe = fopen(png, "wb");
  if (!probe) {
    snprintf(err, errlen, "%s: cannot write", png);
    return 3;
  }
  fclose(probe);
  return 0;
}

int sc_plot_distance(const char *png, const char *const *dirs, int ndirs, char *err, size_t errlen) {
  curve *cv = calloc((size_t)ndirs, sizeof *cv);
  if (!cv) return 3;
  double tmax, dmax, dmin;
  int rc = read_curves(dirs, ndirs, cv, &tmax, &dmin, &dmax, err, errlen);
  /* runs in directories of one name (out/a/case, out/b/case) are told apart by their parents */
  for (int parts = 2; !rc && parts <= 4; parts++) {
    int clash = 0;
    for (int k = 0; k < ndirs && !clash; k++)
      for (int j = 0; j < k && !clash; j++) clash = !strcmp(cv[k].label, cv[j].label);
    if (!clash) break;
    for (int k = 0; k < ndirs; k++) set_label(&cv[k], dirs[k], parts);
  }
  double ylo, yhi;
  rc = y_range_and_probe(png, dmin, dmax, rc, &ylo, &yhi, err, errlen);
  if (!rc) {
    plsdev("pngcairo");
    plsfnam(png);
    plsetopt("geometry", "1000x720");
    plscmap0n(16 + 7);
    plscol0(0, 255, 255, 255);
    plscol0(15, 0, 0, 0);
    /* Okabe-Ito (colour-blind safe, no yellow) from cmap0 index 16 */
    static const unsigned char okabe_ito[7][3] = {{0, 0, 0},     {230, 159, 0}, {86, 180, 233}, {0, 158, 115},
                                                  {0, 114, 178}, {213, 94, 0},  {204, 121, 167}};
    for (int k = 0; k < 7; k++) plscol0(16 + k, okabe_ito[k][0], okabe_ito[k][1], okabe_ito[k][2]);
    plinit();
    static const char *const marks[] = {"#(840)", "#(841)", "#(842)", "#(844)", "#(851)", "#(852)", "#(853)", "#(854)"};
    plcol0(15);
    /* the plot on the left, the legend outside it on the right: any curve may be anywhere */
    pladv(0);
    plvpor(0.14, 0.58, 0.1, 0.90);
    plwind(0, tmax > 0 ? tmax : 1, ylo, yhi);
    /* f: fixed-point labels, no (x10^k) factor above the axis where the title would clip it */
    plbox("bcnst", 0, 0, "bcnstvf", 0, 0);
    pt_lab("t", "", "distance from the fully segregated state");
    plmtex("l", 7.0, 0.5, 0.5, "segregation distance"); /* clear of five-digit tick labels */
    enum { MAXL = 24 };
    int opt[MAXL], tcol[MAXL], lcol[MAXL], lsty[MAXL], scol[MAXL], snum[MAXL];
    double lwid[MAXL], sscale[MAXL];
    const char *text[MAXL], *sym[MAXL];
    const int nl = ndirs < MAXL ? ndirs : MAXL;
    for (int k = 0; k < nl; k++) {
      /* colour, dash pattern and symbol all change from curve to curve: apart in grey too */
      const int colour = 16 + k % 7, style = 1 + k % 4;
      plcol0(colour);
      pllsty(style);
      plwidth(2);
      plline(cv[k].n, cv[k].t, cv[k].d);
      pllsty(1);
      const int stride = cv[k].n > 10 ? cv[k].n / 10 : 1; /* about 10 symbols a curve, staggered */
      for (int i = (k * stride) / (nl > 0 ? nl : 1) % stride; i < cv[k].n; i += stride)
        plstring(1, &cv[k].t[i], &cv[k].d[i], marks[k % 8]);
      opt[k] = PL_LEGEND_LINE | PL_LEGEND_SYMBOL;
      tcol[k] = 15;
      lcol[k] = scol[k] = colour;
      lsty[k] = style;
      lwid[k] = 2;
      sscale[k] = 1;
      snum[k] = 1;
      sym[k] = marks[k % 8];
      text[k] = cv[k].label;
    }
    pllsty(1);
    plwidth(1);
    plcol0(15);
    double lw, lh;
    char fitted[MAXL][PT_MAX];
    pt_legend_texts(text, fitted, nl, 0.02, 0.06, 0.8);
    pllegend(&lw, &lh, PL_LEGEND_BACKGROUND | PL_LEGEND_BOUNDING_BOX, PL_POSITION_RIGHT | PL_POSITION_OUTSIDE,
             0.02, 0.0, 0.06, 0, 15, 1, 0, 0, nl, opt, 0.8, 0.6, 1.6, 0.0, tcol, text, NULL, NULL, NULL, NULL, lcol, lsty,
             lwid, scol, sscale, snum, sym);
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
  double tmax, dmax, dmin;
  int rc = read_curves(dirs, ndirs, cv, &tmax, &dmin, &dmax, err, errlen);
  for (int k = 0; !rc && labels && k < ndirs; k++)
    if (labels[k]) snprintf(cv[k].label, sizeof cv[k].label, "%s", labels[k]);
  double ylo, yhi;
  rc = y_range_and_probe(png, dmin, dmax, rc, &ylo, &yhi, err, errlen);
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
    plvpor(0.11, 0.66, 0.1, 0.92);
    plwind(0, tmax > 0 ? tmax : 1, ylo, yhi);
    /* f: fixed-point labels, no (x10^k) factor above the axis, where the title clipped it */
    plbox("bcnst", 0, 0, "bcnstvf", 0, 0);
    pt_lab("t", "", title);
    plmtex("l", 5.5, 0.5, 0.5, "segregation distance"); /* clear of five-digit tick labels */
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
    char fitted[MAXL][PT_MAX];
    pt_legend_texts(text, fitted, nl, 0.02, 0.08, 0.7);
    pllegend(&lw, &lh, PL_LEGEND_BACKGROUND | PL_LEGEND_BOUNDING_BOX, PL_POSITION_RIGHT | PL_POSITION_OUTSIDE, 0.02,
             0.0, 0.08, 0, 15, 1, 0, 0, nl, opt, 0.7, 0.7, 1.4, 0.0, tcol, text, NULL, NULL, NULL, NULL, lcol, lsty,
             lwid, mcol, mscale, mnum, msym);
    plend();
  }
  for (int k = 0; k < ndirs; k++) free(cv[k].t), free(cv[k].d);
  free(cv);
  return rc;
}
