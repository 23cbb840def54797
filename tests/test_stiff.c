/* The stiff integrators (imex and bdf, for high confining pressure):
 *  - every case of cases/stiff (P0 10, 100, 1000; nz 100, 400; 2 and 10
 *    species; sharp layers) completes with imex and bdf: no NaN, phi within
 *    [-phi_tol, 1 + phi_tol], sum phi = 1 within 10 rtol, per-species mass
 *    within 1e-10 relative;
 *  - imex at rtol 1e-3 on the P0 = 1000 ten-species case stays bounded and
 *    is within 10x its tolerance of a tight bdf reference;
 *  - imex at rtol 1e-2 on the P0 = 1000 bi-disperse column is within 1e-6
 *    of a tight bdf reference (no Newton error left in the solution);
 *  - imex and bdf agree with a tight erk reference on the non-stiff default
 *    scene to within 10x their tolerance. */
#include <stdlib.h>
#include <string.h>

#include "support.h"

static char *read_file(const char *path) {
  FILE *f = fopen(path, "rb");
  if (!f) {
    fprintf(stderr, "FAIL: cannot open %s\n", path);
    exit(1);
  }
  static char buf[1 << 16];
  const size_t len = fread(buf, 1, sizeof buf - 1, f);
  fclose(f);
  buf[len] = 0;
  char *s = malloc(len + 1);
  memcpy(s, buf, len + 1);
  return s;
}

static double max_frames_diff(const double *a, const double *b, long nout, size_t frame) {
  return t_maxdiff(a, b, (size_t)nout * frame);
}

static void stiff_case(const char *dir, const char *name, const char *method) {
  char path[512], set[64];
  snprintf(path, sizeof path, "%s/%s.yaml", dir, name);
  snprintf(set, sizeof set, "solver.method=%s", method);
  char *text = read_file(path);
  const char *sets[] = {set};
  sc_scene *s = t_scene(text, sets, 1);
  const sc_config *c = sc_scene_config(s);
  long nout = 0;
  sc_run_report rep;
  double *h = t_history(s, &nout, &rep);
  const size_t frame = (size_t)c->nz * c->n;
  double lo = 1, hi = 0, sum_err = 0, drift = 0;
  for (long k = 0; k < nout; k++)
    for (int i = 0; i < c->nz; i++) {
      double sum = 0;
      for (int q = 0; q < c->n; q++) {
        const double v = h[k * frame + (size_t)i * c->n + q];
        lo = fmin(lo, v);
        hi = fmax(hi, v);
        sum += v;
      }
      sum_err = fmax(sum_err, fabs(sum - 1));
    }
  for (int q = 0; q < c->n; q++) {
    double m0 = 0, m1 = 0;
    for (int i = 0; i < c->nz; i++) {
      m0 += h[(size_t)i * c->n + q];
      m1 += h[(nout - 1) * frame + (size_t)i * c->n + q];
    }
    drift = fmax(drift, fabs(m1 - m0) / m0);
  }
  printf("%-18s %-4s: %s in %5ld steps, %6.3f s; phi in [%.2e, %.6f], |sum - 1| %.2e, mass drift %.2e\n", name,
         method, rep.status == SC_OK ? "done" : "FAILED", rep.steps, rep.wall_seconds, lo, hi, sum_err, drift);
  EXPECT(rep.status == SC_OK, "%s %s: %s", name, method, rep.reason);
  EXPECT(nout == 11, "%s %s: %ld outputs", name, method, nout);
  EXPECT(lo >= -c->phi_tol && hi <= 1 + c->phi_tol, "%s %s: phi in [%g, %g]", name, method, lo, hi);
  EXPECT(sum_err <= 10 * c->rtol, "%s %s: sum phi - 1 = %.3g", name, method, sum_err);
  EXPECT(drift <= 1e-10, "%s %s: mass drift %.3g", name, method, drift);
  free(h);
  free(text);
  sc_scene_free(&s);
}

/* A case run with the loose settings against a tight reference of the same
 * case: the max difference over all outputs, both reports, and the loose
 * run's outputs (caller frees h). */
typedef struct against {
  double err;
  long nout;
  size_t cells; /* values per output frame */
  sc_run_report loose, tight;
  double *h;
} against;

static against run_against(const char *dir, const char *name, const char *const *loose, size_t nloose,
                           const char *const *tight, size_t ntight) {
  char path[512];
  snprintf(path, sizeof path, "%s/%s.yaml", dir, name);
  char *text = read_file(path);
  sc_scene *sl = t_scene(text, loose, nloose), *st = t_scene(text, tight, ntight);
  against a;
  long n2 = 0;
  a.h = t_history(sl, &a.nout, &a.loose);
  double *h2 = t_history(st, &n2, &a.tight);
  const sc_config *c = sc_scene_config(sl);
  a.cells = (size_t)c->nz * c->n;
  a.err = n2 == a.nout ? max_frames_diff(a.h, h2, a.nout, a.cells) : INFINITY;
  free(h2), free(text);
  sc_scene_free(&sl);
  sc_scene_free(&st);
  return a;
}

int main(int argc, char **argv) {
  const char *dir = argc > 1 ? argv[1] : "cases/stiff";
  const char *names[] = {"bi_P10_nz100", "bi_P10_nz400", "bi_P100_nz100", "bi_P100_nz400", "bi_P1000_nz100",
                         "bi_P1000_nz400", "ten_P10_nz100", "ten_P10_nz400", "ten_P100_nz100", "ten_P100_nz400",
                         "ten_P1000_nz100", "ten_P1000_nz400"};
  for (size_t k = 0; k < sizeof names / sizeof names[0]; k++) {
    stiff_case(dir, names[k], "imex");
    stiff_case(dir, names[k], "bdf");
  }

  /* imex at large steps on the hardest case, against a tight bdf reference */
  {
    const char *loose[] = {"solver.rtol=1e-3", "solver.atol=1e-6", "solver.phi_tol=1e-3"};
    const char *tight[] = {"solver.method=bdf", "solver.rtol=1e-9", "solver.atol=1e-12"};
    const against a = run_against(dir, "ten_P1000_nz400", loose, 3, tight, 3);
    double lo = 1, hi = 0;
    for (size_t j = 0; j < (size_t)a.nout * a.cells; j++) lo = fmin(lo, a.h[j]), hi = fmax(hi, a.h[j]);
    printf("ten_P1000_nz400 imex rtol 1e-3: %ld steps (last %.3g), max error %.3g against bdf rtol 1e-9 (%ld steps), "
           "phi in [%.3g, 1 + %.3g]\n",
           a.loose.steps, a.loose.last_step, a.err, a.tight.steps, lo, hi - 1);
    EXPECT(a.loose.status == SC_OK && a.tight.status == SC_OK, "runs: %s / %s", a.loose.reason, a.tight.reason);
    EXPECT(a.err <= 10 * 1e-3, "imex at rtol 1e-3 is %.3g off", a.err);
    EXPECT(lo >= -1e-3 && hi <= 1 + 1e-3, "bounded");
    free(a.h);
  }

  /* imex at rtol 1e-2 on a P0 = 1000 column, against a tight bdf
   * reference: what the stage Newton iterations leave goes into the
   * solution (the stage values of the implicit part are deduced), so it must
   * stay below the time-stepping error. With a Jacobian refreshed at every
   * Newton-matrix update the error is 5e-8; with ARKODE's default age of 51
   * steps, 2.7e-5 (SC_JACOBIAN_FREQUENCY sets the age, to check that this
   * test fails then) */
  {
    char jf[64];
    snprintf(jf, sizeof jf, "solver.jacobian_frequency=%s",
             getenv("SC_JACOBIAN_FREQUENCY") ? getenv("SC_JACOBIAN_FREQUENCY") : "0");
    const char *loose[] = {"solver.rtol=1e-2", jf};
    const char *tight[] = {"solver.method=bdf", "solver.rtol=1e-10", "solver.atol=1e-13"};
    const against a = run_against(dir, "bi_P1000_nz100", loose, 2, tight, 3);
    printf("bi_P1000_nz100 imex rtol 1e-2 (%s): %ld steps, %ld Newton failures, max error %.3g against bdf rtol "
           "1e-10\n",
           jf, a.loose.steps, a.loose.conv_fails, a.err);
    EXPECT(a.loose.status == SC_OK && a.tight.status == SC_OK, "runs: %s / %s", a.loose.reason, a.tight.reason);
    EXPECT(a.err <= 1e-6, "imex at rtol 1e-2 on bi_P1000_nz100 is %.3g off", a.err);
    free(a.h);
  }

  /* non-stiff: the default scene, imex and bdf against a tight erk reference */
  {
    char err[1024];
    const char *ref_sets[] = {"solver.method=erk", "solver.rtol=1e-11", "solver.atol=1e-14"};
    sc_scene *sr = NULL;
    EXPECT(sc_scene_load(NULL, ref_sets, 3, &sr, err, sizeof err) == 0, "%s", err);
    long nr;
    double *href = t_history(sr, &nr, NULL);
    const sc_config *c = sc_scene_config(sr);
    const char *methods[] = {"imex", "bdf"};
    for (int k = 0; k < 2; k++) {
      char set[64];
      snprintf(set, sizeof set, "solver.method=%s", methods[k]);
      const char *sets[] = {set, "solver.rtol=1e-6", "solver.atol=1e-9"};
      sc_scene *s = NULL;
      sc_scene_load(NULL, sets, 3, &s, err, sizeof err);
      long n;
      sc_run_report rep;
      double *hm = t_history(s, &n, &rep);
      const double e = n == nr ? max_frames_diff(hm, href, n, (size_t)c->nz * c->n) : INFINITY;
      printf("default scene, %s at rtol 1e-6: %ld steps, max difference from erk (rtol 1e-11) %.3g\n", methods[k],
             rep.steps, e);
      EXPECT(e <= 10 * 1e-6, "%s differs from the erk reference by %.3g", methods[k], e);
      free(hm);
      sc_scene_free(&s);
    }
    free(href);
    sc_scene_free(&sr);
  }
  return t_finish("test_stiff");
}
