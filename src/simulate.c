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

/* both act at once: 1/limit = 1/diffusion + 1/convection */
static double heun_limit(sc_operator *op, const sc_config *c, const double *y0, double *ldiff, double *lconv) {
  sc_operator_worst_bscale(op, c->bscale_max); /* shear-rate B: its largest factor over the run */
  sc_operator_explicit_limits(op, y0, ldiff, lconv);
  return 1 / (1 / *ldiff + 1 / *lconv);
}

double sc_scene_heun_limit(const sc_config *c, double *ldiff, double *lconv) {
  sc_operator op;
  if (sc_operator_init(&op, c)) return -1;
  double *y0 = malloc((size_t)sc_operator_size(&op) * sizeof *y0);
  double limit = -1;
  if (y0) {
    sc_initial_state(&op, c, y0);
    limit = heun_limit(&op, c, y0, ldiff, lconv);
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
  const double limit = heun_limit(op, c, y0, &ldiff, &lconv);
  *heun_limit_out = limit;
  if (isnan(limit))
    return sc_scene_error_at(scene, "species", err, errlen,
                             "the local speed cannot be computed on the initial state (LAPACK failed or a value is "
                             "not finite); check the sizes, the law and B");
  if (c->dt <= limit) return SC_OK;
  const int diffusive = ldiff < lconv;
  return sc_scene_error_at(scene, "solver.dt", err, errlen,
                           "dt = %g exceeds the explicit %s limit %.3g of heun at P0 = %g, nz = %d (estimated on the "
                           "initial state: diffusion %.3g, convection %.3g); use a dt below it, or solver.method: %s",
                           c->dt, diffusive ? "diffusion" : "convective", limit, c->P0, c->nz, ldiff, lconv,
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
  double *phi; /* ncells x n full states, scratch */
  double *col; /* nz x n: the recorded column (2D: its own buffer; 1D: phi) */
  char failure[512];
  int progress;
  double wall0, last_progress;
} run_state;

static double now(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* Finite and within [-tol, 1 + tol] in every cell (model.md section 8). */
static int check_state(double t, const double *y, void *ctx) {
  run_state *rs = ctx;
  const sc_config *c = rs->cfg;
  const int n = c->n;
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
  double *y0; /* scratch for restarts */
  sc_integrator_stats *earlier;
  sc_run_report *report;
  sc_event_sink event_sink;
  void *sink_ctx;
  int nroots;
  int *trig, *slot;   /* root r: trigger and species slot */
  int *armed, *dirs, *info;
  double *g, *gprev;
  double *moved; /* n: volume moved per parent of an event (the loop's buffer) */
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

static int runner_roots(runner *R) {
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
  /* armed where the criterion starts below zero: only an upward crossing fires */
  trigger_roots(0, sc_integrator_state(*R->it), R->gprev, R);
  for (r = 0; r < R->nroots; r++) R->armed[r] = R->gprev[r] < 0;
  return runner_arm(R, sc_integrator_state(*R->it));
}

/* heun: the state check, then the criteria, compared with the last step */
static int heun_check(double t, const double *y, void *ctx) {
  runner *R = ctx;
  if (check_state(t, y, R->rs)) return 1;
  if (!R->nroots) return 0;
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
  return hit ? 2 : 0;
}

/* A fresh integrator from rs->phi at time t, its roots armed as they are. */
static int runner_restart(runner *R, double t, char *ierr, size_t ierrlen) {
  const sc_config *c = R->c;
  const int m = sc_operator_m(R->rs->op);
  for (long i = 0; i < c->ncells; i++) memcpy(R->y0 + (size_t)i * m, R->rs->phi + (size_t)i * c->n, (size_t)m * sizeof *R->y0);
  sc_integrator_stats old;
  sc_integrator_get_stats(*R->it, &old);
  add_stats(R->earlier, &old);
  sc_integrator_free(R->it);
  if (sc_integrator_create(R->icfg, R->ode, t, R->y0, R->it, ierr, ierrlen)) return -1;
  if (R->nroots && runner_arm(R, R->y0)) {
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
    const int rc = sc_integrator_advance(*R->it, target, R->icfg->method == SC_METHOD_HEUN ? heun_check : NULL, R,
                                         ierr, ierrlen);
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

sc_status sc_simulate_setup(sc_setup *setup, const sc_run_options *options, sc_output_sink sink,
                            sc_event_sink event_sink, void *sink_ctx, sc_run_report *report, char *terms,
                            size_t terms_len, double *mass_drift, char *err, size_t errlen) {
  static const sc_run_options no_options;
  if (!options) options = &no_options;
  const sc_config *c = setup->cfg;
  memset(report, 0, sizeof *report);
  report->heun_dt_limit = setup->heun_limit;
  const int n = c->n;
  run_state rs = {.cfg = c, .op = &setup->op, .wall0 = now()};
  rs.progress = !options->quiet && isatty(STDERR_FILENO);
  sc_integrator *it = NULL;
  double *const y0 = setup->y0; /* the initial state, then the restarts' scratch */
  double *mass0 = malloc(2 * (size_t)n * sizeof *mass0);
  rs.phi = malloc((size_t)c->ncells * n * sizeof *rs.phi);
  rs.col = c->nx > 1 ? malloc((size_t)c->nz * n * sizeof *rs.col) : rs.phi;
  sc_status st = SC_OK;
  if (!mass0 || !rs.phi || !rs.col) {
    snprintf(err, errlen, "out of memory setting up the run");
    free(mass0);
    if (rs.col != rs.phi) free(rs.col);
    free(rs.phi);
    return SC_ERR_RUN;
  }
  double *mass1 = mass0 + n;
  rs.op->hook = options->rhs_hook;
  rs.op->hook_data = options->hook_data;
  if (terms) sc_operator_terms(rs.op, terms, terms_len);
  species_mass(c, c->phi0, mass0);

  sc_integrator_config icfg;
  sc_integrator_config_from(c, &icfg);
  sc_ode ode;
  sc_ode_from_operator(rs.op, &ode);
  if (sc_integrator_create(&icfg, &ode, 0.0, y0, &it, err, errlen)) {
    st = SC_ERR_RUN;
    goto done;
  }
  sc_operator_full_state(rs.op, y0, rs.phi);
  if (sink && emit(&rs, sink, sink_ctx, 0.0, err, errlen)) {
    st = SC_ERR_IO;
    goto done;
  }
  report->max_sum_error = max_sum_error(c, rs.phi);

  /* outputs at k * output_dt and at t_end; breakage events stop the
   * integrator at their time, change the state and start it again there */
  const long nout = (long)floor(c->t_end / c->output_dt * (1 + 1e-12));
  const int extra = nout * c->output_dt < c->t_end * (1 - 1e-12);
  sc_integrator_stats earlier = {0};
  int next_event = 0;
  double *moved = c->nevents || c->ntriggers ? malloc((size_t)n * sizeof *moved) : NULL; /* per parent of one event */
  runner R = {&rs, c, &it, &icfg, &ode, y0, &earlier, report, event_sink, sink_ctx, 0, NULL, NULL, NULL, NULL, NULL, NULL,
              NULL, moved, err, errlen};
  if (c->ntriggers && runner_roots(&R)) {
    snprintf(err, errlen, "out of memory");
    st = SC_ERR_RUN;
    goto done_loop;
  }
  for (long k = 1; k <= nout + extra; k++) {
    const double tout = k <= nout ? (double)k * c->output_dt : c->t_end;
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
    show_progress(&rs, tout, report->steps, 0);
  }
done_loop:
  free(moved);
  runner_free(&R);
  if (it) copy_stats(it, &earlier, report);
  show_progress(&rs, report->t_final, report->steps, 1);

done:
  if (st == SC_OK) snprintf(report->reason, sizeof report->reason, "completed");
  else if (!report->reason[0]) snprintf(report->reason, sizeof report->reason, "%s", err);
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
  report->wall_seconds = now() - rs.wall0;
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
  free(mass0);
  if (rs.col != rs.phi) free(rs.col);
  free(rs.phi);
  return st;
}

sc_status sc_simulate(const sc_scene *scene, const sc_run_options *options, sc_output_sink sink,
                      sc_event_sink event_sink, void *sink_ctx, sc_run_report *report, char *terms, size_t terms_len,
                      double *mass_drift, char *err, size_t errlen) {
  sc_setup setup;
  sc_status st = sc_setup_init(&setup, scene, err, errlen);
  if (st == SC_OK) {
    st = sc_simulate_setup(&setup, options, sink, event_sink, sink_ctx, report, terms, terms_len, mass_drift, err,
                           errlen);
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
