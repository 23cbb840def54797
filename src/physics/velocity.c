/* Velocity profiles, model.md section 4.
 *
 * hyperbolic (eq. 3.5/3.6): u = u_s (tanh(beta/(pi z)) - 1) / (tanh(beta/pi) - 1).
 * With G(x) = 1 - tanh x = 2 e^{-2x} / (1 + e^{-2x}) (no cancellation for
 * large x) this is u = u_s G(beta/(pi z)) / G(beta/pi), and with
 * x = beta/(pi z), dx/dz = -x^2 pi/beta, G' = -sech^2:
 *   du/dz = u_s sech^2(x) x^2 (pi/beta) / G(beta/pi),
 * which needs no division by z: as z -> 0, x -> inf and u, du/dz -> 0
 * faster than any power, and both are exactly 0 at z = 0.
 *
 * An expression (and the families made of one) is evaluated as written,
 * du/dz by its central difference in z (expr.h). */
#include "velocity.h"

#include <math.h>
#include <stddef.h>

#include "expr.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

static double one_minus_tanh(double x) {
  const double e = exp(-2 * x);
  return 2 * e / (1 + e);
}

static double sech2(double x) {
  const double e = exp(-2 * fabs(x));
  return 4 * e / ((1 + e) * (1 + e));
}

void sc_velocity_shape(const sc_velocity *v, double t, double *us, double *beta) {
  if (v->kind == SC_VEL_CYCLIC) {
    *us = v->U * sin(M_PI * t / v->T);
    *beta = 5 * cos(2 * M_PI * t / v->T) + 5.5;
  } else {
    *us = v->U;
    *beta = v->beta;
  }
}

/* the table: index and weight of t (wrapped when periodic) and of z */
static void bracket(const double *x, int nx, double v, int *k, double *w) {
  if (nx == 1 || v <= x[0]) {
    *k = 0;
    *w = 0;
    return;
  }
  if (v >= x[nx - 1]) {
    *k = nx - 2;
    *w = 1;
    return;
  }
  int lo = 0, hi = nx - 1;
  while (hi - lo > 1) {
    const int mid = (lo + hi) / 2;
    if (x[mid] <= v) lo = mid;
    else hi = mid;
  }
  *k = lo;
  *w = (v - x[lo]) / (x[lo + 1] - x[lo]);
}

static double table_eval(const sc_velocity_table *tb, const double *f, double z, double t) {
  if (tb->periodic && tb->nt > 1) {
    const double period = tb->t[tb->nt - 1] - tb->t[0];
    t = tb->t[0] + fmod(t - tb->t[0], period);
    if (t < tb->t[0]) t += period;
  }
  int kt, kz;
  double wt, wz;
  bracket(tb->t, tb->nt, t, &kt, &wt);
  bracket(tb->z, tb->nzt, z, &kz, &wz);
  const int kt1 = tb->nt > 1 ? kt + 1 : kt, kz1 = tb->nzt > 1 ? kz + 1 : kz;
  const double *a = f + (size_t)kt * tb->nzt, *b = f + (size_t)kt1 * tb->nzt;
  const double ua = (1 - wz) * a[kz] + wz * a[kz1], ub = (1 - wz) * b[kz] + wz * b[kz1];
  return (1 - wt) * ua + wt * ub;
}

void sc_velocity_table_derive(sc_velocity_table *tb) {
  const int nz = tb->nzt;
  for (int k = 0; k < tb->nt; k++) {
    const double *u = tb->u + (size_t)k * nz;
    double *d = tb->dudz + (size_t)k * nz;
    if (nz == 1) {
      d[0] = 0;
      continue;
    }
    d[0] = (u[1] - u[0]) / (tb->z[1] - tb->z[0]);
    d[nz - 1] = (u[nz - 1] - u[nz - 2]) / (tb->z[nz - 1] - tb->z[nz - 2]);
    for (int i = 1; i + 1 < nz; i++) d[i] = (u[i + 1] - u[i - 1]) / (tb->z[i + 1] - tb->z[i - 1]);
  }
}

double sc_velocity_u(const sc_velocity *v, double z, double t) {
  switch (v->kind) {
    case SC_VEL_NONE: return 0;
    case SC_VEL_PLUG: return v->U;
    case SC_VEL_TABLE: return table_eval(v->table, v->table->u, z, t);
    case SC_VEL_EXPRESSION: return sc_expr_eval2(v->u, z, t);
    default: break;
  }
  double us, beta;
  sc_velocity_shape(v, t, &us, &beta);
  if (!(z > 0)) return 0;
  return us * one_minus_tanh(beta / (M_PI * z)) / one_minus_tanh(beta / M_PI);
}

double sc_velocity_dudz(const sc_velocity *v, double z, double t) {
  switch (v->kind) {
    case SC_VEL_NONE:
    case SC_VEL_PLUG: return 0;
    case SC_VEL_TABLE:
      /* u is held at its end values outside the table's heights, so it is flat there */
      if (z < v->table->z[0] || z > v->table->z[v->table->nzt - 1]) return 0;
      return table_eval(v->table, v->table->dudz, z, t);
    case SC_VEL_EXPRESSION: {
      const double x[2] = {z, t};
      return sc_expr_diff(v->u, x, 0);
    }
    default: break;
  }
  double us, beta;
  sc_velocity_shape(v, t, &us, &beta);
  if (!(z > 0)) return 0;
  const double x = beta / (M_PI * z);
  if (x > 300) return 0; /* sech^2 x underflows long before x^2 matters */
  return us * sech2(x) * x * x * (M_PI / beta) / one_minus_tanh(beta / M_PI);
}

double sc_velocity_max_speed(const sc_velocity *v) {
  switch (v->kind) {
    case SC_VEL_NONE: return 0;
    case SC_VEL_TABLE: {
      double m = 0;
      for (long k = 0; k < (long)v->table->nt * v->table->nzt; k++) m = fmax(m, fabs(v->table->u[k]));
      return m;
    }
    case SC_VEL_EXPRESSION: return v->umax;
    default: return fabs(v->U); /* |u| <= |u_s| <= |U|: the shape G(x)/G(beta/pi) lies in [0, 1] */
  }
}
