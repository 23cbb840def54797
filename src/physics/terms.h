/* The two shapes a z-flux term takes in the Kurganov-Tadmor operator
 * (model.md section 5). Terms live one per file under src/physics; the
 * operator (src/numerics/kt.c) sums the ones a scene enables and never
 * calls the others.
 *
 * States are full vectors of all n fractions; fluxes are written for the m
 * evolved species (m = n - 1 for the thesis form, n otherwise). */
#ifndef SC_TERMS_H
#define SC_TERMS_H

/* A hyperbolic term: at a reconstructed interface state, writes the flux
 * g(phi) and returns the local speed (spectral radius of dg/dphi, or a bound
 * on it; negative on failure). One call, so that both share the work (B phi).
 * Explicit part. */
typedef struct sc_convective_term {
  const char *name;
  double (*flux_speed)(void *self, const double *phi, double *g);
  /* A rigorous bound on the speed flux_speed returns, over every state of
   * the simplex (phi >= 0, sum 1), from B and C alone: heun's stability
   * check falls back on it where a state's own speeds say nothing. */
  double (*speed_bound)(void *self);
  void *self;
} sc_convective_term;

/* A diffusive term: adds its upward flux K at the interior interfaces
 * f = i0 + 1 .. min(i1, nz - 1) of a column of nz cells (face f lies between
 * cells f - 1 and f), into P[(f - i0)*m + nu], from the cell states
 * phi[i*n + k] of the whole column (only cells i0 .. min(i1, nz - 1) are
 * read). i0 = 0, i1 = nz is the whole column; the operator passes blocks of
 * it so that its flux arrays stay short (src/numerics/kt.c). Implicit part
 * in IMEX splittings. */
typedef struct sc_diffusive_term {
  const char *name;
  void (*add_flux)(void *self, int i0, int i1, int nz, double dz, const double *phi, double *P);
  /* The flux's derivatives with respect to the evolved unknowns, for the
   * implicit solvers: adds dP_{i+1/2}/dy_i into da + i*m*m and
   * dP_{i+1/2}/dy_{i+1} into db + i*m*m (row-major, [row*m + col]), for
   * i = 0 .. nz-2. In the thesis form, phi_n = 1 - sum y enters through y. */
  void (*add_flux_jacobian)(void *self, int nz, double dz, const double *phi, double *da, double *db);
  /* The largest effective diffusivity over the interfaces for these cell
   * states (a bound on the real parts of the diffusion matrix' eigenvalues),
   * for the explicit stability limit. */
  double (*max_diffusivity)(void *self, int nz, double dz, const double *phi);
  /* The same bound over every state of the simplex, with the factor of
   * shear-rate B at most smax (1 without it): what solver.dt: auto needs,
   * as the run's states are not known before it. */
  double (*diffusivity_bound)(void *self, int nz, double dz, double smax);
  void *self;
} sc_diffusive_term;

/* A source term S (breakage, model.md section 6): adds S_nu for the m evolved
 * species of every cell, ydot[i*m + nu], from the full cell states at time t.
 * Explicit part. A scene without one registers none and pays nothing. */
typedef struct sc_source_term {
  const char *name;
  void (*add)(void *self, double t, int nz, const double *phi, double *ydot);
  void *self;
} sc_source_term;

/* What every term may read: the model's parameters. */
typedef struct sc_physics {
  int n, m;
  const double *B; /* n x n row-major */
  double C, D, P0;
} sc_physics;

#endif
