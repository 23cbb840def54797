#include "simulate.h"

#include "physics/breakage.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

int sc_history_sink(void *ctx, double t, const double *phi, const double *field, char *err, size_t errlen) {
  sc_history *h = ctx;
  (void)t;
  (void)field;
  if (h->len + h->frame > h->cap) {
    const size_t cap = 2 * (h->cap + h->frame);
    double *d = realloc(h->data, cap * sizeof *d);
    if (!d) {
      snprintf(err, errlen, "out of memory keeping the outputs");
      return -1;
    }
    h->data = d;
    h->cap = cap;
  }
  memcpy(h->data + h->len, phi, h->frame * sizeof *phi);
  h->len += h->frame;
  h->count++;
  return 0;
}

void sc_integrator_config_from(const sc_config *c, sc_integrator_config *icfg) {
  *icfg = (sc_integrator_config){
      .method = c->method,
      .dt = c->dt,
      .rtol = c->rtol,
      .atol = c->atol,
      .erk_table = c->erk_table,
      .imex_table = c->imex_table,
      .max_order = c->bdf_max_order,
      .predictor = c->predictor,
      .lsetup_frequency = c->lsetup_frequency,
      .max_steps = c->max_steps,
  };
}

static int ode_full(double t, const double *y, double *ydot, void *ctx) {
  return sc_operator_rhs(ctx, t, y, ydot, SC_PART_ALL);
}
static int ode_explicit(double t, const double *y, double *ydot, void *ctx) {
  return sc_operator_rhs(ctx, t, y, ydot, SC_PART_EXPLICIT);
}
static int ode_explicit_z(double t, const double *y, double *ydot, void *ctx) {
  return sc_operator_rhs(ctx, t, y, ydot, SC_PART_EXPLICIT | SC_PART_NO_X);
}
static int ode_implicit(double t, const double *y, double *ydot, void *ctx) {
  return sc_operator_rhs(ctx, t, y, ydot, SC_PART_IMPLICIT);
}
static int ode_jacobian(double t, const double *y, int w, double *blocks, void *ctx) {
  return sc_operator_implicit_jacobian(ctx, t, y, w, blocks);
}


void sc_ode_from_operator(sc_operator *op, sc_ode *ode) {
  const int implicit = op->ndiffusive > 0;
  *ode = (sc_ode){
      .ncells = (int)sc_operator_cells(op),
      .m = op->phys.m,
      .full = ode_full,
      .explicit_part = ode_explicit,
      .jacobian_explicit_part = op->has_x ? ode_explicit_z : ode_explicit,
      .implicit_part = implicit ? ode_implicit : NULL,
      .implicit_jacobian = implicit ? ode_jacobian : NULL,
      .ctx = op,
  };
}

void sc_initial_state(const sc_operator *op, const sc_config *c, double *y0) {
  const int m = op->phys.m;
  for (long i = 0; i < c->ncells; i++)
    for (int k = 0; k < m; k++) y0[(size_t)i * m + k] = c->phi0[(size_t)i * c->n + k];
}

void sc_central_column(const sc_config *c, const double *field, double *col) {
  const size_t len = (size_t)c->nz * c->n;
  if (c->nx % 2) {
    memcpy(col, field + (size_t)(c->nx / 2) * len, len * sizeof *col);
    return;
  }
  const double *a = field + (size_t)(c->nx / 2 - 1) * len, *b = a + len;
  for (size_t k = 0; k < len; k++) col[k] = (a[k] + b[k]) / 2;
}

/* both act at once: 1/limit = 1/diffusion + 1/convection. Where the
 * state's own speeds are all zero (a uniform bi-disperse mixture sits at the
 * flux's maximum) they say nothing about the states to come: then the
 * convective part comes from the speed bound over the whole simplex. */
static double heun_limit(sc_operator *op, const sc_config *c, const double *y0, double *ldiff, double *lconv,
                         int *bound_used) {
  sc_operator_worst_bscale(op, c->bscale_max); /* shear-rate B: its largest factor over the run */
  sc_operator_explicit_limits(op, y0, ldiff, lconv);
  *bound_used = *lconv == HUGE_VAL;
  if (*bound_used) *lconv = sc_operator_convective_step_bound(op, c->shear_rate_B ? c->bscale_max : 1) / 2;
  return 1 / (1 / *ldiff + 1 / *lconv);
}

double sc_scene_heun_limit(const sc_config *c, double *ldiff, double *lconv) {
  sc_operator op;
  if (sc_operator_init(&op, c)) return -1;
  double *y0 = malloc((size_t)sc_operator_size(&op) * sizeof *y0);
  double limit = -1;
  if (y0) {
    sc_initial_state(&op, c, y0);
    int bound_used;
    limit = heun_limit(&op, c, y0, ldiff, lconv, &bound_used);
  }
  free(y0);
  sc_operator_free(&op);
  return limit;
}

/* Heun's explicit stability limit against its dt, on the initial state;
 * other methods pass. A scene error (file:line:col) or SC_OK. */
static sc_status preflight(const sc_scene *scene, sc_operator *op, const double *y0, double *heun_limit_out, char *err,
                           size_t errlen) {
  const sc_config *c = sc_scene_config(scene);
  *heun_limit_out = HUGE_VAL;
  if (c->method != SC_METHOD_HEUN) return SC_OK;
  if (c->dt_auto)
    return sc_scene_error_at(scene, "solver.dt", err, errlen, "solver.dt: auto is resolved before a run (sc_scene_resolve_dt)");
  double ldiff, lconv;
  int setup_bound_used;
  const double limit = heun_limit(op, c, y0, &ldiff, &lconv, &setup_bound_used);
  *heun_limit_out = limit;
  if (isnan(limit))
    return sc_scene_error_at(scene, "species", err, errlen,
                             "the local speed cannot be computed on the initial state (LAPACK dgeev failed, its module segcrush_lapack.so "
                             "could not be loaded, or a value is "
                             "not finite); check the sizes, the law and B");
  if (c->dt <= limit) return SC_OK;
  const int diffusive = ldiff < lconv;
  return sc_scene_error_at(scene, "solver.dt", err, errlen,
                           "dt = %g exceeds the explicit %s limit %.3g of heun at P0 = %g, nz = %d (estimated on the "
                           "initial state: diffusion %.3g, convection %.3g%s); use a dt below it, or solver.method: %s",
                           c->dt, diffusive ? "diffusion" : "convective", limit, c->P0, c->nz, ldiff, lconv,
                           setup_bound_used ? ", from the speed bound over all states, as the initial one's are zero" : "",
                           diffusive ? "imex" : "erk");
}

sc_status sc_setup_init(sc_setup *setup, const sc_scene *scene, char *err, size_t errlen) {
  const sc_config *c = sc_scene_config(scene);
  *setup = (sc_setup){.cfg = c, .heun_limit = HUGE_VAL};
  if (sc_operator_init(&setup->op, c)) {
    snprintf(err, errlen, "out of memory setting up the operator");
    return SC_ERR_RUN;
  }
  setup->have_op = 1;
  setup->y0 = malloc((size_t)sc_operator_size(&setup->op) * sizeof *setup->y0);
  if (!setup->y0) {
    snprintf(err, errlen, "out of memory");
    return SC_ERR_RUN;
  }
  sc_initial_state(&setup->op, c, setup->y0);
  return preflight(scene, &setup->op, setup->y0, &setup->heun_limit, err, errlen);
}

void sc_setup_free(sc_setup *setup) {
  if (setup->have_op) sc_operator_free(&setup->op);
  setup->have_op = 0;
  free(setup->y0);
  setup->y0 = NULL;
}

sc_status sc_scene_check(const sc_scene *scene, double *limit, char *err, size_t errlen) {
  sc_setup setup;
  const sc_status st = sc_setup_init(&setup, scene, err, errlen);
  *limit = setup.heun_limit;
  sc_setup_free(&setup);
  return st;
}

typedef struct run_state {
  const sc_config *cfg;
  sc_operator *op; /* the setup's */
  double *phi; /* ncells x n full states, scratch: the operator's (sc_operator_scratch) */
  double *col; /* nz x n: the recorded column (2D: its own buffer; 1D: phi) */
  char failure[512];
  int progress;
  double wall0, last_progress;
  double t_start; /* where this process started: 0, or a checkpoint's time */
  long heun_steps;   /* steps since the last stability re-check */
  long heun_recheck; /* re-check every this many steps (heun) */
} run_state;

static double now(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* Finite and within [-tol, 1 + tol] in every cell (model.md section 8).
 * The pass over the evolved state (heun: after every step) takes phi_n of
 * the thesis form as sc_operator_full_state does, 1 - the sum in order; only
 * a state that fails is expanded and searched for the first bad value. */
static int check_state(double t, const double *y, void *ctx) {
  run_state *rs = ctx;
  const sc_config *c = rs->cfg;
  const int n = c->n, m = sc_operator_m(rs->op);
  const double lo = -c->phi_tol, hi = 1 + c->phi_tol;
  int bad = 0; /* a NaN fails both comparisons, an infinity one */
  for (long q = 0; q < c->ncells; q++) {
    const double *yq = y + (size_t)q * m;
    double s = 0;
    for (int k = 0; k < m; k++) {
      s += yq[k];
      bad |= !(yq[k] >= lo && yq[k] <= hi);
    }
    if (m < n) bad |= !(1 - s >= lo && 1 - s <= hi);
  }
  if (!bad) return 0;
  sc_operator_full_state(rs->op, y, rs->phi);
  for (long q = 0; q < c->ncells; q++)
    for (int k = 0; k < n; k++) {
      const double v = rs->phi[(size_t)q * n + k];
      if (!isfinite(v) || v < -c->phi_tol || v > 1 + c->phi_tol) {
        const long i = q % c->nz, j = q / c->nz;
        char where[64] = "";
        if (c->nx > 1) snprintf(where, sizeof where, " of column %ld (x = %.6g)", j, (j + 0.5) * c->lx / c->nx);
        snprintf(rs->failure, sizeof rs->failure,
                 "%s volume fraction %.17g at t = %.17g in cell %ld (z = %.6g)%s, species %s (allowed: [-%g, 1 + %g], solver.phi_tol)",
                 isfinite(v) ? "out-of-range" : "non-finite", v, t, i, (i + 0.5) / c->nz, where, c->names[k],
                 c->phi_tol, c->phi_tol);
        return 1;
      }
    }
  return 0;
}

/* hands the output to the sink: the recorded column, and the field on a 2D grid */
static int emit(run_state *rs, sc_output_sink sink, void *ctx, double t, char *err, size_t errlen) {
  const sc_config *c = rs->cfg;
  if (c->nx == 1) return sink(ctx, t, rs->phi, NULL, err, errlen);
  sc_central_column(c, rs->phi, rs->col);
  return sink(ctx, t, rs->col, rs->phi, err, errlen);
}

/* One line, rewritten in place: the time reached, the steps, the wall
 * time, the simulated time per wall second, the ETA and the last checkpoint. */
static void show_progress(run_state *rs, double t, long steps, double t_checkpoint, int final) {
  if (!rs->progress) return;
  const double w = now() - rs->wall0;
  if (!final && (w < 1 || w - rs->last_progress < 0.2)) return;
  if (final && rs->last_progress == 0) return; /* never shown: stay quiet */
  rs->last_progress = w;
  const double done = t - rs->t_start, frac = done / (rs->cfg->t_end - rs->t_start);
  const double eta = frac > 0 ? w * (1 - frac) / frac : 0;
  char ck[48] = "";
  if (t_checkpoint >= 0) snprintf(ck, sizeof ck, ", checkpoint t = %.4g", t_checkpoint);
  fprintf(stderr, "\rsegcrush: t = %-10.4g of %g (%3.0f%%), %ld steps, %.1f s, %.3g time/s, ETA %.1f s%s   ", t,
          rs->cfg->t_end, 100 * t / rs->cfg->t_end, steps, w, w > 0 ? done / w : 0, eta, ck);
  if (final) fputc('\n', stderr);
  fflush(stderr);
}

static double max_sum_error(const sc_config *c, const double *phi) {
  double e = 0;
  for (long i = 0; i < c->ncells; i++) {
    double s = 0;
    for (int k = 0; k < c->n; k++) s += phi[(size_t)i * c->n + k];
    if (fabs(s - 1) > e) e = fabs(s - 1);
  }
  return e;
}

static void species_mass(const sc_config *c, const double *phi, double *mass) {
  for (int k = 0; k < c->n; k++) {
    double s = 0;
    for (long i = 0; i < c->ncells; i++) s += phi[(size_t)i * c->n + k];
    mass[k] = s / (double)c->ncells;
  }
}

static void add_stats(sc_integrator_stats *a, const sc_integrator_stats *b) {
  a->steps += b->steps;
  a->error_test_fails += b->error_test_fails;
  a->conv_fails += b->conv_fails;
  a->rhs_explicit += b->rhs_explicit;
  a->rhs_implicit += b->rhs_implicit;
  a->newton_iters += b->newton_iters;
  a->lin_setups += b->lin_setups;
  a->jac_evals += b->jac_evals;
  a->klu_factorizations += b->klu_factorizations;
}

/* The report's counters: those of earlier integrators (before breakage
 * restarts) plus the current one's. */
static void copy_stats(const sc_integrator *it, const sc_integrator_stats *earlier, sc_run_report *r) {
  sc_integrator_stats st;
  sc_integrator_get_stats(it, &st);
  const double last = st.last_step;
  add_stats(&st, earlier);
  st.last_step = last;
  r->steps = st.steps;
  r->error_test_fails = st.error_test_fails;
  r->conv_fails = st.conv_fails;
  r->failed_steps = st.error_test_fails + st.conv_fails;
  r->rhs_explicit = st.rhs_explicit;
  r->rhs_implicit = st.rhs_implicit;
  r->rhs_evals = st.rhs_explicit + st.rhs_implicit;
  r->newton_iters = st.newton_iters;
  r->lin_setups = st.lin_setups;
  r->jac_evals = st.jac_evals;
  r->klu_factorizations = st.klu_factorizations;
  r->last_step = st.last_step;
}

/* The loop's moving parts: the integrator (restarted after every jump) and
 * the state-triggered events' root functions (model.md section 6). */
typedef struct runner {
  run_state *rs;
  const sc_config *c;
  sc_integrator **it;
  const sc_integrator_config *icfg;
  const sc_ode *ode;
  double **ystart; /* the state the integrator is created from, kept only until it holds it (restarts allocate it anew) */
  sc_integrator_stats *earlier;
  sc_run_report *report;
  sc_event_sink event_sink;
  void *sink_ctx;
  int nroots;
  int *trig, *slot;   /* root r: trigger and species slot */
  int *armed, *dirs, *info;
  double *g, *gprev;
  double *moved; /* n: volume moved per parent of an event (the loop's buffer) */
  double *mass0; /* n: initial volumes, for checkpoints */
  const volatile sig_atomic_t *stop; /* nonzero: a signal asks the run to stop */
  char *err;
  size_t errlen;
} runner;

/* g_r = (max over cells of the load per grain - sigma) / sigma */
static int trigger_roots(double t, const double *y, double *g, void *ctx) {
  runner *R = ctx;
  const sc_config *c = R->c;
  (void)t;
  sc_operator_full_state(R->rs->op, y, R->rs->phi);
  for (int r = 0; r < R->nroots; r++) {
    const sc_trigger *tr = &c->triggers[R->trig[r]];
    if (tr->reversal) { /* the top plate's velocity u(1, t) */
      g[r] = sc_velocity_u(&c->velocity, 1, t);
      continue;
    }
    const int nu = tr->species[R->slot[r]];
    double lmax = -HUGE_VAL;
    for (long q = 0; q < c->ncells; q++)
      lmax = fmax(lmax, sc_grain_load(c, R->rs->phi + (size_t)q * c->n, (int)(q % c->nz), nu));
    g[r] = (lmax - tr->sigma[R->slot[r]]) / tr->sigma[R->slot[r]];
  }
  return 0;
}

static void runner_free(runner *R) {
  free(R->trig);
  free(R->g);
  R->trig = NULL;
  R->g = NULL;
}

static int runner_arm(runner *R, const double *y) {
  trigger_roots(sc_integrator_time(*R->it), y, R->gprev, R);
  for (int r = 0; r < R->nroots; r++) R->dirs[r] = R->c->triggers[R->trig[r]].reversal ? 0 : R->armed[r] ? 1 : -1;
  if (R->icfg->method == SC_METHOD_HEUN) return 0;
  return sc_integrator_set_roots(*R->it, R->nroots, trigger_roots, R, R->dirs, R->err, R->errlen);
}

static int runner_roots(runner *R, double t0, const sc_checkpoint *ck) {
  const sc_config *c = R->c;
  for (int t = 0; t < c->ntriggers; t++) R->nroots += c->triggers[t].reversal ? 1 : c->triggers[t].nspecies;
  const size_t nr = (size_t)R->nroots;
  R->trig = malloc(5 * nr * sizeof *R->trig);
  R->g = malloc(2 * nr * sizeof *R->g);
  if (!R->trig || !R->g || !R->moved) return -1;
  R->slot = R->trig + nr, R->armed = R->slot + nr, R->dirs = R->armed + nr, R->info = R->dirs + nr;
  R->gprev = R->g + nr;
  int r = 0;
  for (int t = 0; t < c->ntriggers; t++)
    for (int k = 0; k < (c->triggers[t].reversal ? 1 : c->triggers[t].nspecies); k++, r++) R->trig[r] = t, R->slot[r] = k;
  /* armed where the criterion starts below zero: only an upward crossing
   * fires; a resumed run takes the flags and last values it had */
  trigger_roots(t0, sc_integrator_state(*R->it), R->gprev, R);
  for (r = 0; r < R->nroots; r++) R->armed[r] = ck ? ck->armed[r] : R->gprev[r] < 0;
  const int rc = runner_arm(R, sc_integrator_state(*R->it));
  if (ck) memcpy(R->gprev, ck->gprev, nr * sizeof *R->gprev);
  return rc;
}

static int stop_asked(const runner *R) { return R->stop && *R->stop; }

/* the adaptive methods' check after each step: only whether to stop */
static int stop_check(double t, const double *y, void *ctx) {
  (void)t, (void)y;
  return stop_asked(ctx) ? 4 : 0;
}

/* heun's limit is re-checked on the state as the run goes: the speeds of the
 * states it reaches can exceed those of its start. A step below the
 * convective limit of the speed bound over the whole simplex can only lose
 * stability through the (slowly changing) diffusivity: every 16 steps; a
 * step above it relies on the state's speeds staying small: every step. One
 * check costs about half an RHS evaluation (every 16 steps: some 1.5 %). */
enum { HEUN_RECHECK = 16 };

/* heun: dt against the explicit limit on the current state (the factors of
 * shear-rate B as the last RHS left them); 1 with rs->failure set when dt
 * exceeds it, before the instability can take any fraction out of range. */
static int heun_stable(double t, const double *y, run_state *rs) {
  const sc_config *c = rs->cfg;
  double ldiff, lconv;
  sc_operator_explicit_limits(rs->op, y, &ldiff, &lconv);
  if (lconv == HUGE_VAL) lconv = sc_operator_convective_step_bound(rs->op, c->shear_rate_B ? c->bscale_max : 1) / 2;
  const double limit = 1 / (1 / ldiff + 1 / lconv);
  if (!(c->dt > limit * (1 + 1e-9))) return 0;
  snprintf(rs->failure, sizeof rs->failure,
           "heun's step dt = %g exceeds its explicit %s limit %.3g at t = %.17g (estimated on the state reached: "
           "diffusion %.3g, convection %.3g; the states of the run need a smaller step than its start did); use a "
           "dt below it, or solver.method: %s",
           c->dt, ldiff < lconv ? "diffusion" : "convective", limit, t, ldiff, lconv, ldiff < lconv ? "imex" : "erk");
  return 1;
}

/* heun: the state check, the stability re-check, then the criteria, compared with the last step */
static int heun_check(double t, const double *y, void *ctx) {
  runner *R = ctx;
  if (check_state(t, y, R->rs)) return 1;
  if (++R->rs->heun_steps >= R->rs->heun_recheck) {
    R->rs->heun_steps = 0;
    if (heun_stable(t, y, R->rs)) return 1;
  }
  if (!R->nroots) return stop_asked(R) ? 4 : 0;
  trigger_roots(t, y, R->g, R);
  int hit = 0;
  for (int r = 0; r < R->nroots; r++) {
    R->info[r] = 0;
    if (R->c->triggers[R->trig[r]].reversal) {
      /* a sign change of u_s since the last step (not the start at u_s = 0) */
      if (R->gprev[r] != 0 && R->gprev[r] * R->g[r] <= 0) R->info[r] = R->g[r] >= 0 ? 1 : -1, hit = 1;
      if (R->g[r] != 0 || R->gprev[r] == 0) R->gprev[r] = R->g[r];
      continue;
    }
    if (R->armed[r] && R->gprev[r] < 0 && R->g[r] >= 0) R->info[r] = 1, hit = 1;
    if (!R->armed[r] && R->gprev[r] >= 0 && R->g[r] < 0) R->info[r] = -1, hit = 1;
    R->gprev[r] = R->g[r];
  }
  return hit ? 2 : stop_asked(R) ? 4 : 0;
}

/* A fresh integrator from rs->phi at time t, its roots armed as they are.
 * The old one goes first, so that its vectors make room for the new one's
 * initial state, which is freed again once the new one holds it. */
static int runner_restart(runner *R, double t, char *ierr, size_t ierrlen) {
  const sc_config *c = R->c;
  const int m = sc_operator_m(R->rs->op);
  sc_integrator_stats old;
  sc_integrator_get_stats(*R->it, &old);
  add_stats(R->earlier, &old);
  sc_integrator_free(R->it);
  double *y0 = *R->ystart = malloc((size_t)c->ncells * m * sizeof *y0);
  if (!y0) {
    snprintf(ierr, ierrlen, "out of memory restarting the integrator at t = %.17g", t);
    return -1;
  }
  for (long i = 0; i < c->ncells; i++) memcpy(y0 + (size_t)i * m, R->rs->phi + (size_t)i * c->n, (size_t)m * sizeof *y0);
  if (sc_integrator_create(R->icfg, R->ode, t, y0, R->it, ierr, ierrlen)) return -1;
  free(y0);
  *R->ystart = NULL;
  if (R->nroots && runner_arm(R, sc_integrator_state(*R->it))) {
    snprintf(ierr, ierrlen, "%s", R->err);
    return -1;
  }
  return 0;
}

/* Advances to target; a criterion crossing on the way is handled (a load
 * event breaks the species where its load exceeds its strength, or a fallen
 * criterion re-arms) and the integrator restarted there. 0, 3 (output
 * failed), or another nonzero failure. */
static int runner_advance(runner *R, double target, char *ierr, size_t ierrlen) {
  const sc_config *c = R->c;
  for (;;) {
    /* the adaptive methods always go step by step with the stop check, so that
     * every run, stoppable or not, takes one path (same steps, same messages) */
    const sc_step_check check = R->icfg->method == SC_METHOD_HEUN ? heun_check : stop_check;
    const int rc = sc_integrator_advance(*R->it, target, check, R, ierr, ierrlen);
    if (rc != 2) return rc;
    const double t = sc_integrator_time(*R->it);
    if (R->icfg->method != SC_METHOD_HEUN) sc_integrator_root_info(*R->it, R->info);
    sc_operator_full_state(R->rs->op, sc_integrator_state(*R->it), R->rs->phi);
    for (int r = 0; r < R->nroots; r++) {
      const sc_trigger *rt = &c->triggers[R->trig[r]];
      if (rt->reversal) {
        if (!R->info[r]) continue;
        /* the top plate reverses: every parent breaks its fraction everywhere */
        const sc_event ev = {t, rt->listed, rt->nspecies, rt->species, rt->fractions};
        double *moved = R->moved;
        sc_breakage_apply(c, &ev, R->rs->phi, moved);
        R->report->events++;
        for (int q = 0; q < rt->nspecies; q++) {
          R->report->volume_moved += moved[q];
          if (R->event_sink && R->event_sink(R->sink_ctx, t, "reversal", rt->species[q], (int)c->ncells, moved[q], R->err, R->errlen))
            return 3;
        }
        continue;
      }
      if (R->armed[r] && R->info[r] > 0) {
        const sc_trigger *tr = &c->triggers[R->trig[r]];
        const int nu = tr->species[R->slot[r]];
        int cells;
        const double v = sc_breakage_apply_loaded(c, nu, tr->fractions[R->slot[r]], tr->sigma[R->slot[r]], R->rs->phi, &cells);
        R->report->events++;
        R->report->volume_moved += v;
        R->armed[r] = 0;
        if (R->event_sink && R->event_sink(R->sink_ctx, t, "load", nu, cells, v, R->err, R->errlen)) return 3;
      } else if (!R->armed[r] && R->info[r] < 0) {
        R->armed[r] = 1;
      }
    }
    if (runner_restart(R, t, ierr, ierrlen)) return -1;
    if (!(t < target)) return 0; /* the crossing was at the target itself */
  }
}

/* The next checkpoint time after t: the next multiple of every. */
static double next_checkpoint(double t, double every) {
  return every > 0 ? (floor(t / every * (1 + 1e-12)) + 1) * every : HUGE_VAL;
}

static const char *method_name(sc_method m) {
  static const char *const names[] = {"heun", "erk", "imex", "bdf"};
  return names[m];
}

/* Where the output series stands: output k at t_base + (k - k_base) dt. */
typedef struct series {
  double t_base, dt;
  long k_base;
} series;

static double series_time(const series *sr, long k) { return sr->t_base + (double)(k - sr->k_base) * sr->dt; }

/* Fills a checkpoint record at the integrator's time and hands it to the
 * sink; next_k is the index of the next output to write. 0, or -1 (err set). */
static int take_checkpoint(runner *R, const sc_sim_io *io, const series *sr, long next_k, int next_event, int signal,
                           double wall0, const sc_checkpoint *resumed) {
  const sc_config *c = R->c;
  sc_run_report *rep = R->report;
  copy_stats(*R->it, R->earlier, rep);
  rep->checkpoints++;
  rep->t_checkpoint = sc_integrator_time(*R->it);
  sc_checkpoint ck = {
      .t = sc_integrator_time(*R->it),
      .output_dt = sr->dt,
      .t_base = sr->t_base,
      .k_base = sr->k_base,
      .next_k = next_k,
      .next_event = next_event,
      .nroots = R->nroots,
      .armed = R->armed,
      .gprev = R->gprev,
      .ncells = c->ncells,
      .m = sc_operator_m(R->rs->op),
      .n = c->n,
      .y = (double *)sc_integrator_state(*R->it),
      .mass0 = R->mass0,
      .steps = rep->steps,
      .error_test_fails = rep->error_test_fails,
      .conv_fails = rep->conv_fails,
      .rhs_explicit = rep->rhs_explicit,
      .rhs_implicit = rep->rhs_implicit,
      .newton_iters = rep->newton_iters,
      .lin_setups = rep->lin_setups,
      .jac_evals = rep->jac_evals,
      .klu_factorizations = rep->klu_factorizations,
      .last_step = rep->last_step,
      .events = rep->events,
      .volume_moved = rep->volume_moved,
      .max_sum_error = rep->max_sum_error,
      .wall_seconds = now() - wall0 + (resumed ? resumed->wall_seconds : 0),
      .checkpoints = rep->checkpoints,
      .signal = signal,
      .dt = c->dt,
      .rtol = c->rtol,
      .atol = c->atol,
  };
  snprintf(ck.method, sizeof ck.method, "%s", method_name(c->method));
  return io->checkpoint_sink(io->ctx, &ck, R->err, R->errlen) ? -1 : 0;
}

sc_status sc_simulate_setup(sc_setup *setup, const sc_run_options *options, const sc_sim_io *io,
                            sc_run_report *report, char *terms, size_t terms_len, double *mass_drift, char *err,
                            size_t errlen) {
  static const sc_run_options no_options;
  static const sc_sim_io no_io;
  if (!options) options = &no_options;
  if (!io) io = &no_io;
  const sc_output_sink sink = io->sink;
  const sc_event_sink event_sink = io->event_sink;
  void *const sink_ctx = io->ctx;
  const sc_checkpoint *ck = io->resume;
  const sc_config *c = setup->cfg;
  memset(report, 0, sizeof *report);
  report->heun_dt_limit = setup->heun_limit;
  report->t_checkpoint = ck ? ck->t : -1;
  const int n = c->n;
  run_state rs = {.cfg = c, .op = &setup->op, .wall0 = now()};
  rs.progress = !options->quiet && isatty(STDERR_FILENO);
  sc_integrator *it = NULL;
  /* the initial state is the run's from here on: freed once the integrator holds it */
  double *y0 = setup->y0;
  setup->y0 = NULL;
  double *mass0 = malloc(2 * (size_t)n * sizeof *mass0);
  rs.phi = sc_operator_scratch(rs.op);
  rs.col = c->nx > 1 ? malloc((size_t)c->nz * n * sizeof *rs.col) : rs.phi;
  sc_status st = SC_OK;
  if (!mass0 || !rs.col) {
    snprintf(err, errlen, "out of memory setting up the run");
    free(mass0);
    if (rs.col != rs.phi) free(rs.col);
    free(y0);
    return SC_ERR_RUN;
  }
  double *mass1 = mass0 + n;
  rs.op->hook = options->rhs_hook;
  rs.op->hook_data = options->hook_data;
  if (terms) sc_operator_terms(rs.op, terms, terms_len);

  /* where the run starts: t = 0, or a checkpoint with its state and counters */
  sc_integrator_stats earlier = {0};
  double t0 = 0;
  int next_event = 0;
  if (ck) {
    t0 = ck->t;
    memcpy(y0, ck->y, (size_t)ck->ncells * ck->m * sizeof *y0);
    memcpy(mass0, ck->mass0, (size_t)n * sizeof *mass0);
    earlier = (sc_integrator_stats){ck->steps, ck->error_test_fails, ck->conv_fails, ck->rhs_explicit, ck->rhs_implicit,
                                    ck->newton_iters, ck->lin_setups, ck->jac_evals, ck->klu_factorizations,
                                    ck->last_step};
    report->events = ck->events;
    report->volume_moved = ck->volume_moved;
    report->max_sum_error = ck->max_sum_error;
    report->checkpoints = ck->checkpoints;
    next_event = ck->next_event;
  } else {
    species_mass(c, c->phi0, mass0);
  }
  report->t_final = t0;
  if (c->method == SC_METHOD_HEUN) {
    double ldiff, lconv;
    sc_operator_explicit_limits(rs.op, y0, &ldiff, &lconv);
    const double lbound = sc_operator_convective_step_bound(rs.op, c->shear_rate_B ? c->bscale_max : 1) / 2;
    rs.heun_recheck = c->dt > 1 / (1 / ldiff + 1 / lbound) ? 1 : HEUN_RECHECK;
  }
  rs.t_start = t0;

  sc_integrator_config icfg;
  sc_integrator_config_from(c, &icfg);
  sc_ode ode;
  sc_ode_from_operator(rs.op, &ode);
  if (sc_integrator_create(&icfg, &ode, t0, y0, &it, err, errlen)) {
    st = SC_ERR_RUN;
    goto done;
  }
  free(y0);
  y0 = NULL;
  sc_operator_full_state(rs.op, sc_integrator_state(it), rs.phi);
  if (!ck) {
    if (sink && emit(&rs, sink, sink_ctx, 0.0, err, errlen)) {
      st = SC_ERR_IO;
      goto done;
    }
    report->max_sum_error = max_sum_error(c, rs.phi);
  }

  /* outputs at t_base + (k - k_base) output_dt and at t_end (the series
   * starts at 0; a resume keeps it, or starts a new one at its time when
   * the interval changed); breakage events stop the integrator at their
   * time, change the state and start it again there */
  series sr = {0, c->output_dt, 0};
  long k_first = 1;
  if (ck && ck->output_dt == c->output_dt) {
    sr.t_base = ck->t_base, sr.k_base = ck->k_base;
    k_first = ck->next_k;
  } else if (ck) {
    sr.t_base = ck->t;
  }
  const long nout = sr.k_base + (long)floor((c->t_end - sr.t_base) / c->output_dt * (1 + 1e-12));
  const int extra = series_time(&sr, nout) < c->t_end * (1 - 1e-12);
  double next_ck = next_checkpoint(t0, c->checkpoint_every);
  double *moved = c->nevents || c->ntriggers ? malloc((size_t)n * sizeof *moved) : NULL; /* per parent of one event */
  runner R = {.rs = &rs, .c = c, .it = &it, .icfg = &icfg, .ode = &ode, .ystart = &y0, .earlier = &earlier, .report = report,
              .event_sink = event_sink, .sink_ctx = sink_ctx, .moved = moved, .mass0 = mass0, .stop = options->stop,
              .err = err, .errlen = errlen};
  if (c->ntriggers && runner_roots(&R, t0, ck)) {
    snprintf(err, errlen, "out of memory");
    st = SC_ERR_RUN;
    goto done_loop;
  }
  for (long k = k_first; k <= nout + extra; k++) {
    const double tout = k <= nout ? series_time(&sr, k) : c->t_end;
    char ierr[768];
    int rc = 0;
    while (rc == 0 && next_event < c->nevents && c->events[next_event].t <= tout * (1 + 1e-12)) {
      const double te = c->events[next_event].t;
      rc = runner_advance(&R, te, ierr, sizeof ierr);
      if (rc) break;
      const double treached = sc_integrator_time(it);
      if (check_state(treached, sc_integrator_state(it), &rs)) {
        rc = 1;
        break;
      }
      sc_operator_full_state(rs.op, sc_integrator_state(it), rs.phi);
      for (; next_event < c->nevents && c->events[next_event].t == te; next_event++) {
        const sc_event *ev = &c->events[next_event];
        sc_breakage_apply(c, ev, rs.phi, moved);
        report->events++;
        for (int q = 0; q < ev->nparents; q++) {
          report->volume_moved += moved[q];
          if (event_sink && event_sink(sink_ctx, treached, "scheduled", ev->parents[q], (int)c->ncells, moved[q], err, errlen)) {
            st = SC_ERR_IO;
            snprintf(report->reason, sizeof report->reason, "%s", err);
            goto done_loop;
          }
        }
      }
      rc = runner_restart(&R, treached, ierr, sizeof ierr);
    }
    if (rc == 0) rc = runner_advance(&R, tout, ierr, sizeof ierr);
    if (rc == 3) {
      st = SC_ERR_IO;
      snprintf(report->reason, sizeof report->reason, "%s", err);
      break;
    }
    if (!it) {
      st = SC_ERR_RUN;
      snprintf(report->reason, sizeof report->reason, "%s", ierr);
      break;
    }
    const double *y = sc_integrator_state(it);
    report->t_final = sc_integrator_time(it);
    if (rc == 4) {
      /* a signal between two outputs: the step is done, the state is whole */
      st = SC_INTERRUPTED;
      if (io->checkpoint_sink && take_checkpoint(&R, io, &sr, k, next_event, (int)*options->stop, rs.wall0, ck))
        st = SC_ERR_IO;
      break;
    }
    if (rc == 0 && check_state(tout, y, &rs)) {
      st = SC_ERR_RUN;
      snprintf(report->reason, sizeof report->reason, "%s", rs.failure);
      break;
    }
    if (rc != 0) {
      st = SC_ERR_RUN;
      if (rs.failure[0])
        snprintf(report->reason, sizeof report->reason, "%s", rs.failure);
      else if (rs.op->failed == 1 || (rs.op->failed == 2 && sc_integrator_rhs_failed(it)))
        /* a recoverable implicit failure is named only when the integrator gave up on it */
        snprintf(report->reason, sizeof report->reason, "%.200s; %.300s", rs.op->failure, ierr);
      else
        snprintf(report->reason, sizeof report->reason, "%s", ierr);
      break;
    }
    report->t_final = tout;
    sc_operator_full_state(rs.op, y, rs.phi);
    if (sink && emit(&rs, sink, sink_ctx, tout, err, errlen)) {
      st = SC_ERR_IO;
      snprintf(report->reason, sizeof report->reason, "%s", err);
      break;
    }
    const double e = max_sum_error(c, rs.phi);
    if (e > report->max_sum_error) report->max_sum_error = e;
    copy_stats(it, &earlier, report);
    /* a checkpoint at the first output at or after each multiple of
     * checkpoint_every, at the end, and where a signal asks to stop */
    const int last = k == nout + extra, stop = stop_asked(&R);
    if (io->checkpoint_sink && (stop || (c->checkpoint_every > 0 && (tout >= next_ck * (1 - 1e-12) || last)))) {
      next_ck = next_checkpoint(tout, c->checkpoint_every);
      if (take_checkpoint(&R, io, &sr, k <= nout ? k + 1 : nout + 1, next_event, stop ? (int)*options->stop : 0,
                          rs.wall0, ck)) {
        st = SC_ERR_IO;
        snprintf(report->reason, sizeof report->reason, "%s", err);
        break;
      }
    }
    if (options->restart_at > 0 && tout == options->restart_at && !last && runner_restart(&R, tout, ierr, sizeof ierr)) {
      st = SC_ERR_RUN;
      snprintf(report->reason, sizeof report->reason, "%s", ierr);
      break;
    }
    if (stop && !last) {
      st = SC_INTERRUPTED;
      break;
    }
    show_progress(&rs, tout, report->steps, report->t_checkpoint, 0);
  }
done_loop:
  free(moved);
  runner_free(&R);
  if (it) copy_stats(it, &earlier, report);
  show_progress(&rs, report->t_final, report->steps, report->t_checkpoint, 1);

done:
  if (st == SC_OK) snprintf(report->reason, sizeof report->reason, "completed");
  else if (st == SC_INTERRUPTED)
    snprintf(report->reason, sizeof report->reason, "interrupted by signal %d at t = %.17g", (int)*options->stop,
             report->t_final);
  else if (!report->reason[0]) snprintf(report->reason, sizeof report->reason, "%s", err);
  if (st == SC_INTERRUPTED) report->signal = (int)*options->stop;
  if (mass_drift) {
    const double *yend = it ? sc_integrator_state(it) : y0;
    if (yend) {
      sc_operator_full_state(rs.op, yend, rs.phi);
      species_mass(c, rs.phi, mass1);
      for (int k = 0; k < n; k++) mass_drift[k] = mass0[k] > 0 ? (mass1[k] - mass0[k]) / mass0[k] : mass1[k];
    } else {
      memset(mass_drift, 0, (size_t)n * sizeof *mass_drift);
    }
  }
  if (st == SC_ERR_RUN && report->reason[0]) snprintf(err, errlen, "%s", report->reason);
  report->wall_seconds = now() - rs.wall0 + (ck ? ck->wall_seconds : 0);
  report->status = st;
  {
    const char *names[2 * SC_MAX_TERMS + 3];
    double share[2 * SC_MAX_TERMS + 3];
    const int k = sc_operator_time_shares(rs.op, names, share, &report->rhs_seconds_per_eval);
    report->nterms = k < 16 ? k : 16;
    for (int q = 0; q < report->nterms; q++) {
      snprintf(report->term_names[q], sizeof report->term_names[q], "%s", names[q]);
      report->term_share[q] = share[q];
    }
  }
  sc_integrator_free(&it);
  free(y0);
  free(mass0);
  if (rs.col != rs.phi) free(rs.col);
  return st;
}

sc_status sc_simulate(const sc_scene *scene, const sc_run_options *options, sc_output_sink sink,
                      sc_event_sink event_sink, void *sink_ctx, sc_run_report *report, char *terms, size_t terms_len,
                      double *mass_drift, char *err, size_t errlen) {
  sc_setup setup;
  sc_status st = sc_setup_init(&setup, scene, err, errlen);
  if (st == SC_OK) {
    const sc_sim_io io = {.sink = sink, .event_sink = event_sink, .ctx = sink_ctx};
    st = sc_simulate_setup(&setup, options, &io, report, terms, terms_len, mass_drift, err, errlen);
  } else {
    memset(report, 0, sizeof *report);
    report->status = st;
    report->heun_dt_limit = setup.heun_limit;
    snprintf(report->reason, sizeof report->reason, "%s", err);
    if (mass_drift) memset(mass_drift, 0, (size_t)sc_scene_config(scene)->n * sizeof *mass_drift);
  }
  sc_setup_free(&setup);
  return st;
}
