/* segcrush_fitmpi.so (fit_mpi_module.h): a batch of runs dealt to MPI ranks.
 * Rank 0 broadcasts the number of points and the points; point j is run by
 * rank j mod size (rank 0 too), and each worker sends back, per point, its
 * outcome and residuals, which rank 0 receives by point in order, so the
 * results land where -j 1 would put them. The fit's only file that calls
 * MPI. */
#include <mpi.h>
#include <stdlib.h>

#include "fit/fit_mpi_module.h"

static int batch(void *ctx, sc_fit_mpi_run run, int k, const double *P, int n, double *R, int m, void *O, size_t osize,
                 int size) {
  if (MPI_Bcast(&k, 1, MPI_INT, 0, MPI_COMM_WORLD) != MPI_SUCCESS) return -1;
  if (k <= 0) return 0;
  if (MPI_Bcast((void *)P, k * n, MPI_DOUBLE, 0, MPI_COMM_WORLD) != MPI_SUCCESS) return -1;
  for (int j = 0; j < k; j += size) run(ctx, P + (size_t)j * n, R + (size_t)j * m, (char *)O + (size_t)j * osize);
  for (int j = 0; j < k; j++) {
    const int from = j % size;
    if (!from) continue;
    if (MPI_Recv((char *)O + (size_t)j * osize, (int)osize, MPI_BYTE, from, 2 * j, MPI_COMM_WORLD, MPI_STATUS_IGNORE) !=
            MPI_SUCCESS ||
        MPI_Recv(R + (size_t)j * m, m, MPI_DOUBLE, from, 2 * j + 1, MPI_COMM_WORLD, MPI_STATUS_IGNORE) != MPI_SUCCESS)
      return -1;
  }
  return 0;
}

static int serve(void *ctx, sc_fit_mpi_run run, int n, int m, size_t osize, int rank, int size) {
  double *r = malloc((size_t)m * sizeof *r), *P = malloc((size_t)n * n * sizeof *P); /* a batch has at most n points */
  char *o = malloc(osize);
  int rc = r && o && P ? 0 : -1;
  while (!rc) {
    int k;
    if (MPI_Bcast(&k, 1, MPI_INT, 0, MPI_COMM_WORLD) != MPI_SUCCESS) rc = -1;
    if (rc || k <= 0) break;
    if (k > n || MPI_Bcast(P, k * n, MPI_DOUBLE, 0, MPI_COMM_WORLD) != MPI_SUCCESS) rc = -1;
    for (int j = rank; !rc && j < k; j += size) {
      run(ctx, P + (size_t)j * n, r, o);
      if (MPI_Send(o, (int)osize, MPI_BYTE, 0, 2 * j, MPI_COMM_WORLD) != MPI_SUCCESS ||
          MPI_Send(r, m, MPI_DOUBLE, 0, 2 * j + 1, MPI_COMM_WORLD) != MPI_SUCCESS)
        rc = -1;
    }
  }
  free(r), free(o), free(P);
  return rc;
}

/* the module's one exported symbol (output/module.h) */
__attribute__((visibility("default"))) const sc_fit_mpi_module sc_module_fitmpi = {
    SC_MODULE_HEADER(sc_fit_mpi_module), batch, serve};
