/* Banded block Jacobian by finite differences with a column colouring. */
#ifndef SC_FDJAC_H
#define SC_FDJAC_H

typedef int (*sc_fd_rhs)(double t, const double *y, double *ydot, void *ctx);

/* Adds d f / d y to blocks (layout of sc_operator_implicit_jacobian, half
 * width w): the state has nz cells of m unknowns, and f at cell i depends on
 * cells i-w .. i+w only. Columns of cells j = j' (mod 2w+1) and the same
 * unknown share one evaluation, so the whole Jacobian costs (2w+1) m
 * evaluations of f. f0 = f(t, y); ywork, fwork hold nz*m doubles each.
 * Returns 0 or the first nonzero return of f. */
int sc_fd_block_jacobian(sc_fd_rhs f, void *ctx, double t, const double *y, const double *f0, int nz, int m, int w,
                         double *ywork, double *fwork, double *blocks);

#endif
