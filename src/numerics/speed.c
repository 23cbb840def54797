#include "speed.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "dominant.h"
#include "hqr.h"
#include "numerics/lapack_module.h"

struct sc_eigen_work {
  int k;
  int lwork;
  double *wr, *wi, *work; /* work: dgeev's, allocated with the module */
  double *h; /* k x k copy for hqr (k <= SC_HQR_MAX) */
  const sc_lapack_module *lapack; /* loaded by the first matrix for dgeev */
};

sc_eigen_work *sc_eigen_work_new(int k) {
  sc_eigen_work *w = calloc(1, sizeof *w);
  if (!w) return NULL;
  w->k = k;
  w->wr = malloc((size_t)k * sizeof *w->wr);
  w->wi = malloc((size_t)k * sizeof *w->wi);
  w->h = malloc((size_t)k * k * sizeof *w->h);
  if (!w->wr || !w->wi || !w->h) {
    sc_eigen_work_free(w);
    return NULL;
  }
  return w;
}

/* segcrush_lapack.so and dgeev's workspace, once; 0 or -1 (the caller's
 * failure says the local speed could not be computed) */
static int load_lapack(sc_eigen_work *w) {
  if (w->lapack) return 0;
  char err[1024];
  const sc_lapack_module *mod = sc_module_load("lapack", "the exact local speed (LAPACK dgeev)", sizeof *mod, NULL,
                                               err, sizeof err);
  if (!mod) return -1;
  const int k = w->k;
  double *A = calloc((size_t)k * k, sizeof *A), query = 0;
  const int info = A ? mod->dgeev_values(k, A, w->wr, w->wi, &query, -1) : -1;
  free(A);
  if (info != 0) return -1;
  w->lwork = query < 4 * k ? 4 * k : (int)query;
  w->work = malloc((size_t)w->lwork * sizeof *w->work);
  if (!w->work) return -1;
  w->lapack = mod;
  return 0;
}

void sc_eigen_work_free(sc_eigen_work *w) {
  if (!w) return;
  free(w->wr);
  free(w->wi);
  free(w->work);
  free(w->h);
  free(w);
}

double sc_spectral_radius(sc_eigen_work *w, double *A) {
  const int k = w->k;
  /* 1x1 and 2x2 in closed form (same eigenvalues, no LAPACK call) */
  if (k == 1) return fabs(A[0]);
  if (k == 2) {
    /* the discriminant as ((a - d)/2)^2 + bc, not (tr/2)^2 - det, which
     * cancels when the eigenvalues are close (1 + 1e-9 read as 1) */
    const double half_tr = (A[0] + A[3]) / 2, half_diff = (A[0] - A[3]) / 2;
    const double disc = half_diff * half_diff + A[1] * A[2];
    if (disc < 0) return sqrt(fabs(A[0] * A[3] - A[1] * A[2])); /* complex pair: |lambda|^2 = det */
    return fabs(half_tr) + sqrt(disc);
  }
  if (k <= SC_HQR_MAX) {
    /* the certified dominant eigenvalue first (half QR's cost where it
     * applies, as on most segregation Jacobians; a refusal is cheap), else
     * all of them */
    const double rd = sc_dominant_spectral_radius(k, A);
    if (rd >= 0) return rd;
    memcpy(w->h, A, (size_t)k * k * sizeof *A);
    const double r = sc_hqr_spectral_radius(k, w->h);
    if (r >= 0) return r;
  }
  return sc_spectral_radius_dgeev(w, A); /* larger, or hqr did not converge */
}

double sc_spectral_radius_dgeev(sc_eigen_work *w, double *A) {
  const int k = w->k;
  if (load_lapack(w)) return -1;
  if (w->lapack->dgeev_values(k, A, w->wr, w->wi, w->work, w->lwork) != 0) return -1;
  double r = 0;
  for (int i = 0; i < k; i++) {
    const double a = hypot(w->wr[i], w->wi[i]);
    if (a > r) r = a;
  }
  return r;
}

double sc_gershgorin_bound(int k, const double *A) {
  double r = 0;
  for (int i = 0; i < k; i++) {
    double s = 0;
    for (int j = 0; j < k; j++) s += fabs(A[(size_t)j * k + i]);
    if (s > r) r = s;
  }
  return r;
}
