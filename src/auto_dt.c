#include "auto_dt.h"

#include <math.h>
#include <stdio.h>

#include "simulate.h"

/* the distinct event times (they are sorted) that dt divides, all of them */
static int divides_events(const sc_config *c, double dt) {
  for (int e = 0; e < c->nevents; e++)
    if ((e == 0 || c->events[e].t != c->events[e - 1].t) && !sc_is_multiple(c->events[e].t, dt)) return 0;
  return 1;
}

/* how many divisors of output_dt beyond the first stable one are tried for the events */
enum { SC_AUTO_DT_TRIES = 100000 };

sc_status sc_scene_resolve_dt(sc_scene *scene, char *err, size_t errlen) {
  const sc_config *c = sc_scene_config(scene);
  if (!c->dt_auto) return SC_OK;
  double ldiff, lconv;
  const double limit = sc_scene_heun_bound(c, &ldiff, &lconv);
  if (limit < 0) {
    snprintf(err, errlen, "out of memory estimating heun's stability bound");
    return SC_ERR_RUN;
  }
  if (isnan(limit))
    return sc_scene_error_at(scene, "species", err, errlen,
                             "heun's stability bound cannot be computed (a value is not finite); check the sizes, the "
                             "law and B");
  /* no explicit terms: one step per output */
  double k = isinf(limit) ? 1 : ceil(c->output_dt / (c->dt_safety * limit) * (1 - 1e-12));
  if (k < 1) k = 1;
  const double kstable = k;
  while (!divides_events(c, c->output_dt / k) && k < kstable + SC_AUTO_DT_TRIES && c->t_end * k / c->output_dt <= 1e12) k++;
  const double dt = c->output_dt / k;
  if (c->t_end / dt > 1e12)
    return sc_scene_error_at(scene, "solver.dt", err, errlen,
                             "solver.dt: auto would take %.3g heun steps (stability bound %.3g: diffusion %.3g, "
                             "convection %.3g; solver.dt_safety %g); at most 1e12 are allowed: use solver.method: imex "
                             "or erk",
                             c->t_end / dt, limit, ldiff, lconv, c->dt_safety);
  if (!divides_events(c, dt))
    return sc_scene_error_at(scene, "breakage.events", err, errlen,
                             "solver.dt: auto finds no step output_dt / k below %g x heun's stability bound %.3g "
                             "(k from %.0f to %.0f) that divides every event time into whole steps; put the events "
                             "on multiples of time.output_dt = %g, or give solver.dt",
                             c->dt_safety, limit, kstable, k, c->output_dt);
  return sc_scene_set_dt(scene, dt, err, errlen);
}
