/* Segregation without diffusion from a uniform mixture against the shock
 * solution (Gray & Thornton 2005). With phi the large fraction, phi0 at t = 0
 * and g = (B/C) phi (1 - phi): a pure-small layer grows from the base behind
 * a shock of speed [g]/[phi] = (B/C)(1 - phi0), a pure-large layer from the
 * plate behind one of speed -(B/C) phi0; they meet at t_seg = C/B, whatever
 * phi0, leaving the steady interface at z = 1 - phi0. The distance from the
 * fully segregated state, S(t) = int |phi - phi_final| dz, is therefore
 *   S(t) = 2 phi0 (1 - phi0) max(0, 1 - B t / C).
 * The scheme's S(t) is compared over all outputs on nz = 50, 100, 200: the
 * shocks are smeared over a few cells, so the error falls at first order. */
#include <stdlib.h>

#include "support.h"

int main(void) {
  const double B = 0.625, C = 2, phi0 = 0.4;
  const int nzs[3] = {50, 100, 200};
  double err[3];
  for (int r = 0; r < 3; r++) {
    char nz[32];
    snprintf(nz, sizeof nz, "grid.nz=%d", nzs[r]);
    const char *sets[] = {nz};
    sc_scene *s = t_scene("name: shock\nspecies: {sizes: [1.5, 1.0]}\nflux: {pressure: off}\nparams: {C: 2, D: 0}\n"
                          "grid: {nz: 50}\ninitial: {phi: [0.4, 0.6]}\ntime: {t_end: 4, output_dt: 0.05}\n"
                          "solver: {method: heun, dt: 0.001}\n",
                          sets, 1);
    long nout;
    double *h = t_history(s, &nout, NULL);
    const int cells = nzs[r];
    double e = 0, t_half = -1;
    for (long k = 0; k < nout; k++) {
      const double t = 0.05 * (double)k;
      double S = 0;
      for (int i = 0; i < cells; i++) {
        const double z = (i + 0.5) / cells, final = z > 1 - phi0 ? 1 : 0;
        S += fabs(h[(size_t)k * cells * 2 + 2 * (size_t)i] - final) / cells;
      }
      const double exact = 2 * phi0 * (1 - phi0) * fmax(0, 1 - B * t / C);
      e = fmax(e, fabs(S - exact));
      if (t_half < 0 && S <= phi0 * (1 - phi0)) t_half = t; /* S at half its start: exactly t_seg / 2 */
    }
    err[r] = e;
    printf("nz = %3d: max |S - S_exact| over t in [0, 4] = %.3e; S halves at t = %.2f (exact %.2f)\n", cells, e,
           t_half, C / B / 2);
    EXPECT(fabs(t_half - C / B / 2) <= 0.051, "nz %d: S halves at %.3f, exact %.3f", cells, t_half, C / B / 2);
    free(h);
    sc_scene_free(&s);
  }
  const double o1 = log2(err[0] / err[1]), o2 = log2(err[1] / err[2]);
  printf("observed order %.2f, %.2f (t_seg = C/B = %.2f)\n", o1, o2, C / B);
  EXPECT(err[2] < err[1] && err[1] < err[0], "the error falls under refinement");
  EXPECT(o2 > 0.7, "first order expected, got %.2f", o2);
  return t_finish("test_shock");
}
