#include "auto_dt.h"

#include <math.h>
#include <stdio.h>

#include "simulate.h"

sc_status sc_scene_resolve_dt(sc_scene *scene, char *err, size_t errlen) {
  const sc_config *c = sc_scene_config(scene);
  if (!c->dt_auto) return SC_OK;
  double ldiff, lconv;
  const double limit = sc_scene_heun_limit(c, &ldiff, &lconv);
  if (limit < 0) {
    snprintf(err, errlen, "out of memory estimating heun's stability limit");
    return SC_ERR_RUN;
  }
  if (isnan(limit))
    return sc_scene_error_at(scene, "species", err, errlen,
                             "the local speed cannot be computed on the initial state (LAPACK dgeev failed, its module segcrush_lapack.so "
                             "could not be loaded, or a value is "
                             "not finite); check the sizes, the law and B");
  /* no explicit terms: one step per output */
  double k = isinf(limit) ? 1 : ceil(c->output_dt / (SC_AUTO_DT_SAFETY * limit) * (1 - 1e-12));
  if (k < 1) k = 1;
  const double dt = c->output_dt / k;
  if (c->t_end / dt > 1e12)
    return sc_scene_error_at(scene, "solver.dt", err, errlen,
                             "solver.dt: auto would take %.3g heun steps (stability limit %.3g: diffusion %.3g, "
                             "convection %.3g); at most 1e12 are allowed: use solver.method: imex or erk",
                             c->t_end / dt, limit, ldiff, lconv);
  return sc_scene_set_dt(scene, dt, err, errlen);
}
