/* Vector operations of the serial N_Vector, compiled with the project.
 *
 * Debian's SUNDIALS 6.4.1 is built without optimisation (its N_VLinearSum
 * loop keeps every index and pointer on the stack: about 20 instructions
 * per element; ours take 2-4), and these operations were a quarter of an
 * imex run and most of what ARKODE costs a heun run (docs/performance.md).
 * The ops table of a serial vector is public and copied to every clone, so
 * the integrator installs these on its state vector before SUNDIALS clones
 * its work vectors from it.
 *
 * Bit-for-bit the results of the library's own: the same case analysis
 * (which special cases of a, b, c are taken, in the same order, and which
 * operand is which) and the same expression per element, one rounding per
 * operation, sums in index order; the linear combination gives the bits
 * of the one SUNDIALS composes from scale and linear sum.
 * tests/test_nvector_ops.c compares every case with the library's functions
 * on random data, bit for bit. */
#include <math.h>

#include "impl.h"

/* y += a x */
static void axpy(sunrealtype a, const sunrealtype *restrict x, sunrealtype *restrict y, sunindextype n) {
  if (a == 1) {
    for (sunindextype i = 0; i < n; i++) y[i] += x[i];
  } else if (a == -1) {
    for (sunindextype i = 0; i < n; i++) y[i] -= x[i];
  } else {
    for (sunindextype i = 0; i < n; i++) y[i] += a * x[i];
  }
}

/* Loops with z possibly equal to x or y: each element reads its operands
 * before it writes, so no restrict on z. */
static void linear_sum(sunrealtype a, N_Vector X, sunrealtype b, N_Vector Y, N_Vector Z) {
  const sunindextype n = NV_LENGTH_S(X);
  sunrealtype *x = NV_DATA_S(X), *y = NV_DATA_S(Y), *z = NV_DATA_S(Z);
  if (b == 1 && Z == Y) {
    axpy(a, x, y, n);
    return;
  }
  if (a == 1 && Z == X) {
    axpy(b, y, x, n);
    return;
  }
  if (a == 1 && b == 1) {
    for (sunindextype i = 0; i < n; i++) z[i] = x[i] + y[i];
  } else if (a == 1 && b == -1) {
    for (sunindextype i = 0; i < n; i++) z[i] = x[i] - y[i];
  } else if (a == -1 && b == 1) {
    for (sunindextype i = 0; i < n; i++) z[i] = y[i] - x[i];
  } else if (a == 1) {
    for (sunindextype i = 0; i < n; i++) z[i] = b * y[i] + x[i];
  } else if (b == 1) {
    for (sunindextype i = 0; i < n; i++) z[i] = a * x[i] + y[i];
  } else if (a == -1) {
    for (sunindextype i = 0; i < n; i++) z[i] = b * y[i] - x[i];
  } else if (b == -1) {
    for (sunindextype i = 0; i < n; i++) z[i] = a * x[i] - y[i];
  } else if (a == b) {
    for (sunindextype i = 0; i < n; i++) z[i] = a * (x[i] + y[i]);
  } else if (a == -b) {
    for (sunindextype i = 0; i < n; i++) z[i] = a * (x[i] - y[i]);
  } else {
    for (sunindextype i = 0; i < n; i++) z[i] = a * x[i] + b * y[i];
  }
}

static void scale(sunrealtype c, N_Vector X, N_Vector Z) {
  const sunindextype n = NV_LENGTH_S(X);
  sunrealtype *x = NV_DATA_S(X), *z = NV_DATA_S(Z);
  if (Z == X) {
    for (sunindextype i = 0; i < n; i++) x[i] *= c;
  } else if (c == 1) {
    for (sunindextype i = 0; i < n; i++) z[i] = x[i];
  } else if (c == -1) {
    for (sunindextype i = 0; i < n; i++) z[i] = -x[i];
  } else {
    for (sunindextype i = 0; i < n; i++) z[i] = c * x[i];
  }
}

static void constant(sunrealtype c, N_Vector Z) {
  const sunindextype n = NV_LENGTH_S(Z);
  sunrealtype *z = NV_DATA_S(Z);
  for (sunindextype i = 0; i < n; i++) z[i] = c;
}

static sunrealtype wsqrsum(N_Vector X, N_Vector W) {
  const sunindextype n = NV_LENGTH_S(X);
  const sunrealtype *x = NV_DATA_S(X), *w = NV_DATA_S(W);
  sunrealtype sum = 0;
  for (sunindextype i = 0; i < n; i++) {
    const sunrealtype p = x[i] * w[i];
    sum += p * p;
  }
  return sum;
}

/* SUNRsqrt's guard: 0 for a mean <= 0 */
static sunrealtype wrms_norm(N_Vector X, N_Vector W) {
  const sunrealtype v = wsqrsum(X, W) / (sunrealtype)NV_LENGTH_S(X);
  return v <= 0 ? 0 : sqrt(v);
}

static void prod(N_Vector X, N_Vector Y, N_Vector Z) {
  const sunindextype n = NV_LENGTH_S(X);
  sunrealtype *x = NV_DATA_S(X), *y = NV_DATA_S(Y), *z = NV_DATA_S(Z);
  for (sunindextype i = 0; i < n; i++) z[i] = x[i] * y[i];
}

static void absolute(N_Vector X, N_Vector Z) {
  const sunindextype n = NV_LENGTH_S(X);
  sunrealtype *x = NV_DATA_S(X), *z = NV_DATA_S(Z);
  for (sunindextype i = 0; i < n; i++) z[i] = fabs(x[i]);
}

static void add_const(N_Vector X, sunrealtype b, N_Vector Z) {
  const sunindextype n = NV_LENGTH_S(X);
  sunrealtype *x = NV_DATA_S(X), *z = NV_DATA_S(Z);
  for (sunindextype i = 0; i < n; i++) z[i] = x[i] + b;
}

static void inverse(N_Vector X, N_Vector Z) {
  const sunindextype n = NV_LENGTH_S(X);
  sunrealtype *x = NV_DATA_S(X), *z = NV_DATA_S(Z);
  for (sunindextype i = 0; i < n; i++) z[i] = 1 / x[i];
}

/* One pass over z of the combination below: z = (((c_0 x_0 + c_1 x_1) +
 * c_2 x_2) + ...) with up to four terms after c_0 x_0, each sum in the
 * order of the one-term passes it replaces. A later pass carries on from
 * z itself as 1 z, which is z exactly. No restrict: x_0 may be z. */
static void combine_pass(sunindextype n, sunrealtype *z, sunrealtype c0, const sunrealtype *x0, int t,
                         const sunrealtype *c, sunrealtype *const *x) {
  const sunrealtype *a = t > 0 ? x[0] : NULL, *b = t > 1 ? x[1] : NULL, *d = t > 2 ? x[2] : NULL,
                    *e = t > 3 ? x[3] : NULL;
  switch (t) {
    case 0:
      for (sunindextype i = 0; i < n; i++) z[i] = c0 * x0[i];
      break;
    case 1:
      for (sunindextype i = 0; i < n; i++) z[i] = c0 * x0[i] + c[0] * a[i];
      break;
    case 2:
      for (sunindextype i = 0; i < n; i++) z[i] = c0 * x0[i] + c[0] * a[i] + c[1] * b[i];
      break;
    case 3:
      for (sunindextype i = 0; i < n; i++) z[i] = c0 * x0[i] + c[0] * a[i] + c[1] * b[i] + c[2] * d[i];
      break;
    default:
      for (sunindextype i = 0; i < n; i++)
        z[i] = c0 * x0[i] + c[0] * a[i] + c[1] * b[i] + c[2] * d[i] + c[3] * e[i];
  }
}

/* z = sum_i c_i X_i with the bits of what SUNDIALS computes when a vector
 * has no fused operation: N_VScale(c_0, X_0, z), then N_VLinearSum(c_i,
 * X_i, 1, z, z) for i = 1, 2, ... in turn, a pass over z for each term
 * (ARKODE's stage set-up, its solution and embedding, the Newton
 * residual, the interpolant: up to 18 terms). Here up to five terms a
 * pass. Per element the operations are the same: the scale's cases (copy
 * for 1, negation for -1, x c in place) are all c_0 x exactly, and the
 * axpy's (y + x, y - x, y + a x) are all y + a x exactly, so one
 * expression serves every coefficient. A term X_i (i >= 1) that is z
 * itself would read the partial sum there: the passes one by one, as
 * SUNDIALS makes them. */
static int linear_combination(int nvec, sunrealtype *c, N_Vector *X, N_Vector Z) {
  if (nvec < 1) return -1; /* as SUNDIALS' own fused kernel */
  for (int k = 1; k < nvec; k++)
    if (X[k] == Z) {
      scale(c[0], X[0], Z);
      for (int j = 1; j < nvec; j++) linear_sum(c[j], X[j], 1, Z, Z);
      return 0;
    }
  enum { per_pass = 4 };
  sunrealtype *x[per_pass];
  const sunindextype n = NV_LENGTH_S(Z);
  sunrealtype *z = NV_DATA_S(Z);
  int k = 1;
  for (int first = 1; first || k < nvec; first = 0) {
    const int t = nvec - k < per_pass ? nvec - k : per_pass;
    for (int j = 0; j < t; j++) x[j] = NV_DATA_S(X[k + j]);
    combine_pass(n, z, first ? c[0] : 1, first ? NV_DATA_S(X[0]) : z, t, c + k, x);
    k += t;
  }
  return 0;
}

void sc_nvector_fast_ops(N_Vector v) {
  v->ops->nvlinearsum = linear_sum;
  v->ops->nvscale = scale;
  v->ops->nvconst = constant;
  v->ops->nvwrmsnorm = wrms_norm;
  v->ops->nvwsqrsumlocal = wsqrsum;
  v->ops->nvprod = prod;
  v->ops->nvabs = absolute;
  v->ops->nvaddconst = add_const;
  v->ops->nvinv = inverse;
  v->ops->nvlinearcombination = linear_combination;
}
