/* The time loop's rules (docs/numerics.md, "Events and the time loop"),
 * each on a column where nothing moves but the jumps (C = 1e15, D = 0, no
 * pressure term), so every number is a hand calculation:
 *
 * 1. Triggers see jumps. Species L, S, D; B_LS = 0.5, B_LD = 1 (pairs not
 *    named are 0). The load per grain is p (1 + sum_mu B_num phi_mu), p =
 *    P0 + 1 - z, largest at the bottom cell (z = 0.05, p = 1.45):
 *      S: p (1 - 0.5 phi_L),  L: p (1 + 0.5 phi_S + phi_D).
 *    From phi = (0.6, 0.4, 0), a scheduled event at t = 0.5 breaks half of L
 *    into D: S's load at the bottom goes 1.015 -> 1.2325, over its strength
 *    1.2, so the S trigger fires at t = 0.5 (only there: cell 1 has 1.1475).
 *    Breaking half of S there into D lifts L's load at the bottom from
 *    2.175 to 2.32, over its strength 2.25: the L trigger (listed first, so
 *    it was evaluated before S broke) fires in the second round, at the same
 *    time. Before the jump nothing changes, so without this rule neither fires.
 *    A reversal's jump (when: reversal breaking half of L) does the same.
 * 2. A criterion above its threshold at t = 0 fires at t = 0 (S's strength 1.0).
 * 3. Times that coincide are one time: events at 0.35 and 0.6 with outputs
 *    every 0.05 (7 x 0.05 = 0.35000000000000003, 12 x 0.05 =
 *    0.6000000000000001), and 100 events every 1e-4 with outputs every
 *    1e-3: every method runs, every event is applied once, phi_L is
 *    0.6 (1 - f)^N exactly as the events say.
 * 4. solver.dt: auto with scheduled events (the thesis' quad-disperse case):
 *    the step divides every event time, which is hit; and on a column whose
 *    states need a smaller step than its start (a step from the initial
 *    state's estimate fails the stability re-check at t = 0.53) the run
 *    completes, below the hand-computed bound over every state. */
#include <stdlib.h>
#include <string.h>

#include "auto_dt.h"
#include "simulate.h"
#include "support.h"

/* the frozen column with its time block (no first step for the adaptive
 * methods: with one, ARKODE and CVODE skip the check that refuses a stop
 * time a few ulps away, and the loop's merging of times goes untested) */
static void frozen(char *buf, size_t len, const char *time) {
  snprintf(buf, len,
           "name: frozen\n"
           "species: {sizes: [1.5, 1.0, 0.5], names: [L, S, D], B: [[0, 0.5, 1], [-0.5, 0, 0], [-1, 0, 0]]}\n"
           "flux: {pressure: off}\nparams: {C: 1e15, D: 0, P0: 0.5}\ngrid: {nz: 10}\n"
           "initial: {phi: [0.6, 0.4, 0]}\ntime: %s\nsolver: {method: erk, rtol: 1e-10, atol: 1e-13}\n",
           time);
}

typedef struct {
  double t[256], volume[256];
  int cells[256], species[256], n;
  char kind[256][16];
} log_t;

/* what a run hands back: its outputs and its events (sc_simulate has one context for both sinks) */
typedef struct {
  sc_history h;
  log_t *l;
} sinks;

static int keep(void *ctx, double t, const double *phi, const double *field, char *err, size_t errlen) {
  return sc_history_sink(&((sinks *)ctx)->h, t, phi, field, err, errlen);
}

static int record(void *ctx, double t, const char *kind, int species, int cells, double volume, char *err,
                  size_t errlen) {
  log_t *l = ((sinks *)ctx)->l;
  (void)err, (void)errlen;
  if (l->n < 256) {
    l->t[l->n] = t, l->volume[l->n] = volume, l->cells[l->n] = cells, l->species[l->n] = species;
    snprintf(l->kind[l->n], sizeof l->kind[0], "%s", kind);
  }
  l->n++;
  return 0;
}

static const char *methods[4] = {"erk", "imex", "bdf", "heun"};

/* runs scene text with its events and the method (heun at the step
 * heun_dt); the final state's phi_L at the top cell into *phi_top */
static sc_status run(const char *text, const char *events, int method, const char *heun_dt, log_t *l, double *phi_top,
                     char *err, size_t errlen) {
  char m[64], dt[64], *ev = malloc(strlen(events) + 32);
  snprintf(m, sizeof m, "solver.method=%s", methods[method]);
  snprintf(dt, sizeof dt, "solver.dt=%s", heun_dt);
  sprintf(ev, "breakage=%s", events);
  const char *sets[] = {m, ev, dt};
  sc_scene *s = t_scene(text, sets, methods[method][0] == 'h' ? 3 : 2);
  const sc_config *c = sc_scene_config(s);
  sinks k = {.h = {.frame = (size_t)c->nz * c->n}, .l = l};
  sc_run_report rep;
  const sc_run_options opt = {.quiet = 1};
  memset(l, 0, sizeof *l);
  const sc_status st = sc_simulate(s, &opt, keep, record, &k, &rep, NULL, 0, NULL, err, errlen);
  if (phi_top && k.h.count > 0) *phi_top = k.h.data[k.h.len - (size_t)c->n]; /* the top cell's L of the last output */
  free(k.h.data);
  free(ev);
  sc_scene_free(&s);
  return st;
}

int main(void) {
  char err[1024], base[1024];
  log_t l;
  frozen(base, sizeof base, "{t_end: 1, output_dt: 0.1}");
  /* 1. a scheduled jump lifts S over its strength; S's break lifts L over its own in a second round */
  const char *chain = "{fragments: {to: D}, events: ["
                      "{when: load, species: [L], strength: {sigma_ref: 2.25, d_ref: 1.5}, fraction: 0.5},"
                      "{when: load, species: [S], strength: {sigma_ref: 1.2, d_ref: 1.0}, fraction: 0.5},"
                      "{at: [0.5], from: [L], fraction: 0.5}]}";
  for (int k = 0; k < 4; k++) {
    EXPECT(run(base, chain, k, "0.001", &l, NULL, err, sizeof err) == SC_OK, "%s: %s", methods[k], err);
    printf("%-4s: %d events:", methods[k], l.n);
    for (int j = 0; j < l.n && j < 4; j++) printf(" %s %s at %.17g in %d cells;", l.kind[j], j == 0 ? "L" : j == 1 ? "S" : "L", l.t[j], l.cells[j]);
    printf("\n");
    EXPECT(l.n == 3, "%s: %d events, expected the scheduled one and both triggers", methods[k], l.n);
    if (l.n != 3) continue;
    EXPECT(!strcmp(l.kind[0], "scheduled") && l.species[0] == 0 && l.cells[0] == 10, "%s: first %s", methods[k], l.kind[0]);
    EXPECT(!strcmp(l.kind[1], "load") && l.species[1] == 1 && l.cells[1] == 1, "%s: second %s of %d in %d cells", methods[k],
           l.kind[1], l.species[1], l.cells[1]);
    EXPECT(!strcmp(l.kind[2], "load") && l.species[2] == 0 && l.cells[2] == 1, "%s: third %s of %d in %d cells", methods[k],
           l.kind[2], l.species[2], l.cells[2]);
    for (int j = 0; j < 3; j++) EXPECT_NEAR(l.t[j], 0.5, 1e-9);
    /* volumes (means over the 10 cells): 0.3 of L; half of S's 0.4 in one cell; half of L's 0.3 in one cell */
    EXPECT_NEAR(l.volume[0], 0.3, 1e-15);
    EXPECT_NEAR(l.volume[1], 0.02, 1e-15);
    EXPECT_NEAR(l.volume[2], 0.015, 1e-15);
  }
  /* ... and a reversal's jump (u_s = sin(pi t / 0.5) changes sign at 0.5) lifts S over its strength the same way */
  {
    char rev[1024];
    frozen(rev, sizeof rev, "{t_end: 0.75, output_dt: 0.05}");
    strcat(rev, "velocity: {profile: cyclic, U: 1, T: 0.5}\n");
    for (int k = 0; k < 4; k++) {
      EXPECT(run(rev, "{fragments: {to: D}, events: [{when: reversal, from: [L], fraction: 0.5},"
                      "{when: load, species: [S], strength: {sigma_ref: 1.2, d_ref: 1.0}, fraction: 0.5}]}",
                 k, "0.001", &l, NULL, err, sizeof err) == SC_OK, "%s: %s", methods[k], err);
      EXPECT(l.n == 2 && !strcmp(l.kind[0], "reversal") && !strcmp(l.kind[1], "load") && l.cells[1] == 1,
             "%s: %d events (expected the reversal and the load it causes, in 1 cell)", methods[k], l.n);
      if (l.n == 2) {
        EXPECT_NEAR(l.t[1], l.t[0], 0);
        EXPECT_NEAR(l.t[0], 0.5, 1e-9);
      }
    }
  }
  /* 2. above its threshold at t = 0: fires at t = 0, once (the break lifts S's load no further: it stays disarmed) */
  for (int k = 0; k < 4; k++) {
    EXPECT(run(base, "{fragments: {to: D}, events: [{when: load, species: [S], strength: {sigma_ref: 1.0}, fraction: 0.1}]}",
               k, "0.001", &l, NULL, err, sizeof err) == SC_OK, "%s: %s", methods[k], err);
    EXPECT(l.n == 1 && l.t[0] == 0 && l.cells[0] == 1, "%s: %d events, the first at %g in %d cells (expected t = 0, 1 cell)",
           methods[k], l.n, l.n ? l.t[0] : -1, l.n ? l.cells[0] : -1);
  }
  /* 3. coinciding times: every event applied once, at its time, for every method */
  struct {
    const char *events, *time, *dt;
    int count;
    double t_last, f;
  } co[] = {
      {"{fragments: {to: D}, events: [{at: [0.35, 0.6], from: [L], fraction: 0.1}]}", "{t_end: 1, output_dt: 0.05}", "0.001", 2, 0.6, 0.1},
      {"{fragments: {to: D}, events: [{every: 0.3, from: [L], fraction: 0.1}]}", "{t_end: 1, output_dt: 0.01}", "0.001", 3, 0.9, 0.1},
      {"{fragments: {to: D}, events: [{every: 1e-4, from: [L], fraction: 0.001}]}", "{t_end: 0.01, output_dt: 0.001}", "1e-5", 100, 0.01, 0.001},
  };
  for (size_t q = 0; q < sizeof co / sizeof co[0]; q++)
    for (int k = 0; k < 4; k++) {
      char text[1024];
      frozen(text, sizeof text, co[q].time);
      double top = -1;
      const sc_status st = run(text, co[q].events, k, co[q].dt, &l, &top, err, sizeof err);
      EXPECT(st == SC_OK, "coinciding times %zu, %s: %s", q, methods[k], err);
      EXPECT(l.n == co[q].count, "coinciding times %zu, %s: %d events, expected %d", q, methods[k], l.n, co[q].count);
      if (l.n >= 1 && l.n <= 256) EXPECT_NEAR(l.t[l.n - 1], co[q].t_last, 1e-9);
      EXPECT_NEAR(top, 0.6 * pow(1 - co[q].f, co[q].count), 1e-12);
    }
  /* 4. solver.dt: auto with scheduled events (thesis 5.3): dt divides 0.05, 0.1 and 0.2, and they are hit */
  {
    const char *sets[] = {"solver.dt=auto", "time.t_end=0.3"};
    sc_scene *s = NULL;
    EXPECT(sc_scene_load("../../cases/thesis/quad_breakage.yaml", sets, 2, &s, err, sizeof err) == SC_OK, "%s", err);
    if (s) {
      EXPECT(sc_scene_resolve_dt(s, err, sizeof err) == SC_OK, "%s", err);
      const sc_config *c = sc_scene_config(s);
      printf("quad_breakage with dt: auto: dt = %.17g\n", c->dt);
      const double ev[3] = {0.05, 0.1, 0.2};
      for (int j = 0; j < 3; j++) EXPECT(fabs(ev[j] / c->dt - nearbyint(ev[j] / c->dt)) < 1e-9, "%g / dt = %.17g", ev[j], ev[j] / c->dt);
      sc_run_report rep;
      memset(&l, 0, sizeof l);
      sinks k = {.l = &l};
      const sc_run_options opt = {.quiet = 1};
      EXPECT(sc_simulate(s, &opt, NULL, record, &k, &rep, NULL, 0, NULL, err, sizeof err) == SC_OK, "%s", err);
      EXPECT(l.n == 9, "%d event rows (3 times x 3 parents)", l.n);
      for (int j = 0; j < l.n && j < 9; j++) EXPECT_NEAR(l.t[j], ev[j / 3], 1e-9);
      sc_scene_free(&s);
    }
  }
  /* ... and a column whose states need a smaller step than its start: B = 0.9, P0 = 0.1; the bound's
   * diffusion part by hand, (B phi)_large <= 0.9 on the simplex: K = (P0 + 1 - dz)(1 + 0.9) / C */
  {
    const char *sets[] = {"solver.dt=auto"};
    sc_scene *s = t_scene("name: drift\nspecies: {sizes: [2, 1], names: [large, small], B: [[0, 0.9], [-0.9, 0]]}\n"
                          "flux: {pressure: total}\nparams: {C: 1, D: 0, P0: 0.1}\ngrid: {nz: 20}\n"
                          "initial: {phi: [0.9, 0.1]}\ntime: {t_end: 2, output_dt: 0.1}\nsolver: {method: heun, dt: 0.001}\n",
                          sets, 1);
    EXPECT(sc_scene_resolve_dt(s, err, sizeof err) == SC_OK, "%s", err);
    const double dz = 0.05, ldiff = dz * dz / (2 * (0.1 + 1 - dz) * 1.9);
    const sc_config *c = sc_scene_config(s);
    printf("drift column with dt: auto: dt = %.17g, 0.9 x the diffusion bound %.17g\n", c->dt, 0.9 * ldiff);
    EXPECT(c->dt <= 0.9 * ldiff, "dt = %.17g above 0.9 x %.17g", c->dt, ldiff);
    sc_run_report rep;
    const sc_run_options opt = {.quiet = 1};
    EXPECT(sc_simulate(s, &opt, NULL, NULL, NULL, &rep, NULL, 0, NULL, err, sizeof err) == SC_OK, "%s", err);
    sc_scene_free(&s);
  }
  return t_finish("test_timeloop");
}
