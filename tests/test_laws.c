/* Laws given as expressions and the named families (docs/scenes.md,
 * "Expressions"): each built-in law written as an expression gives the
 * built-in run; each family gives its formula (a hand calculation); errors
 * point at the character of the YAML string. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "physics/expr.h"
#include "physics/velocity.h"
#include "support.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

/* a bi-disperse 2D box, not uniform in x (a patch), cyclic shear with shear-rate B */
static const char *box =
    "name: box\n"
    "constants: {U: 0.8, T: 1}\n"
    "species: {sizes: [1.1, 1.0], names: [large, small]}\n"
    "params: {C: 2, D: 0.05, P0: 0.2}\n"
    "flux: {shear_rate_B: {B0: 0.3}}\n"
    "grid: {nz: 16, nx: 6, lx: 2}\n"
    "initial: {phi: [0.5, 0.5], patches: [{x: [0.4, 1.1], z: [0.2, 0.6], phi: [0.9, 0.1]}]}\n"
    "velocity: {profile: cyclic, U: 0.8, T: 1}\n"
    "time: {t_end: 0.6, output_dt: 0.2}\n"
    "solver: {method: heun, dt: 0.0005}\n";

/* the cyclic profile of model.md section 4 as a user would write it: u_s(t) G(beta/(pi z)) / G(beta/pi),
 * G(x) = 1 - tanh x written as 2/(1 + exp(2x)) (no cancellation for large x) */
static const char *cyclic_u =
    "velocity.u=U*sin(pi*t/T)*(1+exp(2*(5*cos(2*pi*t/T)+5.5)/pi))/(1+exp(2*(5*cos(2*pi*t/T)+5.5)/(pi*z)))";

static double *final_state(const char *yaml, const char *const *sets, size_t nsets, size_t *len) {
  sc_scene *s = t_scene(yaml, sets, nsets);
  const sc_config *c = sc_scene_config(s);
  *len = (size_t)c->ncells * c->n;
  double *phi = t_run(s, NULL, NULL);
  sc_scene_free(&s);
  return phi;
}

/* the refusal of a scene: its message contains want */
static void refused(const char *yaml, const char *const *sets, size_t nsets, const char *want) {
  char err[2048] = "";
  sc_scene *s = NULL;
  const sc_status st = sc_scene_load_text(yaml, strlen(yaml), "<t>", sets, nsets, &s, err, sizeof err);
  EXPECT(st == SC_ERR_SCENE && !s, "accepted (wanted '%s')", want);
  sc_scene_free(&s);
  EXPECT(strstr(err, want) != NULL, "message '%s' lacks '%s'", err, want);
}

static void velocity_and_shear_rate(void) {
  size_t len;
  double *ref = final_state(box, NULL, 0, &len);
  /* the profile as an expression: du/dz is then its central difference (expr.h) */
  const char *a[] = {"velocity.profile=expression", cyclic_u};
  double *pa = final_state(box, a, 2, &len);
  EXPECT(t_maxdiff(ref, pa, len) <= 1e-9, "cyclic profile as an expression: max |diff| %.3g", t_maxdiff(ref, pa, len));
  /* the factor B0 + sqrt(gamma_dot) as an expression */
  const char *b[] = {"flux.shear_rate_B={expression: 0.3 + sqrt(gamma_dot)}"};
  double *pb = final_state(box, b, 1, &len);
  EXPECT(t_maxdiff(ref, pb, len) <= 1e-12, "shear-rate factor as an expression: max |diff| %.3g", t_maxdiff(ref, pb, len));
  const char *ab[] = {"velocity.profile=expression", cyclic_u, "flux.shear_rate_B={expression: 0.3 + sqrt(gamma_dot)}"};
  double *pab = final_state(box, ab, 3, &len);
  EXPECT(t_maxdiff(ref, pab, len) <= 1e-9, "both as expressions: max |diff| %.3g", t_maxdiff(ref, pab, len));
  printf("cyclic box against the built-in: profile %.3g, factor %.3g, both %.3g\n", t_maxdiff(ref, pa, len),
         t_maxdiff(ref, pb, len), t_maxdiff(ref, pab, len));
  /* and the run moved: the patch spread (the comparison is not of two initial states) */
  sc_scene *s = t_scene(box, NULL, 0);
  const sc_config *c = sc_scene_config(s);
  EXPECT(t_maxdiff(ref, c->phi0, len) > 1e-2, "the box hardly changed (%.3g)", t_maxdiff(ref, c->phi0, len));
  /* the sampled largest factor is the built-in's within the sampling */
  const double builtin_max = c->bscale_max;
  sc_scene_free(&s);
  s = t_scene(box, ab, 3);
  EXPECT(fabs(sc_scene_config(s)->bscale_max - builtin_max) < 1e-3 * builtin_max, "largest factor %.17g vs %.17g",
         sc_scene_config(s)->bscale_max, builtin_max);
  /* the profile's own values and shear rate against the built-in at points */
  const sc_velocity cyc = {SC_VEL_CYCLIC, 0.8, 1.0816, 1, NULL, NULL, 0};
  for (double t = 0.05; t < 1; t += 0.1)
    for (double z = 0.3; z <= 1; z += 0.1) {
      EXPECT_NEAR(sc_velocity_u(&sc_scene_config(s)->velocity, z, t), sc_velocity_u(&cyc, z, t), 1e-14);
      EXPECT_NEAR(sc_velocity_dudz(&sc_scene_config(s)->velocity, z, t), sc_velocity_dudz(&cyc, z, t),
                  1e-10 * fmax(1, fabs(sc_velocity_dudz(&cyc, z, t))));
    }
  sc_scene_free(&s);
  free(ref);
  free(pa);
  free(pb);
  free(pab);
}

static const char *ten =
    "name: ten\n"
    "species:\n"
    "  sizes: [1, 1.2, 1.275, 1.35, 1.425, 1.5, 1.575, 1.65, 1.725, 1.8]\n"
    "  law: {alpha: 0.2, s0: 4}\n"
    "params: {C: 2, D: 0.1, P0: 0.1}\n"
    "grid: {nz: 20}\n"
    "initial: {phi: [0.1, 0.1, 0.1, 0.1, 0.1, 0.1, 0.1, 0.1, 0.1, 0.1]}\n"
    "time: {t_end: 0.2, output_dt: 0.1}\n"
    "solver: {method: heun, dt: 0.001, local_speed: eigen}\n";

static void size_ratio_laws(void) {
  size_t len;
  double *ref = final_state(ten, NULL, 0, &len);
  const char *a[] = {"species.law={expression: \"0.2*(s-4)^2*(s-1)\"}"};
  double *pa = final_state(ten, a, 1, &len);
  EXPECT(t_maxdiff(ref, pa, len) <= 1e-12, "cubic law as an expression: max |diff| %.3g", t_maxdiff(ref, pa, len));
  /* a constant varied by --set */
  const char *k[] = {"species.law={expression: \"k*(s-4)^2*(s-1)\"}", "constants.k=0.2"};
  double *pk = final_state(ten, k, 2, &len);
  printf("ten species, the cubic law as an expression against the built-in: %.3g\n", t_maxdiff(ref, pa, len));
  EXPECT(t_maxdiff(ref, pk, len) <= 1e-12, "cubic law with k = 0.2 from --set: max |diff| %.3g", t_maxdiff(ref, pk, len));
  const char *k3[] = {"species.law={expression: \"k*(s-4)^2*(s-1)\"}", "constants.k=0.1"};
  sc_scene *s = t_scene(ten, k3, 2);
  const sc_config *c = sc_scene_config(s);
  /* B[9][0] = k (s - 4)^2 (s - 1) at s = 1.8 */
  EXPECT_NEAR(c->B[9 * 10 + 0], 0.1 * 2.2 * 2.2 * 0.8, 1e-15);
  EXPECT_NEAR(c->B[0 * 10 + 9], -0.1 * 2.2 * 2.2 * 0.8, 1e-15);
  sc_scene_free(&s);
  free(ref);
  free(pa);
  free(pk);
}

/* the scene files of cases/laws/ against their formulas by hand */
static sc_scene *case_scene(const char *dir, const char *file) {
  char path[1024], err[2048];
  snprintf(path, sizeof path, "%s/%s", dir, file);
  sc_scene *s = NULL;
  if (sc_scene_load(path, NULL, 0, &s, err, sizeof err)) {
    fprintf(stderr, "FAIL: %s does not load: %s\n", path, err);
    exit(1);
  }
  return s;
}

static void cases(const char *dir) {
  /* log: B = alpha ln(d_large/d_small), sizes [2, 1.5, 1], alpha 0.3 */
  sc_scene *s = case_scene(dir, "size_ratio_log.yaml");
  const sc_config *c = sc_scene_config(s);
  EXPECT_NEAR(c->B[0 * 3 + 2], 0.3 * log(2.0), 1e-15);
  EXPECT_NEAR(c->B[1 * 3 + 2], 0.3 * log(1.5), 1e-15);
  EXPECT_NEAR(c->B[0 * 3 + 1], 0.3 * log(2 / 1.5), 1e-15);
  EXPECT_NEAR(c->B[2 * 3 + 0], -0.3 * log(2.0), 1e-15);
  sc_scene_free(&s);
  /* linear: B = alpha (s - 1), the same sizes, alpha 0.4 */
  s = case_scene(dir, "size_ratio_linear.yaml");
  c = sc_scene_config(s);
  EXPECT_NEAR(c->B[0 * 3 + 2], 0.4, 1e-15);
  EXPECT_NEAR(c->B[1 * 3 + 2], 0.2, 1e-15);
  EXPECT_NEAR(c->B[0 * 3 + 1], 0.4 * (2 / 1.5 - 1), 1e-15);
  sc_scene_free(&s);
  /* the cubic law as an expression: B = 0.2 (1.5 - 4)^2 (1.5 - 1) = 0.625 for sizes [1.5, 1] */
  s = case_scene(dir, "size_ratio_expression.yaml");
  c = sc_scene_config(s);
  EXPECT_NEAR(c->B[1], 0.625, 1e-15);
  sc_scene_free(&s);
  /* couette: u = U z, du/dz = U (U 0.4) */
  s = case_scene(dir, "velocity_couette.yaml");
  c = sc_scene_config(s);
  for (double z = 0; z <= 1; z += 0.125) {
    EXPECT_NEAR(sc_velocity_u(&c->velocity, z, 0.3), 0.4 * z, 1e-16);
    EXPECT_NEAR(sc_velocity_dudz(&c->velocity, z, 0.3), 0.4, 1e-12);
  }
  EXPECT_NEAR(sc_velocity_max_speed(&c->velocity), 1.1 * 0.4, 1e-15); /* 10 % over the sampled largest |u| */
  /* shear-rate B with a constant factor B0 + sqrt(0.4) everywhere */
  EXPECT_NEAR(c->bscale_max, 0.2 + sqrt(0.4), 1e-6);
  sc_scene_free(&s);
  /* exponential: u = U exp(-(1 - z)/ell), U 0.5, ell 0.25 */
  s = case_scene(dir, "velocity_exponential.yaml");
  c = sc_scene_config(s);
  for (double z = 0; z <= 1; z += 0.125) {
    EXPECT_NEAR(sc_velocity_u(&c->velocity, z, 0), 0.5 * exp(-(1 - z) / 0.25), 1e-15);
    EXPECT_NEAR(sc_velocity_dudz(&c->velocity, z, 0), 2 * exp(-(1 - z) / 0.25), 1e-11);
  }
  sc_scene_free(&s);
  /* expression: u = U z^2 (1 + sin(2 pi t)) in the constant U 0.3 */
  s = case_scene(dir, "velocity_expression.yaml");
  c = sc_scene_config(s);
  for (double t = 0; t < 1; t += 0.2)
    for (double z = 0.125; z <= 1; z += 0.125) {
      EXPECT_NEAR(sc_velocity_u(&c->velocity, z, t), 0.3 * z * z * (1 + sin(2 * M_PI * t)), 1e-15);
      EXPECT_NEAR(sc_velocity_dudz(&c->velocity, z, t), 0.6 * z * (1 + sin(2 * M_PI * t)), 1e-12);
    }
  sc_scene_free(&s);
  /* shear-rate factor F = B0 + a gamma_dot (a linear factor) under couette shear U 0.5:
   * F = 0.1 + 0.8 x 0.5 = 0.5 at every face */
  s = case_scene(dir, "shear_rate_expression.yaml");
  c = sc_scene_config(s);
  EXPECT_NEAR(c->bscale_max, 0.5, 1e-12);
  sc_operator op;
  EXPECT(sc_operator_init(&op, c) == 0, "operator");
  sc_operator_set_time(&op, 0.1);
  for (int i = 1; i < c->nz; i++) EXPECT_NEAR(op.bscale[i], 0.5, 1e-12);
  sc_operator_free(&op);
  sc_scene_free(&s);
}

static void errors(void) {
  /* the column is that of the character inside the string (line 9 of box: the velocity line) */
  const char *bad = "name: e\n"
                    "constants: {k: 1}\n"
                    "species: {sizes: [1.1, 1.0]}\n"
                    "grid: {nz: 8}\n"
                    "initial: {phi: [0.5, 0.5]}\n"
                    "time: {t_end: 0.1}\n"
                    "solver: {method: heun, dt: 0.001}\n"
                    "velocity:\n"
                    "  profile: expression\n"
                    "  u: \"k*sin(pi*t)*zz\"\n";
  refused(bad, NULL, 0, "<t>:10:19: error: velocity.u: unknown name 'zz' (allowed variables: z, t; constants: pi, e, k;");
  const char *bad2 = "name: e\n"
                     "species: {sizes: [1.1, 1.0], law: {expression: 0.2*(s-4)^^2}}\n"
                     "grid: {nz: 8}\n"
                     "initial: {phi: [0.5, 0.5]}\n"
                     "time: {t_end: 0.1}\n"
                     "solver: {method: heun, dt: 0.001}\n";
  refused(bad2, NULL, 0, "<t>:2:58: error: species.law.expression: unexpected operator '^'");
  const char *law[] = {"species.law={expression: s - 1}", "constants.s=2"};
  refused(bad2, law, 2, "constants: 's' shadows the variable s of species.law.expression");
  const char *pre[] = {"constants.e=2"};
  refused(box, pre, 1, "constants: 'e' is predefined");
  const char *both[] = {"species.law={expression: s - 1, alpha: 0.3}"};
  refused(ten, both, 1, "give expression or family/alpha/s0, not both");
  /* |B| > 1 with the pressure term on, at the law that gives it */
  const char *big[] = {"species.law={expression: 2*(s-1)}"};
  refused(ten, big, 1, "|B| = 1.15 > 1 for species s1 and s7");
  const char *nan[] = {"species.law={expression: ln(s - 1.5)}"};
  refused(ten, nan, 1, "nan at s = 1.2 (species s2 and s1): not a finite number");
  const char *neg[] = {"velocity.profile=couette", "flux.shear_rate_B={expression: 0.1 - gamma_dot}"};
  refused(box, neg, 2, "flux.shear_rate_B: the factor is -0.7 at gamma_dot = 0.8");
  const char *inf[] = {"velocity.profile=expression", "velocity.u=1/(z-0.5)"};
  refused(box, inf, 2, "velocity: u = inf at z = 0.5, t = 0");
}

int main(int argc, char **argv) {
  velocity_and_shear_rate();
  size_ratio_laws();
  cases(argc > 1 ? argv[1] : "cases/laws");
  errors();
  return t_finish("laws");
}
