/* Pressure diffusion, two forms (model.md section 3). */
#ifndef SC_PRESSURE_H
#define SC_PRESSURE_H
#include <stddef.h>

#include "terms.h"

typedef struct sc_pressure {
  const sc_physics *phys;
  double *cell; /* per-cell (B phi)_nu of the block add_flux is given, (block + 1) x n */
  const double *bscale; /* shear-rate B: the factor of B at face i+1/2 in bscale[i + 1]; NULL: 1 */
} sc_pressure;

/* cells: the most cells add_flux is asked for at once plus one (its blocks'
 * faces read the cells on both sides). Returns 0 or -1. */
int sc_pressure_init(sc_pressure *p, const sc_physics *phys, int cells);
void sc_pressure_free(sc_pressure *p);
/* thesis: nonzero for the published drop-last form. */
sc_diffusive_term sc_pressure_term(sc_pressure *p, int thesis);

/* Stress partition f^nu = phi_nu (1 + sum_mu B_num phi_mu) (eq. 2.15). */
void sc_stress_partition(const sc_physics *phys, const double *phi, double *f);

#endif
