/* State-triggered breakage (when: load) found by rootfinding.
 * A case with a crossing time in closed form: three classes L, S, D with only
 * B_LS = 0.5 (so S's load is p (1 - 0.5 phi_L)), no transport (C = 1e9,
 * D = 0, no pressure term), and L crushing into D at the constant rate
 * k = 0.5, phi_L = 0.6 exp(-k t). S's largest load, at the bottom cell
 * (p = P0 + 1 - z_0 = 1.45), reaches its strength 1.2 at
 *   t* = -(1/k) ln((1 - sigma / p) / (B phi_L0)).
 * erk, imex and bdf must find t* to the root tolerance; heun fires at the
 * first step boundary after it. The load keeps rising after the jump, so the
 * event fires exactly once (re-arming needs a fall below zero first).
 * when: reversal fires at each zero of the cyclic top-plate velocity
 * u_s(t) = U sin(pi t / T): erk, imex and bdf find them to 1e-10, heun at the
 * step boundary at or after each. */
#include <stdlib.h>
#include <string.h>

#include "simulate.h"
#include "support.h"

static const char *scene_text =
    "name: trig\n"
    "species: {sizes: [1.5, 1.0, 0.5], names: [L, S, D], B: [[0, 0.5, 0], [-0.5, 0, 0], [0, 0, 0]]}\n"
    "flux: {pressure: off}\nparams: {C: 1e9, D: 0, P0: 0.5}\ngrid: {nz: 10}\n"
    "initial: {phi: [0.6, 0.4, 0]}\ntime: {t_end: 3, output_dt: 0.1}\n"
    "solver: {method: erk, rtol: 1e-10, atol: 1e-13, dt: 0.001}\n"
    "breakage:\n  fragments: {to: D}\n  rates: {k0: 0.5, exponent: 0, strength: {sigma_ref: 100}}\n"
    "  events: [{when: load, species: [S], strength: {sigma_ref: 1.2, d_ref: 1.0}, fraction: 0.1}]\n";

typedef struct {
  double t[16];
  int cells[16], n;
  char kind[16][16];
} log_t;

static int record(void *ctx, double t, const char *kind, int species, int cells, double volume, char *err,
                  size_t errlen) {
  log_t *l = ctx;
  (void)species, (void)volume, (void)err, (void)errlen;
  if (l->n < 16) {
    l->t[l->n] = t;
    l->cells[l->n] = cells;
    snprintf(l->kind[l->n], sizeof l->kind[0], "%s", kind);
    l->n++;
  }
  return 0;
}

int main(void) {
  const double exact = -log((1 - 1.2 / 1.45) / (0.5 * 0.6)) / 0.5;
  const char *methods[4] = {"erk", "imex", "bdf", "heun"};
  for (int k = 0; k < 4; k++) {
    char m[64];
    snprintf(m, sizeof m, "solver.method=%s", methods[k]);
    const char *sets[] = {m};
    sc_scene *s = t_scene(scene_text, sets, 1);
    log_t l = {.n = 0};
    sc_run_report rep;
    char err[1024];
    const sc_run_options opt = {.quiet = 1};
    EXPECT(sc_simulate(s, &opt, NULL, record, &l, &rep, NULL, 0, NULL, err, sizeof err) == SC_OK, "%s", err);
    printf("%-4s: %d load event(s), at t = %.15f (exact %.15f, offset %.2e), in %d cell(s)\n", methods[k], l.n, l.t[0],
           exact, l.t[0] - exact, l.cells[0]);
    EXPECT(l.n == 1 && !strcmp(l.kind[0], "load"), "%s: %d events (the criterion stays above zero: fires once)", methods[k],
           l.n);
    EXPECT(l.cells[0] == 1, "%s: only the bottom cell is over its strength at the crossing (%d)", methods[k], l.cells[0]);
    if (k < 3) EXPECT(fabs(l.t[0] - exact) <= 1e-7, "%s: root at %.15f, exact %.15f", methods[k], l.t[0], exact);
    else EXPECT(l.t[0] >= exact && l.t[0] - exact <= 0.001 + 1e-12, "heun fires at the step after %.6f: %.6f", exact, l.t[0]);
    sc_scene_free(&s);
  }
  /* when: reversal fires at every zero of u_s(t) = U sin(pi t / T): t = 0.5, 1, 1.5, 2 for T = 0.5 */
  for (int k = 0; k < 4; k++) {
    char m[64];
    snprintf(m, sizeof m, "solver.method=%s", methods[k]);
    const char *sets[] = {m};
    sc_scene *s = t_scene("name: rev\nspecies: {sizes: [1.5, 1.2, 1.0], names: [L, M, S]}\nparams: {C: 2, D: 0.2, P0: 0.5}\n"
                          "grid: {nz: 10}\ninitial: {phi: [0.3, 0.3, 0.4]}\ntime: {t_end: 2.25, output_dt: 0.05}\n"
                          "solver: {method: erk, dt: 0.001, rtol: 1e-8, atol: 1e-11}\nvelocity: {profile: cyclic, U: 2, T: 0.5}\n"
                          "breakage: {fragments: {to: S}, events: [{when: reversal, from: [L], fraction: 0.02}]}\n",
                          sets, 1);
    log_t l = {.n = 0};
    sc_run_report rep;
    char err[1024];
    const sc_run_options opt = {.quiet = 1};
    EXPECT(sc_simulate(s, &opt, NULL, record, &l, &rep, NULL, 0, NULL, err, sizeof err) == SC_OK, "%s", err);
    double worst = 0;
    for (int j = 0; j < l.n; j++) worst = fmax(worst, l.t[j] - 0.5 * (j + 1));
    printf("%-4s: %d reversal events, latest %.3g after its zero of u_s\n", methods[k], l.n, worst);
    EXPECT(l.n == 4, "%s: %d reversal events (zeros at 0.5, 1, 1.5, 2)", methods[k], l.n);
    for (int j = 0; j < l.n; j++) {
      const double d = l.t[j] - 0.5 * (j + 1);
      if (k < 3) EXPECT(fabs(d) <= 1e-10, "%s: reversal at %.17g", methods[k], l.t[j]);
      else EXPECT(d >= -1e-12 && d <= 0.001 + 1e-12, "heun: reversal at %.17g", l.t[j]);
      EXPECT(!strcmp(l.kind[j], "reversal") && l.cells[j] == 10, "kind %s, cells %d", l.kind[j], l.cells[j]);
    }
    sc_scene_free(&s);
  }
  return t_finish("test_triggers");
}
