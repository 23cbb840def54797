/* Pressure diffusion, two forms (model.md section 3). */
#ifndef SC_PRESSURE_H
#define SC_PRESSURE_H
#include <stddef.h>

#include "terms.h"

typedef struct sc_pressure {
  const sc_physics *phys;
  double *cell; /* per-cell (B phi)_nu of the block add_flux is given, (block + 1) x n;
                 * the total form's Jacobian uses its first n as scratch */
  double *BT;   /* B^T, whose columns cell_bphi sums over */
  const double *bscale; /* shear-rate B: the factor of B at face i+1/2 in bscale[i + 1]; NULL: 1 */
  /* a stress partition of the scene's own (total form only), set before
   * sc_pressure_term and kept by sc_pressure_init: F(phi_nu, s (B phi)_nu, d_nu) */
  struct sc_expr *partition;
  const double *sizes;
  double partition_bound; /* the largest spectral radius of df/dphi over the simplex's samples, with a margin */
  double *work;           /* 4 n: F, dF/dphi, dF/dBphi and the other side's f */
} sc_pressure;

/* cells: the most cells add_flux is asked for at once plus one (its blocks'
 * faces read the cells on both sides). Returns 0 or -1. */
int sc_pressure_init(sc_pressure *p, const sc_physics *phys, int cells);
void sc_pressure_free(sc_pressure *p);
/* thesis: nonzero for the published drop-last form. */
sc_diffusive_term sc_pressure_term(sc_pressure *p, int thesis);

/* Stress partition f^nu = phi_nu (1 + sum_mu B_num phi_mu) (eq. 2.15). */
void sc_stress_partition(const sc_physics *phys, const double *phi, double *f);

/* The partition of an expression F (phi, Bphi, d) at the state phi with B
 * scaled by s: F_nu into F and f^nu = F_nu / sum_mu F_mu into f (each n);
 * returns the sum. With J non-NULL also df^nu/dphi_k into J (n x n,
 * row-major), from the expression's derivatives in phi and Bphi. */
struct sc_expr;
double sc_partition_law(struct sc_expr *partition, const sc_physics *phys, const double *sizes, const double *phi,
                        double s, double *F, double *f, double *J, double *work);

#endif
