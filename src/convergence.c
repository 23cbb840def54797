/* segcrush convergence: the spatial error of a scene against nz.
 *
 * The scene runs at each nz with an adaptive method at a tolerance tight
 * enough that the time error is negligible (the scene's erk, imex or bdf, or
 * erk in place of heun; rtol given, atol = 1e-3 rtol). Every output of the
 * recorded column of each run is projected onto the coarsest grid by cell
 * averaging (every nz must be a multiple of the first) and compared with the
 * finest run's at the same time: the final state alone would call a column
 * that is mixed by t_end accurate however wrong its way there was. At each
 * output time the max over cells and species and the L1 (sum over species
 * of sum_i |e_i| dz); over the times, err_max and err_l1 are the max of
 * each, err_l1_mean the L1 averaged over t (trapezoidal), final_err_* the
 * final time's. observed_order = log(e_k / e_k+1) / log(nz_k+1 / nz_k) of
 * err_l1 against the finest grid (which overstates the order while the
 * finest grid's own error is not negligible), and richardson_order the same
 * with e_k the err_l1 of consecutive runs, which needs no reference. With
 * an observable named (--observable), the series is that observable at
 * every output instead of the state: one number a time, its absolute
 * difference the error. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "output/plot.h"
#include "output/writer.h"
#include "simulate.h"

/* A run's outputs: every frame of the recorded column (nz x n each) and its
 * time, and with an observable asked for its value at each (obs, nt). */
typedef struct outputs {
  sc_history h;
  double *t;
  size_t nt, cap;
  int which;   /* the observable's index in the scene's observe: list, or -1 */
  double *obs;
  size_t nobs, obs_cap;
} outputs;

static int observable_sink(void *ctx, double t, const double *values, int n, char *err, size_t errlen) {
  outputs *o = ctx;
  (void)n;
  if (o->nobs == o->obs_cap) {
    const size_t cap = 2 * o->obs_cap + 16;
    double *v = realloc(o->obs, cap * sizeof *v);
    if (!v) {
      snprintf(err, errlen, "out of memory keeping the observable at t = %.17g", t);
      return -1;
    }
    o->obs = v;
    o->obs_cap = cap;
  }
  o->obs[o->nobs++] = values[o->which];
  return 0;
}

static int outputs_sink(void *ctx, double t, const double *phi, const double *field, char *err, size_t errlen) {
  outputs *o = ctx;
  if (o->nt == o->cap) {
    const size_t cap = 2 * o->cap + 16;
    double *nt = realloc(o->t, cap * sizeof *nt);
    if (!nt) {
      snprintf(err, errlen, "out of memory keeping the output times");
      return -1;
    }
    o->t = nt;
    o->cap = cap;
  }
  o->t[o->nt++] = t;
  return sc_history_sink(&o->h, t, phi, field, err, errlen);
}

/* The scene run at nz cells into out (caller frees out->h.data, out->t), or an error. */
static sc_status run_at(const sc_scene *base, int nz, const char *method, double rtol, int which, outputs *out,
                        char *err, size_t errlen) {
  char a[64], b[64], c[64], m[64];
  snprintf(a, sizeof a, "grid.nz=%d", nz);
  snprintf(b, sizeof b, "solver.rtol=%.17g", rtol);
  snprintf(c, sizeof c, "solver.atol=%.17g", rtol * 1e-3);
  snprintf(m, sizeof m, "solver.method=%s", method);
  const char *sets[] = {a, b, c, m};
  sc_scene *s = NULL;
  sc_status st = sc_scene_reload(base, sets, 4, &s, err, errlen);
  if (st) return st;
  const sc_config *cfg = sc_scene_config(s);
  *out = (outputs){.h = {.frame = (size_t)cfg->nz * cfg->n}, .which = which};
  sc_run_report rep;
  const sc_run_options opt = {.quiet = 1};
  sc_setup setup;
  st = sc_setup_init(&setup, s, err, errlen);
  if (!st) {
    const sc_sim_io io = {.sink = outputs_sink, .observable_sink = which >= 0 ? observable_sink : NULL, .ctx = out};
    st = sc_simulate_setup(&setup, &opt, &io, &rep, NULL, 0, NULL, err, errlen);
  }
  sc_setup_free(&setup);
  if (!st && out->nt == 0) {
    st = SC_ERR_RUN;
    snprintf(err, errlen, "nz %d: the run gave no output", nz);
  }
  sc_scene_free(&s);
  return st;
}

/* u (nz x n) averaged onto nz0 cells (nz0 x n) */
static void project(const double *u, int nz, int n, int nz0, double *out) {
  const int r = nz / nz0;
  for (int i = 0; i < nz0; i++)
    for (int q = 0; q < n; q++) {
      double s = 0;
      for (int j = 0; j < r; j++) s += u[(size_t)(i * r + j) * n + q];
      out[(size_t)i * n + q] = s / r;
    }
}

/* The series a run is compared by: one row of `width` numbers per output
 * time (nt x width, caller frees). Today the state itself, every frame
 * averaged onto the coarsest grid (width nz0 x n, weight dz0 = 1/nz0 per
 * number so that the row's weighted sum is the L1 norm over z). This is the
 * one place that decides what is compared: a named observable would map
 * each frame to its value here (width 1, weight 1). */
typedef struct compared {
  double *y;
  size_t nt, width;
  double weight;
} compared;

static int compared_series(const outputs *run, int nz, int n, int nz0, compared *out) {
  out->nt = run->nt;
  if (run->which >= 0) { /* the observable: one number a time */
    out->width = 1;
    out->weight = 1;
    out->y = malloc(out->nt * sizeof *out->y);
    if (!out->y) return -1;
    memcpy(out->y, run->obs, out->nt * sizeof *out->y);
    return 0;
  }
  out->width = (size_t)nz0 * n;
  out->weight = 1.0 / nz0;
  out->y = malloc(out->nt * out->width * sizeof *out->y);
  if (!out->y) return -1;
  for (size_t j = 0; j < run->nt; j++) project(run->h.data + j * run->h.frame, nz, n, nz0, out->y + j * out->width);
  return 0;
}

/* The differences of two series at every output time: at t_j the max over
 * the row and the weighted sum of |a - b| (the L1 over z); over t, the max of
 * each (emax, el1), the time average of the L1 by the trapezoidal rule over
 * the output times (el1_t), and the final time's two (fmax_, fl1). */
typedef struct norms {
  double emax, el1, el1_t, fmax_, fl1;
} norms;

static norms diff_norms(const compared *a, const compared *b, const double *t) {
  norms r = {0};
  double prev = 0;
  for (size_t j = 0; j < a->nt; j++) {
    double m = 0, s = 0;
    for (size_t k = 0; k < a->width; k++) {
      const double d = fabs(a->y[j * a->width + k] - b->y[j * b->width + k]);
      m = fmax(m, d);
      s += d;
    }
    s *= a->weight;
    r.emax = fmax(r.emax, m);
    r.el1 = fmax(r.el1, s);
    if (j) r.el1_t += 0.5 * (s + prev) * (t[j] - t[j - 1]);
    prev = s;
    r.fmax_ = m;
    r.fl1 = s;
  }
  const double span = a->nt > 1 ? t[a->nt - 1] - t[0] : 0;
  r.el1_t = span > 0 ? r.el1_t / span : r.fl1;
  return r;
}

sc_status sc_convergence(const sc_scene *scene, const sc_convergence_options *o, char *err, size_t errlen) {
  const sc_config *c = sc_scene_config(scene);
  const int K = o->nnz, n = c->n;
  if (K < 3 || K > 16) {
    snprintf(err, errlen, "convergence needs 3 to 16 grids (--nz 20,40,80,160), got %d", K);
    return SC_ERR_SCENE;
  }
  for (int k = 0; k < K; k++)
    if (o->nz[k] < 3 || (k && (o->nz[k] <= o->nz[k - 1] || o->nz[k] % o->nz[0]))) {
      snprintf(err, errlen, "--nz must ascend from at least 3, each a multiple of the first (%d), e.g. 20,40,80,160",
               o->nz[0]);
      return SC_ERR_SCENE;
    }
  if (!(o->rtol > 0 && o->rtol < 1)) {
    snprintf(err, errlen, "--rtol must lie in (0, 1)");
    return SC_ERR_SCENE;
  }
  int which = -1;
  for (int k = 0; o->observable && k < c->nobservables; k++)
    if (!strcmp(c->observables[k].name, o->observable)) which = k;
  if (o->observable && which < 0) {
    size_t at = (size_t)snprintf(err, errlen, "--observable %s: the scene observes no such quantity (its observe: list has",
                                 o->observable);
    for (int k = 0; k < c->nobservables && at < errlen; k++)
      at += (size_t)snprintf(err + at, errlen - at, "%s %s", k ? "," : "", c->observables[k].name);
    if (at < errlen) snprintf(err + at, errlen - at, "%s)", c->nobservables ? "" : " none");
    return SC_ERR_SCENE;
  }
  const char *method = c->method == SC_METHOD_IMEX ? "imex" : c->method == SC_METHOD_BDF ? "bdf" : "erk";
  const int nz0 = o->nz[0];
  compared ser[16] = {{0}};
  double *times = NULL;
  size_t nt = 0;
  sc_status st = SC_OK;
  for (int k = 0; k < K && !st; k++) {
    if (!o->quiet) fprintf(stderr, "convergence: nz %d (%s, rtol %g)\n", o->nz[k], method, o->rtol);
    outputs run;
    st = run_at(scene, o->nz[k], method, o->rtol, which, &run, err, errlen);
    if (!st && k && run.nt != nt) {
      st = SC_ERR_RUN;
      snprintf(err, errlen, "nz %d gave %zu outputs, nz %d gave %zu: the output times differ", o->nz[k], run.nt,
               o->nz[0], nt);
    }
    if (!st && compared_series(&run, o->nz[k], n, nz0, &ser[k])) st = SC_ERR_RUN, snprintf(err, errlen, "out of memory");
    if (!st && !k) {
      times = run.t;
      nt = run.nt;
      run.t = NULL;
    }
    free(run.h.data);
    free(run.t);
    free(run.obs);
  }
  norms e[16] = {{0}}, d[16] = {{0}};
  if (!st)
    for (int k = 0; k < K; k++) {
      e[k] = diff_norms(&ser[k], &ser[K - 1], times);
      if (k + 1 < K) d[k] = diff_norms(&ser[k], &ser[k + 1], times);
    }
  for (int k = 0; k < K; k++) free(ser[k].y);
  free(times);
  if (st) return st;
  if (sc_mkdir_p(o->out_dir, err, errlen)) return SC_ERR_IO;
  char path[4096];
  if (sc_path_join(path, sizeof path, o->out_dir, "convergence.csv")) {
    snprintf(err, errlen, "%s: path too long", o->out_dir);
    return SC_ERR_IO;
  }
  FILE *f = fopen(path, "w");
  if (!f) {
    snprintf(err, errlen, "%s: cannot write", path);
    return SC_ERR_IO;
  }
  fprintf(f, "nz,err_max,err_l1,observed_order,richardson_order,err_l1_mean,final_err_max,final_err_l1\n");
  for (int k = 0; k < K; k++) {
    fprintf(f, "%d,", o->nz[k]);
    sc_fput_number(f, e[k].emax);
    fputc(',', f);
    sc_fput_number(f, e[k].el1);
    fputc(',', f);
    if (k + 2 < K && e[k + 1].el1 > 0) fprintf(f, "%.6g", log(e[k].el1 / e[k + 1].el1) / log((double)o->nz[k + 1] / o->nz[k]));
    fputc(',', f);
    if (k + 2 < K && d[k + 1].el1 > 0) fprintf(f, "%.6g", log(d[k].el1 / d[k + 1].el1) / log((double)o->nz[k + 1] / o->nz[k]));
    fputc(',', f);
    sc_fput_number(f, e[k].el1_t);
    fputc(',', f);
    sc_fput_number(f, e[k].fmax_);
    fputc(',', f);
    sc_fput_number(f, e[k].fl1);
    fputc('\n', f);
  }
  if (fclose(f)) {
    snprintf(err, errlen, "%s: write failed", path);
    return SC_ERR_IO;
  }
  if (!o->quiet) {
    fprintf(stderr, "convergence: errors over %zu output times (max over t; the L1 also averaged over t; at t_end)\n", nt);
    fprintf(stderr, "%6s %12s %12s %10s %10s %12s %12s\n", "nz", "err_max", "err_l1", "order", "richardson",
            "err_l1_mean", "final_l1");
    for (int k = 0; k < K; k++) {
      fprintf(stderr, "%6d %12.4e %12.4e", o->nz[k], e[k].emax, e[k].el1);
      if (k + 2 < K)
        fprintf(stderr, " %10.3f %10.3f", log(e[k].el1 / e[k + 1].el1) / log((double)o->nz[k + 1] / o->nz[k]),
                log(d[k].el1 / d[k + 1].el1) / log((double)o->nz[k + 1] / o->nz[k]));
      else
        fprintf(stderr, " %10s %10s", "", "");
      fprintf(stderr, " %12.4e %12.4e\n", e[k].el1_t, e[k].fl1);
    }
  }
  /* the picture: both errors against nz, with a second-order slope through the first L1 point */
  double xs[16], ymax[16], yl1[16], ys2[16];
  for (int k = 0; k + 1 < K; k++) {
    xs[k] = o->nz[k];
    ymax[k] = e[k].emax;
    yl1[k] = e[k].el1;
    ys2[k] = e[0].el1 * pow((double)o->nz[0] / o->nz[k], 2);
  }
  const sc_plot_series series[3] = {{"max error (over t, z, species)", K - 1, xs, ymax, NULL},
                                    {"L1 error (max over t)", K - 1, xs, yl1, NULL},
                                    {"slope -2", K - 1, xs, ys2, NULL}};
  char title[256], perr[512];
  snprintf(title, sizeof title, "%s: error against the finest grid (nz %d)", c->name, o->nz[K - 1]);
  if (sc_path_join(path, sizeof path, o->out_dir, "convergence.png") ||
      sc_plot_loglog(path, title, "nz", "error over the output times", series, 3, perr, sizeof perr)) {
    if (!o->quiet) fprintf(stderr, "convergence: no picture: %s\n", perr);
  }
  return SC_OK;
}
