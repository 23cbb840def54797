/* Pairwise segregation flux, model.md section 3:
 *   g_nu = (1/C) phi_nu sum_mu B_num phi_mu,   sum_nu g_nu = 0 (B antisymmetric),
 * and its Jacobian for the Kurganov-Tadmor local speed (section 5 step 3):
 *   full n x n:      J = (1/C)(diag(B phi) + diag(phi) B)
 *   thesis, n - 1:   J_nu,k = (1/C)(delta_nuk (B phi)_nu + phi_nu (B_nuk - B_nun)). */
#include "segregation.h"

#include <math.h>
#include <stdlib.h>

#include "scene/scene.h"

static void bphi(const sc_physics *ph, const double *phi, double *Bphi) {
  const int n = ph->n;
  for (int nu = 0; nu < n; nu++) {
    const double *row = ph->B + (size_t)nu * n;
    double s = 0;
    for (int mu = 0; mu < n; mu++) s += row[mu] * phi[mu];
    Bphi[nu] = s;
  }
}

void sc_pairwise_jacobian(const sc_physics *ph, const double *phi, double *Bphi, double *J) {
  const int n = ph->n, m = ph->m;
  const double ic = 1 / ph->C;
  bphi(ph, phi, Bphi);
  for (int nu = 0; nu < m; nu++) {
    const double *row = ph->B + (size_t)nu * n;
    const double last = (m < n) ? row[n - 1] : 0; /* d phi_n / d phi_k = -1 */
    for (int k = 0; k < m; k++) J[k * m + nu] = ic * phi[nu] * (row[k] - last);
    J[nu * m + nu] += ic * Bphi[nu];
  }
}

double sc_pairwise_field_bound(const sc_physics *ph, const double *phi, double *Bphi) {
  const int n = ph->n;
  bphi(ph, phi, Bphi);
  double wmax = 0, anorm = 0;
  for (int nu = 0; nu < n; nu++) {
    const double w = fabs(Bphi[nu]);
    if (w > wmax) wmax = w;
    double s = 0;
    for (int mu = 0; mu < n; mu++) s += fabs(ph->B[(size_t)nu * n + mu]) * sqrt(fmax(phi[mu], 0));
    s *= sqrt(fmax(phi[nu], 0));
    if (s > anorm) anorm = s;
  }
  return sqrt(wmax * wmax + anorm * anorm) / ph->C;
}

static void pairwise_flux(void *self, const double *phi, double *g) {
  const sc_pairwise *p = self;
  const sc_physics *ph = p->phys;
  const int n = ph->n, m = ph->m;
  const double ic = 1 / ph->C;
  for (int nu = 0; nu < m; nu++) {
    const double *row = ph->B + (size_t)nu * n;
    double s = 0;
    for (int mu = 0; mu < n; mu++) s += row[mu] * phi[mu];
    g[nu] = ic * phi[nu] * s;
  }
}

static double pairwise_speed(void *self, const double *phi) {
  sc_pairwise *p = self;
  switch (p->mode) {
    case SC_SPEED_FIELD: return sc_pairwise_field_bound(p->phys, phi, p->Bphi);
    case SC_SPEED_GERSHGORIN:
      sc_pairwise_jacobian(p->phys, phi, p->Bphi, p->J);
      return sc_gershgorin_bound(p->phys->m, p->J);
    default:
      sc_pairwise_jacobian(p->phys, phi, p->Bphi, p->J);
      return sc_spectral_radius(p->eig, p->J);
  }
}

int sc_pairwise_init(sc_pairwise *p, const sc_physics *phys, int mode) {
  const int m = phys->m;
  p->phys = phys;
  p->mode = mode;
  p->J = malloc((size_t)m * m * sizeof *p->J);
  p->Bphi = malloc((size_t)phys->n * sizeof *p->Bphi);
  p->eig = mode == SC_SPEED_EIGEN ? sc_eigen_work_new(m) : NULL;
  if (!p->J || !p->Bphi || (mode == SC_SPEED_EIGEN && !p->eig)) {
    sc_pairwise_free(p);
    return -1;
  }
  return 0;
}

void sc_pairwise_free(sc_pairwise *p) {
  free(p->J);
  free(p->Bphi);
  sc_eigen_work_free(p->eig);
  p->J = p->Bphi = NULL;
  p->eig = NULL;
}

sc_convective_term sc_pairwise_term(sc_pairwise *p) {
  return (sc_convective_term){"segregation", pairwise_flux, pairwise_speed, p};
}
