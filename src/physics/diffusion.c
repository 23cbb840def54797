/* P_{i+1/2} += (D/C)(phi_{i+1} - phi_i)/dz, model.md section 5 step 5. */
#include "diffusion.h"

#include <stddef.h>

static void diffusion_add(void *self, int i0, int i1, int nz, double dz, const double *phi, double *P) {
  const sc_physics *ph = self;
  const int n = ph->n, m = ph->m;
  const double c = ph->D / ph->C / dz;
  const int end = i1 < nz ? i1 : nz - 1; /* the last face: i + 1 */
  for (int i = i0; i < end; i++) {
    const double *a = phi + (size_t)i * n, *b = a + n;
    double *p = P + (size_t)(i + 1 - i0) * m;
    for (int nu = 0; nu < m; nu++) p[nu] += c * (b[nu] - a[nu]);
  }
}

/* dP/dy_i = -c I, dP/dy_{i+1} = c I */
static void diffusion_add_jacobian(void *self, int nz, double dz, const double *phi, double *da, double *db) {
  const sc_physics *ph = self;
  const int m = ph->m;
  const double c = ph->D / ph->C / dz;
  (void)phi;
  for (int i = 0; i + 1 < nz; i++)
    for (int nu = 0; nu < m; nu++) {
      da[(size_t)i * m * m + (size_t)nu * m + nu] -= c;
      db[(size_t)i * m * m + (size_t)nu * m + nu] += c;
    }
}

static double diffusion_max(void *self, int nz, double dz, const double *phi) {
  const sc_physics *ph = self;
  (void)nz, (void)dz, (void)phi;
  return ph->D / ph->C;
}

static double diffusion_bound(void *self, int nz, double dz, double smax) {
  const sc_physics *ph = self;
  (void)nz, (void)dz, (void)smax;
  return ph->D / ph->C;
}

sc_diffusive_term sc_diffusion_term(const sc_physics *phys) {
  return (sc_diffusive_term){"diffusion", diffusion_add, diffusion_add_jacobian, diffusion_max, diffusion_bound,
                             (void *)phys};
}
