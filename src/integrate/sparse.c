/* The Newton matrix in compressed sparse columns: all entries of the blocks
 * of cells i, j with |i - j| <= w, structural zeros included, so the pattern
 * never changes and KLU keeps its symbolic factorisation. */
#include <stdlib.h>

#include "impl.h"

int sc_sparse_create(sc_integrator *it, int w) {
  const int nz = it->ode.ncells, m = it->ode.m, width = 2 * w + 1;
  long nnz = 0;
  for (int j = 0; j < nz; j++) {
    const int lo = j - w < 0 ? 0 : j - w, hi = j + w >= nz ? nz - 1 : j + w;
    nnz += (long)(hi - lo + 1) * m * m;
  }
  it->w = w;
  it->A = SUNSparseMatrix(it->neq, it->neq, nnz, CSC_MAT, it->ctx);
  it->blocks = calloc((size_t)nz * width * m * m, sizeof *it->blocks);
  if (!it->A || !it->blocks) return -1;
  sc_sparse_fill(it);
  return 0;
}

/* Writes the pattern as well as the values: SUNDIALS zeroes a sparse matrix
 * (SUNMatZero clears its index arrays too) before it asks for a Jacobian. */
void sc_sparse_fill(sc_integrator *it) {
  const int nz = it->ode.ncells, m = it->ode.m, w = it->w, width = 2 * w + 1;
  const size_t mm = (size_t)m * m;
  sunindextype *colptr = SUNSparseMatrix_IndexPointers(it->A), *rowval = SUNSparseMatrix_IndexValues(it->A);
  sunrealtype *val = SUNSparseMatrix_Data(it->A);
  long k = 0;
  for (int j = 0; j < nz; j++) {
    const int lo = j - w < 0 ? 0 : j - w, hi = j + w >= nz ? nz - 1 : j + w;
    for (int c = 0; c < m; c++) {
      colptr[(long)j * m + c] = k;
      for (int i = lo; i <= hi; i++) {
        const double *blk = it->blocks + ((size_t)i * width + (size_t)(j - i + w)) * mm;
        for (int r = 0; r < m; r++) {
          rowval[k] = (long)i * m + r;
          val[k++] = blk[(size_t)r * m + c];
        }
      }
    }
  }
  colptr[it->neq] = k;
}
