/* P_{i+1/2} += (D/C)(phi_{i+1} - phi_i)/dz, model.md section 5 step 5. */
#include "diffusion.h"

#include <stddef.h>

#include "expr.h"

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

/* ---- D as an expression ---- */

/* D at face i+1/2 between the cell states a and b, and dbar there */
static double law_D(const sc_diffusion_law *L, int i, double dz, const double *a, const double *b, double *dbar) {
  const int n = L->phys->n;
  double d = 0;
  for (int k = 0; k < n; k++) d += L->sizes[k] * (a[k] + b[k]);
  d /= 2;
  *dbar = d;
  const double x[4] = {(i + 1) * dz, *L->time, L->gamma ? L->gamma[i + 1] : 0, d};
  return sc_expr_eval(L->D, x);
}

static void law_add(void *self, int i0, int i1, int nz, double dz, const double *phi, double *P) {
  const sc_diffusion_law *L = self;
  const int n = L->phys->n, m = L->phys->m;
  const double c = 1 / (L->phys->C * dz);
  const int end = i1 < nz ? i1 : nz - 1;
  for (int i = i0; i < end; i++) {
    const double *a = phi + (size_t)i * n, *b = a + n;
    double dbar;
    const double cd = c * law_D(L, i, dz, a, b, &dbar);
    double *p = P + (size_t)(i + 1 - i0) * m;
    for (int nu = 0; nu < m; nu++) p[nu] += cd * (b[nu] - a[nu]);
  }
}

/* P_nu = c D(dbar) (b_nu - a_nu), dbar = sum_k d_k (a_k + b_k)/2:
 *   dP_nu/db_k = c [D delta_nuk + (b_nu - a_nu) D'(dbar) w_k / 2],
 *   dP_nu/da_k = c [-D delta_nuk + (b_nu - a_nu) D'(dbar) w_k / 2],
 * w_k = d_k, or d_k - d_n in the thesis form (phi_n = 1 - sum y). */
static void law_add_jacobian(void *self, int nz, double dz, const double *phi, double *da, double *db) {
  const sc_diffusion_law *L = self;
  const int n = L->phys->n, m = L->phys->m;
  const size_t mm = (size_t)m * m;
  const double c = 1 / (L->phys->C * dz);
  for (int i = 0; i + 1 < nz; i++) {
    const double *a = phi + (size_t)i * n, *b = a + n;
    double dbar;
    const double D = law_D(L, i, dz, a, b, &dbar);
    const double x[4] = {(i + 1) * dz, *L->time, L->gamma ? L->gamma[i + 1] : 0, dbar};
    const double dD = sc_expr_diff(L->D, x, 3);
    double *oa = da + i * mm, *ob = db + i * mm;
    for (int nu = 0; nu < m; nu++) {
      const double half = c * (b[nu] - a[nu]) * dD / 2;
      for (int k = 0; k < m; k++) {
        const double w = L->sizes[k] - (m < n ? L->sizes[n - 1] : 0);
        oa[(size_t)nu * m + k] += half * w;
        ob[(size_t)nu * m + k] += half * w;
      }
      oa[(size_t)nu * m + nu] -= c * D;
      ob[(size_t)nu * m + nu] += c * D;
    }
  }
}

/* the bound over the scene's samples: the stability limit must hold at
 * every time and state the step will meet, not only at this one */
static double law_max(void *self, int nz, double dz, const double *phi) {
  const sc_diffusion_law *L = self;
  (void)nz, (void)dz, (void)phi;
  return L->bound / L->phys->C;
}

/* law_max is already a bound over every state and time of the run */
static double law_bound(void *self, int nz, double dz, double smax) {
  (void)smax;
  return law_max(self, nz, dz, NULL);
}

sc_diffusive_term sc_diffusion_law_term(sc_diffusion_law *law) {
  return (sc_diffusive_term){"diffusion", law_add, law_add_jacobian, law_max, law_bound, law};
}
