/* The exact local speed without dgeev (numerics/hqr.c, faster than LAPACK's
 * dgeev on the small matrices of up to 16 species):
 *  - matrices with known spectra (triangular, companion of known roots,
 *    rotation blocks, a zero row of an absent species, 16 x 16);
 *  - the spectral radius matches dgeev's to 1e-12 relative on the
 *    local-speed Jacobians of real runs: every interface state the KT
 *    operator passes to the segregation term is recorded (sampled) while
 *    thesis cases run, and both the reduced (n-1) and the full n x n
 *    Jacobian of each state are compared;
 *  - and on random mixtures of 3-17 species (Dirichlet with small and
 *    large concentration, so some species nearly vanish), with the
 *    fallback to dgeev above 16 exercised;
 *  - hqr converges on all of these (no silent fallback), and rejects what
 *    it cannot do (k > 16, non-finite entries);
 *  - the certified dominant eigenvalue (numerics/dominant.c), which speed.c
 *    tries first: within 1e-13 relative of dgeev and of hqr wherever it
 *    accepts, accepting (nearly) every reduced Jacobian of the runs, exact
 *    on a symmetric spectrum behind a diagonal similarity, refusing a
 *    dominant complex pair and a +-r pair of extreme eigenvalues, and on
 *    3000 random nearly symmetrisable matrices (skew part 0.1-30 %), where
 *    it must both accept and refuse hundreds (a certificate that accepts
 *    too much fails here against dgeev).
 * argv[1]: the cases/thesis directory. */
#include <stdlib.h>
#include <string.h>

#include "numerics/dominant.h"
#include "numerics/hqr.h"
#include "numerics/speed.h"
#include "physics/bmatrix.h"
#include "physics/segregation.h"
#include "simulate.h"
#include "support.h"

static double urand(unsigned long *s) {
  *s = *s * 6364136223846793005UL + 1442695040888963407UL;
  return (double)(*s >> 11) / 9007199254740992.0;
}

/* Gamma(a) by Marsaglia-Tsang on a + 1 with the U^(1/a) boost */
static double gamma_rand(unsigned long *s, double a) {
  const double boost = pow(urand(s) + 1e-300, 1 / a);
  const double d = a + 1 - 1.0 / 3, c = 1 / sqrt(9 * d);
  for (;;) {
    double x, v;
    do {
      const double u1 = urand(s) + 1e-300, u2 = urand(s);
      x = sqrt(-2 * log(u1)) * cos(6.283185307179586 * u2);
      v = 1 + c * x;
    } while (v <= 0);
    v = v * v * v;
    const double u = urand(s) + 1e-300;
    if (log(u) < 0.5 * x * x + d - d * v + d * log(v)) return d * v * boost;
  }
}

typedef struct {
  long matrices, hqr_failures;
  double worst; /* largest |diff| / rho */
  long certified; /* matrices the dominant-eigenvalue path took */
  double worst_dominant; /* its largest |diff| / rho against dgeev and against hqr */
} tally;

/* J (k x k) against dgeev; J is kept */
static void compare(tally *t, int k, const double *J, const char *what) {
  double a[17 * 17], b[17 * 17];
  memcpy(a, J, (size_t)k * k * sizeof *J);
  memcpy(b, J, (size_t)k * k * sizeof *J);
  sc_eigen_work *w = sc_eigen_work_new(k);
  const double ref = sc_spectral_radius_dgeev(w, a);
  memcpy(a, J, (size_t)k * k * sizeof *J);
  const double got = sc_spectral_radius(w, a);
  sc_eigen_work_free(w);
  const double dominant = sc_dominant_spectral_radius(k, J);
  const double direct = sc_hqr_spectral_radius(k, b);
  if (k <= SC_HQR_MAX && direct < 0) t->hqr_failures++;
  if (k <= SC_HQR_MAX && k > 2)
    EXPECT(got == (dominant >= 0 ? dominant : direct), "%s: speed.c takes neither the certified path nor hqr (k=%d)",
           what, k);
  EXPECT(ref >= 0, "dgeev failed (%s)", what);
  if (dominant >= 0) {
    t->certified++;
    const double rd = fabs(dominant - ref) / (ref > 0 ? ref : 1), rh = fabs(dominant - direct) / (ref > 0 ? ref : 1);
    if (rd > t->worst_dominant) t->worst_dominant = rd;
    if (rh > t->worst_dominant) t->worst_dominant = rh;
    EXPECT(rd <= 1e-13 && rh <= 1e-13, "%s k=%d: certified rho %.17g, dgeev %.17g, hqr %.17g", what, k, dominant, ref,
           direct);
  }
  const double rel = fabs(got - ref) / (ref > 0 ? ref : 1);
  if (rel > t->worst) t->worst = rel;
  EXPECT(rel <= 1e-12, "%s k=%d: rho %.17g, dgeev %.17g, rel %.3g", what, k, got, ref, rel);
  t->matrices++;
}

/* --- states the KT operator passes to the segregation term --- */
typedef struct {
  sc_convective_term inner;
  int n;
  long calls, stride, cap, count;
  double *phi;
} recorder;

static double record(void *self, const double *phi, double *g) {
  recorder *r = self;
  if (r->calls++ % r->stride == 0 && r->count < r->cap) memcpy(r->phi + (size_t)r->count++ * r->n, phi, (size_t)r->n * sizeof *phi);
  return r->inner.flux_speed(r->inner.self, phi, g);
}

static double record_bound(void *self) {
  const recorder *r = self;
  return r->inner.speed_bound(r->inner.self);
}

static char *read_text(const char *path) {
  FILE *f = fopen(path, "rb");
  if (!f) {
    fprintf(stderr, "FAIL: cannot open %s\n", path);
    exit(1);
  }
  fseek(f, 0, SEEK_END);
  const long len = ftell(f);
  fseek(f, 0, SEEK_SET);
  char *s = malloc((size_t)len + 1);
  if (!s || fread(s, 1, (size_t)len, f) != (size_t)len) exit(1);
  s[len] = 0;
  fclose(f);
  return s;
}

static void run_states(tally *t, const char *dir, const char *name, long cap, int monotone_law) {
  char path[512];
  snprintf(path, sizeof path, "%s/%s.yaml", dir, name);
  char *text = read_text(path);
  /* field speed: the run's states differ from eigen's by ~1e-4, and this
   * keeps the test fast; the Jacobians are then built as eigen mode does */
  const char *sets[] = {"solver.local_speed=field"};
  sc_scene *s = t_scene(text, sets, 1);
  free(text);
  const sc_config *c = sc_scene_config(s);
  sc_operator op;
  EXPECT(sc_operator_init(&op, c) == 0, "operator");
  EXPECT(op.has_convective && !strcmp(op.convective.name, "segregation"), "%s: pairwise segregation", name);
  const int n = c->n;
  recorder rec = {op.convective, n, 0, 1, cap, 0, malloc((size_t)cap * n * sizeof(double))};
  /* estimated calls: 2 (nz-1) per RHS; sample evenly over the run */
  rec.stride = 1 + (long)(2.0 * (c->nz - 1) * 2.0 * (c->t_end / c->dt) / (double)cap);
  op.convective = (sc_convective_term){"segregation", record, record_bound, &rec};
  const long neq = sc_operator_size(&op);
  double *y0 = malloc((size_t)neq * sizeof *y0);
  sc_initial_state(&op, c, y0);
  sc_integrator_config icfg;
  sc_integrator_config_from(c, &icfg);
  sc_ode ode;
  sc_ode_from_operator(&op, &ode);
  sc_integrator *it = NULL;
  char err[768];
  EXPECT(sc_integrator_create(&icfg, &ode, 0, y0, &it, err, sizeof err) == 0 &&
             sc_integrator_advance(it, c->t_end, NULL, NULL, err, sizeof err) == 0,
         "%s: run", name);
  sc_integrator_free(&it);
  const sc_physics full = {n, n, c->B, c->C, c->D, c->P0}, red = {n, n - 1, c->B, c->C, c->D, c->P0};
  double J[17 * 17], Bphi[17];
  const long before = t->matrices, certified_before = t->certified;
  for (long j = 0; j < rec.count; j++) {
    const double *phi = rec.phi + (size_t)j * n;
    sc_pairwise_jacobian(&red, phi, Bphi, J);
    compare(t, n - 1, J, name);
    sc_pairwise_jacobian(&full, phi, Bphi, J);
    compare(t, n, J, name);
  }
  printf("%s: %ld interface states of %ld calls, %ld matrices, %ld certified\n", name, rec.count, rec.calls,
         t->matrices - before, t->certified - certified_before);
  /* with sizes on the rising side of the law (B_ik - B_in of one sign, the
   * dust last), the reduced Jacobians are what the certified path is for:
   * it must take (nearly) all of them, or the exact speed is slow again */
  if (monotone_law)
    EXPECT(t->certified - certified_before >= rec.count * 99 / 100, "%s: only %ld of %ld reduced Jacobians certified",
           name, t->certified - certified_before, rec.count);
  EXPECT(rec.count > cap / 2, "%s: only %ld states recorded", name, rec.count);
  free(rec.phi);
  free(y0);
  sc_operator_free(&op);
  sc_scene_free(&s);
}

int main(int argc, char **argv) {
  if (argc < 2) {
    fprintf(stderr, "usage: test_hqr CASES_THESIS_DIR\n");
    return 2;
  }
  /* known spectra */
  {
    /* upper triangular 16 x 16, diagonal -1.5 .. : rho = max |a_ii| */
    double A[256];
    unsigned long s = 7;
    for (int j = 0; j < 16; j++)
      for (int i = 0; i < 16; i++) A[j * 16 + i] = i < j ? urand(&s) - 0.5 : i == j ? -1.5 + 0.17 * i : 0;
    EXPECT_NEAR(sc_hqr_spectral_radius(16, A), 1.5, 1e-14);
    /* companion matrix of (x-1)(x-2)(x+3)(x^2+2x+5) (roots 1, 2, -3, -1+-2i): rho = 3 */
    /* (x-1)(x-2)(x+3) = x^3 - 7x + 6; times (x^2 + 2x + 5):
     * x^5 + 2x^4 - 2x^3 - 8x^2 - 23x + 30 */
    const double p[5] = {30, -23, -8, -2, 2}; /* p0 .. p4 */
    double C[25] = {0};
    for (int i = 1; i < 5; i++) C[(i - 1) * 5 + i] = 1;        /* subdiagonal */
    for (int i = 0; i < 5; i++) C[4 * 5 + i] = -p[i];         /* last column */
    EXPECT_NEAR(sc_hqr_spectral_radius(5, C), 3, 1e-13);
    /* rotation-scaled block diag(2 R(0.3), 0.5, -1): complex pair of modulus 2 */
    double R[16] = {0};
    R[0] = 2 * cos(0.3), R[1] = 2 * sin(0.3), R[4] = -2 * sin(0.3), R[5] = 2 * cos(0.3);
    R[10] = 0.5, R[15] = -1;
    R[12] = 0.7, R[9] = -0.2; /* off-diagonal coupling into the block structure */
    double Rc[16];
    memcpy(Rc, R, sizeof R);
    sc_eigen_work *w = sc_eigen_work_new(4);
    const double ref = sc_spectral_radius_dgeev(w, Rc);
    sc_eigen_work_free(w);
    EXPECT_NEAR(sc_hqr_spectral_radius(4, R), ref, 1e-14);
    /* rejects */
    double Z[289] = {0};
    EXPECT(sc_hqr_spectral_radius(17, Z) < 0, "k = 17 accepted");
    Z[5] = NAN;
    EXPECT(sc_hqr_spectral_radius(3, Z) < 0, "NaN accepted");
    Z[5] = 0;
    EXPECT(sc_hqr_spectral_radius(3, Z) == 0, "zero matrix");
  }
  /* the certified path: a symmetric spectrum seen through a diagonal
   * similarity is taken exactly; a dominant complex pair, or two extreme
   * eigenvalues of equal modulus, are refused (hqr then decides) */
  {
    const double lam[5] = {-2.5, 1.5, 0.75, -0.5, 0.1}, dg[5] = {1, 3, 0.25, 7, 0.5};
    double Q[25], A[25];
    /* Q: an orthogonal (Householder) matrix; A = D Q diag(lam) Q^T D^-1 */
    const double v[5] = {1, -2, 0.5, 1.5, -1}, vv = 1 + 4 + 0.25 + 2.25 + 1;
    for (int j = 0; j < 5; j++)
      for (int i = 0; i < 5; i++) Q[j * 5 + i] = (i == j) - 2 * v[i] * v[j] / vv;
    for (int j = 0; j < 5; j++)
      for (int i = 0; i < 5; i++) {
        double s = 0;
        for (int l = 0; l < 5; l++) s += Q[l * 5 + i] * lam[l] * Q[l * 5 + j];
        A[j * 5 + i] = dg[i] * s / dg[j];
      }
    EXPECT_NEAR(sc_dominant_spectral_radius(5, A), 2.5, 1e-14);
    double A2[25];
    for (int j = 0; j < 5; j++)
      for (int i = 0; i < 5; i++) {
        double s = 0;
        for (int l = 0; l < 5; l++) s += Q[l * 5 + i] * (l == 1 ? 2.5 : lam[l]) * Q[l * 5 + j];
        A2[j * 5 + i] = dg[i] * s / dg[j];
      }
    EXPECT(sc_dominant_spectral_radius(5, A2) < 0, "-2.5 and +2.5 certified as one dominant eigenvalue");
    double R[16] = {0}; /* 2 R(0.3) (modulus 2) and 0.5, -1, coupled */
    R[0] = 2 * cos(0.3), R[1] = 2 * sin(0.3), R[4] = -2 * sin(0.3), R[5] = 2 * cos(0.3);
    R[10] = 0.5, R[15] = -1, R[12] = 0.7, R[9] = -0.2;
    EXPECT(sc_dominant_spectral_radius(4, R) < 0, "a dominant complex pair certified as one real eigenvalue");
    /* the same trap at a tiny scale, where the skew part's squares
     * underflow: eigenvalues m and a +- i n (modulus s (1 + 1.85e-9), the
     * pair dominant); the reference is dgeev on the matrix times 2^600 */
    const double sc = 0x1p-525, a = sc * (1 - 1e-11), b = 1e-12 * sc, n = 0x1p-539;
    const double T[3][3] = {{a, b, n}, {b, sc, b}, {-n, b, a}};
    double Tc[9], Tbig[9];
    for (int j = 0; j < 3; j++)
      for (int i = 0; i < 3; i++) Tc[j * 3 + i] = T[i][j], Tbig[j * 3 + i] = ldexp(T[i][j], 600);
    sc_eigen_work *w3 = sc_eigen_work_new(3);
    const double rho_tiny = ldexp(sc_spectral_radius_dgeev(w3, Tbig), -600);
    sc_eigen_work_free(w3);
    EXPECT(rho_tiny > sc * (1 + 1e-9), "the tiny matrix's reference %.17g is not its complex pair's", rho_tiny);
    const double got_tiny = sc_dominant_spectral_radius(3, Tc);
    EXPECT(got_tiny < 0 || fabs(got_tiny - rho_tiny) <= 1e-13 * rho_tiny,
           "tiny scale: certified %.17g against %.17g (rel %.3g)", got_tiny, rho_tiny, fabs(got_tiny - rho_tiny) / rho_tiny);
    /* 2 x 2 in closed form with close eigenvalues 1 +- 1e-9: no cancellation */
    double C2[4] = {1, 1e-9, 1e-9, 1};
    sc_eigen_work *w2 = sc_eigen_work_new(2);
    EXPECT_NEAR(sc_spectral_radius(w2, C2), 1 + 1e-9, 1e-15);
    sc_eigen_work_free(w2);
  }
  tally t = {0, 0, 0, 0, 0};
  /* the thesis 10-species cases and the 4-species breakage case */
  const char *cases[] = {"ten_realistic_D0.1_P0.1", "ten_broad_D0.5_P0.1", "ten_peak_D0.1_P0.5",
                         "ten_small_rich_D0.2_P0.1", "ten_large_rich_D0.1_P0.2", "ten_breakage", "quad_breakage"};
  /* broad reaches size ratio 3.4, past the law's peak at 2: mixed signs, hqr */
  const int monotone[] = {1, 0, 1, 1, 1, 0, 0};
  for (size_t i = 0; i < sizeof cases / sizeof *cases; i++) run_states(&t, argv[1], cases[i], 6000, monotone[i]);
  const long from_runs = t.matrices;
  /* random mixtures: 3..17 species, sizes in [1, 3], Dirichlet(alpha) with
   * alpha in {0.05, 1, 20}: nearly absent species and well mixed ones */
  unsigned long seed = 2024;
  const double alphas[3] = {0.05, 1, 20};
  for (int trial = 0; t.matrices < from_runs + 20000 || trial < 10000; trial++) {
    const int n = 3 + (int)(urand(&seed) * 15);
    const double alpha = alphas[trial % 3];
    double sizes[17], phi[17], B[289], sum = 0;
    for (int k = 0; k < n; k++) {
      sizes[k] = 1 + 2 * urand(&seed);
      phi[k] = gamma_rand(&seed, alpha);
      sum += phi[k];
    }
    for (int k = 0; k < n; k++) phi[k] /= sum;
    sc_bmatrix_from_sizes(n, sizes, 0.1 + 0.5 * urand(&seed), 1 + 4 * urand(&seed), B);
    const double C = 0.5 + 3 * urand(&seed);
    const sc_physics full = {n, n, B, C, 0, 0}, red = {n, n - 1, B, C, 0, 0};
    double J[289], Bphi[17];
    sc_pairwise_jacobian(&red, phi, Bphi, J);
    compare(&t, n - 1, J, "random mixture (reduced)");
    sc_pairwise_jacobian(&full, phi, Bphi, J);
    compare(&t, n, J, "random mixture (full)");
  }
  /* the certificate near its limits: D S D^-1 plus a skew part of 0.1 % to
   * 30 % of S's scale, 3-16 wide; a wrong certificate would accept a wrong
   * eigenvalue or a complex pair here, and compare() checks each against dgeev */
  {
    const long certified_before = t.certified, before = t.matrices;
    for (int trial = 0; trial < 3000; trial++) {
      const int k = 3 + trial % 14;
      const double skew = 0.001 * pow(300, urand(&seed));
      double d[16], A[256];
      for (int i = 0; i < k; i++) d[i] = exp(3 * (urand(&seed) - 0.5));
      for (int j = 0; j < k; j++)
        for (int i = 0; i <= j; i++) {
          const double v = urand(&seed) - 0.5, w = i == j ? 0 : skew * (urand(&seed) - 0.5);
          A[j * k + i] = (v + w) * d[i] / d[j];
          A[i * k + j] = (v - w) * d[j] / d[i];
        }
      compare(&t, k, A, "nearly symmetrisable");
    }
    const long got = t.certified - certified_before;
    printf("nearly symmetrisable: %ld of %ld certified\n", got, t.matrices - before);
    EXPECT(got > 300 && got < t.matrices - before - 300, "%ld of 3000 certified: the limits are not exercised", got);
  }
  printf("%ld matrices (%ld from runs), worst relative difference from dgeev %.3g, hqr fallbacks %ld; "
         "%ld certified, worst relative difference of those from dgeev or hqr %.3g\n",
         t.matrices, from_runs, t.worst, t.hqr_failures, t.certified, t.worst_dominant);
  EXPECT(t.matrices >= 100000, "only %ld matrices", t.matrices);
  EXPECT(t.hqr_failures == 0, "hqr did not converge on %ld matrices", t.hqr_failures);
  return t_finish("hqr");
}
