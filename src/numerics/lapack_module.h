/* The table of segcrush_lapack.so (output/module.h): LAPACK's dgeev, the
 * exact local speed's fallback (matrices above SC_HQR_MAX, or the rare one
 * Francis QR does not converge on). LAPACK, BLAS and the Fortran runtime
 * are six shared objects that no run with k <= SC_HQR_MAX normally needs,
 * so they load with the first matrix that does (speed.c). */
#ifndef SC_LAPACK_MODULE_H
#define SC_LAPACK_MODULE_H

#include "output/module.h"

typedef struct sc_lapack_module {
  sc_module_header header;
  /* eigenvalues of the k x k column-major A (overwritten) into wr, wi;
   * lwork < 0: only the workspace size, into *work. LAPACK's info. */
  int (*dgeev_values)(int k, double *A, double *wr, double *wi, double *work, int lwork);
} sc_lapack_module;

#endif
