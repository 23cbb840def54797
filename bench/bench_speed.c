/* Benchmark (not a test): the thesis 10-species 'realistic' case (the
 * default scene: nz = 20, 2400 Heun steps, t in [0, 2.4], C = 2, D = 0.1,
 * P0 = 0.1) in the total and thesis forms with each local speed. Prints wall
 * time, RHS evaluations, time per RHS, the share of the local speed, and the
 * max difference of the bound-speed runs from the eigen run over all outputs.
 *
 * The flux-and-speed share is measured by replay: the term's flux_speed call
 * (flux g and local speed of one state) is timed alone on the run's final
 * cell states, and that cost per call times the calls the run made (2 per
 * interior interface per RHS) is divided by the run's wall time. Best of `repeat` runs (argument 1, default 5). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "integrate/integrator.h"
#include "numerics/kt.h"
#include "numerics/speed.h"
#include "physics/segregation.h"
#include "scene/scene.h"
#include "simulate.h"

static double now(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

typedef struct {
  double wall, per_rhs, fluxspeed_share, speed_share;
  long rhs_evals;
  double *history; /* outputs x nz x n */
} result;

static result run(const char *form, const char *speed, int repeat) {
  char a[64], b[64], err[1024];
  snprintf(a, sizeof a, "flux.pressure=%s", form);
  snprintf(b, sizeof b, "solver.local_speed=%s", speed);
  const char *sets[] = {a, b};
  sc_scene *s = NULL;
  if (sc_scene_load(NULL, sets, 2, &s, err, sizeof err)) {
    fprintf(stderr, "%s\n", err);
    exit(2);
  }
  const sc_config *c = sc_scene_config(s);
  const long nout = lround(c->t_end / c->output_dt);
  const size_t nzn = (size_t)c->nz * c->n;
  result r = {.wall = 1e300, .history = malloc((size_t)(nout + 1) * nzn * sizeof(double))};
  for (int rep = 0; rep < repeat; rep++) {
    sc_operator op;
    sc_operator_init(&op, c);
    const int m = op.phys.m;
    const long neq = sc_operator_size(&op);
    double *y0 = malloc((size_t)neq * sizeof *y0);
    for (int i = 0; i < c->nz; i++)
      for (int k = 0; k < m; k++) y0[(size_t)i * m + k] = c->phi0[(size_t)i * c->n + k];
    sc_integrator_config icfg;
    sc_integrator_config_from(c, &icfg);
    sc_ode ode;
    sc_ode_from_operator(&op, &ode);
    sc_integrator *it = NULL;
    const double t0 = now();
    sc_integrator_create(&icfg, &ode, 0, y0, &it, err, sizeof err);
    sc_operator_full_state(&op, y0, r.history);
    for (long k = 1; k <= nout; k++) {
      if (sc_integrator_advance(it, (double)k * c->output_dt, NULL, NULL, err, sizeof err)) {
        fprintf(stderr, "%s\n", err);
        exit(1);
      }
      sc_operator_full_state(&op, sc_integrator_state(it), r.history + (size_t)k * nzn);
    }
    const double wall = now() - t0;
    if (wall < r.wall) {
      r.wall = wall;
      r.rhs_evals = op.rhs_evals;
      /* replay the speed on the final cell states */
      const double *last = r.history + (size_t)nout * nzn;
      const long calls = 100000;
      volatile double sink = 0;
      double per_call = 1e300, per_speed = 1e300; /* best of 3 replays: the VM is noisy */
      for (int replay = 0; replay < 3; replay++) {
        const double s0 = now();
        for (long j = 0; j < calls; j++)
          sink += op.convective.flux_speed(op.convective.self, last + (size_t)(j % c->nz) * c->n, op.gl);
        per_call = fmin(per_call, (now() - s0) / (double)calls);
      }
      (void)sink;
      r.fluxspeed_share = per_call * 2.0 * (c->nz - 1) * (double)op.rhs_evals / wall;
      /* the local speed alone, through the pieces it is made of */
      const sc_physics red = {c->n, c->n - 1, c->B, c->C, c->D, c->P0};
      const sc_physics *js = !strcmp(speed, "eigen") ? &red : &op.phys;
      double J[400], work[40];
      sc_eigen_work *w = sc_eigen_work_new(c->n - 1);
      for (int replay = 0; replay < 3; replay++) {
        const double s1 = now();
        for (long j = 0; j < calls; j++) {
          const double *phi = last + (size_t)(j % c->nz) * c->n;
          if (!strcmp(speed, "field")) {
            sink += sc_pairwise_field_bound(&op.pairwise, phi, work);
          } else {
            sc_pairwise_jacobian(js, phi, work, J);
            sink += !strcmp(speed, "eigen") ? sc_spectral_radius(w, J) : sc_gershgorin_bound(js->m, J);
          }
        }
        per_speed = fmin(per_speed, (now() - s1) / (double)calls);
      }
      sc_eigen_work_free(w);
      r.speed_share = per_speed * 2.0 * (c->nz - 1) * (double)op.rhs_evals / wall;
    }
    sc_integrator_free(&it);
    sc_operator_free(&op);
    free(y0);
  }
  r.per_rhs = r.wall / (double)r.rhs_evals;
  sc_scene_free(&s);
  return r;
}

int main(int argc, char **argv) {
  const int repeat = argc > 1 ? atoi(argv[1]) : 5;
  const char *forms[] = {"total", "thesis"};
  const char *speeds[] = {"eigen", "gershgorin", "field"};
  const size_t len = (size_t)241 * 20 * 10;
  printf("realistic 10-species case, nz = 20, 2400 heun steps, best of %d\n", repeat);
  printf("%-7s %-11s %9s %6s %11s %12s %16s %14s\n", "form", "speed", "wall_s", "rhs", "us_per_rhs", "speed_share",
         "flux+speed_share", "maxdiff_eigen");
  for (int f = 0; f < 2; f++) {
    result ref = {0};
    for (int k = 0; k < 3; k++) {
      result r = run(forms[f], speeds[k], repeat);
      double d = 0;
      if (k == 0) ref = r;
      else
        for (size_t j = 0; j < len; j++) d = fmax(d, fabs(r.history[j] - ref.history[j]));
      printf("%-7s %-11s %9.4f %6ld %11.3f %11.1f%% %15.1f%% %14.3g\n", forms[f], speeds[k], r.wall, r.rhs_evals,
             1e6 * r.per_rhs, 100 * r.speed_share, 100 * r.fluxspeed_share, d);
      if (k) free(r.history);
    }
    free(ref.history);
  }
  return 0;
}
