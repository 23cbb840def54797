/* Thesis section 4.3 parity: the general-n operator against dedicated bi-
 * and tri-disperse formulas written out by hand here (thesis pressure form,
 * species 1..n-1 evolved, phi_n = 1 - sum, exact local speed), both advanced
 * by the same Heun loop. The thesis compared its two codes to 1e-6; these
 * agree to round-off. C 2, D 0.2, P0 0.5, nz 20, dt 1e-3, 5000 steps.
 *
 * With a directory argument (validation/parity.sh) it also writes both
 * histories as run directories, DIR/<case>/general (segcrush run) and
 * DIR/<case>/closed (the hand-written scheme, every 0.01), for
 * `segcrush plot --diff`. */
#include <stdlib.h>
#include <string.h>

#include "output/writer.h"
#include "support.h"

enum { NZ = 20 };
static const double C = 2, D = 0.2, P0 = 0.5, DZ = 1.0 / NZ;

static double minmod(double a, double b) { return a * b <= 0 ? 0 : (fabs(a) < fabs(b) ? a : b); }

/* bi-disperse: y = phi_large; g = (B/C) y (1 - y), dg/dy = (B/C)(1 - 2y);
 * pressure coefficient of the large species 1 + B (1 - y) */
static void rhs2(const double *y, double *dy, double B) {
  double s[NZ], H[NZ + 1] = {0}, P[NZ + 1] = {0};
  s[0] = s[NZ - 1] = 0;
  for (int i = 1; i < NZ - 1; i++) s[i] = minmod((y[i + 1] - y[i]) / DZ, (y[i] - y[i - 1]) / DZ);
  for (int i = 0; i < NZ - 1; i++) {
    const double L = y[i] + DZ / 2 * s[i], R = y[i + 1] - DZ / 2 * s[i + 1];
    const double a = fmax(fabs(B / C * (1 - 2 * L)), fabs(B / C * (1 - 2 * R)));
    H[i + 1] = (B / C * R * (1 - R) + B / C * L * (1 - L)) / 2 - a / 2 * (R - L);
    const double zf = (i + 1) * DZ, delta = (y[i + 1] - y[i]) / DZ;
    P[i + 1] = D / C * delta + (P0 + 1 - zf) / C * delta * ((1 + B * (1 - y[i])) + (1 + B * (1 - y[i + 1]))) / 2;
  }
  for (int i = 0; i < NZ; i++) dy[i] = -(H[i + 1] - H[i]) / DZ + (P[i + 1] - P[i]) / DZ;
}

/* tri-disperse L, M (S = 1 - L - M) with B_LM = a, B_LS = b, B_MS = c:
 *   g_L = (1/C) L (a M + b S),  g_M = (1/C) M (-a L + c S)
 *   J = (1/C) [[a M + b S - b L,  L (a - b)], [M (-a - c),  -a L + c S - c M]]
 * rho(J) from the trace and determinant of the 2x2 matrix */
static void flux3(const double *u, double a, double b, double c, double *g, double *rho) {
  const double L = u[0], M = u[1], S = 1 - L - M;
  g[0] = L * (a * M + b * S) / C;
  g[1] = M * (-a * L + c * S) / C;
  const double j11 = (a * M + b * S - b * L) / C, j12 = L * (a - b) / C;
  const double j21 = M * (-a - c) / C, j22 = (-a * L + c * S - c * M) / C;
  const double tr = j11 + j22, det = j11 * j22 - j12 * j21, disc = tr * tr / 4 - det;
  *rho = disc < 0 ? sqrt(det) : fabs(tr / 2) + sqrt(disc);
}

static void rhs3(const double *y, double *dy, double a, double b, double c) {
  double s[NZ][2], H[NZ + 1][2] = {{0}}, P[NZ + 1][2] = {{0}};
  for (int k = 0; k < 2; k++) {
    s[0][k] = s[NZ - 1][k] = 0;
    for (int i = 1; i < NZ - 1; i++)
      s[i][k] = minmod((y[2 * (i + 1) + k] - y[2 * i + k]) / DZ, (y[2 * i + k] - y[2 * (i - 1) + k]) / DZ);
  }
  for (int i = 0; i < NZ - 1; i++) {
    double L[2], R[2], gl[2], gr[2], al, ar;
    for (int k = 0; k < 2; k++) {
      L[k] = y[2 * i + k] + DZ / 2 * s[i][k];
      R[k] = y[2 * (i + 1) + k] - DZ / 2 * s[i + 1][k];
    }
    flux3(L, a, b, c, gl, &al);
    flux3(R, a, b, c, gr, &ar);
    const double sp = fmax(al, ar), zf = (i + 1) * DZ;
    const double *u = y + 2 * i, *v = y + 2 * (i + 1);
    /* coefficients 1 + sum_mu B_num phi_mu at both cells */
    const double cu[2] = {1 + a * u[1] + b * (1 - u[0] - u[1]), 1 - a * u[0] + c * (1 - u[0] - u[1])};
    const double cv[2] = {1 + a * v[1] + b * (1 - v[0] - v[1]), 1 - a * v[0] + c * (1 - v[0] - v[1])};
    for (int k = 0; k < 2; k++) {
      H[i + 1][k] = (gr[k] + gl[k]) / 2 - sp / 2 * (R[k] - L[k]);
      const double delta = (v[k] - u[k]) / DZ;
      P[i + 1][k] = D / C * delta + (P0 + 1 - zf) / C * delta * (cu[k] + cv[k]) / 2;
    }
  }
  for (int i = 0; i < NZ; i++)
    for (int k = 0; k < 2; k++) dy[2 * i + k] = -(H[i + 1][k] - H[i][k]) / DZ + (P[i + 1][k] - P[i][k]) / DZ;
}

/* the same Heun loop for both: p* = p + dt R(p), p = p/2 + (p* + dt R(p*))/2 */
static void heun(int len, double *y, int steps, void (*f)(const double *, double *, const double *),
                 const double *par) {
  double *k = malloc((size_t)len * sizeof *k), *ys = malloc((size_t)len * sizeof *ys);
  for (int s = 0; s < steps; s++) {
    f(y, k, par);
    for (int j = 0; j < len; j++) ys[j] = y[j] + 1e-3 * k[j];
    f(ys, k, par);
    for (int j = 0; j < len; j++) y[j] = y[j] / 2 + (ys[j] + 1e-3 * k[j]) / 2;
  }
  free(k);
  free(ys);
}
static void f2(const double *y, double *dy, const double *p) { rhs2(y, dy, p[0]); }
static void f3(const double *y, double *dy, const double *p) { rhs3(y, dy, p[0], p[1], p[2]); }

#define TAIL                                                                                             \
  "flux: {pressure: thesis}\nparams: {C: 2, D: 0.2, P0: 0.5}\ngrid: {nz: 20}\ntime: {t_end: 5, output_dt: 5}\n" \
  "solver: {method: heun, dt: 0.001, local_speed: eigen}\n"

/* The general-n run as a run directory (output every 0.01), and the closed-form
 * scheme's history beside it in the same format, with the same resolved scene. */
static void write_pair(const char *dir, const char *name, const sc_scene *s, int m, const double *par,
                       void (*f)(const double *, double *, const double *)) {
  const sc_config *c = sc_scene_config(s);
  const int n = c->n;
  char gdir[1024], cdir[1024], set_dir[1100], path[1200], err[1024];
  snprintf(gdir, sizeof gdir, "%s/%s/general", dir, name);
  snprintf(cdir, sizeof cdir, "%s/%s/closed", dir, name);
  snprintf(set_dir, sizeof set_dir, "output.dir=%s", gdir);
  const char *sets[] = {set_dir, "time.output_dt=0.01"};
  sc_scene *g = NULL;
  sc_run_report rep;
  const sc_run_options quiet = {.quiet = 1};
  if (sc_scene_reload(s, sets, 2, &g, err, sizeof err) || sc_run(g, &quiet, &rep, err, sizeof err)) {
    fprintf(stderr, "FAIL: %s\n", err);
    exit(1);
  }
  if (sc_mkdir_p(cdir, err, sizeof err)) exit(1);
  snprintf(path, sizeof path, "%s/scene.resolved.yaml", cdir);
  if (sc_ynode_emit(g->tree, path, err, sizeof err)) exit(1);
  snprintf(path, sizeof path, "%s/column.csv", cdir);
  FILE *out = fopen(path, "w");
  fprintf(out, "t,z");
  for (int k = 0; k < n; k++) fprintf(out, ",%s", c->names[k]);
  fprintf(out, "\n");
  double y[3 * NZ];
  for (int i = 0; i < NZ; i++)
    for (int k = 0; k < m; k++) y[m * i + k] = c->phi0[n * i + k];
  for (int o = 0; o <= 500; o++) {
    if (o) heun(m * NZ, y, 10, f, par);
    for (int i = 0; i < NZ; i++) {
      double last = 1;
      fprintf(out, "%.17g,%.17g", o * 0.01, (i + 0.5) * (1.0 / NZ));
      for (int k = 0; k < m; k++) fprintf(out, ",%.17g", y[m * i + k]), last -= y[m * i + k];
      fprintf(out, ",%.17g\n", last);
    }
  }
  fclose(out);
  sc_scene_free(&g);
}

int main(int argc, char **argv) {
  const char *dir = argc > 1 ? argv[1] : NULL;
  /* bi-disperse, sizes [1.5, 1.0] (B = 0.625), layered so that every term acts */
  {
    sc_scene *s = t_scene("name: bi\nspecies: {sizes: [1.5, 1.0]}\n"
                          "initial: {layers: [{top: 0.4, phi: [0.8, 0.2]}, {top: 1, phi: [0.3, 0.7]}]}\n" TAIL,
                          NULL, 0);
    const sc_config *c = sc_scene_config(s);
    double *lib = t_run(s, NULL, NULL), y[NZ];
    for (int i = 0; i < NZ; i++) y[i] = c->phi0[2 * i];
    const double par[1] = {0.625};
    heun(NZ, y, 5000, f2, par);
    double d = 0;
    for (int i = 0; i < NZ; i++) d = fmax(d, fmax(fabs(lib[2 * i] - y[i]), fabs(lib[2 * i + 1] - (1 - y[i]))));
    printf("bi-disperse, 5000 steps: general-n code against the closed-form n = 2 scheme: max difference %.3g\n", d);
    EXPECT(d <= 1e-12, "bi-disperse parity %.3g", d);
    if (dir) write_pair(dir, "bi", s, 1, par, f2);
    free(lib);
    sc_scene_free(&s);
  }
  /* tri-disperse with the explicit B of model.md section 7 */
  {
    sc_scene *s = t_scene("name: tri\nspecies: {sizes: [1.5, 1.2, 1.0], B: [[0, 0.378125, 0.625], [-0.378125, 0, 0.3136], "
                          "[-0.625, -0.3136, 0]]}\n"
                          "initial: {layers: [{top: 0.3, phi: [0.6, 0.3, 0.1]}, {top: 0.7, phi: [0.2, 0.2, 0.6]}, "
                          "{top: 1, phi: [0.1, 0.8, 0.1]}]}\n" TAIL,
                          NULL, 0);
    const sc_config *c = sc_scene_config(s);
    double *lib = t_run(s, NULL, NULL), y[2 * NZ];
    for (int i = 0; i < NZ; i++) y[2 * i] = c->phi0[3 * i], y[2 * i + 1] = c->phi0[3 * i + 1];
    const double par[3] = {0.378125, 0.625, 0.3136};
    heun(2 * NZ, y, 5000, f3, par);
    double d = 0;
    for (int i = 0; i < NZ; i++) {
      d = fmax(d, fabs(lib[3 * i] - y[2 * i]));
      d = fmax(d, fabs(lib[3 * i + 1] - y[2 * i + 1]));
      d = fmax(d, fabs(lib[3 * i + 2] - (1 - y[2 * i] - y[2 * i + 1])));
    }
    printf("tri-disperse, 5000 steps: general-n code against the closed-form n = 3 scheme: max difference %.3g\n", d);
    EXPECT(d <= 1e-12, "tri-disperse parity %.3g", d);
    if (dir) write_pair(dir, "tri", s, 2, par, f3);
    free(lib);
    sc_scene_free(&s);
  }
  return t_finish("test_parity_closed_form");
}
