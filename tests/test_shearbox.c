/* Shear-box physics (thesis chapter 3): velocity profiles, tables, shear-rate B,
 * the 2D grid's x-transport, the asymmetric flux and dimensional input.
 * Each check compares against an exact value, an independent calculation
 * or an equivalent run that does not use the feature. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "physics/asymmetric.h"
#include "physics/velocity.h"
#include "simulate.h"
#include "support.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

/* a bi-disperse column: large below small, diffusion and pressure on */
static const char *base_scene =
    "name: sb\n"
    "species: {sizes: [1.5, 1.0], names: [large, small]}\n"
    "params: {C: 2, D: 0.05, P0: 0.2}\n"
    "grid: {nz: 16}\n"
    "initial: {layers: [{top: 0.5, phi: [0.8, 0.2]}, {top: 1, phi: [0.2, 0.8]}]}\n"
    "time: {t_end: 0.3, output_dt: 0.1}\n"
    "solver: {method: heun, dt: 0.0005}\n";

static char table_path[256];

/* the analytic cyclic profile (U, T) written as a table on nt x nzt nodes over one period 2T */
static void write_cyclic_table(const char *path, double U, double T, int nt, int nzt) {
  FILE *f = fopen(path, "w");
  const sc_velocity v = {SC_VEL_CYCLIC, U, 1.0816, T, NULL, NULL, 0};
  fprintf(f, "t");
  for (int i = 0; i < nzt; i++) fprintf(f, ",%.17g", (double)i / (nzt - 1));
  fprintf(f, "\n");
  for (int k = 0; k < nt; k++) {
    const double t = 2 * T * k / (nt - 1);
    fprintf(f, "%.17g", t);
    for (int i = 0; i < nzt; i++) fprintf(f, ",%.17g", sc_velocity_u(&v, (double)i / (nzt - 1), t));
    fprintf(f, "\n");
  }
  fclose(f);
}

static double *final_column(const char *const *sets, size_t nsets, sc_run_report *rep) {
  sc_scene *s = t_scene(base_scene, sets, nsets);
  long nout;
  double *h = t_history(s, &nout, rep);
  const sc_config *c = sc_scene_config(s);
  const size_t frame = (size_t)c->nz * c->n;
  double *last = malloc(frame * sizeof *last);
  memcpy(last, h + (size_t)(nout - 1) * frame, frame * sizeof *last);
  free(h);
  sc_scene_free(&s);
  return last;
}

/* hyperbolic and cyclic profiles at sample points (model.md section 4) */
static void test_profiles(void) {
  const sc_velocity hyp = {SC_VEL_HYPERBOLIC, 0.7, 1.0816, 1, NULL, NULL, 0};
  EXPECT_NEAR(sc_velocity_u(&hyp, 1, 0), 0.7, 1e-15);
  EXPECT(sc_velocity_u(&hyp, 0, 0) == 0, "u(0) = %g", sc_velocity_u(&hyp, 0, 0));
  EXPECT(sc_velocity_dudz(&hyp, 0, 0) == 0 && sc_velocity_dudz(&hyp, 1e-300, 0) == 0, "du/dz at z -> 0 must be 0");
  /* eq. 3.5 written directly, at interior points, and du/dz against central differences of it */
  for (double z = 0.05; z < 1; z += 0.1) {
    const double direct = 0.7 * (tanh(1.0816 / (M_PI * z)) - 1) / (tanh(1.0816 / M_PI) - 1);
    EXPECT_NEAR(sc_velocity_u(&hyp, z, 0), direct, 1e-13);
    const double h = 1e-5;
    const double fd = (sc_velocity_u(&hyp, z + h, 0) - sc_velocity_u(&hyp, z - h, 0)) / (2 * h);
    EXPECT_NEAR(sc_velocity_dudz(&hyp, z, 0), fd, 1e-8 * fmax(1, fabs(fd)));
  }
  /* cyclic: at t = T/2, beta = 0.5 and u_s = U; at t = 0, u_s = 0 and beta = 10.5 */
  const sc_velocity cyc = {SC_VEL_CYCLIC, 1.3, 1.0816, 4, NULL, NULL, 0};
  double us, beta;
  sc_velocity_shape(&cyc, 2, &us, &beta);
  EXPECT_NEAR(beta, 0.5, 1e-14);
  EXPECT_NEAR(us, 1.3, 1e-14);
  EXPECT_NEAR(sc_velocity_u(&cyc, 1, 2), 1.3, 1e-14);
  EXPECT(sc_velocity_u(&cyc, 0, 2) == 0, "cyclic u(0) = %g", sc_velocity_u(&cyc, 0, 2));
  sc_velocity_shape(&cyc, 0, &us, &beta);
  EXPECT_NEAR(beta, 10.5, 1e-14);
  EXPECT_NEAR(us, 0, 1e-15);
  sc_velocity_shape(&cyc, 6, &us, &beta); /* 3T/2: reversed */
  EXPECT_NEAR(us, -1.3, 1e-14);
  EXPECT_NEAR(beta, 0.5, 1e-14);
  /* a table over z in [0.3, 0.7] only: u held at its ends beyond, so du/dz is 0 there */
  double tz[3] = {0.3, 0.5, 0.7}, tt[1] = {0}, tu[6] = {0.3, 0.5, 0.7};
  sc_velocity_table tb = {1, 3, tt, tz, tu, tu + 3, 0};
  sc_velocity_table_derive(&tb);
  const sc_velocity tv = {SC_VEL_TABLE, 1, 1, 1, &tb, NULL, 0};
  EXPECT_NEAR(sc_velocity_u(&tv, 0.1, 0), 0.3, 1e-15);
  EXPECT_NEAR(sc_velocity_u(&tv, 0.9, 0), 0.7, 1e-15);
  EXPECT(sc_velocity_dudz(&tv, 0.1, 0) == 0 && sc_velocity_dudz(&tv, 0.9, 0) == 0, "du/dz outside the table: %g, %g",
         sc_velocity_dudz(&tv, 0.1, 0), sc_velocity_dudz(&tv, 0.9, 0));
  EXPECT_NEAR(sc_velocity_dudz(&tv, 0.4, 0), 1, 1e-14);
  EXPECT_NEAR(sc_velocity_u(&tv, 0.4, 0), 0.4, 1e-15);
  /* large beta, small z: no overflow, no NaN, and u in [0, u_s] */
  const sc_velocity steep = {SC_VEL_HYPERBOLIC, 1, 10.5, 1, NULL, NULL, 0};
  for (double z = 1e-6; z <= 1; z *= 1.5) {
    const double u = sc_velocity_u(&steep, z, 0), d = sc_velocity_dudz(&steep, z, 0);
    EXPECT(isfinite(u) && isfinite(d) && u >= 0 && u <= 1 + 1e-15 && d >= 0, "z = %g: u = %g, du/dz = %g", z, u, d);
  }
}

/* An x-uniform 2D run equals the 1D run, for every velocity type, with
 * shear-rate B where there is a velocity. */
static void test_uniform_2d(void) {
  const char *kinds[][4] = {
      {"velocity.profile=none", NULL, NULL, NULL},
      {"velocity.profile=plug", "velocity.U=0.5", "flux.shear_rate_B={B0: 0.3}", NULL},
      {"velocity.profile=hyperbolic", "velocity.U=0.5", "flux.shear_rate_B={B0: 0.3}", NULL},
      {"velocity.profile=cyclic", "velocity.T=0.2", "velocity.U=0.3", "flux.shear_rate_B={B0: 0.3}"},
      {"velocity.profile=table", "flux.shear_rate_B={B0: 0.3}", NULL, NULL},
  };
  char file_set[300];
  snprintf(file_set, sizeof file_set, "velocity.file=%s", table_path);
  for (size_t k = 0; k < sizeof kinds / sizeof kinds[0]; k++) {
    const char *sets[8];
    size_t ns = 0;
    for (int q = 0; q < 4; q++)
      if (kinds[k][q]) sets[ns++] = kinds[k][q];
    if (k == 4) sets[ns++] = file_set, sets[ns++] = "velocity.periodic=true";
    double *one = final_column(sets, ns, NULL);
    for (int nx = 3; nx <= 4; nx++) {
      char grid[64];
      snprintf(grid, sizeof grid, "grid={nz: 16, nx: %d, lx: 2}", nx);
      sets[ns] = grid;
      sc_run_report rep;
      double *two = final_column(sets, ns + 1, &rep);
      const double d = t_maxdiff(one, two, 32);
      printf("uniform 2D (nx %d) vs 1D, %s: %.3g\n", nx, kinds[k][0], d);
      EXPECT(d <= 1e-14, "%s nx %d: %.3g", kinds[k][0], nx, d);
      free(two);
    }
    free(one);
  }
}

/* The L1 distance between the final and the initial field of a plug-flow
 * advection over one period lx/U, segregation and diffusion off. */
static double advect_error(const char *initial, int nx) {
  char scene[2048], grid[64], dt[64];
  snprintf(scene, sizeof scene,
           "name: adv\nspecies: {sizes: [1.5, 1.0], B: [[0, 0], [0, 0]]}\nflux: {pressure: off}\n"
           "params: {C: 1, D: 0}\ngrid: {nz: 4, nx: 8, lx: 1}\n%s"
           "velocity: {profile: plug, U: 1}\ntime: {t_end: 1, output_dt: 1}\nsolver: {method: heun, dt: 0.1}\n",
           initial);
  snprintf(grid, sizeof grid, "grid={nz: 4, nx: %d, lx: 1}", nx);
  snprintf(dt, sizeof dt, "solver.dt=%.17g", 0.4 / nx); /* Courant number 0.4 */
  const char *sets[] = {grid, dt};
  sc_scene *s = t_scene(scene, sets, 2);
  const sc_config *c = sc_scene_config(s);
  double *end = t_run(s, NULL, NULL);
  double e = 0;
  for (long q = 0; q < c->ncells; q++) e += fabs(end[(size_t)q * 2] - c->phi0[(size_t)q * 2]);
  e /= (double)c->ncells;
  /* per-species volume is conserved exactly by the periodic fluxes */
  double v0 = 0, v1 = 0;
  for (long q = 0; q < c->ncells; q++) v0 += c->phi0[(size_t)q * 2], v1 += end[(size_t)q * 2];
  EXPECT(fabs(v1 - v0) <= 1e-12 * (double)c->ncells, "volume changed by %.3g", v1 - v0);
  free(end);
  sc_scene_free(&s);
  return e;
}

/* prints the error and, from the second grid on, the observed order, which must lie in [lo, hi] */
static void check_order(const char *what, int nx, double e, double *prev, double lo, double hi) {
  if (*prev > 0) {
    const double order = log2(*prev / e);
    printf("%s nx %d: L1 error %.4g, observed order %.3f\n", what, nx, e, order);
    EXPECT(order > lo && order < hi, "%s order %.3f at nx %d", what, order, nx);
  } else {
    printf("%s nx %d: L1 error %.4g\n", what, nx, e);
  }
  *prev = e;
}

static void test_advection(void) {
  /* a rectangular patch: second-order TVD schemes converge at about 2/3 in L1 near jumps */
  const char *patch = "initial: {phi: [0, 1], patches: [{x: [0.25, 0.5], z: [0, 1], phi: [1, 0]}]}\n";
  double prev = 0;
  for (int nx = 32; nx <= 256; nx *= 2) {
    const double e = advect_error(patch, nx);
    EXPECT(e < 0.2, "patch error %.3g", e);
    check_order("patch advection", nx, e, &prev, 0.5, 1.2);
  }
  /* a smooth field (initial.field): phi_large = 0.5 + 0.4 sin(2 pi x); minmod clips the extrema, so
   * the L1 order lies between 1.5 and 2 */
  prev = 0;
  for (int nx = 32; nx <= 256; nx *= 2) {
    char path[256], init[400];
    snprintf(path, sizeof path, "shearbox_smooth_%d.csv", nx);
    FILE *f = fopen(path, "w");
    fprintf(f, "column,cell,s1,s2\n");
    for (int j = 0; j < nx; j++)
      for (int i = 0; i < 4; i++) {
        /* cell average of 0.5 + 0.4 sin(2 pi x) over [j, j+1] / nx */
        const double a = 0.5 + 0.4 * (cos(2 * M_PI * j / nx) - cos(2 * M_PI * (j + 1) / nx)) / (2 * M_PI / nx);
        fprintf(f, "%d,%d,%.17g,%.17g\n", j, i, a, 1 - a);
      }
    fclose(f);
    snprintf(init, sizeof init, "initial: {field: %s}\n", path);
    check_order("smooth advection", nx, advect_error(init, nx), &prev, 1.4, 2.3);
    remove(path);
  }
}

/* A table made from the analytic cyclic profile reproduces the analytic
 * run within interpolation error, which falls about 4x per halving. */
static void test_table(void) {
  const char *sets_a[] = {"velocity.profile=cyclic", "velocity.T=0.3", "velocity.U=0.3", "flux.shear_rate_B={B0: 0.3}",
                          "grid={nz: 16, nx: 4, lx: 1}", "time.t_end=0.6"};
  double *exact = final_column(sets_a, 6, NULL);
  double prev = 0;
  for (int refine = 0; refine < 3; refine++) {
    const int nt = 40 << refine, nzt = 33 << refine;
    char path[256], file_set[300];
    snprintf(path, sizeof path, "shearbox_table_%d.csv", refine);
    write_cyclic_table(path, 0.3, 0.3, nt + 1, nzt);
    snprintf(file_set, sizeof file_set, "velocity.file=%s", path);
    const char *sets_t[] = {"velocity.profile=table", file_set, "velocity.periodic=true", "flux.shear_rate_B={B0: 0.3}",
                            "grid={nz: 16, nx: 4, lx: 1}", "time.t_end=0.6"};
    double *tab = final_column(sets_t, 6, NULL);
    const double d = t_maxdiff(exact, tab, 32);
    printf("table %d x %d vs analytic cyclic: %.4g%s\n", nt + 1, nzt, d, prev > 0 ? "" : "");
    EXPECT(d < 5e-3, "table run differs by %.3g", d);
    if (prev > 0) EXPECT(d < prev / 2, "table error %.3g did not fall from %.3g", d, prev);
    prev = d;
    free(tab);
    remove(path);
  }
  free(exact);
}

/* Shear-rate B: u' = 0 gives B0 * B_base; a linear profile u = a z gives (B0 + sqrt a) B_base. */
static void test_shear_rate(void) {
  const char *plug[] = {"velocity.profile=plug", "velocity.U=0.5", "flux.shear_rate_B={B0: 0.3}"};
  const char *scaled[] = {"species.B=[[0, 0.1875], [-0.1875, 0]]"}; /* 0.3 * 0.625 */
  double *a = final_column(plug, 3, NULL), *b = final_column(scaled, 1, NULL);
  const double dplug = t_maxdiff(a, b, 32);
  EXPECT(dplug <= 1e-13, "plug shear-rate B vs 0.3 B: %.3g", dplug);
  free(a);
  free(b);
  /* u = 0.64 z: factor 0.3 + 0.8 = 1.1 */
  const char *path = "shearbox_linear.csv";
  FILE *f = fopen(path, "w");
  fprintf(f, "t,0,0.5,1\n0,0,0.32,0.64\n1,0,0.32,0.64\n");
  fclose(f);
  const char *lin[] = {"velocity.profile=table", "velocity.file=shearbox_linear.csv", "flux.shear_rate_B={B0: 0.3}"};
  const char *lscaled[] = {"species.B=[[0, 0.6875], [-0.6875, 0]]"}; /* 1.1 * 0.625 */
  sc_scene *s = t_scene(base_scene, lin, 3);
  sc_operator op;
  sc_operator_init(&op, sc_scene_config(s));
  sc_operator_set_time(&op, 0.37);
  for (int i = 1; i < op.nz; i++) EXPECT_NEAR(op.bscale[i], 1.1, 1e-14);
  sc_operator_free(&op);
  sc_scene_free(&s);
  a = final_column(lin, 3, NULL);
  b = final_column(lscaled, 1, NULL);
  EXPECT(t_maxdiff(a, b, 32) <= 1e-13, "linear-profile shear-rate B vs 1.1 B: %.3g", t_maxdiff(a, b, 32));
  printf("shear-rate B: plug = 0.3 B to %.3g, u = 0.64 z = 1.1 B to %.3g\n", dplug, t_maxdiff(a, b, 32));
  free(a);
  free(b);
  remove(path);
}

/* Asymmetric flux: kappa = 0 is the pairwise flux; its maximum is B/(4C);
 * its speed is |dg/dphi| along the simplex. */
static void test_asymmetric(void) {
  const char *sym[] = {"flux.segregation=asymmetric"};
  double *a = final_column(sym, 1, NULL), *b = final_column(NULL, 0, NULL);
  EXPECT(t_maxdiff(a, b, 32) <= 1e-13, "asymmetric kappa 0 vs pairwise: %.3g", t_maxdiff(a, b, 32));
  printf("asymmetric kappa 0 vs pairwise: %.3g\n", t_maxdiff(a, b, 32));
  free(a);
  free(b);
  const double B[4] = {0, 0.625, -0.625, 0};
  const sc_physics ph = {2, 2, B, 2, 0, 0};
  for (double k = 0; k < 0.95; k += 0.3) {
    sc_asymmetric as;
    sc_asymmetric_init(&as, &ph, k, 0, SC_SPEED_EIGEN);
    sc_convective_term term = sc_asymmetric_term(&as);
    double gmax = 0, g[2], gp[2], gm[2];
    const int N = 200000;
    for (int q = 0; q <= N; q++) {
      const double s = (double)q / N, phi[2] = {1 - s, s}; /* large, small */
      const double speed = term.flux_speed(term.self, phi, g);
      EXPECT(fabs(g[0] + g[1]) <= 1e-16, "fluxes do not sum to 0");
      if (g[0] > gmax) gmax = g[0];
      if (q % 1000 == 1 && q < N - 1) {
        const double h = 1e-6, p1[2] = {1 - s - h, s + h}, p2[2] = {1 - s + h, s - h};
        term.flux_speed(term.self, p1, gp);
        term.flux_speed(term.self, p2, gm);
        const double fd = fabs((gp[1] - gm[1]) / (2 * h));
        EXPECT_NEAR(speed, fd, 1e-7);
      }
    }
    printf("asymmetric kappa %.1f: A %.12g, max flux %.12g (B/(4C) = %.12g)\n", k, as.A, gmax, 0.625 / 8);
    EXPECT_NEAR(gmax, 0.625 / 8, 1e-9);
  }
}

/* Dimensional input gives the run of the equivalent non-dimensional scene. */
static void test_physical(void) {
  const double s = 0.2, T = 3, c = 300, d = 0.02, rho = 1600, stress = 800, g = 9.81;
  char p1[128], p2[128];
  snprintf(p1, sizeof p1, "physical={s: %.17g, T: %.17g, c: %.17g, d: %.17g, rho: %.17g, stress: %.17g}", s, T, c, d,
           rho, stress);
  snprintf(p2, sizeof p2, "params={C: %.17g, D: %.17g, P0: %.17g}", s * c / (T * g), d / (g * s), stress / (rho * g * s));
  /* base_scene has params; the physical run replaces them, so drop them from the text */
  char text[2048];
  snprintf(text, sizeof text, "%s", base_scene);
  char *pl = strstr(text, "params:");
  char *eol = strchr(pl, '\n');
  memmove(pl, eol + 1, strlen(eol + 1) + 1);
  const char *sets1[] = {p1}, *sets2[] = {p2};
  sc_scene *sa = t_scene(text, sets1, 1), *sb = t_scene(text, sets2, 1);
  const sc_config *ca = sc_scene_config(sa);
  EXPECT_NEAR(ca->C, 2.0387359836901121, 1e-15);
  EXPECT_NEAR(ca->P0, 800 / (1600 * 9.81 * 0.2), 1e-15);
  long na, nb;
  double *ha = t_history(sa, &na, NULL), *hb = t_history(sb, &nb, NULL);
  EXPECT(na == nb && t_maxdiff(ha, hb, (size_t)na * 32) == 0, "physical vs params: %.3g", t_maxdiff(ha, hb, (size_t)na * 32));
  /* the resolved scene runs again as it is, with the derived groups in the physical block */
  sc_scene *again = NULL;
  char err[1024];
  EXPECT(sc_scene_reload(sa, NULL, 0, &again, err, sizeof err) == SC_OK, "reload: %s", err);
  if (again) EXPECT(sc_scene_config(again)->C == ca->C, "reloaded C differs");
  sc_scene_free(&again);
  free(ha);
  free(hb);
  sc_scene_free(&sa);
  sc_scene_free(&sb);
}

/* when: reversal with a table: the top plate's u(1, t) is linear from 1 to
 * -1 over t in [0, 1], so it changes sign at t = 0.5 exactly. */
static void test_table_reversal(void) {
  FILE *f = fopen("shearbox_rev.csv", "w");
  fprintf(f, "t,0,1\n0,0,1\n1,0,-1\n");
  fclose(f);
  const char *sets[] = {"velocity={profile: table, file: shearbox_rev.csv}", "solver={method: erk, rtol: 1e-8}",
                        "time={t_end: 0.8, output_dt: 0.1}",
                        "breakage={fragments: {to: small}, events: [{when: reversal, from: [large], fraction: 0.1}]}"};
  sc_scene *s = t_scene(base_scene, sets, 4);
  const sc_config *c = sc_scene_config(s);
  sc_run_report rep;
  long nout;
  double *h = t_history(s, &nout, &rep);
  double v0 = 0, v1 = 0;
  for (int i = 0; i < c->nz; i++) v0 += h[(size_t)i * 2], v1 += h[(size_t)(nout - 1) * c->nz * 2 + (size_t)i * 2];
  printf("table reversal: %ld event(s), large volume %.17g -> %.17g\n", rep.events, v0 / c->nz, v1 / c->nz);
  EXPECT(rep.events == 1, "%ld reversal events, expected 1 (u(1, t) = 1 - 2t changes sign once)", rep.events);
  EXPECT_NEAR(v1, 0.9 * v0, 1e-12 * v0);
  /* the event lands at t = 0.5: the output at 0.5 already shows the jump, the one at 0.4 does not */
  double a4 = 0, a5 = 0;
  for (int i = 0; i < c->nz; i++) a4 += h[(size_t)4 * c->nz * 2 + (size_t)i * 2], a5 += h[(size_t)5 * c->nz * 2 + (size_t)i * 2];
  EXPECT_NEAR(a4, v0, 1e-12 * v0);
  EXPECT_NEAR(a5, 0.9 * v0, 1e-12 * v0);
  free(h);
  sc_scene_free(&s);
  remove("shearbox_rev.csv");
}

int main(void) {
  snprintf(table_path, sizeof table_path, "shearbox_cyclic.csv");
  write_cyclic_table(table_path, 0.3, 0.2, 81, 33);
  test_profiles();
  test_uniform_2d();
  test_advection();
  test_table();
  test_shear_rate();
  test_asymmetric();
  test_physical();
  test_table_reversal();
  remove(table_path);
  return t_finish("shearbox");
}
