#include "support.h"

#include "simulate.h"

#include <stdlib.h>
#include <string.h>

int t_failures = 0;

int t_finish(const char *name) {
  if (t_failures) {
    fprintf(stderr, "%s: %d check(s) failed\n", name, t_failures);
    return 1;
  }
  printf("%s: all checks passed\n", name);
  return 0;
}

sc_scene *t_scene(const char *yaml, const char *const *sets, size_t nsets) {
  char err[2048];
  sc_scene *s = NULL;
  if (sc_scene_load_text(yaml, strlen(yaml), "<test scene>", sets, nsets, &s, err, sizeof err)) {
    fprintf(stderr, "FAIL: test scene does not load: %s\n", err);
    exit(1);
  }
  return s;
}

double *t_run(const sc_scene *scene, long *rhs_evals, long *steps) {
  const sc_config *c = sc_scene_config(scene);
  sc_operator op;
  if (sc_operator_init(&op, c)) exit(1);
  const int n = c->n;
  const long neq = sc_operator_size(&op);
  double *y0 = malloc((size_t)neq * sizeof *y0);
  double *phi = malloc((size_t)c->ncells * n * sizeof *phi);
  sc_initial_state(&op, c, y0);
  sc_integrator_config icfg;
  sc_integrator_config_from(c, &icfg);
  sc_ode ode;
  sc_ode_from_operator(&op, &ode);
  sc_integrator *it = NULL;
  char err[768];
  if (sc_integrator_create(&icfg, &ode, 0, y0, &it, err, sizeof err) ||
      sc_integrator_advance(it, c->t_end, NULL, NULL, err, sizeof err)) {
    fprintf(stderr, "FAIL: integration failed: %s\n", err);
    exit(1);
  }
  sc_operator_full_state(&op, sc_integrator_state(it), phi);
  sc_integrator_stats st;
  sc_integrator_get_stats(it, &st);
  if (rhs_evals) *rhs_evals = st.rhs_explicit + st.rhs_implicit;
  if (steps) *steps = st.steps;
  sc_integrator_free(&it);
  sc_operator_free(&op);
  free(y0);
  return phi;
}

double t_maxdiff(const double *a, const double *b, size_t len) {
  double d = 0;
  for (size_t i = 0; i < len; i++)
    if (fabs(a[i] - b[i]) > d || isnan(a[i] - b[i])) d = isnan(a[i] - b[i]) ? INFINITY : fabs(a[i] - b[i]);
  return d;
}

double *t_history(const sc_scene *scene, long *nout, sc_run_report *report) {
  const sc_config *c = sc_scene_config(scene);
  sc_history h = {.frame = (size_t)c->nz * c->n};
  sc_run_report rep;
  char err[1024];
  const sc_run_options opt = {.quiet = 1};
  const sc_status st = sc_simulate(scene, &opt, sc_history_sink, NULL, &h, &rep, NULL, 0, NULL, err, sizeof err);
  if (report) *report = rep;
  if (st && !report) {
    fprintf(stderr, "FAIL: run failed: %s\n", err);
    exit(1);
  }
  *nout = h.count;
  return h.data;
}

/* Every decimal of at most k digits is one of k digits (zeros appended), so
 * this answers "k digits or fewer". The texts that read back to x form an
 * interval around x, so if any k-digit decimal lies in it, so does the
 * k-digit decimal next to x on that side (rounded down or rounded up). The
 * correctly rounded k-digit decimal (snprintf %.*e) is one of these two and
 * the other is one unit of its last digit away, so trying it and its
 * neighbours on both sides tries both. */
int t_k_digits_round_trip(double x, int k) {
  if (k < 1 || !isfinite(x)) return 0;
  char buf[64];
  snprintf(buf, sizeof buf, "%.*e", k - 1, x);
  const char *e = strchr(buf, 'e');
  const int e10 = atoi(e + 1);
  long long m = 0; /* the k digits as a whole number */
  for (const char *p = buf; p < e; p++)
    if (*p >= '0' && *p <= '9') m = 10 * m + (*p - '0');
  for (int step = -1; step <= 1; step++) {
    if (m + step <= 0) continue;
    char cand[64];
    snprintf(cand, sizeof cand, "%s%llde%d", signbit(x) ? "-" : "", m + step, e10 - (k - 1));
    const double back = strtod(cand, NULL);
    if (memcmp(&back, &x, sizeof x) == 0) return 1;
  }
  return 0;
}

int t_shortest_of(const char *text, size_t len, double x) {
  char buf[64];
  if (len == 0 || len >= sizeof buf) return 0;
  memcpy(buf, text, len);
  buf[len] = 0;
  char *end;
  const double back = strtod(buf, &end);
  if (*end || memcmp(&back, &x, sizeof x) != 0) return 0;
  if (!isfinite(x) || x == 0) return isfinite(x) ? !strcmp(buf, signbit(x) ? "-0" : "0") : 1;
  int k = 0, lead = 1, last = 0; /* significant digits: from the first nonzero to the last nonzero before any exponent */
  for (const char *p = buf; *p && *p != 'e'; p++) {
    if (*p < '0' || *p > '9') continue;
    if (lead && *p == '0') continue;
    lead = 0;
    k++;
    if (*p != '0') last = k;
  }
  return last >= 1 && !t_k_digits_round_trip(x, last - 1);
}
