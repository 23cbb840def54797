/* Kurganov-Tadmor central-upwind operator, model.md section 5:
 *  1. minmod slopes, zero at the boundary cells;
 *  2. interface states phi-_{i+1/2} = phi_i + dz/2 s_i, phi+_{i+1/2} = phi_{i+1} - dz/2 s_{i+1}
 *     (all-n forms: divided by their sum; thesis form: phi_n = 1 - sum);
 *  3. local speed a = max(rho(J(phi-)), rho(J(phi+)));
 *  4. H = (g(phi+) + g(phi-))/2 - a/2 (phi+ - phi-);
 *  5. diffusive fluxes P from the cell states (each term in its own file);
 *  6. H = P = 0 at the base and the plate;
 *  7. dphi_i/dt = -(H_{i+1/2} - H_{i-1/2})/dz + (P_{i+1/2} - P_{i-1/2})/dz. */
#include "kt.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "physics/diffusion.h"

static double minmod(double a, double b) {
  if (a > 0 && b > 0) return a < b ? a : b;
  if (a < 0 && b < 0) return a > b ? a : b;
  return 0;
}

int sc_operator_init(sc_operator *op, const sc_config *cfg) {
  memset(op, 0, sizeof *op);
  const int n = cfg->n;
  const int m = cfg->pressure == SC_PRESSURE_THESIS ? n - 1 : n;
  op->phys = (sc_physics){n, m, cfg->B, cfg->C, cfg->D, cfg->P0};
  op->names = cfg->names;
  op->nz = cfg->nz;
  op->dz = 1.0 / cfg->nz;
  op->renormalise = m == n;
  const size_t nz = (size_t)cfg->nz;
  op->phi = malloc(nz * n * sizeof *op->phi);
  op->slope = malloc(nz * m * sizeof *op->slope);
  op->H = malloc((nz + 1) * m * sizeof *op->H);
  op->P = malloc((nz + 1) * m * sizeof *op->P);
  op->left = malloc(4 * (size_t)n * sizeof *op->left);
  if (!op->phi || !op->slope || !op->H || !op->P || !op->left) goto fail;
  op->right = op->left + n;
  op->gl = op->right + n;
  op->gr = op->gl + n;

  /* the terms this scene enables, and no others */
  if (sc_pairwise_init(&op->pairwise, &op->phys, (int)cfg->local_speed)) goto fail;
  op->convective = sc_pairwise_term(&op->pairwise);
  op->has_convective = 1;
  if (cfg->D > 0) op->diffusive[op->ndiffusive++] = sc_diffusion_term(&op->phys);
  if (cfg->pressure != SC_PRESSURE_OFF) {
    if (sc_pressure_init(&op->pressure, &op->phys, cfg->nz)) goto fail;
    op->diffusive[op->ndiffusive++] = sc_pressure_term(&op->pressure, cfg->pressure == SC_PRESSURE_THESIS);
  }
  if (cfg->has_rates) {
    if (sc_rates_init(&op->rates, cfg, &op->phys)) goto fail;
    op->source[op->nsource++] = sc_rates_term(&op->rates);
  }
  return 0;
fail:
  sc_operator_free(op);
  return -1;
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
  op->phi = op->slope = op->H = op->P = op->left = op->jac_da = NULL;
}

void sc_operator_terms(const sc_operator *op, char *buf, size_t len) {
  size_t used = 0;
  buf[0] = 0;
  if (op->has_convective) used += (size_t)snprintf(buf, len, "%s", op->convective.name);
  for (int k = 0; k < op->ndiffusive && used < len; k++)
    used += (size_t)snprintf(buf + used, len - used, "%s%s", used ? "," : "", op->diffusive[k].name);
  for (int k = 0; k < op->nsource && used < len; k++)
    used += (size_t)snprintf(buf + used, len - used, "%s%s", used ? "," : "", op->source[k].name);
}

void sc_operator_full_state(const sc_operator *op, const double *y, double *phi) {
  const int n = op->phys.n, m = op->phys.m;
  for (int i = 0; i < op->nz; i++) {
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

static int convective_fluxes(sc_operator *op) {
  const int n = op->phys.n, m = op->phys.m, nz = op->nz;
  const double dz = op->dz, idz = 1 / dz;
  const double *phi = op->phi;
  /* 1. slopes */
  for (int nu = 0; nu < m; nu++) {
    op->slope[nu] = 0;
    op->slope[(size_t)(nz - 1) * m + nu] = 0;
  }
  for (int i = 1; i + 1 < nz; i++)
    for (int nu = 0; nu < m; nu++) {
      const double c = phi[(size_t)i * n + nu];
      op->slope[(size_t)i * m + nu] = minmod((phi[(size_t)(i + 1) * n + nu] - c) * idz,
                                             (c - phi[(size_t)(i - 1) * n + nu]) * idz);
    }
  /* 2.-4. interior interfaces */
  double *L = op->left, *R = op->right;
  for (int nu = 0; nu < m; nu++) op->H[nu] = op->H[(size_t)nz * m + nu] = 0;
  for (int i = 0; i + 1 < nz; i++) {
    for (int nu = 0; nu < m; nu++) {
      L[nu] = phi[(size_t)i * n + nu] + dz / 2 * op->slope[(size_t)i * m + nu];
      R[nu] = phi[(size_t)(i + 1) * n + nu] - dz / 2 * op->slope[(size_t)(i + 1) * m + nu];
    }
    complete_state(op, L);
    complete_state(op, R);
    const double al = op->convective.flux_speed(op->convective.self, L, op->gl);
    const double ar = op->convective.flux_speed(op->convective.self, R, op->gr);
    if (!(al >= 0) || !(ar >= 0)) return fail(op, "the local speed could not be computed (LAPACK dgeev failed)");
    const double a = al > ar ? al : ar;
    double *h = op->H + (size_t)(i + 1) * m;
    for (int nu = 0; nu < m; nu++) h[nu] = (op->gr[nu] + op->gl[nu]) / 2 - a / 2 * (R[nu] - L[nu]);
  }
  return 0;
}

int sc_operator_rhs(sc_operator *op, double t, const double *y, double *ydot, int parts) {
  const int m = op->phys.m, nz = op->nz;
  const double idz = 1 / op->dz;
  const size_t size = (size_t)nz * m;
  op->rhs_evals++;
  sc_operator_full_state(op, y, op->phi);
  const int conv = (parts & SC_PART_EXPLICIT) && op->has_convective;
  const int diff = (parts & SC_PART_IMPLICIT) && op->ndiffusive > 0;
  if (conv && convective_fluxes(op)) return -1;
  if (diff) {
    memset(op->P, 0, (size_t)(nz + 1) * m * sizeof *op->P);
    for (int k = 0; k < op->ndiffusive; k++)
      op->diffusive[k].add_flux(op->diffusive[k].self, nz, op->dz, op->phi, op->P);
  }
  for (int i = 0; i < nz; i++)
    for (int nu = 0; nu < m; nu++) {
      const size_t lo = (size_t)i * m + nu, hi = lo + m;
      double r = 0;
      if (conv) r -= (op->H[hi] - op->H[lo]) * idz;
      if (diff) r += (op->P[hi] - op->P[lo]) * idz;
      ydot[lo] = r;
    }
  if (parts & SC_PART_EXPLICIT)
    for (int k = 0; k < op->nsource; k++) op->source[k].add(op->source[k].self, t, nz, op->phi, ydot);
  if (op->hook) op->hook(op->hook_data, t, parts, ydot, nz, m);
  for (size_t k = 0; k < size; k++)
    if (!isfinite(ydot[k])) {
      char msg[200];
      snprintf(msg, sizeof msg, "non-finite dphi/dt%s at t = %.17g in cell %zu (z = %.6g), species %s",
               parts == SC_PART_IMPLICIT ? " (implicit part, in a Newton iteration)" : "", t, k / m,
               ((double)(k / m) + 0.5) * op->dz, op->names[k % m]);
      if (parts == SC_PART_IMPLICIT) {
        /* recoverable: remember the last one, for the message if it persists */
        snprintf(op->failure, sizeof op->failure, "%s", msg);
        op->failed = 2;
        return 1;
      }
      return fail(op, msg);
    }
  return 0;
}

int sc_operator_implicit_jacobian(sc_operator *op, double t, const double *y, int w, double *blocks) {
  const int m = op->phys.m, nz = op->nz, width = 2 * w + 1;
  const size_t mm = (size_t)m * m, nface = (size_t)(nz - 1) * mm;
  (void)t;
  if (!op->jac_da) {
    op->jac_da = malloc(2 * nface * sizeof *op->jac_da);
    if (!op->jac_da) return -1;
    op->jac_db = op->jac_da + nface;
  }
  memset(op->jac_da, 0, 2 * nface * sizeof *op->jac_da);
  memset(blocks, 0, (size_t)nz * width * mm * sizeof *blocks);
  sc_operator_full_state(op, y, op->phi);
  for (int k = 0; k < op->ndiffusive; k++)
    op->diffusive[k].add_flux_jacobian(op->diffusive[k].self, nz, op->dz, op->phi, op->jac_da, op->jac_db);
  /* ydot_i = (P_{i+1/2} - P_{i-1/2}) / dz; face i+1/2 has index i */
  const double idz = 1 / op->dz;
  for (int i = 0; i < nz; i++) {
    double *lower = blocks + ((size_t)i * width + (size_t)(w - 1)) * mm;
    double *diag = lower + mm, *upper = diag + mm;
    if (i + 1 < nz) {
      const double *da = op->jac_da + (size_t)i * mm, *db = op->jac_db + (size_t)i * mm;
      for (size_t e = 0; e < mm; e++) {
        diag[e] += da[e] * idz;
        upper[e] += db[e] * idz;
      }
    }
    if (i > 0) {
      const double *da = op->jac_da + (size_t)(i - 1) * mm, *db = op->jac_db + (size_t)(i - 1) * mm;
      for (size_t e = 0; e < mm; e++) {
        diag[e] -= db[e] * idz;
        lower[e] -= da[e] * idz;
      }
    }
  }
  return 0;
}

void sc_operator_explicit_limits(sc_operator *op, const double *y, double *diffusion, double *convection) {
  const int nz = op->nz;
  sc_operator_full_state(op, y, op->phi);
  double K = 0;
  for (int k = 0; k < op->ndiffusive; k++)
    K += op->diffusive[k].max_diffusivity(op->diffusive[k].self, nz, op->dz, op->phi);
  *diffusion = K > 0 ? op->dz * op->dz / (2 * K) : HUGE_VAL;
  *convection = sc_operator_convective_step(op, y) / 2;
}

double sc_operator_convective_step(sc_operator *op, const double *y) {
  const int n = op->phys.n, nz = op->nz;
  if (!op->has_convective) return HUGE_VAL;
  sc_operator_full_state(op, y, op->phi);
  double a = 0;
  for (int i = 0; i < nz; i++) {
    memcpy(op->left, op->phi + (size_t)i * n, (size_t)n * sizeof *op->left);
    const double ai = op->convective.flux_speed(op->convective.self, op->left, op->gl);
    if (!(ai >= 0)) return NAN; /* LAPACK failed or the state is not finite */
    if (ai > a) a = ai;
  }
  return a > 0 ? op->dz / a : HUGE_VAL;
}
