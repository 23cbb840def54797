#include "breakage.h"

#include <stddef.h>

/* Breaks the fraction f of species p in one cell; returns the volume fraction broken. */
static double break_cell(const sc_config *cfg, int p, double f, double *cell) {
  const int n = cfg->n;
  const double broken = f * cell[p];
  cell[p] -= broken;
  for (int r = 0; r < n; r++) {
    const double b = cfg->fragments[(size_t)r * n + p];
    if (b != 0) cell[r] += b * broken;
  }
  return broken;
}

void sc_breakage_apply(const sc_config *cfg, const sc_event *ev, double *phi, double *moved) {
  const int n = cfg->n;
  for (int k = 0; k < ev->nparents; k++) {
    double total = 0;
    for (long i = 0; i < cfg->ncells; i++) total += break_cell(cfg, ev->parents[k], ev->fractions[k], phi + (size_t)i * n);
    moved[k] = total / (double)cfg->ncells;
  }
}

double sc_grain_load(const sc_config *cfg, const double *cell, int i, int nu) {
  const int n = cfg->n;
  const double *row = cfg->B + (size_t)nu * n;
  double s = 1;
  for (int mu = 0; mu < n; mu++) s += row[mu] * cell[mu];
  return (cfg->P0 + 1 - (i + 0.5) / cfg->nz) * s;
}

double sc_breakage_apply_loaded(const sc_config *cfg, int p, double f, double sigma, double *phi, int *cells) {
  const int n = cfg->n;
  double total = 0;
  *cells = 0;
  for (long q = 0; q < cfg->ncells; q++) { /* cell q % nz of column q / nz */
    double *cell = phi + (size_t)q * n;
    if (sc_grain_load(cfg, cell, (int)(q % cfg->nz), p) < sigma * (1 - 1e-12)) continue;
    total += break_cell(cfg, p, f, cell);
    (*cells)++;
  }
  return total / (double)cfg->ncells;
}
