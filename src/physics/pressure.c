/* Pressure diffusion with overburden p(z) = P0 + 1 - z (model.md sections 3, 5):
 *   total  (eq. 2.13 with the full chain rule):
 *     P_{i+1/2} += (1/C) p(z_{i+1/2}) (f(phi_{i+1}) - f(phi_i)) / dz,
 *     f^nu = phi_nu (1 + sum_mu B_num phi_mu); sum_nu f^nu = 1, so the fluxes sum to zero.
 *   thesis (eq. 2.24, drop-last as published):
 *     P_{i+1/2} += (1/C) p(z_{i+1/2}) delta_nu (c_nu(phi_i) + c_nu(phi_{i+1}))/2,
 *     c_nu = 1 + sum_mu B_num phi_mu, delta = (phi_{i+1} - phi_i)/dz. */
#include "pressure.h"

#include <stdlib.h>

static double coefficient(const sc_physics *ph, const double *phi, int nu) {
  const double *row = ph->B + (size_t)nu * ph->n;
  double s = 1;
  for (int mu = 0; mu < ph->n; mu++) s += row[mu] * phi[mu];
  return s;
}

void sc_stress_partition(const sc_physics *ph, const double *phi, double *f) {
  for (int nu = 0; nu < ph->n; nu++) f[nu] = phi[nu] * coefficient(ph, phi, nu);
}

static void pressure_total_add(void *self, int nz, double dz, const double *phi, double *P) {
  const sc_pressure *p = self;
  const sc_physics *ph = p->phys;
  const int n = ph->n;
  for (int i = 0; i < nz; i++) sc_stress_partition(ph, phi + (size_t)i * n, p->cell + (size_t)i * n);
  const double scale = 1 / (ph->C * dz);
  for (int i = 0; i + 1 < nz; i++) {
    const double zf = (i + 1) * dz;
    const double c = scale * (ph->P0 + 1 - zf);
    const double *fa = p->cell + (size_t)i * n, *fb = fa + n;
    double *out = P + (size_t)(i + 1) * n;
    for (int nu = 0; nu < n; nu++) out[nu] += c * (fb[nu] - fa[nu]);
  }
}

static void pressure_thesis_add(void *self, int nz, double dz, const double *phi, double *P) {
  const sc_pressure *p = self;
  const sc_physics *ph = p->phys;
  const int n = ph->n, m = ph->m;
  for (int i = 0; i < nz; i++)
    for (int nu = 0; nu < m; nu++) p->cell[(size_t)i * n + nu] = coefficient(ph, phi + (size_t)i * n, nu);
  const double scale = 1 / (ph->C * dz);
  for (int i = 0; i + 1 < nz; i++) {
    const double zf = (i + 1) * dz;
    const double c = scale * (ph->P0 + 1 - zf);
    const double *a = phi + (size_t)i * n, *b = a + n;
    const double *ca = p->cell + (size_t)i * n, *cb = ca + n;
    double *out = P + (size_t)(i + 1) * m;
    for (int nu = 0; nu < m; nu++) out[nu] += c * (b[nu] - a[nu]) * (ca[nu] + cb[nu]) / 2;
  }
}

int sc_pressure_init(sc_pressure *p, const sc_physics *phys, int nz) {
  p->phys = phys;
  p->cell = malloc((size_t)nz * phys->n * sizeof *p->cell);
  return p->cell ? 0 : -1;
}

void sc_pressure_free(sc_pressure *p) {
  free(p->cell);
  p->cell = NULL;
}

sc_diffusive_term sc_pressure_term(sc_pressure *p, int thesis) {
  return (sc_diffusive_term){"pressure", thesis ? pressure_thesis_add : pressure_total_add, p};
}
