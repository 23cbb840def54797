/* The run: scene -> operator -> integrator -> output, with the checks of
 * model.md section 8 at every output (and every step for heun). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "integrate/integrator.h"
#include "numerics/kt.h"
#include "output/writer.h"
#include "scene/scene.h"
#include "segcrush/segcrush.h"

typedef struct run_state {
  const sc_config *cfg;
  sc_operator op;
  double *phi;   /* nz x n full states, scratch */
  char failure[512];
  int progress;
  double wall0, last_progress;
  long rhs_at_step;
} run_state;

static double now(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static int rhs(double t, const double *y, double *ydot, void *ctx) {
  run_state *rs = ctx;
  return sc_operator_rhs(&rs->op, t, y, ydot, SC_PART_ALL);
}

/* Finite and within [-tol, 1 + tol] in every cell (model.md section 8). */
static int check_state(double t, const double *y, void *ctx) {
  run_state *rs = ctx;
  const sc_config *c = rs->cfg;
  const int n = c->n;
  sc_operator_full_state(&rs->op, y, rs->phi);
  for (int i = 0; i < c->nz; i++)
    for (int k = 0; k < n; k++) {
      const double v = rs->phi[(size_t)i * n + k];
      if (!isfinite(v) || v < -c->phi_tol || v > 1 + c->phi_tol) {
        snprintf(rs->failure, sizeof rs->failure,
                 "%s volume fraction %.17g at t = %.17g in cell %d (z = %.6g), species %s (allowed: [-%g, 1 + %g], solver.phi_tol)",
                 isfinite(v) ? "out-of-range" : "non-finite", v, t, i, (i + 0.5) / c->nz, c->names[k], c->phi_tol,
                 c->phi_tol);
        return 1;
      }
    }
  return 0;
}

static void show_progress(run_state *rs, double t, long steps, int final) {
  if (!rs->progress) return;
  const double w = now() - rs->wall0;
  if (!final && (w < 1 || w - rs->last_progress < 0.2)) return;
  if (final && rs->last_progress == 0) return; /* never shown: stay quiet */
  rs->last_progress = w;
  const double frac = t / rs->cfg->t_end;
  const double eta = frac > 0 ? w * (1 - frac) / frac : 0;
  fprintf(stderr, "\rsegcrush: t = %-10.4g of %g (%3.0f%%), %ld steps, %.1f s, ETA %.1f s   ", t, rs->cfg->t_end,
          100 * frac, steps, w, eta);
  if (final) fputc('\n', stderr);
  fflush(stderr);
}

static double max_sum_error(const sc_config *c, const double *phi) {
  double e = 0;
  for (int i = 0; i < c->nz; i++) {
    double s = 0;
    for (int k = 0; k < c->n; k++) s += phi[(size_t)i * c->n + k];
    if (fabs(s - 1) > e) e = fabs(s - 1);
  }
  return e;
}

static void species_mass(const sc_config *c, const double *phi, double *mass) {
  for (int k = 0; k < c->n; k++) {
    double s = 0;
    for (int i = 0; i < c->nz; i++) s += phi[(size_t)i * c->n + k];
    mass[k] = s / c->nz;
  }
}

sc_status sc_run(const sc_scene *scene, const sc_run_options *options, sc_run_report *report, char *err,
                 size_t errlen) {
  static const sc_run_options no_options;
  if (!options) options = &no_options;
  const sc_config *c = sc_scene_config(scene);
  memset(report, 0, sizeof *report);
  const double wall0 = now();
  const int n = c->n;
  const size_t nzn = (size_t)c->nz * n;

  if (sc_mkdir_p(c->out_dir, err, errlen)) return SC_ERR_IO;
  char path[4096];
  if (sc_path_join(path, sizeof path, c->out_dir, "scene.resolved.yaml") ||
      sc_ynode_emit(scene->tree, path, err, errlen))
    return SC_ERR_IO;

  run_state rs = {.cfg = c, .wall0 = wall0};
  rs.progress = !options->quiet && isatty(STDERR_FILENO);
  sc_column_writer col = {0};
  sc_integrator *it = NULL;
  double *y0 = NULL, *mass0 = malloc(2 * (size_t)n * sizeof *mass0);
  rs.phi = malloc(nzn * sizeof *rs.phi);
  sc_status st = SC_OK;
  char terms[256] = "";
  if (!mass0 || !rs.phi || sc_operator_init(&rs.op, c)) {
    snprintf(err, errlen, "out of memory setting up the operator");
    free(mass0);
    free(rs.phi);
    return SC_ERR_RUN;
  }
  double *mass1 = mass0 + n;
  rs.op.hook = options->rhs_hook;
  rs.op.hook_data = options->hook_data;
  sc_operator_terms(&rs.op, terms, sizeof terms);

  const int m = sc_operator_m(&rs.op);
  const long neq = sc_operator_size(&rs.op);
  y0 = malloc((size_t)neq * sizeof *y0);
  if (!y0) {
    snprintf(err, errlen, "out of memory");
    st = SC_ERR_RUN;
    goto done;
  }
  for (int i = 0; i < c->nz; i++)
    for (int k = 0; k < m; k++) y0[(size_t)i * m + k] = c->phi0[(size_t)i * n + k];
  species_mass(c, c->phi0, mass0);

  if (sc_column_open(&col, c->out_dir, c, err, errlen)) {
    st = SC_ERR_IO;
    goto done;
  }
  const sc_integrator_config icfg = {c->method, c->dt, c->rtol, c->atol, c->erk_table, c->max_steps};
  if (sc_integrator_create(&icfg, neq, 0.0, y0, rhs, &rs, &it, err, errlen)) {
    st = SC_ERR_RUN;
    goto done;
  }
  sc_operator_full_state(&rs.op, y0, rs.phi);
  if (sc_column_write(&col, 0.0, rs.phi, err, errlen)) {
    st = SC_ERR_IO;
    goto done;
  }
  report->max_sum_error = max_sum_error(c, rs.phi);

  /* outputs at k * output_dt and at t_end */
  const long nout = (long)floor(c->t_end / c->output_dt * (1 + 1e-12));
  const int extra = nout * c->output_dt < c->t_end * (1 - 1e-12);
  sc_integrator_stats stats = {0};
  for (long k = 1; k <= nout + extra; k++) {
    const double tout = k <= nout ? (double)k * c->output_dt : c->t_end;
    char ierr[512];
    const int rc = sc_integrator_advance(it, tout, c->method == SC_METHOD_HEUN ? check_state : NULL, &rs, ierr,
                                         sizeof ierr);
    const double *y = sc_integrator_state(it);
    report->t_final = sc_integrator_time(it);
    if (rc == 0 && check_state(tout, y, &rs)) {
      st = SC_ERR_RUN;
      snprintf(report->reason, sizeof report->reason, "%s", rs.failure);
      break;
    }
    if (rc != 0) {
      st = SC_ERR_RUN;
      if (rs.failure[0])
        snprintf(report->reason, sizeof report->reason, "%s", rs.failure);
      else if (rs.op.failed)
        snprintf(report->reason, sizeof report->reason, "%.250s; %.250s", rs.op.failure, ierr);
      else
        snprintf(report->reason, sizeof report->reason, "%s", ierr);
      break;
    }
    report->t_final = tout;
    sc_operator_full_state(&rs.op, y, rs.phi);
    if (sc_column_write(&col, tout, rs.phi, err, errlen)) {
      st = SC_ERR_IO;
      snprintf(report->reason, sizeof report->reason, "%s", err);
      break;
    }
    const double e = max_sum_error(c, rs.phi);
    if (e > report->max_sum_error) report->max_sum_error = e;
    sc_integrator_get_stats(it, &stats);
    show_progress(&rs, tout, stats.steps, 0);
  }
  sc_integrator_get_stats(it, &stats);
  show_progress(&rs, report->t_final, stats.steps, 1);
  report->steps = stats.steps;
  report->failed_steps = stats.failed_steps;
  report->rhs_evals = stats.rhs_evals;

done:
  if (st == SC_OK) snprintf(report->reason, sizeof report->reason, "completed");
  else if (!report->reason[0]) snprintf(report->reason, sizeof report->reason, "%s", err);
  report->status = st;
  {
    char cerr[512];
    if (sc_column_close(&col, cerr, sizeof cerr) && st == SC_OK) {
      st = SC_ERR_IO;
      snprintf(err, errlen, "%s", cerr);
    }
  }
  const double *yend = it ? sc_integrator_state(it) : y0;
  if (yend) {
    sc_operator_full_state(&rs.op, yend, rs.phi);
    species_mass(c, rs.phi, mass1);
    for (int k = 0; k < n; k++) mass1[k] = mass0[k] > 0 ? (mass1[k] - mass0[k]) / mass0[k] : mass1[k];
  } else {
    memset(mass1, 0, (size_t)n * sizeof *mass1);
  }
  report->wall_seconds = now() - wall0;
  const sc_summary sum = {c, terms, report, mass1};
  char serr[512];
  if (sc_summary_write(c->out_dir, &sum, serr, sizeof serr) && st == SC_OK) {
    st = SC_ERR_IO;
    snprintf(err, errlen, "%s", serr);
  }
  if (st == SC_ERR_RUN && report->reason[0]) snprintf(err, errlen, "%s", report->reason);
  report->status = st;
  sc_integrator_free(&it);
  sc_operator_free(&rs.op);
  free(y0);
  free(mass0);
  free(rs.phi);
  return st;
}
