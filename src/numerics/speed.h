/* Spectral radius of a small dense matrix, exactly (closed form for k <= 2;
 * for k <= SC_HQR_MAX the certified dominant eigenvalue of dominant.h where
 * it applies, else Hessenberg + Francis QR of hqr.h; LAPACK dgeev with a
 * preallocated workspace beyond that or when QR does not converge) or by
 * Gershgorin's row bound. */
#ifndef SC_SPEED_H
#define SC_SPEED_H

typedef struct sc_eigen_work sc_eigen_work;

sc_eigen_work *sc_eigen_work_new(int k);
void sc_eigen_work_free(sc_eigen_work *w);
/* max |lambda| of the k x k column-major matrix A, which is overwritten.
 * Returns a negative value when LAPACK fails. */
double sc_spectral_radius(sc_eigen_work *w, double *A);
/* The same through dgeev alone (the reference of the tests). */
double sc_spectral_radius_dgeev(sc_eigen_work *w, double *A);
/* max_row sum_j |A_ij| (bounds the spectral radius). */
double sc_gershgorin_bound(int k, const double *A);

#endif
