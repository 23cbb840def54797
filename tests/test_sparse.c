/* The Newton matrix I - gamma J of src/integrate/ and the solvers built on
 * it, against a dense matrix computed here from the Jacobian blocks:
 *
 * - compressed columns (bdf) and compressed rows (imex's whole matrix):
 *   every entry bit for bit, filled twice, the second time after
 *   SUNMatZero, which clears the index arrays as well; KLU through SUNDIALS
 *   must solve (I - gamma J) x = b with the columns;
 * - imex's solver in sum coordinates (newton_sum.c): with blocks whose
 *   column sums agree (as the diffusive terms' do) it must use them and
 *   solve the whole system, x and b apart or the same vector; with blocks
 *   whose sums differ by 1e-11 of an entry (in the middle, at the bottom,
 *   off the diagonal) it must fall back on the whole matrix and still
 *   solve, with one unit in the last place keep sum coordinates; go back
 *   to sum coordinates at the next update whose blocks allow it, unless
 *   its very first update could not use them; with fewer than four
 *   unknowns a cell it must always use the whole matrix. Residuals are
 *   taken with the dense matrix;
 * - KLU's factors with the rows of L's columns put in decreasing order
 *   (sparse.c): in that order after a factorisation, a refactorisation and
 *   a new initialisation, with and without pivoting, and solving as
 *   before.
 *
 * A transposed block, a misplaced diagonal, a pattern not rewritten after
 * SUNMatZero, a missing or misplaced correction of the reduced right-hand
 * side, a wrong last unknown, or a check of the sums that passes too much
 * or too little fails. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "integrate/impl.h"
#include "simulate.h"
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

static sc_integrator *integrator(int nz, int m, int rows) {
  sc_integrator *it = calloc(1, sizeof *it);
  if (!it || SUNContext_Create(SC_SUN_COMM, &it->ctx) != 0) {
    free(it);
    return NULL;
  }
  it->ode.ncells = nz;
  it->ode.m = m;
  it->neq = (long)nz * m;
  it->rows = rows;
  it->y = N_VNew_Serial(it->neq, it->ctx);
  return it;
}

static void integrator_free(sc_integrator *it) {
  if (it->A) SUNMatDestroy(it->A);
  N_VDestroy(it->y);
  free(it->blocks);
  SUNContext_Free(&it->ctx);
  free(it);
}

/* M = I - gamma J from the blocks (block (i, j) at blocks[(i*width + j-i+w)*mm], row-major) */
static void dense_newton(const sc_integrator *it, double gamma, double *M) {
  const int nz = it->ode.ncells, m = it->ode.m, w = it->w, width = 2 * w + 1, n = nz * m;
  const size_t mm = (size_t)m * m;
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
        }
}

/* every entry of A against M */
static void check_entries(SUNMatrix A, const double *M, int n, const char *what) {
  int bad = 0;
  for (long row = 0; row < n; row++)
    for (long col = 0; col < n; col++) {
      const double got = entry(A, row, col), want = M[row * n + col];
      if (memcmp(&got, &want, sizeof got) != 0 && bad++ < 5)
        fprintf(stderr, "  %s (%ld, %ld): %.17g, want %.17g\n", what, row, col, got, want);
    }
  EXPECT(bad == 0, "%s, n=%d: %d entries differ from -gamma J + I", what, n, bad);
}

static long band_nnz(int nz, int m, int w) {
  long nnz = 0;
  for (int i = 0; i < nz; i++) nnz += (long)((i + w < nz ? i + w : nz - 1) - (i - w > 0 ? i - w : 0) + 1) * m * m;
  return nnz;
}

/* max |M x - b| <= tol (1 + max |x|) */
static void check_residual_tol(const double *M, int n, N_Vector x, N_Vector b, const char *what, double tol) {
  double res = 0, xmax = 0;
  for (int r = 0; r < n; r++) {
    double s = -NV_Ith_S(b, r);
    for (int c = 0; c < n; c++) s += M[(size_t)r * n + c] * NV_Ith_S(x, c);
    res = fmax(res, fabs(s));
    xmax = fmax(xmax, fabs(NV_Ith_S(x, r)));
  }
  EXPECT(res <= tol * (1 + xmax), "%s, n=%d: residual %.3g (max |x| %.3g)", what, n, res, xmax);
}

static void check_residual(const double *M, int n, N_Vector x, N_Vector b, const char *what) {
  check_residual_tol(M, n, x, b, what, 1e-12);
}

static void random_blocks(sc_integrator *it) {
  const size_t len = (size_t)it->ode.ncells * (2 * it->w + 1) * it->ode.m * it->ode.m;
  for (size_t k = 0; k < len; k++) it->blocks[k] = 4 * rnd();
}

/* Blocks in the shape of the diffusive terms' Jacobian: a coupling k I to
 * each neighbour and -(sum of those) I on the diagonal, plus dense random
 * parts of 0.5, with the column sums of each block made one number (that
 * of its first column; 0 off the diagonal when zero_off is set: then only
 * the column mass vouches for them) by its last row. I - gamma J is then
 * dominated by its diagonal, as imex's Newton matrices are. */
static void summing_blocks(sc_integrator *it, int zero_off) {
  const int nz = it->ode.ncells, m = it->ode.m, w = it->w, width = 2 * w + 1;
  const double k = 1;
  random_blocks(it); /* 4 rnd: scaled to 0.5 below */
  for (int i = 0; i < nz; i++)
    for (int d = 0; d < width; d++) {
      double *blk = it->blocks + ((size_t)i * width + (size_t)d) * m * m;
      for (int e = 0; e < m * m; e++) blk[e] *= 0.125;
      for (int a = 0; a < m; a++) blk[a * m + a] += d == w ? -2 * w * k : k;
      double sum = 0;
      for (int r = 0; r < m; r++) sum += blk[r * m];
      if (zero_off && d != w) sum = 0;
      for (int c = 0; c < m; c++) {
        double rest = sum;
        /* bottom up, while the solver sums top down: its sums differ by
         * rounding, as an analytic Jacobian's do */
        for (int r = m - 2; r >= 0; r--) rest -= blk[r * m + c];
        blk[(m - 1) * m + c] = rest;
      }
    }
}

static void check_columns(int nz, int m, int w, double gamma) {
  const int n = nz * m;
  sc_integrator *it = integrator(nz, m, 0);
  if (!it || sc_sparse_create(it, w) != 0 || !it->A) {
    EXPECT(0, "sc_sparse_create by columns nz=%d m=%d w=%d", nz, m, w);
    if (it) integrator_free(it);
    return;
  }
  EXPECT(SUNSparseMatrix_SparseType(it->A) == CSC_MAT, "bdf's matrix by columns");
  double *M = calloc((size_t)n * n, sizeof *M);
  for (int pass = 0; pass < 2; pass++) {
    if (pass) {
      SUNMatZero(it->A);
      gamma *= 1.7;
    }
    random_blocks(it);
    sc_sparse_fill_newton(it, gamma);
    dense_newton(it, gamma, M);
    check_entries(it->A, M, n, "columns");
    EXPECT(SUNSparseMatrix_IndexPointers(it->A)[n] == band_nnz(nz, m, w), "columns: the band's entries stored");
  }
  N_Vector x = N_VNew_Serial(n, it->ctx), b = N_VNew_Serial(n, it->ctx);
  for (int k = 0; k < n; k++) NV_Ith_S(b, k) = rnd();
  SUNLinearSolver LS = SUNLinSol_KLU(x, it->A, it->ctx);
  const int solved = LS && SUNLinSolInitialize(LS) == 0 && SUNLinSolSetup(LS, it->A) == 0 &&
                     SUNLinSolSolve(LS, it->A, x, b, 0) == 0;
  EXPECT(solved, "KLU setup and solve by columns");
  if (solved) check_residual(M, n, x, b, "columns");
  if (LS) SUNLinSolFree(LS);
  N_VDestroy(x);
  N_VDestroy(b);
  free(M);
  integrator_free(it);
}

static void check_rows(int nz, int m, int w, double gamma) {
  const int n = nz * m;
  sc_integrator *it = integrator(nz, m, 1);
  if (!it || sc_sparse_create(it, w) != 0) {
    EXPECT(0, "sc_sparse_create by rows nz=%d m=%d w=%d", nz, m, w);
    if (it) integrator_free(it);
    return;
  }
  EXPECT(it->A == NULL, "imex: no matrix of the integrator's own");
  SUNMatrix A = sc_sparse_band_rows(it->ctx, nz, m, w);
  EXPECT(A && SUNSparseMatrix_SparseType(A) == CSR_MAT, "a band by rows");
  double *M = calloc((size_t)n * n, sizeof *M);
  for (int pass = 0; A && pass < 2; pass++) {
    if (pass) {
      SUNMatZero(A);
      gamma *= 1.7;
    }
    random_blocks(it);
    sc_sparse_fill_rows(it, A, -gamma, 1);
    dense_newton(it, gamma, M);
    check_entries(A, M, n, "rows");
    EXPECT(SUNSparseMatrix_IndexPointers(A)[n] == band_nnz(nz, m, w), "rows: the band's entries stored");
  }
  if (A) SUNMatDestroy(A);
  free(M);
  integrator_free(it);
}

/* 1 when every column of L of LS's factors has strictly decreasing rows
 * (KLU's layout: a column's indices, then its values, from LUbx[block] +
 * Lip[k]) and one has two rows or more; 0 when none has; -1 otherwise. */
static int l_decreasing(SUNLinearSolver LS) {
  const sun_klu_numeric *N = SUNLinSol_KLUGetNumeric(LS);
  const sun_klu_symbolic *Sy = SUNLinSol_KLUGetSymbolic(LS);
  int longer = 0;
  for (long b = 0; b < (long)Sy->nblocks; b++) {
    const long k1 = (long)Sy->R[b], nk = (long)Sy->R[b + 1] - k1;
    for (long kk = 0; nk > 1 && kk < nk; kk++) {
      const sunindextype *Li = (const sunindextype *)((const double *)N->LUbx[b] + N->Lip[k1 + kk]);
      for (long p = 1; p < (long)N->Llen[k1 + kk]; p++) {
        if (Li[p] >= Li[p - 1]) return -1;
        longer = 1;
      }
    }
  }
  return longer;
}

/* KLU on the whole matrix by rows through sc_sparse_klu_setup: L in
 * decreasing rows after the first factorisation, after a refactorisation
 * of new values and after the solver is initialised again (KLU then
 * factors afresh, often at the freed factors' address); the solutions
 * right each time, and within rounding of those from the factors as KLU
 * leaves them. pivot: KLU's pivot tolerance 1 and a larger gamma, so that
 * rows are exchanged (the blocks are otherwise diagonally dominant); the
 * bounds then allow for the worse conditioning. */
static void check_klu_order(int nz, int m, int w, double gamma, int pivot) {
  const int n = nz * m;
  const double tol = pivot ? 1e-10 : 1e-12;
  sc_integrator *it = integrator(nz, m, 1);
  if (!it || sc_sparse_create(it, w) != 0) {
    EXPECT(0, "sc_sparse_create by rows nz=%d m=%d w=%d", nz, m, w);
    if (it) integrator_free(it);
    return;
  }
  SUNMatrix A = sc_sparse_band_rows(it->ctx, nz, m, w);
  N_Vector x = N_VNew_Serial(n, it->ctx), b = N_VNew_Serial(n, it->ctx), x0 = N_VNew_Serial(n, it->ctx);
  SUNLinearSolver LS = A ? sc_sparse_klu(x, A, it->ctx) : NULL, plain = A ? sc_sparse_klu(x, A, it->ctx) : NULL;
  if (pivot && LS && plain) SUNLinSol_KLUGetCommon(LS)->tol = SUNLinSol_KLUGetCommon(plain)->tol = 1;
  double *M = calloc((size_t)n * n, sizeof *M);
  int refused = 0;
  for (int pass = 0; LS && plain && pass < 3; pass++, gamma *= 1.3) {
    random_blocks(it);
    sc_sparse_fill_rows(it, A, -gamma, 1);
    dense_newton(it, gamma, M);
    for (int k = 0; k < n; k++) NV_Ith_S(b, k) = rnd();
    if (pass == 2) EXPECT(SUNLinSolInitialize(LS) == 0, "initialised again");
    const int solved = sc_sparse_klu_setup(LS, A, &refused) == 0 && SUNLinSolSolve(LS, A, x, b, 0) == 0 &&
                       (pass || SUNLinSolInitialize(plain) == 0) && SUNLinSolSetup(plain, A) == 0 &&
                       SUNLinSolSolve(plain, A, x0, b, 0) == 0;
    EXPECT(solved, "KLU setup and solve, nz=%d m=%d w=%d, pass %d", nz, m, w, pass);
    if (!solved) break;
    EXPECT(!refused, "KLU's layout refused");
    /* a tridiagonal L has one row a column */
    EXPECT(l_decreasing(LS) == (m == 1 && w == 1 ? 0 : 1), "nz=%d m=%d w=%d, pass %d%s: L's rows not decreasing", nz, m,
           w, pass, pivot ? ", pivoting" : "");
    check_residual_tol(M, n, x, b, pivot ? "L by decreasing rows, pivoting" : "L by decreasing rows", tol);
    double d = 0, xmax = 0;
    for (int k = 0; k < n; k++) {
      d = fmax(d, fabs(NV_Ith_S(x, k) - NV_Ith_S(x0, k)));
      xmax = fmax(xmax, fabs(NV_Ith_S(x0, k)));
    }
    EXPECT(d <= tol * (1 + xmax), "nz=%d m=%d w=%d: %.3g from the solution of the unordered factors", nz, m, w, d);
  }
  if (LS) SUNLinSolFree(LS);
  if (plain) SUNLinSolFree(plain);
  if (A) SUNMatDestroy(A);
  N_VDestroy(x);
  N_VDestroy(b);
  N_VDestroy(x0);
  free(M);
  integrator_free(it);
}

/* one update and solve of imex's solver: whole is what it must have used */
static void sum_step(sc_integrator *it, SUNLinearSolver LS, double gamma, int whole, const char *what) {
  const int n = (int)it->neq;
  double *M = calloc((size_t)n * n, sizeof *M);
  N_Vector x = N_VNew_Serial(n, it->ctx), b = N_VNew_Serial(n, it->ctx), xb = N_VNew_Serial(n, it->ctx);
  for (int k = 0; k < n; k++) NV_Ith_S(b, k) = rnd();
  dense_newton(it, gamma, M);
  const int filled = sc_newton_sum_fill(LS, gamma) == 0;
  EXPECT(filled, "%s: the update", what);
  EXPECT(sc_newton_sum_whole(LS) == whole, "%s, nz=%d m=%d w=%d: %s, want %s", what, it->ode.ncells, it->ode.m, it->w,
         sc_newton_sum_whole(LS) ? "the whole matrix" : "sum coordinates",
         whole ? "the whole matrix" : "sum coordinates");
  const int solved = filled && SUNLinSolSetup(LS, sc_newton_sum_matrix(LS)) == 0 &&
                     SUNLinSolSolve(LS, sc_newton_sum_matrix(LS), x, b, 0) == 0;
  EXPECT(solved, "%s: setup and solve", what);
  if (solved) {
    check_residual(M, n, x, b, what);
    /* in place, as ARKODE may call it: the same bits */
    N_VScale(1, b, xb);
    EXPECT(SUNLinSolSolve(LS, sc_newton_sum_matrix(LS), xb, xb, 0) == 0, "%s: solve in place", what);
    EXPECT(memcmp(N_VGetArrayPointer(x), N_VGetArrayPointer(xb), (size_t)n * sizeof(double)) == 0,
           "%s: the solution in place differs", what);
  }
  N_VDestroy(x);
  N_VDestroy(b);
  N_VDestroy(xb);
  free(M);
}

/* An integrator of rows (imex) with imex's Newton solver, initialised; 0, or -1 (a failed check,
 * nothing left allocated). */
static int sum_solver(int nz, int m, int w, sc_integrator **itp, SUNLinearSolver *lsp) {
  sc_integrator *it = integrator(nz, m, 1);
  SUNLinearSolver LS = NULL;
  if (!it || sc_sparse_create(it, w) != 0 || !(LS = sc_newton_sum_create(it)) || SUNLinSolInitialize(LS) != 0) {
    EXPECT(0, "imex's Newton solver nz=%d m=%d w=%d", nz, m, w);
    if (LS) SUNLinSolFree(LS);
    if (it) integrator_free(it);
    return -1;
  }
  *itp = it;
  *lsp = LS;
  return 0;
}

static void check_sums(int nz, int m, int w, double gamma) {
  sc_integrator *it;
  SUNLinearSolver LS;
  if (sum_solver(nz, m, w, &it, &LS)) return;
  EXPECT(SUNLinSolGetType(LS) == SUNLINEARSOLVER_DIRECT, "a direct solver");
  const int reducible = m >= 4; /* fewer: the whole matrix always */
  summing_blocks(it, 0);
  sum_step(it, LS, gamma, !reducible, "blocks whose column sums agree");
  summing_blocks(it, 1);
  sum_step(it, LS, 1.3 * gamma, !reducible, "column sums agreeing, 0 off the diagonal");
  if (reducible) {
    /* one entry of one block, at the middle cell, the bottom cell and off
     * the diagonal, moved by 1e-11 of itself (above the check's 1e-13 of
     * the column mass: the sums no longer agree) and by one unit in the
     * last place (within it) */
    const int width = 2 * w + 1;
    const size_t blocks[3] = {(size_t)(nz / 2) * width + (size_t)w, (size_t)w,
                              (size_t)(nz - 1) * width + (size_t)(w - 1)};
    for (int k = 0; k < 3; k++) {
      if (nz == 1 && k == 2) continue; /* one cell: no block off the diagonal */
      char what[96];
      double *entry = it->blocks + blocks[k] * m * m + m + 1; /* row 1, column 1: about k */
      summing_blocks(it, 0);
      *entry *= 1 + 1e-11;
      snprintf(what, sizeof what, "block %zu: a column sum off by 1e-11 of an entry", blocks[k]);
      sum_step(it, LS, gamma, 1, what);
      summing_blocks(it, 0);
      *entry = nextafter(*entry, INFINITY);
      snprintf(what, sizeof what, "block %zu: one entry moved by one unit in the last place", blocks[k]);
      sum_step(it, LS, gamma, 0, what);
    }
    random_blocks(it);
    sum_step(it, LS, 0.7 * gamma, 1, "random blocks");
    summing_blocks(it, 0);
    sum_step(it, LS, gamma, 0, "agreeing sums again");
  }
  SUNLinSolFree(LS);
  LS = NULL;
  /* a solver whose first update cannot use sum coordinates drops them for
   * good (the thesis form): later agreeing sums take the whole matrix */
  if (reducible && (LS = sc_newton_sum_create(it)) && SUNLinSolInitialize(LS) == 0) {
    random_blocks(it);
    sum_step(it, LS, gamma, 1, "a first update without agreeing sums");
    summing_blocks(it, 0);
    sum_step(it, LS, gamma, 1, "agreeing sums after a first update without");
    EXPECT(sc_newton_sum_matrix(LS) != NULL, "the matrix ARKODE holds");
  }
  if (LS) SUNLinSolFree(LS);
  integrator_free(it);
}

/* The last flag ARKODE reads after a failed setup is that of the KLU
 * solver that failed: J = I / gamma on the diagonal blocks and 0 off them
 * (column sums agree) makes I - gamma J zero, which KLU cannot factor;
 * in sum coordinates the sums' system fails first. The next update, of a
 * regular matrix, succeeds and its flag is success again. */
static void check_lastflag(int nz, int m, int w, double gamma) {
  sc_integrator *it;
  SUNLinearSolver LS;
  if (sum_solver(nz, m, w, &it, &LS)) return;
  const int width = 2 * w + 1;
  memset(it->blocks, 0, (size_t)nz * width * m * m * sizeof *it->blocks);
  for (int i = 0; i < nz; i++)
    for (int a = 0; a < m; a++) it->blocks[((size_t)i * width + (size_t)w) * m * m + (size_t)a * m + a] = 1 / gamma;
  EXPECT(sc_newton_sum_fill(LS, gamma) == 0, "m=%d: the update of a zero Newton matrix", m);
  EXPECT(sc_newton_sum_whole(LS) == (m < 4), "m=%d: a zero matrix in %s", m,
         m < 4 ? "the whole matrix" : "sum coordinates");
  const int setup = SUNLinSolSetup(LS, sc_newton_sum_matrix(LS));
  EXPECT(setup != 0, "m=%d: the setup of a zero Newton matrix fails (returned %d)", m, setup);
  EXPECT(SUNLinSolLastFlag(LS) != SUNLS_SUCCESS, "m=%d: and the last flag says so (%ld)", m,
         (long)SUNLinSolLastFlag(LS));
  summing_blocks(it, 0);
  sum_step(it, LS, gamma, m < 4, "a regular update after a failed one");
  EXPECT(SUNLinSolLastFlag(LS) == SUNLS_SUCCESS, "m=%d: the last flag after it is success (%ld)", m,
         (long)SUNLinSolLastFlag(LS));
  SUNLinSolFree(LS);
  integrator_free(it);
}

/* imex runs of five species: the total form's Jacobian has agreeing column
 * sums, so its Newton matrices are solved in sum coordinates; the thesis
 * form's does not (its fluxes do not sum to zero), so the solver must have
 * fallen back on the whole matrix. Both runs must reach t_end with
 * sum phi = 1 and agree with a bdf run at a tight tolerance. */
static const char *five =
    "name: sums\n"
    "species: {sizes: [1.0, 1.2, 1.4, 1.6, 1.8]}\n"
    "params: {C: 2, D: 0.1, P0: 100}\n"
    "grid: {nz: 30}\n"
    "initial:\n"
    "  layers:\n"
    "    - {top: 0.5, phi: [0, 0, 0.3, 0.3, 0.4]}\n"
    "    - {top: 1, phi: [0.4, 0.3, 0.3, 0, 0]}\n"
    "time: {t_end: 0.05}\n"
    "solver: {method: imex, rtol: 1e-6, atol: 1e-10, local_speed: field}\n";

static double *run_five(const char *form, const char *method, int *whole) {
  char fset[64], mset[64];
  snprintf(fset, sizeof fset, "flux.pressure=%s", form);
  snprintf(mset, sizeof mset, "solver.method=%s", method);
  const char *sets[3] = {fset, mset, "solver.rtol=1e-10"};
  sc_scene *s = t_scene(five, sets, strcmp(method, "bdf") == 0 ? 3 : 2);
  const sc_config *c = sc_scene_config(s);
  sc_operator op;
  double *phi = NULL;
  if (sc_operator_init(&op, c)) {
    EXPECT(0, "the operator of five species");
    sc_scene_free(&s);
    return NULL;
  }
  sc_integrator_config icfg;
  sc_integrator_config_from(c, &icfg);
  sc_ode ode;
  sc_ode_from_operator(&op, &ode);
  double *y0 = malloc((size_t)sc_operator_size(&op) * sizeof *y0);
  sc_initial_state(&op, c, y0);
  sc_integrator *it = NULL;
  char err[1024];
  if (sc_integrator_create(&icfg, &ode, 0, y0, &it, err, sizeof err) ||
      sc_integrator_advance(it, c->t_end, NULL, NULL, err, sizeof err)) {
    EXPECT(0, "%s form, %s: %s", form, method, err);
  } else {
    phi = malloc((size_t)c->ncells * c->n * sizeof *phi);
    sc_operator_full_state(&op, sc_integrator_state(it), phi);
    if (whole) *whole = sc_newton_sum_whole(it->LS);
  }
  if (it) sc_integrator_free(&it);
  free(y0);
  sc_operator_free(&op);
  sc_scene_free(&s);
  return phi;
}

static void check_runs(void) {
  const char *forms[2] = {"total", "thesis"};
  for (int f = 0; f < 2; f++) {
    int whole = -1;
    double *imex = run_five(forms[f], "imex", &whole), *bdf = run_five(forms[f], "bdf", NULL);
    EXPECT(whole == f, "%s form: the last Newton matrix %s", forms[f], whole ? "whole" : "in sum coordinates");
    if (imex && bdf) {
      double d = t_maxdiff(imex, bdf, 30 * 5), sum = 0;
      for (int i = 0; i < 30; i++) {
        double t = 0;
        for (int k = 0; k < 5; k++) t += imex[i * 5 + k];
        sum = fmax(sum, fabs(t - 1));
      }
      EXPECT(d <= 1e-6, "%s form: imex and bdf differ by %.3g", forms[f], d);
      EXPECT(sum <= 1e-12, "%s form: |sum phi - 1| reaches %.3g", forms[f], sum);
    }
    free(imex);
    free(bdf);
  }
}

int main(void) {
  check_runs();
  const int shapes[][3] = {{7, 3, 1}, {7, 3, 2}, {1, 4, 1}, {5, 1, 1}, {6, 2, 1}, {6, 4, 1}, {5, 5, 2}, {12, 10, 1}};
  for (size_t s = 0; s < sizeof shapes / sizeof *shapes; s++) {
    check_columns(shapes[s][0], shapes[s][1], shapes[s][2], 0.3);
    check_rows(shapes[s][0], shapes[s][1], shapes[s][2], 0.3);
    check_sums(shapes[s][0], shapes[s][1], shapes[s][2], 0.3);
    check_lastflag(shapes[s][0], shapes[s][1], shapes[s][2], 0.3);
    check_klu_order(shapes[s][0], shapes[s][1], shapes[s][2], 0.3, 0);
    check_klu_order(shapes[s][0], shapes[s][1], shapes[s][2], 30, 1);
  }
  return t_finish("test_sparse");
}
