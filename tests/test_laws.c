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

/* the implicit part's Jacobian against central differences of the implicit part */
static void jacobian_check(const sc_scene *s, const char *what) {
  const sc_config *c = sc_scene_config(s);
  sc_operator op;
  EXPECT(sc_operator_init(&op, c) == 0, "operator");
  const int m = sc_operator_m(&op), nz = c->nz;
  const size_t N = (size_t)sc_operator_size(&op), mm = (size_t)m * m;
  double *y = malloc(N * sizeof *y), *yp = malloc(N * sizeof *yp), *fp = malloc(N * sizeof *fp),
         *fm = malloc(N * sizeof *fm), *blocks = malloc((size_t)nz * 3 * mm * sizeof *blocks);
  for (int i = 0; i < nz; i++) { /* a smooth state that is not a steady one */
    const double a = 0.2 + 0.6 * (0.5 + 0.5 * sin(3.0 * i / nz));
    y[(size_t)i * m] = a;
    if (m > 1) y[(size_t)i * m + 1] = 1 - a;
  }
  const double t = 0.3;
  EXPECT(sc_operator_implicit_jacobian(&op, t, y, 1, blocks) == 0, "jacobian");
  double worst = 0;
  for (size_t j = 0; j < N; j++) {
    const double h = 1e-6;
    memcpy(yp, y, N * sizeof *y);
    yp[j] += h;
    sc_operator_rhs(&op, t, yp, fp, SC_PART_IMPLICIT);
    yp[j] -= 2 * h;
    sc_operator_rhs(&op, t, yp, fm, SC_PART_IMPLICIT);
    const int cj = (int)(j / m), col = (int)(j % m);
    for (int ci = cj - 1; ci <= cj + 1; ci++) {
      if (ci < 0 || ci >= nz) continue;
      for (int r = 0; r < m; r++) {
        const double fd = (fp[(size_t)ci * m + r] - fm[(size_t)ci * m + r]) / (2 * h);
        const double an = blocks[((size_t)ci * 3 + (size_t)(cj - ci + 1)) * mm + (size_t)r * m + col];
        worst = fmax(worst, fabs(fd - an) / fmax(1, fabs(fd)));
      }
    }
  }
  EXPECT(worst < 1e-6, "%s: the Jacobian differs from central differences by %.3g", what, worst);
  printf("%s: Jacobian against central differences %.3g\n", what, worst);
  sc_operator_free(&op);
  free(y), free(yp), free(fp), free(fm), free(blocks);
}

static void diffusivity(const char *dir) {
  /* the constant D as an expression: the same run, heun and imex */
  size_t len;
  double *ref = final_state(ten, NULL, 0, &len);
  const char *a[] = {"params.D=0.1 + 0*z*t*gamma_dot*dbar"};
  double *pa = final_state(ten, a, 1, &len);
  EXPECT(t_maxdiff(ref, pa, len) <= 1e-13, "D = 0.1 as an expression: max |diff| %.3g", t_maxdiff(ref, pa, len));
  printf("ten species, D = 0.1 as an expression against the built-in: %.3g\n", t_maxdiff(ref, pa, len));
  free(ref), free(pa);
  const char *imex[] = {"solver={method: imex}"}, *imex_a[] = {"solver={method: imex}", a[0]};
  ref = final_state(ten, imex, 1, &len);
  pa = final_state(ten, imex_a, 2, &len);
  EXPECT(t_maxdiff(ref, pa, len) <= 1e-10, "imex, D = 0.1 as an expression: max |diff| %.3g", t_maxdiff(ref, pa, len));
  free(ref), free(pa);

  /* D = k gamma_dot dbar^2 under Couette shear: the diffusive flux of one face by hand */
  sc_scene *s = case_scene(dir, "diffusion_expression.yaml");
  const char *off[] = {"flux.pressure=off"};
  sc_scene *so = NULL;
  char err[2048];
  EXPECT(sc_scene_reload(s, off, 1, &so, err, sizeof err) == SC_OK, "%s", err);
  const sc_config *c = sc_scene_config(so);
  EXPECT_NEAR(c->D_law_max, 1.1 * 0.2 * 0.5 * 4, 1e-12); /* the largest sample: pure coarse grains */
  sc_operator op;
  EXPECT(sc_operator_init(&op, c) == 0, "operator");
  const int nz = c->nz;
  double *y = malloc((size_t)nz * 2 * sizeof *y), *yd = malloc((size_t)nz * 2 * sizeof *yd);
  for (int i = 0; i < nz; i++) y[2 * i] = 0.1 + 0.04 * i, y[2 * i + 1] = 1 - y[2 * i];
  sc_operator_rhs(&op, 0.7, y, yd, SC_PART_IMPLICIT);
  const int i = 7;
  double flux[2];
  for (int f = 0; f < 2; f++) { /* faces i - 1/2 and i + 1/2 */
    const double *lo = y + 2 * (i - 1 + f), *hi = lo + 2;
    const double dbar = (2 * (lo[0] + hi[0]) + 1 * (lo[1] + hi[1])) / 2;
    const double D = 0.2 * 0.5 * dbar * dbar;
    flux[f] = D / 2 * (hi[0] - lo[0]) * nz; /* (D/C) dphi/dz */
  }
  EXPECT_NEAR(yd[2 * i], (flux[1] - flux[0]) * nz, 1e-12);
  sc_operator_free(&op);
  free(y), free(yd);
  jacobian_check(so, "D = k gamma_dot dbar^2, pressure off");
  jacobian_check(s, "D = k gamma_dot dbar^2, total pressure form");
  const char *thesis[] = {"flux.pressure=thesis"};
  sc_scene *st = NULL;
  EXPECT(sc_scene_reload(s, thesis, 1, &st, err, sizeof err) == SC_OK, "%s", err);
  jacobian_check(st, "D = k gamma_dot dbar^2, thesis pressure form");
  sc_scene_free(&st);
  sc_scene_free(&so);
  sc_scene_free(&s);
}

static void partition(const char *dir) {
  /* eq. 2.15 written as an expression: the built-in run (total form), heun and imex, and under shear-rate B */
  size_t len;
  const char *F[] = {"flux.stress_partition={expression: phi*(1+Bphi)}"};
  double *ref = final_state(ten, NULL, 0, &len), *pa = final_state(ten, F, 1, &len);
  EXPECT(t_maxdiff(ref, pa, len) <= 1e-12, "eq. 2.15 as an expression: max |diff| %.3g", t_maxdiff(ref, pa, len));
  printf("ten species, eq. 2.15 as an expression against the built-in: heun %.3g", t_maxdiff(ref, pa, len));
  free(ref), free(pa);
  const char *imex[] = {"solver={method: imex}"}, *imex_F[] = {"solver={method: imex}", F[0]};
  ref = final_state(ten, imex, 1, &len);
  pa = final_state(ten, imex_F, 2, &len);
  EXPECT(t_maxdiff(ref, pa, len) <= 1e-9, "imex, eq. 2.15 as an expression: max |diff| %.3g", t_maxdiff(ref, pa, len));
  printf(", imex %.3g", t_maxdiff(ref, pa, len));
  free(ref), free(pa);
  ref = final_state(box, NULL, 0, &len);
  pa = final_state(box, F, 1, &len);
  EXPECT(t_maxdiff(ref, pa, len) <= 1e-12, "box, eq. 2.15 as an expression: max |diff| %.3g", t_maxdiff(ref, pa, len));
  printf(", shear-rate box %.3g\n", t_maxdiff(ref, pa, len));
  free(ref), free(pa);

  /* F = phi (1 + Bphi) d: the pressure flux of one cell by hand (D off) */
  sc_scene *s = case_scene(dir, "stress_partition_expression.yaml");
  const char *noD[] = {"params.D=0"};
  sc_scene *s0 = NULL;
  char err[2048];
  EXPECT(sc_scene_reload(s, noD, 1, &s0, err, sizeof err) == SC_OK, "%s", err);
  const sc_config *c = sc_scene_config(s0);
  sc_operator op;
  EXPECT(sc_operator_init(&op, c) == 0, "operator");
  const int nz = c->nz;
  double *y = malloc((size_t)nz * 2 * sizeof *y), *yd = malloc((size_t)nz * 2 * sizeof *yd);
  for (int i = 0; i < nz; i++) y[2 * i] = 0.1 + 0.04 * i, y[2 * i + 1] = 1 - y[2 * i];
  sc_operator_rhs(&op, 0, y, yd, SC_PART_IMPLICIT);
  const int i = 7;
  double f[3];
  for (int q = 0; q < 3; q++) { /* cells i - 1, i, i + 1: f of the coarse species */
    const double a = y[2 * (i - 1 + q)], b = 1 - a;
    const double Fa = a * (1 + 0.5 * b) * 2, Fb = b * (1 - 0.5 * a) * 1;
    f[q] = Fa / (Fa + Fb);
  }
  const double dz = 1.0 / nz, p_lo = 0.2 + 1 - i * dz, p_hi = 0.2 + 1 - (i + 1) * dz;
  /* P = (1/C) p(z_f) (f_above - f_below)/dz at faces i - 1/2 and i + 1/2 */
  const double P_lo = p_lo * (f[1] - f[0]) / (2 * dz), P_hi = p_hi * (f[2] - f[1]) / (2 * dz);
  EXPECT_NEAR(yd[2 * i], (P_hi - P_lo) / dz, 1e-11);
  EXPECT_NEAR(yd[2 * i] + yd[2 * i + 1], 0, 1e-12); /* the normalised partition's fluxes sum to zero */
  sc_operator_free(&op);
  free(y), free(yd);
  /* the heun bound: 1.1 x the largest spectral radius of df/dphi over the samples. At the corner of the
   * simplex phi = (0, 1): F = (0, 1), S = 1, and df/dphi has the eigenvalues 0 and dF_1/dphi_1 / S =
   * (1 + Bphi_1) d_1 = 1.5 x 2 = 3 (the coarse species absent): the bound is at least 1.1 x 3 */
  EXPECT(c->partition_bound >= 1.1 * 3 - 1e-9 && isfinite(c->partition_bound), "partition bound %g",
         c->partition_bound);
  printf("partition bound %.6g (1.1 x 3 = 3.3 at the fines' corner)\n", c->partition_bound);
  jacobian_check(s, "F = phi (1 + Bphi) d, with D");
  sc_scene_free(&s0);
  sc_scene_free(&s);
}

static void breakage(const char *dir) {
  /* the built-in rate law k0 max(0, load/sigma - 1)^exponent written as an expression */
  size_t len;
  char path[1024];
  snprintf(path, sizeof path, "%s/../crushing/load_rates.yaml", dir);
  char err[2048];
  sc_scene *base = NULL;
  EXPECT(sc_scene_load(path, NULL, 0, &base, err, sizeof err) == SC_OK, "%s", err);
  const char *heun[] = {"solver={method: heun, dt: 0.0001}", "time={t_end: 0.2, output_dt: 0.1}"};
  const char *heun_k[] = {heun[0], heun[1],
                          "breakage.rates={expression: \"0.5*max(0, load/strength - 1)^2\", strength: {sigma_ref: 3.0, d_ref: 1.0, weibull_m: 3}}"};
  sc_scene *a = NULL, *b = NULL;
  EXPECT(sc_scene_reload(base, heun, 2, &a, err, sizeof err) == SC_OK, "%s", err);
  EXPECT(sc_scene_reload(base, heun_k, 3, &b, err, sizeof err) == SC_OK, "%s", err);
  len = (size_t)sc_scene_config(a)->ncells * sc_scene_config(a)->n;
  double *ra = t_run(a, NULL, NULL), *rb = t_run(b, NULL, NULL);
  EXPECT(t_maxdiff(ra, rb, len) <= 1e-12, "rate law as an expression: max |diff| %.3g", t_maxdiff(ra, rb, len));
  printf("load_rates, the rate law as an expression against the built-in: %.3g\n", t_maxdiff(ra, rb, len));
  free(ra), free(rb);
  sc_scene_free(&a), sc_scene_free(&b), sc_scene_free(&base);

  /* the families and the expression: their fragment columns by hand (sizes 2, 1.6, 1.3, 1) */
  sc_scene *s = case_scene(dir, "fragments_gaudin_schuhmann.yaml");
  const double *F = sc_scene_config(s)->fragments; /* b[receiver * 4 + parent] */
  EXPECT_NEAR(F[1 * 4 + 0], 0.8 / 1.95, 1e-15);
  EXPECT_NEAR(F[2 * 4 + 0], 0.65 / 1.95, 1e-15);
  EXPECT_NEAR(F[3 * 4 + 0], 0.5 / 1.95, 1e-15);
  EXPECT_NEAR(F[2 * 4 + 1], 1.3 / 2.3, 1e-15);
  EXPECT(F[0 * 4 + 0] == 0 && F[0 * 4 + 1] == 0 && F[1 * 4 + 1] == 0, "no share to a class as coarse as the parent");
  sc_scene_free(&s);
  s = case_scene(dir, "fragments_uniform.yaml");
  F = sc_scene_config(s)->fragments;
  EXPECT_NEAR(F[1 * 4 + 0], 1.0 / 3, 1e-15);
  EXPECT_NEAR(F[3 * 4 + 0], 1.0 / 3, 1e-15);
  EXPECT_NEAR(F[2 * 4 + 1], 0.5, 1e-15);
  EXPECT_NEAR(F[3 * 4 + 2], 1, 1e-15);
  sc_scene_free(&s);
  s = case_scene(dir, "fragments_expression.yaml");
  F = sc_scene_config(s)->fragments;
  EXPECT_NEAR(F[1 * 4 + 0], 0.4 / 2.1, 1e-15);
  EXPECT_NEAR(F[3 * 4 + 0], 1.0 / 2.1, 1e-15);
  EXPECT_NEAR(F[2 * 4 + 1], 0.3 / 0.9, 1e-15);
  EXPECT_NEAR(F[3 * 4 + 1], 0.6 / 0.9, 1e-15);
  sc_scene_free(&s);
  /* all_to_dust is fragments: {to: dust}: the same run */
  s = case_scene(dir, "fragments_all_to_dust.yaml");
  F = sc_scene_config(s)->fragments;
  EXPECT(F[3 * 4 + 0] == 1 && F[1 * 4 + 0] == 0 && F[2 * 4 + 0] == 0, "all to dust: %g %g %g", F[1 * 4 + 0], F[2 * 4 + 0],
         F[3 * 4 + 0]);
  const char *to[] = {"breakage.fragments={to: dust}", "time.t_end=0.3"}, *short_[] = {"time.t_end=0.3"};
  EXPECT(sc_scene_reload(s, to, 2, &a, err, sizeof err) == SC_OK, "%s", err);
  EXPECT(sc_scene_reload(s, short_, 1, &b, err, sizeof err) == SC_OK, "%s", err);
  len = (size_t)sc_scene_config(a)->ncells * 4;
  ra = t_run(a, NULL, NULL), rb = t_run(b, NULL, NULL);
  EXPECT(t_maxdiff(ra, rb, len) == 0, "all_to_dust against to: dust: %.3g", t_maxdiff(ra, rb, len));
  free(ra), free(rb);
  sc_scene_free(&a), sc_scene_free(&b), sc_scene_free(&s);

  /* k = k1 gamma_dot load / strength under Couette shear: the source of one cell by hand */
  s = case_scene(dir, "rates_expression.yaml");
  const sc_config *c = sc_scene_config(s);
  sc_operator op;
  EXPECT(sc_operator_init(&op, c) == 0, "operator");
  EXPECT(op.nsource == 1, "one source term");
  const int nz = c->nz, n = 4;
  double *phi = malloc((size_t)nz * n * sizeof *phi), *yd = calloc((size_t)nz * n, sizeof *yd);
  for (int i = 0; i < nz; i++) {
    phi[i * n + 0] = 0.4, phi[i * n + 1] = 0.3, phi[i * n + 2] = 0.2, phi[i * n + 3] = 0.1;
  }
  op.source[0].add(op.source[0].self, 0.5, nz, phi, yd);
  const int i = 3;
  double S[4] = {0, 0, 0, 0};
  for (int q = 0; q < 3; q++) { /* coarse, medium, fine break into dust */
    double bphi = 0;
    for (int mu = 0; mu < n; mu++) bphi += c->B[q * n + mu] * phi[i * n + mu];
    const double load = (1.0 + 1 - (i + 0.5) / nz) * (1 + bphi), strength = 3 * pow(c->sizes[q], -1.0);
    const double k = 0.4 * 0.5 * load / strength;
    S[q] -= k * phi[i * n + q];
    S[3] += k * phi[i * n + q];
  }
  for (int q = 0; q < n; q++) EXPECT_NEAR(yd[i * n + q], S[q], 1e-12);
  sc_operator_free(&op);
  free(phi), free(yd);
  sc_scene_free(&s);
}

/* a reversal event under a profile of one's own: u(1, t) = 0.1 sin(2 pi t) changes sign at t = 0.5 */
static void reversal(void) {
  const char *sets[] = {"velocity={profile: expression, u: \"0.1*sin(2*pi*t)*z\"}", "time={t_end: 0.7, output_dt: 0.1}",
                        "breakage={fragments: {to: small}, events: [{when: reversal, from: [large], fraction: 0.1}]}"};
  sc_scene *s = t_scene(box, sets, 3);
  long nout;
  sc_run_report rep;
  double *h = t_history(s, &nout, &rep);
  EXPECT(rep.events == 1, "%ld reversal events, wanted 1 (at t = 0.5)", rep.events);
  free(h);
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
  const char *negD[] = {"params.D=0.1 - dbar*t"};
  refused(ten, negD, 1, "params.D = -0.000206186 at z = 0.05, t = 0.0556701030927835, gamma_dot = 0, dbar = 1.8: a diffusivity must be");
  const char *neg_f[] = {"flux.stress_partition={expression: phi*(1+3*Bphi)}"};
  refused(ten, neg_f, 1, "flux.stress_partition gives f = ");
  refused(ten, neg_f, 1, "a partition must lie in [0, 1]");
  const char *thesis_f[] = {"flux.stress_partition={expression: phi*(1+Bphi)}", "flux.pressure=thesis"};
  refused(box, thesis_f, 2, "flux.stress_partition goes with pressure: total (pressure is thesis");
  char lr[1024];
  snprintf(lr, sizeof lr, "%s", "name: b\nspecies: {sizes: [2, 1.5, 1]}\ngrid: {nz: 8}\ninitial: {phi: [0.3, 0.3, 0.4]}\n"
                                "time: {t_end: 0.1}\nsolver: {method: imex}\n"
                                "breakage: {fragments: {to: s3}, rates: {expression: load - 1, strength: {sigma_ref: 1}}}\n");
  refused(lr, NULL, 0, "breakage.rates gives k = -1 for s1 at load = 0, strength = 0.5, d = 2, gamma_dot = 0, t = 0: a rate must be");
  const char *negfrag[] = {"breakage.fragments={expression: d - 1.2}", "breakage.rates={k0: 1, strength: {sigma_ref: 1}}"};
  refused(lr, negfrag, 2, "breakage.fragments gives -0.2 at d = 1, d_parent = 2 (classes s3, s1)");
  const char *nofrag[] = {"breakage.fragments={expression: 0*d}", "breakage.rates={k0: 1, strength: {sigma_ref: 1}}"};
  refused(lr, nofrag, 2, "breakage.fragments gives no share to any class finer than s1");
  const char *inf[] = {"velocity.profile=expression", "velocity.u=1/(z-0.5)"};
  refused(box, inf, 2, "velocity: u = inf at z = 0.5, t = 0");
}

int main(int argc, char **argv) {
  velocity_and_shear_rate();
  size_ratio_laws();
  cases(argc > 1 ? argv[1] : "cases/laws");
  diffusivity(argc > 1 ? argv[1] : "cases/laws");
  partition(argc > 1 ? argv[1] : "cases/laws");
  breakage(argc > 1 ? argv[1] : "cases/laws");
  reversal();
  errors();
  return t_finish("laws");
}
