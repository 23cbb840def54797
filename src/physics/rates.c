#include "rates.h"

#include "breakage.h"
#include "expr.h"
#include "velocity.h"

#include <math.h>
#include <stdlib.h>

static void rates_add(void *self, double t, int nz, const double *phi, double *ydot) {
  sc_rates *r = self;
  const sc_config *c = r->cfg;
  const int n = c->n, m = r->phys->m;
  for (int i = 0; i < nz; i++) {
    const double *cell = phi + (size_t)i * n;
    /* a law of the scene's: the shear rate at the cell centre, once per cell */
    const double g = c->rate_law && c->velocity.kind != SC_VEL_NONE ? fabs(sc_velocity_dudz(&c->velocity, (i + 0.5) / nz, t)) : 0;
    for (int q = 0; q < n; q++) {
      r->k[q] = 0;
      if (!c->rate_parent[q]) continue;
      const double load = sc_grain_load(c, cell, i, q);
      if (c->rate_law) {
        const double x[5] = {load, c->strength[q], c->sizes[q], g, t};
        r->k[q] = sc_expr_eval(c->rate_law, x);
      } else {
        r->k[q] = c->rate_k0 * pow(fmax(0, load / c->strength[q] - 1), c->rate_exponent);
      }
    }
    double *out = ydot + (size_t)i * m;
    for (int nu = 0; nu < m; nu++) {
      double gain = 0;
      for (int mu = 0; mu < n; mu++) gain += c->fragments[(size_t)nu * n + mu] * r->k[mu] * cell[mu];
      out[nu] += gain - r->k[nu] * cell[nu];
    }
  }
}

int sc_rates_init(sc_rates *r, const sc_config *cfg, const sc_physics *phys) {
  r->cfg = cfg;
  r->phys = phys;
  r->k = malloc((size_t)cfg->n * sizeof *r->k);
  return r->k ? 0 : -1;
}

void sc_rates_free(sc_rates *r) {
  free(r->k);
  r->k = NULL;
}

sc_source_term sc_rates_term(sc_rates *r) { return (sc_source_term){"breakage_rates", rates_add, r}; }
