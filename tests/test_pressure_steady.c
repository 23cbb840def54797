/* Steady bi-disperse profile with the pressure term (total form) against a
 * high-accuracy quadrature of the steady zero-flux ODE.
 *
 * With phi the large fraction, g = (B/C) phi (1 - phi) and
 * K = (D/C) phi' + (1/C) p(z) d f/dz, f = phi (1 + B (1 - phi)), p = P0 + 1 - z,
 * zero net flux g = K gives
 *   phi' = B phi (1 - phi) / (D + p(z) (1 + B - 2 B phi)),
 * whose denominator stays positive for B <= 1. phi(0) is fixed by the mass
 * M = int phi dz (bisection on phi(0), RK4 with 20000 steps). The scheme's
 * steady state (erk to t = 40) is compared with the exact cell averages
 * (Simpson on each cell) on nz = 25, 50, 100, 200; the observed order is printed. */
#include <stdlib.h>

#include "support.h"

static const double B = 0.625, D = 0.02, P0 = 0.1, M = 0.4;

static double rhs(double z, double phi) { return B * phi * (1 - phi) / (D + (P0 + 1 - z) * (1 + B - 2 * B * phi)); }

/* phi on a fine grid from phi(0) = a; returns the mass */
enum { NQ = 20000 };
static double profile(double a, double *phi) {
  const double h = 1.0 / NQ;
  phi[0] = a;
  double mass = 0;
  for (int j = 0; j < NQ; j++) {
    const double z = j * h, y = phi[j];
    const double k1 = rhs(z, y), k2 = rhs(z + h / 2, y + h / 2 * k1), k3 = rhs(z + h / 2, y + h / 2 * k2),
                 k4 = rhs(z + h, y + h * k3);
    phi[j + 1] = y + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
    mass += h / 2 * (phi[j] + phi[j + 1]);
  }
  return mass;
}

int main(void) {
  static double phi[NQ + 1];
  double lo = 1e-12, hi = 1 - 1e-12; /* mass grows with phi(0) */
  for (int it = 0; it < 200; it++) {
    const double mid = (lo + hi) / 2;
    if (profile(mid, phi) < M) lo = mid;
    else hi = mid;
  }
  const double mass = profile((lo + hi) / 2, phi);
  printf("quadrature: phi(0) = %.12f, phi(1) = %.12f, mass %.15f\n", phi[0], phi[NQ], mass);
  const int nzs[4] = {25, 50, 100, 200};
  double err[4];
  for (int r = 0; r < 4; r++) {
    char nz[32];
    snprintf(nz, sizeof nz, "grid.nz=%d", nzs[r]);
    const char *sets[] = {nz};
    sc_scene *s = t_scene(
        "name: pressure_steady\n"
        "species: {sizes: [1.5, 1.0]}\n"
        "flux: {pressure: total}\n"
        "params: {C: 2, D: 0.02, P0: 0.1}\n"
        "grid: {nz: 25}\n"
        "initial: {layers: [{top: 0.4, phi: [1, 0]}, {top: 1, phi: [0, 1]}]}\n"
        "time: {t_end: 40}\n"
        "solver: {method: bdf, rtol: 1e-10, atol: 1e-13}\n",
        sets, 1);
    double *p = t_run(s, NULL, NULL);
    const int cells = nzs[r], per = NQ / cells; /* fine points per cell (NQ divisible by every nz) */
    double e = 0;
    for (int i = 0; i < cells; i++) {
      /* Simpson on the fine grid over the cell */
      double avg = 0;
      for (int j = 0; j < per; j += 2) {
        const int q = i * per + j;
        avg += (phi[q] + 4 * phi[q + 1] + phi[q + 2]) / 6;
      }
      avg /= per / 2;
      e = fmax(e, fabs(p[2 * i] - avg));
    }
    err[r] = e;
    printf("nz = %3d: max error against the quadrature %.3e\n", cells, e);
    free(p);
    sc_scene_free(&s);
  }
  const double o1 = log2(err[0] / err[1]), o2 = log2(err[1] / err[2]), o3 = log2(err[2] / err[3]);
  printf("observed order %.2f, %.2f, %.2f\n", o1, o2, o3);
  EXPECT(err[3] < err[2] && err[2] < err[1] && err[1] < err[0], "the error falls under refinement");
  EXPECT(o3 > 1.8, "second order expected, got %.2f", o3);
  EXPECT(fabs(mass - M) < 1e-12, "quadrature mass %.15f", mass);
  return t_finish("test_pressure_steady");
}
