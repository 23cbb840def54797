/* Diffusive remixing K_nu = (D/C) dphi_nu/dz (model.md section 3), with a
 * constant D or D as an expression of the scene's (docs/scenes.md,
 * "Expressions") at each face. */
#ifndef SC_DIFFUSION_H
#define SC_DIFFUSION_H
#include "terms.h"

struct sc_expr;

sc_diffusive_term sc_diffusion_term(const sc_physics *phys);

/* D(z, t, gamma_dot, dbar) at face i+1/2: z its height, t *time, gamma_dot
 * = gamma[i + 1] (the operator's face shear rates at that time; NULL: 0),
 * dbar = sum_nu d_nu phi_nu of the mean of the two cells' states. */
typedef struct sc_diffusion_law {
  const sc_physics *phys;
  struct sc_expr *D;
  const double *sizes;   /* n grain sizes */
  const double *time;    /* the operator's time */
  const double *gamma;   /* nz + 1 face shear rates, or NULL */
  double bound;          /* the largest D over the scene's samples (with its margin) */
} sc_diffusion_law;

sc_diffusive_term sc_diffusion_law_term(sc_diffusion_law *law);

#endif
