/* sum phi = 1 under erk on a diffusion-only column (B = 0, pressure off):
 * an explicit Runge-Kutta step keeps a linear invariant whatever its size,
 * so only round-off may move the sum. Beyond the stability interval of the
 * diffusive terms that round-off grows step after step until the error
 * test sees it at the level of the tolerances (1.8e-6 at rtol 1e-6 with
 * Bogacki-Shampine before erk's steps were kept inside the interval). */
#include <stdlib.h>

#include "support.h"

static const char *const tables[] = {"heun_euler", "bogacki_shampine", "dormand_prince", "verner"};
static const double rtols[] = {1e-4, 1e-6, 1e-8};

int main(void) {
  for (size_t k = 0; k < sizeof tables / sizeof *tables; k++)
    for (size_t r = 0; r < sizeof rtols / sizeof *rtols; r++) {
      char yaml[1024];
      snprintf(yaml, sizeof yaml,
               "name: column\n"
               "species: {sizes: [1.5, 1.0, 0.5], names: [L, S, D], B: [[0, 0, 0], [0, 0, 0], [0, 0, 0]]}\n"
               "flux: {pressure: off}\nparams: {C: 1, D: 0.1, P0: 0.5}\ngrid: {nz: 40}\n"
               "initial:\n  layers:\n    - {top: 0.25, phi: [1, 0, 0]}\n    - {top: 0.6, phi: [0, 1, 0]}\n"
               "    - {top: 1, phi: [0, 0, 1]}\n"
               "time: {t_end: 1, output_dt: 0.05}\n"
               "solver: {method: erk, erk_table: %s, rtol: %g, atol: %g}\n",
               tables[k], rtols[r], rtols[r] * 1e-3);
      sc_scene *s = t_scene(yaml, NULL, 0);
      long nout = 0;
      sc_run_report rep;
      double *h = t_history(s, &nout, &rep);
      EXPECT(nout == 21, "%s rtol %g: %ld outputs", tables[k], rtols[r], nout);
      /* the sum from the recorded states themselves, not from the report */
      double worst = 0;
      for (long i = 0; i < nout * 40; i++) {
        const double e = fabs(h[3 * i] + h[3 * i + 1] + h[3 * i + 2] - 1);
        if (e > worst) worst = e;
      }
      EXPECT(worst <= 1e-13, "%s rtol %g: max |sum phi - 1| %.3g over the outputs", tables[k], rtols[r], worst);
      EXPECT(rep.max_sum_error <= 1e-13, "%s rtol %g: the report's %.3g", tables[k], rtols[r], rep.max_sum_error);
      /* the column did diffuse: the interface cells moved away from 0 and 1 */
      EXPECT(h[(20 * 40 + 9) * 3] < 0.9 && h[(20 * 40 + 9) * 3] > 0.1, "%s: phi_L at z = 0.24, t = 1: %.3g",
             tables[k], h[(20 * 40 + 9) * 3]);
      free(h);
      sc_scene_free(&s);
    }
  return t_finish("erk_sum");
}
