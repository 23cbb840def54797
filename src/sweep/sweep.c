/* The sweep runner (sweep.h): resume, dealing, the table of results.
 *
 * -j N forks one child per member, N at a time, dealt as children finish:
 * a member is a whole sc_run, with its own SUNDIALS context, operator and
 * files, and nothing shared; PLplot (not thread-safe) is only ever called by
 * the parent after every member is done. A process per member also keeps a
 * member that crashes or runs out of memory from taking the sweep with it.
 * Threads would save the fork (about a millisecond) and nothing else. */
#include "sweep.h"

#include <errno.h>
#include <jansson.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "output/lines.h"
#include "output/manifest.h"
#include "output/plot.h"
#include "output/writer.h"
#include "segcrush/segcrush.h"
#include "sweep/mpi_module.h"

double sc_sweep_now(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

void sc_sweep_progress_show(sc_sweep_progress *p, int final) {
  if (p->quiet) return;
  const double now = sc_sweep_now(), el = now - p->t0;
  /* on a terminal the line is redrawn at every change; into a file (a
   * batch job's log) a line at most every 10 s, and the last one */
  if (!p->tty && !final && now - p->last < 10) return;
  p->last = now;
  const size_t ran = p->done - p->skipped;
  char eta[32] = "-";
  if (ran > 0 && p->done < p->total)
    snprintf(eta, sizeof eta, "%.0f s", el / (double)ran * (double)(p->total - p->done));
  else if (p->done == p->total) snprintf(eta, sizeof eta, "0 s");
  fprintf(stderr, "%ssweep %s: %zu/%zu done, %zu running, %zu failed, %zu skipped; %.1f s elapsed, ETA %s%s",
          p->tty ? "\r" : "", p->name, p->done, p->total, p->running, p->failed, p->skipped, el, eta,
          p->tty && !final ? "   " : "\n");
  fflush(stderr);
}

/* ---- resume ---- */

static int files_equal(const char *a, const char *b) {
  FILE *fa = fopen(a, "rb"), *fb = fopen(b, "rb");
  int eq = fa && fb;
  while (eq) {
    const int ca = fgetc(fa), cb = fgetc(fb);
    if (ca != cb) eq = 0;
    if (ca == EOF) break;
  }
  if (fa) fclose(fa);
  if (fb) fclose(fb);
  return eq;
}

/* What an earlier run of the sweep left for member i, with the scene it has
 * now: MEMBER_DONE (completed), MEMBER_INTERRUPTED (a signal stopped it: it
 * resumes from its checkpoint), or MEMBER_NEW (absent, failed, or another
 * scene: it runs from the start). scene: the member's, or NULL to build it
 * here when there is something to compare it with. */
enum { MEMBER_NEW, MEMBER_DONE, MEMBER_INTERRUPTED };
static int member_state(const sc_sweep *sw, size_t i, const sc_scene *scene) {
  const char *dir = sw->members[i].dir;
  char path[4096], tmp[4096], err[2048];
  if (sc_path_join(path, sizeof path, dir, "summary.json")) return MEMBER_NEW;
  json_error_t je;
  json_t *j = json_load_file(path, 0, &je);
  const char *reason = j ? json_string_value(json_object_get(j, "reason")) : NULL;
  const char *status = j ? json_string_value(json_object_get(j, "status")) : NULL;
  const int state = reason && !strcmp(reason, "completed") && json_integer_value(json_object_get(j, "exit_status")) == 0
                        ? MEMBER_DONE
                    : status && !strcmp(status, "interrupted") ? MEMBER_INTERRUPTED
                                                               : MEMBER_NEW;
  json_decref(j);
  if (state == MEMBER_NEW) return MEMBER_NEW;
  if (sc_path_join(path, sizeof path, dir, "scene.resolved.yaml") ||
      sc_path_join(tmp, sizeof tmp, dir, ".scene.resume-check.yaml"))
    return MEMBER_NEW;
  sc_scene *built = NULL;
  if (!scene && sc_sweep_member_scene(sw, i, &built, err, sizeof err)) return MEMBER_NEW;
  const int same = !sc_ynode_emit((scene ? scene : built)->tree, tmp, err, sizeof err) && files_equal(path, tmp);
  remove(tmp);
  sc_scene_free(&built);
  return same ? state : MEMBER_NEW;
}

int sc_sweep_run_member(const sc_sweep *sw, size_t i, const volatile sig_atomic_t *stop) {
  const sc_sweep_member *m = &sw->members[i];
  sc_run_options opt = {.quiet = 1, .stop = stop};
  sc_run_report rep;
  char err[4096];
  /* the member's scene exists only while it runs */
  sc_scene *scene = NULL;
  sc_status st = sc_sweep_member_scene(sw, i, &scene, err, sizeof err);
  if (!st)
    st = member_state(sw, i, scene) == MEMBER_INTERRUPTED ? sc_resume(m->dir, NULL, 0, &opt, &rep, err, sizeof err)
                                                           : sc_run(scene, &opt, &rep, err, sizeof err);
  sc_scene_free(&scene);
  if (st == SC_INTERRUPTED) return 128 + rep.signal;
  if (st) fprintf(stderr, "segcrush: sweep: member %s: %s\n", m->name, err);
  return (int)st;
}

/* ---- the local dealers ---- */

static void record(sc_sweep_progress *p, int *status, size_t i, int st) {
  status[i] = st;
  p->done++;
  if (st) p->failed++;
  sc_sweep_progress_show(p, 0);
}

static int stopping(const volatile sig_atomic_t *stop) { return stop && *stop; }

static int run_serial(const sc_sweep *sw, const size_t *todo, size_t ntodo, int *status, sc_sweep_progress *p,
                      const volatile sig_atomic_t *stop) {
  for (size_t k = 0; k < ntodo && !stopping(stop); k++) {
    p->running = 1;
    sc_sweep_progress_show(p, 0);
    const int st = sc_sweep_run_member(sw, todo[k], stop);
    p->running = 0;
    record(p, status, todo[k], st);
  }
  return 0;
}

static int run_forked(const sc_sweep *sw, const size_t *todo, size_t ntodo, int jobs, int *status,
                      sc_sweep_progress *p, const volatile sig_atomic_t *stop, char *err, size_t errlen) {
  pid_t *pids = calloc((size_t)jobs, sizeof *pids);
  size_t *which = calloc((size_t)jobs, sizeof *which);
  if (!pids || !which) {
    free(pids);
    free(which);
    snprintf(err, errlen, "out of memory");
    return -1;
  }
  size_t next = 0;
  int rc = 0, forwarded = 0;
  const pid_t manager = getpid();
  while (next < ntodo || p->running) {
    while (!rc && (int)p->running < jobs && next < ntodo && !stopping(stop)) {
      int slot = 0;
      while (pids[slot]) slot++;
      fflush(NULL); /* nothing buffered is written twice */
      const pid_t pid = fork();
      if (pid < 0) {
        snprintf(err, errlen, "fork: %s", strerror(errno));
        rc = -1;
        break;
      }
      if (pid == 0) {
        /* a group of its own: a terminal's Ctrl-C reaches the sweep, which
         * passes it on once (a second signal would stop the member at once) */
        setpgid(0, 0);
        /* a member outlives no manager, not even one killed by SIGKILL: its
         * death sends the member SIGTERM, which stops it at a checkpoint
         * (so the next run of the sweep resumes it) */
        if (prctl(PR_SET_PDEATHSIG, SIGTERM) != 0 || getppid() != manager) _exit(SC_ERR_RUN);
        const int st = sc_sweep_run_member(sw, todo[next], stop);
        fflush(NULL);
        _exit(st);
      }
      pids[slot] = pid;
      which[slot] = todo[next++];
      p->running++;
      sc_sweep_progress_show(p, 0);
    }
    if (!p->running) break;
    int ws;
    if (stopping(stop) && !forwarded) { /* the members finish their step, checkpoint and stop */
      for (int s = 0; s < jobs; s++)
        if (pids[s]) kill(pids[s], (int)*stop);
      forwarded = 1;
    }
    const pid_t pid = waitpid(-1, &ws, 0);
    if (pid < 0) {
      if (errno == EINTR) continue;
      snprintf(err, errlen, "waitpid: %s", strerror(errno));
      rc = -1;
      break;
    }
    for (int s = 0; s < jobs; s++)
      if (pids[s] == pid) {
        pids[s] = 0;
        p->running--;
        /* a member killed by a signal counts as a failed run, and says by which */
        const int st = WIFEXITED(ws) ? WEXITSTATUS(ws) : SC_MEMBER_KILLED + (WIFSIGNALED(ws) ? WTERMSIG(ws) : 0);
        if (!WIFEXITED(ws))
          fprintf(stderr, "segcrush: sweep: member %s: killed by signal %d\n", sw->members[which[s]].name,
                  WIFSIGNALED(ws) ? WTERMSIG(ws) : 0);
        record(p, status, which[s], st);
      }
  }
  free(pids);
  free(which);
  return rc;
}

/* ---- the table ---- */

typedef struct row {
  int exit;
  int have_summary;
  char reason[1024];
  double wall, dist, sum_error, drift;
  long steps, rhs, events;
  json_t *observables; /* summary.json's "observables" (owned), or NULL */
} row;

static void read_row(const sc_sweep_member *m, int exit_status, row *r) {
  memset(r, 0, sizeof *r);
  r->exit = exit_status;
  r->dist = NAN;
  r->sum_error = NAN;
  r->drift = NAN;
  r->wall = NAN;
  const char *dir = m->dir;
  char path[4096];
  json_error_t je;
  json_t *j = sc_path_join(path, sizeof path, dir, "summary.json") ? NULL : json_load_file(path, 0, &je);
  if (j) {
    r->have_summary = 1;
    const char *reason = json_string_value(json_object_get(j, "reason"));
    snprintf(r->reason, sizeof r->reason, "%s", reason ? reason : "");
    r->wall = json_number_value(json_object_get(j, "wall_seconds"));
    r->steps = (long)json_integer_value(json_object_get(j, "steps"));
    r->rhs = (long)json_integer_value(json_object_get(j, "rhs_evals"));
    r->sum_error = json_number_value(json_object_get(j, "max_abs_sum_phi_minus_1"));
    r->events = (long)json_integer_value(json_object_get(json_object_get(j, "breakage"), "events"));
    const char *k;
    json_t *v;
    double d = 0;
    json_object_foreach(json_object_get(j, "mass_drift_relative"), k, v) d = fmax(d, fabs(json_number_value(v)));
    r->drift = d;
    json_t *obs = json_object_get(j, "observables");
    if (json_is_object(obs)) r->observables = json_incref(obs);
    if (r->exit == SC_MEMBER_NOT_RUN) r->exit = (int)json_integer_value(json_object_get(j, "exit_status"));
    json_decref(j);
  } else if (exit_status < SC_MEMBER_KILLED) {
    snprintf(r->reason, sizeof r->reason, "no summary.json (the run exited with %d)", exit_status);
  }
  if (exit_status >= SC_MEMBER_KILLED) { /* what summary.json there is is not this run's */
    const int sig = exit_status - SC_MEMBER_KILLED;
    snprintf(r->reason, sizeof r->reason, "killed by signal %d (%s) before it wrote its summary.json", sig, strsignal(sig));
  }
  /* the last line of segregation.csv */
  FILE *f = sc_path_join(path, sizeof path, dir, "segregation.csv") ? NULL : fopen(path, "r");
  if (f) {
    char line[256];
    double t, d;
    while (fgets(line, sizeof line, f))
      if (sscanf(line, "%lf,%lf", &t, &d) == 2) r->dist = d;
    fclose(f);
  }
}

static void csv_field(FILE *f, const char *s) {
  if (!strpbrk(s, ",\"\n")) {
    fputs(s, f);
    return;
  }
  fputc('"', f);
  for (; *s; s++) {
    if (*s == '"') fputc('"', f);
    fputc(*s, f);
  }
  fputc('"', f);
}

static void csv_num(FILE *f, double v) {
  if (isnan(v)) fputs(",", f);
  else {
    fputc(',', f);
    sc_fput_number(f, v);
  }
}

/* a member's status in the tables: completed, interrupted (by a signal: the
 * next run of the sweep resumes it), not run (a signal came first) or failed */
static const char *member_status(int exit_status) {
  return exit_status == 0                  ? "completed"
         : exit_status >= SC_MEMBER_KILLED ? "failed"
         : exit_status >= 128              ? "interrupted"
         : exit_status < 0                 ? "not run"
                                           : "failed";
}

/* the exit status a shell would show: 128 + N for a member killed by signal N */
static int member_exit(int exit_status) {
  return exit_status >= SC_MEMBER_KILLED ? 128 + exit_status - SC_MEMBER_KILLED : exit_status;
}

/* What sweep.csv shows of member m's value of varied key k: the label the
 * sweep file gives it, else the value when it is a scalar (without the
 * quotes of a quoted string); a mapping or a list only in sweep.json. */
static const char *key_cell(const sc_sweep_member *m, size_t k, char *buf, size_t len) {
  const char *v = m->values[k], *l = m->labels[k];
  if (strcmp(l, v)) return l;
  if (v[0] == '[' || v[0] == '{') return "";
  const size_t n = strlen(v);
  if (n >= 2 && v[0] == '\'' && v[n - 1] == '\'') {
    snprintf(buf, len, "%.*s", (int)(n - 2), v + 1);
    return buf;
  }
  return v;
}

/* The reductions of an observable, as summary.json names them; sweep.csv's
 * columns NAME (the final value), NAME.min, ... */
static const char *const reductions[] = {"final", "min", "max", "t_min", "t_max", "t90"};
enum { NRED = sizeof reductions / sizeof reductions[0] };

/* The observables' names over every member, in the order the first member
 * that has each lists them (caller frees the array, not the names). */
static const char **observable_names(const sc_sweep *sw, const row *rows, size_t *n) {
  size_t cap = 0;
  *n = 0;
  for (size_t i = 0; i < sw->nmembers; i++) cap += rows[i].observables ? json_object_size(rows[i].observables) : 0;
  const char **names = calloc(cap + 1, sizeof *names);
  if (!names) return NULL;
  for (size_t i = 0; i < sw->nmembers; i++) {
    const char *k;
    json_t *v;
    json_object_foreach(rows[i].observables, k, v) {
      size_t q = 0;
      while (q < *n && strcmp(names[q], k)) q++;
      if (q == *n) names[(*n)++] = k;
    }
  }
  return names;
}

/* An observable's reduction in a row: NAN when the member has none. */
static double reduction(const row *r, const char *name, int q) {
  const json_t *v = json_object_get(json_object_get(r->observables, name), reductions[q]);
  return json_is_number(v) ? json_number_value(v) : NAN;
}

static int write_tables(const sc_sweep *sw, const row *rows, const char *const *sets, size_t nsets, char *err,
                        size_t errlen) {
  char path[4096], tmp[4200];
  /* sweep.csv */
  if (sc_path_join(path, sizeof path, sw->out_dir, "sweep.csv")) goto toolong;
  snprintf(tmp, sizeof tmp, "%s.tmp", path);
  FILE *f = fopen(tmp, "w");
  if (!f) {
    snprintf(err, errlen, "%s: cannot write: %s", tmp, strerror(errno));
    return -1;
  }
  size_t nobs;
  const char **obs = observable_names(sw, rows, &nobs);
  if (!obs) {
    fclose(f);
    remove(tmp);
    snprintf(err, errlen, "out of memory");
    return -1;
  }
  fputs("member", f);
  for (size_t k = 0; k < sw->nkeys; k++) fputc(',', f), csv_field(f, sw->keys[k]);
  fputs(",status,exit,reason,dir,wall_s,steps,rhs_evals,segregation_distance,max_sum_error,max_mass_drift,events", f);
  for (size_t o = 0; o < nobs; o++)
    for (int q = 0; q < NRED; q++) {
      char col[512];
      snprintf(col, sizeof col, q ? "%s.%s" : "%s", obs[o], reductions[q]);
      fputc(',', f), csv_field(f, col);
    }
  fputc('\n', f);
  for (size_t i = 0; i < sw->nmembers; i++) {
    const row *r = &rows[i];
    const sc_sweep_member *m = &sw->members[i];
    csv_field(f, m->name);
    for (size_t k = 0; k < sw->nkeys; k++) {
      char buf[4096];
      fputc(',', f), csv_field(f, key_cell(m, k, buf, sizeof buf));
    }
    fprintf(f, ",%s,%d,", member_status(r->exit), member_exit(r->exit));
    csv_field(f, r->reason);
    fprintf(f, ",members/");
    csv_field(f, m->name);
    csv_num(f, r->wall);
    fprintf(f, ",%ld,%ld", r->steps, r->rhs);
    csv_num(f, r->dist);
    csv_num(f, r->sum_error);
    csv_num(f, r->drift);
    fprintf(f, ",%ld", r->events);
    for (size_t o = 0; o < nobs; o++)
      for (int q = 0; q < NRED; q++) csv_num(f, reduction(r, obs[o], q));
    fputc('\n', f);
  }
  free(obs);
  if ((ferror(f) | fclose(f)) || rename(tmp, path)) {
    remove(tmp);
    snprintf(err, errlen, "%s: cannot write", path);
    return -1;
  }
  /* sweep.json: the same, and the sweep file's text with the --set given */
  json_t *root = json_object(), *members = json_array(), *keys = json_array(), *setv = json_array();
  for (size_t k = 0; k < sw->nkeys; k++) json_array_append_new(keys, json_string(sw->keys[k]));
  for (size_t k = 0; k < nsets; k++) json_array_append_new(setv, json_string(sets[k]));
  size_t ncompleted = 0;
  for (size_t i = 0; i < sw->nmembers; i++) {
    const row *r = &rows[i];
    const sc_sweep_member *m = &sw->members[i];
    json_t *vals = json_object(), *labels = json_object();
    for (size_t k = 0; k < sw->nkeys; k++) {
      json_object_set_new(vals, sw->keys[k], json_string(m->values[k]));
      if (strcmp(m->labels[k], m->values[k])) json_object_set_new(labels, sw->keys[k], json_string(m->labels[k]));
    }
    char dir[4096];
    snprintf(dir, sizeof dir, "members/%s", m->name);
    json_t *o = json_pack("{s:s, s:o, s:s, s:i, s:s, s:s, s:I, s:I, s:I}", "member", m->name, "values", vals,
                          "status", member_status(r->exit), "exit", member_exit(r->exit), "reason", r->reason, "dir",
                          dir, "steps", (json_int_t)r->steps, "rhs_evals", (json_int_t)r->rhs, "events",
                          (json_int_t)r->events);
    const char *nk[] = {"wall_s", "segregation_distance", "max_sum_error", "max_mass_drift"};
    const double nv[] = {r->wall, r->dist, r->sum_error, r->drift};
    for (int q = 0; q < 4; q++) json_object_set_new(o, nk[q], isnan(nv[q]) ? json_null() : json_real(nv[q]));
    json_object_set_new(o, "labels", labels);
    if (r->observables) json_object_set(o, "observables", r->observables);
    json_array_append_new(members, o);
    ncompleted += r->exit == 0;
  }
  json_object_set_new(root, "sweep", json_string(sw->name));
  json_object_set_new(root, "sweep_file", json_string(sw->path));
  json_object_set_new(root, "sweep_text", json_string(sw->text));
  json_object_set_new(root, "set", setv);
  json_object_set_new(root, "keys", keys);
  json_object_set_new(root, "total", json_integer((json_int_t)sw->nmembers));
  json_object_set_new(root, "completed", json_integer((json_int_t)ncompleted));
  json_object_set_new(root, "failed", json_integer((json_int_t)(sw->nmembers - ncompleted)));
  json_object_set_new(root, "members", members);
  if (sc_path_join(path, sizeof path, sw->out_dir, "sweep.json")) {
    json_decref(root);
    goto toolong;
  }
  snprintf(tmp, sizeof tmp, "%s.tmp", path);
  const int bad = json_dump_file(root, tmp, JSON_INDENT(2) | JSON_REAL_PRECISION(17) | JSON_PRESERVE_ORDER);
  json_decref(root);
  if (bad || rename(tmp, path)) {
    remove(tmp);
    snprintf(err, errlen, "%s: cannot write", path);
    return -1;
  }
  return 0;
toolong:
  snprintf(err, errlen, "%s: path too long", sw->out_dir);
  return -1;
}

/* ---- pictures (after every member is done: PLplot runs in this process only) ---- */

/* The position of member i's label of key k among the distinct labels of
 * the completed members, in order of first appearance. */
static int label_index(const sc_sweep *sw, const row *rows, size_t i, int k, int *count) {
  int idx = -1, n = 0;
  for (size_t j = 0; j < sw->nmembers; j++) {
    if (rows[j].exit) continue;
    int seen = 0;
    for (size_t q = 0; q < j && !seen; q++)
      seen = !rows[q].exit && !strcmp(sw->members[q].labels[k], sw->members[j].labels[k]);
    if (!seen) {
      if (!strcmp(sw->members[j].labels[k], sw->members[i].labels[k])) idx = n;
      n++;
    }
  }
  *count = n;
  return idx;
}

/* A value as a number, or NAN when it is not one (a list, a word). */
static double number_of(const char *text) {
  char *end;
  const double v = strtod(text, &end);
  return *text && !*end && isfinite(v) ? v : NAN;
}

/* The file name of the outcome's picture: <y>_vs_<x>.png, brackets
 * dropped, anything unsafe as '_'. */
static void outcome_name(const sc_sweep *sw, char *fname, size_t len) {
  char yx[560];
  size_t k = 0;
  snprintf(yx, sizeof yx, "%s_vs_%s", sw->plot_y, sw->keys[sw->plot_x]);
  for (const char *c = yx; *c && k + 5 < len; c++)
    if (*c != '[' && *c != ']')
      fname[k++] = (*c >= 'a' && *c <= 'z') || (*c >= 'A' && *c <= 'Z') || (*c >= '0' && *c <= '9') ||
                           strchr("._+-=", *c)
                       ? *c
                       : '_';
  snprintf(fname + k, len - k, ".png");
}

/* DIR/plots/<y>_vs_<x>.png: plot.y (the final value of an observable, or
 * the final segregation distance) of every completed member against its
 * value of plot.x, a line per value of plot.series. x numeric when every
 * member's value is a number; else the values (or labels) side by side in
 * order of appearance, named under the axis. */
static int draw_outcome(const sc_sweep *sw, const row *rows, const char *dir, char *err, size_t errlen) {
  const int kx = sw->plot_x, ks = sw->plot_series;
  const int is_dist = !strcmp(sw->plot_y, "segregation_distance");
  int numeric = 1, nx = 0, nser = 1;
  for (size_t i = 0; i < sw->nmembers; i++)
    if (!rows[i].exit && isnan(number_of(sw->members[i].values[kx]))) numeric = 0;
  const size_t n = sw->nmembers;
  double *x = calloc(2 * n + 1, sizeof *x), *y = x ? x + n : NULL;
  int *ser = calloc(n + 1, sizeof *ser);
  const char **xnames = calloc(n + 1, sizeof *xnames); /* x not numeric: the places' names */
  sc_plot_series *series = calloc(n + 1, sizeof *series);
  char (*names)[160] = calloc(n + 1, sizeof *names);
  int rc = 0;
  if (!x || !ser || !xnames || !series || !names) {
    snprintf(err, errlen, "out of memory");
    rc = -1;
  }
  /* the completed members with a value, ordered by series and then x */
  size_t np = 0;
  size_t *order = rc ? NULL : calloc(n + 1, sizeof *order);
  if (!rc && !order) snprintf(err, errlen, "out of memory"), rc = -1;
  for (size_t i = 0; !rc && i < n; i++) {
    const double v = is_dist ? rows[i].dist : reduction(&rows[i], sw->plot_y, 0);
    if (rows[i].exit || isnan(v)) continue;
    x[i] = numeric ? number_of(sw->members[i].values[kx]) : (double)label_index(sw, rows, i, kx, &nx);
    if (!numeric) xnames[(int)x[i]] = sw->members[i].labels[kx];
    y[i] = v;
    ser[i] = ks >= 0 ? label_index(sw, rows, i, ks, &nser) : 0;
    size_t q = np++;
    for (; q > 0 && (ser[order[q - 1]] > ser[i] || (ser[order[q - 1]] == ser[i] && x[order[q - 1]] > x[i])); q--)
      order[q] = order[q - 1];
    order[q] = i;
  }
  if (!rc && np == 0) {
    snprintf(err, errlen, "plot.y: no completed member has %s%s in its summary.json", sw->plot_y,
             is_dist ? "" : " among its observables");
    rc = -1;
  }
  /* the points in order, one series after another, gathered into xs, ys */
  double *xs = rc ? NULL : calloc(2 * np + 1, sizeof *xs), *ys = xs ? xs + np : NULL;
  if (!rc && !xs) snprintf(err, errlen, "out of memory"), rc = -1;
  int ns = 0;
  for (size_t p = 0; !rc && p < np; p++) {
    const size_t i = order[p];
    xs[p] = x[i], ys[p] = y[i];
    if (p == 0 || ser[order[p - 1]] != ser[i]) {
      /* a line's legend: its label, or <last key part>=<value> as in member names */
      const sc_sweep_member *m = &sw->members[i];
      const char *last = ks >= 0 ? strrchr(sw->keys[ks], '.') : NULL;
      if (ks < 0) snprintf(names[ns], sizeof names[ns], "members");
      else if (strcmp(m->labels[ks], m->values[ks])) snprintf(names[ns], sizeof names[ns], "%s", m->labels[ks]);
      else snprintf(names[ns], sizeof names[ns], "%s=%s", last ? last + 1 : sw->keys[ks], m->values[ks]);
      series[ns] = (sc_plot_series){names[ns], 0, &xs[p], &ys[p], NULL};
      ns++;
    }
    series[ns - 1].n++;
  }
  if (!rc) {
    char png[4700], fname[600], title[600], ylabel[300];
    outcome_name(sw, fname, sizeof fname);
    snprintf(png, sizeof png, "%s/%s", dir, fname);
    snprintf(title, sizeof title, "sweep %s: %s against %s%s%s", sw->name, sw->plot_y, sw->keys[kx],
             ks >= 0 ? ", a line per " : "", ks >= 0 ? sw->keys[ks] : "");
    snprintf(ylabel, sizeof ylabel, "%s (final)", sw->plot_y);
    if (sc_plot_linear(png, title, sw->keys[kx], ylabel, series, ns, numeric ? NULL : xnames, nx, err, errlen)) rc = -1;
  }
  free(xs);
  free(order);
  free(x);
  free(ser);
  free(xnames);
  free(series);
  free(names);
  return rc;
}

static int foreign_file(const sc_sweep *sw, const char *const *names, int n, int tables, char *err, size_t errlen);

/* DIR/plots/segregation_distance.png: every completed member's curve;
 * DIR/plots/small_multiples_<species>.png: the chosen species' map per
 * member, rows and columns following plot.rows and plot.columns. */
static int draw_pictures(const sc_sweep *sw, const row *rows, char *err, size_t errlen) {
  char dir[4096], png[4400], title[512];
  snprintf(dir, sizeof dir, "%s/plots", sw->out_dir);
  if (sc_mkdir_p(dir, err, errlen)) return -1;
  const char **dirs = calloc(sw->nmembers + 1, sizeof *dirs), **labels = calloc(sw->nmembers + 1, sizeof *labels);
  sc_plot_panel *panels = calloc(sw->nmembers + 1, sizeof *panels);
  /* the completed members' scenes, built for their pictures alone */
  sc_scene **scenes = calloc(sw->nmembers + 1, sizeof *scenes);
  int rc = 0, n = 0;
  if (!dirs || !labels || !panels || !scenes) {
    snprintf(err, errlen, "out of memory");
    rc = -1;
  }
  for (size_t i = 0; !rc && i < sw->nmembers; i++)
    if (!rows[i].exit) {
      if (sc_sweep_member_scene(sw, i, &scenes[n], err, errlen)) {
        rc = -1;
        break;
      }
      dirs[n] = sw->members[i].dir;
      labels[n] = sw->members[i].name;
      panels[n] = (sc_plot_panel){dirs[n], sc_scene_config(scenes[n]), -1, -1, sw->members[i].name};
      n++;
    }
  if (!rc && n == 0) {
    snprintf(err, errlen, "no member completed: no pictures");
    rc = -1;
  }
  if (!rc) {
    snprintf(png, sizeof png, "%s/segregation_distance.png", dir);
    snprintf(title, sizeof title, "sweep %s: distance from the fully segregated state", sw->name);
    if (sc_plot_sweep_distance(png, title, dirs, labels, n, err, errlen)) rc = -1;
  }
  if (!rc) {
    int nrows = 0, ncols = 0;
    if (sw->plot_rows >= 0 || sw->plot_cols >= 0) {
      int p = 0;
      for (size_t i = 0; i < sw->nmembers; i++) {
        if (rows[i].exit) continue;
        int cnt = 1;
        panels[p].row = sw->plot_rows >= 0 ? label_index(sw, rows, i, sw->plot_rows, &cnt) : 0;
        nrows = cnt;
        cnt = 1;
        panels[p].col = sw->plot_cols >= 0 ? label_index(sw, rows, i, sw->plot_cols, &cnt) : p;
        ncols = sw->plot_cols >= 0 ? cnt : n;
        if (sw->plot_rows < 0) nrows = 1;
        /* a cell that two members would share keeps the first */
        for (int q = 0; q < p; q++)
          if (panels[q].row == panels[p].row && panels[q].col == panels[p].col) panels[p].row = -1;
        p++;
      }
    } else {
      ncols = (int)ceil(sqrt((double)n));
      nrows = (n + ncols - 1) / ncols;
      for (int p = 0; p < n; p++) panels[p].row = p / ncols, panels[p].col = p % ncols;
    }
    const sc_config *c0 = panels[0].cfg;
    const char *species = sw->plot_species;
    if (!species) {
      /* default: the largest species of the first member */
      int big = 0;
      for (int k = 1; k < c0->n; k++)
        if (c0->sizes[k] > c0->sizes[big]) big = k;
      species = c0->names[big];
    }
    char own[600];
    const char *owned = own;
    snprintf(own, sizeof own, "plots/small_multiples_%.500s.png", species);
    if (foreign_file(sw, &owned, 1, 1, err, errlen) || sc_manifest_add(sw->out_dir, &owned, 1, err, errlen)) rc = -1;
    snprintf(png, sizeof png, "%s/small_multiples_%s.png", dir, species);
    snprintf(title, sizeof title, "sweep %s: #gf of %s%s%s%s%s", sw->name, species,
             sw->plot_rows >= 0 ? "; rows: " : "", sw->plot_rows >= 0 ? sw->keys[sw->plot_rows] : "",
             sw->plot_cols >= 0 ? "; columns: " : "", sw->plot_cols >= 0 ? sw->keys[sw->plot_cols] : "");
    if (!rc && sc_plot_small_multiples(png, title, species, panels, n, nrows, ncols, err, errlen)) rc = -1;
  }
  if (!rc && sw->plot_y) rc = draw_outcome(sw, rows, dir, err, errlen);
  for (int p = 0; scenes && p < n; p++) sc_scene_free(&scenes[p]);
  free(scenes);
  free(dirs);
  free(labels);
  free(panels);
  return rc;
}

/* ---- the sweep's own files ---- */

/* 1 when DIR/sweep.json is the table of a sweep of this name: a sweep's
 * tables from before the directory had a manifest, which are its own. */
static int earlier_tables(const sc_sweep *sw) {
  char path[4096];
  json_error_t je;
  json_t *j = sc_path_join(path, sizeof path, sw->out_dir, "sweep.json") ? NULL : json_load_file(path, 0, &je);
  const char *name = json_string_value(json_object_get(j, "sweep"));
  const int ours = name && !strcmp(name, sw->name) && json_is_array(json_object_get(j, "members"));
  json_decref(j);
  return ours;
}

/* The files (relative to DIR) the sweep writes beside members/ that are
 * known before its members run: its tables, and with --plot the pictures
 * whose names do not depend on the members. */
static int sweep_files(const sc_sweep *sw, int plot, char names[][640], const char **list) {
  int n = 0;
  static const char *const tables[] = {"sweep.csv", "sweep.csv.tmp", "sweep.json", "sweep.json.tmp"};
  for (int k = 0; k < 4; k++) snprintf(names[n++], 640, "%s", tables[k]);
  if (plot) {
    snprintf(names[n++], 640, "plots/segregation_distance.png");
    if (sw->plot_species) snprintf(names[n++], 640, "plots/small_multiples_%.500s.png", sw->plot_species);
    if (sw->plot_y) {
      char fname[600];
      outcome_name(sw, fname, sizeof fname);
      snprintf(names[n++], 640, "plots/%s", fname);
    }
  }
  for (int k = 0; k < n; k++) list[k] = names[k];
  return n;
}

/* A file of the user's under one of the n names in DIR (one DIR's manifest
 * does not list) is one the sweep must not write over, as a run's own files
 * (output/manifest.h): SC_ERR_SCENE, saying which; tables: names[0..tables)
 * may be an earlier run of the sweep's (its tables and pictures, from before
 * the directory listed them), when earlier_tables says the tables are its. */
static int foreign_file(const sc_sweep *sw, const char *const *names, int n, int tables, char *err, size_t errlen) {
  for (int k = 0; k < n; k++)
    if (sc_manifest_foreign(sw->out_dir, &names[k], 1) == 0 && !(k < tables && earlier_tables(sw))) {
      snprintf(err, errlen, "%s/%s is not a file segcrush wrote (%s/segcrush.manifest does not list it), and the "
               "sweep would write over it; move it or give the sweep another --out", sw->out_dir, names[k],
               sw->out_dir);
      return SC_ERR_SCENE;
    }
  return 0;
}

int sc_sweep_execute(const sc_sweep *sw, const sc_sweep_options *o, char *err, size_t errlen) {
  const int manager = o->mpi_size <= 1 || o->mpi_rank == 0;
  int *status = malloc((sw->nmembers + 1) * sizeof *status);
  size_t *todo = malloc((sw->nmembers + 1) * sizeof *todo);
  row *rows = calloc(sw->nmembers + 1, sizeof *rows);
  if (!status || !todo || !rows) {
    free(status);
    free(todo);
    free(rows);
    snprintf(err, errlen, "out of memory");
    return SC_ERR_IO;
  }
  sc_sweep_progress p = {.total = sw->nmembers, .t0 = sc_sweep_now(), .last = sc_sweep_now(), .quiet = o->quiet || !manager,
                         .tty = isatty(2), .name = sw->name};
  size_t ntodo = 0;
  int rc = 0, lock = -1;
  char members[4096];
  err[0] = 0;
  char danger[4200];
  if (manager && sc_out_dir_dangerous(sw->out_dir, danger, sizeof danger)) {
    snprintf(err, errlen, "%s is %s: the sweep's files would land among yours there; give a directory of its own",
             sw->out_dir, danger);
    rc = SC_ERR_SCENE;
  }
  char own[8][640];
  const char *owned[8];
  const int nown = sweep_files(sw, o->plot, own, owned);
  if (manager && !rc) rc = foreign_file(sw, owned, nown, nown, err, errlen);
  if (manager && !rc) {
    snprintf(members, sizeof members, "%s/members", sw->out_dir);
    if (sc_mkdir_p(members, err, errlen)) rc = SC_ERR_IO;
    /* one sweep per directory: a second would run the same members into the same files */
    if (!rc && (lock = sc_dir_lock(sw->out_dir, err, errlen)) < 0) rc = lock == -2 ? SC_ERR_SCENE : SC_ERR_IO;
    /* checked again under the lock: the names go into DIR's manifest */
    if (!rc) rc = foreign_file(sw, owned, nown, nown, err, errlen);
    if (!rc && sc_manifest_add(sw->out_dir, owned, nown, err, errlen)) rc = SC_ERR_IO;
    for (size_t i = 0; !rc && i < sw->nmembers; i++) {
      status[i] = SC_MEMBER_NOT_RUN;
      if (member_state(sw, i, NULL) == MEMBER_DONE) {
        p.done++;
        p.skipped++;
      } else {
        todo[ntodo++] = i;
      }
    }
    if (!rc && p.skipped && !p.quiet)
      fprintf(stderr, "segcrush: sweep %s: %zu of %zu members completed before with the same scene; skipped\n",
              sw->name, p.skipped, sw->nmembers);
  }
  if (!rc) {
    int drc;
    if (o->mpi_size > 1 && o->mpi)
      drc = o->mpi->deal(sw, todo, ntodo, status, o->mpi_rank, o->mpi_size, &p, sc_sweep_run_member,
                         sc_sweep_progress_show);
    else
      drc = o->jobs > 1 ? run_forked(sw, todo, ntodo, o->jobs, status, &p, o->stop, err, errlen)
                        : run_serial(sw, todo, ntodo, status, &p, o->stop);
    if (drc) {
      if (!err[0]) snprintf(err, errlen, "dealing the members failed");
      rc = SC_ERR_IO;
    }
  }
  if (!rc && manager) {
    sc_sweep_progress_show(&p, 1);
    for (size_t i = 0; i < sw->nmembers; i++) read_row(&sw->members[i], status[i], &rows[i]);
    if (write_tables(sw, rows, o->sets, o->nsets, err, errlen)) rc = SC_ERR_IO;
    if (!rc && o->plot && draw_pictures(sw, rows, err, errlen)) rc = SC_ERR_IO;
    for (size_t i = 0; i < sw->nmembers; i++) json_decref(rows[i].observables);
    if (!rc)
      for (size_t i = 0; i < sw->nmembers; i++)
        if (rows[i].exit) rc = SC_ERR_RUN;
    if (!rc || rc == SC_ERR_RUN)
      if (stopping(o->stop)) rc = 128 + (int)*o->stop; /* a later run of the sweep goes on from here */
  }
  sc_dir_unlock(sw->out_dir, lock);
  free(status);
  free(todo);
  free(rows);
  return rc;
}
