/* segcrush workprec: error against wall time for each method.
 *
 * The reference is a bdf run at rtol_ref (--ref-rtol, default 1e-9, atol
 * 1e-3 of it; not moved by the tolerances asked for, so two studies share
 * it), checked against a second at rtol_ref / 10; their difference is the
 * reference's own error. A row whose error is within 10x of it measures the
 * reference as much as the method, and is marked. Each method and setting
 * (a tolerance for erk, imex and bdf; for heun its stable step halved
 * heun_dts times) is run `repeats` times; the errors are the max and RMS
 * over all output times, cells and species. Before anything runs, the
 * explicit rows' time is estimated from the stability limit (their step
 * counts cannot be less) and a short heun probe's cost per RHS evaluation. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "integrate/integrator.h"
#include "output/json.h"
#include "output/plot.h"
#include "output/writer.h"
#include "simulate.h"

static const char *const method_names[] = {"heun", "erk", "imex", "bdf"};

typedef struct row {
  int method;
  char setting[48];
  double err_max, err_rms, wall;
  long rhs, steps, newton;
  int ok, near_reference;
} row;

/* within this factor of the reference's own error, a row's error is the reference's as much as its own */
static const double near_reference_factor = 10;

/* What the explicit rows will cost, said before they start. */
typedef struct explicit_estimate {
  double heun_steps;     /* over every heun row, one repeat */
  double erk_steps;      /* a lower bound for each erk row */
  double rhs_seconds;    /* one RHS evaluation, measured by a short heun probe */
  double seconds;        /* every explicit row and repeat */
  int probed;
} explicit_estimate;

static int cmp_double(const void *a, const void *b) {
  const double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

/* One setting: a scene with overrides, run `repeats` times. */
static sc_status run_setting(const sc_scene *base, const char *const *sets, size_t nsets, int repeats, sc_history *h,
                             sc_run_report *rep, double *wall, char *err, size_t errlen) {
  /* the base scene's resolved tree plus the overrides */
  sc_scene *s = NULL;
  sc_status st = sc_scene_reload(base, sets, nsets, &s, err, errlen);
  if (st) return st;
  double walls[16];
  if (repeats > 16) repeats = 16;
  int ran = 0;
  for (int r = 0; r < repeats; r++) {
    h->len = 0;
    const sc_run_options opt = {.quiet = 1};
    st = sc_simulate(s, &opt, sc_history_sink, NULL, h, rep, NULL, 0, NULL, err, errlen);
    walls[ran++] = rep->wall_seconds;
    if (st) break;
  }
  /* the median of the runs made (a failed run ends the repeats) */
  qsort(walls, (size_t)ran, sizeof *walls, cmp_double);
  *wall = walls[ran / 2];
  sc_scene_free(&s);
  return st;
}

static void errors(const sc_history *a, const sc_history *ref, double *emax, double *erms) {
  double m = 0, s2 = 0;
  const size_t len = a->len < ref->len ? a->len : ref->len;
  for (size_t i = 0; i < len; i++) {
    const double d = fabs(a->data[i] - ref->data[i]);
    if (d > m || isnan(d)) m = isnan(d) ? INFINITY : d;
    s2 += d * d;
  }
  if (a->len != ref->len) m = INFINITY;
  *emax = m;
  *erms = len ? sqrt(s2 / (double)len) : INFINITY;
}

/* heun's first step: the largest stable step that divides output_dt. 0 (with
 * *dt0 and *limit), 1 when heun is skipped (said why unless quiet), -1 out of memory. */
static int heun_first_step(const sc_config *c, int quiet, double *dt0, double *limit) {
  double ld, lc;
  *limit = sc_scene_heun_limit(c, &ld, &lc);
  if (*limit < 0) return -1;
  const double k0 = ceil(c->output_dt / *limit * (1 - 1e-12));
  *dt0 = c->output_dt / k0;
  const double steps = c->t_end / *dt0;
  if (fabs(c->t_end / c->output_dt - nearbyint(c->t_end / c->output_dt)) > 1e-9 || steps > 2e6) {
    if (!quiet)
      fprintf(stderr, "workprec: heun skipped (%s; %.3g steps at its stable dt %.3g)\n",
              steps > 2e6 ? "too many steps" : "t_end is not a multiple of output_dt", steps, *dt0);
    return 1;
  }
  return 0;
}

/* The explicit rows' cost: heun's steps are t_end / dt for each of its rows;
 * erk's at least t_end over its own stability limit (heun's scaled by the
 * ratio of the tables' real-axis intervals). The cost of an RHS evaluation
 * is a short heun run's (about 200 steps at the stable step) wall time over
 * its evaluations. */
static explicit_estimate estimate_explicit(const sc_scene *scene, const sc_workprec_options *o, double heun_dt0,
                                           double limit, int with_heun) {
  const sc_config *c = sc_scene_config(scene);
  explicit_estimate e = {0};
  const int heun = with_heun && (o->methods & 1u), erk = (o->methods & 2u) != 0;
  if (!heun && !erk) return e;
  for (int k = 0; heun && k < o->heun_dts; k++) e.heun_steps += nearbyint(c->t_end / (heun_dt0 / pow(2, k)));
  int stages = 0;
  double interval = 0;
  /* the table's own interval, the one erk bounds its steps by */
  if (erk && !sc_integrator_erk_table_info(c->erk_table, &stages, &interval)) e.erk_steps = ceil(c->t_end / (limit * interval / 2) * (1 - 1e-12));
  const double dt = heun_dt0 > 0 ? heun_dt0 : limit;
  const double t_probe = fmin(c->t_end, 200 * dt);
  char sdt[64], st_end[64], sout[64];
  snprintf(sdt, sizeof sdt, "solver.dt=%.17g", dt);
  snprintf(st_end, sizeof st_end, "time.t_end=%.17g", t_probe);
  snprintf(sout, sizeof sout, "time.output_dt=%.17g", t_probe);
  const char *sets[] = {"solver.method=heun", sdt, st_end, sout};
  sc_history h = {.frame = (size_t)c->nz * c->n};
  sc_run_report rep;
  double wall;
  char perr[512];
  if (run_setting(scene, sets, 4, 1, &h, &rep, &wall, perr, sizeof perr) == SC_OK && rep.rhs_evals > 0) {
    e.probed = 1;
    e.rhs_seconds = wall / (double)rep.rhs_evals;
    e.seconds = o->repeats * e.rhs_seconds * (2 * e.heun_steps + o->ntols * e.erk_steps * stages);
  } else if (!o->quiet) {
    fprintf(stderr, "workprec: no time estimate (the probe run failed: %s)\n", perr);
  }
  free(h.data);
  return e;
}

sc_status sc_workprec(const sc_scene *scene, const sc_workprec_options *o, char *err, size_t errlen) {
  const sc_config *c = sc_scene_config(scene);
  if (o->ntols < 1) {
    snprintf(err, errlen, "workprec needs at least one tolerance");
    return SC_ERR_SCENE;
  }
  const double rtol_ref = o->ref_rtol > 0 ? o->ref_rtol : 1e-9;
  if (sc_mkdir_p(o->out_dir, err, errlen)) return SC_ERR_IO;
  char path[4096];
  if (sc_path_join(path, sizeof path, o->out_dir, "scene.resolved.yaml") ||
      sc_ynode_emit(scene->tree, path, err, errlen))
    return SC_ERR_IO;

  sc_history ref = {.frame = (size_t)c->nz * c->n}, ref2 = ref, h = ref;
  sc_run_report rep;
  double wall;
  char a[64], b[64];
  sc_status st = SC_OK;
  double heun_dt0 = 0, limit = 0;
  const int heun_skip = (o->methods & 1u) || (o->methods & 2u) ? heun_first_step(c, o->quiet || !(o->methods & 1u), &heun_dt0, &limit) : 1;
  if (heun_skip < 0) {
    snprintf(err, errlen, "out of memory");
    st = SC_ERR_RUN;
    goto done;
  }
  const explicit_estimate est = estimate_explicit(scene, o, heun_dt0, limit, heun_skip == 0);
  if (!o->quiet) {
    fprintf(stderr, "workprec: reference bdf at rtol %g (checked against rtol %g)%s\n", rtol_ref, rtol_ref / 10,
            o->ref_rtol > 0 ? "" : "; --ref-rtol sets it");
    if (est.probed)
      fprintf(stderr,
              "workprec: the explicit rows will take about %.3g s: heun %.0f steps over its rows, erk at least %.0f "
              "steps a row (the stability limit), %.3g s per RHS evaluation, %d repeats\n",
              est.seconds, est.heun_steps, est.erk_steps, est.rhs_seconds, o->repeats);
  }
  {
    snprintf(a, sizeof a, "solver.rtol=%.17g", rtol_ref);
    snprintf(b, sizeof b, "solver.atol=%.17g", rtol_ref * 1e-3);
    const char *sets[] = {"solver.method=bdf", a, b};
    st = run_setting(scene, sets, 3, 1, &ref, &rep, &wall, err, errlen);
    if (st) goto done;
    snprintf(a, sizeof a, "solver.rtol=%.17g", rtol_ref / 10);
    snprintf(b, sizeof b, "solver.atol=%.17g", rtol_ref * 1e-4);
    st = run_setting(scene, sets, 3, 1, &ref2, &rep, &wall, err, errlen);
    if (st) goto done;
  }
  double ref_max, ref_rms;
  errors(&ref2, &ref, &ref_max, &ref_rms);

  row rows[256];
  int nrows = 0;
  for (int m = 0; m < 4; m++) {
    if (!(o->methods & (1u << m)) || (m == 0 && heun_skip)) continue;
    const int nset = m == 0 ? o->heun_dts : o->ntols;
    for (int k = 0; k < nset && nrows < 256; k++) {
      row *r = &rows[nrows++];
      memset(r, 0, sizeof *r);
      r->method = m;
      char sm[48], s1[64], s2[64];
      snprintf(sm, sizeof sm, "solver.method=%s", method_names[m]);
      if (m == 0) {
        const double dt = heun_dt0 / pow(2, k);
        snprintf(s1, sizeof s1, "solver.dt=%.17g", dt);
        snprintf(s2, sizeof s2, "solver.rtol=1e-6");
        snprintf(r->setting, sizeof r->setting, "dt=%.6g", dt);
      } else {
        snprintf(s1, sizeof s1, "solver.rtol=%.17g", o->tols[k]);
        snprintf(s2, sizeof s2, "solver.atol=%.17g", o->tols[k] * 1e-3);
        snprintf(r->setting, sizeof r->setting, "rtol=%.3g", o->tols[k]);
      }
      const char *sets[] = {sm, s1, s2};
      if (!o->quiet) fprintf(stderr, "workprec: %s %s\n", method_names[m], r->setting);
      char rerr[1024];
      const sc_status rs = run_setting(scene, sets, 3, o->repeats, &h, &rep, &r->wall, rerr, sizeof rerr);
      r->ok = rs == SC_OK;
      r->rhs = rep.rhs_evals;
      r->steps = rep.steps;
      r->newton = rep.newton_iters;
      if (r->ok) {
        errors(&h, &ref, &r->err_max, &r->err_rms);
        r->near_reference = r->err_max <= near_reference_factor * ref_max;
      } else {
        r->err_max = r->err_rms = INFINITY;
        if (!o->quiet) fprintf(stderr, "workprec: %s %s failed: %s\n", method_names[m], r->setting, rerr);
      }
    }
  }

  /* workprec.csv */
  if (sc_path_join(path, sizeof path, o->out_dir, "workprec.csv")) {
    snprintf(err, errlen, "%s: path too long", o->out_dir);
    st = SC_ERR_IO;
    goto done;
  }
  FILE *f = fopen(path, "w");
  if (!f) {
    snprintf(err, errlen, "%s: cannot write", path);
    st = SC_ERR_IO;
    goto done;
  }
  fprintf(f, "method,setting,err_max,err_rms,wall_s,rhs_evals,steps,newton_iters,near_reference\n");
  for (int k = 0; k < nrows; k++) {
    char e1[SC_SHORTEST_MAX], e2[SC_SHORTEST_MAX], w[SC_SHORTEST_MAX];
    sc_format_shortest(rows[k].err_max, e1);
    sc_format_shortest(rows[k].err_rms, e2);
    sc_format_shortest(rows[k].wall, w);
    fprintf(f, "%s,%s,%s,%s,%s,%ld,%ld,%ld,%d\n", method_names[rows[k].method], rows[k].setting, e1, e2, w,
            rows[k].rhs, rows[k].steps, rows[k].newton, rows[k].near_reference);
  }
  if (fclose(f) != 0) {
    snprintf(err, errlen, "%s: write failed", path);
    st = SC_ERR_IO;
    goto done;
  }
  /* workprec.json: the reference and how good it is */
  sc_path_join(path, sizeof path, o->out_dir, "workprec.json");
  {
    json_t *notes = json_object();
    json_t *root = json_pack("{s:s, s:{s:s, s:f, s:f}, s:{s:f, s:o, s:o}, s:i, s:f}", "scene", c->name, "reference",
                             "method", "bdf", "rtol", rtol_ref, "atol", rtol_ref * 1e-3, "reference_check", "rtol",
                             rtol_ref / 10, "max_difference", sc_json_real(ref_max, "reference_check.max_difference", notes),
                             "rms_difference", sc_json_real(ref_rms, "reference_check.rms_difference", notes), "repeats",
                             o->repeats, "atol_over_rtol", 1e-3);
    json_object_set_new(root, "near_reference_factor", json_real(near_reference_factor));
    json_t *list = json_array();
    for (int k = 0; k < nrows; k++)
      if (rows[k].near_reference)
        json_array_append_new(list, json_pack("{s:s, s:s}", "method", method_names[rows[k].method], "setting",
                                              rows[k].setting));
    json_object_set_new(root, "near_reference", list);
    if (est.probed)
      json_object_set_new(root, "explicit_estimate",
                          json_pack("{s:f, s:f, s:f, s:f}", "heun_steps", est.heun_steps, "erk_min_steps_per_row",
                                    est.erk_steps, "rhs_seconds", est.rhs_seconds, "seconds", est.seconds));
    if (json_object_size(notes)) json_object_set_new(root, "notes", notes);
    else json_decref(notes);
    char jerr[512];
    if (sc_json_write_file(path, root, jerr, sizeof jerr) && !o->quiet) fprintf(stderr, "workprec: %s\n", jerr);
  }
  /* workprec.png: drawn from workprec.csv, as `segcrush plot DIR` draws it */
  {
    char perr[512];
    if (sc_plot_workprec(o->out_dir, o->out_dir, perr, sizeof perr) && !o->quiet)
      fprintf(stderr, "workprec: no picture: %s\n", perr);
  }
  if (!o->quiet) {
    fprintf(stderr, "workprec: reference bdf rtol %g; against rtol %g: max difference %.3g\n", rtol_ref, rtol_ref / 10,
            ref_max);
    fprintf(stderr, "%-5s %-14s %11s %11s %9s %9s %8s %8s\n", "method", "setting", "err_max", "err_rms", "wall_s",
            "rhs", "steps", "newton");
    int near = 0;
    for (int k = 0; k < nrows; k++) {
      fprintf(stderr, "%-5s %-14s %11.3e %11.3e %9.4f %9ld %8ld %8ld%s\n", method_names[rows[k].method],
              rows[k].setting, rows[k].err_max, rows[k].err_rms, rows[k].wall, rows[k].rhs, rows[k].steps,
              rows[k].newton, rows[k].near_reference ? " *" : "");
      near += rows[k].near_reference;
    }
    if (near)
      fprintf(stderr, "workprec: * within %gx of the reference's own error (%.3g): tighten --ref-rtol to measure them\n",
              near_reference_factor, ref_max);
    fprintf(stderr, "workprec: wrote %s/workprec.csv, workprec.png, workprec.json\n", o->out_dir);
  }
done:
  free(ref.data);
  free(ref2.data);
  free(h.data);
  return st;
}
