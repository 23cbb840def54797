/* Local speeds (model.md section 5 step 3): the exact spectral radius equals
 * the closed form for two species, and the Gershgorin and field-of-values
 * bounds are bounds on random mixtures of 3-11 species under eq. 4.1; the
 * asymmetric flux's speed in each mode against its finite-difference
 * Jacobian (gershgorin: the row sums of the form's Jacobian; eigen and field:
 * the exact spectral radius). */
#include <stdlib.h>

#include "physics/asymmetric.h"
#include "physics/bmatrix.h"
#include "physics/segregation.h"
#include "support.h"

static double urand(unsigned long *s) {
  *s = *s * 6364136223846793005UL + 1442695040888963407UL;
  return (double)(*s >> 11) / 9007199254740992.0;
}

static int cmp(const void *a, const void *b) {
  const double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

int main(void) {
  /* n = 2: J has eigenvalues 0 and (B/C)(phi_2 - phi_1) in both forms */
  {
    const double B[4] = {0, 0.625, -0.625, 0};
    for (int thesis = 0; thesis < 2; thesis++) {
      sc_physics ph = {2, thesis ? 1 : 2, B, 2.0, 0, 0};
      sc_pairwise p;
      EXPECT(sc_pairwise_init(&p, &ph, SC_SPEED_EIGEN) == 0, "init");
      sc_convective_term term = sc_pairwise_term(&p);
      for (double phi1 = 0; phi1 <= 1.0001; phi1 += 0.125) {
        const double phi[2] = {phi1, 1 - phi1};
        double g[2];
        EXPECT_NEAR(term.flux_speed(term.self, phi, g), 0.625 / 2 * fabs(1 - 2 * phi1), 1e-15);
        EXPECT_NEAR(g[0], 0.625 / 2 * phi1 * (1 - phi1), 1e-16); /* larger rises: upward flux */
      }
      sc_pairwise_free(&p);
    }
  }
  /* random mixtures */
  unsigned long seed = 12345;
  enum { NTRIAL = 2000 };
  static double rf[NTRIAL], rg[NTRIAL];
  int trials = 0;
  for (int t = 0; t < NTRIAL; t++) {
    const int n = 3 + (int)(urand(&seed) * 9);
    double sizes[11], phi[11], B[121], sum = 0;
    for (int k = 0; k < n; k++) {
      sizes[k] = 1 + 2 * urand(&seed);
      phi[k] = -log(1 - urand(&seed)); /* Dirichlet(1) */
      sum += phi[k];
    }
    for (int k = 0; k < n; k++) phi[k] /= sum;
    sc_bmatrix_from_sizes(n, sizes, 0.2, 4, B);
    sc_physics ph = {n, n, B, 2.0, 0, 0};
    sc_pairwise pe, pg, pf;
    sc_pairwise_init(&pe, &ph, SC_SPEED_EIGEN);
    sc_pairwise_init(&pg, &ph, SC_SPEED_GERSHGORIN);
    sc_pairwise_init(&pf, &ph, SC_SPEED_FIELD);
    double g[11];
    const double rho = sc_pairwise_term(&pe).flux_speed(&pe, phi, g);
    const double gb = sc_pairwise_term(&pg).flux_speed(&pg, phi, g);
    const double fb = sc_pairwise_term(&pf).flux_speed(&pf, phi, g);
    /* the exact speed comes from the reduced Jacobian; check it against
     * dgeev on the full n x n matrix (same spectrum plus one 0) */
    double J[121], Bphi[11];
    sc_pairwise_jacobian(&ph, phi, Bphi, J);
    sc_eigen_work *w = sc_eigen_work_new(n);
    const double rho_full = sc_spectral_radius(w, J);
    sc_eigen_work_free(w);
    EXPECT_NEAR(rho, rho_full, 1e-12 * (1 + rho));
    sc_physics phr = {n, n - 1, B, 2.0, 0, 0};
    sc_pairwise pr;
    sc_pairwise_init(&pr, &phr, SC_SPEED_EIGEN);
    const double rho_r = sc_pairwise_term(&pr).flux_speed(&pr, phi, g);
    EXPECT_NEAR(rho_r, rho_full, 1e-12 * (1 + rho));
    EXPECT(gb >= rho * (1 - 1e-12), "Gershgorin %.17g below rho %.17g (n=%d)", gb, rho, n);
    EXPECT(fb >= rho * (1 - 1e-12), "field bound %.17g below rho %.17g (n=%d)", fb, rho, n);
    if (rho > 1e-8) {
      rf[trials] = fb / rho;
      rg[trials] = gb / rho;
      trials++;
    }
    sc_pairwise_free(&pe);
    sc_pairwise_free(&pg);
    sc_pairwise_free(&pf);
    sc_pairwise_free(&pr);
  }
  qsort(rf, (size_t)trials, sizeof *rf, cmp);
  qsort(rg, (size_t)trials, sizeof *rg, cmp);
  printf("median bound / rho over %d mixtures: field %.3f, gershgorin %.3f\n", trials, rf[trials / 2], rg[trials / 2]);
  EXPECT(rf[trials / 2] < rg[trials / 2], "field is the tighter bound");
  /* asymmetric flux: every mode against the central-difference Jacobian of the form */
  {
    const double B[4] = {0, 0.625, -0.625, 0}; /* species 0 large */
    const double kappa = 0.6, h = 1e-6;
    double worst = 0, loosest = 1;
    for (int thesis = 0; thesis < 2; thesis++) {
      const sc_physics ph = {2, thesis ? 1 : 2, B, 2.0, 0, 0};
      for (int mode = SC_SPEED_EIGEN; mode <= SC_SPEED_FIELD; mode++) {
        sc_asymmetric as;
        sc_asymmetric_init(&as, &ph, kappa, 0, mode);
        sc_convective_term term = sc_asymmetric_term(&as);
        for (double pl = 0.05; pl < 1; pl += 0.1) {
          const double phi[2] = {pl, 1 - pl};
          double g[2], gp[2], gm[2], J[4], speed = term.flux_speed(term.self, phi, g);
          const int m = ph.m;
          for (int j = 0; j < m; j++) { /* column j: d g / d phi_j (thesis: phi_1 = 1 - phi_0 moves too) */
            double xp[2] = {phi[0], phi[1]}, xm[2] = {phi[0], phi[1]};
            xp[j] += h, xm[j] -= h;
            if (m == 1) xp[1] -= h, xm[1] += h;
            term.flux_speed(term.self, xp, gp);
            term.flux_speed(term.self, xm, gm);
            for (int i = 0; i < m; i++) J[i * m + j] = (gp[i] - gm[i]) / (2 * h);
          }
          double rho, rowmax = 0;
          if (m == 1) {
            rho = rowmax = fabs(J[0]);
          } else { /* eigenvalues 0 and the trace (the columns are opposite) */
            rho = fabs(J[0] + J[3]);
            for (int i = 0; i < 2; i++) rowmax = fmax(rowmax, fabs(J[i * 2]) + fabs(J[i * 2 + 1]));
          }
          const double want = mode == SC_SPEED_GERSHGORIN ? rowmax : rho;
          worst = fmax(worst, fabs(speed - want));
          EXPECT(fabs(speed - want) <= 1e-8, "asymmetric, %s form, mode %d, phi_l %g: speed %.12g, from the Jacobian %.12g",
                 thesis ? "thesis" : "total", mode, pl, speed, want);
          if (mode == SC_SPEED_GERSHGORIN && m == 2 && rho > 0) loosest = fmin(loosest, rho / speed);
        }
      }
    }
    /* the total form's bound is loose somewhere (else the test could not tell the modes apart) */
    EXPECT(loosest < 0.5, "gershgorin never looser than 2 x rho: %g", loosest);
    printf("asymmetric flux: speeds within %.2g of the finite-difference Jacobian; gershgorin/rho up to %.3g\n", worst,
           1 / loosest);
  }
  return t_finish("test_speed");
}
