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

#include "config/config.h"
#include "physics/asymmetric.h"
#include "physics/diffusion.h"
#include "physics/pressure.h"
#include "physics/rates.h"
#include "physics/segregation.h"
#include "physics/terms.h"
#include "physics/velocity.h"
#include "segcrush/segcrush.h"

/* SC_PART_NO_X leaves the x-transport out of an explicit evaluation (the
 * bdf Newton matrix is built from the z-operator alone). */
enum { SC_PART_EXPLICIT = SC_RHS_EXPLICIT, SC_PART_IMPLICIT = SC_RHS_IMPLICIT, SC_PART_ALL = SC_RHS_FULL, SC_PART_NO_X = 8 };

#define SC_MAX_TERMS 8
/* Cells per block of the z-sweep: the face fluxes are kept for one block at a
 * time, not for the whole grid (memory per cell, docs/performance.md). */
#define SC_ZBLOCK 1024
/* Per-term wall time is taken on one RHS evaluation in this many. */
#define SC_TIMING_STRIDE 8

/* One timed piece of the right-hand side, for summary.json. */
typedef struct sc_term_timer {
  const char *name;
  double seconds; /* over the sampled evaluations */
} sc_term_timer;

typedef struct sc_operator {
  sc_physics phys;
  char *const *names; /* species names, for messages */
  int nz, nx;     /* cells per column; columns (1: a single column, no x-arrays) */
  double dz, dx;
  int renormalise; /* all-n forms: interface states divided by their sum */
  sc_velocity velocity;
  int shear_rate;  /* shear-rate B (eq. 3.8) on */
  double B0;
  struct sc_expr *shear_factor; /* shear-rate B's factor F(gamma_dot) as an expression; NULL: B0 + sqrt */
  double *bscale;  /* nz + 1: B0 + sqrt(|du/dz|) at face i+1/2 in [i + 1] (shear-rate B only) */
  double bscale_time; /* the time bscale and gamma hold */
  double *gamma;   /* nz + 1: |du/dz| at face i+1/2 in [i + 1] (shear-rate B or a law in gamma_dot), else NULL */
  double time;     /* the time of the evaluation under way (laws in t read it) */
  sc_diffusion_law diffusion_law; /* params.D as an expression */
  int has_x;       /* x-transport: nx > 1 and a velocity */
  double *ucell;   /* nz: u at the cell centres (x-transport only) */
  double *xslope, *xflux; /* 3 x nz x n slope columns, 2 x nz x m face fluxes (x-transport only) */
  sc_pairwise pairwise;
  sc_asymmetric asymmetric;
  int has_pressure; /* the pressure term is on (op->pressure in use) */
  sc_pressure pressure;
  sc_rates rates;
  int has_convective;
  sc_convective_term convective;
  int ndiffusive;
  sc_diffusive_term diffusive[SC_MAX_TERMS];
  int nsource;
  sc_source_term source[SC_MAX_TERMS];
  /* workspace */
  double *phi;    /* nx x nz x n full cell states */
  int zblock, zcols; /* a block of the z-sweep: zblock cells of zcols columns (zcols > 1 only for whole columns) */
  double *slope;  /* (zblock + 1) x m: the block's cells and the one above */
  double *H, *P;  /* zcols x (zblock + 1) x m: the block's interface fluxes */
  double *left, *right, *gl, *gr; /* n each */
  double *jac_da, *jac_db;        /* (nz-1) x m x m, interface flux derivatives */
  long rhs_evals;
  /* one timer per active term, in the order they run; t_* index them (-1: absent) */
  int ntimers;
  sc_term_timer timer[2 * SC_MAX_TERMS + 3];
  int t_shear, t_conv, t_diff0, t_src0, t_x; /* timer indices, -1 when the term is absent */
  long timed_evals;
  sc_rhs_hook hook;
  void *hook_data;
  /* first failure seen inside the RHS */
  int failed; /* 1: fatal failure recorded; 2: the last recoverable one */
  char failure[256];
} sc_operator;

/* Builds the operator with exactly the terms the scene enables. 0 or -1. */
int sc_operator_init(sc_operator *op, const sc_config *cfg);
void sc_operator_free(sc_operator *op);
/* The z-sweep in blocks of at most `cells` cells (SC_ZBLOCK after init);
 * the right-hand side does not depend on it, bit for bit (the tests check
 * that with other sizes). 0, or -1 when memory runs out. */
int sc_operator_set_zblock(sc_operator *op, int cells);
/* The number of evolved unknowns per cell (m), cells (nx * nz) and in all. */
static inline int sc_operator_m(const sc_operator *op) { return op->phys.m; }
static inline long sc_operator_cells(const sc_operator *op) { return (long)op->nx * op->nz; }
static inline long sc_operator_size(const sc_operator *op) { return (long)op->nx * op->nz * op->phys.m; }

/* ydot = the parts of R(t, y) selected by `parts`. y and ydot are cell-major,
 * column after column (y[(j*nz + i)*m + nu], column j, cell i from the base). Returns 0; -1 with op->failure set (non-finite value,
 * LAPACK failure); or 1 (recoverable) for a non-finite implicit part alone,
 * which a Newton iterate outside the physical states can produce and a
 * smaller step can cure. */
int sc_operator_rhs(sc_operator *op, double t, const double *y, double *ydot, int parts);

/* d(implicit part)/dy as banded blocks of half-width w >= 1 over the global
 * cells k = j*nz + i (cells k and l with |k - l| <= w; columns do not couple): blocks[((i*(2w+1)) + (j - i + w)) * m*m + r*m + c] =
 * d ydot[i*m + r] / d y[j*m + c]. Blocks outside the implicit stencil are
 * zero. Returns 0, or -1 on memory failure. */
int sc_operator_implicit_jacobian(sc_operator *op, double t, const double *y, int w, double *blocks);

/* Explicit stability limits for Heun (SSP-RK2) at the state y: diffusion
 * dz^2 / (2 K) with K the largest effective diffusivity, convection
 * 1 / (2 (a/dz + max|u|/dx)) with a the largest local speed at the cell
 * states (CFL 1/2 of the second-order central-upwind scheme). Either is
 * HUGE_VAL when its terms are absent. With shear-rate B they use the
 * factors in bscale (see sc_operator_worst_bscale). */
void sc_operator_explicit_limits(sc_operator *op, const double *y, double *diffusion, double *convection);
/* dz^2 / (2 K) alone: forward Euler's step limit for the diffusive terms at
 * y (the grid's largest diffusive eigenvalue is at most 4 K / dz^2);
 * HUGE_VAL without them. */
double sc_operator_diffusive_step(sc_operator *op, const double *y);
/* 1 / (a_max/dz + max|u|/dx) at the cell states of y: the convective step
 * at CFL number 1 (HUGE_VAL without a convective term). */
double sc_operator_convective_step(sc_operator *op, const double *y);
/* The same with the term's speed bound over the whole simplex and the
 * shear-rate factor smax (1 without shear-rate B): a step that no state
 * can make unstable. */
double sc_operator_convective_step_bound(const sc_operator *op, double smax);
/* Heun's explicit limit over every state the run can reach (the simplex,
 * shear-rate B's factor at most smax, the largest velocity over the run):
 * 1/limit = 1/diffusion + 1/convection, each part HUGE_VAL without terms. */
double sc_operator_explicit_bound(const sc_operator *op, double smax, double *diffusion, double *convection);

/* Shear-rate B: bscale at time t (a no-op when it holds t already or the
 * term is off). */
void sc_operator_set_time(sc_operator *op, double t);
/* Shear-rate B: sets bscale to the largest factor of the scene over the run
 * (sampled, scene.c) at every face, for the explicit limits. */
void sc_operator_worst_bscale(sc_operator *op, double smax);

/* The timed terms' shares of the sampled RHS time: names[k], share[k]
 * (fractions summing to 1), k < returned count; also the mean seconds per
 * timed evaluation. */
int sc_operator_time_shares(const sc_operator *op, const char **names, double *share, double *seconds_per_eval);

/* nx * nz * n doubles of the operator's that every call above overwrites
 * (the full cell states): free for the caller's own use between calls. */
static inline double *sc_operator_scratch(sc_operator *op) { return op->phi; }

/* Full cell states of all n species from the evolved ones (every cell). */
void sc_operator_full_state(const sc_operator *op, const double *y, double *phi);

/* Writes the names of the active terms, comma-separated, into buf. */
void sc_operator_terms(const sc_operator *op, char *buf, size_t len);

#endif
