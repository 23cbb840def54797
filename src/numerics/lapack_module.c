/* segcrush_lapack.so (lapack_module.h): the only file that calls LAPACK. */
#include <lapacke.h>

#include "config/config.h"
#include "numerics/lapack_module.h"

static int dgeev_values(int k, double *A, double *wr, double *wi, double *work, int lwork) {
  return (int)LAPACKE_dgeev_work(LAPACK_COL_MAJOR, 'N', 'N', k, A, k, wr, wi, NULL, 1, NULL, 1, work,
                                 (lapack_int)lwork);
}

/* the module's one exported symbol (output/module.h) */
__attribute__((visibility("default"))) const sc_lapack_module sc_module_lapack = {SC_MODULE_HEADER(sc_lapack_module),
                                                                                  dgeev_values};
