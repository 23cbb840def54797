/* Checkpoints and resume (docs/checkpoint.md). A 2D cyclic shear box with
 * every kind of breakage event (every, when: reversal, when: load) is run
 * once uninterrupted, and once in a child process that kills itself with
 * SIGKILL between its second and third checkpoint, after a pause that makes
 * the tables flush (output/writer.h), leaving rows past the checkpoint in
 * every file and run.nc under its temporary name; then
 * sc_resume continues it.
 *   heun: every output file equals the uninterrupted run's byte for byte
 *         (run.nc: every record variable equal to the bit).
 *   erk, imex (events found by rootfinding): the resumed run equals an
 *         uninterrupted run that restarted its integrator at the checkpoint
 *         time byte for byte, and the plain uninterrupted run within the
 *         tolerance's reach (the measured difference is printed and bounded).
 * And a resume killed at each of its steps, run.nc's records checked against
 * the checkpoint's checksum of them, and checkpoints changed or damaged. */
#include <netcdf.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "output/checkpoint.h"
#include "output/writer.h"
#include "support.h"

static const char *box =
    "name: ckbox\n"
    "species: {sizes: [1.5, 1.0, 0.5], names: [L, M, D]}\n"
    "params: {C: 2, D: 0.1, P0: 0.5}\n"
    "grid: {nz: 12, nx: 4, lx: 1}\n"
    "initial: {layers: [{top: 0.5, phi: [0.2, 0.3, 0.5]}, {top: 1, phi: [0.6, 0.3, 0.1]}]}\n"
    "velocity: {profile: cyclic, U: 0.5, T: 2.5}\n"
    "time: {t_end: 4, output_dt: 0.1}\n"
    "solver: {method: heun, dt: 0.001, rtol: 1e-8, atol: 1e-11}\n"
    "output: {field: true, format: both, checkpoint_every: 1}\n"
    "breakage:\n"
    "  fragments: {to: D}\n"
    "  events:\n"
    "    - {every: 0.5, from_time: 0.25, from: [L], fraction: 0.05}\n"
    "    - {when: reversal, from: [M], fraction: 0.02}\n"
    "    - {when: load, species: [M], strength: {sigma_ref: 1.73}, fraction: 0.1}\n";

static const char *const tables[] = {"column.csv", "segregation.csv", "field.csv", "events.csv", "sizes.csv"};

static sc_scene *box_scene(const char *method, const char *dir) {
  char m[64], d[512];
  snprintf(m, sizeof m, "solver.method=%s", method);
  snprintf(d, sizeof d, "output.dir=%s", dir);
  const char *sets[] = {m, d};
  return t_scene(box, sets, 2);
}

static char *slurp(const char *dir, const char *name, long *len) {
  char path[1024];
  snprintf(path, sizeof path, "%s/%s", dir, name);
  FILE *f = fopen(path, "rb");
  *len = -1;
  if (!f) return NULL;
  fseek(f, 0, SEEK_END);
  *len = ftell(f);
  fseek(f, 0, SEEK_SET);
  char *b = malloc((size_t)*len + 1);
  if (fread(b, 1, (size_t)*len, f) != (size_t)*len) *len = -1;
  b[*len > 0 ? *len : 0] = 0;
  fclose(f);
  return b;
}

static int same_file(const char *a, const char *b, const char *name) {
  long la, lb;
  char *x = slurp(a, name, &la), *y = slurp(b, name, &lb);
  const int same = x && y && la == lb && memcmp(x, y, (size_t)la) == 0;
  free(x);
  free(y);
  return same;
}

/* Every number of a CSV table after its header (text columns skipped). */
static double *numbers(const char *dir, const char *name, size_t *count) {
  long len;
  char *text = slurp(dir, name, &len);
  size_t cap = 1024, n = 0;
  double *v = malloc(cap * sizeof *v);
  char *p = text ? strchr(text, '\n') : NULL;
  while (p && *p) {
    char *end;
    const double x = strtod(p + 1, &end);
    if (end != p + 1) {
      if (n == cap) v = realloc(v, (cap *= 2) * sizeof *v);
      v[n++] = x;
    }
    p = strpbrk(end == p + 1 ? p + 1 : end, ",\n");
  }
  free(text);
  *count = n;
  return v;
}

/* max |a - b| over the numbers of a table in two directories (INFINITY if they differ in shape) */
static double table_diff(const char *a, const char *b, const char *name) {
  size_t na, nb;
  double *x = numbers(a, name, &na), *y = numbers(b, name, &nb);
  const double d = na == nb && na > 0 ? t_maxdiff(x, y, na) : INFINITY;
  free(x);
  free(y);
  return d;
}

/* The values of a variable and their count; NULL when it is not there. */
static double *read_var(int ncid, const char *name, size_t *count) {
  int v, nd, dims[4];
  if (nc_inq_varid(ncid, name, &v) || nc_inq_varndims(ncid, v, &nd) || nd > 4 || nc_inq_vardimid(ncid, v, dims))
    return NULL;
  *count = 1;
  for (int d = 0; d < nd; d++) {
    size_t len;
    nc_inq_dimlen(ncid, dims[d], &len);
    *count *= len;
  }
  double *x = malloc((*count + 1) * sizeof *x);
  if (nc_get_var_double(ncid, v, x)) {
    free(x);
    return NULL;
  }
  return x;
}

/* every record variable of two run.nc files equal to the bit (time and phi
 * there, phi_field and u in both or neither) */
static int same_netcdf(const char *a, const char *b) {
  static const char *const vars[] = {"time", "phi", "phi_field", "u"};
  char pa[1024], pb[1024];
  snprintf(pa, sizeof pa, "%s/run.nc", a);
  snprintf(pb, sizeof pb, "%s/run.nc", b);
  int na, nb, same = 1;
  if (nc_open(pa, NC_NOWRITE, &na)) return 0;
  if (nc_open(pb, NC_NOWRITE, &nb)) {
    nc_close(na);
    return 0;
  }
  for (int q = 0; q < 4 && same; q++) {
    size_t ca = 0, cb = 0;
    double *x = read_var(na, vars[q], &ca), *y = read_var(nb, vars[q], &cb);
    same = x && y ? ca == cb && memcmp(x, y, ca * sizeof *x) == 0 : q >= 2 && !x && !y;
    free(x);
    free(y);
  }
  nc_close(na);
  nc_close(nb);
  return same;
}

static double kill_time;
static int paused;
static void kill_hook(void *data, double t, int part, double *ydot, int ncells, int m) {
  (void)data, (void)part, (void)ydot, (void)ncells, (void)m;
  if (!paused && t >= kill_time - 0.1) {
    /* the tables are flushed together SC_FLUSH_SECONDS after the last flush
     * (the checkpoint's, at t = 2), so the next output goes to disk whole */
    paused = 1;
    const struct timespec nap = {(time_t)SC_FLUSH_SECONDS, 100000000L};
    nanosleep(&nap, NULL);
  }
  if (t >= kill_time) raise(SIGKILL); /* as kill -9 or a power cut: no clean-up at all */
}

/* sc_run in a child that kills itself at t_kill; 1 when it died of SIGKILL */
static int run_killed(const sc_scene *s, double t_kill) {
  fflush(NULL);
  const pid_t pid = fork();
  if (pid == 0) {
    kill_time = t_kill;
    sc_run_options opt = {.quiet = 1, .rhs_hook = kill_hook};
    sc_run_report rep;
    char err[1024];
    sc_run(s, &opt, &rep, err, sizeof err);
    _exit(0); /* not reached when the kill comes */
  }
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL;
}

static void check_method(const char *method) {
  char a[256], b[256], r[256];
  snprintf(a, sizeof a, "ck_%s_whole", method);
  snprintf(b, sizeof b, "ck_%s_killed", method);
  snprintf(r, sizeof r, "ck_%s_restarted", method);
  char err[2048];
  sc_run_report rep;
  const sc_run_options quiet = {.quiet = 1};
  sc_scene *sa = box_scene(method, a), *sb = box_scene(method, b), *sr = box_scene(method, r);
  EXPECT(sc_run(sa, &quiet, &rep, err, sizeof err) == SC_OK, "%s: uninterrupted: %s", method, err);
  const long events_whole = rep.events;
  EXPECT(run_killed(sb, 2.45), "%s: the child did not die of SIGKILL", method);

  /* what the kill left: rows beyond the checkpoint, run.nc unfinished */
  char path[512];
  snprintf(path, sizeof path, "%s/checkpoint.nc", b);
  sc_checkpoint ck;
  EXPECT(sc_checkpoint_read(path, &ck, err, sizeof err) == 0, "%s: %s", method, err);
  EXPECT(fabs(ck.t - 2) < 1e-9, "%s: the last checkpoint is at t = %.17g, not 2", method, ck.t);
  long len;
  free(slurp(b, "column.csv", &len));
  long at_ck = -1;
  for (int k = 0; k < ck.nfiles; k++)
    if (!strcmp(ck.file_name[k], "column.csv")) at_ck = ck.file_bytes[k];
  EXPECT(at_ck > 0 && len > at_ck, "%s: column.csv has %ld bytes, the checkpoint %ld: the kill left no rows past it",
         method, len, at_ck);
  sc_checkpoint_free(&ck);
  snprintf(path, sizeof path, "%s/run.nc.tmp", b);
  EXPECT(access(path, F_OK) == 0, "%s: the killed run left no run.nc.tmp", method);

  EXPECT(sc_resume(b, NULL, 0, &quiet, &rep, err, sizeof err) == SC_OK, "%s: resume: %s", method, err);
  EXPECT(rep.events == events_whole, "%s: %ld events resumed, %ld uninterrupted", method, rep.events, events_whole);
  if (!strcmp(method, "heun")) {
    for (size_t k = 0; k < sizeof tables / sizeof tables[0]; k++)
      EXPECT(same_file(a, b, tables[k]), "heun: resumed %s differs from the uninterrupted run's", tables[k]);
    EXPECT(same_netcdf(a, b), "heun: resumed run.nc differs from the uninterrupted run's");
  } else {
    const sc_run_options restart = {.quiet = 1, .restart_at = 2}; /* erk, imex: outputs land on t = 2 exactly */
    EXPECT(sc_run(sr, &restart, &rep, err, sizeof err) == SC_OK, "%s: restarted: %s", method, err);
    for (size_t k = 0; k < sizeof tables / sizeof tables[0]; k++)
      EXPECT(same_file(r, b, tables[k]), "%s: resumed %s differs from the run restarted at t = 2", method, tables[k]);
    EXPECT(same_netcdf(r, b), "%s: resumed run.nc differs from the run restarted at t = 2", method);
    const double d = table_diff(a, b, "column.csv");
    printf("%s: resumed against uninterrupted: max |difference| in column.csv %.3g (rtol 1e-8)\n", method, d);
    EXPECT(d > 0 && d < 2e-8, "%s: resumed and uninterrupted runs differ by %.3g", method, d);
  }
  {
    /* the uninterrupted run had events of every kind */
    long el;
    char *ev = slurp(a, "events.csv", &el);
    EXPECT(ev && strstr(ev, ",scheduled,") && strstr(ev, ",reversal,") && strstr(ev, ",load,"),
           "%s: events.csv lacks a kind of event:\n%s", method, ev ? ev : "(missing)");
    free(ev);
  }
  sc_scene_free(&sa);
  sc_scene_free(&sb);
  sc_scene_free(&sr);
}

/* ---- a resume killed at each step where it changes files ---- */

static const char *column =
    "name: crash\n"
    "species: {sizes: [1.5, 1.0]}\n"
    "params: {C: 2, D: 0.2, P0: 0.5}\n"
    "grid: {nz: 10}\n"
    "initial: {phi: [0.5, 0.5]}\n"
    "time: {t_end: 2, output_dt: 0.05}\n"
    "solver: {method: heun, dt: 0.001}\n"
    "output: {format: both, checkpoint_every: 0.5}\n"
    "breakage: {fragments: {to: s2}, events: [{every: 0.5, from_time: 0.25, from: [s1], fraction: 0.05}]}\n";

static const char *kill_stage;
static void stage_kill(void *data, const char *stage) {
  (void)data;
  if (kill_stage && !strcmp(stage, kill_stage)) raise(SIGKILL);
}

/* sc_resume of dir to t_end 2.5 in a child, killed at stage (NULL: none).
 * The child's fate: 0 finished, 1 died of SIGKILL, 2 anything else. */
static int resume_child(const char *dir, const char *stage) {
  fflush(NULL);
  const pid_t pid = fork();
  if (pid == 0) {
    kill_stage = stage;
    const char *sets[] = {"time.t_end=2.5"};
    sc_run_options opt = {.quiet = 1, .stage_hook = stage_kill};
    sc_run_report rep;
    char err[2048];
    const sc_status st = sc_resume(dir, sets, 1, &opt, &rep, err, sizeof err);
    if (st) fprintf(stderr, "resume %s: %s\n", dir, err);
    _exit(st ? 3 : 0);
  }
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL ? 1 : WIFEXITED(status) && WEXITSTATUS(status) == 0 ? 0 : 2;
}

/* dir holds what the uninterrupted run to t = 2.5 in ref holds */
static void expect_like_reference(const char *ref, const char *dir, const char *what) {
  static const char *const names[] = {"column.csv", "segregation.csv", "events.csv", "sizes.csv"};
  for (size_t k = 0; k < sizeof names / sizeof names[0]; k++)
    EXPECT(same_file(ref, dir, names[k]), "%s: %s differs from the uninterrupted run's", what, names[k]);
  EXPECT(same_netcdf(ref, dir), "%s: run.nc differs from the uninterrupted run's", what);
  long len;
  char *sum = slurp(dir, "summary.json", &len);
  EXPECT(sum && strstr(sum, "\"status\": \"completed\""), "%s: summary.json does not say completed", what);
  free(sum);
  static const char *const gone[] = {"run.nc.tmp", "run.nc.prev", "scene.resolved.yaml.tmp"};
  for (size_t k = 0; k < 3; k++) {
    char path[512];
    snprintf(path, sizeof path, "%s/%s", dir, gone[k]);
    EXPECT(access(path, F_OK) != 0, "%s: %s left behind", what, gone[k]);
  }
}

/* A run killed between checkpoints, then resumed with a later t_end and
 * killed at each stage (a fresh copy for each; then all of them one after
 * another in one directory), then resumed to the end: every time the
 * uninterrupted run's bytes. */
static void check_crash_stages(void) {
  static const char *const stages[] = {"begin", "scene-checkpointed", "scene-renamed", "moved-aside",
                                       "netcdf-created", "records-copied", "records-synced", "prev-removed",
                                       "closing", "closed"};
  char err[2048];
  sc_run_report rep;
  const sc_run_options quiet = {.quiet = 1};
  /* in memory where it can be (tmpfs): a kill loses nothing a sync would
   * keep, and the 30 resumes' syncs would otherwise take most of the time */
  char here[4096], root[] = "/dev/shm/segcrush-crash-XXXXXX";
  const int moved = getcwd(here, sizeof here) && mkdtemp(root) && chdir(root) == 0;
  const char *ref_sets[] = {"output.dir=crash_ref", "time.t_end=2.5"};
  sc_scene *sref = t_scene(column, ref_sets, 2);
  EXPECT(sc_run(sref, &quiet, &rep, err, sizeof err) == SC_OK, "crash reference: %s", err);
  sc_scene_free(&sref);
  const char *base_sets[] = {"output.dir=crash_base"};
  sc_scene *sbase = t_scene(column, base_sets, 1);
  EXPECT(run_killed(sbase, 1.2), "crash base: the child did not die of SIGKILL");
  sc_scene_free(&sbase);
  for (size_t k = 0; k < sizeof stages / sizeof stages[0]; k++) {
    char dir[256], cmd[600];
    snprintf(dir, sizeof dir, "crash_%s", stages[k]);
    snprintf(cmd, sizeof cmd, "rm -rf %s && cp -r crash_base %s", dir, dir);
    EXPECT(system(cmd) == 0, "%s", cmd);
    EXPECT(resume_child(dir, stages[k]) == 1, "resume killed at %s: it did not reach that stage", stages[k]);
    EXPECT(resume_child(dir, NULL) == 0, "resume after a kill at %s failed", stages[k]);
    expect_like_reference("crash_ref", dir, stages[k]);
  }
  /* one kill after another in one directory */
  static const char *const chain[] = {"scene-checkpointed", "scene-rolled-forward", "moved-aside", "records-copied",
                                      "records-synced", "prev-removed", "closing", "closed"};
  EXPECT(system("rm -rf crash_chain && cp -r crash_base crash_chain") == 0, "copying crash_base");
  for (size_t k = 0; k < sizeof chain / sizeof chain[0]; k++)
    EXPECT(resume_child("crash_chain", chain[k]) == 1, "chain: resume killed at %s: it did not reach that stage",
           chain[k]);
  EXPECT(resume_child("crash_chain", NULL) == 0, "chain: the last resume failed");
  expect_like_reference("crash_ref", "crash_chain", "chain");
  if (moved) {
    char cmd[600];
    snprintf(cmd, sizeof cmd, "rm -rf %s", root);
    EXPECT(chdir(here) == 0 && system(cmd) == 0, "cleaning up %s", root);
  }
}

/* ---- run.nc's records checked before a resume carries them over ---- */

/* adds add to phi's first value in path's record 0 (as a tool, or one flipped
 * bit, would change it); 0 when done */
static int poke_phi(const char *path, double add) {
  int ncid, v;
  if (nc_open(path, NC_WRITE, &ncid)) return -1;
  const size_t at[3] = {0, 0, 0};
  double x = 0;
  int st = nc_inq_varid(ncid, "phi", &v);
  if (!st) st = nc_get_var1_double(ncid, v, at, &x);
  x += add;
  if (!st) st = nc_put_var1_double(ncid, v, at, &x);
  return nc_close(ncid) || st ? -1 : 0;
}

/* A record of run.nc.tmp changed after its checkpoint: the resume refuses,
 * naming the file and the checksum, and changes no file. A run.nc.prev that
 * another run left beside a killed run's run.nc.tmp: the resume passes it
 * over and carries the records over from run.nc.tmp (the uninterrupted
 * run's bytes). */
static void check_records(void) {
  char err[2048];
  sc_run_report rep;
  const sc_run_options quiet = {.quiet = 1};
  const char *ref_sets[] = {"output.dir=rec_ref", "time.t_end=2.5"};
  const char *other_sets[] = {"output.dir=rec_other", "time.t_end=2.5", "params.D=0.3"};
  const char *base_sets[] = {"output.dir=rec_base"};
  sc_scene *sref = t_scene(column, ref_sets, 2), *sother = t_scene(column, other_sets, 3);
  sc_scene *sbase = t_scene(column, base_sets, 1);
  EXPECT(sc_run(sref, &quiet, &rep, err, sizeof err) == SC_OK, "records reference: %s", err);
  EXPECT(sc_run(sother, &quiet, &rep, err, sizeof err) == SC_OK, "records, another run: %s", err);
  EXPECT(run_killed(sbase, 1.2), "records base: the child did not die of SIGKILL");
  sc_scene_free(&sref);
  sc_scene_free(&sother);
  sc_scene_free(&sbase);
  const char *sets[] = {"time.t_end=2.5"};

  EXPECT(system("rm -rf rec_flip && cp -r rec_base rec_flip") == 0, "copying rec_base");
  EXPECT(poke_phi("rec_flip/run.nc.tmp", 0x1p-40) == 0, "cannot change rec_flip/run.nc.tmp");
  long before_len, after_len;
  char *before = slurp("rec_flip", "run.nc.tmp", &before_len);
  const sc_status st = sc_resume("rec_flip", sets, 1, &quiet, &rep, err, sizeof err);
  EXPECT(st == SC_ERR_SCENE, "a changed record of run.nc.tmp: resume returned %d, not a refusal (%s)", (int)st,
         st ? err : "it carried the record over");
  EXPECT(strstr(err, "run.nc.tmp") && strstr(err, "checksum"), "a changed record: the message is: %s", err);
  char *after = slurp("rec_flip", "run.nc.tmp", &after_len);
  EXPECT(before && after && before_len == after_len && !memcmp(before, after, (size_t)before_len),
         "a changed record: the refused resume changed run.nc.tmp");
  EXPECT(access("rec_flip/run.nc.prev", F_OK) != 0 && access("rec_flip/run.nc", F_OK) != 0,
         "a changed record: the refused resume moved run.nc.tmp");
  free(before);
  free(after);

  EXPECT(system("rm -rf rec_stale && cp -r rec_base rec_stale && cp rec_other/run.nc rec_stale/run.nc.prev") == 0,
         "copying rec_base and another run's run.nc");
  EXPECT(sc_resume("rec_stale", sets, 1, &quiet, &rep, err, sizeof err) == SC_OK, "stale run.nc.prev: resume: %s", err);
  expect_like_reference("rec_ref", "rec_stale", "another run's run.nc.prev");
}

/* ---- a checkpoint changed after it was written ---- */

/* one change to the checkpoint at path (NetCDF calls, as a tool would make
 * them); 0 when it was made */
static int tamper(const char *path, int kind) {
  int ncid, v, d, c, st = nc_open(path, NC_WRITE, &ncid);
  if (st) return st;
  const size_t at = 0;
  long long x;
  double y;
  int a;
  /* a variable replaced by one of the same name over a dimension of 4800 */
  static const char *const grown[] = {"state", "mass0", "trigger_last"};
  switch (kind) {
  case 0: /* lower column.csv's recorded length by 37 bytes */
    st = nc_inq_varid(ncid, "file_bytes", &v) || nc_get_var1_longlong(ncid, v, &at, &x) ||
         (x -= 37, nc_put_var1_longlong(ncid, v, &at, &x));
    break;
  case 1:
    st = nc_inq_varid(ncid, "file_rows", &v) || nc_get_var1_longlong(ncid, v, &at, &x) ||
         (x += 1, nc_put_var1_longlong(ncid, v, &at, &x));
    break;
  case 2:
    st = nc_inq_varid(ncid, "mass0", &v) || nc_get_var1_double(ncid, v, &at, &y) ||
         (y += 1e-3, nc_put_var1_double(ncid, v, &at, &y));
    break;
  case 3:
    st = nc_inq_varid(ncid, "trigger_armed", &v) || nc_get_var1_int(ncid, v, &at, &a) ||
         (a = 1 - a, nc_put_var1_int(ncid, v, &at, &a));
    break;
  case 4: /* flip trigger_last's sign */
    st = nc_inq_varid(ncid, "trigger_last", &v) || nc_get_var1_double(ncid, v, &at, &y) ||
         (y = -y, nc_put_var1_double(ncid, v, &at, &y));
    break;
  case 5: {
    const char *name = "column.csx";
    st = nc_inq_varid(ncid, "file_name", &v) || nc_put_var1_string(ncid, v, &at, &name);
    break;
  }
  case 6:
    st = nc_get_att_double(ncid, NC_GLOBAL, "t", &y) || (y += 1e-9, nc_put_att_double(ncid, NC_GLOBAL, "t", NC_DOUBLE, 1, &y));
    break;
  case 7:
    st = nc_get_att_longlong(ncid, NC_GLOBAL, "steps", &x) ||
         (x += 1, nc_put_att_longlong(ncid, NC_GLOBAL, "steps", NC_INT64, 1, &x));
    break;
  case 8:
    st = nc_inq_varid(ncid, "state", &v) || nc_put_att_text(ncid, v, "long_name", 3, "abc");
    break;
  case 9: { /* a counter with 100 values where one is read */
    long long many[100] = {0};
    st = nc_put_att_longlong(ncid, NC_GLOBAL, "steps", NC_INT64, 100, many);
    break;
  }
  case 10:
  case 11:
  case 12: {
    const char *name = grown[kind - 10];
    char was[64];
    snprintf(was, sizeof was, "%s_was", name);
    static double zeros[4800 * 3];
    st = nc_redef(ncid) || nc_inq_varid(ncid, name, &v) || nc_rename_var(ncid, v, was) ||
         nc_def_dim(ncid, "big", 4800, &d);
    if (!st && kind == 10) {
      int dims[2];
      st = nc_inq_dimid(ncid, "component", &c) || (dims[0] = d, dims[1] = c, nc_def_var(ncid, name, NC_DOUBLE, 2, dims, &v));
    } else if (!st) {
      st = nc_def_var(ncid, name, NC_DOUBLE, 1, &d, &v);
    }
    st = st || nc_enddef(ncid) || nc_put_var_double(ncid, v, zeros);
    break;
  }
  }
  return nc_close(ncid) || st;
}

/* sc_checkpoint_read of path in a child: 0 refused with a message holding
 * words, 1 accepted, 2 refused otherwise, 3 crashed or hung */
static int read_child(const char *path, const char *words) {
  fflush(NULL);
  const pid_t pid = fork();
  if (pid == 0) {
    alarm(20);
    sc_checkpoint ck;
    char err[2048] = "";
    const int rc = sc_checkpoint_read(path, &ck, err, sizeof err);
    sc_checkpoint_free(&ck);
    _exit(rc == 0 ? 1 : strstr(err, words) ? 0 : 2);
  }
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 3;
}

/* Every field of a real checkpoint changed in turn (among them those a
 * resume trusts for cutting the tables and for the triggers), and variables
 * and attributes given other shapes. Each is refused before use three
 * times over: by the CRC-32 of the whole file; with that made to fit again,
 * by the CRC-32 over the contents; with both made to fit (the shapes),
 * by the check of each variable's shape, none read past its room. */
static void check_tampering(const char *real) {
  char cmd[600], err[2048];
  snprintf(cmd, sizeof cmd, "cp %s tamper.nc", real);
  EXPECT(system(cmd) == 0, "%s", cmd);
  EXPECT(read_child("tamper.nc", "") == 1, "the untouched checkpoint is refused");
  static const char *const what[] = {"file_bytes - 37", "file_rows + 1", "mass0 + 1e-3", "trigger_armed flipped",
                                     "trigger_last's sign", "file_name", "attribute t + 1e-9", "attribute steps + 1",
                                     "state's long_name", "steps with 100 values", "state(4800, component)",
                                     "mass0(4800)", "trigger_last(4800)"};
  /* what refuses it once both checksums fit (the first ten: nothing; they are the data's values) */
  static const char *const shape_words[] = {"attribute steps", "variable state(cell, component)",
                                            "variable mass0(species)", "variable trigger_last(root)"};
  for (int k = 0; k < (int)(sizeof what / sizeof what[0]); k++) {
    EXPECT(system(cmd) == 0, "%s", cmd);
    EXPECT(tamper("tamper.nc", k) == 0, "%s: the change could not be made", what[k]);
    int r = read_child("tamper.nc", "of the whole file does not match");
    if (r == 2) r = read_child("tamper.nc", "does not end with its CRC-32"); /* HDF5 cut the file back to its own end */
    EXPECT(r == 0, "%s: %s", what[k], r == 1 ? "accepted" : r == 3 ? "the reader crashed or hung" : "not refused for the whole file's CRC-32");
    EXPECT(sc_checkpoint_seal("tamper.nc", 0, err, sizeof err) == 0, "%s", err);
    r = read_child("tamper.nc", "over its contents does not match");
    EXPECT(r == 0, "%s, the file's CRC-32 fitted: %s", what[k],
           r == 1 ? "accepted" : r == 3 ? "the reader crashed or hung" : "not refused for the contents' CRC-32");
    if (k >= 9) {
      EXPECT(sc_checkpoint_seal("tamper.nc", 1, err, sizeof err) == 0, "%s", err);
      r = read_child("tamper.nc", shape_words[k - 9]);
      EXPECT(r == 0, "%s, both CRC-32s fitted: %s", what[k],
             r == 1 ? "accepted" : r == 3 ? "the reader crashed or hung" : "not refused for its shape");
    }
  }
}

/* Damage as a disk or a copy makes it: one bit flipped at every 5th byte,
 * and the file cut at every 97th length. All refused, before HDF5 reads a
 * byte (which crashed or hung on some such files), in one child with a time
 * limit. */
static void check_damage(const char *real) {
  long len;
  char *orig = slurp(".", real, &len);
  EXPECT(orig && len > 1000, "%s: cannot read", real);
  if (!orig) return;
  fflush(NULL);
  const pid_t pid = fork();
  if (pid == 0) {
    alarm(120);
    int accepted = 0, tried = 0;
    for (long at = 0; at < len + len / 97; at += at < len ? 5 : 1) {
      const long cut = at < len ? len : (at - len) * 97;
      FILE *f = fopen("damaged.nc", "wb");
      if (at < len) orig[at] ^= (char)(1 << (at % 8));
      fwrite(orig, 1, (size_t)cut, f);
      fclose(f);
      if (at < len) orig[at] ^= (char)(1 << (at % 8));
      sc_checkpoint ck;
      char err[2048];
      if (sc_checkpoint_read("damaged.nc", &ck, err, sizeof err) == 0) accepted++, fprintf(stderr, "accepted: %ld\n", at);
      sc_checkpoint_free(&ck);
      tried++;
    }
    printf("damaged checkpoints: %d tried, %d accepted\n", tried, accepted);
    fflush(stdout);
    _exit(accepted ? 1 : 0);
  }
  int status = 0;
  waitpid(pid, &status, 0);
  EXPECT(WIFEXITED(status) && WEXITSTATUS(status) == 0, "damaged checkpoints: %s",
         WIFEXITED(status) ? "some were accepted" : "the reader crashed or hung");
  free(orig);
}

int main(void) {
  check_crash_stages();
  check_records();
  check_method("heun");
  check_tampering("ck_heun_whole/checkpoint.nc");
  check_damage("ck_heun_whole/checkpoint.nc");
  check_method("erk");
  check_method("imex");
  return t_finish("test_checkpoint");
}
