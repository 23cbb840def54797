/* The parity scheme: ARKStep + HEUN_EULER_2_1_2 at a fixed step equals a
 * hand-written Heun loop over the same right-hand side (model.md section 5):
 *   p* = p + dt R(t, p),  p_new = p/2 + (p* + dt R(t + dt, p*))/2,
 * and costs exactly 2 RHS evaluations per step. Both pressure forms. And it
 * is bit for bit the arithmetic of ARKStep's serial vector kernels,
 * p_new = (p + (dt/2) k1) + (dt/2) k2 with p* = p + dt k1: the integrator runs
 * its vector operations in the project's own loops (src/integrate/
 * nvector_ops.c), which must compute exactly what those kernels do. */
#include <stdlib.h>
#include <string.h>

#include "simulate.h"
#include "support.h"

static const char *scene_text =
    "name: tri\n"
    "species: {sizes: [1.5, 1.2, 1.0], B: [[0, 0.378125, 0.625], [-0.378125, 0, 0.3136], [-0.625, -0.3136, 0]]}\n"
    "params: {C: 2, D: 0.2, P0: 0.5}\n"
    "grid: {nz: 20}\n"
    "initial: {layers: [{top: 0.3, phi: [0.6, 0.3, 0.1]}, {top: 0.7, phi: [0.2, 0.2, 0.6]}, {top: 1, phi: [0.1, 0.8, 0.1]}]}\n"
    "time: {t_end: 0.1}\n"
    "solver: {method: heun, dt: 0.001}\n";

static void check_form(const char *form) {
  char set_form[64];
  snprintf(set_form, sizeof set_form, "flux.pressure=%s", form);
  const char *sets[] = {set_form};
  sc_scene *s = t_scene(scene_text, sets, 1);
  const sc_config *c = sc_scene_config(s);
  sc_operator op;
  EXPECT(sc_operator_init(&op, c) == 0, "operator");
  const int m = op.phys.m, n = c->n;
  const long neq = sc_operator_size(&op);
  double *y = malloc((size_t)neq * sizeof *y), *p = malloc((size_t)neq * sizeof *p), *q = malloc((size_t)neq * sizeof *q);
  double *k1 = malloc((size_t)neq * sizeof *k1), *k2 = malloc((size_t)neq * sizeof *k2), *ps = malloc((size_t)neq * sizeof *ps);
  double *r = malloc((size_t)neq * sizeof *r);
  for (int i = 0; i < c->nz; i++)
    for (int k = 0; k < m; k++) y[(size_t)i * m + k] = c->phi0[(size_t)i * n + k];
  memcpy(p, y, (size_t)neq * sizeof *p);
  memcpy(q, y, (size_t)neq * sizeof *q);
  memcpy(r, y, (size_t)neq * sizeof *r);

  const sc_integrator_config icfg = {.method = SC_METHOD_HEUN, .dt = c->dt};
  sc_ode ode;
  sc_ode_from_operator(&op, &ode);
  sc_integrator *it = NULL;
  char err[768];
  EXPECT(sc_integrator_create(&icfg, &ode, 0, y, &it, err, sizeof err) == 0, "%s", err);
  const double dt = c->dt;
  long rhs_at[3] = {0};
  double max_model = 0, max_sum = 0, max_ark = 0;
  for (int block = 1; block <= 2; block++) {
    EXPECT(sc_integrator_advance(it, block * 0.1, NULL, NULL, err, sizeof err) == 0, "%s", err);
    rhs_at[block] = op.rhs_evals;
    /* hand loops, on their own operator calls (not counted against ARKODE) */
    const long before = op.rhs_evals;
    for (int step = 0; step < 100; step++) {
      const double t = ((block - 1) * 100 + step) * dt;
      /* model.md form */
      sc_operator_rhs(&op, t, p, k1, SC_PART_ALL);
      for (long j = 0; j < neq; j++) ps[j] = p[j] + dt * k1[j];
      sc_operator_rhs(&op, t + dt, ps, k2, SC_PART_ALL);
      for (long j = 0; j < neq; j++) p[j] = p[j] / 2 + (ps[j] + dt * k2[j]) / 2;
      /* Butcher form y + dt (k1 + k2)/2 */
      sc_operator_rhs(&op, t, q, k1, SC_PART_ALL);
      for (long j = 0; j < neq; j++) ps[j] = q[j] + dt * k1[j];
      sc_operator_rhs(&op, t + dt, ps, k2, SC_PART_ALL);
      for (long j = 0; j < neq; j++) q[j] = q[j] + dt * (0.5 * k1[j] + 0.5 * k2[j]);
      /* ARKStep's arithmetic: stage z = y + (h a21) k1, then y + (h b1) k1 + (h b2) k2 in that order */
      sc_operator_rhs(&op, t, r, k1, SC_PART_ALL);
      for (long j = 0; j < neq; j++) ps[j] = r[j] + dt * k1[j];
      sc_operator_rhs(&op, t + dt, ps, k2, SC_PART_ALL);
      for (long j = 0; j < neq; j++) r[j] = (r[j] + dt * 0.5 * k1[j]) + dt * 0.5 * k2[j];
    }
    op.rhs_evals = before;
    const double *ya = sc_integrator_state(it);
    const double dm = t_maxdiff(ya, p, (size_t)neq), ds = t_maxdiff(ya, q, (size_t)neq);
    if (dm > max_model) max_model = dm;
    if (ds > max_sum) max_sum = ds;
    for (long j = 0; j < neq; j++)
      if (ya[j] != r[j]) max_ark = fmax(max_ark, fabs(ya[j] - r[j]) + 1e-300); /* any difference counts */
  }
  sc_integrator_stats st;
  sc_integrator_get_stats(it, &st);
  printf("%s form: 200 steps, ARKODE vs hand Heun: max diff %.3g (p/2 + (p* + dt k2)/2), %.3g (p + dt(k1+k2)/2); "
         "RHS evaluations %ld after 100 steps, %ld after 200\n",
         form, max_model, max_sum, rhs_at[1], rhs_at[2]);
  EXPECT(st.steps == 200, "steps %ld", st.steps);
  EXPECT(max_model <= 1e-14, "ARKODE Heun differs from the hand loop by %.3g", max_model);
  EXPECT(max_sum <= 1e-15, "ARKODE Heun differs from the Butcher-form hand loop by %.3g", max_sum);
  printf("%s form: ARKODE vs ARKStep's arithmetic by hand: %s\n", form, max_ark == 0 ? "bit-identical" : "differs");
  EXPECT(max_ark == 0, "ARKODE Heun differs from ARKStep's own arithmetic done by hand by %.3g", max_ark);
  /* exactly 2 per step; ARKODE evaluates f(t0, y0) once before the first step */
  EXPECT(rhs_at[2] - rhs_at[1] == 200, "100 steps made %ld RHS evaluations", rhs_at[2] - rhs_at[1]);
  EXPECT(rhs_at[1] == 201, "the first 100 steps made %ld RHS evaluations", rhs_at[1]);
  EXPECT(st.rhs_explicit == op.rhs_evals && st.rhs_implicit == 0, "ARKODE counts %ld + %ld, the operator %ld",
         st.rhs_explicit, st.rhs_implicit, op.rhs_evals);
  sc_integrator_free(&it);
  sc_operator_free(&op);
  free(y);
  free(p);
  free(q);
  free(k1);
  free(k2);
  free(ps);
  free(r);
  sc_scene_free(&s);
}

int main(void) {
  check_form("total");
  check_form("thesis");
  check_form("off");
  return t_finish("test_heun_parity");
}
