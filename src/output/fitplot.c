/* The pictures of a fit directory (sc_plot_fit, plot.h), drawn from its
 * files alone, so that what a picture shows is what residuals.csv, fit.csv
 * and best/ hold: a test of those files is a test of the pictures' numbers.
 * Part of segcrush_plot.so; the drawing itself is plot.c's line pictures. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "output/paths.h"
#include "output/plot_looks.h"

/* ---- a CSV table: a header line of names, then rows of fields ---- */

typedef struct table {
  int ncol;
  long nrow;
  char **field; /* (1 + nrow) x ncol: the header's names, then the rows */
  char *text;
} table;

static void table_free(table *t) {
  free(t->field), free(t->text);
  *t = (table){0};
}

/* Splits text into lines and fields ("..." fields may hold commas: fit.csv's
 * reasons). Lines starting with '#' and blank ones are skipped. */
static int table_read(const char *dir, const char *name, table *t, char *err, size_t errlen) {
  char path[4096];
  *t = (table){0};
  if (sc_path_join(path, sizeof path, dir, name)) {
    snprintf(err, errlen, "%s: path too long", dir);
    return 2;
  }
  FILE *f = fopen(path, "rb");
  if (!f) {
    snprintf(err, errlen, "%s: cannot open", path);
    return 2;
  }
  size_t cap = 1 << 16, n = 0;
  t->text = malloc(cap);
  for (size_t got; t->text && (got = fread(t->text + n, 1, cap - n - 1, f)) > 0;) {
    n += got;
    if (n + 1 == cap) {
      char *nt = realloc(t->text, cap *= 2);
      if (!nt) free(t->text);
      t->text = nt;
    }
  }
  fclose(f);
  if (!t->text) {
    snprintf(err, errlen, "%s: out of memory", path);
    return 2;
  }
  t->text[n] = 0;
  size_t fcap = 0, nf = 0;
  long lines = 0;
  for (char *line = t->text; line && *line;) {
    char *next = strchr(line, '\n');
    if (next) *next++ = 0;
    line[strcspn(line, "\r")] = 0;
    if (!*line || *line == '#') {
      line = next;
      continue;
    }
    int cols = 0;
    for (char *p = line;;) {
      if (nf == fcap) {
        char **nfld = realloc(t->field, (fcap = fcap ? 2 * fcap : 256) * sizeof *nfld);
        if (!nfld) {
          snprintf(err, errlen, "%s: out of memory", path);
          return 2;
        }
        t->field = nfld;
      }
      char *end;
      if (*p == '"') {
        t->field[nf++] = ++p;
        end = strchr(p, '"');
        if (end) *end++ = 0;
        else end = p + strlen(p);
      } else {
        t->field[nf++] = p;
        end = p + strcspn(p, ",");
      }
      cols++;
      if (*end != ',') {
        *end = 0;
        break;
      }
      *end = 0;
      p = end + 1;
    }
    if (!lines) t->ncol = cols;
    else if (cols != t->ncol) {
      snprintf(err, errlen, "%s: a row of %d fields under a header of %d", path, cols, t->ncol);
      return 2;
    }
    lines++;
    line = next;
  }
  if (lines < 2) {
    snprintf(err, errlen, "%s: no rows", path);
    return 2;
  }
  t->nrow = lines - 1;
  return 0;
}

static int col_of(const table *t, const char *name) {
  for (int c = 0; c < t->ncol; c++)
    if (!strcmp(t->field[c], name)) return c;
  return -1;
}
static const char *cell_of(const table *t, long r, int c) { return t->field[(size_t)(r + 1) * t->ncol + c]; }
static double num_of(const table *t, long r, int c) {
  const char *s = cell_of(t, r, c);
  char *end;
  const double v = strtod(s, &end);
  return end != s && !*end ? v : NAN;
}

/* output times are k dt, data times as written: the same time to 1e-9 */
static int same_time(double a, double b) { return fabs(a - b) <= 1e-9 * fmax(1, fabs(a)); }

/* ---- the pictures ---- */

/* The axes write fixed-point numbers: values far below 1e-2 or above 1e4
 * (the residuals of a noise-free fit, 1e-12) are drawn in units of
 * 10^e, said in the axis label. Returns the factor 10^-e (1: none). */
static double unit_of(const table *t, int col, const char *label, char *out, size_t len) {
  double big = 0;
  for (long r = 0; r < t->nrow; r++)
    if (isfinite(num_of(t, r, col))) big = fmax(big, fabs(num_of(t, r, col)));
  const int e = big > 0 ? (int)floor(log10(big)) : 0;
  if (e >= -2 && e <= 4) {
    snprintf(out, len, "%s", label);
    return 1;
  }
  snprintf(out, len, "%s [1e%d]", label, e);
  return pow(10, -e);
}

enum { MAX_SERIES = 32, MAX_GROUPS = 14 };

typedef struct group {
  char name[96]; /* species (and x column), or observable */
  long column;    /* 2D: the data's column; -1 */
} group;

/* A picture of data against the model: pairs of series and the numbers they draw. */
typedef struct pairs {
  sc_plot_series series[MAX_SERIES];
  sc_plot_look looks[MAX_SERIES];
  char labels[MAX_SERIES][240];
  int ns;
  double *buf; /* the series' numbers */
} pairs;

static int pairs_begin(pairs *p, size_t doubles, char *err, size_t errlen) {
  p->ns = 0;
  p->buf = malloc(sizeof *p->buf * (doubles ? doubles : 1));
  if (!p->buf) snprintf(err, errlen, "out of memory");
  return p->buf ? 0 : 3;
}

/* Two series: the data of what (points, error bars when e is given) and
 * the best run's model there (a line), in one colour. */
static void add_pair(pairs *p, const char *what, int colour, int n, const double *x, const double *y, const double *e, int nm,
                     const double *mx, const double *my) {
  const int ns = p->ns;
  snprintf(p->labels[ns], sizeof p->labels[ns], "%.200s: data", what);
  p->series[ns] = (sc_plot_series){p->labels[ns], n, x, y, NULL};
  p->looks[ns] = (sc_plot_look){SC_PLOT_POINTS, colour, e};
  snprintf(p->labels[ns + 1], sizeof p->labels[ns + 1], "%.200s: fit", what);
  p->series[ns + 1] = (sc_plot_series){p->labels[ns + 1], nm, mx, my, NULL};
  p->looks[ns + 1] = (sc_plot_look){SC_PLOT_PLAIN, colour, NULL};
  p->ns += 2;
}

/* draws p and frees its numbers */
static int pairs_draw(pairs *p, const char *path, const char *title, const char *xlabel, const char *ylabel, char *err,
                      size_t errlen) {
  const int rc = sc_plot_looks(path, title, xlabel, ylabel, p->series, p->looks, p->ns, 0, err, errlen);
  free(p->buf);
  return rc ? 3 : 0;
}

/* The data and the best run at one observed time, over z. */
static int draw_profile_time(const table *res, const table *model, int two_d, double t, const char *scene, int have_sigma,
                             const char *path, char *err, size_t errlen) {
  const int ct = col_of(res, "t"), cz = col_of(res, "z"), cs = col_of(res, "species"), cv = col_of(res, "value"),
            csig = col_of(res, "sigma"), ccol = col_of(res, "column");
  const int mt = col_of(model, "t"), mcol = col_of(model, "column"), mx = col_of(model, "x");
  group g[MAX_GROUPS];
  int ng = 0;
  for (long r = 0; r < res->nrow; r++) {
    if (!same_time(num_of(res, r, ct), t)) continue;
    const long column = two_d ? (long)num_of(res, r, ccol) : -1;
    int k = 0;
    while (k < ng && (strcmp(g[k].name, cell_of(res, r, cs)) || g[k].column != column)) k++;
    if (k == ng && ng < MAX_GROUPS) {
      snprintf(g[ng].name, sizeof g[ng].name, "%s", cell_of(res, r, cs));
      g[ng++].column = column;
    }
  }
  pairs p;
  if (pairs_begin(&p, (size_t)(3 * res->nrow + 4 * model->nrow) * (size_t)ng, err, errlen)) return 3;
  double *at = p.buf;
  for (int k = 0; k < ng; k++) {
    /* the data: value +- sigma at each z */
    double *x = at, *y = x + res->nrow, *e = y + res->nrow;
    int n = 0;
    for (long r = 0; r < res->nrow; r++)
      if (same_time(num_of(res, r, ct), t) && !strcmp(cell_of(res, r, cs), g[k].name) &&
          (!two_d || (long)num_of(res, r, ccol) == g[k].column))
        x[n] = num_of(res, r, cz), y[n] = num_of(res, r, cv), e[n++] = num_of(res, r, csig);
    at = e + res->nrow;
    /* the model: the value of every cell over the cell (the cell holding z is what a datum is compared with) */
    const int mv = col_of(model, g[k].name);
    double *mxs = at, *mys = at + 2 * model->nrow;
    int nm = 0, cells = 0;
    double xc = NAN;
    for (long r = 0; mv >= 0 && r < model->nrow; r++)
      if (same_time(num_of(model, r, mt), t) && (!two_d || (long)num_of(model, r, mcol) == g[k].column)) {
        cells++;
        if (two_d) xc = num_of(model, r, mx);
      }
    int i = 0;
    for (long r = 0; mv >= 0 && r < model->nrow; r++)
      if (same_time(num_of(model, r, mt), t) && (!two_d || (long)num_of(model, r, mcol) == g[k].column)) {
        const double v = num_of(model, r, mv);
        mxs[nm] = (double)i / cells, mys[nm++] = v;
        mxs[nm] = (double)(i + 1) / cells, mys[nm++] = v;
        i++;
      }
    at += 4 * model->nrow;
    char what[224];
    if (two_d) snprintf(what, sizeof what, "%.100s, x = %.3g", g[k].name, xc);
    else snprintf(what, sizeof what, "%.100s", g[k].name);
    add_pair(&p, what, 2 + k, n, x, y, have_sigma ? e : NULL, nm, mxs, mys);
  }
  char title[600];
  snprintf(title, sizeof title, "%s: data and best fit at t = %g", scene, t);
  return pairs_draw(&p, path, title, "z", "volume fraction #gf", err, errlen);
}

/* The observables data and the best run's observables over t. */
static int draw_observables(const table *res, const table *model, const char *scene, int have_sigma, const char *path,
                            char *err, size_t errlen) {
  const int ct = col_of(res, "t"), co = col_of(res, "observable"), cv = col_of(res, "value"), csig = col_of(res, "sigma");
  const int mt = col_of(model, "t");
  group g[MAX_GROUPS];
  int ng = 0;
  for (long r = 0; r < res->nrow; r++) {
    int k = 0;
    while (k < ng && strcmp(g[k].name, cell_of(res, r, co))) k++;
    if (k == ng && ng < MAX_GROUPS) snprintf(g[ng++].name, sizeof g[0].name, "%s", cell_of(res, r, co));
  }
  pairs p;
  if (pairs_begin(&p, (size_t)(3 * res->nrow + 2 * model->nrow) * (size_t)ng, err, errlen)) return 3;
  double *at = p.buf;
  for (int k = 0; k < ng; k++) {
    double *x = at, *y = x + res->nrow, *e = y + res->nrow;
    int n = 0;
    for (long r = 0; r < res->nrow; r++)
      if (!strcmp(cell_of(res, r, co), g[k].name)) x[n] = num_of(res, r, ct), y[n] = num_of(res, r, cv), e[n++] = num_of(res, r, csig);
    at = e + res->nrow;
    double *mxs = at, *mys = at + model->nrow;
    const int mv = col_of(model, g[k].name);
    int nm = 0;
    for (long r = 0; mv >= 0 && r < model->nrow; r++) mxs[nm] = num_of(model, r, mt), mys[nm++] = num_of(model, r, mv);
    at += 2 * model->nrow;
    add_pair(&p, g[k].name, 2 + k, n, x, y, have_sigma ? e : NULL, nm, mxs, mys);
  }
  char title[600];
  snprintf(title, sizeof title, "%s: observables, data and best fit", scene);
  return pairs_draw(&p, path, title, "t", "value", err, errlen);
}

/* residuals.csv's residual over z (profiles: a colour per time) or t
 * (observables: a colour per observable), with the zero line */
static int draw_residuals(const table *res, int observables, const char *scene, int have_sigma, const char *path, char *err,
                          size_t errlen) {
  const int ct = col_of(res, "t"), cz = col_of(res, "z"), co = col_of(res, "observable"), cr = col_of(res, "residual");
  double keys[MAX_GROUPS];
  group g[MAX_GROUPS];
  int ng = 0;
  for (long r = 0; r < res->nrow; r++) {
    int k = 0;
    if (observables) {
      while (k < ng && strcmp(g[k].name, cell_of(res, r, co))) k++;
      if (k == ng && ng < MAX_GROUPS) snprintf(g[ng++].name, sizeof g[0].name, "%s", cell_of(res, r, co));
    } else {
      const double t = num_of(res, r, ct);
      while (k < ng && !same_time(keys[k], t)) k++;
      if (k == ng && ng < MAX_GROUPS) keys[ng] = t, snprintf(g[ng++].name, sizeof g[0].name, "t = %g", t);
    }
  }
  double *buf = malloc(sizeof *buf * (size_t)(2 * res->nrow * (ng > 0 ? ng : 1) + 4));
  if (!buf) {
    snprintf(err, errlen, "out of memory");
    return 3;
  }
  sc_plot_series series[MAX_SERIES];
  sc_plot_look looks[MAX_SERIES];
  double lo = INFINITY, hi = -INFINITY, *at = buf;
  int ns = 0;
  for (int k = 0; k < ng; k++) {
    double *x = at, *y = at + res->nrow;
    int n = 0;
    for (long r = 0; r < res->nrow; r++)
      if (observables ? !strcmp(cell_of(res, r, co), g[k].name) : same_time(num_of(res, r, ct), keys[k])) {
        x[n] = num_of(res, r, observables ? ct : cz), y[n++] = num_of(res, r, cr);
        lo = fmin(lo, x[n - 1]), hi = fmax(hi, x[n - 1]);
      }
    at += 2 * res->nrow;
    looks[ns] = (sc_plot_look){SC_PLOT_POINTS, 2 + k, NULL};
    series[ns++] = (sc_plot_series){g[k].name, n, x, y, NULL};
  }
  char ylabel[96];
  const double f = unit_of(res, cr, have_sigma ? "(model - value) / sigma" : "model - value", ylabel, sizeof ylabel);
  for (int k = 0; k < ns; k++)
    for (int i = 0; i < series[k].n; i++) ((double *)series[k].y)[i] *= f;
  const double zx[2] = {lo, hi}, zy[2] = {0, 0};
  looks[ns] = (sc_plot_look){SC_PLOT_PLAIN, 1, NULL};
  series[ns++] = (sc_plot_series){"", 2, zx, zy, NULL};
  char title[600];
  snprintf(title, sizeof title, "%s: residuals of the best fit", scene);
  const int rc = sc_plot_looks(path, title, observables ? "t" : "z", ylabel, series, looks, ns, 0, err, errlen);
  free(buf);
  return rc ? 3 : 0;
}

/* fit.csv's chi2 of every run over its evaluation number, and the best so far */
static int draw_chi2(const table *runs, const char *scene, const char *path, char *err, size_t errlen) {
  const int ce = col_of(runs, "evaluation"), ck = col_of(runs, "kind"), cc = col_of(runs, "chi2");
  if (ce < 0 || ck < 0 || cc < 0) {
    snprintf(err, errlen, "%s: fit.csv lacks evaluation, kind or chi2", path);
    return 2;
  }
  const long n = runs->nrow;
  double *buf = malloc(sizeof *buf * (size_t)(6 * n + 1));
  if (!buf) {
    snprintf(err, errlen, "out of memory");
    return 3;
  }
  double *sx = buf, *sy = sx + n, *jx = sy + n, *jy = jx + n, *bx = jy + n, *by = bx + n, best = INFINITY;
  int ks = 0, kj = 0, kb = 0;
  long rejected = 0;
  for (long r = 0; r < n; r++) {
    const double e = num_of(runs, r, ce), c = num_of(runs, r, cc);
    if (!isfinite(c)) {
      rejected++;
      continue;
    }
    if (!strcmp(cell_of(runs, r, ck), "step")) sx[ks] = e, sy[ks++] = c;
    else jx[kj] = e, jy[kj++] = c;
    if (c < best) best = c;
    bx[kb] = e, by[kb++] = best;
  }
  const sc_plot_series series[3] = {
      {"best so far", kb, bx, by, NULL}, {"step runs", ks, sx, sy, NULL}, {"Jacobian runs", kj, jx, jy, NULL}};
  const sc_plot_look looks[3] = {{SC_PLOT_PLAIN, 1, NULL}, {SC_PLOT_POINTS, 6, NULL}, {SC_PLOT_POINTS, 3, NULL}};
  char title[600];
  if (rejected) snprintf(title, sizeof title, "%s: chi2 of every run (%ld rejected, not shown)", scene, rejected);
  else snprintf(title, sizeof title, "%s: chi2 of every run", scene);
  const int rc = sc_plot_looks(path, title, "evaluation", "chi2", series, looks, 3, 1, err, errlen);
  free(buf);
  return rc ? 3 : 0;
}

int sc_plot_fit(const char *fit_dir, const char *out_dir, char *err, size_t errlen) {
  char best[4096], path[4096], scene[256] = "fit";
  if (sc_path_join(best, sizeof best, fit_dir, "best")) {
    snprintf(err, errlen, "%s: path too long", fit_dir);
    return 2;
  }
  table res = {0}, runs = {0}, model = {0};
  int rc = table_read(fit_dir, "residuals.csv", &res, err, errlen);
  if (!rc) rc = table_read(fit_dir, "fit.csv", &runs, err, errlen);
  const int observables = !rc && col_of(&res, "observable") >= 0, two_d = !rc && col_of(&res, "column") >= 0;
  if (!rc) rc = table_read(best, observables ? "observables.csv" : two_d ? "field.csv" : "column.csv", &model, err, errlen);
  if (!rc) {
    const char *need[] = {"t", "value", "sigma", "residual", observables ? "observable" : "z", observables ? "t" : "species"};
    for (int k = 0; k < 6 && !rc; k++)
      if (col_of(&res, need[k]) < 0) {
        snprintf(err, errlen, "%s/residuals.csv: no column %s", fit_dir, need[k]);
        rc = 2;
      }
    if (!rc && col_of(&model, "t") < 0) {
      snprintf(err, errlen, "%s: its table has no column t", best);
      rc = 2;
    }
  }
  /* the scene's name (best/scene.resolved.yaml) and whether sigma was given (fit.json) */
  int have_sigma = 0;
  char line[1024];
  if (!rc && !sc_path_join(path, sizeof path, best, "scene.resolved.yaml")) {
    FILE *y = fopen(path, "r");
    while (y && fgets(line, sizeof line, y))
      if (sscanf(line, "name: %255[^\n]", scene) == 1) break;
    if (y) fclose(y);
  }
  if (!rc && !sc_path_join(path, sizeof path, fit_dir, "fit.json")) {
    FILE *j = fopen(path, "r");
    while (j && fgets(line, sizeof line, j))
      if (strstr(line, "\"sigma\": \"given by the data\"")) have_sigma = 1;
    if (j) fclose(j);
  }
  if (!rc && sc_mkdir_p(out_dir, err, errlen)) rc = 3;
  if (!rc && observables) {
    if (sc_path_join(path, sizeof path, out_dir, "fit_observables.png")) rc = 3;
    else rc = draw_observables(&res, &model, scene, have_sigma, path, err, errlen);
  } else if (!rc) {
    /* one picture per observed time, in the order of the data */
    const int ct = col_of(&res, "t");
    for (long r = 0; r < res.nrow && !rc; r++) {
      const double t = num_of(&res, r, ct);
      long q = 0;
      while (q < r && !same_time(num_of(&res, q, ct), t)) q++;
      if (q < r) continue;
      char name[64];
      snprintf(name, sizeof name, "fit_t%.10g.png", t);
      if (sc_path_join(path, sizeof path, out_dir, name)) rc = 3;
      else rc = draw_profile_time(&res, &model, two_d, t, scene, have_sigma, path, err, errlen);
    }
  }
  if (!rc) rc = sc_path_join(path, sizeof path, out_dir, "residuals.png") ? 3
                                                                         : draw_residuals(&res, observables, scene, have_sigma, path, err, errlen);
  if (!rc) rc = sc_path_join(path, sizeof path, out_dir, "chi2.png") ? 3 : draw_chi2(&runs, scene, path, err, errlen);
  table_free(&res), table_free(&runs), table_free(&model);
  return rc;
}
