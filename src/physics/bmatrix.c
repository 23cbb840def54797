/* model.md section 2: B_num = sign(d_nu - d_mu) Bf(max(d_nu,d_mu)/min(d_nu,d_mu)). */
#include "bmatrix.h"

#include <math.h>
#include <stddef.h>

double sc_size_ratio_law(double s, double alpha, double s0) {
  return alpha * (s - s0) * (s - s0) * (s - 1);
}

void sc_bmatrix_from_sizes(int n, const double *sizes, double alpha, double s0, double *B) {
  for (int nu = 0; nu < n; nu++)
    for (int mu = 0; mu < n; mu++) {
      const double a = sizes[nu], b = sizes[mu];
      double v = 0;
      if (a > b) v = sc_size_ratio_law(a / b, alpha, s0);
      else if (a < b) v = -sc_size_ratio_law(b / a, alpha, s0);
      B[(size_t)nu * n + mu] = v;
    }
}

void sc_bmatrix_transpose(int n, const double *B, int absolute, double *BT) {
  for (int nu = 0; nu < n; nu++)
    for (int mu = 0; mu < n; mu++) {
      const double b = B[(size_t)nu * n + mu];
      BT[(size_t)mu * n + nu] = absolute ? fabs(b) : b;
    }
}
