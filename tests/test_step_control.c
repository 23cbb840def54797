/* The step-control and Newton keys (solver.adaptivity, error_bias, safety,
 * max_efail_growth, max_cfail_growth, max_newton_iters, newton_conv_coef,
 * adaptivity_order, max_growth, step_hold, jacobian_frequency)
 * reach the integrator: each, set away from its default through the scene,
 * changes the integrator's own counters (in the direction the setting
 * must move them where that is certain: a larger error bias or a smaller
 * safety factor takes more imex steps, one Newton iteration fails more
 * often than three), and the defaults written out give the same counters as the
 * keys left unset. A key the integrator ignored would leave the counters
 * exactly those of the default. */
#include <stdlib.h>
#include <string.h>

#include "simulate.h"
#include "support.h"

/* a stiff bi-disperse column: the Newton iterations and the controller both work */
static const char *scene_text =
    "name: step_control\n"
    "species: {sizes: [1.5, 1.0]}\n"
    "params: {C: 2, D: 0.1, P0: 100}\n"
    "grid: {nz: 40}\n"
    "initial:\n"
    "  layers:\n"
    "    - {top: 0.5, phi: [0, 1]}\n"
    "    - {top: 1, phi: [1, 0]}\n"
    "time: {t_end: 0.1}\n"
    "solver: {method: imex, rtol: 1e-4, atol: 1e-9, local_speed: field}\n";

/* library: leave every step-control and Newton setting to SUNDIALS (no setter called) */
static sc_integrator_stats run_lib(const char *method, const char *set, const char *set2, const char *set3,
                                   int library) {
  char mset[64];
  snprintf(mset, sizeof mset, "solver.method=%s", method);
  const char *sets[4] = {mset, set, set2, set3};
  sc_scene *s = t_scene(scene_text, sets, set3 ? 4 : set2 ? 3 : set ? 2 : 1);
  const sc_config *c = sc_scene_config(s);
  sc_operator op;
  sc_operator_init(&op, c);
  sc_integrator_config icfg;
  sc_integrator_config_from(c, &icfg);
  if (library) {
    icfg.adaptivity = icfg.adaptivity_order = 0;
    icfg.max_growth = icfg.step_hold = 0;
    icfg.error_bias = icfg.safety = icfg.max_efail_growth = icfg.max_cfail_growth = icfg.newton_conv_coef = 0;
    icfg.max_newton_iters = 0;
  }
  sc_ode ode;
  sc_ode_from_operator(&op, &ode);
  sc_integrator *it = NULL;
  char err[1024];
  sc_integrator_stats st;
  memset(&st, 0, sizeof st);
  if (sc_integrator_create(&icfg, &ode, 0, c->phi0, &it, err, sizeof err) ||
      sc_integrator_advance(it, c->t_end, NULL, NULL, err, sizeof err)) {
    fprintf(stderr, "FAIL: %s with %s %s: %s\n", method, set ? set : "defaults", set2 ? set2 : "", err);
    exit(1);
  }
  sc_integrator_get_stats(it, &st);
  sc_integrator_free(&it);
  sc_operator_free(&op);
  sc_scene_free(&s);
  return st;
}

static sc_integrator_stats run2(const char *method, const char *set, const char *set2) {
  return run_lib(method, set, set2, NULL, 0);
}
static sc_integrator_stats run(const char *method, const char *set) { return run_lib(method, set, NULL, NULL, 0); }

static int same(const sc_integrator_stats *a, const sc_integrator_stats *b) {
  return a->steps == b->steps && a->error_test_fails == b->error_test_fails && a->conv_fails == b->conv_fails &&
         a->rhs_explicit == b->rhs_explicit && a->rhs_implicit == b->rhs_implicit && a->newton_iters == b->newton_iters;
}

static void print(const char *label, const sc_integrator_stats *s) {
  printf("%-40s steps %ld, error-test fails %ld, Newton fails %ld, RHS %ld + %ld, Newton iterations %ld\n", label,
         s->steps, s->error_test_fails, s->conv_fails, s->rhs_explicit, s->rhs_implicit, s->newton_iters);
}

int main(void) {
  const sc_integrator_stats imex = run("imex", NULL);
  print("imex defaults", &imex);
  /* the keys' defaults are SUNDIALS' own (but for imex's Jacobian age,
   * which run_lib leaves at imex's own default too): the same run as no
   * setter called */
  const char *methods[3] = {"imex", "bdf", "erk"};
  for (int k = 0; k < 3; k++) {
    const sc_integrator_stats a = run(methods[k], NULL), b = run_lib(methods[k], NULL, NULL, NULL, 1);
    EXPECT(same(&a, &b), "%s: the keys' defaults give %ld steps, SUNDIALS' own %ld", methods[k], a.steps, b.steps);
  }
  /* the defaults written out in the scene: the same run */
  const char *defaults[] = {"solver.adaptivity=pid", "solver.error_bias=1.5", "solver.safety=0.96",
                            "solver.max_efail_growth=0.3", "solver.max_cfail_growth=0.25",
                            "solver.max_newton_iters=3", "solver.newton_conv_coef=0.01",
                            "solver.adaptivity_order=embedding", "solver.max_growth=20", "solver.step_hold=1.5",
                            "solver.jacobian_frequency=1"};
  for (size_t k = 0; k < sizeof defaults / sizeof *defaults; k++) {
    const sc_integrator_stats d = run("imex", defaults[k]);
    EXPECT(same(&d, &imex), "%s changed the default run (%ld steps against %ld)", defaults[k], d.steps, imex.steps);
  }
  /* a larger error bias shrinks every step: more steps */
  sc_integrator_stats s = run("imex", "solver.error_bias=4");
  print("error_bias 4", &s);
  EXPECT(s.steps > imex.steps * 1.2, "error_bias 4: %ld steps, defaults %ld", s.steps, imex.steps);
  /* a smaller safety factor, the same */
  s = run("imex", "solver.safety=0.5");
  print("safety 0.5", &s);
  EXPECT(s.steps > imex.steps * 1.2, "safety 0.5: %ld steps, defaults %ld", s.steps, imex.steps);
  /* another controller: other steps */
  s = run("imex", "solver.adaptivity=i");
  print("adaptivity i", &s);
  EXPECT(!same(&s, &imex), "adaptivity i gave the default run");
  /* the exponents over the method's order (4 for ark324's error estimate, not 3): other steps */
  s = run("imex", "solver.adaptivity_order=method");
  print("adaptivity_order method", &s);
  EXPECT(!same(&s, &imex), "adaptivity_order method gave the default run");
  /* no step held: the controller's step after every step, so a different run */
  s = run("imex", "solver.step_hold=1");
  print("step_hold 1", &s);
  EXPECT(!same(&s, &imex), "step_hold 1 gave the default run");
  /* growth at most 3 per step (20 by default): other steps */
  s = run("imex", "solver.max_growth=3");
  print("max_growth 3", &s);
  EXPECT(!same(&s, &imex), "max_growth 3 gave the default run");
  /* one Newton iteration per stage cannot converge as often as three: more convergence failures */
  s = run("imex", "solver.max_newton_iters=1");
  print("max_newton_iters 1", &s);
  EXPECT(s.conv_fails > imex.conv_fails, "max_newton_iters 1: %ld convergence failures, defaults %ld", s.conv_fails,
         imex.conv_fails);
  /* a looser Newton tolerance: fewer Newton iterations per stage */
  s = run("imex", "solver.newton_conv_coef=0.5");
  print("newton_conv_coef 0.5", &s);
  EXPECT((double)s.newton_iters / (double)s.rhs_implicit < (double)imex.newton_iters / (double)imex.rhs_implicit ||
             s.newton_iters < imex.newton_iters,
         "newton_conv_coef 0.5: %ld Newton iterations, defaults %ld", s.newton_iters, imex.newton_iters);
  /* the growth limit after a convergence failure acts only where Newton
   * fails: with one iteration it fails often, and a deeper cut per failure
   * changes the steps */
  const sc_integrator_stats n1 = run("imex", "solver.max_newton_iters=1");
  s = run2("imex", "solver.max_newton_iters=1", "solver.max_cfail_growth=0.05");
  print("max_newton_iters 1, max_cfail_growth 0.05", &s);
  EXPECT(n1.conv_fails > 0 && !same(&s, &n1), "max_cfail_growth 0.05 gave the run of 0.25 (%ld steps)", s.steps);
  /* the Jacobian's age: imex evaluates J at every update of the Newton
   * matrix by default; kept for 1000 steps, the updates rescale the old J
   * (fewer evaluations than updates, and another run) */
  printf("imex defaults: %ld Newton-matrix updates, %ld Jacobians\n", imex.lin_setups, imex.jac_evals);
  /* (an update that retries a step after an error-test failure is at the
   * same step number and rescales that step's J: at most one per failure) */
  EXPECT(imex.lin_setups > 3 && imex.jac_evals <= imex.lin_setups &&
             imex.jac_evals >= imex.lin_setups - imex.error_test_fails,
         "imex defaults: %ld Jacobians for %ld Newton-matrix updates, %ld error-test failures", imex.jac_evals,
         imex.lin_setups, imex.error_test_fails);
  s = run("imex", "solver.jacobian_frequency=1000");
  printf("imex jacobian_frequency 1000: %ld updates, %ld Jacobians\n", s.lin_setups, s.jac_evals);
  EXPECT(s.jac_evals < s.lin_setups && !same(&s, &imex), "imex jacobian_frequency 1000: %ld Jacobians for %ld updates",
         s.jac_evals, s.lin_setups);
  /* bdf: the Newton settings through CVODE */
  const sc_integrator_stats bdf = run("bdf", NULL);
  print("bdf defaults", &bdf);
  /* bdf keeps J for CVODE's 51 steps unless told: fewer Jacobians than
   * updates; at 1, one at every update but those that retry a step after
   * an error-test failure at the same step number */
  printf("bdf defaults: %ld Newton-matrix updates, %ld Jacobians\n", bdf.lin_setups, bdf.jac_evals);
  EXPECT(bdf.jac_evals < bdf.lin_setups, "bdf defaults: %ld Jacobians for %ld updates", bdf.jac_evals, bdf.lin_setups);
  s = run("bdf", "solver.jacobian_frequency=51");
  EXPECT(same(&s, &bdf) && s.jac_evals == bdf.jac_evals, "bdf jacobian_frequency 51 (CVODE's default) changed the run");
  s = run("bdf", "solver.jacobian_frequency=1");
  printf("bdf jacobian_frequency 1: %ld updates, %ld Jacobians, %ld + %ld failed steps\n", s.lin_setups, s.jac_evals,
         s.error_test_fails, s.conv_fails);
  EXPECT(s.jac_evals >= s.lin_setups - s.error_test_fails && s.jac_evals <= s.lin_setups &&
             s.jac_evals > 3 * bdf.jac_evals,
         "bdf jacobian_frequency 1: %ld Jacobians for %ld updates (defaults %ld)", s.jac_evals, s.lin_setups,
         bdf.jac_evals);
  s = run("bdf", "solver.max_newton_iters=1");
  print("bdf max_newton_iters 1", &s);
  EXPECT(s.conv_fails > bdf.conv_fails, "bdf max_newton_iters 1: %ld convergence failures, defaults %ld",
         s.conv_fails, bdf.conv_fails);
  s = run("bdf", "solver.newton_conv_coef=0.1");
  EXPECT(same(&s, &bdf), "bdf newton_conv_coef 0.1 (CVODE's default) changed the run");
  s = run("bdf", "solver.newton_conv_coef=0.001");
  print("bdf newton_conv_coef 0.001", &s);
  EXPECT(!same(&s, &bdf), "bdf newton_conv_coef 0.001 gave the default run");
  /* erk: the controller settings (this column is at erk's stability
   * limit, where the step count is not monotone in the bias: only a
   * different run is asserted) */
  const sc_integrator_stats erk = run("erk", NULL);
  print("erk defaults", &erk);
  s = run2("erk", "solver.error_bias=4", NULL);
  print("erk error_bias 4", &s);
  EXPECT(!same(&s, &erk), "erk error_bias 4 gave the default run");
  s = run2("erk", "solver.adaptivity=pi", NULL);
  print("erk adaptivity pi", &s);
  EXPECT(!same(&s, &erk), "erk adaptivity pi gave the default run");
  /* the growth limit after repeated error-test failures. Within its
   * stability interval erk has none on this column, so the first step is
   * set to 1e-5, above the interval (erk's steps here are about 6e-6),
   * which fails the error test twice in a row (larger first steps end in a
   * right-hand side failure, the state no longer finite) */
  const char *big = "solver.dt=1e-5";
  const sc_integrator_stats first = run2("erk", big, NULL);
  print("erk, first step large", &first);
  s = run2("erk", big, "solver.max_efail_growth=0.01");
  print("erk, first step large, max_efail_growth 0.01", &s);
  EXPECT(first.error_test_fails > 1 && !same(&s, &first), "erk max_efail_growth 0.01 gave the default run");
  return t_finish("test_step_control");
}
