/* The semi-discrete Kurganov-Tadmor operator of model.md section 5: the ODE
 * right-hand side dphi/dt = R(t, phi) that the integrators advance.
 *
 * It sums the terms the scene enables, in three kinds (physics/terms.h):
 * one convective z-term (explicit), diffusive z-terms (implicit part in
 * IMEX), and source terms (explicit). x-transport of a 2D grid is a further
 * explicit sweep over rows of cells that adds its flux differences to ydot,
 * beside the z-operator, not inside it. */
#ifndef SC_KT_H
#define SC_KT_H

#include "physics/pressure.h"
#include "physics/rates.h"
#include "physics/segregation.h"
#include "physics/terms.h"
#include "scene/scene.h"
#include "segcrush/segcrush.h"

enum { SC_PART_EXPLICIT = SC_RHS_EXPLICIT, SC_PART_IMPLICIT = SC_RHS_IMPLICIT, SC_PART_ALL = SC_RHS_FULL };

#define SC_MAX_TERMS 8

typedef struct sc_operator {
  sc_physics phys;
  char *const *names; /* species names, for messages */
  int nz;
  double dz;
  int renormalise; /* all-n forms: interface states divided by their sum */
  sc_pairwise pairwise;
  sc_pressure pressure;
  sc_rates rates;
  int has_convective;
  sc_convective_term convective;
  int ndiffusive;
  sc_diffusive_term diffusive[SC_MAX_TERMS];
  int nsource;
  sc_source_term source[SC_MAX_TERMS];
  /* workspace */
  double *phi;    /* nz x n full cell states */
  double *slope;  /* nz x m */
  double *H, *P;  /* (nz+1) x m interface fluxes */
  double *left, *right, *gl, *gr; /* n each */
  double *jac_da, *jac_db;        /* (nz-1) x m x m, interface flux derivatives */
  long rhs_evals;
  sc_rhs_hook hook;
  void *hook_data;
  /* first failure seen inside the RHS */
  int failed; /* 1: fatal failure recorded; 2: the last recoverable one */
  char failure[256];
} sc_operator;

/* Builds the operator with exactly the terms the scene enables. 0 or -1. */
int sc_operator_init(sc_operator *op, const sc_config *cfg);
void sc_operator_free(sc_operator *op);
/* The number of evolved unknowns per cell (m) and in all (nz * m). */
static inline int sc_operator_m(const sc_operator *op) { return op->phys.m; }
static inline long sc_operator_size(const sc_operator *op) { return (long)op->nz * op->phys.m; }

/* ydot = the parts of R(t, y) selected by `parts`. y and ydot are cell-major
 * (y[i*m + nu]). Returns 0; -1 with op->failure set (non-finite value,
 * LAPACK failure); or 1 (recoverable) for a non-finite implicit part alone,
 * which a Newton iterate outside the physical states can produce and a
 * smaller step can cure. */
int sc_operator_rhs(sc_operator *op, double t, const double *y, double *ydot, int parts);

/* d(implicit part)/dy as banded blocks of half-width w >= 1 (cells i and j
 * with |i - j| <= w): blocks[((i*(2w+1)) + (j - i + w)) * m*m + r*m + c] =
 * d ydot[i*m + r] / d y[j*m + c]. Blocks outside the implicit stencil are
 * zero. Returns 0, or -1 on memory failure. */
int sc_operator_implicit_jacobian(sc_operator *op, double t, const double *y, int w, double *blocks);

/* Explicit stability limits for Heun (SSP-RK2) at the state y: diffusion
 * dz^2 / (2 K) with K the largest effective diffusivity, convection
 * dz / (2 a) with a the largest local speed at the cell states (CFL 1/2 of
 * the second-order central-upwind scheme). Either is HUGE_VAL when its terms
 * are absent. */
void sc_operator_explicit_limits(sc_operator *op, const double *y, double *diffusion, double *convection);
/* dz / a_max at the cell states of y: the convective step at CFL number 1
 * (HUGE_VAL without a convective term). */
double sc_operator_convective_step(sc_operator *op, const double *y);

/* Full cell states of all n species from the evolved ones. */
void sc_operator_full_state(const sc_operator *op, const double *y, double *phi);

/* Writes the names of the active terms, comma-separated, into buf. */
void sc_operator_terms(const sc_operator *op, char *buf, size_t len);

#endif
