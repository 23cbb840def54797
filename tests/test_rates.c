/* Continuous breakage rates against the exact solution of the linear ODE
 * system they make when nothing moves the grains (B = 0, D = 0, no pressure
 * term): each cell is dphi/dt = (b K - K) phi on its own.
 *  - L -> S at constant k (exponent 0): phi_L = L0 exp(-k t);
 *  - the chain L -> M -> S at constant k: phi_M = (M0 + L0 k t) exp(-k t);
 *  - a load-dependent rate, exponent 1, P0 = 0, sigma = 0.5: the load is
 *    p(z) = 1 - z, so k(z) = k0 max(0, 2 (1 - z) - 1) and
 *    phi_L(z, t) = L0 exp(-k(z) t), zero rate above z = 1/2.
 * sum S = 0 keeps sum phi = 1 to round-off. */
#include <stdlib.h>

#include "support.h"

#define NOMOVE                                                                                     \
  "flux: {pressure: off}\nparams: {C: 2, D: 0}\ngrid: {nz: 8}\ntime: {t_end: 2, output_dt: 2}\n" \
  "solver: {method: erk, rtol: 1e-11, atol: 1e-14}\n"

int main(void) {
  {
    sc_scene *s = t_scene("name: r2\nspecies: {sizes: [1.5, 1.0], names: [L, S], B: [[0, 0], [0, 0]]}\n"
                          "initial: {phi: [0.6, 0.4]}\n" NOMOVE
                          "breakage: {fragments: {to: S}, rates: {k0: 0.7, exponent: 0, strength: {sigma_ref: 1}}}\n",
                          NULL, 0);
    double *p = t_run(s, NULL, NULL), e = 0, sum = 0;
    for (int i = 0; i < 8; i++) {
      e = fmax(e, fabs(p[2 * i] - 0.6 * exp(-1.4)));
      sum = fmax(sum, fabs(p[2 * i] + p[2 * i + 1] - 1));
    }
    printf("L -> S, k = 0.7, t = 2: max error %.3g, |sum - 1| %.3g\n", e, sum);
    EXPECT(e <= 1e-10 && sum <= 1e-15, "error %.3g, sum %.3g", e, sum);
    free(p);
    sc_scene_free(&s);
  }
  {
    sc_scene *s = t_scene("name: r3\nspecies: {sizes: [1.5, 1.2, 1.0], names: [L, M, S], B: [[0, 0, 0], [0, 0, 0], [0, 0, 0]]}\n"
                          "initial: {phi: [0.5, 0.3, 0.2]}\n" NOMOVE
                          "breakage: {fragments: {matrix: [[0, 0, 0], [1, 0, 0], [0, 1, 0]]}, "
                          "rates: {k0: 0.9, exponent: 0, strength: {sigma_ref: 1}}}\n",
                          NULL, 0);
    double *p = t_run(s, NULL, NULL), e = 0;
    const double k = 0.9, t = 2, L = 0.5 * exp(-k * t), M = (0.3 + 0.5 * k * t) * exp(-k * t);
    for (int i = 0; i < 8; i++) {
      e = fmax(e, fabs(p[3 * i] - L));
      e = fmax(e, fabs(p[3 * i + 1] - M));
      e = fmax(e, fabs(p[3 * i + 2] - (1 - L - M)));
    }
    printf("L -> M -> S, k = 0.9, t = 2: max error %.3g\n", e);
    EXPECT(e <= 1e-10, "chain error %.3g", e);
    free(p);
    sc_scene_free(&s);
  }
  {
    sc_scene *s = t_scene("name: rload\nspecies: {sizes: [1.5, 1.0], names: [L, S], B: [[0, 0], [0, 0]]}\n"
                          "initial: {phi: [0.6, 0.4]}\n" NOMOVE
                          "breakage: {fragments: {to: S}, rates: {k0: 0.8, exponent: 1, strength: {sigma_ref: 0.5, d_ref: 1.5}}}\n",
                          NULL, 0);
    double *p = t_run(s, NULL, NULL), e = 0;
    for (int i = 0; i < 8; i++) {
      const double z = (i + 0.5) / 8, k = 0.8 * fmax(0, 2 * (1 - z) - 1);
      e = fmax(e, fabs(p[2 * i] - 0.6 * exp(-k * 2)));
    }
    printf("load-dependent rate k0 max(0, load/sigma - 1): max error %.3g (top cell untouched: %.17g)\n", e, p[14]);
    EXPECT(e <= 1e-10, "load-dependent error %.3g", e);
    EXPECT(p[14] == 0.6, "no breakage where the load is below the strength");
    free(p);
    sc_scene_free(&s);
  }
  return t_finish("test_rates");
}
