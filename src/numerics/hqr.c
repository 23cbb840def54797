/* Eigenvalues of a small real matrix for the exact local speed (hqr.h).
 *
 * 1. Balancing (Parlett & Reinsch): rows and columns scaled by powers of 2,
 *    which is exact and leaves the eigenvalues unchanged; it bounds the
 *    round-off of the rows of nearly absent species (J's rows carry phi_nu).
 * 2. Householder reduction to upper Hessenberg form, Q^T A Q.
 * 3. Francis double-shift QR on the Hessenberg matrix with the classical
 *    deflation test and exceptional shifts at iterations 10 and 20
 *    (EISPACK hqr; Wilkinson & Reinsch, Handbook II/14). Only the active
 *    block is updated: no Schur vectors are formed.
 *
 * The QR part is written with 1-based indices, as in the published
 * algorithm, through H(i, j). */
#include "hqr.h"

#include <math.h>
#include <stddef.h>

#define H(i, j) a[((size_t)(i) - 1) + ((size_t)(j) - 1) * (size_t)n]

static void balance(int n, double *a) {
  const double radix = 2, sqrdx = 4;
  for (int sweep = 0; sweep < 64; sweep++) { /* converges in a few; bounded anyway */
    int done = 1;
    for (int i = 1; i <= n; i++) {
      double r = 0, c = 0;
      for (int j = 1; j <= n; j++)
        if (j != i) {
          c += fabs(H(j, i));
          r += fabs(H(i, j));
        }
      if (c == 0 || r == 0) continue;
      const double s = c + r;
      double f = 1, g = r / radix;
      while (c < g) {
        f *= radix;
        c *= sqrdx;
      }
      g = r * radix;
      while (c > g) {
        f /= radix;
        c /= sqrdx;
      }
      if ((c + r) / f < 0.95 * s) {
        done = 0;
        const double gi = 1 / f;
        for (int j = 1; j <= n; j++) H(i, j) *= gi;
        for (int j = 1; j <= n; j++) H(j, i) *= f;
      }
    }
    if (done) return;
  }
}

/* Q^T A Q upper Hessenberg, Q a product of Householder reflections. */
static void hessenberg(int n, double *a) {
  double w[SC_HQR_MAX];
  for (int k = 1; k <= n - 2; k++) {
    double scale = 0;
    for (int i = k + 1; i <= n; i++) scale += fabs(H(i, k));
    if (scale == 0) continue;
    int zero = 1; /* already zero below the subdiagonal: nothing to do */
    for (int i = k + 2; i <= n; i++) zero &= H(i, k) == 0;
    if (zero) continue;
    double v[SC_HQR_MAX]; /* v[i - k - 1], i = k+1..n */
    double ss = 0;
    for (int i = k + 1; i <= n; i++) {
      v[i - k - 1] = H(i, k) / scale;
      ss += v[i - k - 1] * v[i - k - 1];
    }
    const double sigma = copysign(sqrt(ss), v[0]);
    v[0] += sigma;
    const double beta = 1 / (sigma * v[0]); /* 2 / v^T v */
    /* left: rows k+1..n of columns k..n; column k becomes -sigma e1 */
    H(k + 1, k) = -sigma * scale;
    for (int i = k + 2; i <= n; i++) H(i, k) = 0;
    for (int j = k + 1; j <= n; j++) {
      double f = 0;
      for (int i = k + 1; i <= n; i++) f += v[i - k - 1] * H(i, j);
      f *= beta;
      for (int i = k + 1; i <= n; i++) H(i, j) -= f * v[i - k - 1];
    }
    /* right: all rows of columns k+1..n */
    for (int i = 1; i <= n; i++) w[i - 1] = 0;
    for (int j = k + 1; j <= n; j++) {
      const double vj = v[j - k - 1];
      for (int i = 1; i <= n; i++) w[i - 1] += H(i, j) * vj;
    }
    for (int j = k + 1; j <= n; j++) {
      const double vj = beta * v[j - k - 1];
      for (int i = 1; i <= n; i++) H(i, j) -= w[i - 1] * vj;
    }
  }
}

static double hqr(int n, double *a) {
  double anorm = 0, rho = 0;
  for (int i = 1; i <= n; i++)
    for (int j = i > 1 ? i - 1 : 1; j <= n; j++) anorm += fabs(H(i, j));
  int nn = n;
  double t = 0;
  while (nn >= 1) {
    int its = 0, l;
    do {
      for (l = nn; l >= 2; l--) {
        double s = fabs(H(l - 1, l - 1)) + fabs(H(l, l));
        if (s == 0) s = anorm;
        if (fabs(H(l, l - 1)) + s == s) {
          H(l, l - 1) = 0;
          break;
        }
      }
      double x = H(nn, nn);
      if (l == nn) { /* one root */
        rho = fmax(rho, fabs(x + t));
        nn--;
      } else {
        double y = H(nn - 1, nn - 1), w = H(nn, nn - 1) * H(nn - 1, nn);
        if (l == nn - 1) { /* two roots */
          const double p = 0.5 * (y - x), q = p * p + w;
          double z = sqrt(fabs(q));
          x += t;
          if (q >= 0) {
            z = p + copysign(z, p);
            rho = fmax(rho, fabs(x + z));
            if (z != 0) rho = fmax(rho, fabs(x - w / z));
          } else {
            rho = fmax(rho, hypot(x + p, z));
          }
          nn -= 2;
        } else {
          if (its == 30) return -1;
          if (its == 10 || its == 20) { /* exceptional shift */
            t += x;
            for (int i = 1; i <= nn; i++) H(i, i) -= x;
            const double s = fabs(H(nn, nn - 1)) + fabs(H(nn - 1, nn - 2));
            y = x = 0.75 * s;
            w = -0.4375 * s * s;
          }
          ++its;
          int m;
          double p = 0, q = 0, r = 0, z = 0;
          for (m = nn - 2; m >= l; m--) {
            z = H(m, m);
            r = x - z;
            double s = y - z;
            p = (r * s - w) / H(m + 1, m) + H(m, m + 1);
            q = H(m + 1, m + 1) - z - r - s;
            r = H(m + 2, m + 1);
            s = fabs(p) + fabs(q) + fabs(r);
            p /= s;
            q /= s;
            r /= s;
            if (m == l) break;
            const double u = fabs(H(m, m - 1)) * (fabs(q) + fabs(r));
            const double v = fabs(p) * (fabs(H(m - 1, m - 1)) + fabs(z) + fabs(H(m + 1, m + 1)));
            if (u + v == v) break;
          }
          for (int i = m + 2; i <= nn; i++) {
            H(i, i - 2) = 0;
            if (i != m + 2) H(i, i - 3) = 0;
          }
          for (int k = m; k <= nn - 1; k++) {
            if (k != m) {
              p = H(k, k - 1);
              q = H(k + 1, k - 1);
              r = 0;
              if (k != nn - 1) r = H(k + 2, k - 1);
              if ((x = fabs(p) + fabs(q) + fabs(r)) != 0) {
                p /= x;
                q /= x;
                r /= x;
              }
            }
            const double s = copysign(sqrt(p * p + q * q + r * r), p);
            if (s != 0) {
              if (k == m) {
                if (l != m) H(k, k - 1) = -H(k, k - 1);
              } else {
                H(k, k - 1) = -s * x;
              }
              p += s;
              x = p / s;
              y = q / s;
              z = r / s;
              q /= p;
              r /= p;
              for (int j = k; j <= nn; j++) {
                p = H(k, j) + q * H(k + 1, j);
                if (k != nn - 1) {
                  p += r * H(k + 2, j);
                  H(k + 2, j) -= p * z;
                }
                H(k + 1, j) -= p * y;
                H(k, j) -= p * x;
              }
              const int mmin = nn < k + 3 ? nn : k + 3;
              for (int i = l; i <= mmin; i++) {
                p = x * H(i, k) + y * H(i, k + 1);
                if (k != nn - 1) {
                  p += z * H(i, k + 2);
                  H(i, k + 2) -= p * r;
                }
                H(i, k + 1) -= p * q;
                H(i, k) -= p;
              }
            }
          }
        }
      }
    } while (l < nn - 1);
  }
  return rho;
}

double sc_hqr_spectral_radius(int n, double *a) {
  if (n < 1 || n > SC_HQR_MAX) return -1;
  for (size_t i = 0; i < (size_t)n * (size_t)n; i++)
    if (!isfinite(a[i])) return -1;
  balance(n, a);
  hessenberg(n, a);
  return hqr(n, a);
}
