/* segcrush workprec: error against wall time for each method.
 *
 * The reference is a bdf run at rtol_ref = min(tols) / 1000 (atol 1e-3 of
 * it), checked against a second at rtol_ref / 10; their difference is
 * reported. Each method and setting (a tolerance for erk, imex and bdf; for
 * heun its stable step halved heun_dts times) is run `repeats` times; the
 * errors are the max and RMS over all output times, cells and species. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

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
  int ok;
} row;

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

sc_status sc_workprec(const sc_scene *scene, const sc_workprec_options *o, char *err, size_t errlen) {
  const sc_config *c = sc_scene_config(scene);
  if (o->ntols < 1) {
    snprintf(err, errlen, "workprec needs at least one tolerance");
    return SC_ERR_SCENE;
  }
  double tmin = o->tols[0];
  for (int k = 1; k < o->ntols; k++) tmin = fmin(tmin, o->tols[k]);
  const double rtol_ref = fmax(tmin / 1000, 1e-12);
  if (sc_mkdir_p(o->out_dir, err, errlen)) return SC_ERR_IO;
  char path[4096];
  if (sc_path_join(path, sizeof path, o->out_dir, "scene.resolved.yaml") ||
      sc_ynode_emit(scene->tree, path, err, errlen))
    return SC_ERR_IO;

  sc_history ref = {.frame = (size_t)c->nz * c->n}, ref2 = ref, h = ref;
  sc_run_report rep;
  double wall;
  char a[64], b[64];
  sc_status st;
  {
    snprintf(a, sizeof a, "solver.rtol=%.17g", rtol_ref);
    snprintf(b, sizeof b, "solver.atol=%.17g", rtol_ref * 1e-3);
    const char *sets[] = {"solver.method=bdf", a, b};
    if (!o->quiet) fprintf(stderr, "workprec: reference bdf at rtol %g\n", rtol_ref);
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
    if (!(o->methods & (1u << m))) continue;
    const int nset = m == 0 ? o->heun_dts : o->ntols;
    double heun_dt0 = 0;
    if (m == 0) {
      /* the largest stable step that divides output_dt */
      double ld, lc;
      const double limit = sc_scene_heun_limit(c, &ld, &lc);
      if (limit < 0) {
        snprintf(err, errlen, "out of memory");
        st = SC_ERR_RUN;
        goto done;
      }
      const double k0 = ceil(c->output_dt / limit * (1 - 1e-12));
      heun_dt0 = c->output_dt / k0;
      const double steps = c->t_end / heun_dt0;
      if (fabs(c->t_end / c->output_dt - nearbyint(c->t_end / c->output_dt)) > 1e-9 || steps > 2e6) {
        if (!o->quiet)
          fprintf(stderr, "workprec: heun skipped (%s; %.3g steps at its stable dt %.3g)\n",
                  steps > 2e6 ? "too many steps" : "t_end is not a multiple of output_dt", steps, heun_dt0);
        continue;
      }
    }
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
  fprintf(f, "method,setting,err_max,err_rms,wall_s,rhs_evals,steps,newton_iters\n");
  for (int k = 0; k < nrows; k++) {
    char e1[SC_SHORTEST_MAX], e2[SC_SHORTEST_MAX], w[SC_SHORTEST_MAX];
    sc_format_shortest(rows[k].err_max, e1);
    sc_format_shortest(rows[k].err_rms, e2);
    sc_format_shortest(rows[k].wall, w);
    fprintf(f, "%s,%s,%s,%s,%s,%ld,%ld,%ld\n", method_names[rows[k].method], rows[k].setting, e1, e2, w, rows[k].rhs,
            rows[k].steps, rows[k].newton);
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
    if (json_object_size(notes)) json_object_set_new(root, "notes", notes);
    else json_decref(notes);
    char jerr[512];
    if (sc_json_write_file(path, root, jerr, sizeof jerr) && !o->quiet) fprintf(stderr, "workprec: %s\n", jerr);
  }
  /* workprec.png: error against wall time, a line per method */
  {
    double xs[4][64], ys[4][64];
    char texts[4][64][24];
    const char *point_labels[4][64];
    sc_plot_series series[4];
    static const char *const legend[4] = {"heun (labels: dt)", "erk (labels: rtol)", "imex (labels: rtol)",
                                          "bdf (labels: rtol)"};
    int ns = 0;
    for (int m = 0; m < 4; m++) {
      int n = 0;
      for (int k = 0; k < nrows && n < 64; k++)
        if (rows[k].method == m && rows[k].ok) {
          xs[ns][n] = rows[k].wall;
          /* the text beside the point: the tolerance, or heun's step */
          const char *eq = strchr(rows[k].setting, '=');
          snprintf(texts[ns][n], sizeof texts[ns][n], "%.3g", eq ? atof(eq + 1) : 0.0);
          point_labels[ns][n] = texts[ns][n];
          ys[ns][n++] = rows[k].err_max;
        }
      if (n) {
        series[ns] = (sc_plot_series){legend[m], n, xs[ns], ys[ns], point_labels[ns]};
        ns++;
      }
    }
    sc_path_join(path, sizeof path, o->out_dir, "workprec.png");
    char title[160], perr[512];
    snprintf(title, sizeof title, "%s: max error against wall time", c->name);
    if (ns && sc_plot_loglog(path, title, "wall time [s]", "max error over t, z, species", series, ns, perr,
                             sizeof perr) &&
        !o->quiet)
      fprintf(stderr, "workprec: no picture: %s\n", perr);
  }
  if (!o->quiet) {
    fprintf(stderr, "workprec: reference bdf rtol %g; against rtol %g: max difference %.3g\n", rtol_ref, rtol_ref / 10,
            ref_max);
    fprintf(stderr, "%-5s %-14s %11s %11s %9s %9s %8s %8s\n", "method", "setting", "err_max", "err_rms", "wall_s",
            "rhs", "steps", "newton");
    for (int k = 0; k < nrows; k++)
      fprintf(stderr, "%-5s %-14s %11.3e %11.3e %9.4f %9ld %8ld %8ld\n", method_names[rows[k].method],
              rows[k].setting, rows[k].err_max, rows[k].err_rms, rows[k].wall, rows[k].rhs, rows[k].steps,
              rows[k].newton);
    fprintf(stderr, "workprec: wrote %s/workprec.csv, workprec.png, workprec.json\n", o->out_dir);
  }
done:
  free(ref.data);
  free(ref2.data);
  free(h.data);
  return st;
}
