/* Kurganov-Tadmor central-upwind operator, model.md section 5:
 *  1. minmod slopes, zero at the boundary cells;
 *  2. interface states phi-_{i+1/2} = phi_i + dz/2 s_i, phi+_{i+1/2} = phi_{i+1} - dz/2 s_{i+1}
 *     (all-n forms: divided by their sum; thesis form: phi_n = 1 - sum);
 *  3. local speed a = max(rho(J(phi-)), rho(J(phi+)));
 *  4. H = (g(phi+) + g(phi-))/2 - a/2 (phi+ - phi-);
 *  5. diffusive fluxes P from the cell states (each term in its own file);
 *  6. H = P = 0 at the base and the plate;
 *  7. dphi_i/dt = -(H_{i+1/2} - H_{i-1/2})/dz + (P_{i+1/2} - P_{i-1/2})/dz.
 * Steps 1-7 go block after block of at most SC_ZBLOCK cells, so that slopes
 * and face fluxes are kept for one block, not for the whole grid (a column of
 * 10^6 cells would otherwise hold three more arrays of its size); the same
 * expressions on the same values, so the result does not depend on the
 * block size (tests/test_invariants.c). */
#include "kt.h"

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "physics/diffusion.h"
#include "physics/expr.h"

static double minmod(double a, double b) {
  if (a > 0 && b > 0) return a < b ? a : b;
  if (a < 0 && b < 0) return a > b ? a : b;
  return 0;
}

static int add_timer(sc_operator *op, const char *name) {
  op->timer[op->ntimers] = (sc_term_timer){name, 0};
  return op->ntimers++;
}

int sc_operator_init(sc_operator *op, const sc_config *cfg) {
  memset(op, 0, sizeof *op);
  const int n = cfg->n;
  const int m = cfg->pressure == SC_PRESSURE_THESIS ? n - 1 : n;
  op->phys = (sc_physics){n, m, cfg->B, cfg->C, cfg->D, cfg->P0};
  op->names = cfg->names;
  op->nz = cfg->nz;
  op->nx = cfg->nx;
  op->dz = 1.0 / cfg->nz;
  op->dx = cfg->lx / cfg->nx;
  op->renormalise = m == n;
  op->velocity = cfg->velocity;
  op->t_shear = op->t_conv = op->t_diff0 = op->t_src0 = op->t_x = -1;
  const size_t nz = (size_t)cfg->nz, nx = (size_t)cfg->nx;
  op->phi = malloc(nx * nz * n * sizeof *op->phi);
  op->left = malloc(4 * (size_t)n * sizeof *op->left);
  if (!op->phi || !op->left) goto fail;
  op->right = op->left + n;
  op->gl = op->right + n;
  op->gr = op->gl + n;

  /* the terms this scene enables, and no others */
  if (cfg->shear_rate_B || cfg->D_law) { /* the face shear rates, for the factor or the law */
    op->gamma = calloc(nz + 1, sizeof *op->gamma);
    if (!op->gamma) goto fail;
    op->bscale_time = NAN;
  }
  if (cfg->shear_rate_B) {
    op->shear_rate = 1;
    op->B0 = cfg->B0;
    op->shear_factor = cfg->shear_factor;
    op->bscale = malloc((nz + 1) * sizeof *op->bscale);
    if (!op->bscale) goto fail;
    sc_operator_worst_bscale(op, cfg->bscale_max); /* defined before the first RHS fills it for its time */
    op->t_shear = add_timer(op, "shear_rate_B");
  }
  if (cfg->segregation == SC_SEGREGATION_ASYMMETRIC) {
    sc_asymmetric_init(&op->asymmetric, &op->phys, cfg->kappa, cfg->A_kappa, (int)cfg->local_speed);
    op->convective = sc_asymmetric_term(&op->asymmetric);
  } else {
    if (sc_pairwise_init(&op->pairwise, &op->phys, (int)cfg->local_speed)) goto fail;
    op->convective = sc_pairwise_term(&op->pairwise);
  }
  op->has_convective = 1;
  op->t_conv = add_timer(op, op->convective.name);
  if (cfg->D_law) {
    op->diffusion_law = (sc_diffusion_law){&op->phys, cfg->D_law, cfg->sizes, &op->time,
                                           cfg->velocity.kind != SC_VEL_NONE ? op->gamma : NULL, cfg->D_law_max};
    op->diffusive[op->ndiffusive++] = sc_diffusion_law_term(&op->diffusion_law);
  } else if (cfg->D > 0) {
    op->diffusive[op->ndiffusive++] = sc_diffusion_term(&op->phys);
  }
  if (cfg->pressure != SC_PRESSURE_OFF) {
    op->has_pressure = 1;
    op->pressure.partition = cfg->partition; /* kept by sc_pressure_init */
    op->pressure.sizes = cfg->sizes;
    op->pressure.partition_bound = cfg->partition_bound;
    op->diffusive[op->ndiffusive++] = sc_pressure_term(&op->pressure, cfg->pressure == SC_PRESSURE_THESIS);
  }
  if (sc_operator_set_zblock(op, SC_ZBLOCK)) goto fail;
  for (int k = 0; k < op->ndiffusive; k++) {
    const int t = add_timer(op, op->diffusive[k].name);
    if (k == 0) op->t_diff0 = t;
  }
  if (cfg->has_rates) {
    if (sc_rates_init(&op->rates, cfg, &op->phys)) goto fail;
    op->source[op->nsource++] = sc_rates_term(&op->rates);
  }
  for (int k = 0; k < op->nsource; k++) {
    const int t = add_timer(op, op->source[k].name);
    if (k == 0) op->t_src0 = t;
  }
  if (cfg->nx > 1 && cfg->velocity.kind != SC_VEL_NONE) {
    op->has_x = 1;
    op->ucell = malloc(nz * sizeof *op->ucell);
    /* three slope columns (nz x n) and two face-flux columns (nz x m) */
    op->xslope = malloc((3 * (size_t)nz * n + 2 * (size_t)nz * m) * sizeof *op->xslope);
    if (!op->ucell || !op->xslope) goto fail;
    op->xflux = op->xslope + 3 * (size_t)nz * n;
    op->t_x = add_timer(op, "x_transport");
  }
  return 0;
fail:
  sc_operator_free(op);
  return -1;
}

int sc_operator_set_zblock(sc_operator *op, int cells) {
  const int nz = op->nz, nx = op->nx, m = op->phys.m;
  /* whole columns, as many as fill `cells`, or blocks of `cells` of a longer column */
  op->zblock = nz < cells ? nz : cells;
  op->zcols = nz <= cells ? (nx < cells / nz ? nx : cells / nz) : 1;
  const size_t faces = (size_t)op->zcols * (size_t)(op->zblock + 1);
  free(op->slope);
  free(op->H);
  free(op->P);
  op->slope = malloc((size_t)(op->zblock + 1) * m * sizeof *op->slope);
  op->H = malloc(faces * m * sizeof *op->H);
  op->P = malloc(faces * m * sizeof *op->P);
  if (!op->slope || !op->H || !op->P) return -1;
  if (op->has_pressure) {
    sc_pressure_free(&op->pressure);
    if (sc_pressure_init(&op->pressure, &op->phys, op->zblock + 1)) return -1;
    op->pressure.bscale = op->bscale;
  }
  return 0;
}

void sc_operator_free(sc_operator *op) {
  sc_pairwise_free(&op->pairwise);
  sc_pressure_free(&op->pressure);
  sc_rates_free(&op->rates);
  free(op->phi);
  free(op->slope);
  free(op->H);
  free(op->P);
  free(op->left);
  free(op->jac_da);
  free(op->bscale);
  free(op->gamma);
  op->gamma = NULL;
  free(op->ucell);
  free(op->xslope);
  op->phi = op->slope = op->H = op->P = op->left = op->jac_da = op->bscale = op->ucell = op->xslope = NULL;
}

void sc_operator_terms(const sc_operator *op, char *buf, size_t len) {
  size_t used = 0;
  buf[0] = 0;
  for (int k = 0; k < op->ntimers && used < len; k++)
    used += (size_t)snprintf(buf + used, len - used, "%s%s", used ? "," : "", op->timer[k].name);
}

int sc_operator_time_shares(const sc_operator *op, const char **names, double *share, double *seconds_per_eval) {
  double total = 0;
  for (int k = 0; k < op->ntimers; k++) total += op->timer[k].seconds;
  for (int k = 0; k < op->ntimers; k++) {
    names[k] = op->timer[k].name;
    share[k] = total > 0 ? op->timer[k].seconds / total : 0;
  }
  *seconds_per_eval = op->timed_evals ? total / (double)op->timed_evals : 0;
  return op->ntimers;
}

static double clock_now(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* B0 + sqrt(|du/dz|) at the faces, du/dz analytic (tables: their own
 * differences; expressions: their central difference), or the factor's
 * expression at gamma_dot = |du/dz| */
void sc_operator_set_time(sc_operator *op, double t) {
  op->time = t;
  if (!op->gamma || op->bscale_time == t) return;
  if (op->velocity.kind != SC_VEL_NONE)
    for (int i = 1; i < op->nz; i++) op->gamma[i] = fabs(sc_velocity_dudz(&op->velocity, i * op->dz, t));
  op->bscale_time = t;
  if (!op->shear_rate) return;
  if (op->shear_factor) {
    op->bscale[0] = op->bscale[op->nz] = sc_expr_eval1(op->shear_factor, 0); /* boundary faces carry no flux */
    for (int i = 1; i < op->nz; i++) op->bscale[i] = sc_expr_eval1(op->shear_factor, op->gamma[i]);
  } else {
    op->bscale[0] = op->bscale[op->nz] = op->B0;
    for (int i = 1; i < op->nz; i++) op->bscale[i] = op->B0 + sqrt(op->gamma[i]);
  }
}

void sc_operator_worst_bscale(sc_operator *op, double smax) {
  if (!op->shear_rate) return;
  for (int i = 0; i <= op->nz; i++) op->bscale[i] = smax;
  op->bscale_time = NAN; /* the next evaluation computes its time's factors (and shear rates) again */
}

void sc_operator_full_state(const sc_operator *op, const double *y, double *phi) {
  const int n = op->phys.n, m = op->phys.m;
  const long cells = sc_operator_cells(op);
  for (long i = 0; i < cells; i++) {
    const double *yi = y + (size_t)i * m;
    double *p = phi + (size_t)i * n;
    double s = 0;
    for (int nu = 0; nu < m; nu++) {
      p[nu] = yi[nu];
      s += yi[nu];
    }
    if (m < n) p[n - 1] = 1 - s;
  }
}

/* Completes a reconstructed state of the m evolved species to all n. */
static void complete_state(const sc_operator *op, double *phi) {
  const int n = op->phys.n, m = op->phys.m;
  double s = 0;
  for (int nu = 0; nu < m; nu++) s += phi[nu];
  if (m < n) {
    phi[n - 1] = 1 - s;
  } else if (op->renormalise) {
    const double inv = 1 / s;
    for (int nu = 0; nu < n; nu++) phi[nu] *= inv;
  }
}

static int fail(sc_operator *op, const char *msg) {
  if (op->failed != 1) {
    op->failed = 1;
    snprintf(op->failure, sizeof op->failure, "%s", msg);
  }
  return -1;
}

/* z-fluxes H of the faces f = i0 + 1 .. i1 of one column (cell states phi,
 * nz x n), into H[(f - i0)*m + nu]; the base and plate faces (f = 0, nz)
 * carry none. Face i0 is the previous block's (or the base). */
static int convective_fluxes(sc_operator *op, const double *phi, int i0, int i1, double *H) {
  const int n = op->phys.n, m = op->phys.m, nz = op->nz;
  const double dz = op->dz, idz = 1 / dz;
  const int end = i1 < nz ? i1 : nz - 1; /* the last interior face: i + 1 */
  /* 1. slopes of cells i0 .. end into slope[(i - i0)*m + nu], zero at the boundary cells */
  double *const slope = op->slope;
  for (int i = i0; i <= end; i++) {
    double *si = slope + (size_t)(i - i0) * m;
    if (i == 0 || i == nz - 1) {
      for (int nu = 0; nu < m; nu++) si[nu] = 0;
      continue;
    }
    for (int nu = 0; nu < m; nu++) {
      const double c = phi[(size_t)i * n + nu];
      si[nu] = minmod((phi[(size_t)(i + 1) * n + nu] - c) * idz, (c - phi[(size_t)(i - 1) * n + nu]) * idz);
    }
  }
  /* 2.-4. interior interfaces */
  double *L = op->left, *R = op->right;
  if (i0 == 0)
    for (int nu = 0; nu < m; nu++) H[nu] = 0;
  if (i1 == nz)
    for (int nu = 0; nu < m; nu++) H[(size_t)(nz - i0) * m + nu] = 0;
  for (int i = i0; i < end; i++) {
    const double *pl = phi + (size_t)i * n, *pr = pl + n, *sl = slope + (size_t)(i - i0) * m, *sr = sl + m;
    for (int nu = 0; nu < m; nu++) {
      L[nu] = pl[nu] + dz / 2 * sl[nu];
      R[nu] = pr[nu] - dz / 2 * sr[nu];
    }
    complete_state(op, L);
    complete_state(op, R);
    const double al = op->convective.flux_speed(op->convective.self, L, op->gl);
    const double ar = op->convective.flux_speed(op->convective.self, R, op->gr);
    if (!(al >= 0) || !(ar >= 0)) return fail(op, "the local speed could not be computed (LAPACK dgeev failed, or its module segcrush_lapack.so could not be loaded)");
    double a = al > ar ? al : ar;
    double *h = H + (size_t)(i + 1 - i0) * m;
    if (op->shear_rate) {
      /* g and its speed are linear in B: both scale by the face's factor */
      const double s = op->bscale[i + 1];
      a *= s;
      for (int nu = 0; nu < m; nu++) h[nu] = s * (op->gr[nu] + op->gl[nu]) / 2 - a / 2 * (R[nu] - L[nu]);
    } else {
      for (int nu = 0; nu < m; nu++) h[nu] = (op->gr[nu] + op->gl[nu]) / 2 - a / 2 * (R[nu] - L[nu]);
    }
  }
  return 0;
}

/* x-slopes of column j (all nz cells): periodic minmod against the columns
 * either side. phi columns are contiguous (nz x n each). */
static void x_slopes(const sc_operator *op, int j, double *slope) {
  const int n = op->phys.n, nz = op->nz, nx = op->nx;
  const double idx = 1 / op->dx;
  const size_t col = (size_t)nz * n;
  const int jm = j == 0 ? nx - 1 : j - 1, jp = j == nx - 1 ? 0 : j + 1;
  const double *pc = op->phi + j * col, *pm = op->phi + jm * col, *pp = op->phi + jp * col;
  for (size_t k = 0; k < col; k++) {
    const double c = pc[k];
    slope[k] = minmod((pp[k] - c) * idx, (c - pm[k]) * idx);
  }
}

/* x-fluxes F (nz x m) through the face between columns j and jp, from their
 * slopes sj, sp: interface states renormalised in the all-n forms, flux
 * phi u with local speed |u|. */
static void x_face(sc_operator *op, int j, int jp, const double *sj, const double *sp, double *F) {
  const int n = op->phys.n, m = op->phys.m, nz = op->nz;
  const double dx = op->dx;
  const size_t col = (size_t)nz * n;
  const double *pj = op->phi + j * col, *pp = op->phi + jp * col;
  double *L = op->left, *R = op->right;
  for (int i = 0; i < nz; i++) {
    const double u = op->ucell[i], au = fabs(u);
    const size_t c = (size_t)i * n;
    for (int nu = 0; nu < n; nu++) {
      L[nu] = pj[c + nu] + dx / 2 * sj[c + nu];
      R[nu] = pp[c + nu] - dx / 2 * sp[c + nu];
    }
    complete_state(op, L);
    complete_state(op, R);
    double *f = F + (size_t)i * m;
    for (int nu = 0; nu < m; nu++) f[nu] = u * (R[nu] + L[nu]) / 2 - au / 2 * (R[nu] - L[nu]);
  }
}

/* x-transport (model.md section 5, 2D): periodic minmod slopes in x,
 * subtracts (F_{j+1/2} - F_{j-1/2})/dx from ydot. Column after column, so
 * that memory is read in order (the state is column-major): three slope
 * columns (column 0's kept for the wrap-around face) and two face-flux
 * columns in flight. Every value is computed by the same expressions as the
 * row-by-row sweep it replaces, so the result is the same bits. */
static void x_transport(sc_operator *op, double t, double *ydot) {
  const int n = op->phys.n, m = op->phys.m, nz = op->nz, nx = op->nx;
  const double idx = 1 / op->dx;
  const size_t scol = (size_t)nz * n, ycol = (size_t)nz * m;
  for (int i = 0; i < nz; i++) op->ucell[i] = sc_velocity_u(&op->velocity, (i + 0.5) * op->dz, t);
  double *s0 = op->xslope, *sb = s0 + scol, *sc = sb + scol;
  double *fprev = op->xflux, *fcur = fprev + ycol;
  x_slopes(op, 0, s0);
  x_slopes(op, nx - 1, sc);
  x_face(op, nx - 1, 0, sc, s0, fprev); /* face -1/2 = face nx - 1/2 */
  double *cur = s0;
  for (int j = 0; j < nx; j++) {
    const int jp = j == nx - 1 ? 0 : j + 1;
    double *next = s0;
    if (jp != 0) {
      next = cur == sb ? sc : sb;
      x_slopes(op, jp, next);
    }
    x_face(op, j, jp, cur, next, fcur);
    double *yd = ydot + j * ycol;
    for (size_t k = 0; k < ycol; k++) yd[k] -= (fcur[k] - fprev[k]) * idx;
    double *tmp = fprev;
    fprev = fcur;
    fcur = tmp;
    cur = next;
  }
}

static void stop_timer(sc_operator *op, int timed, int which, double *t0) {
  if (!timed || which < 0) return;
  const double t1 = clock_now();
  op->timer[which].seconds += t1 - *t0;
  *t0 = t1;
}

/* Steps 1-7 for the z-direction over one block: cells i0 .. i1 - 1 of columns
 * j0 .. j1 - 1 (whole columns, i0 = 0 and i1 = nz, when several columns
 * share a block). The face fluxes go into op->H and op->P, zblock + 1 faces
 * per column; a column longer than a block is swept block after block, its
 * face i0 carried over from the block below in slot 0. */
static int z_block(sc_operator *op, int j0, int j1, int i0, int i1, int conv, int diff, double *ydot, int timed,
                   double *t0) {
  const int n = op->phys.n, m = op->phys.m, nz = op->nz;
  const double idz = 1 / op->dz;
  const size_t hcol = (size_t)(op->zblock + 1) * m, cells = (size_t)(i1 - i0);
  if (conv) {
    for (int j = j0; j < j1; j++)
      if (convective_fluxes(op, op->phi + (size_t)j * nz * n, i0, i1, op->H + (size_t)(j - j0) * hcol)) return -1;
    stop_timer(op, timed, op->t_conv, t0);
  }
  if (diff) {
    if (i0 == 0) memset(op->P, 0, (size_t)(j1 - j0) * hcol * sizeof *op->P);
    else memset(op->P + m, 0, cells * m * sizeof *op->P); /* slot 0: face i0, carried */
    for (int k = 0; k < op->ndiffusive; k++) {
      for (int j = j0; j < j1; j++)
        op->diffusive[k].add_flux(op->diffusive[k].self, i0, i1, nz, op->dz, op->phi + (size_t)j * nz * n,
                                  op->P + (size_t)(j - j0) * hcol);
      stop_timer(op, timed, op->t_diff0 + k, t0);
    }
  }
  /* 7., face fluxes lo = (i - i0)*m + nu below cell i and hi = lo + m above it */
  const size_t len = cells * m;
  for (int j = j0; j < j1; j++) {
    const double *H = op->H + (size_t)(j - j0) * hcol, *P = op->P + (size_t)(j - j0) * hcol;
    double *yd = ydot + ((size_t)j * nz + (size_t)i0) * m;
    if (conv && diff)
      for (size_t lo = 0; lo < len; lo++) {
        double r = 0;
        r -= (H[lo + m] - H[lo]) * idz;
        r += (P[lo + m] - P[lo]) * idz;
        yd[lo] = r;
      }
    else if (conv)
      for (size_t lo = 0; lo < len; lo++) {
        double r = 0;
        r -= (H[lo + m] - H[lo]) * idz;
        yd[lo] = r;
      }
    else if (diff)
      for (size_t lo = 0; lo < len; lo++) {
        double r = 0;
        r += (P[lo + m] - P[lo]) * idz;
        yd[lo] = r;
      }
    else
      memset(yd, 0, len * sizeof *yd);
  }
  if (i1 < nz) { /* face i1 is the next block's face i0 */
    if (conv) memcpy(op->H, op->H + cells * m, (size_t)m * sizeof *op->H);
    if (diff) memcpy(op->P, op->P + cells * m, (size_t)m * sizeof *op->P);
  }
  stop_timer(op, timed, conv ? op->t_conv : op->t_diff0, t0); /* step 7 */
  return 0;
}

/* Whether every x[k] is finite, from the bits: a double's exponent field
 * is all ones exactly for inf and NaN, and then adding one to it carries
 * into the sign bit. An OR over the array, which gcc vectorises, where
 * isfinite element by element is a branch each. */
static int all_finite(const double *x, size_t len) {
  const uint64_t exponent = 0x7ffULL << 52, one = 1ULL << 52;
  uint64_t carry = 0;
  for (size_t k = 0; k < len; k++) {
    uint64_t bits;
    memcpy(&bits, x + k, sizeof bits);
    carry |= (bits & exponent) + one;
  }
  return !(carry >> 63);
}

int sc_operator_rhs(sc_operator *op, double t, const double *y, double *ydot, int parts) {
  const int n = op->phys.n, m = op->phys.m, nz = op->nz, nx = op->nx;
  const size_t size = (size_t)sc_operator_size(op);
  const int timed = op->rhs_evals++ % SC_TIMING_STRIDE == 0;
  double t0 = timed ? clock_now() : 0;
  if (timed) op->timed_evals++;
  sc_operator_full_state(op, y, op->phi);
  const int conv = (parts & SC_PART_EXPLICIT) && op->has_convective;
  const int diff = (parts & SC_PART_IMPLICIT) && op->ndiffusive > 0;
  if (conv || diff) {
    sc_operator_set_time(op, t);
    stop_timer(op, timed, op->t_shear, &t0);
  }
  for (int j0 = 0; j0 < nx; j0 += op->zcols) {
    const int j1 = j0 + op->zcols < nx ? j0 + op->zcols : nx;
    for (int i0 = 0; i0 < nz; i0 += op->zblock)
      if (z_block(op, j0, j1, i0, i0 + op->zblock < nz ? i0 + op->zblock : nz, conv, diff, ydot, timed, &t0)) return -1;
  }
  if (parts & SC_PART_EXPLICIT) {
    for (int k = 0; k < op->nsource; k++) {
      for (int j = 0; j < nx; j++)
        op->source[k].add(op->source[k].self, t, nz, op->phi + (size_t)j * nz * n, ydot + (size_t)j * nz * m);
      stop_timer(op, timed, op->t_src0 + k, &t0);
    }
    if (op->has_x && !(parts & SC_PART_NO_X)) {
      x_transport(op, t, ydot);
      stop_timer(op, timed, op->t_x, &t0);
    }
  }
  if (op->hook) op->hook(op->hook_data, t, parts & SC_PART_ALL, ydot, (int)sc_operator_cells(op), m);
  if (all_finite(ydot, size)) return 0;
  for (size_t k = 0; k < size; k++)
    if (!isfinite(ydot[k])) {
      char msg[240], where[64] = "";
      const size_t cell = k / m, i = cell % (size_t)nz;
      if (nx > 1) snprintf(where, sizeof where, " of column %zu (x = %.6g)", cell / nz, ((double)(cell / nz) + 0.5) * op->dx);
      snprintf(msg, sizeof msg, "non-finite dphi/dt%s at t = %.17g in cell %zu (z = %.6g)%s, species %s",
               (parts & SC_PART_ALL) == SC_PART_IMPLICIT ? " (implicit part, in a Newton iteration)" : "", t, i,
               ((double)i + 0.5) * op->dz, where, op->names[k % m]);
      if ((parts & SC_PART_ALL) == SC_PART_IMPLICIT) {
        /* recoverable: remember the last one, for the message if it persists */
        snprintf(op->failure, sizeof op->failure, "%s", msg);
        op->failed = 2;
        return 1;
      }
      return fail(op, msg);
    }
  return 0;
}

static void column_jacobian(const sc_operator *op, int w, double *blocks);

int sc_operator_implicit_jacobian(sc_operator *op, double t, const double *y, int w, double *blocks) {
  const int m = op->phys.m, nz = op->nz, width = 2 * w + 1;
  const size_t mm = (size_t)m * m, nface = (size_t)(nz - 1) * mm;
  if (!op->jac_da) {
    /* the faces' da, then db, then one block of zeros that the memset below
     * leaves alone: the missing face beyond either end of the column */
    op->jac_da = calloc(2 * nface + mm, sizeof *op->jac_da);
    if (!op->jac_da) return -1;
    op->jac_db = op->jac_da + nface;
  }
  sc_operator_full_state(op, y, op->phi);
  sc_operator_set_time(op, t);
  for (int j = 0; j < op->nx; j++) {
    /* column j: its cells' blocks follow those of the columns before it */
    double *const cblocks = blocks + (size_t)j * nz * width * mm;
    memset(op->jac_da, 0, 2 * nface * sizeof *op->jac_da);
    for (int k = 0; k < op->ndiffusive; k++)
      op->diffusive[k].add_flux_jacobian(op->diffusive[k].self, nz, op->dz, op->phi + (size_t)j * nz * op->phys.n,
                                         op->jac_da, op->jac_db);
    column_jacobian(op, w, cblocks);
  }
  return 0;
}

/* ydot_i = (P_{i+1/2} - P_{i-1/2}) / dz; face i+1/2 has index i. Every
 * block of every cell is written (the three of the faces assigned, any
 * farther ones zeroed), so the array need not be cleared first (1 % of an
 * imex run's instructions); the arithmetic is that of accumulating into
 * zeros, so the values are the same bits as before. */
static void column_jacobian(const sc_operator *op, int w, double *blocks) {
  const int m = op->phys.m, nz = op->nz, width = 2 * w + 1;
  const size_t mm = (size_t)m * m;
  const double idz = 1 / op->dz;
  for (int i = 0; i < nz; i++) {
    double *const cell = blocks + (size_t)i * width * mm;
    double *restrict lower = cell + (size_t)(w - 1) * mm;
    double *restrict diag = lower + mm, *restrict upper = diag + mm;
    if (w > 1) {
      memset(cell, 0, (size_t)(w - 1) * mm * sizeof *cell);
      memset(upper + mm, 0, (size_t)(w - 1) * mm * sizeof *cell);
    }
    /* the faces above (i + 1/2) and below (i - 1/2); beyond an end of the
     * column the block of zeros after the faces, which gives the bits of
     * the terms left out (x - 0 * idz is x, 0 * idz and 0 - 0 * idz are
     * +0), so one loop without a test serves every cell. Two entries a
     * pass, which gcc vectorises under the cost model CMakeLists.txt sets
     * for this file (it left the loop by single entries scalar). */
    const double *restrict zero = op->jac_db + (size_t)(nz - 1) * mm;
    const double *restrict da = i + 1 < nz ? op->jac_da + (size_t)i * mm : zero;
    const double *restrict db = i + 1 < nz ? op->jac_db + (size_t)i * mm : zero;
    const double *restrict da0 = i > 0 ? op->jac_da + (size_t)(i - 1) * mm : zero;
    const double *restrict db0 = i > 0 ? op->jac_db + (size_t)(i - 1) * mm : zero;
    size_t e = 0;
    for (; e + 2 <= mm; e += 2) {
      diag[e] = da[e] * idz - db0[e] * idz;
      diag[e + 1] = da[e + 1] * idz - db0[e + 1] * idz;
      upper[e] = db[e] * idz;
      upper[e + 1] = db[e + 1] * idz;
      lower[e] = 0 - da0[e] * idz;
      lower[e + 1] = 0 - da0[e + 1] * idz;
    }
    for (; e < mm; e++) {
      diag[e] = da[e] * idz - db0[e] * idz;
      upper[e] = db[e] * idz;
      lower[e] = 0 - da0[e] * idz;
    }
  }
}

double sc_operator_diffusive_step(sc_operator *op, const double *y) {
  const int nz = op->nz, n = op->phys.n;
  sc_operator_full_state(op, y, op->phi);
  double K = 0;
  for (int j = 0; j < op->nx; j++) {
    double Kj = 0;
    for (int k = 0; k < op->ndiffusive; k++)
      Kj += op->diffusive[k].max_diffusivity(op->diffusive[k].self, nz, op->dz, op->phi + (size_t)j * nz * n);
    if (Kj > K) K = Kj;
  }
  return K > 0 ? op->dz * op->dz / (2 * K) : HUGE_VAL;
}

void sc_operator_explicit_limits(sc_operator *op, const double *y, double *diffusion, double *convection) {
  *diffusion = sc_operator_diffusive_step(op, y);
  *convection = sc_operator_convective_step(op, y) / 2;
}

double sc_operator_convective_step_bound(const sc_operator *op, double smax) {
  if (!op->has_convective) return HUGE_VAL;
  const double a = op->convective.speed_bound(op->convective.self);
  const double rate = smax * a / op->dz + (op->has_x ? sc_velocity_max_speed(&op->velocity) / op->dx : 0);
  return rate > 0 ? 1 / rate : HUGE_VAL;
}

double sc_operator_explicit_bound(const sc_operator *op, double smax, double *diffusion, double *convection) {
  double K = 0;
  for (int k = 0; k < op->ndiffusive; k++) K += op->diffusive[k].diffusivity_bound(op->diffusive[k].self, op->nz, op->dz, smax);
  *diffusion = K > 0 ? op->dz * op->dz / (2 * K) : HUGE_VAL;
  *convection = sc_operator_convective_step_bound(op, smax) / 2;
  return 1 / (1 / *diffusion + 1 / *convection);
}

double sc_operator_convective_step(sc_operator *op, const double *y) {
  const int n = op->phys.n;
  if (!op->has_convective) return HUGE_VAL;
  sc_operator_full_state(op, y, op->phi);
  double a = 0, smax = 1;
  if (op->shear_rate) { /* the largest factor over the interior faces */
    smax = op->bscale[1];
    for (int i = 2; i < op->nz; i++) smax = fmax(smax, op->bscale[i]);
  }
  for (long i = 0; i < sc_operator_cells(op); i++) {
    memcpy(op->left, op->phi + (size_t)i * n, (size_t)n * sizeof *op->left);
    const double ai = op->convective.flux_speed(op->convective.self, op->left, op->gl);
    if (!(ai >= 0)) return NAN; /* LAPACK failed or the state is not finite */
    if (ai > a) a = ai;
  }
  const double rate = smax * a / op->dz + (op->has_x ? sc_velocity_max_speed(&op->velocity) / op->dx : 0);
  return rate > 0 ? 1 / rate : HUGE_VAL;
}
