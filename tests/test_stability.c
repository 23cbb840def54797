/* heun's stability check (issue: a uniform initial state bypassed it).
 * 1. The convective terms' speed bounds over the whole simplex hold: for
 *    random segregation matrices from the cubic law (2 to 10 species) and
 *    random states, vertices and edges of the simplex, the spectral radius
 *    of the flux Jacobian computed here with LAPACK's dgeev, and every speed
 *    the term itself returns (eigen, field, gershgorin; total and thesis
 *    forms), stay at or below the bound; the asymmetric flux likewise.
 * 2. A uniform bi-disperse state (every speed zero) with dt = 0.25 is
 *    refused at solver.dt, from the bound.
 * 3. A nearly uniform one passes the pre-flight check, and the re-check along
 *    the run stops it with the limit in the message before any fraction
 *    leaves its range. */
#include <lapacke.h>
#include <stdlib.h>
#include <string.h>

#include "physics/asymmetric.h"
#include "physics/bmatrix.h"
#include "physics/segregation.h"
#include "support.h"

static unsigned long long rng = 88172645463325252ull;
static double uniform(void) {
  rng ^= rng << 13, rng ^= rng >> 7, rng ^= rng << 17;
  return (double)(rng >> 11) / 9007199254740992.0;
}

/* a random point of the simplex: uniform inside, or on a vertex or an edge */
static void random_state(int n, double *phi) {
  const double kind = uniform();
  double sum = 0;
  for (int k = 0; k < n; k++) phi[k] = kind < 0.1 ? 0 : -log(1 - uniform());
  if (kind < 0.1) { /* an edge between two species (a vertex when the two coincide) */
    const int a = (int)(uniform() * n), b = (int)(uniform() * n);
    const double x = uniform();
    phi[a] += x, phi[b] += 1 - x;
  }
  for (int k = 0; k < n; k++) sum += phi[k];
  for (int k = 0; k < n; k++) phi[k] /= sum;
}

/* spectral radius of the n x n flux Jacobian (1/C)(diag(B phi) + diag(phi) B), by dgeev */
static double radius(int n, const double *B, double C, const double *phi) {
  double J[100], wr[10], wi[10];
  for (int i = 0; i < n; i++) {
    double w = 0;
    for (int j = 0; j < n; j++) w += B[i * n + j] * phi[j];
    for (int j = 0; j < n; j++) J[i * n + j] = (phi[i] * B[i * n + j] + (i == j ? w : 0)) / C;
  }
  if (LAPACKE_dgeev(LAPACK_ROW_MAJOR, 'N', 'N', n, J, n, wr, wi, NULL, n, NULL, n)) return NAN;
  double r = 0;
  for (int k = 0; k < n; k++) r = fmax(r, hypot(wr[k], wi[k]));
  return r;
}

static void check_pairwise_bounds(void) {
  double worst_ratio = 0; /* the largest dgeev radius over the bound: how tight it is */
  for (int n = 2; n <= 10; n++)
    for (int trial = 0; trial < 40; trial++) {
      double sizes[10], B[100], phi[10], g[10];
      for (int k = 0; k < n; k++) sizes[k] = 0.5 + 1.5 * uniform();
      sc_bmatrix_from_sizes(n, sizes, 0.2, 4, B);
      const double C = 0.5 + 3 * uniform();
      for (int m = n - 1; m <= n; m++)
        for (int mode = SC_SPEED_EIGEN; mode <= SC_SPEED_FIELD; mode++) {
          const sc_physics ph = {n, m, B, C, 0, 0};
          sc_pairwise p;
          if (sc_pairwise_init(&p, &ph, mode)) exit(1);
          const sc_convective_term term = sc_pairwise_term(&p);
          const double bound = term.speed_bound(term.self);
          for (int s = 0; s < 50; s++) {
            random_state(n, phi);
            const double a = term.flux_speed(term.self, phi, g);
            EXPECT(a <= bound * (1 + 1e-12), "n %d m %d mode %d: speed %.17g above the bound %.17g", n, m, mode, a,
                   bound);
            if (mode == SC_SPEED_EIGEN) {
              const double r = radius(n, B, C, phi);
              EXPECT(r <= bound * (1 + 1e-12), "n %d: dgeev radius %.17g above the bound %.17g", n, r, bound);
              worst_ratio = fmax(worst_ratio, r / bound);
            }
          }
          sc_pairwise_free(&p);
        }
    }
  printf("pairwise: largest dgeev radius / bound over the samples %.3f\n", worst_ratio);
  EXPECT(worst_ratio > 0.3, "the bound is %.3g times the largest radius seen: too loose to be useful", 1 / worst_ratio);
}

static void check_asymmetric_bounds(void) {
  const double B[4] = {0, 0.8, -0.8, 0}; /* species 0 large */
  for (int q = 0; q < 8; q++) {
    const double kappa = 0.3 * (q % 4);
    const int mode = q < 4 ? SC_SPEED_EIGEN : SC_SPEED_GERSHGORIN;
    const sc_physics ph = {2, 2, B, 1.5, 0, 0};
    sc_asymmetric a;
    sc_asymmetric_init(&a, &ph, kappa, 0, mode);
    const sc_convective_term term = sc_asymmetric_term(&a);
    const double bound = term.speed_bound(term.self);
    double worst = 0;
    for (int s = 0; s <= 1000; s++) {
      const double phi[2] = {1 - s / 1000.0, s / 1000.0};
      double g[2];
      worst = fmax(worst, term.flux_speed(term.self, phi, g));
    }
    EXPECT(worst <= bound * (1 + 1e-12), "asymmetric kappa %g mode %d: speed %.17g above the bound %.17g", kappa, mode,
           worst, bound);
    EXPECT(worst >= 0.5 * bound, "asymmetric kappa %g mode %d: bound %.3g, largest speed %.3g", kappa, mode, bound, worst);
  }
}

static const char *bi =
    "name: stab\nspecies: {sizes: [1.5, 1.0]}\nflux: {pressure: off}\nparams: {C: 2, D: 0}\ngrid: {nz: 20}\n"
    "time: {t_end: 10, output_dt: 0.25}\nsolver: {method: heun, dt: 0.25}\noutput: {dir: stab_out}\n";

static void check_runs(void) {
  char text[1024], err[2048];
  sc_run_report rep;
  const sc_run_options quiet = {.quiet = 1};
  /* uniform: every speed on the initial state is zero */
  snprintf(text, sizeof text, "%sinitial: {phi: [0.5, 0.5]}\n", bi);
  sc_scene *s = t_scene(text, NULL, 0);
  EXPECT(sc_run(s, &quiet, &rep, err, sizeof err) == SC_ERR_SCENE, "uniform state, dt 0.25: not refused");
  EXPECT(strstr(err, "speed bound over all states") != NULL, "message: %s", err);
  EXPECT(strstr(err, "<test scene>:7:28: error: dt = 0.25") != NULL, "the refusal is not at solver.dt (7:28): %s", err);
  sc_scene_free(&s);
  /* a stable step for the same state runs */
  const char *ok_sets[] = {"solver.dt=0.0625"};
  s = t_scene(text, ok_sets, 1);
  EXPECT(sc_run(s, &quiet, &rep, err, sizeof err) == SC_OK, "uniform state, dt 0.0625: %s", err);
  sc_scene_free(&s);
  /* nearly uniform: passes the pre-flight check, stopped along the run */
  snprintf(text, sizeof text, "%sinitial: {phi: [0.5001, 0.4999]}\n", bi);
  s = t_scene(text, NULL, 0);
  EXPECT(sc_run(s, &quiet, &rep, err, sizeof err) == SC_ERR_RUN, "nearly uniform, dt 0.25: not stopped");
  EXPECT(strstr(rep.reason, "exceeds its explicit convective limit") != NULL, "reason: %s", rep.reason);
  EXPECT(strstr(rep.reason, "out-of-range") == NULL && rep.max_sum_error < 1e-12, "a fraction left its range first: %s",
         rep.reason);
  EXPECT(rep.t_final < 1, "stopped only at t = %g", rep.t_final);
  sc_scene_free(&s);
}

int main(void) {
  check_pairwise_bounds();
  check_asymmetric_bounds();
  check_runs();
  return t_finish("test_stability");
}
