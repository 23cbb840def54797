/* Benchmark (not a test): what a law costs as an expression against its
 * built-in counterpart, on the 10-species default scene (cases/default.yaml:
 * nz = 20, total pressure form, D 0.1, eigen local speeds). For each pair it
 * times sc_operator_rhs on the scene's initial state at moving times (best
 * of `repeat` batches of 2000 evaluations, argument 1, default 5) and
 * prints microseconds per evaluation and the ratio expression / built-in:
 *   size-ratio law   the cubic law (B is made at load: no RHS cost either way);
 *   diffusivity      D = 0.1 as an expression (a law at every face);
 *   stress partition eq. 2.15 as an expression (n evaluations per cell);
 *   velocity         the cyclic profile as an expression, with shear-rate B
 *                    (du/dz by its central difference: six evaluations per face);
 *   shear-rate factor B0 + sqrt(gamma_dot) as an expression.
 * Also the whole heun run of each (t_end 2.4, 2400 steps). Argument 2: the
 * local speed (eigen, the scene's, by default; gershgorin or field, where
 * the flux costs 30 to 40 times less and a law's own cost shows). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "numerics/kt.h"
#include "scene/scene.h"
#include "simulate.h"
#include "rhs_timing.h"
#include "support.h" /* t_run: the integrator alone, no files */

static const char *local_speed = "solver.local_speed=eigen";

static sc_scene *load(const char *const *sets, size_t nsets) {
  char err[2048];
  const char *all[8];
  for (size_t k = 0; k < nsets; k++) all[k] = sets[k];
  all[nsets] = local_speed;
  sc_scene *s = NULL;
  if (sc_scene_load(NULL, all, nsets + 1, &s, err, sizeof err)) {
    fprintf(stderr, "%s\n", err);
    exit(2);
  }
  return s;
}

static double per_eval(const char *const *sets, size_t nsets, int repeat) {
  sc_scene *s = load(sets, nsets);
  const sc_config *c = sc_scene_config(s);
  sc_operator op;
  if (sc_operator_init(&op, c)) exit(1);
  const double best = sc_bench_rhs_seconds(&op, c, 2000, repeat, 1e-3);
  sc_operator_free(&op);
  sc_scene_free(&s);
  return best;
}

static double whole_run(const char *const *sets, size_t nsets, int repeat) {
  double best = 1e300;
  for (int r = 0; r < repeat; r++) {
    sc_scene *s = load(sets, nsets);
    const double t0 = sc_bench_now();
    free(t_run(s, NULL, NULL));
    const double dt = sc_bench_now() - t0;
    if (dt < best) best = dt;
    sc_scene_free(&s);
  }
  return best;
}

typedef struct {
  const char *what;
  const char *builtin[4];
  const char *expression[4];
} pair;

int main(int argc, char **argv) {
  const int repeat = argc > 1 ? atoi(argv[1]) : 5;
  char speed[64];
  snprintf(speed, sizeof speed, "solver.local_speed=%s", argc > 2 ? argv[2] : "eigen");
  local_speed = speed;
  /* the cyclic profile with a surface speed small enough that shear-rate B keeps |B| <= 1 */
#define VEL "velocity={profile: cyclic, U: 0.05, T: 1}"
#define VEL_EXPR                                                                                                    \
  "velocity={profile: expression, u: \"0.05*sin(pi*t)*(1+exp(2*(5*cos(2*pi*t)+5.5)/pi))/(1+exp(2*(5*cos(2*pi*t)+5.5)/" \
  "(pi*z)))\"}"
  const pair pairs[] = {
      {"size-ratio law", {"time.t_end=2.4"}, {"time.t_end=2.4", "species.law={expression: \"0.2*(s-4)^2*(s-1)\"}"}},
      {"diffusivity", {"time.t_end=2.4"}, {"time.t_end=2.4", "params.D=0.1+0*dbar"}},
      {"stress partition", {"time.t_end=2.4"}, {"time.t_end=2.4", "flux.stress_partition={expression: phi*(1+Bphi)}"}},
      {"velocity + shear-rate B", {"time.t_end=2.4", VEL, "flux.shear_rate_B={B0: 0.3}"},
       {"time.t_end=2.4", VEL_EXPR, "flux.shear_rate_B={B0: 0.3}"}},
      {"shear-rate factor", {"time.t_end=2.4", VEL, "flux.shear_rate_B={B0: 0.3}"},
       {"time.t_end=2.4", VEL, "flux.shear_rate_B={expression: 0.3+sqrt(gamma_dot)}"}},
  };
  printf("10-species default scene (nz 20, %s), best of %d x 2000 RHS evaluations; whole heun runs t_end 2.4, "
         "best of %d\n", speed, repeat, repeat);
  printf("%-24s %12s %12s %7s %12s %12s %7s\n", "law", "built-in us", "expr us", "ratio", "built-in s", "expr s", "ratio");
  for (size_t k = 0; k < sizeof pairs / sizeof pairs[0]; k++) {
    size_t nb = 0, ne = 0;
    while (nb < 4 && pairs[k].builtin[nb]) nb++;
    while (ne < 4 && pairs[k].expression[ne]) ne++;
    const double tb = per_eval(pairs[k].builtin, nb, repeat), te = per_eval(pairs[k].expression, ne, repeat);
    const double rb = whole_run(pairs[k].builtin, nb, repeat), re = whole_run(pairs[k].expression, ne, repeat);
    printf("%-24s %12.2f %12.2f %7.3f %12.4f %12.4f %7.3f\n", pairs[k].what, 1e6 * tb, 1e6 * te, te / tb, rb, re, re / rb);
  }
  return 0;
}
