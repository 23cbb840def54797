/* Pairwise segregation flux (Thornton & Gray 2008; model.md section 3):
 * g_nu = (1/C) phi_nu sum_mu B_num phi_mu, and its local speed. */
#ifndef SC_SEGREGATION_H
#define SC_SEGREGATION_H

#include "numerics/speed.h"
#include "terms.h"

typedef struct sc_pairwise {
  const sc_physics *phys;
  sc_physics reduced; /* the same with m = n - 1: the exact speed's Jacobian */
  int mode;           /* sc_local_speed */
  double *J, *Bphi;   /* workspace: m x m Jacobian; B phi, sqrt(phi) and |B| sqrt(phi), n each */
  double *BT;         /* B^T, then |B|^T (absBT): the columns the flux and the field bound sum over */
  const double *absBT;
  sc_eigen_work *eig;
} sc_pairwise;

/* mode: SC_SPEED_EIGEN, SC_SPEED_GERSHGORIN or SC_SPEED_FIELD. Returns 0 or -1 (memory). */
int sc_pairwise_init(sc_pairwise *p, const sc_physics *phys, int mode);
void sc_pairwise_free(sc_pairwise *p);
sc_convective_term sc_pairwise_term(sc_pairwise *p);

/* The Jacobian of g over the evolved species, k = m: for m = n the full
 * (1/C)(diag(B phi) + diag(phi) B); for m = n - 1 the reduced one with
 * phi_n = 1 - sum (model.md section 5 step 3). Column-major J[col*m + row]. */
void sc_pairwise_jacobian(const sc_physics *phys, const double *phi, double *Bphi, double *J);
/* The field-of-values bound sqrt(max w^2 + ||A||_1^2) of model.md section 5,
 * the one pairwise_flux_speed returns for SC_SPEED_FIELD; work holds 3n
 * doubles. */
double sc_pairwise_field_bound(const sc_pairwise *p, const double *phi, double *work);

#endif
