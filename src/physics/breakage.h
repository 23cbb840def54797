/* Scheduled breakage (model.md section 6): at an event, phi_p <- (1 - f) phi_p
 * for each parent p and the removed volume goes to the receivers,
 * b[r][p] f phi_p; total volume is conserved to round-off. */
#ifndef SC_BREAKAGE_H
#define SC_BREAKAGE_H

#include "config/config.h"

/* Applies one event to the full cell states phi (nz x n, cell-major) and
 * writes the volume moved from each of its parents (sum over cells of the
 * broken fraction times dz) into moved[k], k < ev->nparents. */
void sc_breakage_apply(const sc_config *cfg, const sc_event *ev, double *phi, double *moved);

/* The load a grain of species nu carries in cell i, (P0 + 1 - z_i)(1 + sum_mu B_num phi_mu). */
double sc_grain_load(const sc_config *cfg, const double *cell_phi, int i, int nu);
/* Breaks the fraction f of species p in the cells where its load is at
 * least sigma (1 - 1e-12); returns the volume moved, *cells the cell count. */
double sc_breakage_apply_loaded(const sc_config *cfg, int p, double f, double sigma, double *phi, int *cells);

#endif
