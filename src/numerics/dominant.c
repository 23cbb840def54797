/* The certified dominant eigenvalue of a nearly symmetrisable matrix
 * (dominant.h). Every step either keeps its round-off inside the margin
 * added to eps or refuses, so a refusal costs a wasted attempt and never a
 * wrong speed. */
#include "dominant.h"

#include <float.h>
#include <math.h>
#include <stddef.h>

#define KMAX 16
#define AT(M, i, j) (M)[(size_t)(j) * KMAX + (size_t)(i)]
/* libm's fmax and fmin are calls at -O2 */
#define MAX(a, b) ((a) > (b) ? (a) : (b))
#define MIN(a, b) ((a) < (b) ? (a) : (b))

/* eigenvalues below x of the symmetric tridiagonal (d, e2 = e^2) */
static int sturm_below(int k, const double *d, const double *e2, double x, double pivmin) {
  int count = 0;
  double q = d[0] - x;
  for (int i = 0;; i++) {
    if (fabs(q) < pivmin) q = -pivmin;
    count += q < 0;
    if (i == k - 1) return count;
    q = d[i + 1] - x - e2[i] / q;
  }
}

/* S (symmetric, both triangles stored) to tridiagonal (d, e) by
 * Householder reflections; S is overwritten */
static void tridiagonal(int k, double *S, double *d, double *e) {
  double v[KMAX], p[KMAX];
  for (int j = 0; j < k - 2; j++) {
    const int r = j + 1;
    double ss = 0;
    for (int i = r; i < k; i++) ss += AT(S, i, j) * AT(S, i, j);
    const double x0 = AT(S, r, j);
    int zero = 1; /* already tridiagonal in this column */
    for (int i = r + 1; i < k; i++) zero &= AT(S, i, j) == 0;
    if (zero) {
      e[j] = x0;
      continue;
    }
    const double alpha = -copysign(sqrt(ss), x0);
    for (int i = r; i < k; i++) v[i] = AT(S, i, j);
    v[r] -= alpha;
    const double tau = 1 / (ss - alpha * x0); /* 2 / v^T v */
    e[j] = alpha;
    /* p = tau S22 v, w = p - (tau/2)(p^T v) v, S22 -= v w^T + w v^T */
    for (int i = r; i < k; i++) {
      double s = 0;
      for (int l = r; l < k; l++) s += AT(S, l, i) * v[l];
      p[i] = tau * s;
    }
    double pv = 0;
    for (int i = r; i < k; i++) pv += p[i] * v[i];
    const double half = tau / 2 * pv;
    for (int i = r; i < k; i++) p[i] -= half * v[i];
    for (int l = r; l < k; l++)
      for (int i = r; i < k; i++) AT(S, i, l) -= v[i] * p[l] + p[i] * v[l];
  }
  for (int i = 0; i < k; i++) d[i] = AT(S, i, i);
  if (k >= 2) e[k - 2] = AT(S, k - 1, k - 2);
}

/* LU with partial pivoting of M (k x k, stride KMAX) in place; 0, or -1 on
 * a zero pivot */
static int lu(int k, double *M, int *piv) {
  for (int j = 0; j < k; j++) {
    int pr = j;
    for (int i = j + 1; i < k; i++)
      if (fabs(AT(M, i, j)) > fabs(AT(M, pr, j))) pr = i;
    piv[j] = pr;
    if (AT(M, pr, j) == 0) return -1;
    if (pr != j)
      for (int l = 0; l < k; l++) {
        const double t = AT(M, j, l);
        AT(M, j, l) = AT(M, pr, l);
        AT(M, pr, l) = t;
      }
    const double inv = 1 / AT(M, j, j);
    for (int i = j + 1; i < k; i++) AT(M, i, j) *= inv;
    for (int l = j + 1; l < k; l++) {
      const double u = AT(M, j, l);
      if (u != 0)
        for (int i = j + 1; i < k; i++) AT(M, i, l) -= AT(M, i, j) * u;
    }
  }
  return 0;
}

/* x <- M^-1 x (trans 0) or M^-T x (trans 1), from lu(): P M = L U with
 * the rows exchanged whole, so the exchanges go before L (and after L^T) */
static void lu_solve(int k, const double *M, const int *piv, int trans, double *x) {
  if (!trans) {
    for (int j = 0; j < k; j++) {
      const double t = x[piv[j]];
      x[piv[j]] = x[j];
      x[j] = t;
    }
    for (int j = 0; j < k; j++)
      for (int i = j + 1; i < k; i++) x[i] -= AT(M, i, j) * x[j];
    for (int j = k - 1; j >= 0; j--) {
      x[j] /= AT(M, j, j);
      for (int i = 0; i < j; i++) x[i] -= AT(M, i, j) * x[j];
    }
  } else {
    for (int j = 0; j < k; j++) { /* U^T */
      double s = x[j];
      for (int i = 0; i < j; i++) s -= AT(M, i, j) * x[i];
      x[j] = s / AT(M, j, j);
    }
    for (int j = k - 1; j >= 0; j--) { /* L^T */
      double s = x[j];
      for (int i = j + 1; i < k; i++) s -= AT(M, i, j) * x[i];
      x[j] = s;
    }
    for (int j = k - 1; j >= 0; j--) {
      const double t = x[piv[j]];
      x[piv[j]] = x[j];
      x[j] = t;
    }
  }
}

static double normalise(int k, double *x) {
  double m = 0;
  for (int i = 0; i < k; i++) m = MAX(m, fabs(x[i]));
  if (!(m > 0) || !isfinite(m)) return -1;
  const double inv = 1 / m;
  for (int i = 0; i < k; i++) x[i] *= inv;
  return m;
}

double sc_dominant_spectral_radius(int k, const double *A) {
  if (k < 3 || k > KMAX) return -1;
  double Jp[KMAX * KMAX], S[KMAX * KMAX], dd[KMAX];
  /* D from the ratios against the middle index r: d_i^2 = J_ir / J_ri */
  const int r = k / 2;
  for (int i = 0; i < k; i++) {
    if (i == r) {
      dd[i] = 1;
      continue;
    }
    const double air = A[(size_t)r * k + i], ari = A[(size_t)i * k + r];
    if (ari == 0) return -1;
    const double q = air / ari;
    if (!(q > 0) || !isfinite(q)) return -1;
    dd[i] = sqrt(q);
  }
  /* J' = D^-1 A D, scaled by a power of two to a largest entry in [1, 2)
   * (exact), so that the squares below neither underflow (a skew part
   * taken for 0 would certify a wrong eigenvalue) nor overflow */
  double jmax = 0;
  for (int j = 0; j < k; j++)
    for (int i = 0; i < k; i++) {
      const double v = A[(size_t)j * k + i] * (dd[j] / dd[i]);
      if (!isfinite(v)) return -1;
      AT(Jp, i, j) = v;
      jmax = MAX(jmax, fabs(v));
    }
  if (!(jmax > 0)) return -1;
  const int scale = ilogb(jmax);
  if (scale < -1000 || scale > 1000) return -1; /* 2^-scale itself out of range: QR decides */
  const double unit = ldexp(1, -scale);         /* products by it are exact (entries 2^-1022 below the largest aside) */
  /* its symmetric part S and ||N||_F, ||J'||_F */
  double nn = 0, fro = 0;
  for (int j = 0; j < k; j++)
    for (int i = 0; i < k; i++) {
      const double v = AT(Jp, i, j) *= unit;
      fro += v * v;
    }
  for (int j = 0; j < k; j++) {
    AT(S, j, j) = AT(Jp, j, j);
    for (int i = j + 1; i < k; i++) {
      AT(S, i, j) = AT(S, j, i) = (AT(Jp, i, j) + AT(Jp, j, i)) / 2;
      const double h = (AT(Jp, i, j) - AT(Jp, j, i)) / 2;
      nn += 2 * h * h;
    }
  }
  fro = sqrt(fro);
  if (!(fro > 0)) return -1;
  /* every eigenvalue of A lies within eps of one of S's (as stored): the
   * skew part, then a margin far above the round-off of J', S, N, the
   * tridiagonal reduction and the Sturm counts (each a few k^2 ulps of ||J'||) */
  const double eps = sqrt(nn) * (1 + 1e-10) + 1e-12 * fro;
  double d[KMAX], e[KMAX], e2[KMAX];
  tridiagonal(k, S, d, e);
  double lo = d[0], hi = d[0], emax = 0;
  for (int i = 0; i < k; i++) {
    const double el = i > 0 ? fabs(e[i - 1]) : 0, er = i < k - 1 ? fabs(e[i]) : 0;
    lo = MIN(lo, d[i] - el - er);
    hi = MAX(hi, d[i] + el + er);
    if (i < k - 1) {
      e2[i] = e[i] * e[i];
      emax = MAX(emax, e2[i]);
    }
  }
  const double pivmin = DBL_MIN * MAX(1, emax), span = hi - lo;
  if (!isfinite(span)) return -1;
  lo -= 1e-10 * span + 1e-300;
  hi += 1e-10 * span + 1e-300;
  /* the smallest eigenvalue of S in [a1, b1), the largest in [a2, b2),
   * each bisected to tol; once one end is certainly the larger in modulus
   * the other is left (its bracket only decides which end that is, and the
   * same end is chosen as with both bisected to the end) */
  double a1 = lo, b1 = hi, a2 = lo, b2 = hi;
  const double tol = eps / 4;
  int want1 = 1, want2 = 1;
  for (int it = 0; it < 200 && ((want1 && b1 - a1 > tol) || (want2 && b2 - a2 > tol)); it++) {
    if (want1 && b1 - a1 > tol) {
      const double mid = a1 + (b1 - a1) / 2;
      if (sturm_below(k, d, e2, mid, pivmin) >= 1) b1 = mid; else a1 = mid;
    }
    if (want2 && b2 - a2 > tol) {
      const double mid = a2 + (b2 - a2) / 2;
      if (sturm_below(k, d, e2, mid, pivmin) >= k) b2 = mid; else a2 = mid;
    }
    if (want1 && want2) {
      if (-b1 > b2) want2 = 0; /* |s_min| > s_max */
      else if (a2 > -a1) want1 = 0; /* s_max > |s_min| */
    }
  }
  /* the end of larger modulus, and the certificate: its disc apart, the
   * others inside. The others are held 4 eps away (2 eps would do for the
   * count) so that the inverse iteration below, shifted within eps/8 of s,
   * converges asymptotically by at least 1.125 / 2.875 a step. */
  const double gap = 4 * eps * (1 + 1e-9);
  double sa, sb;
  if (-b1 >= a2) {
    const double g = b1 + gap;
    if (!(g < 0) || sturm_below(k, d, e2, g, pivmin) != 1 || sturm_below(k, d, e2, -g, pivmin) != k) return -1;
    sa = a1, sb = b1;
  } else {
    const double g = a2 - gap;
    if (!(g > 0) || sturm_below(k, d, e2, g, pivmin) != k - 1 || sturm_below(k, d, e2, -g, pivmin) != 0) return -1;
    sa = a2, sb = b2;
  }
  /* the eigenvalue in [sa - eps, sb + eps]: two-sided inverse iteration on J' */
  const double sigma = sa + (sb - sa) / 2;
  double M[KMAX * KMAX];
  int piv[KMAX];
  for (int j = 0; j < k; j++)
    for (int i = 0; i < k; i++) AT(M, i, j) = AT(Jp, i, j) - (i == j ? sigma : 0);
  if (lu(k, M, piv)) return -1;
  /* the two-sided Rayleigh quotient from J' itself: with sigma this close
   * to lambda, M x = x_old holds only to a residual of ||M|| |x| ulps */
  double x[KMAX], y[KMAX], Jx[KMAX];
  for (int i = 0; i < k; i++) x[i] = y[i] = 1;
  double prev = HUGE_VAL;
  for (int it = 0; it < 40; it++) {
    lu_solve(k, M, piv, 0, x);
    lu_solve(k, M, piv, 1, y);
    if (normalise(k, x) < 0 || normalise(k, y) < 0) return -1;
    for (int i = 0; i < k; i++) Jx[i] = 0;
    for (int j = 0; j < k; j++)
      for (int i = 0; i < k; i++) Jx[i] += AT(Jp, i, j) * x[j];
    double yx = 0, yJx = 0;
    for (int i = 0; i < k; i++) {
      yx += y[i] * x[i];
      yJx += y[i] * Jx[i];
    }
    const double lambda = yJx / yx;
    if (!isfinite(lambda)) return -1;
    if (it >= 1 && fabs(lambda - prev) <= 4 * DBL_EPSILON * fabs(lambda)) {
      if (lambda < sa - eps || lambda > sb + eps) return -1;
      return ldexp(fabs(lambda), scale);
    }
    prev = lambda;
  }
  return -1;
}
