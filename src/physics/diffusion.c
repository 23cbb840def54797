/* P_{i+1/2} += (D/C)(phi_{i+1} - phi_i)/dz, model.md section 5 step 5. */
#include "diffusion.h"

#include <stddef.h>

static void diffusion_add(void *self, int nz, double dz, const double *phi, double *P) {
  const sc_physics *ph = self;
  const int n = ph->n, m = ph->m;
  const double c = ph->D / ph->C / dz;
  for (int i = 0; i + 1 < nz; i++) {
    const double *a = phi + (size_t)i * n, *b = a + n;
    double *p = P + (size_t)(i + 1) * m;
    for (int nu = 0; nu < m; nu++) p[nu] += c * (b[nu] - a[nu]);
  }
}

sc_diffusive_term sc_diffusion_term(const sc_physics *phys) {
  return (sc_diffusive_term){"diffusion", diffusion_add, (void *)phys};
}
