/* Benchmark (not a test): what the stiff case costs each method.
 * cases/stiff/ten_P100_nz400.yaml (P0 = 100, nz = 400, 10 species, t in
 * [0, 0.5]). Reference: bdf at rtol 1e-9. imex and bdf: the loosest of
 * rtol 1e-3 .. 1e-8 whose max error over all outputs is <= 1e-4, wall time
 * the median of 3 runs. heun at its largest stable dt: timed over `heun_steps`
 * steps (argument 2, default 2000) and extrapolated per step to t = 0.5. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "simulate.h"

static sc_scene *load(const char *path, const char *const *sets, size_t nsets) {
  FILE *f = fopen(path, "rb");
  if (!f) {
    fprintf(stderr, "cannot open %s\n", path);
    exit(2);
  }
  static char buf[1 << 16];
  const size_t len = fread(buf, 1, sizeof buf, f);
  fclose(f);
  char err[1024];
  sc_scene *s = NULL;
  if (sc_scene_load_text(buf, len, path, sets, nsets, &s, err, sizeof err)) {
    fprintf(stderr, "%s\n", err);
    exit(2);
  }
  return s;
}

static double run(sc_scene *s, sc_history *h, sc_run_report *rep) {
  char err[1024];
  h->len = 0;
  const sc_run_options opt = {.quiet = 1};
  if (sc_simulate(s, &opt, sc_history_sink, NULL, h, rep, NULL, 0, NULL, err, sizeof err)) {
    fprintf(stderr, "run failed: %s\n", err);
    return -1;
  }
  return rep->wall_seconds;
}

static int cmp(const void *a, const void *b) {
  const double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

int main(int argc, char **argv) {
  const char *path = argc > 1 ? argv[1] : "cases/stiff/ten_P100_nz400.yaml";
  const long heun_steps = argc > 2 ? atol(argv[2]) : 2000;
  const char *ref_sets[] = {"solver.method=bdf", "solver.rtol=1e-9", "solver.atol=1e-12"};
  sc_scene *sr = load(path, ref_sets, 3);
  const sc_config *c = sc_scene_config(sr);
  sc_history ref = {.frame = (size_t)c->nz * c->n}, h = ref;
  sc_run_report rep;
  run(sr, &ref, &rep);
  printf("%s: nz = %d, %d species, P0 = %g, t in [0, %g]; reference bdf rtol 1e-9 (%ld steps, %.2f s)\n", path, c->nz,
         c->n, c->P0, c->t_end, rep.steps, rep.wall_seconds);
  printf("%-5s %-8s %10s %9s %8s %9s %9s\n", "method", "rtol", "err_max", "wall_s", "steps", "rhs", "newton");
  double best[2] = {0, 0};
  const char *methods[2] = {"imex", "bdf"};
  for (int m = 0; m < 2; m++)
    for (int k = 3; k <= 8; k++) {
      char a[64], b[64], sm[64];
      snprintf(sm, sizeof sm, "solver.method=%s", methods[m]);
      snprintf(a, sizeof a, "solver.rtol=1e-%d", k);
      snprintf(b, sizeof b, "solver.atol=1e-%d", k + 3);
      const char *sets[] = {sm, a, b};
      sc_scene *s = load(path, sets, 3);
      double walls[3];
      for (int r = 0; r < 3; r++) walls[r] = run(s, &h, &rep);
      qsort(walls, 3, sizeof *walls, cmp);
      double e = 0;
      for (size_t j = 0; j < ref.len && j < h.len; j++) e = fmax(e, fabs(h.data[j] - ref.data[j]));
      printf("%-5s 1e-%-6d %10.3e %9.4f %8ld %9ld %9ld\n", methods[m], k, e, walls[1], rep.steps, rep.rhs_evals,
             rep.newton_iters);
      sc_scene_free(&s);
      if (e <= 1e-4) {
        best[m] = walls[1];
        break;
      }
    }
  /* heun at its largest stable step, timed over a short interval */
  double ld, lc;
  const double limit = sc_scene_heun_limit(c, &ld, &lc);
  char sdt[64], st[64], so[64];
  snprintf(sdt, sizeof sdt, "solver.dt=%.17g", limit);
  snprintf(st, sizeof st, "time.t_end=%.17g", limit * (double)heun_steps);
  snprintf(so, sizeof so, "time.output_dt=%.17g", limit * (double)heun_steps);
  const char *hsets[] = {"solver.method=heun", sdt, st, so};
  sc_scene *shn = load(path, hsets, 4);
  double walls[3];
  for (int r = 0; r < 3; r++) walls[r] = run(shn, &h, &rep);
  qsort(walls, 3, sizeof *walls, cmp);
  const double per_step = walls[1] / (double)heun_steps, total_steps = c->t_end / limit;
  const double heun_wall = per_step * total_steps;
  printf("heun  dt = %.3g (estimated limit: diffusion %.3g, convection %.3g): %ld steps in %.3f s, %.3g s per step;\n"
         "      extrapolated to t = %g: %.3g steps, %.4g s (%.2f h)\n",
         limit, ld, lc, heun_steps, walls[1], per_step, c->t_end, total_steps, heun_wall, heun_wall / 3600);
  for (int m = 0; m < 2; m++)
    if (best[m] > 0) printf("%s reaching max error <= 1e-4: %.4f s, %.0fx faster than heun\n", methods[m], best[m], heun_wall / best[m]);
  sc_scene_free(&shn);
  sc_scene_free(&sr);
  free(ref.data);
  free(h.data);
  return 0;
}
