#include "writer.h"

#include "json.h"

#include <errno.h>
#include <stdio_ext.h> /* __fpending */
#include <stdlib.h>
#include <string.h>
#include <fcntl.h>
#include <math.h>
#include <sys/statvfs.h>
#include <sys/stat.h>
#include <unistd.h>

char *sc_put_number(char *p, char sep, double x) {
  if (sep) *p++ = sep;
  return p + sc_format_shortest(x, p);
}

char *sc_put_integer(char *p, char sep, long v) {
  if (sep) *p++ = sep;
  char digits[24];
  int n = 0;
  unsigned long u = v < 0 ? 0ul - (unsigned long)v : (unsigned long)v;
  do digits[n++] = (char)('0' + u % 10); while (u /= 10);
  if (v < 0) *p++ = '-';
  while (n) *p++ = digits[--n];
  return p;
}

int sc_fput_number(FILE *f, double x) {
  char text[SC_SHORTEST_MAX];
  sc_format_shortest(x, text);
  return fputs(text, f);
}

char *sc_table_buffer(FILE *f) {
  char *buf = malloc(SC_TABLE_BUFFER);
  if (buf && setvbuf(f, buf, _IOFBF, SC_TABLE_BUFFER) != 0) {
    free(buf);
    return NULL;
  }
  return buf;
}

size_t sc_table_pending(FILE *f) { return __fpending(f); }

/* ",z" (metres 0) or ",z_m" (metres 1) of cell i, as column_init wrote it */
static char *column_z(const sc_column_writer *w, int i, int metres) {
  return w->ztext + ((size_t)(w->t_scale > 0 ? 2 : 1) * i + metres) * (SC_NUMBER_ROOM + 1);
}

/* The writer's settings, path, row and the text of each cell's heights;
 * 0, or -1 with err set. */
static int column_init(sc_column_writer *w, const char *dir, const sc_config *cfg, char *err, size_t errlen) {
  w->n = cfg->n;
  w->nz = cfg->nz;
  w->t_scale = cfg->time_scale;
  w->z_scale = cfg->length_scale;
  if (sc_path_join(w->path, sizeof w->path, dir, "column.csv")) {
    snprintf(err, errlen, "%s: path too long", dir);
    return -1;
  }
  const int units = w->t_scale > 0; /* z_m too */
  w->row = malloc((size_t)(cfg->n + 4) * SC_NUMBER_ROOM + 2);
  w->ztext = malloc((size_t)cfg->nz * (1 + units) * (SC_NUMBER_ROOM + 1));
  if (!w->row || !w->ztext) {
    snprintf(err, errlen, "out of memory for %s", w->path);
    return -1;
  }
  const double dz = 1.0 / w->nz;
  for (int i = 0; i < w->nz; i++) {
    *sc_put_number(column_z(w, i, 0), ',', (i + 0.5) * dz) = 0;
    if (units) *sc_put_number(column_z(w, i, 1), ',', (i + 0.5) * dz * w->z_scale) = 0;
  }
  return 0;
}

int sc_column_open(sc_column_writer *w, const char *dir, const sc_config *cfg, char *err, size_t errlen) {
  if (column_init(w, dir, cfg, err, errlen)) return -1;
  w->f = fopen(w->path, "w");
  if (!w->f) {
    snprintf(err, errlen, "%s: cannot write: %s", w->path, strerror(errno));
    return -1;
  }
  w->buffer = sc_table_buffer(w->f);
  w->length = fprintf(w->f, "t,z");
  for (int k = 0; k < cfg->n; k++) w->length += fprintf(w->f, ",%s", cfg->names[k]);
  if (w->t_scale > 0) w->length += fprintf(w->f, ",t_s,z_m"); /* seconds and metres (physical.T, physical.s) */
  w->length += fprintf(w->f, "\n");
  return 0;
}

FILE *sc_table_reopen(const char *path, long bytes, char *err, size_t errlen) {
  FILE *f = sc_fopen_regular(path, "r+", 0, "table", err, errlen);
  if (!f) return NULL;
  if (ftruncate(fileno(f), (off_t)bytes) != 0 || fseek(f, 0, SEEK_END) != 0) {
    snprintf(err, errlen, "%s: cannot cut back to %ld bytes for the resumed run: %s", path, bytes, strerror(errno));
    if (f) fclose(f);
    return NULL;
  }
  return f;
}

int sc_column_reopen(sc_column_writer *w, const char *dir, const sc_config *cfg, long bytes, char *err, size_t errlen) {
  if (column_init(w, dir, cfg, err, errlen)) return -1;
  w->f = sc_table_reopen(w->path, bytes, err, errlen);
  if (w->f) w->buffer = sc_table_buffer(w->f);
  w->length = bytes;
  return w->f ? 0 : -1;
}

int sc_column_write(sc_column_writer *w, double t, const double *phi, char *err, size_t errlen) {
  /* t (and t_s) are the same in every row, z (and z_m) in every output: written once */
  char tt[SC_NUMBER_ROOM], ts[SC_NUMBER_ROOM];
  const size_t ttlen = (size_t)(sc_put_number(tt, 0, t) - tt);
  const size_t tslen = w->t_scale > 0 ? (size_t)(sc_put_number(ts, ',', t * w->t_scale) - ts) : 0;
  for (int i = 0; i < w->nz; i++) {
    char *p = w->row;
    memcpy(p, tt, ttlen);
    p = stpcpy(p + ttlen, column_z(w, i, 0));
    for (int k = 0; k < w->n; k++) p = sc_put_number(p, ',', phi[(size_t)i * w->n + k]);
    if (tslen) {
      memcpy(p, ts, tslen);
      p = stpcpy(p + tslen, column_z(w, i, 1));
    }
    *p++ = '\n';
    fwrite(w->row, 1, (size_t)(p - w->row), w->f);
    w->length += p - w->row;
  }
  if (ferror(w->f)) {
    snprintf(err, errlen, "%s: write failed: %s%s", w->path, strerror(errno),
             errno == ENOSPC ? " (the disk is full; every output is cut back to its last complete output time)" : "");
    return -1;
  }
  return 0;
}

int sc_column_close(sc_column_writer *w, char *err, size_t errlen) {
  const int bad = w->f && fclose(w->f) != 0;
  w->f = NULL;
  free(w->buffer);
  free(w->row);
  free(w->ztext);
  w->buffer = w->row = w->ztext = NULL;
  if (bad) snprintf(err, errlen, "%s: write failed", w->path);
  return bad ? -1 : 0;
}

static const char *method_name(sc_method m) {
  static const char *const names[] = {"heun", "erk", "imex", "bdf"};
  return names[m];
}

double sc_output_bytes(const sc_config *c) {
  const double nout = floor(c->t_end / c->output_dt * (1 + 1e-12)) + 2, n = c->n, nz = c->nz;
  const double cells = (double)c->ncells, units = c->time_scale > 0 ? 2 : 0, num = 25;
  double b = nout * 50; /* segregation.csv */
  if (c->write_csv) b += nout * nz * (2 + n + units) * num;
  if (c->write_netcdf) b += nout * 8 * (1 + nz * n + (c->velocity.kind != SC_VEL_NONE ? nz : 0) + (c->nx > 1 ? cells * n : 0));
  if (c->write_field) b += nout * cells * (5 + n + units) * num;
  if (c->nevents || c->ntriggers || c->has_rates) b += nout * n * 5 * num;
  return b;
}

double sc_free_bytes(const char *dir) {
  char path[4096];
  snprintf(path, sizeof path, "%s", dir);
  struct statvfs fs;
  for (;;) { /* the directory, or the nearest existing one above it */
    if (statvfs(path, &fs) == 0) return (double)fs.f_bavail * (double)fs.f_frsize;
    char *slash = strrchr(path, '/');
    if (!slash) return statvfs(".", &fs) == 0 ? (double)fs.f_bavail * (double)fs.f_frsize : -1;
    if (slash == path) return statvfs("/", &fs) == 0 ? (double)fs.f_bavail * (double)fs.f_frsize : -1;
    *slash = 0;
  }
}

int sc_summary_reserve(const char *dir, char *err, size_t errlen) {
  char path[4096];
  if (sc_path_join(path, sizeof path, dir, "summary.json.tmp")) {
    snprintf(err, errlen, "%s: path too long", dir);
    return -1;
  }
  const int fd = open(path, O_WRONLY | O_CREAT | O_TRUNC, 0666);
  const int rc = fd < 0 ? errno : posix_fallocate(fd, 0, 16384);
  if (fd >= 0) close(fd);
  if (rc && rc != EOPNOTSUPP && rc != EINVAL) { /* a file system without fallocate reserves nothing, and that is all */
    snprintf(err, errlen, "%s: cannot reserve room for the summary: %s%s", path, strerror(rc),
             rc == ENOSPC ? " (the disk is full)" : "");
    return -1;
  }
  return 0;
}

json_t *sc_summary_json(const char *dir, const sc_summary *s) {
  const sc_config *c = s->cfg;
  const sc_run_report *r = s->report;
  json_t *root = json_object(), *notes = json_object();
  json_object_set_new(root, "scene", json_string(c->name));
  json_object_set_new(root, "segcrush_version", json_string(SC_VERSION));
  json_object_set_new(root, "method", json_string(method_name(c->method)));
  json_t *species = json_array();
  for (int k = 0; k < c->n; k++)
    json_array_append_new(species, json_pack("{s:s, s:o}", "name", c->names[k], "size",
                                             sc_json_real(c->sizes[k], "species.size", notes)));
  json_object_set_new(root, "species", species);
  /* a law for D is its text: the number D is then 0, which no run used */
  json_object_set_new(root, "params",
                      json_pack("{s:o, s:o, s:o, s:s}", "C", sc_json_real(c->C, "params.C", notes), "D",
                                c->D_text ? json_string(c->D_text) : sc_json_real(c->D, "params.D", notes), "P0",
                                sc_json_real(c->P0, "params.P0", notes), "from", c->physical ? "physical" : "params"));
  json_object_set_new(root, "grid", json_pack("{s:i, s:i, s:o}", "nz", c->nz, "nx", c->nx, "lx", json_real(c->lx)));
  json_object_set_new(root, "nz", json_integer(c->nz));
  json_object_set_new(root, "t_end", json_real(c->t_end));
  json_object_set_new(root, "final_time", sc_json_real(r->t_final, "final_time", notes));
  json_object_set_new(root, "steps", json_integer(r->steps));
  json_object_set_new(root, "failed_steps", json_integer(r->failed_steps));
  json_object_set_new(root, "rhs_evals", json_integer(r->rhs_evals));
  json_t *integ = json_pack("{s:I, s:I, s:I, s:I, s:I, s:I, s:I, s:I, s:o}", "error_test_fails",
                            (json_int_t)r->error_test_fails, "convergence_fails", (json_int_t)r->conv_fails,
                            "rhs_explicit", (json_int_t)r->rhs_explicit, "rhs_implicit", (json_int_t)r->rhs_implicit,
                            "newton_iters", (json_int_t)r->newton_iters, "linear_solver_setups",
                            (json_int_t)r->lin_setups, "jacobian_evals", (json_int_t)r->jac_evals,
                            "klu_factorizations", (json_int_t)r->klu_factorizations, "last_step",
                            sc_json_real(r->last_step, "integrator.last_step", notes));
  if (c->method == SC_METHOD_HEUN)
    json_object_set_new(integ, "heun_dt_limit_estimate",
                        sc_json_real(r->heun_dt_limit, "integrator.heun_dt_limit_estimate", notes));
  json_object_set_new(root, "integrator", integ);
  json_object_set_new(root, "wall_seconds", json_real(r->wall_seconds));
  json_object_set_new(root, "max_abs_sum_phi_minus_1", sc_json_real(r->max_sum_error, "max_abs_sum_phi_minus_1", notes));
  if (c->nevents || c->ntriggers || c->has_rates)
    json_object_set_new(root, "breakage", json_pack("{s:I, s:o}", "events", (json_int_t)r->events, "volume_moved",
                                                    sc_json_real(r->volume_moved, "breakage.volume_moved", notes)));
  json_t *drift = json_object();
  for (int k = 0; k < c->n; k++)
    json_object_set_new(drift, c->names[k], sc_json_real(s->mass_drift[k], "mass_drift_relative", notes));
  json_object_set_new(root, "mass_drift_relative", drift);
  if (c->nobservables && s->observables) {
    /* each observable's series reduced (observe: order; a non-finite value is null with a note) */
    json_t *obs = json_object();
    for (int k = 0; k < c->nobservables; k++) {
      const sc_observable_reduction *o = &s->observables[k];
      json_object_set_new(obs, c->observables[k].name,
                          json_pack("{s:o, s:o, s:o, s:o, s:o, s:o}", "final", sc_json_real(o->final, "observables", notes),
                                    "min", sc_json_real(o->min, "observables", notes), "max",
                                    sc_json_real(o->max, "observables", notes), "t_min", sc_json_real(o->t_min, "observables", notes),
                                    "t_max", sc_json_real(o->t_max, "observables", notes), "t90",
                                    sc_json_real(o->t90, "observables", notes)));
    }
    json_object_set_new(root, "observables", obs);
  }
  json_t *terms = json_array();
  for (const char *p = s->terms; *p;) {
    const char *comma = strchr(p, ',');
    const size_t len = comma ? (size_t)(comma - p) : strlen(p);
    json_array_append_new(terms, json_stringn(p, len));
    p += len + (comma ? 1 : 0);
  }
  json_object_set_new(root, "active_terms", terms);
  /* per-term shares of the RHS wall time, sampled on one evaluation in 8 */
  json_t *share = json_object();
  for (int k = 0; k < r->nterms; k++) json_object_set_new(share, r->term_names[k], json_real(r->term_share[k]));
  json_object_set_new(root, "rhs_time", json_pack("{s:o, s:o}", "seconds_per_sampled_eval",
                                                  json_real(r->rhs_seconds_per_eval), "share", share));
  json_object_set_new(root, "checkpoints", json_integer(r->checkpoints));
  json_object_set_new(root, "last_checkpoint_time", r->t_checkpoint >= 0 ? json_real(r->t_checkpoint) : json_null());
  const char *status = r->status == SC_OK ? "completed" : r->status == SC_INTERRUPTED ? "interrupted" : "failed";
  json_object_set_new(root, "status", json_string(status));
  if (r->status == SC_INTERRUPTED) {
    char how[4200];
    if (dir) snprintf(how, sizeof how, "segcrush resume %s", dir);
    else snprintf(how, sizeof how, "nothing to resume: the run wrote no checkpoint");
    json_object_set_new(root, "signal", json_integer(r->signal));
    json_object_set_new(root, "resume", json_string(how));
  }
  json_object_set_new(root, "exit_status",
                      json_integer(r->status == SC_INTERRUPTED ? 128 + r->signal : (int)r->status));
  json_object_set_new(root, "reason", json_string(r->reason));
  if (json_object_size(notes)) json_object_set_new(root, "notes", notes);
  else json_decref(notes);
  return root;
}

int sc_summary_write(const char *dir, const sc_summary *s, char *err, size_t errlen) {
  char path[4096];
  if (sc_path_join(path, sizeof path, dir, "summary.json")) {
    snprintf(err, errlen, "%s: path too long", dir);
    return -1;
  }
  return sc_json_write_file(path, sc_summary_json(dir, s), err, errlen);
}
