/* segcrush convergence: the spatial error of a scene against nz.
 *
 * The scene runs at each nz with an adaptive method at a tolerance tight
 * enough that the time error is negligible (the scene's erk, imex or bdf, or
 * erk in place of heun; rtol given, atol = 1e-3 rtol). The final state of
 * the recorded column of each run is projected onto the coarsest grid by
 * cell averaging (every nz must be a multiple of the first), and compared
 * with the finest run's: err_max (over cells and species) and err_l1 (sum
 * over species of sum_i |e_i| dz). observed_order = log(e_k / e_k+1) /
 * log(nz_k+1 / nz_k) of err_l1 against the finest grid (which overstates the
 * order while the finest grid's own error is not negligible), and
 * richardson_order = log(d_k / d_k+1) / log(nz_k+1 / nz_k) with d_k the L1
 * difference of consecutive runs, which needs no reference. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "output/plot.h"
#include "output/writer.h"
#include "simulate.h"

/* The final output of the scene at nz cells (nz x n, caller frees), or NULL with err set. */
static double *final_state(const sc_scene *base, int nz, const char *method, double rtol, sc_status *st, char *err,
                           size_t errlen) {
  char a[64], b[64], c[64], m[64];
  snprintf(a, sizeof a, "grid.nz=%d", nz);
  snprintf(b, sizeof b, "solver.rtol=%.17g", rtol);
  snprintf(c, sizeof c, "solver.atol=%.17g", rtol * 1e-3);
  snprintf(m, sizeof m, "solver.method=%s", method);
  const char *sets[] = {a, b, c, m};
  sc_scene *s = NULL;
  *st = sc_scene_reload(base, sets, 4, &s, err, errlen);
  if (*st) return NULL;
  const sc_config *cfg = sc_scene_config(s);
  sc_history h = {.frame = (size_t)cfg->nz * cfg->n};
  sc_run_report rep;
  const sc_run_options opt = {.quiet = 1};
  *st = sc_simulate(s, &opt, sc_history_sink, NULL, &h, &rep, NULL, 0, NULL, err, errlen);
  double *last = NULL;
  if (!*st && h.len >= h.frame) {
    last = malloc(h.frame * sizeof *last);
    if (last) memcpy(last, h.data + h.len - h.frame, h.frame * sizeof *last);
    else *st = SC_ERR_RUN, snprintf(err, errlen, "out of memory");
  } else if (!*st) {
    *st = SC_ERR_RUN;
    snprintf(err, errlen, "nz %d: the run gave no output", nz);
  }
  free(h.data);
  sc_scene_free(&s);
  return last;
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

static void diff_norms(const double *a, const double *b, int nz0, int n, double *emax, double *el1) {
  double m = 0, s = 0;
  for (size_t k = 0; k < (size_t)nz0 * n; k++) {
    const double d = fabs(a[k] - b[k]);
    m = fmax(m, d);
    s += d;
  }
  *emax = m;
  *el1 = s / nz0;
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
  const char *method = c->method == SC_METHOD_IMEX ? "imex" : c->method == SC_METHOD_BDF ? "bdf" : "erk";
  const int nz0 = o->nz[0];
  double *proj = malloc((size_t)K * nz0 * n * sizeof *proj);
  if (!proj) {
    snprintf(err, errlen, "out of memory");
    return SC_ERR_RUN;
  }
  sc_status st = SC_OK;
  for (int k = 0; k < K && !st; k++) {
    if (!o->quiet) fprintf(stderr, "convergence: nz %d (%s, rtol %g)\n", o->nz[k], method, o->rtol);
    double *u = final_state(scene, o->nz[k], method, o->rtol, &st, err, errlen);
    if (u) project(u, o->nz[k], n, nz0, proj + (size_t)k * nz0 * n);
    free(u);
  }
  if (st) {
    free(proj);
    return st;
  }
  double emax[16], el1[16], dmax[16], dl1[16];
  const double *fine = proj + (size_t)(K - 1) * nz0 * n;
  for (int k = 0; k < K; k++) {
    diff_norms(proj + (size_t)k * nz0 * n, fine, nz0, n, &emax[k], &el1[k]);
    if (k + 1 < K)
      diff_norms(proj + (size_t)k * nz0 * n, proj + (size_t)(k + 1) * nz0 * n, nz0, n, &dmax[k], &dl1[k]);
  }
  free(proj);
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
  fprintf(f, "nz,err_max,err_l1,observed_order,richardson_order\n");
  for (int k = 0; k < K; k++) {
    fprintf(f, "%d,", o->nz[k]);
    sc_fput_number(f, emax[k]);
    fputc(',', f);
    sc_fput_number(f, el1[k]);
    fputc(',', f);
    if (k + 2 < K && el1[k + 1] > 0) fprintf(f, "%.6g", log(el1[k] / el1[k + 1]) / log((double)o->nz[k + 1] / o->nz[k]));
    fputc(',', f);
    if (k + 2 < K && dl1[k + 1] > 0) fprintf(f, "%.6g", log(dl1[k] / dl1[k + 1]) / log((double)o->nz[k + 1] / o->nz[k]));
    fputc('\n', f);
  }
  if (fclose(f)) {
    snprintf(err, errlen, "%s: write failed", path);
    return SC_ERR_IO;
  }
  if (!o->quiet) {
    fprintf(stderr, "%6s %12s %12s %10s %10s\n", "nz", "err_max", "err_l1", "order", "richardson");
    for (int k = 0; k < K; k++) {
      fprintf(stderr, "%6d %12.4e %12.4e", o->nz[k], emax[k], el1[k]);
      if (k + 2 < K) fprintf(stderr, " %10.3f %10.3f", log(el1[k] / el1[k + 1]) / log((double)o->nz[k + 1] / o->nz[k]),
                             log(dl1[k] / dl1[k + 1]) / log((double)o->nz[k + 1] / o->nz[k]));
      fputc('\n', stderr);
    }
  }
  /* the picture: both errors against nz, with a second-order slope through the first L1 point */
  double xs[16], ymax[16], yl1[16], ys2[16];
  for (int k = 0; k + 1 < K; k++) {
    xs[k] = o->nz[k];
    ymax[k] = emax[k];
    yl1[k] = el1[k];
    ys2[k] = el1[0] * pow((double)o->nz[0] / o->nz[k], 2);
  }
  const sc_plot_series series[3] = {{"max error", K - 1, xs, ymax, NULL},
                                    {"L1 error", K - 1, xs, yl1, NULL},
                                    {"slope -2", K - 1, xs, ys2, NULL}};
  char title[256], perr[512];
  snprintf(title, sizeof title, "%s: error against the finest grid (nz %d)", c->name, o->nz[K - 1]);
  if (sc_path_join(path, sizeof path, o->out_dir, "convergence.png") ||
      sc_plot_loglog(path, title, "nz", "error of the final state", series, 3, perr, sizeof perr)) {
    if (!o->quiet) fprintf(stderr, "convergence: no picture: %s\n", perr);
  }
  return SC_OK;
}
