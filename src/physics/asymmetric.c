/* Asymmetric flux. With h = A phi_s phi_l (1 - k phi_s), g_s = -(B/C) h and
 * g_l = (B/C) h. Its Jacobian over (phi_s, phi_l) is (B/C) [[-h_s, -h_l],
 * [h_s, h_l]], eigenvalues 0 and (B/C)(h_l - h_s), with
 * h_s = A phi_l (1 - 2 k phi_s) and h_l = A phi_s (1 - k phi_s). The exact
 * local speed is |that| in every form (the thesis form's 1 x 1 Jacobian
 * d g_1/d phi_1 with phi_2 = 1 - phi_1 is the same number up to sign); the
 * `field` mode takes it too (model.md section 5). `gershgorin` bounds the
 * Jacobian of the form (model.md section 5 step 3): in the total and off
 * forms the 2 x 2 one above, whose every row sums to (B/C)(|h_s| + |h_l|);
 * in the thesis form the 1 x 1 one, whose bound is the exact value.
 *
 * Default amplitude: h(p) = p (1-p)(1-k p) peaks where
 * h' = 1 - 2(1+k) p + 3k p^2 = 0, p* = ((1+k) - sqrt(1 - k + k^2)) / (3k)
 * (p* = 1/2 at k = 0), and A = 1 / (4 h(p*)). */
#include "asymmetric.h"

#include <math.h>

#include "config/config.h"

double sc_asymmetric_default_amplitude(double k) {
  /* the root written without cancellation: p* = 1 / ((1+k) + sqrt(1 - k + k^2)) */
  const double p = 1 / ((1 + k) + sqrt(1 - k + k * k));
  return 1 / (4 * p * (1 - p) * (1 - k * p));
}

static double asymmetric_flux_speed(void *self, const double *phi, double *g) {
  const sc_asymmetric *a = self;
  const sc_physics *ph = a->phys;
  const double ps = phi[a->small], pl = phi[a->large], c = a->B / ph->C;
  const double h = a->A * ps * pl * (1 - a->kappa * ps);
  const double hs = a->A * pl * (1 - 2 * a->kappa * ps), hl = a->A * ps * (1 - a->kappa * ps);
  double gs = -c * h, gl = c * h;
  for (int nu = 0; nu < ph->m; nu++) g[nu] = nu == a->small ? gs : gl;
  if (a->mode == SC_SPEED_GERSHGORIN && ph->m == 2) return c * (fabs(hs) + fabs(hl));
  return fabs(c * (hl - hs));
}

void sc_asymmetric_init(sc_asymmetric *a, const sc_physics *phys, double kappa, double A, int mode) {
  a->phys = phys;
  a->large = phys->B[1] > 0 ? 0 : 1; /* B[0][1] > 0: species 0 rises, so it is the large one */
  a->small = 1 - a->large;
  a->B = fabs(phys->B[1]);
  a->kappa = kappa;
  a->A = A > 0 ? A : sc_asymmetric_default_amplitude(kappa);
  a->mode = mode;
}

/* g_small = -(B/C) A h(phi), h = phi (1 - phi)(1 - k phi); on [0, 1]
 * h' = 1 - 2(1 + k) phi + 3 k phi^2 lies in [-1, 1] (1 at phi = 0, k - 1 at
 * phi = 1, 1 - (1 + k)^2/(3k) >= -1/3 at its vertex), and each partial
 * derivative of g over (phi_small, phi_large) is at most (B/C) A phi_l or
 * (B/C) A phi_s in size, their sum (B/C) A: so (B/C) A bounds the exact
 * speed and the Jacobian's row sums alike. */
static double asymmetric_speed_bound(void *self) {
  const sc_asymmetric *a = self;
  return a->B / a->phys->C * a->A;
}

sc_convective_term sc_asymmetric_term(sc_asymmetric *a) {
  return (sc_convective_term){"segregation_asymmetric", asymmetric_flux_speed, asymmetric_speed_bound, a};
}
