/* Spectral radius of a small real nonsymmetric matrix without LAPACK's
 * per-call overhead: exact power-of-2 balancing, Householder reduction to
 * upper Hessenberg form and Francis double-shift QR (eigenvalues only,
 * Wilkinson & Reinsch's hqr). speed.c falls back to dgeev above
 * SC_HQR_MAX or when this does not converge. */
#ifndef SC_HQR_H
#define SC_HQR_H

#define SC_HQR_MAX 16

/* max |lambda| of the k x k column-major matrix A (overwritten), for
 * 1 <= k <= SC_HQR_MAX. Returns a negative value when k is out of range,
 * an entry is not finite, or the QR iteration does not converge (30
 * iterations per eigenvalue). */
double sc_hqr_spectral_radius(int k, double *A);

#endif
