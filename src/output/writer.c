#include "writer.h"

#include <errno.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

int sc_path_join(char *buf, size_t len, const char *dir, const char *name) {
  const int k = snprintf(buf, len, "%s/%s", dir, name);
  return (k < 0 || (size_t)k >= len) ? -1 : 0;
}

int sc_mkdir_p(const char *path, char *err, size_t errlen) {
  char buf[4096];
  const size_t len = strlen(path);
  if (len == 0 || len >= sizeof buf) {
    snprintf(err, errlen, "%s: output directory name empty or too long", path);
    return -1;
  }
  memcpy(buf, path, len + 1);
  for (size_t i = 1; i <= len; i++) {
    if (buf[i] != '/' && buf[i] != 0) continue;
    const char c = buf[i];
    buf[i] = 0;
    if (mkdir(buf, 0777) != 0 && errno != EEXIST) {
      snprintf(err, errlen, "%s: cannot create the output directory: %s", buf, strerror(errno));
      return -1;
    }
    buf[i] = c;
  }
  struct stat st;
  if (stat(path, &st) != 0 || !S_ISDIR(st.st_mode)) {
    snprintf(err, errlen, "%s: exists and is not a directory", path);
    return -1;
  }
  return 0;
}

int sc_column_open(sc_column_writer *w, const char *dir, const sc_config *cfg, char *err, size_t errlen) {
  w->n = cfg->n;
  w->nz = cfg->nz;
  w->t_scale = cfg->time_scale;
  w->z_scale = cfg->length_scale;
  if (sc_path_join(w->path, sizeof w->path, dir, "column.csv")) {
    snprintf(err, errlen, "%s: path too long", dir);
    return -1;
  }
  w->f = fopen(w->path, "w");
  if (!w->f) {
    snprintf(err, errlen, "%s: cannot write: %s", w->path, strerror(errno));
    return -1;
  }
  fputs("t,z", w->f);
  for (int k = 0; k < cfg->n; k++) fprintf(w->f, ",%s", cfg->names[k]);
  if (w->t_scale > 0) fputs(",t_s,z_m", w->f); /* seconds and metres (physical.T, physical.s) */
  fputc('\n', w->f);
  return 0;
}

FILE *sc_table_reopen(const char *path, long bytes, char *err, size_t errlen) {
  FILE *f = fopen(path, "r+");
  if (!f || ftruncate(fileno(f), (off_t)bytes) != 0 || fseek(f, 0, SEEK_END) != 0) {
    snprintf(err, errlen, "%s: cannot cut back to %ld bytes for the resumed run: %s", path, bytes, strerror(errno));
    if (f) fclose(f);
    return NULL;
  }
  return f;
}

int sc_column_reopen(sc_column_writer *w, const char *dir, const sc_config *cfg, long bytes, char *err, size_t errlen) {
  w->n = cfg->n;
  w->nz = cfg->nz;
  w->t_scale = cfg->time_scale;
  w->z_scale = cfg->length_scale;
  if (sc_path_join(w->path, sizeof w->path, dir, "column.csv")) {
    snprintf(err, errlen, "%s: path too long", dir);
    return -1;
  }
  w->f = sc_table_reopen(w->path, bytes, err, errlen);
  return w->f ? 0 : -1;
}

int sc_column_write(sc_column_writer *w, double t, const double *phi, char *err, size_t errlen) {
  const double dz = 1.0 / w->nz;
  for (int i = 0; i < w->nz; i++) {
    fprintf(w->f, "%.17g,%.17g", t, (i + 0.5) * dz);
    for (int k = 0; k < w->n; k++) fprintf(w->f, ",%.17g", phi[(size_t)i * w->n + k]);
    if (w->t_scale > 0) fprintf(w->f, ",%.17g,%.17g", t * w->t_scale, (i + 0.5) * dz * w->z_scale);
    fputc('\n', w->f);
  }
  if (fflush(w->f) != 0 || ferror(w->f)) {
    snprintf(err, errlen, "%s: write failed: %s", w->path, strerror(errno));
    return -1;
  }
  return 0;
}

int sc_column_close(sc_column_writer *w, char *err, size_t errlen) {
  if (!w->f) return 0;
  const int bad = fclose(w->f) != 0;
  w->f = NULL;
  if (bad) snprintf(err, errlen, "%s: write failed", w->path);
  return bad ? -1 : 0;
}

static void json_string(FILE *f, const char *s) {
  fputc('"', f);
  for (; *s; s++) {
    const unsigned char c = (unsigned char)*s;
    if (c == '"' || c == '\\') fprintf(f, "\\%c", c);
    else if (c < 0x20) fprintf(f, "\\u%04x", c);
    else fputc(c, f);
  }
  fputc('"', f);
}

static const char *method_name(sc_method m) {
  static const char *const names[] = {"heun", "erk", "imex", "bdf"};
  return names[m];
}

int sc_summary_write(const char *dir, const sc_summary *s, char *err, size_t errlen) {
  char path[4096], tmp[4100];
  if (sc_path_join(path, sizeof path, dir, "summary.json")) {
    snprintf(err, errlen, "%s: path too long", dir);
    return -1;
  }
  snprintf(tmp, sizeof tmp, "%s.tmp", path);
  FILE *f = fopen(tmp, "w");
  if (!f) {
    snprintf(err, errlen, "%s: cannot write: %s", tmp, strerror(errno));
    return -1;
  }
  const sc_config *c = s->cfg;
  const sc_run_report *r = s->report;
  fprintf(f, "{\n  \"scene\": ");
  json_string(f, c->name);
  fprintf(f, ",\n  \"segcrush_version\": \"%s\",\n  \"method\": \"%s\",\n", SC_VERSION, method_name(c->method));
  fprintf(f, "  \"species\": [");
  for (int k = 0; k < c->n; k++) {
    fprintf(f, "%s{\"name\": ", k ? ", " : "");
    json_string(f, c->names[k]);
    fprintf(f, ", \"size\": %.17g}", c->sizes[k]);
  }
  fprintf(f, "],\n  \"params\": {\"C\": %.17g, \"D\": %.17g, \"P0\": %.17g, \"from\": \"%s\"},\n", c->C, c->D, c->P0,
          c->physical ? "physical" : "params");
  fprintf(f, "  \"grid\": {\"nz\": %d, \"nx\": %d, \"lx\": %.17g},\n", c->nz, c->nx, c->lx);
  fprintf(f, "  \"nz\": %d,\n  \"t_end\": %.17g,\n  \"final_time\": %.17g,\n", c->nz, c->t_end, r->t_final);
  fprintf(f, "  \"steps\": %ld,\n  \"failed_steps\": %ld,\n  \"rhs_evals\": %ld,\n", r->steps, r->failed_steps,
          r->rhs_evals);
  fprintf(f,
          "  \"integrator\": {\"error_test_fails\": %ld, \"convergence_fails\": %ld, \"rhs_explicit\": %ld, "
          "\"rhs_implicit\": %ld, \"newton_iters\": %ld, \"linear_solver_setups\": %ld, \"jacobian_evals\": %ld, "
          "\"klu_factorizations\": %ld, \"last_step\": %.17g",
          r->error_test_fails, r->conv_fails, r->rhs_explicit, r->rhs_implicit, r->newton_iters, r->lin_setups,
          r->jac_evals, r->klu_factorizations, r->last_step);
  if (c->method == SC_METHOD_HEUN) fprintf(f, ", \"heun_dt_limit_estimate\": %.17g", r->heun_dt_limit);
  fprintf(f, "},\n");
  fprintf(f, "  \"wall_seconds\": %.6g,\n  \"max_abs_sum_phi_minus_1\": %.17g,\n", r->wall_seconds,
          r->max_sum_error);
  if (c->nevents || c->ntriggers || c->has_rates) fprintf(f, "  \"breakage\": {\"events\": %ld, \"volume_moved\": %.17g},\n", r->events, r->volume_moved);
  fprintf(f, "  \"mass_drift_relative\": {");
  for (int k = 0; k < c->n; k++) {
    fprintf(f, "%s", k ? ", " : "");
    json_string(f, c->names[k]);
    fprintf(f, ": %.17g", s->mass_drift[k]);
  }
  fprintf(f, "},\n  \"active_terms\": [");
  const char *p = s->terms;
  int first = 1;
  while (*p) {
    const char *comma = strchr(p, ',');
    const size_t len = comma ? (size_t)(comma - p) : strlen(p);
    fprintf(f, "%s\"%.*s\"", first ? "" : ", ", (int)len, p);
    first = 0;
    p += len + (comma ? 1 : 0);
  }
  /* per-term shares of the RHS wall time, sampled on one evaluation in 8 */
  fprintf(f, "],\n  \"rhs_time\": {\"seconds_per_sampled_eval\": %.6g, \"share\": {", r->rhs_seconds_per_eval);
  for (int k = 0; k < r->nterms; k++) fprintf(f, "%s\"%s\": %.4f", k ? ", " : "", r->term_names[k], r->term_share[k]);
  const char *status = r->status == SC_OK ? "completed" : r->status == SC_INTERRUPTED ? "interrupted" : "failed";
  fprintf(f, "}},\n  \"checkpoints\": %ld,\n  \"last_checkpoint_time\": ", r->checkpoints);
  if (r->t_checkpoint >= 0) fprintf(f, "%.17g", r->t_checkpoint);
  else fprintf(f, "null");
  fprintf(f, ",\n  \"status\": \"%s\",\n", status);
  if (r->status == SC_INTERRUPTED) {
    fprintf(f, "  \"signal\": %d,\n  \"resume\": ", r->signal);
    char how[4200];
    snprintf(how, sizeof how, "segcrush resume %s", dir);
    json_string(f, how);
    fprintf(f, ",\n");
  }
  fprintf(f, "  \"exit_status\": %d,\n  \"reason\": ", r->status == SC_INTERRUPTED ? 128 + r->signal : (int)r->status);
  json_string(f, r->reason);
  fprintf(f, "\n}\n");
  const int bad = ferror(f) | (fclose(f) != 0);
  if (bad || rename(tmp, path) != 0) {
    remove(tmp);
    snprintf(err, errlen, "%s: cannot write", path);
    return -1;
  }
  return 0;
}
