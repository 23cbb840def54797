/* Pairwise segregation flux, model.md section 3:
 *   g_nu = (1/C) phi_nu sum_mu B_num phi_mu,   sum_nu g_nu = 0 (B antisymmetric),
 * and its Jacobian for the Kurganov-Tadmor local speed (section 5 step 3):
 *   full n x n:      J = (1/C)(diag(B phi) + diag(phi) B)
 *   thesis, n - 1:   J_nu,k = (1/C)(delta_nuk (B phi)_nu + phi_nu (B_nuk - B_nun)).
 * Since 1^T J = 0, J maps sum-zero vectors to sum-zero vectors and acts on
 * them as the reduced matrix; its remaining eigenvalue is 0. So the exact
 * speed of every form is taken from the (n-1) x (n-1) matrix, which is
 * cheaper for dgeev; the bounds use the matrix of the form (model.md). */
#include "segregation.h"

#include <math.h>
#include <stdlib.h>

#include "bmatrix.h"
#include "config/config.h"

static void bphi(const sc_physics *ph, const double *phi, double *Bphi) {
  const int n = ph->n;
  for (int nu = 0; nu < n; nu++) {
    const double *row = ph->B + (size_t)nu * n;
    double s = 0;
    for (int mu = 0; mu < n; mu++) s += row[mu] * phi[mu];
    Bphi[nu] = s;
  }
}

/* J from B phi already computed; column-major, k = ph->m */
static void jacobian_from(const sc_physics *ph, const double *phi, const double *Bphi, double *J) {
  const int n = ph->n, m = ph->m;
  const double ic = 1 / ph->C;
  for (int nu = 0; nu < m; nu++) {
    const double *row = ph->B + (size_t)nu * n;
    const double last = (m < n) ? row[n - 1] : 0; /* d phi_n / d phi_k = -1 */
    for (int k = 0; k < m; k++) J[(size_t)k * m + nu] = ic * phi[nu] * (row[k] - last);
    J[(size_t)nu * m + nu] += ic * Bphi[nu];
  }
}

void sc_pairwise_jacobian(const sc_physics *ph, const double *phi, double *Bphi, double *J) {
  bphi(ph, phi, Bphi);
  jacobian_from(ph, phi, Bphi, J);
}

/* w = B phi (given), A = diag(sqrt phi) B diag(sqrt phi); |lambda|^2 <= max w^2 + ||A||_1^2.
 * The row sums of |A| by the columns of |B| (|B|^T, kept by sc_pairwise_init):
 * the same sums in the same order as row by row (sc_bmatrix_times). sq
 * holds 2n: sqrt(phi), then |B| sqrt(phi). */
static double field_from(const sc_pairwise *p, const double *phi, const double *Bphi, double *sq) {
  const sc_physics *ph = p->phys;
  const int n = ph->n;
  double *a = sq + n;
  for (int mu = 0; mu < n; mu++) sq[mu] = sqrt(phi[mu] > 0 ? phi[mu] : 0);
  sc_bmatrix_times(n, n, p->absBT, sq, a);
  double wmax = 0, anorm = 0;
  for (int nu = 0; nu < n; nu++) {
    const double r = a[nu] * sq[nu];
    if (fabs(Bphi[nu]) > wmax) wmax = fabs(Bphi[nu]);
    if (r > anorm) anorm = r;
  }
  return sqrt(wmax * wmax + anorm * anorm) / ph->C;
}

double sc_pairwise_field_bound(const sc_pairwise *p, const double *phi, double *work) {
  sc_bmatrix_times(p->phys->n, p->phys->n, p->BT, phi, work);
  return field_from(p, phi, work, work + p->phys->n);
}

static double pairwise_flux_speed(void *self, const double *phi, double *g) {
  sc_pairwise *p = self;
  const sc_physics *ph = p->phys;
  const double ic = 1 / ph->C;
  sc_bmatrix_times(ph->n, ph->n, p->BT, phi, p->Bphi);
  for (int nu = 0; nu < ph->m; nu++) g[nu] = ic * phi[nu] * p->Bphi[nu];
  switch (p->mode) {
    case SC_SPEED_FIELD: return field_from(p, phi, p->Bphi, p->Bphi + ph->n);
    case SC_SPEED_GERSHGORIN:
      jacobian_from(ph, phi, p->Bphi, p->J);
      return sc_gershgorin_bound(ph->m, p->J);
    default:
      jacobian_from(&p->reduced, phi, p->Bphi, p->J);
      return sc_spectral_radius(p->eig, p->J);
  }
}

int sc_pairwise_init(sc_pairwise *p, const sc_physics *phys, int mode) {
  const int m = phys->m;
  p->phys = phys;
  p->reduced = *phys;
  p->reduced.m = phys->n - 1;
  p->mode = mode;
  p->J = malloc((size_t)m * m * sizeof *p->J);
  p->Bphi = malloc(3 * (size_t)phys->n * sizeof *p->Bphi);
  p->BT = malloc(2 * (size_t)phys->n * phys->n * sizeof *p->BT);
  p->eig = mode == SC_SPEED_EIGEN ? sc_eigen_work_new(phys->n - 1) : NULL;
  if (!p->J || !p->Bphi || !p->BT || (mode == SC_SPEED_EIGEN && !p->eig)) {
    sc_pairwise_free(p);
    return -1;
  }
  double *absBT = p->BT + (size_t)phys->n * phys->n;
  sc_bmatrix_transpose(phys->n, phys->B, 0, p->BT);
  sc_bmatrix_transpose(phys->n, phys->B, 1, absBT);
  p->absBT = absBT;
  return 0;
}

void sc_pairwise_free(sc_pairwise *p) {
  free(p->J);
  free(p->Bphi);
  free(p->BT);
  sc_eigen_work_free(p->eig);
  p->J = p->Bphi = p->BT = NULL;
  p->absBT = NULL;
  p->eig = NULL;
}

/* With Bmax = max |B_num| and phi on the simplex (B_nunu = 0):
 *   |w_nu| = (1/C)|sum_mu B_num phi_mu| <= (Bmax/C)(1 - phi_nu) <= Bmax/C,
 *   row nu of |A|: (1/C) sqrt(phi_nu) sum_mu |B_num| sqrt(phi_mu)
 *     <= (Bmax/C) sqrt(phi_nu) sqrt((n - 1)(1 - phi_nu)) <= (Bmax/C) sqrt(n - 1)/2,
 * so the field bound of model.md section 5 (which bounds the exact
 * eigenvalues too) is at most (Bmax/C) sqrt(1 + (n - 1)/4). Gershgorin's
 * row sums: n x n, (1/C)(|w_nu| + phi_nu sum_mu |B_num|) <= (Bmax/C) max(1, n - 1);
 * reduced (thesis form, phi_n = 1 - sum), with one more |J_nu,n| per entry,
 * <= (Bmax/C)(1 + phi_nu (2n - 4)) <= (Bmax/C) max(1, 2n - 3). */
static double pairwise_speed_bound(void *self) {
  const sc_pairwise *p = self;
  const sc_physics *ph = p->phys;
  const int n = ph->n;
  double bmax = 0;
  for (int k = 0; k < n * n; k++) bmax = fmax(bmax, fabs(ph->B[k]));
  if (p->mode != SC_SPEED_GERSHGORIN) return bmax / ph->C * sqrt(1 + (n - 1) / 4.0);
  return bmax / ph->C * fmax(1, ph->m == n ? n - 1 : 2 * n - 3);
}

sc_convective_term sc_pairwise_term(sc_pairwise *p) {
  return (sc_convective_term){"segregation", pairwise_flux_speed, pairwise_speed_bound, p};
}
