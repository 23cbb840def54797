/* Steady bi-disperse profile with diffusion and no pressure term.
 *
 * With phi the large-species fraction and B = B_LS > 0 (the larger rises),
 * zero net flux g - K = 0 reads (B/C) phi (1 - phi) = (D/C) phi', so
 *   phi(z) = 1 / (1 + exp(-k (z - z0))),   k = B/D,
 * with z0 fixed by the mass M = int_0^1 phi dz:
 *   M = (1/k) [ln(1 + e^{k(1 - z0)}) - ln(1 + e^{-k z0})].
 * The scheme's steady state is compared with the exact cell averages
 *   (1/dz) int_cell phi = (1/(k dz)) [L(k(z_hi - z0)) - L(k(z_lo - z0))],  L(x) = ln(1 + e^x),
 * on nz = 50, 100, 200; the observed order is printed and checked. */
#include <stdlib.h>

#include "support.h"

static double L(double x) { return x > 0 ? x + log1p(exp(-x)) : log1p(exp(x)); }

static double mass(double k, double z0) { return (L(k * (1 - z0)) - L(-k * z0)) / k; }

static double solve_z0(double k, double M) {
  double lo = -1, hi = 2; /* mass decreases as z0 rises */
  for (int it = 0; it < 200; it++) {
    const double mid = (lo + hi) / 2;
    if (mass(k, mid) > M) lo = mid;
    else hi = mid;
  }
  return (lo + hi) / 2;
}

int main(void) {
  const double B = 0.625, D = 0.05, M = 0.4;
  const double k = B / D, z0 = solve_z0(k, M);
  const int nzs[3] = {50, 100, 200};
  double err[3], err1[3];
  for (int r = 0; r < 3; r++) {
    char nz[32];
    snprintf(nz, sizeof nz, "grid.nz=%d", nzs[r]);
    const char *sets[] = {nz};
    sc_scene *s = t_scene(
        "name: logistic\n"
        "species: {sizes: [1.5, 1.0]}\n"
        "flux: {pressure: off}\n"
        "params: {C: 2, D: 0.05}\n"
        "grid: {nz: 50}\n"
        "initial: {layers: [{top: 0.4, phi: [1, 0]}, {top: 1, phi: [0, 1]}]}\n"
        "time: {t_end: 30}\n"
        "solver: {method: erk, rtol: 1e-8, atol: 1e-11}\n",
        sets, 1);
    const sc_config *c = sc_scene_config(s);
    double *p = t_run(s, NULL, NULL);
    const double dz = 1.0 / nzs[r];
    double e = 0, e1 = 0;
    for (int i = 0; i < nzs[r]; i++) {
      const double exact = (L(k * ((i + 1) * dz - z0)) - L(k * (i * dz - z0))) / (k * dz);
      const double d = fabs(p[i * 2] - exact);
      e = fmax(e, d);
      e1 += d * dz;
    }
    err[r] = e;
    err1[r] = e1;
    printf("nz = %3d: max error %.3e, L1 error %.3e (z0 = %.12f, t_end = %g)\n", nzs[r], e, e1, z0, c->t_end);
    free(p);
    sc_scene_free(&s);
  }
  const double o1 = log2(err[0] / err[1]), o2 = log2(err[1] / err[2]);
  const double l1 = log2(err1[0] / err1[1]), l2 = log2(err1[1] / err1[2]);
  printf("observed order (max norm): %.3f, %.3f; (L1): %.3f, %.3f\n", o1, o2, l1, l2);
  EXPECT(err[2] < err[1] && err[1] < err[0], "the error falls under refinement");
  EXPECT(o2 > 1.8 && l2 > 1.8, "second order expected, got %.3f (max) %.3f (L1)", o2, l2);
  EXPECT(err[2] < 1e-3, "nz = 200 error %.3g", err[2]);
  return t_finish("test_logistic");
}
