/* Continuous breakage, the gain/loss form of model.md section 6:
 *   S_nu = sum_mu b_num k_mu phi_mu - k_nu phi_nu,  sum_nu S_nu = 0,
 *   k_nu = k0 max(0, load_nu / sigma_nu - 1)^exponent,
 *   load_nu = (P0 + 1 - z)(1 + sum_mu B_num phi_mu)  (the load per grain),
 * for the classes that have a fragment column, or k_nu a law of the scene's
 * (an expression in load_nu, sigma_nu, d_nu, the shear rate and t). An
 * explicit source term. */
#ifndef SC_RATES_H
#define SC_RATES_H

#include "config/config.h"
#include "terms.h"

typedef struct sc_rates {
  const sc_config *cfg;
  const sc_physics *phys;
  double *k; /* n, scratch */
} sc_rates;

int sc_rates_init(sc_rates *r, const sc_config *cfg, const sc_physics *phys);
void sc_rates_free(sc_rates *r);
sc_source_term sc_rates_term(sc_rates *r);

#endif
