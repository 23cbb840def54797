/* Scheduled breakage (model.md section 6): at an event, phi_p <- (1 - f) phi_p
 * for each parent p and the removed volume goes to the receivers,
 * b[r][p] f phi_p; total volume is conserved to round-off. */
#ifndef SC_BREAKAGE_H
#define SC_BREAKAGE_H

#include "scene/scene.h"

/* Applies one event to the full cell states phi (nz x n, cell-major) and
 * writes the volume moved from each of its parents (sum over cells of the
 * broken fraction times dz) into moved[k], k < ev->nparents. */
void sc_breakage_apply(const sc_config *cfg, const sc_event *ev, double *phi, double *moved);

#endif
