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
 * operation, sums in index order. tests/test_nvector_ops.c compares every
 * case with the library's functions on random data, bit for bit. */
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
}
