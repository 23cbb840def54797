/* Pressure diffusion with overburden p(z) = P0 + 1 - z (model.md sections 3, 5):
 *   total  (eq. 2.13 with the full chain rule):
 *     P_{i+1/2} += (1/C) p(z_{i+1/2}) (f(phi_{i+1}) - f(phi_i)) / dz,
 *     f^nu = phi_nu (1 + sum_mu B_num phi_mu); sum_nu f^nu = 1, so the fluxes sum to zero.
 *   thesis (eq. 2.24, drop-last as published):
 *     P_{i+1/2} += (1/C) p(z_{i+1/2}) delta_nu (c_nu(phi_i) + c_nu(phi_{i+1}))/2,
 *     c_nu = 1 + sum_mu B_num phi_mu, delta = (phi_{i+1} - phi_i)/dz.
 * With shear-rate B (eq. 3.8) B is s_{i+1/2} B at interface i+1/2, for both
 * cells' states (model.md section 5): c_nu = 1 + s (B phi)_nu there. The
 * cells keep (B phi) once; each face scales it by its own s.
 *
 * A stress partition of the scene's own (flux.stress_partition, total form
 * only) replaces f^nu by F(phi_nu, s (B phi)_nu, d_nu) / sum_mu F(...): the
 * normalisation keeps sum_nu f^nu = 1, so the fluxes still sum to zero;
 * for eq. 2.15 the sum is 1 + phi.B.phi = 1 already (B antisymmetric). */
#include "pressure.h"

#include <math.h>
#include <stdlib.h>

#include "bmatrix.h"
#include "expr.h"

static double bphi_row(const sc_physics *ph, const double *phi, int nu) {
  const double *row = ph->B + (size_t)nu * ph->n;
  double s = 0;
  for (int mu = 0; mu < ph->n; mu++) s += row[mu] * phi[mu];
  return s;
}

static double coefficient(const sc_physics *ph, const double *phi, int nu) { return 1 + bphi_row(ph, phi, nu); }

void sc_stress_partition(const sc_physics *ph, const double *phi, double *f) {
  for (int nu = 0; nu < ph->n; nu++) f[nu] = phi[nu] * coefficient(ph, phi, nu);
}

/* the factor of B at face i+1/2 (index i + 1 of bscale), 1 without shear-rate B */
static double face_scale(const sc_pressure *p, int i) { return p->bscale ? p->bscale[i + 1] : 1; }

/* (B phi)_nu of cells i0 .. end, for the m species with fluxes, into
 * p->cell from index 0 (a block of at most p->cells cells) */
static void cell_bphi(const sc_pressure *p, int i0, int end, const double *phi, int m) {
  const int n = p->phys->n;
  for (int i = i0; i <= end; i++) sc_bmatrix_times(n, m, p->BT, phi + (size_t)i * n, p->cell + (size_t)(i - i0) * n);
}

static void pressure_total_add(void *self, int i0, int i1, int nz, double dz, const double *phi, double *P) {
  const sc_pressure *p = self;
  const sc_physics *ph = p->phys;
  const int n = ph->n;
  const int end = i1 < nz ? i1 : nz - 1; /* the last face: i + 1 */
  cell_bphi(p, i0, end, phi, n);
  const double scale = 1 / (ph->C * dz);
  for (int i = i0; i < end; i++) {
    const double zf = (i + 1) * dz;
    const double c = scale * (ph->P0 + 1 - zf), s = face_scale(p, i);
    const double *a = phi + (size_t)i * n, *b = a + n;
    const double *wa = p->cell + (size_t)(i - i0) * n, *wb = wa + n;
    double *out = P + (size_t)(i + 1 - i0) * n;
    for (int nu = 0; nu < n; nu++) out[nu] += c * (b[nu] * (1 + s * wb[nu]) - a[nu] * (1 + s * wa[nu]));
  }
}

static void pressure_thesis_add(void *self, int i0, int i1, int nz, double dz, const double *phi, double *P) {
  const sc_pressure *p = self;
  const sc_physics *ph = p->phys;
  const int n = ph->n, m = ph->m;
  const int end = i1 < nz ? i1 : nz - 1;
  cell_bphi(p, i0, end, phi, m);
  const double scale = 1 / (ph->C * dz);
  for (int i = i0; i < end; i++) {
    const double zf = (i + 1) * dz;
    const double c = scale * (ph->P0 + 1 - zf), s = face_scale(p, i);
    const double *a = phi + (size_t)i * n, *b = a + n;
    const double *wa = p->cell + (size_t)(i - i0) * n, *wb = wa + n;
    double *out = P + (size_t)(i + 1 - i0) * m;
    for (int nu = 0; nu < m; nu++) out[nu] += c * (b[nu] - a[nu]) * ((1 + s * wa[nu]) + (1 + s * wb[nu])) / 2;
  }
}

/* total: dP/dy_i = -c F(phi_i), dP/dy_{i+1} = c F(phi_{i+1}),
 *   F_nu,k = df^nu/dphi_k = delta_nuk (1 + s (B phi)_nu) + s phi_nu B_nuk. */
static void pressure_total_add_jacobian(void *self, int nz, double dz, const double *phi, double *da, double *db) {
  const sc_pressure *p = self;
  const sc_physics *ph = p->phys;
  const int n = ph->n;
  const size_t mm = (size_t)n * n;
  const double scale = 1 / (ph->C * dz);
  for (int i = 0; i + 1 < nz; i++) {
    const double c = scale * (ph->P0 + 1 - (i + 1) * dz), s = face_scale(p, i);
    for (int side = 0; side < 2; side++) {
      const double *x = phi + (size_t)(i + side) * n;
      double *out = (side ? db : da) + i * mm;
      const double sgn = side ? c : -c;
      double *w = p->cell; /* B x (the flux's own workspace, free between its calls) */
      sc_bmatrix_times(n, n, p->BT, x, w);
      for (int nu = 0; nu < n; nu++) {
        const double *row = ph->B + (size_t)nu * n;
        for (int k = 0; k < n; k++) out[(size_t)nu * n + k] += sgn * s * x[nu] * row[k];
        out[(size_t)nu * n + nu] += sgn * (1 + s * w[nu]);
      }
    }
  }
}

/* thesis: P_nu = c (b_nu - a_nu)(c_nu(a) + c_nu(b))/2, dc_nu/dy_k = s (B_nuk - B_nun):
 *   dP_nu/db_k = c [delta_nuk (ca + cb)/2 + (b_nu - a_nu)/2 (B_nuk - B_nun)]
 *   dP_nu/da_k = c [-delta_nuk (ca + cb)/2 + (b_nu - a_nu)/2 (B_nuk - B_nun)] */
static void pressure_thesis_add_jacobian(void *self, int nz, double dz, const double *phi, double *da, double *db) {
  const sc_pressure *p = self;
  const sc_physics *ph = p->phys;
  const int n = ph->n, m = ph->m;
  const size_t mm = (size_t)m * m;
  const double scale = 1 / (ph->C * dz);
  for (int i = 0; i + 1 < nz; i++) {
    const double c = scale * (ph->P0 + 1 - (i + 1) * dz), s = face_scale(p, i);
    const double *a = phi + (size_t)i * n, *b = a + n;
    double *oa = da + i * mm, *ob = db + i * mm;
    for (int nu = 0; nu < m; nu++) {
      const double *row = ph->B + (size_t)nu * n;
      const double half_sum = ((1 + s * bphi_row(ph, a, nu)) + (1 + s * bphi_row(ph, b, nu))) / 2;
      const double half_diff = (b[nu] - a[nu]) / 2;
      for (int k = 0; k < m; k++) {
        const double cross = c * s * half_diff * (row[k] - row[n - 1]);
        oa[(size_t)nu * m + k] += cross;
        ob[(size_t)nu * m + k] += cross;
      }
      oa[(size_t)nu * m + nu] -= c * half_sum;
      ob[(size_t)nu * m + nu] += c * half_sum;
    }
  }
}

/* (1/C) p(z_f) (1 + max_nu (B phi)_nu) over both cells of each face: in the
 * total form the eigenvalues of df/dphi have real parts <= 1 + max B phi
 * (model.md section 3); in the thesis form it is the largest coefficient. */
static double pressure_max(void *self, int nz, double dz, const double *phi) {
  const sc_pressure *p = self;
  const sc_physics *ph = p->phys;
  const int n = ph->n;
  double kmax = 0;
  for (int i = 0; i + 1 < nz; i++) {
    double cmax = 0;
    const double s = face_scale(p, i);
    for (int side = 0; side < 2; side++)
      for (int nu = 0; nu < n; nu++) {
        const double c = 1 + s * bphi_row(ph, phi + (size_t)(i + side) * n, nu);
        if (c > cmax) cmax = c;
      }
    const double k = (ph->P0 + 1 - (i + 1) * dz) * cmax / ph->C;
    if (k > kmax) kmax = k;
  }
  return kmax;
}

/* pressure_max over the simplex: (B phi)_nu is a convex combination of row
 * nu of B, so it is at most the row's largest entry (and 0 at the vertex of
 * nu itself); the largest load p is at the lowest face. */
static double pressure_bound(void *self, int nz, double dz, double smax) {
  const sc_pressure *p = self;
  const sc_physics *ph = p->phys;
  double bmax = 0;
  for (int k = 0; k < ph->n * ph->n; k++) bmax = fmax(bmax, ph->B[k]);
  return nz > 1 ? (ph->P0 + 1 - dz) * (1 + smax * bmax) / ph->C : 0;
}

/* ---- a stress partition of the scene's own ---- */

double sc_partition_law(struct sc_expr *e, const sc_physics *ph, const double *sizes, const double *phi, double s,
                        double *F, double *f, double *J, double *work) {
  const int n = ph->n;
  double *Fp = work, *Fb = work ? work + n : NULL, S = 0; /* work only with J */
  for (int nu = 0; nu < n; nu++) {
    const double v[3] = {phi[nu], s * bphi_row(ph, phi, nu), sizes[nu]};
    F[nu] = sc_expr_eval(e, v);
    S += F[nu];
    if (J) {
      Fp[nu] = sc_expr_diff(e, v, 0);
      Fb[nu] = sc_expr_diff(e, v, 1);
    }
  }
  const double inv = 1 / S;
  for (int nu = 0; nu < n; nu++) f[nu] = F[nu] * inv;
  if (!J) return S;
  /* dF_nu/dphi_k = Fp_nu delta_nuk + Fb_nu s B_nuk; dS/dphi_k = Fp_k + s sum_mu Fb_mu B_muk;
   * df^nu/dphi_k = dF_nu/dphi_k / S - F_nu dS/dphi_k / S^2 */
  for (int k = 0; k < n; k++) {
    double g = Fp[k];
    for (int mu = 0; mu < n; mu++) g += s * Fb[mu] * ph->B[(size_t)mu * n + k];
    for (int nu = 0; nu < n; nu++)
      J[(size_t)nu * n + k] = ((nu == k ? Fp[nu] : 0) + Fb[nu] * s * ph->B[(size_t)nu * n + k]) * inv - f[nu] * g * inv;
  }
  return S;
}

static void partition_total_add(void *self, int i0, int i1, int nz, double dz, const double *phi, double *P) {
  const sc_pressure *p = self;
  const sc_physics *ph = p->phys;
  const int n = ph->n;
  const int end = i1 < nz ? i1 : nz - 1;
  const double scale = 1 / (ph->C * dz);
  double *F = p->work, *fa = F + n, *fb = fa + n;
  for (int i = i0; i < end; i++) {
    const double c = scale * (ph->P0 + 1 - (i + 1) * dz), s = face_scale(p, i);
    const double *a = phi + (size_t)i * n, *b = a + n;
    if (p->bscale || i == i0) sc_partition_law(p->partition, ph, p->sizes, a, s, F, fa, NULL, NULL);
    else { /* one factor everywhere: cell i's partition is the last face's upper one */
      double *t = fa;
      fa = fb;
      fb = t;
    }
    sc_partition_law(p->partition, ph, p->sizes, b, s, F, fb, NULL, NULL);
    double *out = P + (size_t)(i + 1 - i0) * n;
    for (int nu = 0; nu < n; nu++) out[nu] += c * (fb[nu] - fa[nu]);
  }
}

/* dP/dy_i = -c J(phi_i), dP/dy_{i+1} = c J(phi_{i+1}), J = df/dphi */
static void partition_total_add_jacobian(void *self, int nz, double dz, const double *phi, double *da, double *db) {
  const sc_pressure *p = self;
  const sc_physics *ph = p->phys;
  const int n = ph->n;
  const size_t mm = (size_t)n * n;
  const double scale = 1 / (ph->C * dz);
  double *F = p->work, *f = F + n, *w = f + n, *J = w + 2 * n;
  for (int i = 0; i + 1 < nz; i++) {
    const double c = scale * (ph->P0 + 1 - (i + 1) * dz), s = face_scale(p, i);
    for (int side = 0; side < 2; side++) {
      sc_partition_law(p->partition, ph, p->sizes, phi + (size_t)(i + side) * n, s, F, f, J, w);
      double *out = (side ? db : da) + i * mm;
      const double sgn = side ? c : -c;
      for (size_t e = 0; e < mm; e++) out[e] += sgn * J[e];
    }
  }
}

/* (1/C) p(z) times the sampled bound on df/dphi's spectral radius, at the
 * face of the largest overburden */
static double partition_max(void *self, int nz, double dz, const double *phi) {
  const sc_pressure *p = self;
  (void)nz, (void)phi;
  return (p->phys->P0 + 1 - dz) * p->partition_bound / p->phys->C;
}

/* the same over the simplex: the sampled bound holds for every state */
static double partition_simplex_bound(void *self, int nz, double dz, double smax) {
  (void)smax;
  return partition_max(self, nz, dz, NULL);
}

int sc_pressure_init(sc_pressure *p, const sc_physics *phys, int cells) {
  p->phys = phys;
  p->bscale = NULL;
  p->cell = malloc((size_t)cells * phys->n * sizeof *p->cell);
  p->BT = malloc((size_t)phys->n * phys->n * sizeof *p->BT);
  if (p->partition) p->work = malloc((4 + (size_t)phys->n) * phys->n * sizeof *p->work);
  if (!p->cell || !p->BT || (p->partition && !p->work)) return -1;
  sc_bmatrix_transpose(phys->n, phys->B, 0, p->BT);
  return 0;
}

void sc_pressure_free(sc_pressure *p) {
  free(p->cell);
  free(p->BT);
  free(p->work);
  p->cell = p->BT = p->work = NULL;
}

sc_diffusive_term sc_pressure_term(sc_pressure *p, int thesis) {
  if (p->partition)
    return (sc_diffusive_term){"pressure", partition_total_add, partition_total_add_jacobian, partition_max, partition_simplex_bound,
                               p};
  if (thesis) return (sc_diffusive_term){"pressure", pressure_thesis_add, pressure_thesis_add_jacobian, pressure_max, pressure_bound,
                                                  p};
  return (sc_diffusive_term){"pressure", pressure_total_add, pressure_total_add_jacobian, pressure_max, pressure_bound, p};
}
