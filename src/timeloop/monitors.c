#include "monitors.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

int sc_history_sink(void *ctx, double t, const double *phi, const double *field, char *err, size_t errlen) {
  sc_history *h = ctx;
  (void)t;
  (void)field;
  if (h->len + h->frame > h->cap) {
    const size_t cap = 2 * (h->cap + h->frame);
    double *d = realloc(h->data, cap * sizeof *d);
    if (!d) {
      snprintf(err, errlen, "out of memory keeping the outputs");
      return -1;
    }
    h->data = d;
    h->cap = cap;
  }
  memcpy(h->data + h->len, phi, h->frame * sizeof *phi);
  h->len += h->frame;
  h->count++;
  return 0;
}

void sc_central_column(const sc_config *c, const double *field, double *col) {
  const size_t len = (size_t)c->nz * c->n;
  if (c->nx % 2) {
    memcpy(col, field + (size_t)(c->nx / 2) * len, len * sizeof *col);
    return;
  }
  const double *a = field + (size_t)(c->nx / 2 - 1) * len, *b = a + len;
  for (size_t k = 0; k < len; k++) col[k] = (a[k] + b[k]) / 2;
}

void sc_output_schedule_init(sc_output_schedule *s, const sc_config *c, const sc_checkpoint *ck) {
  *s = (sc_output_schedule){.dt = c->output_dt, .k = 1, .t_end = c->t_end};
  if (ck && ck->output_dt == c->output_dt) {
    s->t_base = ck->t_base, s->k_base = ck->k_base;
    s->k = ck->next_k;
  } else if (ck) {
    s->t_base = ck->t;
  }
  s->nout = s->k_base + (long)floor((c->t_end - s->t_base) / c->output_dt * (1 + 1e-12));
  s->extra = s->t_base + (double)(s->nout - s->k_base) * s->dt < c->t_end * (1 - 1e-12);
}

double sc_output_next_time(const sc_output_schedule *s) {
  if (s->k > s->nout + s->extra) return HUGE_VAL;
  return s->k <= s->nout ? s->t_base + (double)(s->k - s->k_base) * s->dt : s->t_end;
}

int sc_output_is_last(const sc_output_schedule *s) { return s->k == s->nout + s->extra; }

double sc_monitors_now(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

int sc_monitors_init(sc_monitors *mon, const sc_config *c, sc_operator *op, int nroots, const sc_monitor_sinks *sinks,
                     int progress, double t_start) {
  *mon = (sc_monitors){.cfg = c, .op = op, .phi = sc_operator_scratch(op), .sinks = *sinks, .progress = progress,
                       .wall0 = sc_monitors_now(), .t_start = t_start};
  mon->col = c->nx > 1 ? malloc((size_t)c->nz * c->n * sizeof *mon->col) : mon->phi;
  if (!nroots) mon->sinks.triggers = NULL;
  if (mon->sinks.triggers && !(mon->rows = malloc((size_t)nroots * sizeof *mon->rows))) return -1;
  if (!c->nobservables) mon->sinks.observables = NULL;
  if (mon->sinks.observables) {
    mon->by_size_desc = malloc((size_t)c->n * sizeof *mon->by_size_desc);
    mon->values = malloc((size_t)c->nobservables * sizeof *mon->values);
    if (!mon->by_size_desc || !mon->values) return -1;
    sc_species_by_size(c, mon->by_size_desc, 1);
  }
  return mon->col ? 0 : -1;
}

void sc_monitors_free(sc_monitors *mon) {
  if (mon->col != mon->phi) free(mon->col);
  free(mon->rows);
  free(mon->by_size_desc);
  free(mon->values);
  mon->col = NULL;
  mon->rows = NULL;
  mon->by_size_desc = NULL;
  mon->values = NULL;
}

/* Finite and within [-tol, 1 + tol] in every cell (model.md section 8).
 * The pass over the evolved state (heun: after every step) takes phi_n of
 * the thesis form as sc_operator_full_state does, 1 - the sum in order; only
 * a state that fails is expanded and searched for the first bad value. */
int sc_monitors_check_state(sc_monitors *mon, double t, const double *y) {
  const sc_config *c = mon->cfg;
  const int n = c->n, m = sc_operator_m(mon->op);
  const double lo = -c->phi_tol, hi = 1 + c->phi_tol;
  int bad = 0; /* a NaN fails both comparisons, an infinity one */
  for (long q = 0; q < c->ncells; q++) {
    const double *yq = y + (size_t)q * m;
    double s = 0;
    for (int k = 0; k < m; k++) {
      s += yq[k];
      bad |= !(yq[k] >= lo && yq[k] <= hi);
    }
    if (m < n) bad |= !(1 - s >= lo && 1 - s <= hi);
  }
  if (!bad) return 0;
  sc_operator_full_state(mon->op, y, mon->phi);
  for (long q = 0; q < c->ncells; q++)
    for (int k = 0; k < n; k++) {
      const double v = mon->phi[(size_t)q * n + k];
      if (!isfinite(v) || v < -c->phi_tol || v > 1 + c->phi_tol) {
        const long i = q % c->nz, j = q / c->nz;
        char where[64] = "";
        if (c->nx > 1) snprintf(where, sizeof where, " of column %ld (x = %.6g)", j, (j + 0.5) * c->lx / c->nx);
        snprintf(mon->failure, sizeof mon->failure,
                 "%s volume fraction %.17g at t = %.17g in cell %ld (z = %.6g)%s, species %s (allowed: [-%g, 1 + %g], solver.phi_tol)",
                 isfinite(v) ? "out-of-range" : "non-finite", v, t, i, (i + 0.5) / c->nz, where, c->names[k],
                 c->phi_tol, c->phi_tol);
        return 1;
      }
    }
  return 0;
}

static double max_sum_error(const sc_config *c, const double *phi) {
  double e = 0;
  for (long i = 0; i < c->ncells; i++) {
    double s = 0;
    for (int k = 0; k < c->n; k++) s += phi[(size_t)i * c->n + k];
    if (fabs(s - 1) > e) e = fabs(s - 1);
  }
  return e;
}

int sc_monitors_output(sc_monitors *mon, const sc_events *ev, double t, const double *y, double *sum_error, char *err,
                       size_t errlen) {
  const sc_config *c = mon->cfg;
  const sc_monitor_sinks *s = &mon->sinks;
  sc_operator_full_state(mon->op, y, mon->phi);
  /* the recorded column, and the field on a 2D grid */
  if (c->nx > 1 && (s->output || s->observables)) sc_central_column(c, mon->phi, mon->col);
  if (s->output && s->output(s->ctx, t, mon->col, c->nx > 1 ? mon->phi : NULL, err, errlen)) return -1;
  if (s->triggers && ev) {
    sc_events_diagnose(ev, t, mon->phi, mon->rows);
    if (s->triggers(s->ctx, t, mon->rows, ev->nroots, err, errlen)) return -1;
  }
  if (s->observables) {
    sc_observables_eval(c, mon->by_size_desc, ev, t, mon->col, mon->phi, mon->values);
    if (s->observables(s->ctx, t, mon->values, c->nobservables, err, errlen)) return -1;
  }
  *sum_error = max_sum_error(c, mon->phi);
  return 0;
}

void sc_monitors_progress(sc_monitors *mon, double t, long steps, double t_checkpoint, int final) {
  if (!mon->progress) return;
  const double w = sc_monitors_now() - mon->wall0;
  if (!final && (w < 1 || w - mon->last_progress < 0.2)) return;
  if (final && mon->last_progress == 0) return; /* never shown: stay quiet */
  mon->last_progress = w;
  const double t_end = mon->cfg->t_end, done = t - mon->t_start, frac = done / (t_end - mon->t_start);
  const double eta = frac > 0 ? w * (1 - frac) / frac : 0;
  char ck[48] = "";
  if (t_checkpoint >= 0) snprintf(ck, sizeof ck, ", checkpoint t = %.4g", t_checkpoint);
  fprintf(stderr, "\rsegcrush: t = %-10.4g of %g (%3.0f%%), %ld steps, %.1f s, %.3g time/s, ETA %.1f s%s   ", t, t_end,
          100 * t / t_end, steps, w, w > 0 ? done / w : 0, eta, ck);
  if (final) fputc('\n', stderr);
  fflush(stderr);
}

void sc_species_mass(const sc_config *c, const double *phi, double *mass) {
  for (int k = 0; k < c->n; k++) {
    double s = 0;
    for (long i = 0; i < c->ncells; i++) s += phi[(size_t)i * c->n + k];
    mass[k] = s / (double)c->ncells;
  }
}
