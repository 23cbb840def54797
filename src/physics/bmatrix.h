/* Segregation matrix B from grain sizes (model.md section 2, eqs. 4.1/5.11). */
#ifndef SC_BMATRIX_H
#define SC_BMATRIX_H

/* Bf(s) = alpha (s - s0)^2 (s - 1), s >= 1. */
double sc_size_ratio_law(double s, double alpha, double s0);

/* B[nu*n+mu] = sign(d_nu - d_mu) Bf(max/min): antisymmetric, zero diagonal,
 * positive when nu is the larger (it rises relative to mu). */
void sc_bmatrix_from_sizes(int n, const double *sizes, double alpha, double s0, double *B);

#endif
