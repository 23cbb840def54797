/* imex's Newton systems M delta = r, M = I - gamma J, in sum coordinates.
 *
 * Where the implicit part moves a cell's total only through the totals
 * (diffusion, one D for every species; the total form of the pressure term,
 * whose stress partition sums to sum phi: model.md section 3), the species
 * sums of every column of a Jacobian block J_ij are one number c_ij. Then
 * the sums s_i = sum_nu delta_i,nu solve a system of one unknown a cell,
 *     s_i - gamma sum_j c_ij s_j = sum_nu r_i,nu,
 * and with delta_i,m = s_i - sum_{b<m} delta_i,b the first m - 1 rows of
 * each cell are a system in the first m - 1 unknowns,
 *     sum_j sum_{b<m} (M_ij[a][b] - M_ij[a][m]) delta_j,b
 *         = r_i,a - sum_j M_ij[a][m] s_j,            a < m.
 * KLU factors both: blocks of (m - 1)^2 entries instead of m^2, and
 * fewer entries in L and U (docs/performance.md, "imex: the Newton matrix
 * in sum coordinates"). The solution is that of the whole system to
 * within the spread of the column sums, which the check below bounds by
 * 1e-13 of a block's column mass (rounding: the diffusive terms' Jacobians
 * measured 3.5e-16 to 5.5e-16).
 *
 * From four unknowns a cell on; below, the whole matrix always.
 *
 * The property is checked at every update of the matrix, block by block:
 * where the column sums of a block differ by more than that (the thesis
 * form, whose m = n - 1 unknowns' fluxes do not sum to a flux of their
 * totals), that update factors the whole matrix instead (sparse.c); an
 * update whose blocks allow sum coordinates goes back to them. If the
 * very first update cannot use them, the matrices for them are freed and
 * the whole matrix is used from then on: a form that lacks the property
 * does not hold both. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "impl.h"

/* How far apart a block's column sums may be, as a fraction of its largest
 * column sum of |J| (the sums' rounding is about m * 1e-16 of it). */
#define SUM_TOLERANCE 1e-13
/* With fewer unknowns a cell two KLU systems cost more than one whole one
 * (measured: docs/performance.md, "imex: the Newton matrix in sum
 * coordinates"). */
#define SUM_MIN_UNKNOWNS 4

#if defined(__GNUC__)
typedef double sum_pair __attribute__((vector_size(16))); /* two doubles, for loops gcc leaves scalar */
#endif

typedef struct sum_solver {
  sc_integrator *it;
  int nc, m, mr, w, width;
  int whole;            /* the last update could not use sum coordinates */
  int updates;          /* updates made */
  int refused;          /* KLU's layout was not as expected: L left in KLU's order (sparse.c) */
  SUNLinearSolver last; /* the KLU solver that ran last, for lastflag */
  SUNMatrix As, Ar, Af; /* the sums' system, the reduced one, the whole matrix (made when first needed) */
  SUNLinearSolver Ls, Lr, Lf;
  N_Vector vs, vr;
  double *lastcol;      /* nc x width x (m - 1): M_ij[a][m] */
  double *colsum;       /* m: a block's column sums of J */
} sum_solver;

static sum_solver *content(SUNLinearSolver S) { return S->content; }

static SUNLinearSolver_Type sum_gettype(SUNLinearSolver S) {
  (void)S;
  return SUNLINEARSOLVER_DIRECT;
}

static SUNLinearSolver_ID sum_getid(SUNLinearSolver S) {
  (void)S;
  return SUNLINEARSOLVER_CUSTOM;
}

static int sum_initialize(SUNLinearSolver S) {
  sum_solver *c = content(S);
  int flag = 0;
  if (c->Ls) flag = SUNLinSolInitialize(c->Ls);
  if (!flag && c->Lr) flag = SUNLinSolInitialize(c->Lr);
  if (!flag && c->Lf) flag = SUNLinSolInitialize(c->Lf);
  return flag;
}

static int sum_setup(SUNLinearSolver S, SUNMatrix A) {
  sum_solver *c = content(S);
  (void)A;
  if (c->whole) return sc_sparse_klu_setup(c->last = c->Lf, c->Af, &c->refused);
  const int flag = SUNLinSolSetup(c->last = c->Ls, c->As);
  return flag ? flag : sc_sparse_klu_setup(c->last = c->Lr, c->Ar, &c->refused);
}

static int sum_solve(SUNLinearSolver S, SUNMatrix A, N_Vector x, N_Vector b, sunrealtype tol) {
  sum_solver *c = content(S);
  (void)A;
  if (c->whole) return SUNLinSolSolve(c->last = c->Lf, c->Af, x, b, tol);
  const int nc = c->nc, m = c->m, mr = c->mr, w = c->w, width = c->width;
  const double *r = N_VGetArrayPointer(b);
  double *s = N_VGetArrayPointer(c->vs), *rr = N_VGetArrayPointer(c->vr), *d = N_VGetArrayPointer(x);
  for (int i = 0; i < nc; i++) {
    const double *restrict ri = r + (long)i * m;
    double sum = 0;
    for (int a = 0; a < m; a++) sum += ri[a];
    s[i] = sum;
  }
  int flag = SUNLinSolSolve(c->last = c->Ls, c->As, c->vs, c->vs, tol);
  if (flag) return flag;
  /* r_i,a - sum_j M_ij[a][m] s_j, the terms in the order of j */
  for (int i = 0; i < nc; i++) {
    const int lo = i - w < 0 ? 0 : i - w, hi = i + w >= nc ? nc - 1 : i + w;
    const double *restrict ri = r + (long)i * m;
    const double *restrict lc = c->lastcol + ((size_t)i * width + (size_t)(lo - i + w)) * mr;
    double *restrict t = rr + (long)i * mr;
    if (hi - lo == 2) { /* a cell and its two neighbours: one pass */
      const double s0 = s[lo], s1 = s[lo + 1], s2 = s[lo + 2];
      int a = 0;
#if defined(__GNUC__)
      /* two at a time: the same operations in the same order for each element */
      const sum_pair p0 = {s0, s0}, p1 = {s1, s1}, p2 = {s2, s2};
      for (; a + 2 <= mr; a += 2) {
        sum_pair v, l0, l1, l2;
        memcpy(&v, ri + a, sizeof v);
        memcpy(&l0, lc + a, sizeof l0);
        memcpy(&l1, lc + mr + a, sizeof l1);
        memcpy(&l2, lc + 2 * mr + a, sizeof l2);
        v = ((v - l0 * p0) - l1 * p1) - l2 * p2;
        memcpy(t + a, &v, sizeof v);
      }
#endif
      for (; a < mr; a++) t[a] = ((ri[a] - lc[a] * s0) - lc[mr + a] * s1) - lc[2 * mr + a] * s2;
      continue;
    }
    for (int a = 0; a < mr; a++) t[a] = ri[a];
    for (int j = lo; j <= hi; j++, lc += mr)
      for (int a = 0; a < mr; a++) t[a] -= lc[a] * s[j];
  }
  flag = SUNLinSolSolve(c->last = c->Lr, c->Ar, c->vr, c->vr, tol);
  if (flag) return flag;
  /* b may be x: every entry of r was read above */
  for (int i = 0; i < nc; i++) {
    double t = s[i];
    for (int a = 0; a < mr; a++) {
      const double v = rr[(long)i * mr + a];
      d[(long)i * m + a] = v;
      t -= v;
    }
    d[(long)i * m + mr] = t;
  }
  return SUNLS_SUCCESS;
}

static sunindextype sum_lastflag(SUNLinearSolver S) {
  sum_solver *c = content(S);
  return c->last ? SUNLinSolLastFlag(c->last) : SUNLS_SUCCESS;
}

/* The matrices of sum coordinates, freed: the first update could not use
 * them (sc_newton_sum_fill). The sums' matrix, one entry a cell and a
 * neighbour, stays: ARKODE holds it (sc_newton_sum_matrix). */
static void drop_sums(sum_solver *c) {
  SUNLinSolFree(c->Ls);
  SUNLinSolFree(c->Lr);
  SUNMatDestroy(c->Ar);
  N_VDestroy(c->vs);
  N_VDestroy(c->vr);
  free(c->lastcol);
  c->Ls = c->Lr = NULL;
  c->Ar = NULL;
  c->vs = c->vr = NULL;
  c->lastcol = NULL;
  c->mr = 0;
}

static int sum_free(SUNLinearSolver S) {
  if (!S) return SUNLS_SUCCESS;
  sum_solver *c = S->content;
  if (c) {
    drop_sums(c); /* each of these takes NULL */
    SUNLinSolFree(c->Lf);
    SUNMatDestroy(c->As);
    SUNMatDestroy(c->Af);
    free(c->colsum);
    free(c);
  }
  S->content = NULL;
  SUNLinSolFreeEmpty(S);
  return SUNLS_SUCCESS;
}

SUNLinearSolver sc_newton_sum_create(sc_integrator *it) {
  const int nc = it->ode.ncells, m = it->ode.m, w = it->w;
  SUNLinearSolver S = SUNLinSolNewEmpty(it->ctx);
  if (!S) return NULL;
  S->ops->gettype = sum_gettype;
  S->ops->getid = sum_getid;
  S->ops->initialize = sum_initialize;
  S->ops->setup = sum_setup;
  S->ops->solve = sum_solve;
  S->ops->lastflag = sum_lastflag;
  S->ops->free = sum_free;
  sum_solver *c = calloc(1, sizeof *c);
  S->content = c;
  if (!c) {
    sum_free(S);
    return NULL;
  }
  *c = (sum_solver){.it = it, .nc = nc, .m = m, .mr = m - 1, .w = w, .width = 2 * w + 1};
  if (m < SUM_MIN_UNKNOWNS) {
    c->mr = 0;
    c->whole = 1;
    c->Af = sc_sparse_band_rows(it->ctx, nc, m, w);
    c->Lf = c->Af ? sc_sparse_klu(it->y, c->Af, it->ctx) : NULL;
    if (!c->Lf) {
      sum_free(S);
      return NULL;
    }
    return S;
  }
  c->lastcol = malloc((size_t)nc * c->width * c->mr * sizeof *c->lastcol);
  c->colsum = malloc((size_t)m * sizeof *c->colsum);
  c->As = sc_sparse_band_rows(it->ctx, nc, 1, w);
  c->Ar = sc_sparse_band_rows(it->ctx, nc, c->mr, w);
  c->vs = N_VNew_Serial(nc, it->ctx);
  c->vr = N_VNew_Serial((long)nc * c->mr, it->ctx);
  if (!c->lastcol || !c->colsum || !c->As || !c->Ar || !c->vs || !c->vr) {
    sum_free(S);
    return NULL;
  }
  sc_nvector_fast_ops(c->vs);
  sc_nvector_fast_ops(c->vr);
  c->Ls = sc_sparse_klu(c->vs, c->As, it->ctx);
  c->Lr = sc_sparse_klu(c->vr, c->Ar, it->ctx);
  if (!c->Ls || !c->Lr) {
    sum_free(S);
    return NULL;
  }
  return S;
}

/* ARKODE keeps the matrix it is handed (and passes it back, unread): one
 * that lives as long as the solver, the small sums' matrix where there is
 * one, the whole matrix otherwise. */
SUNMatrix sc_newton_sum_matrix(SUNLinearSolver S) { return content(S)->As ? content(S)->As : content(S)->Af; }

int sc_newton_sum_whole(SUNLinearSolver S) { return content(S)->whole; }

/* cs[b] = sum_a blk[a][b], each sum from a = 0 up; two columns at a time
 * (gcc leaves these loops of runtime length scalar), the same sums. */
static void column_sums(const double *restrict blk, int m, double *restrict cs) {
  int b = 0;
#if defined(__GNUC__)
  for (; b + 2 <= m; b += 2) {
    sum_pair t, v;
    memcpy(&t, blk + b, sizeof t);
    for (int a = 1; a < m; a++) {
      memcpy(&v, blk + (size_t)a * m + b, sizeof v);
      t += v;
    }
    memcpy(cs + b, &t, sizeof t);
  }
#endif
  for (; b < m; b++) {
    double t = blk[b];
    for (int a = 1; a < m; a++) t += blk[(size_t)a * m + b];
    cs[b] = t;
  }
}

/* out[b] = c row[b] - last, b < k, two at a time in the same way. */
static void scaled_less(const double *restrict row, int k, double c, double last, double *restrict out) {
  int b = 0;
#if defined(__GNUC__)
  const sum_pair cc = {c, c}, ll = {last, last};
  for (; b + 2 <= k; b += 2) {
    sum_pair v;
    memcpy(&v, row + b, sizeof v);
    v = cc * v - ll;
    memcpy(out + b, &v, sizeof v);
  }
#endif
  for (; b < k; b++) out[b] = c * row[b] - last;
}

/* The largest column sum of |J| over a block. */
static double column_mass(const double *blk, int m) {
  double big = 0;
  for (int b = 0; b < m; b++) {
    double t = 0;
    for (int a = 0; a < m; a++) t += fabs(blk[(size_t)a * m + b]);
    big = t > big ? t : big;
  }
  return big;
}

/* The sums' system, lastcol and the reduced matrix from J = it->blocks, in
 * one pass over the blocks; 0, or 1 at the first block whose column sums
 * differ (the rest is then not written). */
static int fill_sums(sum_solver *c, double cj) {
  const int nc = c->nc, m = c->m, mr = c->mr, w = c->w, width = c->width;
  const size_t mm = (size_t)m * m;
  double *restrict sval = SUNSparseMatrix_Data(c->As), *restrict rval = SUNSparseMatrix_Data(c->Ar);
  double *restrict cs = c->colsum;
  long ks = 0, base = 0;
  for (int i = 0; i < nc; i++) {
    const int lo = i - w < 0 ? 0 : i - w, hi = i + w >= nc ? nc - 1 : i + w;
    const long rowlen = (long)(hi - lo + 1) * mr;
    for (int j = lo; j <= hi; j++) {
      const size_t bj = (size_t)i * width + (size_t)(j - i + w);
      const double *restrict blk = c->it->blocks + bj * mm;
      column_sums(blk, m, cs);
      double dev = 0;
      for (int b = 0; b < mr; b++) {
        const double e = fabs(cs[b] - cs[mr]);
        dev = e > dev ? e : dev;
      }
      /* |cs[mr]| is at most the column mass, so a block it vouches for
       * needs no column mass: a shortcut, which settles most blocks of the
       * diffusive terms */
      if (!(dev <= SUM_TOLERANCE * fabs(cs[mr])) && !(dev <= SUM_TOLERANCE * column_mass(blk, m))) return 1;
      sval[ks++] = cj * cs[mr] + (i == j ? 1 : 0);
      double *restrict lc = c->lastcol + bj * mr;
      for (int a = 0; a < mr; a++) {
        const double *restrict row = blk + (size_t)a * m;
        const double last = cj * row[mr];
        double *restrict out = rval + base + a * rowlen + (long)(j - lo) * mr;
        lc[a] = last;
        scaled_less(row, mr, cj, last, out);
        if (i == j) out[a] = (cj * row[a] + 1) - last;
      }
    }
    base += rowlen * mr;
  }
  return 0;
}

int sc_newton_sum_fill(SUNLinearSolver S, double gamma) {
  sum_solver *c = content(S);
  c->whole = c->mr < 1 || fill_sums(c, -gamma);
  if (c->whole && c->mr > 0 && c->updates == 0) drop_sums(c);
  c->updates++;
  if (!c->whole) return 0;
  if (!c->Af) {
    c->Af = sc_sparse_band_rows(c->it->ctx, c->nc, c->m, c->w);
    if (!c->Af) return -1;
    c->Lf = sc_sparse_klu(c->it->y, c->Af, c->it->ctx);
    if (!c->Lf) return -1;
  }
  sc_sparse_fill_rows(c->it, c->Af, -gamma, 1);
  return 0;
}
