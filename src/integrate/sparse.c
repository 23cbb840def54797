/* The Newton matrix, compressed by columns (bdf) or by rows (imex): all
 * entries of the blocks of cells i, j with |i - j| <= w, structural zeros
 * included, so the pattern never changes and KLU keeps its symbolic
 * factorisation.
 *
 * Rows for imex: SUNDIALS' KLU then factors the transpose and solves with
 * klu_tsolve, whose triangular solves gather along the factors' columns
 * where klu_solve scatters into the right-hand side: 26 % fewer
 * instructions a solve on these factors; and the blocks, stored row by row,
 * are copied in runs of m (docs/performance.md, "imex: the Newton matrix
 * by rows"). bdf keeps columns: the rounding of the other factors alone
 * moved CVODE's steps by up to 13 %, and its error 30x at one rung, at
 * CVODE's own Newton coefficient.
 *
 * It is written straight from the Jacobian blocks, I - gamma J in one pass
 * (sc_sparse_fill_newton from CVODE's linear-system function, and
 * sc_sparse_fill_rows from imex's Newton solver, newton_sum.c, where sum
 * coordinates do not apply): SUNDIALS no longer zeroes a saved Jacobian,
 * copies it into the matrix, scans it for its diagonal and scales it. The arithmetic is that of
 * SUNMatScaleAddI_Sparse, (-gamma) J_ij then + 1 on the diagonal, so the
 * factorised values are the same bits as before. */
#include <stdlib.h>

#include "impl.h"

int sc_sparse_create(sc_integrator *it, int w) {
  const int nz = it->ode.ncells, m = it->ode.m, width = 2 * w + 1;
  it->w = w;
  it->blocks = calloc((size_t)nz * width * m * m, sizeof *it->blocks);
  if (!it->blocks) return -1;
  if (it->rows) return 0; /* imex: the Newton solver makes its matrices (newton_sum.c) */
  long nnz = 0;
  for (int j = 0; j < nz; j++) {
    const int lo = j - w < 0 ? 0 : j - w, hi = j + w >= nz ? nz - 1 : j + w;
    nnz += (long)(hi - lo + 1) * m * m;
  }
  /* No values yet: the first Newton-matrix update writes them before KLU
   * sees the matrix (SUNLinSol_KLU reads only its type and size). */
  it->A = SUNSparseMatrix(it->neq, it->neq, nnz, CSC_MAT, it->ctx);
  return it->A ? 0 : -1;
}

/* Writes the pattern as well as the values (c J + d I): a sparse matrix
 * handed to SUNDIALS may have been zeroed (SUNMatZero clears its index
 * arrays too). */
static void fill(sc_integrator *it, double cj, double d) {
  const int nz = it->ode.ncells, m = it->ode.m, w = it->w, width = 2 * w + 1;
  const size_t mm = (size_t)m * m;
  sunindextype *colptr = SUNSparseMatrix_IndexPointers(it->A), *rowval = SUNSparseMatrix_IndexValues(it->A);
  sunrealtype *val = SUNSparseMatrix_Data(it->A);
  long k = 0;
  for (int j = 0; j < nz; j++) {
    const int lo = j - w < 0 ? 0 : j - w, hi = j + w >= nz ? nz - 1 : j + w;
    for (int col = 0; col < m; col++) {
      colptr[(long)j * m + col] = k;
      for (int i = lo; i <= hi; i++) {
        const double *blk = it->blocks + ((size_t)i * width + (size_t)(j - i + w)) * mm;
        for (int r = 0; r < m; r++) {
          rowval[k] = (long)i * m + r;
          val[k] = cj * blk[(size_t)r * m + col];
          if (i == j && r == col) val[k] += d;
          k++;
        }
      }
    }
  }
  colptr[it->neq] = k;
}

/* A band of half width w over nc cells of k unknowns in compressed rows:
 * row i*k + a holds the columns j*k + b, |i - j| <= w, in order. The
 * pattern never changes, so it is written here once, and by
 * sc_sparse_fill_rows again only where it is missing: after a SUNMatZero,
 * which clears the index arrays too (SUNDIALS calls it only in its own
 * linear-system function, which imex does not use). */
static void pattern_rows(SUNMatrix A, int nc, int k, int w) {
  sunindextype *restrict rowptr = SUNSparseMatrix_IndexPointers(A);
  sunindextype *restrict colval = SUNSparseMatrix_IndexValues(A);
  long q = 0;
  for (int i = 0; i < nc; i++) {
    const int lo = i - w < 0 ? 0 : i - w, hi = i + w >= nc ? nc - 1 : i + w;
    for (int a = 0; a < k; a++) {
      rowptr[(long)i * k + a] = q;
      for (long col = (long)lo * k; col < (long)(hi + 1) * k; col++) colval[q++] = col;
    }
  }
  rowptr[(long)nc * k] = q;
}

SUNMatrix sc_sparse_band_rows(SUNContext ctx, int nc, int k, int w) {
  long nnz = 0;
  for (int i = 0; i < nc; i++) {
    const int lo = i - w < 0 ? 0 : i - w, hi = i + w >= nc ? nc - 1 : i + w;
    nnz += (long)(hi - lo + 1) * k * k;
  }
  SUNMatrix A = SUNSparseMatrix((long)nc * k, (long)nc * k, nnz, CSR_MAT, ctx);
  if (A) pattern_rows(A, nc, k, w);
  return A;
}

/* The values by rows: a row of the blocks is contiguous, so they are
 * copied in runs of m (the index arrays written once, above, halve what a
 * fill writes). */
void sc_sparse_fill_rows(sc_integrator *it, SUNMatrix A, double cj, double d) {
  const int nz = it->ode.ncells, m = it->ode.m, w = it->w, width = 2 * w + 1;
  const size_t mm = (size_t)m * m;
  if (SUNSparseMatrix_IndexPointers(A)[it->neq] != SUNSparseMatrix_NNZ(A)) pattern_rows(A, nz, m, w);
  sunrealtype *restrict val = SUNSparseMatrix_Data(A);
  long k = 0;
  for (int i = 0; i < nz; i++) {
    const int lo = i - w < 0 ? 0 : i - w, hi = i + w >= nz ? nz - 1 : i + w;
    for (int r = 0; r < m; r++) {
      for (int j = lo; j <= hi; j++) {
        const double *restrict blk = it->blocks + ((size_t)i * width + (size_t)(j - i + w)) * mm + (size_t)r * m;
        for (int col = 0; col < m; col++) val[k + col] = cj * blk[col];
        if (i == j) val[k + r] += d;
        k += m;
      }
    }
  }
}

/* KLU without its row scaling, for imex: scale -1 is no scaling and no
 * check of the input pattern, which stays the same at every update (rows
 * in order, columns ascending within each). The scaling was a pass
 * over the matrix at every refactorisation and a multiply in every solve,
 * 5-6 % of an imex run; outputs moved by rounding only. bdf keeps it: there
 * the rounding alone moved CVODE's steps either way (docs/performance.md,
 * "imex: KLU without row scaling").
 * And in the natural order (ordering 2 without a given permutation): the
 * cell-major numbering is already a band of one cell's blocks each side
 * (block-diagonal over the columns of a 2D grid), whose LU fills nothing
 * outside it. COLAMD's order (SUNDIALS' default) filled 0.8 % more, cost
 * 1 % of a run to find, and made each refactorisation 1.8 % and each solve
 * 0.8 % dearer (docs/performance.md, "imex: KLU in the natural order"). */
SUNLinearSolver sc_sparse_klu(N_Vector y, SUNMatrix A, SUNContext ctx) {
  SUNLinearSolver LS = SUNLinSol_KLU(y, A, ctx);
  if (LS) {
    SUNLinSol_KLUGetCommon(LS)->scale = -1;
    if (SUNLinSol_KLUSetOrdering(LS, 2)) {
      SUNLinSolFree(LS);
      return NULL;
    }
  }
  return LS;
}

void sc_sparse_fill_newton(sc_integrator *it, double gamma) { fill(it, -gamma, 1); }

/* doubles taken by len indices */
static size_t index_units(long len) {
  return ((size_t)len * sizeof(sunindextype) + sizeof(double) - 1) / sizeof(double);
}

/* KLU stores a column of L as its row indices, then its values, from
 * LUbx[block] + Lip[k], in units of a double (klu.h; KLU's GET_POINTER).
 * Column k of block b: its row indices, their values after them in *Lx,
 * and their number in *len; NULL where the column would not fit the
 * block. */
static sunindextype *l_column(const sun_klu_numeric *N, long b, long k, double **Lx, long *len) {
  const long at = (long)N->Lip[k];
  *len = (long)N->Llen[k];
  if (!N->LUbx[b] || *len < 0 || at < 0 || (size_t)at + index_units(*len) + (size_t)*len > N->LUsize[b]) return NULL;
  double *col = (double *)N->LUbx[b] + at;
  *Lx = col + index_units(*len);
  return (sunindextype *)col;
}

/* 0 where every column of every block fits its block and holds rows below
 * its own only, -1 at the first that does not. */
static int l_layout_holds(const sun_klu_symbolic *Sy, const sun_klu_numeric *N) {
  for (long b = 0; b < (long)Sy->nblocks; b++) {
    const long k1 = (long)Sy->R[b], nk = (long)Sy->R[b + 1] - k1;
    if (nk == 1) continue; /* a singleton has no L */
    for (long kk = 0; kk < nk; kk++) {
      double *Lx;
      long len;
      const sunindextype *Li = l_column(N, b, k1 + kk, &Lx, &len);
      if (!Li) return -1;
      for (long p = 0; p < len; p++)
        if (Li[p] <= kk || Li[p] >= nk) return -1;
    }
  }
  return 0;
}

/* The rows of every column of L in decreasing order, their values with
 * them. klu_tsolve's second triangular solve runs backwards over L's
 * columns, each one sum of L(i,k) x_i over the column; as KLU factors it,
 * a column starts with row k + 1, whose x was computed just before, so each
 * sum waits for the previous one before its first term. Rows decreasing, it
 * waits only before its last, and the sums overlap (docs/performance.md,
 * "imex: KLU's L by decreasing rows"). What the order changes is the
 * rounding of that solve: klu_refactor writes L by its indices and
 * scatters along its columns, so the factors' values do not depend on it.
 * Nothing moves unless KLU's layout checks out (l_layout_holds). */
static void l_rows_decreasing(const sun_klu_symbolic *Sy, sun_klu_numeric *N) {
  /* each column through a window of its rows: its values scattered by row,
   * then gathered from the highest row down (a column of the band spans
   * about two cells, so this is linear; l_layout_holds bounded the rows) */
  double *val = malloc((size_t)Sy->maxblock * sizeof *val);
  unsigned char *has = calloc((size_t)Sy->maxblock, 1);
  if (!val || !has) {
    free(val);
    free(has);
    return; /* the order is only faster: nothing is lost */
  }
  for (long b = 0; b < (long)Sy->nblocks; b++) {
    const long k1 = (long)Sy->R[b], nk = (long)Sy->R[b + 1] - k1;
    if (nk == 1) continue;
    for (long kk = 0; kk < nk; kk++) {
      double *Lx;
      long len;
      sunindextype *Li = l_column(N, b, k1 + kk, &Lx, &len);
      if (!Li || len < 2) continue;
      sunindextype lo = Li[0], hi = Li[0];
      int twice = 0;
      for (long p = 0; p < len; p++) {
        lo = Li[p] < lo ? Li[p] : lo;
        hi = Li[p] > hi ? Li[p] : hi;
        twice |= has[Li[p]];
        val[Li[p]] = Lx[p];
        has[Li[p]] = 1;
      }
      if (twice) { /* a row twice (KLU writes none): this column stays as it is */
        for (long p = 0; p < len; p++) has[Li[p]] = 0;
        continue;
      }
      long q = 0;
      for (sunindextype i = hi; i >= lo; i--)
        if (has[i]) {
          Li[q] = i;
          Lx[q++] = val[i];
          has[i] = 0;
        }
    }
  }
  free(val);
  free(has);
}

/* Whether L is still in the order KLU factored it: the first and the last
 * column with two rows or more, not both decreasing. KLU's search order
 * starts a column with its smallest row on this band; what
 * l_rows_decreasing leaves decreases, and klu_refactor keeps the order. So
 * fresh factors are told by what they hold, not by where they are. */
static int l_unordered(const sun_klu_symbolic *Sy, const sun_klu_numeric *N) {
  long first = 0, last = (long)N->n - 1;
  while (first < (long)N->n && N->Llen[first] < 2) first++;
  if (first == (long)N->n) return 0; /* nothing to order */
  while (N->Llen[last] < 2) last--;
  const long probe[2] = {first, last};
  for (int t = 0; t < 2; t++) {
    const long k = probe[t];
    long b = 0; /* the block of column k */
    while (b + 1 < (long)Sy->nblocks && (long)Sy->R[b + 1] <= k) b++;
    double *Lx;
    long len;
    const sunindextype *Li = l_column(N, b, k, &Lx, &len);
    if (!Li) return 1; /* outside its block: let l_layout_holds look (and refuse) */
    for (long p = 1; p < len; p++)
      if (Li[p] >= Li[p - 1]) return 1;
  }
  return 0;
}

int sc_sparse_klu_setup(SUNLinearSolver LS, SUNMatrix A, int *refused) {
  const int flag = SUNLinSolSetup(LS, A);
  if (flag || *refused) return flag;
  sun_klu_numeric *N = SUNLinSol_KLUGetNumeric(LS);
  const sun_klu_symbolic *Sy = SUNLinSol_KLUGetSymbolic(LS);
  if (!N || !Sy || !l_unordered(Sy, N)) return 0;
  if (l_layout_holds(Sy, N) != 0) {
    *refused = 1; /* not KLU's layout as this file knows it: never again */
    return 0;
  }
  l_rows_decreasing(Sy, N);
  return 0;
}
