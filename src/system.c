/* The semi-discrete system through the public API: the scene's operator
 * (src/numerics/kt.c) and the initial state the runs start from
 * (src/timeloop/setup.c), with the implicit Jacobian's banded blocks laid
 * out as compressed sparse rows of a fixed pattern. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "api.h"
#include "numerics/fdjac.h"
#include "simulate.h"

struct sc_system {
  sc_operator op;
  const sc_config *cfg;
  double *blocks; /* cells x 3 x m x m: sc_operator_implicit_jacobian's blocks at half width 1 */
  double *wide;    /* cells x 5 x m x m: the full Jacobian's blocks (half width 2), on first use */
  double *fd_work; /* its finite differences' work, 3 x size */
};

sc_status sc_system_create(const sc_scene *scene, sc_system **out, char *err, size_t errlen) {
  *out = NULL;
  sc_system *sys = calloc(1, sizeof *sys);
  if (!sys || sc_operator_init(&sys->op, sc_scene_config(scene))) {
    free(sys);
    snprintf(err, errlen, "out of memory setting up the operator of scene '%s'", sc_scene_name(scene));
    return SC_ERR_RUN;
  }
  sys->cfg = sc_scene_config(scene);
  const int m = sc_operator_m(&sys->op);
  sys->blocks = malloc((size_t)sc_operator_cells(&sys->op) * 3 * (size_t)m * (size_t)m * sizeof *sys->blocks);
  if (!sys->blocks) {
    sc_system_free(&sys);
    snprintf(err, errlen, "out of memory for the Jacobian of scene '%s'", sc_scene_name(scene));
    return SC_ERR_RUN;
  }
  *out = sys;
  return SC_OK;
}

void sc_system_free(sc_system **psys) {
  if (!psys || !*psys) return;
  sc_operator_free(&(*psys)->op);
  free((*psys)->blocks);
  free((*psys)->wide);
  free((*psys)->fd_work);
  free(*psys);
  *psys = NULL;
}

long sc_system_cells(const sc_system *sys) { return sc_operator_cells(&sys->op); }
int sc_system_unknowns_per_cell(const sc_system *sys) { return sc_operator_m(&sys->op); }
long sc_system_size(const sc_system *sys) { return sc_operator_size(&sys->op); }

void sc_system_initial_state(const sc_system *sys, double *y0) { sc_initial_state(&sys->op, sys->cfg, y0); }

int sc_system_rhs(sc_system *sys, double t, const double *y, double *ydot, int part, char *err, size_t errlen) {
  if (part != SC_RHS_EXPLICIT && part != SC_RHS_IMPLICIT && part != SC_RHS_FULL) {
    snprintf(err, errlen, "sc_system_rhs: part %d is none of SC_RHS_EXPLICIT, SC_RHS_IMPLICIT, SC_RHS_FULL", part);
    return -1;
  }
  const int rc = sc_operator_rhs(&sys->op, t, y, ydot, part);
  if (rc) {
    snprintf(err, errlen, "%s", sys->op.failure);
    sys->op.failed = 0; /* the next call reports its own failure */
  }
  return rc;
}



/* Entries of the blocks of cells k, l with |k - l| <= w, row by row. */
static long band_nnz(long cells, long m, long w) {
  long nnz = 0;
  for (long k = 0; k < cells; k++) nnz += ((k + w < cells ? k + w : cells - 1) - (k > w ? k - w : 0) + 1) * m * m;
  return nnz;
}

static void band_pattern(long cells, int m, long w, long *row_ptr, long *col_idx) {
  long nnz = 0;
  for (long k = 0; k < cells; k++) {
    const long l0 = k > w ? k - w : 0, l1 = k + w < cells ? k + w : cells - 1;
    for (int a = 0; a < m; a++) {
      row_ptr[k * m + a] = nnz;
      for (long l = l0; l <= l1; l++)
        for (int c = 0; c < m; c++) col_idx[nnz++] = l * m + c;
    }
  }
  row_ptr[cells * m] = nnz;
}

/* blocks (sc_operator_implicit_jacobian's layout, half width w) as CSR values on band_pattern */
static void band_values(long cells, int m, long w, const double *blocks, double *values) {
  long nnz = 0;
  for (long k = 0; k < cells; k++) {
    const long l0 = k > w ? k - w : 0, l1 = k + w < cells ? k + w : cells - 1;
    for (int a = 0; a < m; a++)
      for (long l = l0; l <= l1; l++) {
        const double *b = blocks + ((size_t)k * (2 * w + 1) + (size_t)(l - k + w)) * (size_t)m * m + (size_t)a * m;
        for (int c = 0; c < m; c++) values[nnz++] = b[c];
      }
  }
}

long sc_system_jacobian_nnz(const sc_system *sys) {
  return band_nnz(sc_operator_cells(&sys->op), sc_operator_m(&sys->op), 1);
}

void sc_system_jacobian_pattern(const sc_system *sys, long *row_ptr, long *col_idx) {
  band_pattern(sc_operator_cells(&sys->op), sc_operator_m(&sys->op), 1, row_ptr, col_idx);
}

int sc_system_implicit_jacobian(sc_system *sys, double t, const double *y, double *values, char *err, size_t errlen) {
  if (sc_operator_implicit_jacobian(&sys->op, t, y, 1, sys->blocks)) {
    snprintf(err, errlen, "out of memory evaluating the implicit Jacobian");
    return -1;
  }
  band_values(sc_operator_cells(&sys->op), sc_operator_m(&sys->op), 1, sys->blocks, values);
  return 0;
}

long sc_system_full_jacobian_nnz(const sc_system *sys) {
  return band_nnz(sc_operator_cells(&sys->op), sc_operator_m(&sys->op), 2);
}

void sc_system_full_jacobian_pattern(const sc_system *sys, long *row_ptr, long *col_idx) {
  band_pattern(sc_operator_cells(&sys->op), sc_operator_m(&sys->op), 2, row_ptr, col_idx);
}

static int explicit_part(double t, const double *y, double *ydot, void *ctx) {
  return sc_operator_rhs(ctx, t, y, ydot, SC_PART_EXPLICIT);
}

/* What bdf's Newton matrix is built from (src/integrate/cvode_bdf.c): the
 * implicit part analytic, the explicit part by coloured forward differences */
int sc_system_full_jacobian(sc_system *sys, double t, const double *y, double *values, char *err, size_t errlen) {
  sc_operator *op = &sys->op;
  const long cells = sc_operator_cells(op), N = sc_operator_size(op);
  const int m = sc_operator_m(op);
  if (op->has_x) {
    snprintf(err, errlen, "sc_system_full_jacobian: the x-transport of a 2D grid couples cells beyond the banded pattern");
    return -1;
  }
  if (!sys->wide) {
    sys->wide = malloc((size_t)cells * 5 * (size_t)m * m * sizeof *sys->wide);
    sys->fd_work = malloc(3 * (size_t)N * sizeof *sys->fd_work);
    if (!sys->wide || !sys->fd_work) {
      snprintf(err, errlen, "out of memory evaluating the full Jacobian");
      return -1;
    }
  }
  if (sc_operator_implicit_jacobian(op, t, y, 2, sys->wide)) {
    snprintf(err, errlen, "out of memory evaluating the implicit Jacobian");
    return -1;
  }
  double *f0 = sys->fd_work, *yw = f0 + N, *fw = yw + N;
  int rc = explicit_part(t, y, f0, op);
  if (rc == 0) rc = sc_fd_block_jacobian(explicit_part, op, t, y, f0, (int)cells, m, 2, yw, fw, sys->wide);
  if (rc) {
    snprintf(err, errlen, "%s", op->failure);
    op->failed = 0;
    return -1;
  }
  band_values(cells, m, 2, sys->wide, values);
  return 0;
}
