/* The semi-discrete system through libsegcrush.so alone (only segcrush.h):
 * the full RHS is the explicit plus the implicit part; the CSR Jacobian of
 * the implicit part equals a central finite difference of that part, entry
 * by entry, and nothing outside its pattern is nonzero; so does the full
 * Jacobian of the whole RHS on its wider pattern; and a hand-written
 * Heun loop over sc_system_rhs gives segcrush's own heun run. Two scenes:
 * the thesis pressure form (n - 1 unknowns per cell) and the total form
 * (all n), both with the pressure term and diffusion, so the implicit part
 * is nonlinear. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "segcrush/segcrush.h"

#include "public_expect.h"

static const char *scenes[2] = {
    "name: system_thesis\n"
    "species: {sizes: [1.5, 1.2, 1.0]}\n"
    "flux: {pressure: thesis}\n"
    "params: {C: 2, D: 0.1, P0: 0.5}\n"
    "grid: {nz: 16}\n"
    "initial:\n"
    "  layers:\n"
    "    - {top: 0.5, phi: [0.1, 0.3, 0.6]}\n"
    "    - {top: 1, phi: [0.6, 0.3, 0.1]}\n"
    "time: {t_end: 0.02, output_dt: 0.01}\n"
    "solver: {method: heun, dt: 0.0005}\n",
    "name: system_total\n"
    "species: {sizes: [1.5, 1.0]}\n"
    "flux: {pressure: total}\n"
    "params: {C: 2, D: 0.1, P0: 2}\n"
    "grid: {nz: 16}\n"
    "initial:\n"
    "  layers:\n"
    "    - {top: 0.5, phi: [0.2, 0.8]}\n"
    "    - {top: 1, phi: [0.7, 0.3]}\n"
    "time: {t_end: 0.02, output_dt: 0.01}\n"
    "solver: {method: heun, dt: 0.0005, local_speed: field}\n",
};
static const double dt = 0.0005;
static const int nsteps = 40;

static double maxabs(const double *a, long len) {
  double m = 0;
  for (long i = 0; i < len; i++) m = fmax(m, fabs(a[i]));
  return m;
}

/* d part / d y_c by a central difference of step h, into dcol (work: yp, fm) */
static void central_column(sc_system *sys, const double *y, long c, double h, int part, double *yp, double *dcol,
                           double *fm) {
  char err[1024];
  const long N = sc_system_size(sys);
  memcpy(yp, y, (size_t)N * sizeof *y);
  yp[c] = y[c] + h;
  sc_system_rhs(sys, 0, yp, dcol, part, err, sizeof err);
  yp[c] = y[c] - h;
  sc_system_rhs(sys, 0, yp, fm, part, err, sizeof err);
  for (long r = 0; r < N; r++) dcol[r] = (dcol[r] - fm[r]) / (2 * h);
}

static void check_scene(const char *text) {
  char err[1024];
  sc_scene *scene = NULL;
  if (sc_scene_load_text(text, strlen(text), "inline", NULL, 0, &scene, err, sizeof err) != SC_OK) {
    fprintf(stderr, "FAIL: scene: %s\n", err);
    expect_failures++;
    return;
  }
  sc_system *sys = NULL;
  EXPECT(sc_system_create(scene, &sys, err, sizeof err) == SC_OK, "%s", err);
  if (!sys) return;
  const long N = sc_system_size(sys), cells = sc_system_cells(sys);
  const int m = sc_system_unknowns_per_cell(sys), n = sc_scene_species(scene);
  EXPECT(cells == sc_scene_cells(scene) && N == cells * m && (m == n || m == n - 1), "cells %ld, m %d, n %d", cells,
         m, n);
  double *y = malloc((size_t)N * sizeof *y), *fe = malloc((size_t)N * sizeof *fe),
         *fi = malloc((size_t)N * sizeof *fi), *ff = malloc((size_t)N * sizeof *ff),
         *yp = malloc((size_t)N * sizeof *yp), *fp = malloc((size_t)N * sizeof *fp),
         *k1 = malloc((size_t)N * sizeof *k1);
  sc_system_initial_state(sys, y);

  /* full = explicit + implicit, at the initial state and at a smooth one */
  for (int pass = 0; pass < 2; pass++) {
    if (pass == 1)
      for (long i = 0; i < cells; i++)
        for (int k = 0; k < m; k++) y[i * m + k] = (0.8 / n) * (1 + 0.3 * sin(0.7 * (double)i + k));
    EXPECT(sc_system_rhs(sys, 0, y, fe, SC_RHS_EXPLICIT, err, sizeof err) == 0, "%s", err);
    EXPECT(sc_system_rhs(sys, 0, y, fi, SC_RHS_IMPLICIT, err, sizeof err) == 0, "%s", err);
    EXPECT(sc_system_rhs(sys, 0, y, ff, SC_RHS_FULL, err, sizeof err) == 0, "%s", err);
    double worst = 0;
    for (long i = 0; i < N; i++) worst = fmax(worst, fabs(ff[i] - (fe[i] + fi[i])));
    const double scale = fmax(maxabs(fe, N), maxabs(fi, N));
    EXPECT(scale > 0 && maxabs(fi, N) > 1e-3 * scale, "the implicit part is %g of %g", maxabs(fi, N), scale);
    EXPECT(worst <= 1e-13 * scale, "pass %d: |full - (explicit + implicit)| = %g (scale %g)", pass, worst, scale);
  }
  EXPECT(sc_system_rhs(sys, 0, y, ff, 7, err, sizeof err) == -1 && strstr(err, "part 7"), "%s", err);

  /* the CSR Jacobian against a central difference of the implicit part, at the smooth state */
  const long nnz = sc_system_jacobian_nnz(sys);
  long *row_ptr = malloc((size_t)(N + 1) * sizeof *row_ptr), *col_idx = malloc((size_t)nnz * sizeof *col_idx);
  double *vals = malloc((size_t)nnz * sizeof *vals), *dense = calloc((size_t)(N * N), sizeof *dense);
  sc_system_jacobian_pattern(sys, row_ptr, col_idx);
  EXPECT(row_ptr[0] == 0 && row_ptr[N] == nnz, "row_ptr ends %ld, nnz %ld", row_ptr[N], nnz);
  EXPECT(sc_system_implicit_jacobian(sys, 0, y, vals, err, sizeof err) == 0, "%s", err);
  int ordered = 1;
  for (long r = 0; r < N; r++)
    for (long q = row_ptr[r]; q < row_ptr[r + 1]; q++) {
      if (q > row_ptr[r] && col_idx[q] <= col_idx[q - 1]) ordered = 0;
      dense[r * N + col_idx[q]] = vals[q];
    }
  EXPECT(ordered, "columns not ascending within a row");
  const double h = 1e-6;
  double jmax = maxabs(vals, nnz), worst = 0;
  for (long c = 0; c < N; c++) {
    central_column(sys, y, c, h, SC_RHS_IMPLICIT, yp, fp, fi);
    for (long r = 0; r < N; r++) worst = fmax(worst, fabs(fp[r] - dense[r * N + c]));
  }
  EXPECT(jmax > 0 && worst <= 1e-6 * jmax, "|J - finite difference| = %g, max |J| %g", worst, jmax);

  /* the full Jacobian (bdf's: analytic implicit part, coloured forward
   * differences of the explicit part) against a central difference of the
   * whole RHS on every column; outside its pattern, blocks of cells two or
   * more apart, the central difference must vanish, and two cells apart it
   * must not (the convective term's limited slopes reach that far) */
  const long fnnz = sc_system_full_jacobian_nnz(sys);
  EXPECT(fnnz == (5 * cells - 6) * m * m, "full Jacobian: %ld entries for %ld cells", fnnz, cells);
  long *frow = malloc((size_t)(N + 1) * sizeof *frow), *fcol = malloc((size_t)fnnz * sizeof *fcol);
  double *fvals = malloc((size_t)fnnz * sizeof *fvals);
  sc_system_full_jacobian_pattern(sys, frow, fcol);
  EXPECT(frow[N] == fnnz, "full pattern ends at %ld, not %ld", frow[N], fnnz);
  EXPECT(sc_system_full_jacobian(sys, 0, y, fvals, err, sizeof err) == 0, "%s", err);
  memset(dense, 0, (size_t)(N * N) * sizeof *dense);
  char *in_pattern = calloc((size_t)(N * N), 1);
  for (long r = 0; r < N; r++)
    for (long q = frow[r]; q < frow[r + 1]; q++) {
      dense[r * N + fcol[q]] = fvals[q];
      in_pattern[r * N + fcol[q]] = 1;
    }
  double fmaxj = maxabs(fvals, fnnz), fworst = 0, outside = 0, reach2 = 0;
  for (long c = 0; c < N; c++) {
    central_column(sys, y, c, h, SC_RHS_FULL, yp, fp, fi);
    for (long r = 0; r < N; r++) {
      const double d = fp[r];
      const long apart = labs(r / m - c / m);
      if (in_pattern[r * N + c]) fworst = fmax(fworst, fabs(d - dense[r * N + c]));
      else outside = fmax(outside, fabs(d));
      if (apart == 2) reach2 = fmax(reach2, fabs(d));
    }
  }
  EXPECT(fmaxj > 0 && fworst <= 1e-5 * fmaxj, "|full J - finite difference| = %g, max |J| %g", fworst, fmaxj);
  EXPECT(outside == 0, "the full RHS depends on cells beyond the pattern: |dR/dy| = %g there", outside);
  EXPECT(reach2 > 1e-6 * fmaxj, "no coupling of cells two apart (%g): the pattern is wider than the RHS", reach2);
  printf("%s: full Jacobian %ld entries, |J - FD| %.2e of %.2e, two cells apart up to %.2e\n", sc_scene_name(scene),
         fnnz, fworst, fmaxj, reach2);
  free(frow), free(fcol), free(fvals), free(in_pattern);

  /* a hand-written Heun loop against segcrush's heun run */
  sc_system_initial_state(sys, y);
  for (int s = 0; s < nsteps; s++) {
    const double t = s * dt;
    sc_system_rhs(sys, t, y, k1, SC_RHS_FULL, err, sizeof err);
    for (long i = 0; i < N; i++) yp[i] = y[i] + dt * k1[i];
    sc_system_rhs(sys, t + dt, yp, fp, SC_RHS_FULL, err, sizeof err);
    for (long i = 0; i < N; i++) y[i] = y[i] + (dt / 2) * k1[i] + (dt / 2) * fp[i];
  }
  sc_run_options quiet = {.quiet = 1};
  sc_results *res = NULL;
  sc_run_report rep;
  EXPECT(sc_run_collect(scene, &quiet, 0, &res, &rep, err, sizeof err) == SC_OK, "%s", err);
  if (res) {
    const long no = sc_results_outputs(res);
    const double *phi = sc_results_phi(res) + (size_t)(no - 1) * (size_t)cells * n;
    EXPECT(fabs(sc_results_times(res)[no - 1] - nsteps * dt) < 1e-15, "last output at %g", sc_results_times(res)[no - 1]);
    double d = 0;
    for (long i = 0; i < cells; i++) {
      double sum = 0;
      for (int k = 0; k < m; k++) {
        d = fmax(d, fabs(phi[i * n + k] - y[i * m + k]));
        sum += y[i * m + k];
      }
      if (m < n) d = fmax(d, fabs(phi[i * n + n - 1] - (1 - sum)));
    }
    EXPECT(d <= 1e-14, "hand Heun loop against segcrush heun: max |diff| %g", d);
    printf("%s: m %d, nnz %ld, |J - FD| %.2e of %.2e, heun loop vs run %.2e\n", sc_scene_name(scene), m, nnz, worst,
           jmax, d);
    sc_results_free(&res);
  }
  free(y), free(fe), free(fi), free(ff), free(yp), free(fp), free(k1);
  free(row_ptr), free(col_idx), free(vals), free(dense);
  sc_system_free(&sys);
  EXPECT(sys == NULL, "sc_system_free left the handle");
  sc_scene_free(&scene);
}

int main(void) {
  for (int k = 0; k < 2; k++) check_scene(scenes[k]);
  if (expect_failures) fprintf(stderr, "test_system_api: %d check(s) failed\n", expect_failures);
  else printf("test_system_api: all checks passed\n");
  return expect_failures != 0;
}
