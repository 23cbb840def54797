/* Diffusive remixing K_nu = (D/C) dphi_nu/dz (model.md section 3). */
#ifndef SC_DIFFUSION_H
#define SC_DIFFUSION_H
#include "terms.h"
sc_diffusive_term sc_diffusion_term(const sc_physics *phys);
#endif
