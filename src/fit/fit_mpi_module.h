/* The table of segcrush_fitmpi.so (output/module.h): MPI for `segcrush fit`
 * under mpirun, loaded by that command only. Every rank reads and checks
 * the same fit; rank 0 runs the search and writes, and each batch of runs
 * (the Jacobian's columns, the covariance's) is dealt to every rank, rank 0
 * included: point j to rank j mod size, the same runs wherever they happen,
 * so the answer is that of -j 1. fit_mpi.c is the module; MPI_Init and
 * MPI_Finalize are the sweep's module's (sweep/mpi_module.h). */
#ifndef SC_FIT_MPI_MODULE_H
#define SC_FIT_MPI_MODULE_H

#include <stddef.h>

#include "config/config.h"
#include "output/module.h"

/* one run: the point p (n numbers) into its residuals r (m) and its outcome
 * o (a block of osize bytes) */
typedef void (*sc_fit_mpi_run)(void *ctx, const double *p, double *r, void *o);

typedef struct sc_fit_mpi_module {
  sc_module_header header;
  /* rank 0: runs P[j*n ..] for j < k (1 <= k <= n) into R[j*m ..] and O[j*osize ..],
   * its own share here, the others' from their ranks; k = 0 ends every
   * worker's serve. 0, or -1 on an MPI failure. */
  int (*batch)(void *ctx, sc_fit_mpi_run run, int k, const double *P, int n, double *R, int m, void *O, size_t osize,
               int size);
  /* the other ranks: run their share of every batch until rank 0 ends it */
  int (*serve)(void *ctx, sc_fit_mpi_run run, int n, int m, size_t osize, int rank, int size);
} sc_fit_mpi_module;

#endif
