#include "breakage.h"

#include <stddef.h>

void sc_breakage_apply(const sc_config *cfg, const sc_event *ev, double *phi, double *moved) {
  const int n = cfg->n, nz = cfg->nz;
  const double dz = 1.0 / nz;
  for (int k = 0; k < ev->nparents; k++) {
    const int p = ev->parents[k];
    const double f = ev->fractions[k];
    double total = 0;
    for (int i = 0; i < nz; i++) {
      double *cell = phi + (size_t)i * n;
      const double broken = f * cell[p];
      cell[p] -= broken;
      for (int r = 0; r < n; r++) {
        const double b = cfg->fragments[(size_t)r * n + p];
        if (b != 0) cell[r] += b * broken;
      }
      total += broken * dz;
    }
    moved[k] = total;
  }
}
