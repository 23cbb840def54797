/* segcrush fit against data made here from known parameters: noise-free
 * data recovered to 1e-6 relative (at z off the cell centres: the model is
 * the cell holding z, so a value copied from that cell fits exactly);
 * 1 % noise recovered within 3 standard errors, the standard errors within
 * a factor 2 of the linearised ones computed here with this test's own
 * central differences; the same numbers and fit.csv with 1 and 2 workers;
 * a parameter at its bound reported at_bound; two constants that enter only
 * as their product flagged; observables data (centroid, segregation
 * distance) recovered; a Jacobian step into an invalid scene
 * (|B| > 1) a rejected row of fit.csv, not a crash; a stop request ends
 * after one evaluation with fit.json and best/ written; a bad data row
 * refused with its file:line:col and nothing written; 2D data with an x
 * column (fit_2d). Run in a scratch directory. */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "fit/fit.h"
#include "support.h"

#define NZ 12
static const char *scene_fmt =
    "name: fit_bi\n"
    "constants: {a: 0.5, b: 0.2}\n"
    "species: {sizes: [2, 1], names: [large, small], law: {alpha: 0.2, s0: 4}}\n"
    "flux: {pressure: total}\n"
    "params: {C: 2, D: %s, P0: 0.2}\n"
    "grid: {nz: 12}\n"
    "initial: {phi: [0.5, 0.5]}\n"
    "time: {t_end: 0.5, output_dt: 0.1}\n"
    "solver: {method: erk, rtol: 1e-9, atol: 1e-12}\n"
    "observe: [{name: rise, kind: centroid, species: large}, {name: dseg, kind: segregation_distance}]\n";

static void write_scene(const char *D) {
  char text[1024];
  snprintf(text, sizeof text, scene_fmt, D);
  FILE *f = fopen("base.yaml", "w");
  if (!f || fputs(text, f) < 0 || fclose(f)) exit(1);
}

static void write_file(const char *path, const char *text) {
  FILE *f = fopen(path, "w");
  if (!f || fputs(text, f) < 0 || fclose(f)) {
    fprintf(stderr, "cannot write %s\n", path);
    exit(1);
  }
}

/* phi of every output (6 x NZ x 2) of the scene with sets, in memory */
static double *run_phi(const char *const *sets, size_t nsets) {
  char err[2048];
  sc_scene *s = NULL;
  if (sc_scene_load("base.yaml", sets, nsets, &s, err, sizeof err) != SC_OK) {
    fprintf(stderr, "%s\n", err);
    exit(1);
  }
  sc_results *r = NULL;
  sc_run_report rep;
  const sc_run_options o = {.quiet = 1};
  if (sc_run_collect(s, &o, 0, &r, &rep, err, sizeof err) != SC_OK || sc_results_outputs(r) != 6) {
    fprintf(stderr, "run failed: %s\n", err);
    exit(1);
  }
  double *phi = malloc(6 * NZ * 2 * sizeof *phi);
  memcpy(phi, sc_results_phi(r), 6 * NZ * 2 * sizeof *phi);
  sc_results_free(&r);
  sc_scene_free(&s);
  return phi;
}

static double *run_at(double D, double alpha) {
  char a[64], b[64];
  snprintf(a, sizeof a, "params.D=%.17g", D);
  snprintf(b, sizeof b, "species.law.alpha=%.17g", alpha);
  const char *sets[] = {a, b};
  return run_phi(sets, 2);
}

/* a fixed-seed generator: xorshift64* and Box-Muller */
static uint64_t rng_state = 0x9e3779b97f4a7c15ull;
static double uniform01(void) {
  rng_state ^= rng_state >> 12, rng_state ^= rng_state << 25, rng_state ^= rng_state >> 27;
  return ((double)((rng_state * 2685821657736338717ull) >> 11) + 0.5) / 9007199254740992.0;
}
static double gauss(void) { return sqrt(-2 * log(uniform01())) * cos(6.283185307179586 * uniform01()); }

/* data of species large at t = 0.1 .. 0.5 in every cell, at z = (i + 0.8)/nz
 * (off the centre, inside cell i); noise: relative sd (0: none), with a
 * sigma column when noise > 0 */
static void write_data(const char *path, const double *phi, double noise) {
  FILE *f = fopen(path, "w");
  fprintf(f, noise > 0 ? "t,z,species,value,sigma\n" : "# noise-free\nt,z,species,value\n");
  for (int k = 1; k <= 5; k++)
    for (int i = 0; i < NZ; i++) {
      const double v = phi[((size_t)k * NZ + i) * 2 + 0];
      if (noise > 0) fprintf(f, "%.17g,%.17g,large,%.17g,%.17g\n", 0.1 * k, (i + 0.8) / NZ, v * (1 + noise * gauss()), noise * v);
      else fprintf(f, "%.17g,%.17g,large,%.17g\n", 0.1 * k, (i + 0.8) / NZ, v);
    }
  fclose(f);
}

static int run_fit(const char *fit_text, const char *out, int jobs, sc_fit_result *res, const volatile sig_atomic_t *stop) {
  write_file("fit.yaml", fit_text);
  sc_fit_options o = {.out_dir = out, .jobs = jobs, .quiet = 1, .stop = stop};
  char err[4096];
  const int rc = sc_fit_run("fit.yaml", &o, res, err, sizeof err);
  if (rc && rc != 130) fprintf(stderr, "fit %s: rc %d: %s\n", out, rc, err);
  return rc;
}

static char *slurp(const char *path) {
  FILE *f = fopen(path, "rb");
  if (!f) return NULL;
  fseek(f, 0, SEEK_END);
  const long n = ftell(f);
  fseek(f, 0, SEEK_SET);
  char *b = calloc((size_t)n + 1, 1);
  if (fread(b, 1, (size_t)n, f) != (size_t)n) b[0] = 0;
  fclose(f);
  return b;
}

static int exists(const char *path) {
  struct stat sb;
  return stat(path, &sb) == 0;
}

static const char *fit_two =
    "scene: base.yaml\ndata: data.csv\n"
    "free:\n"
    "  params.D: {start: 0.05, min: 0.001, max: 1.0}\n"
    "  species.law.alpha: {start: 0.12, min: 0.01, max: 0.24}\n"
    "options: {max_evals: 200, method: lm}\n";

/* A tiny 2D box (3 columns of 6 cells, a patch in the first column, so the
 * columns differ): noise-free data of every cell of every column at
 * off-centre (x, z), and at x = lx and z = 1 (the last column's top cell),
 * fitted back to 1e-6 relative with chi2 ~ 0 (a datum compared with another
 * column than the one holding its x would not fit); residuals.csv names the
 * column and cell; the pictures drawn from best/field.csv. A 1D scene given
 * an x column, and the 2D scene given none, are refused at their place. */
static void fit_2d(void) {
  write_file("box.yaml", "name: fit_box\n"
                         "species: {sizes: [2, 1], names: [large, small], law: {alpha: 0.2, s0: 4}}\n"
                         "flux: {pressure: total}\n"
                         "params: {C: 2, D: 0.1, P0: 0.2}\n"
                         "grid: {nz: 6, nx: 3, lx: 1.5}\n"
                         "initial: {phi: [0.5, 0.5], patches: [{x: [0, 0.5], z: [0.4, 1], phi: [0.8, 0.2]}]}\n"
                         "time: {t_end: 0.3, output_dt: 0.1}\n"
                         "solver: {method: erk, rtol: 1e-9, atol: 1e-12}\n");
  char err[2048];
  sc_scene *s = NULL;
  sc_results *res = NULL;
  sc_run_report rep;
  const sc_run_options ro = {.quiet = 1};
  if (sc_scene_load("box.yaml", NULL, 0, &s, err, sizeof err) || sc_run_collect(s, &ro, 0, &res, &rep, err, sizeof err) ||
      !sc_results_field(res) || sc_results_outputs(res) != 4) {
    fprintf(stderr, "2D truth: %s\n", err);
    exit(1);
  }
  const double *field = sc_results_field(res); /* outputs x (column, cell) x species */
  FILE *f = fopen("box.csv", "w");
  fprintf(f, "species,value,z,t,x\n");
  int rows = 0;
  double first_col0 = 0, first_col2 = 0;
  for (int k = 1; k <= 3; k++)
    for (int j = 0; j < 3; j++)
      for (int i = 0; i < 6; i++) {
        const double v = field[(((size_t)k * 3 + j) * 6 + i) * 2];
        fprintf(f, "large,%.17g,%.17g,%.17g,%.17g\n", v, (i + 0.8) / 6, 0.1 * k, (j + 0.7) * 0.5), rows++;
        if (k == 3 && i == 5 && j == 0) first_col0 = v;
        if (k == 3 && i == 5 && j == 2) first_col2 = v;
      }
  fprintf(f, "large,%.17g,1,0.3,1.5\n", field[((3 * 3 + 2) * 6 + 5) * 2]), rows++;
  fclose(f);
  EXPECT(fabs(first_col0 - first_col2) > 1e-3, "the columns do not differ (%g, %g): the test cannot tell them apart", first_col0,
         first_col2);
  sc_results_free(&res);
  sc_scene_free(&s);
  const char *fit_box = "scene: box.yaml\ndata: box.csv\nfree:\n  params.D: {start: 0.05, min: 0.001, max: 1.0}\n"
                        "  species.law.alpha: {start: 0.12, min: 0.01, max: 0.24}\n";
  write_file("fit.yaml", fit_box);
  sc_fit_options o = {.out_dir = "box", .jobs = 2, .quiet = 1, .plot = 1};
  sc_fit_result r;
  char e[4096];
  EXPECT(sc_fit_run("fit.yaml", &o, &r, e, sizeof e) == 0, "2D fit: %s", e);
  EXPECT(fabs(r.value[0] / 0.1 - 1) < 1e-6 && fabs(r.value[1] / 0.2 - 1) < 1e-6 && r.chi2 < 1e-16,
         "2D: D %.17g, alpha %.17g, chi2 %g", r.value[0], r.value[1], r.chi2);
  char *rc = slurp("box/residuals.csv");
  EXPECT(rc && !strncmp(rc, "t,x,z,species,column,cell,", 26) && strstr(rc, "\n0.29999999999999999,1.5,1,large,2,5,"),
         "residuals.csv of the 2D fit: %.80s", rc ? rc : "(none)");
  free(rc);
  EXPECT(exists("box/best/field.csv") && exists("box/plots/fit_t0.1.png") && exists("box/plots/residuals.png"),
         "2D: best/field.csv or the pictures missing");
  /* refused: an x column for the 1D scene, none for the 2D one */
  write_file("x1d.csv", "t,x,z,species,value\n0.1,0.5,0.5,large,0.5\n");
  write_file("fit.yaml", "scene: base.yaml\ndata: x1d.csv\nfree:\n  params.D: {start: 0.05}\n");
  sc_fit_options refused = {.out_dir = "refused2d", .jobs = 1, .quiet = 1};
  EXPECT(sc_fit_run("fit.yaml", &refused, NULL, e, sizeof e) == 2 && strstr(e, "x1d.csv:1:3: error: an x column"), "1D with x: %s",
         e);
  write_file("nox.csv", "t,z,species,value\n0.1,0.5,large,0.5\n");
  write_file("fit.yaml", "scene: box.yaml\ndata: nox.csv\nfree:\n  params.D: {start: 0.05}\n");
  EXPECT(sc_fit_run("fit.yaml", &refused, NULL, e, sizeof e) == 2 && strstr(e, "nox.csv:1:1: error: the column 'x' is missing"),
         "2D without x: %s", e);
  write_file("farx.csv", "t,x,z,species,value\n0.1,0.5,0.5,large,0.5\n0.2,1.6,0.5,large,0.5\n");
  write_file("fit.yaml", "scene: box.yaml\ndata: farx.csv\nfree:\n  params.D: {start: 0.05}\n");
  EXPECT(sc_fit_run("fit.yaml", &refused, NULL, e, sizeof e) == 2 && strstr(e, "farx.csv:3:5: error: x = 1.6 is outside"),
         "x outside the box: %s", e);
  EXPECT(!exists("refused2d"), "a refused 2D fit wrote its directory");
}

int main(void) {
  write_scene("0.1");
  const double D0 = 0.1, A0 = 0.2;
  double *truth = run_at(D0, A0);

  /* noise-free, with 1 and 2 workers */
  write_data("data.csv", truth, 0);
  sc_fit_result r1, r2;
  EXPECT(run_fit(fit_two, "nf1", 1, &r1, NULL) == 0, "noise-free fit did not converge");
  EXPECT(run_fit(fit_two, "nf2", 2, &r2, NULL) == 0, "noise-free fit -j 2 did not converge");
  EXPECT(fabs(r1.value[0] / D0 - 1) < 1e-6, "D = %.17g, truth %g", r1.value[0], D0);
  EXPECT(fabs(r1.value[1] / A0 - 1) < 1e-6, "alpha = %.17g, truth %g", r1.value[1], A0);
  EXPECT(r1.chi2 < 1e-16, "noise-free chi2 %g: the cell holding z should reproduce its value exactly", r1.chi2);
  EXPECT(memcmp(r1.value, r2.value, sizeof r1.value) == 0 && r1.chi2 == r2.chi2 && r1.evaluations == r2.evaluations,
         "-j 1 and -j 2 differ: %.17g %.17g / %.17g %.17g", r1.value[0], r2.value[0], r1.value[1], r2.value[1]);
  char *c1 = slurp("nf1/fit.csv"), *c2 = slurp("nf2/fit.csv");
  EXPECT(c1 && c2 && strcmp(c1, c2) == 0, "fit.csv differs between -j 1 and -j 2");
  free(c1), free(c2);
  EXPECT(exists("nf1/best/column.csv") && exists("nf1/fit.json"), "best/ or fit.json missing");
  {
    /* residuals.csv: every datum, its cell, and the best run's value there */
    FILE *f = fopen("nf1/residuals.csv", "r");
    char line[512];
    int rows = 0, bad = 0;
    if (f && fgets(line, sizeof line, f))
      while (fgets(line, sizeof line, f)) {
        double t, z, value, sigma, model, resid;
        int cell;
        if (sscanf(line, "%lf,%lf,large,%d,%lf,%lf,%lf,%lf", &t, &z, &cell, &value, &sigma, &model, &resid) != 7 ||
            cell != rows % NZ || fabs(model - truth[((size_t)(rows / NZ + 1) * NZ + cell) * 2]) > 1e-9)
          bad++;
        rows++;
      }
    if (f) fclose(f);
    EXPECT(rows == 5 * NZ && bad == 0, "residuals.csv: %d rows, %d wrong", rows, bad);
  }

  /* 1 % noise: within 3 standard errors, which agree with this test's linearisation */
  write_data("data.csv", truth, 0.01);
  sc_fit_result rn;
  EXPECT(run_fit(fit_two, "noisy", 2, &rn, NULL) == 0, "noisy fit did not converge");
  const double p0[2] = {D0, A0};
  /* J_ij = d(model_i / sigma_i)/dp_j by central differences at the truth;
   * sigma_i as in the data file (1 % of the noise-free value) */
  double J[5 * NZ][2];
  for (int j = 0; j < 2; j++) {
    const double h = 1e-4 * p0[j];
    double *up = run_at(D0 + (j == 0 ? h : 0), A0 + (j == 1 ? h : 0));
    double *dn = run_at(D0 - (j == 0 ? h : 0), A0 - (j == 1 ? h : 0));
    for (int k = 1; k <= 5; k++)
      for (int i = 0; i < NZ; i++) {
        const size_t at = ((size_t)k * NZ + i) * 2;
        J[(k - 1) * NZ + i][j] = (up[at] - dn[at]) / (2 * h) / (0.01 * truth[at]);
      }
    free(up), free(dn);
  }
  double a = 0, b = 0, c = 0;
  for (int i = 0; i < 5 * NZ; i++) a += J[i][0] * J[i][0], b += J[i][0] * J[i][1], c += J[i][1] * J[i][1];
  const double det = a * c - b * b;
  const double se_lin[2] = {sqrt(c / det), sqrt(a / det)};
  for (int j = 0; j < 2; j++) {
    EXPECT(fabs(rn.value[j] - p0[j]) <= 3 * rn.stderr_[j], "%s = %.6g, truth %.6g, stderr %.3g", rn.names[j], rn.value[j], p0[j],
           rn.stderr_[j]);
    EXPECT(rn.stderr_[j] > se_lin[j] / 2 && rn.stderr_[j] < 2 * se_lin[j], "%s: stderr %.4g, linearised %.4g", rn.names[j],
           rn.stderr_[j], se_lin[j]);
    EXPECT(rn.determined[j] && !rn.at_bound[j], "%s flagged", rn.names[j]);
  }
  EXPECT(fabs(rn.chi2 / (double)rn.dof - 1) < 0.6, "chi2/dof %.3g for 1 %% noise with its sigma", rn.chi2 / (double)rn.dof);

  /* D's range ends below the truth: at its bound, no standard error */
  write_data("data.csv", truth, 0);
  sc_fit_result rb;
  run_fit("scene: base.yaml\ndata: data.csv\nfree:\n  params.D: {start: 0.05, min: 0.01, max: 0.08}\n"
          "  species.law.alpha: {start: 0.12, min: 0.01, max: 0.24}\n",
          "bound", 1, &rb, NULL);
  EXPECT(rb.at_bound[0] && fabs(rb.value[0] - 0.08) < 1e-4 * 0.07, "D = %.17g, at_bound %d", rb.value[0], rb.at_bound[0]);
  EXPECT(isnan(rb.stderr_[0]) && !rb.at_bound[1] && isfinite(rb.stderr_[1]), "at bound: stderr %g / %g", rb.stderr_[0], rb.stderr_[1]);

  /* D = a b: only the product is determined */
  write_scene("\"a*b\"");
  sc_fit_result rd;
  run_fit("scene: base.yaml\ndata: data.csv\nfree:\n  constants.a: {start: 0.3}\n  constants.b: {start: 0.25}\n", "degenerate", 2, &rd,
          NULL);
  EXPECT(!rd.determined[0] && !rd.determined[1], "a and b reported determined: stderr %g, %g", rd.stderr_[0], rd.stderr_[1]);
  EXPECT(rd.singular || fabs(rd.correlation[0][1]) > 0.99, "neither singular nor correlated: %g", rd.correlation[0][1]);
  EXPECT(fabs(rd.value[0] * rd.value[1] / 0.1 - 1) < 1e-6, "a b = %.17g, truth 0.1", rd.value[0] * rd.value[1]);
  char *dj = slurp("degenerate/fit.json");
  EXPECT(dj && strstr(dj, "\"determined\": false") && strstr(dj, "\"stderr\": null"), "fit.json does not flag the pair");
  free(dj);
  write_scene("0.1");

  /* alpha starts at 0.25, where B = 4 alpha = 1: the forward difference step
   * makes |B| > 1, a rejected row; the backward one carries on */
  sc_fit_result rr;
  EXPECT(run_fit("scene: base.yaml\ndata: data.csv\nfree:\n  params.D: {start: 0.05, min: 0.001, max: 1.0}\n"
                 "  species.law.alpha: {start: 0.25}\n",
                 "rejected", 1, &rr, NULL) == 0,
         "fit with a rejected step did not converge");
  EXPECT(rr.rejected >= 1 && fabs(rr.value[1] / A0 - 1) < 1e-6, "rejected %ld, alpha %.17g", rr.rejected, rr.value[1]);
  char *rc = slurp("rejected/fit.csv");
  EXPECT(rc && strstr(rc, "|B| = "), "fit.csv does not give the reason of the rejected step");
  free(rc);

  /* observables data (in the other order of the observe: list's columns) */
  {
    char err[2048];
    sc_scene *s = NULL;
    const char *sets[] = {"params.D=0.1", "species.law.alpha=0.2"};
    sc_results *res = NULL;
    sc_run_report rep;
    const sc_run_options ro = {.quiet = 1};
    if (sc_scene_load("base.yaml", sets, 2, &s, err, sizeof err) || sc_run_collect(s, &ro, 0, &res, &rep, err, sizeof err)) {
      fprintf(stderr, "%s\n", err);
      return 1;
    }
    const double *ob = sc_results_observables(res);
    FILE *f = fopen("obs.csv", "w");
    fprintf(f, "observable,t,value\n");
    for (int k = 1; k <= 5; k++) fprintf(f, "dseg,%.17g,%.17g\nrise,%.17g,%.17g\n", 0.1 * k, ob[k * 2 + 1], 0.1 * k, ob[k * 2]);
    fclose(f);
    sc_results_free(&res);
    sc_scene_free(&s);
    sc_fit_result ro2;
    EXPECT(run_fit("scene: base.yaml\nobservables: obs.csv\nfree:\n  params.D: {start: 0.05, min: 0.001, max: 1.0}\n"
                   "  species.law.alpha: {start: 0.12, min: 0.01, max: 0.24}\n",
                   "observables", 2, &ro2, NULL) == 0,
           "observables fit did not converge");
    EXPECT(fabs(ro2.value[0] / D0 - 1) < 1e-6 && fabs(ro2.value[1] / A0 - 1) < 1e-6, "observables: D %.17g, alpha %.17g",
           ro2.value[0], ro2.value[1]);
  }

  /* a stop request: one evaluation, then the best so far written */
  volatile sig_atomic_t stop = 2;
  sc_fit_result rs;
  EXPECT(run_fit(fit_two, "stopped", 1, &rs, &stop) == 130, "stopped fit: not 128 + SIGINT");
  EXPECT(rs.status == SC_FIT_INTERRUPTED && rs.evaluations == 1, "status %d after %ld evaluations", rs.status, rs.evaluations);
  EXPECT(exists("stopped/fit.json") && exists("stopped/best/column.csv"), "stopped: fit.json or best/ missing");

  /* a bad data row: its file:line:col, nothing written */
  write_file("data.csv", "t,z,species,value\n0.1,0.5,large,0.5\n0.2,0.5,largest,0.5\n");
  sc_fit_options o = {.out_dir = "refused", .jobs = 1, .quiet = 1};
  char err[4096];
  write_file("fit.yaml", fit_two);
  EXPECT(sc_fit_run("fit.yaml", &o, NULL, err, sizeof err) == 2 && strstr(err, "data.csv:3:9: error:"), "got: %s", err);
  EXPECT(!exists("refused"), "a refused fit wrote its directory");
  write_file("fit.yaml", "scene: base.yaml\ndata: data.csv\nfree:\n  params.D: {start: 2, min: 0, max: 1}\n");
  EXPECT(sc_fit_run("fit.yaml", &o, NULL, err, sizeof err) == 2 && strstr(err, "fit.yaml:4:21: error:"), "got: %s", err);
  free(truth);
  fit_2d();
  return t_finish("fit");
}
