/* Asymmetric bi-disperse segregation flux (Gajjar & Gray 2014; model.md
 * section 3): with phi = phi_small,
 *   g_small = -(B/C) A_k phi (1 - phi) (1 - k phi),  g_large = -g_small,
 * (1 - phi) evaluated as phi_large (model.md section 5). */
#ifndef SC_ASYMMETRIC_H
#define SC_ASYMMETRIC_H

#include "terms.h"

typedef struct sc_asymmetric {
  const sc_physics *phys;
  int small, large; /* species indices */
  double B;         /* B_large,small > 0 */
  double kappa, A;
  int mode;         /* sc_local_speed: gershgorin bounds the Jacobian of the form, the others take the exact value */
} sc_asymmetric;

/* The A_kappa that makes max over [0,1] of A phi (1-phi)(1-k phi) = 1/4. */
double sc_asymmetric_default_amplitude(double kappa);
/* phys->n must be 2; B[large][small] > 0 picks the species. A <= 0: the default. mode: an sc_local_speed. */
void sc_asymmetric_init(sc_asymmetric *a, const sc_physics *phys, double kappa, double A, int mode);
sc_convective_term sc_asymmetric_term(sc_asymmetric *a);

#endif
