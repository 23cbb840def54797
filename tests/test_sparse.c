/* The Newton matrix I - gamma J of src/integrate/sparse.c in both of its
 * layouts: compressed columns (bdf) and compressed rows (imex, which KLU
 * solves through its transposed factors). Each entry of each layout must be
 * the entry computed here from the Jacobian blocks, bit for bit, and KLU
 * through SUNDIALS must solve (I - gamma J) x = b with either: the residual
 * is taken with the matrix written here. Each layout is filled twice, the
 * second time after SUNMatZero, which clears the index arrays as well. A
 * transposed block, a misplaced diagonal, a row layout solved as if it were
 * columns, or a pattern not rewritten after SUNMatZero fails. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "integrate/impl.h"
#include "support.h"

static unsigned long long lcg = 0x9E3779B97F4A7C15ull;
static double rnd(void) {
  lcg = lcg * 6364136223846793005ull + 1442695040888963407ull;
  return (double)(lcg >> 11) / 9007199254740992.0 - 0.5;
}

/* entry (row, col) of a compressed matrix, 0 where the pattern has none */
static double entry(SUNMatrix A, long row, long col) {
  const int rows = SUNSparseMatrix_SparseType(A) == CSR_MAT;
  const sunindextype *ptr = SUNSparseMatrix_IndexPointers(A), *idx = SUNSparseMatrix_IndexValues(A);
  const sunrealtype *val = SUNSparseMatrix_Data(A);
  const long major = rows ? row : col, minor = rows ? col : row;
  for (sunindextype k = ptr[major]; k < ptr[major + 1]; k++)
    if (idx[k] == minor) return val[k];
  return 0;
}

/* every entry of it->A against the blocks (block (i, j) at
 * blocks[(i*width + j-i+w)*mm], row-major), after new blocks and a fill;
 * M: the n x n matrix computed here */
static void check_entries(sc_integrator *it, int nz, int m, int w, int rows, double gamma, double *M) {
  const int width = 2 * w + 1, n = nz * m;
  const size_t mm = (size_t)m * m;
  for (size_t k = 0; k < (size_t)nz * width * mm; k++) it->blocks[k] = 4 * rnd();
  sc_sparse_fill_newton(it, gamma);
  int bad = 0;
  for (int i = 0; i < nz; i++)
    for (int j = 0; j < nz; j++)
      for (int r = 0; r < m; r++)
        for (int c = 0; c < m; c++) {
          const long row = (long)i * m + r, col = (long)j * m + c;
          double want = 0;
          if (abs(i - j) <= w) {
            want = -gamma * it->blocks[((size_t)i * width + (size_t)(j - i + w)) * mm + (size_t)r * m + (size_t)c];
            if (row == col) want += 1;
          }
          M[row * n + col] = want;
          const double got = entry(it->A, row, col);
          if (memcmp(&got, &want, sizeof got) != 0 && bad++ < 5)
            fprintf(stderr, "  %s (%ld, %ld): %.17g, want %.17g\n", rows ? "rows" : "columns", row, col, got, want);
        }
  EXPECT(bad == 0, "%s layout, nz=%d m=%d w=%d: %d entries differ from -gamma J + I", rows ? "row" : "column", nz, m,
         w, bad);
  const sunindextype *ptr = SUNSparseMatrix_IndexPointers(it->A);
  long nnz = 0;
  for (int i = 0; i < nz; i++) nnz += (long)((i + w < nz ? i + w : nz - 1) - (i - w > 0 ? i - w : 0) + 1) * (long)mm;
  EXPECT(ptr[n] == nnz, "%ld entries stored, the band of blocks has %ld", (long)ptr[n], nnz);
}

static void check_layout(int nz, int m, int w, int rows, double gamma) {
  const int n = nz * m;
  sc_integrator *it = calloc(1, sizeof *it);
  if (!it || SUNContext_Create(SC_SUN_COMM, &it->ctx) != 0) {
    EXPECT(0, "a SUNDIALS context");
    free(it);
    return;
  }
  it->ode.ncells = nz;
  it->ode.m = m;
  it->neq = n;
  it->rows = rows;
  if (sc_sparse_create(it, w) != 0) {
    EXPECT(0, "sc_sparse_create nz=%d m=%d w=%d", nz, m, w);
    if (it->A) SUNMatDestroy(it->A);
    free(it->blocks);
    SUNContext_Free(&it->ctx);
    free(it);
    return;
  }
  EXPECT(SUNSparseMatrix_SparseType(it->A) == (rows ? CSR_MAT : CSC_MAT), "layout");
  double *M = calloc((size_t)n * n, sizeof *M);
  /* twice: the second fill after SUNMatZero, which clears the pattern too
   * (the row layout writes its pattern only where it is missing) */
  for (int pass = 0; pass < 2; pass++) {
    if (pass) {
      SUNMatZero(it->A);
      gamma *= 1.7;
    }
    check_entries(it, nz, m, w, rows, gamma, M);
  }

  /* KLU through SUNDIALS, as the integrators call it */
  N_Vector x = N_VNew_Serial(n, it->ctx), b = N_VNew_Serial(n, it->ctx);
  it->y = x; /* the template vector sc_sparse_klu hands to SUNDIALS */
  for (int k = 0; k < n; k++) NV_Ith_S(b, k) = rnd();
  SUNLinearSolver LS = rows ? sc_sparse_klu(it) : SUNLinSol_KLU(x, it->A, it->ctx);
  const int solved = LS && SUNLinSolInitialize(LS) == 0 && SUNLinSolSetup(LS, it->A) == 0 &&
                     SUNLinSolSolve(LS, it->A, x, b, 0) == 0;
  EXPECT(solved, "KLU setup and solve, %s layout", rows ? "row" : "column");
  /* the residual with the matrix written here from the blocks */
  double res = 0, xmax = 0;
  for (int r = 0; r < n; r++) {
    double s = -NV_Ith_S(b, r);
    for (int c = 0; c < n; c++) s += M[(size_t)r * n + c] * NV_Ith_S(x, c);
    res = fmax(res, fabs(s));
    xmax = fmax(xmax, fabs(NV_Ith_S(x, r)));
  }
  EXPECT(res <= 1e-12 * (1 + xmax), "%s layout, nz=%d m=%d w=%d: residual of KLU's solution %.3g (max |x| %.3g)",
         rows ? "row" : "column", nz, m, w, res, xmax);
  if (LS) SUNLinSolFree(LS);
  N_VDestroy(x);
  N_VDestroy(b);
  free(M);
  SUNMatDestroy(it->A);
  free(it->blocks);
  SUNContext_Free(&it->ctx);
  free(it);
}

int main(void) {
  const int shapes[][3] = {{7, 3, 1}, {7, 3, 2}, {1, 4, 1}, {5, 1, 1}, {12, 10, 1}};
  for (size_t s = 0; s < sizeof shapes / sizeof *shapes; s++)
    for (int rows = 0; rows < 2; rows++) check_layout(shapes[s][0], shapes[s][1], shapes[s][2], rows, 0.3);
  return t_finish("test_sparse");
}
