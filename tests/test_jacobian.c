/* The analytic Jacobian of the diffusive terms (diffusion, pressure in both
 * forms) against finite differences of the operator's implicit part, and the
 * coloured finite-difference Jacobian against the exact one of a linear
 * problem (constant D, no pressure: the 3-point Laplacian (D/C)/dz^2). */
#include <stdlib.h>
#include <string.h>

#include "numerics/fdjac.h"
#include "support.h"

static int implicit_rhs(double t, const double *y, double *ydot, void *ctx) {
  return sc_operator_rhs(ctx, t, y, ydot, SC_PART_IMPLICIT);
}

static const char *scene_text =
    "name: jac\n"
    "species: {sizes: [1.0, 1.3, 1.6, 1.15]}\n"
    "params: {C: 2, D: 0.3, P0: 2}\n"
    "grid: {nz: 9}\n"
    "initial: {layers: [{top: 0.3, phi: [0.1, 0.2, 0.3, 0.4]}, {top: 0.6, phi: [0.4, 0.05, 0.25, 0.3]},"
    " {top: 1, phi: [0.05, 0.35, 0.2, 0.4]}]}\n"
    "time: {t_end: 1}\n"
    "solver: {method: imex}\n";

static void compare(const char *form) {
  char set[64];
  snprintf(set, sizeof set, "flux.pressure=%s", form);
  const char *sets[] = {set};
  sc_scene *s = t_scene(scene_text, sets, 1);
  const sc_config *c = sc_scene_config(s);
  sc_operator op;
  sc_operator_init(&op, c);
  const int m = op.phys.m, nz = c->nz, w = 2, width = 2 * w + 1;
  const long neq = sc_operator_size(&op);
  double *y = malloc((size_t)neq * sizeof *y), *f0 = malloc((size_t)neq * sizeof *f0);
  double *yw = malloc((size_t)neq * sizeof *yw), *fw = malloc((size_t)neq * sizeof *fw);
  const size_t nb = (size_t)nz * width * m * m;
  double *exact = calloc(nb, sizeof *exact), *fd = calloc(nb, sizeof *fd);
  /* a state with variation in every cell (smooth perturbation of the layers) */
  for (int i = 0; i < nz; i++)
    for (int k = 0; k < m; k++) y[i * m + k] = c->phi0[i * c->n + k] * (1 + 0.1 * sin(1.7 * i + k));
  EXPECT(sc_operator_implicit_jacobian(&op, 0, y, w, exact) == 0, "jacobian");
  implicit_rhs(0, y, f0, &op);
  EXPECT(sc_fd_block_jacobian(implicit_rhs, &op, 0, y, f0, nz, m, w, yw, fw, fd) == 0, "fd");
  double dmax = 0, emax = 0;
  for (size_t e = 0; e < nb; e++) {
    dmax = fmax(dmax, fabs(exact[e] - fd[e]));
    emax = fmax(emax, fabs(exact[e]));
  }
  /* blocks two cells away must be zero for the diffusive stencil */
  double far = 0;
  for (int i = 0; i < nz; i++)
    for (int b = 0; b < width; b += 4)
      for (int e = 0; e < m * m; e++) far = fmax(far, fabs(exact[((size_t)i * width + b) * m * m + e]));
  printf("%s form: max |analytic - FD| = %.3g, max |J| = %.3g, outside the 3-cell stencil %.3g\n", form, dmax, emax,
         far);
  EXPECT(dmax <= 1e-6 * emax, "%s: analytic and FD Jacobians differ by %.3g (scale %.3g)", form, dmax, emax);
  EXPECT(far == 0, "entries beyond one cell");
  free(y), free(f0), free(yw), free(fw), free(exact), free(fd);
  sc_operator_free(&op);
  sc_scene_free(&s);
}

int main(void) {
  compare("total");
  compare("thesis");

  /* linear: constant diffusion, exact Jacobian (D/C)/dz^2 [1 -2 1], one-sided at the walls */
  const char *sets[] = {"flux.pressure=off"};
  sc_scene *s = t_scene(scene_text, sets, 1);
  const sc_config *c = sc_scene_config(s);
  sc_operator op;
  sc_operator_init(&op, c);
  const int m = op.phys.m, nz = c->nz, w = 2, width = 5;
  const long neq = sc_operator_size(&op);
  double *y = malloc((size_t)neq * sizeof *y), *f0 = malloc((size_t)neq * sizeof *f0);
  double *yw = malloc((size_t)neq * sizeof *yw), *fw = malloc((size_t)neq * sizeof *fw);
  double *fd = calloc((size_t)nz * width * m * m, sizeof *fd);
  memcpy(y, c->phi0, (size_t)neq * sizeof *y);
  implicit_rhs(0, y, f0, &op);
  sc_fd_block_jacobian(implicit_rhs, &op, 0, y, f0, nz, m, w, yw, fw, fd);
  const double a = 0.3 / 2 * nz * nz;
  double dmax = 0;
  for (int i = 0; i < nz; i++)
    for (int b = 0; b < width; b++) {
      const int j = i + b - w;
      for (int r = 0; r < m; r++)
        for (int q = 0; q < m; q++) {
          double want = 0;
          if (r == q && j >= 0 && j < nz) {
            if (j == i) want = -a * ((i > 0) + (i < nz - 1));
            else if (abs(j - i) == 1) want = a;
          }
          dmax = fmax(dmax, fabs(fd[(((size_t)i * width + b) * m + r) * m + q] - want));
        }
    }
  printf("coloured FD on the Laplacian (scale %.3g): max error %.3g\n", a, dmax);
  EXPECT(dmax <= 1e-6 * a, "coloured FD error %.3g", dmax);
  free(y), free(f0), free(yw), free(fw), free(fd);
  sc_operator_free(&op);
  sc_scene_free(&s);
  return t_finish("test_jacobian");
}
