/* segcrush fit (fit.h, docs/fit.md). The fit file and its data are read and
 * checked completely before anything is written; then cminpack's lmder
 * drives the search in the transformed parameters u, every residual vector
 * one in-process run (sc_run_collect, no files), the Jacobian's columns
 * forward differences of runs dealt to forked workers. */
#include "fit/fit.h"

#include <cminpack.h>
#include <errno.h>
#include <jansson.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "fit/fit_mpi_module.h"
#include "output/paths.h"
#include "output/plot.h"
#include "scene/scene.h"
#include "scene/ynode.h"
#include "segcrush/segcrush.h"

#define REASON_LEN 256
/* the residual of every datum of a rejected step: its chi2 exceeds any real one */
#define REJECTED_RESIDUAL 1e6

typedef struct datum {
  double t, x, z, value, sigma;
  int species, obs, cell; /* species or observable (-1: the other), cell holding z (within its column) */
  int column;             /* 2D: the column holding x */
  long kout;              /* index of the output at t */
  int line;               /* in the data file */
} datum;

typedef struct free_key {
  char key[128];
  double start, lo, hi;
  int bounded;
  const sc_ynode *mark; /* start's node: where a member's errors point */
} free_key;

typedef struct fit {
  char path[4096], scene_path[4096], data_path[4096], name[256];
  sc_ynode *tree;
  int use_observables, have_sigma;
  datum *data;
  int m;
  free_key fk[SC_FIT_MAX_FREE];
  int n;
  long max_evals;
  /* the overrides every run gets: the command line's, then the fit's own */
  const char **sets;
  size_t nsets;
  char own_sets[4][96];
  double out_dt, rtol, eta; /* eta: the relative noise of a run's values; FD steps sqrt(eta) */
  int nz, nx, nspecies, nobs;
  int writes_csv; /* the scene's output.format writes the tables (the pictures read them) */
  int jobs, quiet;
  const volatile sig_atomic_t *stop;
  const sc_fit_mpi_module *mpi; /* with mpi_size > 1: batches dealt to the ranks */
  int mpi_size, mpi_serving;    /* mpi_serving: rank 0 must end the workers' serve */
  /* the search */
  FILE *csv;
  long evals, rejected;
  int stopped; /* 1 max_evals, 2 signal */
  double best_chi2;
  double *best_p, *best_r;
  double *cur_p, *last_r; /* the last step's point and residuals */
  int have_last;
} fit;

static int fail(char *err, size_t errlen, const char *origin, int line, int col, const char *fmt, ...) {
  int o = snprintf(err, errlen, "%s:%d:%d: error: ", origin, line, col);
  if (o < 0) o = 0;
  if ((size_t)o < errlen) {
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(err + o, errlen - (size_t)o, fmt, ap);
    va_end(ap);
  }
  return 2;
}

static char *read_text(const char *path, size_t *len) {
  FILE *f = fopen(path, "rb");
  if (!f) return NULL;
  size_t cap = 4096, n = 0;
  char *buf = malloc(cap);
  while (buf) {
    const size_t got = fread(buf + n, 1, cap - n - 1, f);
    n += got;
    if (n + 1 < cap) break;
    char *nb = realloc(buf, cap *= 2);
    if (!nb) free(buf);
    buf = nb;
  }
  fclose(f);
  if (buf) buf[n] = 0, *len = n;
  return buf;
}

static int number_of(const sc_ynode *v, double *out) {
  if (!v || v->kind != SC_YSCALAR || v->quoted) return -1;
  char *end;
  errno = 0;
  *out = strtod(v->text, &end);
  return end != v->text && !*end && errno == 0 && isfinite(*out) ? 0 : -1;
}

static void dir_of(const char *path, char *dir, size_t len) {
  snprintf(dir, len, "%s", path);
  char *s = strrchr(dir, '/');
  if (s) s[1] = 0;
  else dir[0] = 0;
}

/* ---- the data file ---- */

static int split_csv(char *line, char **cols, int max) {
  int n = 0;
  line[strcspn(line, "\r\n")] = 0;
  for (char *p = line; n < max;) {
    while (*p == ' ') p++;
    cols[n++] = p;
    char *c = strchr(p, ',');
    if (!c) break;
    *c = 0;
    for (char *e = c - 1; e >= p && *e == ' '; e--) *e = 0;
    p = c + 1;
  }
  if (n) for (char *e = cols[n - 1] + strlen(cols[n - 1]) - 1; e >= cols[n - 1] && *e == ' '; e--) *e = 0;
  return n;
}

static int read_data(fit *F, const sc_scene *scene, const sc_ynode *mark, char *err, size_t errlen) {
  FILE *f = fopen(F->data_path, "r");
  if (!f)
    return fail(err, errlen, F->path, mark->line, mark->col, "cannot read the data file '%s': %s", F->data_path,
                strerror(errno));
  char line[4096];
  char *cols[16];
  /* sigma last (optional), x next to last (2D profiles only) */
  const char *want_obs[] = {"t", "observable", "value", "sigma"}, *want_prof[] = {"t", "z", "species", "value", "x", "sigma"};
  const char *const *want = F->use_observables ? want_obs : want_prof;
  const int nwant = F->use_observables ? 4 : 6;
  int at[6] = {-1, -1, -1, -1, -1, -1};
  const sc_config *cfg = sc_scene_config(scene);
  const int two_d = cfg->nx > 1;
  const char *columns = F->use_observables ? "t, observable, value[, sigma]"
                        : two_d            ? "t, x, z, species, value[, sigma]"
                                           : "t, z, species, value[, sigma]";
  int rc = 0, lineno = 1, cap = 0;
  int got;
  while ((got = fgets(line, sizeof line, f) != NULL) && line[0] == '#') lineno++; /* # comments above the header */
  if (!got) {
    fclose(f);
    return fail(err, errlen, F->data_path, 1, 1, "the data file is empty; its first line names the columns %s", columns);
  }
  const int nh = split_csv(line, cols, 16);
  for (int c = 0; c < nh; c++) {
    int w = 0;
    while (w < nwant && strcmp(cols[c], want[w])) w++;
    if (w == nwant || at[w] >= 0) {
      fclose(f);
      return fail(err, errlen, F->data_path, lineno, (int)(cols[c] - line) + 1,
                  "column '%s' is %s; allowed columns: %s", cols[c], w == nwant ? "not known" : "given twice", columns);
    }
    if (!F->use_observables && w == 4 && !two_d) {
      fclose(f);
      return fail(err, errlen, F->data_path, lineno, (int)(cols[c] - line) + 1,
                  "an x column, but the scene has one column (grid.nx: 1); the columns are %s", columns);
    }
    at[w] = c;
  }
  for (int w = 0; w < nwant - 1; w++)
    if (at[w] < 0 && (F->use_observables || w != 4 || two_d)) {
      fclose(f);
      if (w == 4)
        return fail(err, errlen, F->data_path, lineno, 1,
                    "the column 'x' is missing: the scene is 2D (grid.nx: %d), so each datum names the column holding "
                    "it by x in [0, lx = %.17g] (columns: %s)", cfg->nx, cfg->lx, columns);
      return fail(err, errlen, F->data_path, lineno, 1, "the column '%s' is missing (columns: %s)", want[w], columns);
    }
  F->have_sigma = at[nwant - 1] >= 0;
  while (!rc && fgets(line, sizeof line, f)) {
    lineno++;
    const int nc = split_csv(line, cols, 16);
    if ((nc == 1 && !cols[0][0]) || cols[0][0] == '#') continue; /* blank lines and # comments */
    if (nc != nh) {
      rc = fail(err, errlen, F->data_path, lineno, 1, "%d fields; the header names %d", nc, nh);
      break;
    }
    if (F->m == cap) {
      cap = cap ? 2 * cap : 64;
      datum *nd = realloc(F->data, (size_t)cap * sizeof *nd);
      if (!nd) {
        rc = fail(err, errlen, F->data_path, lineno, 1, "out of memory");
        break;
      }
      F->data = nd;
    }
    datum *d = &F->data[F->m];
    *d = (datum){.species = -1, .obs = -1, .sigma = 1, .line = lineno};
    for (int w = 0; w < nwant && !rc; w++) {
      if (at[w] < 0) continue;
      const char *s = cols[at[w]];
      const int col = (int)(s - line) + 1;
      const int is_name = F->use_observables ? w == 1 : w == 2;
      if (is_name) {
        if (F->use_observables) {
          for (int q = 0; q < F->nobs && d->obs < 0; q++)
            if (!strcmp(s, sc_scene_observable_name(scene, q))) d->obs = q;
          if (d->obs < 0)
            rc = fail(err, errlen, F->data_path, lineno, col, "'%s' is not one of the scene's observables (observe:)", s);
        } else {
          for (int k = 0; k < F->nspecies && d->species < 0; k++)
            if (!strcmp(s, sc_scene_species_name(scene, k))) d->species = k;
          if (d->species < 0) rc = fail(err, errlen, F->data_path, lineno, col, "'%s' is not a species of the scene", s);
        }
        continue;
      }
      char *end;
      errno = 0;
      const double v = strtod(s, &end);
      if (end == s || *end || errno || !isfinite(v)) {
        rc = fail(err, errlen, F->data_path, lineno, col, "'%s' is not a number (column %s)", s, want[w]);
        break;
      }
      const char *wn = want[w];
      if (!strcmp(wn, "t")) d->t = v;
      else if (!strcmp(wn, "z")) d->z = v;
      else if (!strcmp(wn, "x")) d->x = v;
      else if (!strcmp(wn, "value")) d->value = v;
      else d->sigma = v;
      if (!strcmp(wn, "t") && v < 0) rc = fail(err, errlen, F->data_path, lineno, col, "t = %s is negative", s);
      if (!strcmp(wn, "z") && (v < 0 || v > 1))
        rc = fail(err, errlen, F->data_path, lineno, col, "z = %s is outside the column [0, 1]", s);
      if (!strcmp(wn, "x") && (v < 0 || v > cfg->lx))
        rc = fail(err, errlen, F->data_path, lineno, col, "x = %s is outside the box [0, lx = %.17g]", s, cfg->lx);
      if (!strcmp(wn, "sigma") && !(v > 0)) rc = fail(err, errlen, F->data_path, lineno, col, "sigma must be > 0");
    }
    /* the cell holding (x, z): [i, i + 1) / nz, the top cell holding z = 1; columns likewise over [0, lx] */
    if (!rc && !F->use_observables) d->cell = d->z >= 1 ? cfg->nz - 1 : (int)floor(d->z * cfg->nz);
    if (!rc && !F->use_observables && two_d) {
      const int j = (int)floor(d->x / cfg->lx * cfg->nx);
      d->column = j < cfg->nx ? j : cfg->nx - 1;
    }
    if (!rc) F->m++;
  }
  fclose(f);
  if (!rc && F->m == 0) rc = fail(err, errlen, F->data_path, lineno, 1, "the data file has no rows");
  return rc;
}

/* The outputs the runs need: output_dt such that every data time is a
 * whole multiple k dt (the scheduler's output times are exactly k * dt), and
 * t_end the last data time. */
static int data_times(fit *F, const sc_scene *scene, char *err, size_t errlen) {
  const sc_config *cfg = sc_scene_config(scene);
  double tmax = 0, gap = HUGE_VAL;
  for (int i = 0; i < F->m; i++) {
    tmax = fmax(tmax, F->data[i].t);
    if (F->data[i].t > 0) gap = fmin(gap, F->data[i].t);
    for (int j = 0; j < i; j++) {
      const double g = fabs(F->data[i].t - F->data[j].t);
      if (g > 1e-12 * fmax(1, tmax)) gap = fmin(gap, g);
    }
  }
  if (!(tmax > 0)) return fail(err, errlen, F->data_path, F->data[0].line, 1, "every data time is 0: nothing to fit");
  const double cand[2] = {cfg->output_dt, gap};
  for (int c = 0; c < 2; c++) {
    const double h = cand[c];
    int ok = 1;
    for (int i = 0; i < F->m && ok; i++) ok = F->data[i].t == 0 || sc_is_multiple(F->data[i].t, h);
    if (!ok && c == 1) {
      for (int i = 0; i < F->m; i++)
        if (!(F->data[i].t == 0 || sc_is_multiple(F->data[i].t, h)))
          return fail(err, errlen, F->data_path, F->data[i].line, 1,
                      "t = %.17g is not a whole multiple of the data's smallest time step %.17g: the model is taken "
                      "at exact output times k dt, so the data times must lie on one grid",
                      F->data[i].t, h);
    }
    if (ok) {
      F->out_dt = h;
      break;
    }
  }
  for (int i = 0; i < F->m; i++) F->data[i].kout = (long)nearbyint(F->data[i].t / F->out_dt);
  snprintf(F->own_sets[0], sizeof F->own_sets[0], "time.output_dt=%.17g", F->out_dt);
  snprintf(F->own_sets[1], sizeof F->own_sets[1], "time.t_end=%.17g",
           (double)nearbyint(tmax / F->out_dt) * F->out_dt);
  return 0;
}

/* The solver's tolerance for the fit and the noise of a run's values.
 * Adaptive methods: rtol = min(the scene's, 1e-3 sigma_min / max|value|),
 * atol = 1e-3 rtol, so the integration error stays three decades below the
 * smallest sigma; heun's fixed step has only round-off (1e-13). */
static void tolerances(fit *F, const sc_scene *scene) {
  const sc_config *cfg = sc_scene_config(scene);
  double smin = HUGE_VAL, vmax = 0;
  for (int i = 0; i < F->m; i++) smin = fmin(smin, F->data[i].sigma), vmax = fmax(vmax, fabs(F->data[i].value));
  if (!F->have_sigma) smin = 1e-2 * vmax; /* without sigma: 1 % of the largest value */
  if (vmax == 0) vmax = 1;
  if (cfg->method == SC_METHOD_HEUN) {
    F->rtol = cfg->rtol;
    F->eta = 1e-13;
    return;
  }
  F->rtol = fmax(1e-11, fmin(cfg->rtol, 1e-3 * smin / vmax));
  F->eta = F->rtol;
  snprintf(F->own_sets[2], sizeof F->own_sets[2], "solver.rtol=%.17g", F->rtol);
  snprintf(F->own_sets[3], sizeof F->own_sets[3], "solver.atol=%.17g", fmin(cfg->atol, 1e-3 * F->rtol));
}

/* ---- parameters and their transformation ---- */

static double to_p(const free_key *k, double u) {
  return k->bounded ? k->lo + (k->hi - k->lo) * (1 + sin(u)) / 2 : u;
}

static double to_u(const free_key *k, double p) {
  if (!k->bounded) return p;
  const double s = 2 * (p - k->lo) / (k->hi - k->lo) - 1;
  return asin(fmax(-1, fmin(1, s)));
}

/* the scale of u for the difference step: an angle for a bounded key */
static double u_scale(const free_key *k, double u) {
  return k->bounded ? 1 : fmax(fabs(u), fabs(k->start) > 0 ? fabs(k->start) : 1);
}

/* ---- one run ---- */

typedef struct eval_out {
  int ok;
  char reason[REASON_LEN];
} eval_out;

static void reject(double *r, int m, eval_out *o, const char *what) {
  for (int i = 0; i < m; i++) r[i] = REJECTED_RESIDUAL;
  o->ok = 0;
  snprintf(o->reason, sizeof o->reason, "%s", what);
  for (char *c = o->reason; *c; c++)
    if (*c == '\n' || *c == '"') *c = ' ';
}

/* The scene at parameters p (the fit's overrides with the marks of the fit
 * file's start values), with extra --set overrides. */
static sc_status load_at(const fit *F, const double *p, const char *const *extra, size_t nextra, sc_scene **scene, char *err,
                         size_t errlen) {
  sc_scene_override ov[SC_FIT_MAX_FREE];
  sc_ynode *vals[SC_FIT_MAX_FREE] = {0};
  sc_status st = SC_OK;
  for (int j = 0; j < F->n && st == SC_OK; j++) {
    char text[64];
    snprintf(text, sizeof text, "%.17g", p[j]);
    vals[j] = sc_ynode_new_scalar(text, F->path, F->fk[j].mark->line, F->fk[j].mark->col);
    if (!vals[j]) st = SC_ERR_RUN;
    ov[j] = (sc_scene_override){.key = F->fk[j].key, .value = vals[j], .key_line = F->fk[j].mark->line,
                                .key_col = F->fk[j].mark->col};
  }
  const char **sets = malloc((F->nsets + nextra + 1) * sizeof *sets);
  if (!sets) st = SC_ERR_RUN;
  if (st == SC_OK) {
    memcpy(sets, F->sets, F->nsets * sizeof *sets);
    size_t ns = F->nsets;
    for (size_t e = 0; e < nextra; e++) sets[ns++] = extra[e];
    st = sc_scene_load_with(F->scene_path, sets, ns, ov, (size_t)F->n, scene, err, errlen);
    if (st == SC_OK) st = sc_scene_resolve_dt(*scene, err, errlen);
    if (st != SC_OK) sc_scene_free(scene);
  }
  if (st == SC_ERR_RUN && !err[0]) snprintf(err, errlen, "out of memory");
  free(sets);
  for (int j = 0; j < F->n; j++) sc_ynode_free(vals[j]);
  return st;
}

/* Residuals (model - value) / sigma at p; a scene the parameters make
 * invalid or a run that fails is a rejected step (o->ok 0, its reason). */
static void evaluate(const fit *F, const double *p, double *r, eval_out *o) {
  char err[2048] = "";
  sc_scene *scene = NULL;
  *o = (eval_out){.ok = 1};
  if (load_at(F, p, NULL, 0, &scene, err, sizeof err) != SC_OK) {
    reject(r, F->m, o, err);
    return;
  }
  sc_results *res = NULL;
  sc_run_report rep;
  const sc_run_options opt = {.quiet = 1};
  const sc_status st = sc_run_collect(scene, &opt, 0, &res, &rep, err, sizeof err);
  if (st != SC_OK) {
    reject(r, F->m, o, err[0] ? err : rep.reason);
  } else {
    const long nout = sc_results_outputs(res);
    const double *times = sc_results_times(res), *phi = sc_results_phi(res), *obs = sc_results_observables(res),
                 *field = sc_results_field(res);
    for (int i = 0; i < F->m && o->ok; i++) {
      const datum *d = &F->data[i];
      /* the output at the data time exactly: the scheduler's k dt */
      if (d->kout >= nout || times[d->kout] != (double)d->kout * F->out_dt) {
        char why[160];
        snprintf(why, sizeof why, "no output at t = %.17g (data line %d)", d->t, d->line);
        reject(r, F->m, o, why);
        break;
      }
      double model;
      if (F->use_observables) model = obs[d->kout * F->nobs + d->obs];
      else if (F->nx > 1)
        model = field[(((size_t)d->kout * F->nx + (size_t)d->column) * F->nz + (size_t)d->cell) * F->nspecies + (size_t)d->species];
      else model = phi[((size_t)d->kout * F->nz + (size_t)d->cell) * F->nspecies + (size_t)d->species];
      r[i] = (model - d->value) / d->sigma;
    }
  }
  sc_results_free(&res);
  sc_scene_free(&scene);
}

/* ---- many runs: dealt to forked workers ---- */

static int write_full(int fd, const void *buf, size_t len) {
  const char *p = buf;
  while (len) {
    const ssize_t w = write(fd, p, len);
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) return -1;
    p += w, len -= (size_t)w;
  }
  return 0;
}

static int read_full(int fd, void *buf, size_t len) {
  char *p = buf;
  while (len) {
    const ssize_t r = read(fd, p, len);
    if (r < 0 && errno == EINTR) continue;
    if (r <= 0) return -1;
    p += r, len -= (size_t)r;
  }
  return 0;
}

/* evaluate() as the MPI dealer calls it (fit_mpi_module.h) */
static void run_one(void *ctx, const double *p, double *r, void *o) { evaluate(ctx, p, r, o); }

/* Runs P[j*n ..] for j < k into R[j*m ..], worker w taking j = w, w + jobs,
 * ... (under mpirun rank j mod size); each run is the same computation
 * wherever it happens, so the result does not depend on jobs or ranks. */
static void evaluate_many(const fit *F, const double *P, int k, double *R, eval_out *O) {
  if (F->mpi_serving) {
    /* under mpirun: point j on rank j mod size (fit_mpi.c); an MPI failure leaves them all to this rank */
    if (F->mpi->batch((void *)F, run_one, k, P, F->n, R, F->m, O, sizeof *O, F->mpi_size))
      for (int j = 0; j < k; j++) evaluate(F, P + (size_t)j * F->n, R + (size_t)j * F->m, O + j);
    return;
  }
  const int jobs = F->jobs < k ? F->jobs : k;
  if (jobs <= 1) {
    for (int j = 0; j < k; j++) evaluate(F, P + (size_t)j * F->n, R + (size_t)j * F->m, O + j);
    return;
  }
  int fds[64];
  pid_t pids[64];
  int started = 0;
  fflush(NULL);
  for (int w = 0; w < jobs && w < 64; w++) {
    int pp[2];
    if (pipe(pp)) break;
    const pid_t pid = fork();
    if (pid < 0) {
      close(pp[0]), close(pp[1]);
      break;
    }
    if (pid == 0) {
      close(pp[0]);
      double *r = malloc((size_t)F->m * sizeof *r);
      int bad = !r;
      for (int j = w; j < k && !bad; j += jobs) {
        eval_out o;
        evaluate(F, P + (size_t)j * F->n, r, &o);
        bad = write_full(pp[1], &j, sizeof j) || write_full(pp[1], &o, sizeof o) ||
              write_full(pp[1], r, (size_t)F->m * sizeof *r);
      }
      _exit(bad);
    }
    close(pp[1]);
    fds[started] = pp[0], pids[started] = pid, started++;
  }
  char *done = calloc((size_t)k, 1);
  for (int w = 0; w < started; w++) {
    int j;
    while (read_full(fds[w], &j, sizeof j) == 0 && j >= 0 && j < k) {
      if (read_full(fds[w], O + j, sizeof *O) || read_full(fds[w], R + (size_t)j * F->m, (size_t)F->m * sizeof *R)) break;
      if (done) done[j] = 1;
    }
    close(fds[w]);
    waitpid(pids[w], NULL, 0);
  }
  /* what a worker that could not start or died left: here */
  for (int j = 0; j < k; j++)
    if (!done || !done[j]) evaluate(F, P + (size_t)j * F->n, R + (size_t)j * F->m, O + j);
  free(done);
}

/* ---- the search ---- */

static double chi2_of(const double *r, int m) {
  double s = 0;
  for (int i = 0; i < m; i++) s += r[i] * r[i];
  return s;
}

static void log_eval(fit *F, const char *kind, const double *p, const double *r, const eval_out *o) {
  F->evals++;
  const double c2 = chi2_of(r, F->m);
  if (o->ok && c2 < F->best_chi2) {
    F->best_chi2 = c2;
    memcpy(F->best_p, p, (size_t)F->n * sizeof *p);
    memcpy(F->best_r, r, (size_t)F->m * sizeof *r);
  }
  if (!o->ok) F->rejected++;
  if (!F->csv) return;
  fprintf(F->csv, "%ld,%s", F->evals, kind);
  for (int j = 0; j < F->n; j++) fprintf(F->csv, ",%.17g", p[j]);
  if (o->ok) fprintf(F->csv, ",%.17g,\n", c2);
  else fprintf(F->csv, ",,\"%s\"\n", o->reason);
  fflush(F->csv);
}

static int should_stop(fit *F, long next) {
  /* a signal stops after the current evaluation, once there is a best to write */
  if (F->stop && *F->stop && F->evals > 0) F->stopped = 2;
  else if (F->evals + next > F->max_evals) F->stopped = 1;
  return F->stopped != 0;
}

static int lm_fcn(void *p, int m, int n, const double *u, double *fvec, double *fjac, int ldfjac, int iflag) {
  fit *F = p;
  if (iflag == 0) return 0;
  if (iflag == 1) {
    if (should_stop(F, 1)) return -1;
    double pn[SC_FIT_MAX_FREE];
    for (int j = 0; j < n; j++) pn[j] = to_p(&F->fk[j], u[j]);
    /* MINPACK asks again for the same point while it shrinks a trust
     * region the Gauss-Newton step already lies within: the run is not
     * repeated (and not counted) */
    if (F->have_last && !memcmp(pn, F->cur_p, (size_t)n * sizeof *pn)) {
      memcpy(fvec, F->last_r, (size_t)m * sizeof *fvec);
      return 0;
    }
    memcpy(F->cur_p, pn, (size_t)n * sizeof *pn);
    eval_out o;
    evaluate(F, F->cur_p, fvec, &o);
    memcpy(F->last_r, fvec, (size_t)m * sizeof *fvec);
    F->have_last = 1;
    log_eval(F, "step", F->cur_p, fvec, &o);
    if (!F->quiet)
      fprintf(stderr, "segcrush: fit: evaluation %ld: chi2 = %.6g%s\n", F->evals, chi2_of(fvec, m), o.ok ? "" : " (rejected)");
    return 0;
  }
  if (should_stop(F, n)) return -1;
  /* forward differences in u, step sqrt(eta) times u's scale */
  double *P = calloc((size_t)n * n, sizeof *P), *R = malloc((size_t)n * m * sizeof *R), *h = malloc((size_t)n * sizeof *h);
  eval_out *O = malloc((size_t)n * sizeof *O);
  if (!P || !R || !h || !O) {
    free(P), free(R), free(h), free(O);
    return -1;
  }
  for (int j = 0; j < n; j++) {
    h[j] = sqrt(F->eta) * u_scale(&F->fk[j], u[j]);
    for (int q = 0; q < n; q++) P[j * n + q] = to_p(&F->fk[q], u[q] + (q == j ? h[j] : 0));
  }
  evaluate_many(F, P, n, R, O);
  for (int j = 0; j < n; j++) {
    log_eval(F, "jacobian", P + j * n, R + (size_t)j * m, O + j);
    double hj = h[j];
    if (!O[j].ok) {
      /* the forward step left the valid scenes (e.g. |B| > 1): the backward
       * difference instead, here (the same whatever jobs) */
      for (int q = 0; q < n; q++) P[j * n + q] = to_p(&F->fk[q], u[q] - (q == j ? h[j] : 0));
      evaluate(F, P + j * n, R + (size_t)j * m, O + j);
      log_eval(F, "jacobian", P + j * n, R + (size_t)j * m, O + j);
      hj = -h[j];
    }
    for (int i = 0; i < m; i++) fjac[j * ldfjac + i] = O[j].ok ? (R[(size_t)j * m + i] - fvec[i]) / hj : 0;
  }
  free(P), free(R), free(h), free(O);
  return 0;
}

/* ---- the answer: covariance at the best parameters ---- */

/* Inverts the symmetric positive matrix a (k x k, unit diagonal after
 * scaling) by Gauss-Jordan with partial pivoting; returns the reciprocal
 * 1-norm condition number (0 when singular). */
static double invert(double *a, int k) {
  double norm = 0;
  for (int i = 0; i < k; i++) {
    double s = 0;
    for (int j = 0; j < k; j++) s += fabs(a[i * k + j]);
    norm = fmax(norm, s);
  }
  double *b = calloc((size_t)k * k, sizeof *b);
  if (!b) return 0;
  for (int i = 0; i < k; i++) b[i * k + i] = 1;
  for (int c = 0; c < k; c++) {
    int piv = c;
    for (int r = c + 1; r < k; r++)
      if (fabs(a[r * k + c]) > fabs(a[piv * k + c])) piv = r;
    if (fabs(a[piv * k + c]) < 1e-300) {
      free(b);
      return 0;
    }
    for (int j = 0; j < k; j++) {
      double t = a[c * k + j];
      a[c * k + j] = a[piv * k + j], a[piv * k + j] = t;
      t = b[c * k + j], b[c * k + j] = b[piv * k + j], b[piv * k + j] = t;
    }
    const double d = a[c * k + c];
    for (int j = 0; j < k; j++) a[c * k + j] /= d, b[c * k + j] /= d;
    for (int r = 0; r < k; r++) {
      if (r == c) continue;
      const double f = a[r * k + c];
      for (int j = 0; j < k; j++) a[r * k + j] -= f * a[c * k + j], b[r * k + j] -= f * b[c * k + j];
    }
  }
  double inorm = 0;
  for (int i = 0; i < k; i++) {
    double s = 0;
    for (int j = 0; j < k; j++) s += fabs(b[i * k + j]);
    inorm = fmax(inorm, s);
  }
  memcpy(a, b, (size_t)k * k * sizeof *a);
  free(b);
  return 1 / (norm * inorm);
}

/* A bound is reached when p is within 1e-4 of the range from it. */
static int at_bound_of(const free_key *k, double p) {
  return k->bounded && (p - k->lo <= 1e-4 * (k->hi - k->lo) || k->hi - p <= 1e-4 * (k->hi - k->lo));
}

static void covariance(fit *F, sc_fit_result *res) {
  const int n = F->n, m = F->m;
  int idx[SC_FIT_MAX_FREE], k = 0;
  for (int j = 0; j < n; j++) {
    res->value[j] = F->best_p[j];
    res->stderr_[j] = NAN;
    res->at_bound[j] = at_bound_of(&F->fk[j], F->best_p[j]);
    res->determined[j] = !res->at_bound[j];
    for (int q = 0; q < n; q++) res->correlation[j][q] = j == q ? 1 : NAN;
    if (!res->at_bound[j]) idx[k++] = j;
  }
  if (!k || !isfinite(F->best_chi2)) return;
  /* the Jacobian in p itself (not u: dp/du vanishes at a bound), one-sided
   * into the range */
  double *P = NULL, *R = NULL, *J = NULL, *A = NULL, h[SC_FIT_MAX_FREE];
  eval_out *O = NULL;
  P = calloc((size_t)k * n, sizeof *P), R = malloc((size_t)k * m * sizeof *R), J = malloc((size_t)k * m * sizeof *J);
  O = malloc((size_t)k * sizeof *O), A = malloc((size_t)k * k * sizeof *A);
  if (!P || !R || !J || !O || !A) goto out;
  for (int a = 0; a < k; a++) {
    const free_key *fk = &F->fk[idx[a]];
    const double pj = F->best_p[idx[a]];
    h[a] = sqrt(F->eta) * (fk->bounded ? (fk->hi - fk->lo) / 2 : fmax(fabs(pj), fabs(fk->start) > 0 ? fabs(fk->start) : 1));
    if (fk->bounded && pj + h[a] > fk->hi) h[a] = -h[a];
    memcpy(P + a * n, F->best_p, (size_t)n * sizeof *P);
    P[a * n + idx[a]] += h[a];
  }
  evaluate_many(F, P, k, R, O);
  for (int a = 0; a < k; a++) {
    log_eval(F, "covariance", P + a * n, R + (size_t)a * m, O + a);
    for (int i = 0; i < m; i++) J[(size_t)a * m + i] = O[a].ok ? (R[(size_t)a * m + i] - F->best_r[i]) / h[a] : 0;
  }
  const double scale = F->have_sigma ? 1 : (res->dof > 0 ? F->best_chi2 / (double)res->dof : NAN);
  double d[SC_FIT_MAX_FREE];
  for (int a = 0; a < k; a++) {
    double s = 0;
    for (int i = 0; i < m; i++) s += J[(size_t)a * m + i] * J[(size_t)a * m + i];
    d[a] = s > 0 ? 1 / sqrt(s) : 0;
  }
  for (int a = 0; a < k; a++)
    for (int b = 0; b < k; b++) {
      double s = 0;
      for (int i = 0; i < m; i++) s += J[(size_t)a * m + i] * J[(size_t)b * m + i];
      A[a * k + b] = s * d[a] * d[b];
    }
  int zero = 0;
  for (int a = 0; a < k; a++)
    if (d[a] == 0) zero = 1, res->determined[idx[a]] = 0;
  const double rcond = zero ? 0 : invert(A, k);
  /* near-singular: the scaled J^T J's condition number beyond 1e10 (its
   * inverse's entries then carry FD noise, not information) */
  res->singular = rcond < 1e-10;
  if (res->singular) {
    for (int a = 0; a < k; a++) res->determined[idx[a]] = 0;
    goto out;
  }
  for (int a = 0; a < k; a++) res->stderr_[idx[a]] = sqrt(A[a * k + a] * scale) * d[a];
  for (int a = 0; a < k; a++)
    for (int b = 0; b < k; b++) {
      const double c = A[a * k + b] / sqrt(A[a * k + a] * A[b * k + b]);
      res->correlation[idx[a]][idx[b]] = c;
      if (a != b && fabs(c) > 0.99) res->determined[idx[a]] = 0;
    }
out:
  free(P), free(R), free(J), free(O), free(A);
}

/* ---- the fit file ---- */

static int read_fit_file(fit *F, const sc_fit_options *o, const sc_ynode **data_mark, char *err, size_t errlen) {
  size_t len = 0;
  char *text = read_text(F->path, &len);
  if (!text) return fail(err, errlen, F->path, 1, 1, "cannot read the fit file: %s", strerror(errno));
  F->tree = sc_ynode_parse(text, len, F->path, err, errlen);
  free(text);
  if (!F->tree) return 2;
  const sc_ynode *t = F->tree;
  if (t->kind != SC_YMAP) return fail(err, errlen, F->path, t->line, t->col, "a fit file is a mapping (scene:, data:, free:, options:)");
  char dir[4096];
  dir_of(F->path, dir, sizeof dir);
  const sc_ynode *scene = NULL, *data = NULL, *obs = NULL, *freek = NULL, *opts = NULL;
  for (size_t i = 0; i < t->len; i++) {
    const char *k = t->keys[i];
    const sc_ynode *v = t->items[i];
    if (!strcmp(k, "scene")) scene = v;
    else if (!strcmp(k, "data")) data = v;
    else if (!strcmp(k, "observables")) obs = v;
    else if (!strcmp(k, "free")) freek = v;
    else if (!strcmp(k, "options")) opts = v;
    else if (!strcmp(k, "name")) {
      if (v->kind != SC_YSCALAR) return fail(err, errlen, F->path, v->line, v->col, "name is a string");
      snprintf(F->name, sizeof F->name, "%s", v->text);
    } else
      return fail(err, errlen, F->path, t->key_line[i], t->key_col[i],
                  "unknown key '%s'; allowed: name, scene, data, observables, free, options", k);
  }
  if (!scene || scene->kind != SC_YSCALAR)
    return fail(err, errlen, F->path, scene ? scene->line : 1, scene ? scene->col : 1, "scene: names the scene file (relative to the fit file)");
  snprintf(F->scene_path, sizeof F->scene_path, "%s%s", scene->text[0] == '/' ? "" : dir, scene->text);
  if (!!data == !!obs)
    return fail(err, errlen, F->path, t->line, t->col, "give exactly one of data: (a profile file: t, z, species, value[, sigma]) "
                "and observables: (t, observable, value[, sigma])");
  const sc_ynode *dn = data ? data : obs;
  if (dn->kind != SC_YSCALAR) return fail(err, errlen, F->path, dn->line, dn->col, "%s names a CSV file", data ? "data" : "observables");
  F->use_observables = !data;
  *data_mark = dn;
  snprintf(F->data_path, sizeof F->data_path, "%s%s", dn->text[0] == '/' ? "" : dir, dn->text);
  if (!freek || freek->kind != SC_YMAP || freek->len == 0)
    return fail(err, errlen, F->path, freek ? freek->line : t->line, freek ? freek->col : t->col,
                "free: maps each fitted scene key to {start, min, max}");
  if (freek->len > SC_FIT_MAX_FREE)
    return fail(err, errlen, F->path, freek->line, freek->col, "%zu free keys; at most %d", freek->len, SC_FIT_MAX_FREE);
  for (size_t i = 0; i < freek->len; i++) {
    free_key *k = &F->fk[F->n];
    const sc_ynode *v = freek->items[i];
    const int kl = freek->key_line[i], kc = freek->key_col[i];
    if (strlen(freek->keys[i]) >= sizeof k->key) return fail(err, errlen, F->path, kl, kc, "key too long");
    snprintf(k->key, sizeof k->key, "%s", freek->keys[i]);
    for (int j = 0; j < F->n; j++)
      if (!strcmp(F->fk[j].key, k->key)) return fail(err, errlen, F->path, kl, kc, "'%s' is free twice", k->key);
    if (v->kind != SC_YMAP) return fail(err, errlen, F->path, v->line, v->col, "%s: {start: S, min: A, max: B}", k->key);
    const sc_ynode *s = sc_ynode_get(v, "start"), *lo = sc_ynode_get(v, "min"), *hi = sc_ynode_get(v, "max");
    for (size_t q = 0; q < v->len; q++)
      if (strcmp(v->keys[q], "start") && strcmp(v->keys[q], "min") && strcmp(v->keys[q], "max"))
        return fail(err, errlen, F->path, v->key_line[q], v->key_col[q], "unknown key '%s'; allowed: start, min, max", v->keys[q]);
    if (!s || number_of(s, &k->start))
      return fail(err, errlen, F->path, s ? s->line : v->line, s ? s->col : v->col, "%s needs a numeric start", k->key);
    if (!!lo != !!hi)
      return fail(err, errlen, F->path, v->line, v->col, "%s: give both min and max (a bounded key) or neither", k->key);
    k->mark = s;
    if (lo) {
      if (number_of(lo, &k->lo)) return fail(err, errlen, F->path, lo->line, lo->col, "min is a number");
      if (number_of(hi, &k->hi)) return fail(err, errlen, F->path, hi->line, hi->col, "max is a number");
      if (!(k->lo < k->hi)) return fail(err, errlen, F->path, hi->line, hi->col, "max must exceed min");
      if (k->start < k->lo || k->start > k->hi)
        return fail(err, errlen, F->path, s->line, s->col, "start %s is outside [min, max] = [%.17g, %.17g]", s->text, k->lo, k->hi);
      k->bounded = 1;
    }
    F->n++;
  }
  F->max_evals = 200;
  if (opts) {
    if (opts->kind != SC_YMAP) return fail(err, errlen, F->path, opts->line, opts->col, "options: {max_evals: N, method: lm}");
    for (size_t q = 0; q < opts->len; q++) {
      const sc_ynode *v = opts->items[q];
      double x;
      if (!strcmp(opts->keys[q], "max_evals")) {
        if (number_of(v, &x) || x < 1 || x != floor(x) || x > 1e9)
          return fail(err, errlen, F->path, v->line, v->col, "max_evals is a whole number >= 1");
        F->max_evals = (long)x;
      } else if (!strcmp(opts->keys[q], "method")) {
        if (v->kind != SC_YSCALAR || strcmp(v->text, "lm"))
          return fail(err, errlen, F->path, v->line, v->col, "method '%s' is not known; allowed: lm (MINPACK's Levenberg-Marquardt)",
                      v->kind == SC_YSCALAR ? v->text : "?");
      } else
        return fail(err, errlen, F->path, opts->key_line[q], opts->key_col[q], "unknown option '%s'; allowed: max_evals, method",
                    opts->keys[q]);
    }
  }
  if (!F->name[0]) {
    const char *b = strrchr(F->path, '/');
    snprintf(F->name, sizeof F->name, "%.255s", b ? b + 1 : F->path);
    char *dot = strrchr(F->name, '.');
    if (dot && dot != F->name) *dot = 0;
  }
  F->sets = NULL;
  (void)o;
  return 0;
}

/* ---- outputs ---- */

static int write_json(const fit *F, const sc_fit_result *res, const char *dir, char *err, size_t errlen) {
  json_t *root = json_object(), *params = json_object(), *names = json_array(), *mat = json_array(), *flags = json_array();
  for (int j = 0; j < F->n; j++) {
    json_t *pj = json_object();
    json_object_set_new(pj, "value", json_real(res->value[j]));
    json_object_set_new(pj, "stderr", isfinite(res->stderr_[j]) && res->determined[j] ? json_real(res->stderr_[j]) : json_null());
    json_object_set_new(pj, "at_bound", json_boolean(res->at_bound[j]));
    json_object_set_new(pj, "determined", json_boolean(res->determined[j]));
    json_object_set_new(params, F->fk[j].key, pj);
    json_array_append_new(names, json_string(F->fk[j].key));
    json_t *row = json_array();
    for (int q = 0; q < F->n; q++)
      json_array_append_new(row, isfinite(res->correlation[j][q]) ? json_real(res->correlation[j][q]) : json_null());
    json_array_append_new(mat, row);
    for (int q = j + 1; q < F->n; q++)
      if (fabs(res->correlation[j][q]) > 0.99) {
        char msg[400];
        snprintf(msg, sizeof msg, "%s and %s: |correlation| > 0.99: the data determine a combination, not each", F->fk[j].key,
                 F->fk[q].key);
        json_array_append_new(flags, json_string(msg));
      }
  }
  if (res->singular) json_array_append_new(flags, json_string("J^T J is near-singular (condition number > 1e10): the free keys are not all determined by the data"));
  for (int j = 0; j < F->n; j++)
    if (res->at_bound[j]) {
      char msg[300];
      snprintf(msg, sizeof msg, "%s is at its bound: no standard error (held fixed in the covariance)", F->fk[j].key);
      json_array_append_new(flags, json_string(msg));
    }
  if (res->status == SC_FIT_INTERRUPTED)
    json_array_append_new(flags, json_string("interrupted before the covariance: no standard errors or correlations"));
  static const char *status_names[] = {"converged", "max_evals", "failed", "interrupted"};
  json_object_set_new(root, "parameters", params);
  json_object_set_new(root, "correlation", json_pack("{s:o,s:o}", "names", names, "matrix", mat));
  json_object_set_new(root, "flags", flags);
  json_object_set_new(root, "chi2", json_real(res->chi2));
  json_object_set_new(root, "dof", json_integer(res->dof));
  json_object_set_new(root, "chi2_dof", res->dof > 0 ? json_real(res->chi2 / (double)res->dof) : json_null());
  json_object_set_new(root, "sigma", json_string(F->have_sigma ? "given by the data" : "none: standard errors scaled by chi2/dof"));
  json_object_set_new(root, "evaluations", json_integer(res->evaluations));
  json_object_set_new(root, "rejected", json_integer(res->rejected));
  json_object_set_new(root, "status", json_string(status_names[res->status]));
  json_object_set_new(root, "why", json_string(res->why));
  json_object_set_new(root, "data_points", json_integer(F->m));
  json_object_set_new(root, "output_dt", json_real(F->out_dt));
  json_object_set_new(root, "solver_rtol", json_real(F->rtol));
  json_object_set_new(root, "difference_step", json_real(sqrt(F->eta)));
  json_object_set_new(root, "tolerance", json_real(fmax(1e-10, 10 * F->eta)));
  char path[4200], tmp[4210];
  snprintf(path, sizeof path, "%s/fit.json", dir);
  snprintf(tmp, sizeof tmp, "%s.tmp", path);
  const int bad = json_dump_file(root, tmp, JSON_INDENT(2) | JSON_REAL_PRECISION(17)) || rename(tmp, path);
  json_decref(root);
  if (bad) snprintf(err, errlen, "segcrush: fit: cannot write %s", path);
  return bad ? 3 : 0;
}

/* DIR/residuals.csv: every datum with the best run's model value at it */
static int write_residuals(const fit *F, const char *dir, const sc_scene *scene, char *err, size_t errlen) {
  char path[4200];
  snprintf(path, sizeof path, "%s/residuals.csv", dir);
  FILE *f = fopen(path, "w");
  if (!f) {
    snprintf(err, errlen, "segcrush: fit: cannot write %s: %s", path, strerror(errno));
    return 3;
  }
  fprintf(f, F->use_observables ? "t,observable,value,sigma,model,residual\n"
             : F->nx > 1        ? "t,x,z,species,column,cell,value,sigma,model,residual\n"
                                : "t,z,species,cell,value,sigma,model,residual\n");
  for (int i = 0; i < F->m; i++) {
    const datum *d = &F->data[i];
    const double model = d->value + F->best_r[i] * d->sigma;
    if (F->use_observables)
      fprintf(f, "%.17g,%s,%.17g,%.17g,%.17g,%.17g\n", d->t, sc_scene_observable_name(scene, d->obs), d->value, d->sigma, model,
              F->best_r[i]);
    else if (F->nx > 1)
      fprintf(f, "%.17g,%.17g,%.17g,%s,%d,%d,%.17g,%.17g,%.17g,%.17g\n", d->t, d->x, d->z, sc_scene_species_name(scene, d->species),
              d->column, d->cell, d->value, d->sigma, model, F->best_r[i]);
    else
      fprintf(f, "%.17g,%.17g,%s,%d,%.17g,%.17g,%.17g,%.17g\n", d->t, d->z, sc_scene_species_name(scene, d->species), d->cell,
              d->value, d->sigma, model, F->best_r[i]);
  }
  if (fclose(f)) {
    snprintf(err, errlen, "segcrush: fit: cannot write %s", path);
    return 3;
  }
  return 0;
}

static void print_summary(const fit *F, const sc_fit_result *r) {
  static const char *status_names[] = {"converged", "max_evals", "failed", "interrupted"};
  fprintf(stderr, "segcrush: fit %s: %s (%s) after %ld evaluations (%ld rejected)\n", F->name, status_names[r->status], r->why,
          r->evaluations, r->rejected);
  fprintf(stderr, "  chi2 = %.6g, dof = %ld, chi2/dof = %.4g%s\n", r->chi2, r->dof, r->dof > 0 ? r->chi2 / (double)r->dof : NAN,
          F->have_sigma ? "" : " (no sigma: standard errors scaled by chi2/dof)");
  for (int j = 0; j < F->n; j++) {
    if (r->status == SC_FIT_INTERRUPTED) fprintf(stderr, "  %-32s = %.6g  (interrupted: no standard error)\n", F->fk[j].key, r->value[j]);
    else if (r->at_bound[j]) fprintf(stderr, "  %-32s = %.6g  AT BOUND (no standard error)\n", F->fk[j].key, r->value[j]);
    else if (!r->determined[j]) fprintf(stderr, "  %-32s ~ %.2g  NOT DETERMINED by the data (see below)\n", F->fk[j].key, r->value[j]);
    else fprintf(stderr, "  %-32s = %.6g +- %.2g\n", F->fk[j].key, r->value[j], r->stderr_[j]);
  }
  for (int j = 0; j < F->n; j++)
    for (int q = j + 1; q < F->n; q++)
      if (fabs(r->correlation[j][q]) > 0.99)
        fprintf(stderr, "  warning: %s and %s are degenerate (|correlation| > 0.99): the data fix a combination of them only\n",
                F->fk[j].key, F->fk[q].key);
  if (r->singular) fprintf(stderr, "  warning: J^T J is near-singular: the free keys are not all determined by the data\n");
}

/* Under mpirun: every rank's checks (each reads its own files) agree before
 * any collective of the search, or a refusal on one rank would leave the
 * others waiting for ever. Rank 0's status counts x 256: when it refused,
 * it alone says why; when only others did, they do. The status every rank
 * leaves with. */
static int agree_checks(const sc_fit_options *o, int rc, char *err, size_t errlen) {
  const int all = o->allreduce_max(o->mpi_rank == 0 ? rc * 256 : rc);
  if (all >= 256) {
    if (o->mpi_rank != 0) err[0] = 0;
    return all / 256;
  }
  if (all && !rc) {
    if (o->mpi_rank == 0)
      snprintf(err, errlen, "segcrush: fit: another rank refused the fit (its message is above); every rank must see the same files");
    else
      err[0] = 0;
    return all;
  }
  return rc;
}

int sc_fit_run(const char *fit_path, const sc_fit_options *o, sc_fit_result *res_out, char *err, size_t errlen) {
  fit F_ = {0};
  fit *F = &F_;
  sc_fit_result res_local;
  sc_fit_result *res = res_out ? res_out : &res_local;
  memset(res, 0, sizeof *res);
  err[0] = 0;
  snprintf(F->path, sizeof F->path, "%s", fit_path);
  F->jobs = o->jobs > 0 ? o->jobs : 1;
  F->quiet = o->quiet;
  F->stop = o->stop;
  const sc_ynode *data_mark = NULL;
  int rc = read_fit_file(F, o, &data_mark, err, errlen);
  sc_scene *base = NULL;
  double *u = NULL, *fvec = NULL, *fjac = NULL, *wa = NULL;
  int *ipvt = NULL;
  const char **sets = NULL;
  if (!rc) {
    sets = malloc((o->nsets + 5) * sizeof *sets);
    if (!sets) rc = fail(err, errlen, F->path, 1, 1, "out of memory");
  }
  if (!rc) {
    if (o->nsets) memcpy(sets, o->sets, o->nsets * sizeof *sets); /* o->sets may be NULL without any */
    F->sets = sets, F->nsets = o->nsets;
    double p0[SC_FIT_MAX_FREE];
    for (int j = 0; j < F->n; j++) p0[j] = F->fk[j].start;
    if (load_at(F, p0, NULL, 0, &base, err, errlen) != SC_OK) rc = 2;
  }
  if (!rc) {
    const sc_config *cfg = sc_scene_config(base);
    F->nz = cfg->nz, F->nx = cfg->nx, F->nspecies = cfg->n, F->nobs = sc_scene_observables(base);
    F->writes_csv = cfg->write_csv;
    if (F->use_observables && !F->nobs)
      rc = fail(err, errlen, F->path, data_mark->line, data_mark->col, "observables: data need the scene's observe: list, which is empty");
  }
  if (!rc) rc = read_data(F, base, data_mark, err, errlen);
  if (!rc) rc = data_times(F, base, err, errlen);
  if (!rc) {
    tolerances(F, base);
    for (int s = 0; s < 4; s++)
      if (F->own_sets[s][0]) sets[F->nsets++] = F->own_sets[s];
    sc_scene_free(&base);
    /* the members' scene with the fit's own overrides: refused here, not during the search */
    double p0[SC_FIT_MAX_FREE];
    for (int j = 0; j < F->n; j++) p0[j] = F->fk[j].start;
    if (load_at(F, p0, NULL, 0, &base, err, errlen) != SC_OK) rc = 2;
    sc_scene_free(&base);
  }
  if (!rc && F->m < F->n)
    rc = fail(err, errlen, F->data_path, 1, 1, "%d data points for %d free keys: at least as many points as keys", F->m, F->n);
  if (o->mpi && o->mpi_size > 1 && o->allreduce_max) rc = agree_checks(o, rc, err, errlen);
  if (rc) goto done;
  if (o->mpi && o->mpi_size > 1) {
    /* every rank has read and checked the same fit; the workers now run their share of each batch */
    if (o->mpi_rank != 0) {
      rc = o->mpi->serve(F, run_one, F->n, F->m, sizeof(eval_out), o->mpi_rank, o->mpi_size) ? 1 : 0;
      if (rc) snprintf(err, errlen, "segcrush: fit: rank %d: MPI failed", o->mpi_rank);
      goto done;
    }
    F->mpi = o->mpi, F->mpi_size = o->mpi_size, F->mpi_serving = 1;
  }

  /* from here on the output directory is written */
  if (o->out_dir) snprintf(res->dir, sizeof res->dir, "%s", o->out_dir);
  else snprintf(res->dir, sizeof res->dir, "out/%s", F->name);
  if (sc_mkdir_p(res->dir, err, errlen)) {
    rc = 3;
    goto done;
  }
  {
    char path[4200];
    snprintf(path, sizeof path, "%s/fit.csv", res->dir);
    F->csv = fopen(path, "w");
    if (!F->csv) {
      snprintf(err, errlen, "segcrush: fit: cannot write %s: %s", path, strerror(errno));
      rc = 3;
      goto done;
    }
    fprintf(F->csv, "evaluation,kind");
    for (int j = 0; j < F->n; j++) fprintf(F->csv, ",%s", F->fk[j].key);
    fprintf(F->csv, ",chi2,reason\n");
  }
  const int n = F->n, m = F->m;
  u = malloc((size_t)n * sizeof *u), fvec = malloc((size_t)m * sizeof *fvec), fjac = malloc((size_t)m * n * sizeof *fjac);
  wa = malloc((size_t)(5 * n + m + 2 * n) * sizeof *wa), ipvt = malloc((size_t)n * sizeof *ipvt);
  F->best_p = malloc((size_t)n * sizeof *F->best_p), F->best_r = malloc((size_t)m * sizeof *F->best_r);
  F->cur_p = malloc((size_t)n * sizeof *F->cur_p), F->last_r = malloc((size_t)m * sizeof *F->last_r);
  if (!u || !fvec || !fjac || !wa || !ipvt || !F->best_p || !F->best_r || !F->cur_p || !F->last_r) {
    snprintf(err, errlen, "segcrush: fit: out of memory");
    rc = 1;
    goto done;
  }
  F->best_chi2 = HUGE_VAL;
  for (int j = 0; j < n; j++) u[j] = to_u(&F->fk[j], F->fk[j].start), F->best_p[j] = F->fk[j].start;
  int nfev = 0, njev = 0;
  double *diag = wa, *qtf = wa + n, *wa1 = wa + 2 * n, *wa2 = wa + 3 * n, *wa3 = wa + 4 * n, *wa4 = wa + 5 * n;
  /* chi2 and the parameters cannot be resolved below the runs' own noise:
   * stop when the relative reduction or step falls under 10 eta */
  const double tol = fmax(1e-10, 10 * F->eta);
  const int info = lmder(lm_fcn, F, m, n, u, fvec, fjac, m, tol, tol, 0, 100000, diag, 1, 100, 0, &nfev, &njev, ipvt,
                         qtf, wa1, wa2, wa3, wa4);
  res->dof = (long)m - n;
  if (F->stopped == 2) {
    res->status = SC_FIT_INTERRUPTED;
    snprintf(res->why, sizeof res->why, "stopped by a signal after evaluation %ld; the best so far is written", F->evals);
  } else if (F->stopped == 1) {
    res->status = SC_FIT_MAX_EVALS;
    snprintf(res->why, sizeof res->why, "max_evals = %ld reached before convergence", F->max_evals);
  } else if (info >= 1 && info <= 4) {
    res->status = SC_FIT_CONVERGED;
    snprintf(res->why, sizeof res->why, "%s",
             info == 1 ? "relative reduction of chi2 below the tolerance" : info == 2 ? "relative change of the parameters below the tolerance"
             : info == 3 ? "relative reduction of chi2 and change of the parameters below the tolerance"
                         : "the residuals are orthogonal to the Jacobian's columns");
  } else if (info >= 6 && info <= 8) {
    res->status = SC_FIT_CONVERGED;
    snprintf(res->why, sizeof res->why, "no further reduction of chi2 possible at the runs' precision (MINPACK info %d)", info);
  } else {
    res->status = SC_FIT_FAILED;
    snprintf(res->why, sizeof res->why, "MINPACK's lmder returned info %d", info);
  }
  if (!isfinite(F->best_chi2)) {
    res->status = SC_FIT_FAILED;
    snprintf(res->why, sizeof res->why, "every evaluation was rejected");
  }
  if (res->status != SC_FIT_INTERRUPTED && !(F->stop && *F->stop)) covariance(F, res);
  else
    for (int j = 0; j < n; j++) {
      res->value[j] = F->best_p[j], res->stderr_[j] = NAN, res->at_bound[j] = at_bound_of(&F->fk[j], F->best_p[j]);
      for (int q = 0; q < n; q++) res->correlation[j][q] = j == q ? 1 : NAN;
    }
  res->nfree = n;
  for (int j = 0; j < n; j++) snprintf(res->names[j], sizeof res->names[j], "%s", F->fk[j].key);
  res->chi2 = F->best_chi2;
  res->evaluations = F->evals;
  res->rejected = F->rejected;
  fclose(F->csv);
  F->csv = NULL;
  rc = write_json(F, res, res->dir, err, errlen);
  if (!rc && isfinite(F->best_chi2)) {
    /* the best run's directory, written once */
    const size_t dl = strlen(res->dir);
    char *set = malloc(2 * dl + 32);
    sc_scene *best = NULL;
    if (set) {
      char *p = set + sprintf(set, "output.dir='");
      for (const char *q = res->dir; *q; q++) {
        if (*q == '\'') *p++ = '\'';
        *p++ = *q;
      }
      strcpy(p, "/best'");
    }
    sc_run_report rep;
    const sc_run_options ro = {.quiet = 1};
    /* profiles on a 2D grid: with field.csv, every column the data name (the pictures draw from it);
     * with --plot and a scene that writes run.nc only, the tables too (the pictures read them) */
    const char *extra[3] = {set};
    size_t nextra = 1;
    if (F->nx > 1 && !F->use_observables) extra[nextra++] = "output.field=true";
    if (o->plot && !F->writes_csv) extra[nextra++] = "output.format=both";
    if (!set || load_at(F, F->best_p, extra, nextra, &best, err, errlen) != SC_OK || sc_run(best, &ro, &rep, err, errlen) != SC_OK)
      rc = 3;
    if (!rc) rc = write_residuals(F, res->dir, best, err, errlen);
    if (!rc && o->plot) {
      /* drawn from the files just written: the pictures show what they hold */
      char plots[4200];
      snprintf(plots, sizeof plots, "%s/plots", res->dir);
      if (sc_plot_fit(res->dir, plots, err, errlen)) rc = 3;
    }
    sc_scene_free(&best);
    free(set);
  }
  if (!rc && !F->quiet) print_summary(F, res);
  if (!rc) rc = res->status == SC_FIT_CONVERGED ? 0 : res->status == SC_FIT_INTERRUPTED ? 128 + (int)*F->stop : 1;
done:
  if (F->mpi_serving) F->mpi->batch(F, run_one, 0, NULL, F->n, NULL, F->m, NULL, sizeof(eval_out), F->mpi_size); /* the workers' end */
  if (F->csv) fclose(F->csv);
  sc_scene_free(&base);
  sc_ynode_free(F->tree);
  free(F->data), free(sets), free(u), free(fvec), free(fjac), free(wa), free(ipvt), free(F->best_p), free(F->best_r), free(F->cur_p), free(F->last_r);
  return rc;
}

int sc_fit(const char *path, const char *const *sets, size_t nsets, const char *out_dir, int jobs, int quiet,
           const volatile sig_atomic_t *stop, char *dir, size_t dirlen, char *err, size_t errlen) {
  const sc_fit_options o = {.out_dir = out_dir, .sets = sets, .nsets = nsets, .jobs = jobs, .quiet = quiet, .stop = stop};
  sc_fit_result *res = calloc(1, sizeof *res);
  if (!res) {
    snprintf(err, errlen, "segcrush: fit: out of memory");
    return 1;
  }
  const int rc = sc_fit_run(path, &o, res, err, errlen);
  if (dir && dirlen) snprintf(dir, dirlen, "%s", res->dir);
  free(res);
  return rc;
}
