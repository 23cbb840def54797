#include "observables.h"

#include <math.h>

double sc_segregation_distance(const sc_config *c, const int *by_size_desc, const double *phi) {
  const int n = c->n, nz = c->nz;
  const double dz = 1.0 / nz;
  double top = 1, d = 0;
  for (int r = 0; r < n; r++) {
    const int q = by_size_desc[r];
    double v = 0;
    for (int i = 0; i < nz; i++) v += phi[(size_t)i * n + q] * dz;
    const double lo = top - v; /* the band [lo, top] */
    for (int i = 0; i < nz; i++) {
      /* phi^seg cell-averaged (the part of cell i that the band covers), so
       * a column that is exactly the segregated state gives 0 */
      const double a = fmax(i * dz, lo), b = fmin((i + 1) * dz, top);
      const double seg = b > a ? (b - a) / dz : 0;
      d += fabs(phi[(size_t)i * n + q] - seg) * dz;
    }
    top = lo;
  }
  return d / 2;
}

/* mean over the columns of a sum over each column's cells of phi_s w_i */
static double column_mean(const sc_config *c, const double *field, int s, double (*w)(const sc_observable *, int, int),
                          const sc_observable *o) {
  double total = 0;
  for (int j = 0; j < c->nx; j++) {
    double sum = 0;
    for (int i = 0; i < c->nz; i++) sum += field[((size_t)j * c->nz + i) * c->n + s] * w(o, i, c->nz);
    total += sum;
  }
  return total / c->nx;
}

/* weights: a cell's overlap with the band over the band's width; dz; z dz */
static double band_weight(const sc_observable *o, int i, int nz) {
  const double a = fmax((double)i / nz, o->z0), b = fmin((double)(i + 1) / nz, o->z1);
  return b > a ? (b - a) / (o->z1 - o->z0) : 0;
}
static double dz_weight(const sc_observable *o, int i, int nz) {
  (void)o, (void)i;
  return 1.0 / nz;
}
static double zdz_weight(const sc_observable *o, int i, int nz) {
  (void)o;
  return (i + 0.5) / nz / nz;
}

void sc_observables_eval(const sc_config *c, const int *by_size_desc, const sc_events *ev, double t, const double *col,
                         const double *field, double *values) {
  for (int k = 0; k < c->nobservables; k++) {
    const sc_observable *o = &c->observables[k];
    const int s = o->species;
    switch (o->kind) {
      case SC_OBS_PHI: values[k] = (o->in_field ? field : col)[(size_t)o->cell * c->n + s]; break;
      case SC_OBS_MEAN: values[k] = column_mean(c, field, s, band_weight, o); break;
      case SC_OBS_CENTROID: values[k] = column_mean(c, field, s, zdz_weight, o) / column_mean(c, field, s, dz_weight, o); break;
      case SC_OBS_SEGREGATION: values[k] = sc_segregation_distance(c, by_size_desc, col); break;
      case SC_OBS_MASS: values[k] = column_mean(c, field, s, dz_weight, o); break;
      case SC_OBS_TRIGGER: values[k] = sc_events_criterion(ev, o->trigger, o->slot, t, field); break;
    }
  }
}

void sc_observable_reduce(const double *t, const double *v, size_t count, size_t stride, sc_observable_reduction *r) {
  *r = (sc_observable_reduction){NAN, NAN, NAN, NAN, NAN, NAN};
  if (!count) return;
  r->final = v[(count - 1) * stride];
  r->min = r->max = v[0];
  r->t_min = r->t_max = t[0];
  for (size_t k = 1; k < count; k++) {
    const double x = v[k * stride];
    if (x < r->min) r->min = x, r->t_min = t[k];
    if (x > r->max) r->max = x, r->t_max = t[k];
  }
  /* t90: from the end backwards, the last output outside the band */
  const double band = 0.1 * fabs(r->final - v[0]);
  size_t k = count;
  while (k > 0 && fabs(v[(k - 1) * stride] - r->final) <= band) k--;
  r->t90 = t[k < count ? k : count - 1];
}
