/* Segregation matrix B from grain sizes (model.md section 2, eqs. 4.1/5.11). */
#ifndef SC_BMATRIX_H
#define SC_BMATRIX_H

#include <stddef.h>
#include <string.h>

/* Bf(s) = alpha (s - s0)^2 (s - 1), s >= 1. */
double sc_size_ratio_law(double s, double alpha, double s0);

/* B[nu*n+mu] = sign(d_nu - d_mu) Bf(max/min): antisymmetric, zero diagonal,
 * positive when nu is the larger (it rises relative to mu). */
void sc_bmatrix_from_sizes(int n, const double *sizes, double alpha, double s0, double *B);

/* BT = B^T (n x n), and with absolute != 0 |B|^T: the columns of B, each
 * contiguous, for sc_bmatrix_times. */
void sc_bmatrix_transpose(int n, const double *B, int absolute, double *BT);

/* y_nu = sum_mu B_num x_mu for nu < rows, from BT = B^T. Each sum over mu
 * runs in the order of a row-by-row product (mu = 0, 1, ... from 0), so the
 * bits are those of one, as long as no multiply and add are fused (the
 * build passes -ffp-contract=off). Rows go four at a time in two vectors
 * of two doubles, then two, then one (GNU C; elsewhere plain code): a
 * compiler left to itself vectorises over mu instead, which keeps the
 * order of each sum only by adding its halves one after the other. */
#if defined(__GNUC__)
typedef double sc_pair __attribute__((vector_size(16)));
#endif
static inline void sc_bmatrix_times(int n, int rows, const double *restrict BT, const double *restrict x,
                                    double *restrict y) {
  int nu = 0;
#if defined(__GNUC__)
  for (; nu + 4 <= rows; nu += 4) {
    sc_pair a = {0, 0}, b = {0, 0};
    for (int mu = 0; mu < n; mu++) {
      const double *c = BT + (size_t)mu * n + nu;
      const sc_pair xm = {x[mu], x[mu]};
      sc_pair c0, c1;
      memcpy(&c0, c, sizeof c0);
      memcpy(&c1, c + 2, sizeof c1);
      a += c0 * xm;
      b += c1 * xm;
    }
    memcpy(y + nu, &a, sizeof a);
    memcpy(y + nu + 2, &b, sizeof b);
  }
  for (; nu + 2 <= rows; nu += 2) {
    sc_pair a = {0, 0};
    for (int mu = 0; mu < n; mu++) {
      const sc_pair xm = {x[mu], x[mu]};
      sc_pair c0;
      memcpy(&c0, BT + (size_t)mu * n + nu, sizeof c0);
      a += c0 * xm;
    }
    memcpy(y + nu, &a, sizeof a);
  }
#endif
  for (; nu < rows; nu++) {
    double a = 0;
    for (int mu = 0; mu < n; mu++) a += BT[(size_t)mu * n + nu] * x[mu];
    y[nu] = a;
  }
}

#endif
