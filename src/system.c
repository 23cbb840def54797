/* The semi-discrete system through the public API: the scene's operator
 * (src/numerics/kt.c) and the initial state the runs start from
 * (src/timeloop/setup.c), with the implicit Jacobian's banded blocks laid
 * out as compressed sparse rows of a fixed pattern. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "api.h"
#include "simulate.h"

struct sc_system {
  sc_operator op;
  const sc_config *cfg;
  double *blocks; /* cells x 3 x m x m: sc_operator_implicit_jacobian's blocks at half width 1 */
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



long sc_system_jacobian_nnz(const sc_system *sys) {
  const long cells = sc_operator_cells(&sys->op);
  const long m = sc_operator_m(&sys->op);
  return (3 * cells - 2) * m * m; /* three blocks a row, two in the first and last */
}

void sc_system_jacobian_pattern(const sc_system *sys, long *row_ptr, long *col_idx) {
  const long cells = sc_operator_cells(&sys->op);
  const int m = sc_operator_m(&sys->op);
  long nnz = 0;
  for (long k = 0; k < cells; k++) {
    const long l0 = k > 0 ? k - 1 : 0, l1 = k + 1 < cells ? k + 1 : k;
    for (int a = 0; a < m; a++) {
      row_ptr[k * m + a] = nnz;
      for (long l = l0; l <= l1; l++)
        for (int c = 0; c < m; c++) col_idx[nnz++] = l * m + c;
    }
  }
  row_ptr[cells * m] = nnz;

}

int sc_system_implicit_jacobian(sc_system *sys, double t, const double *y, double *values, char *err, size_t errlen) {
  const long cells = sc_operator_cells(&sys->op);
  const int m = sc_operator_m(&sys->op);
  if (sc_operator_implicit_jacobian(&sys->op, t, y, 1, sys->blocks)) {
    snprintf(err, errlen, "out of memory evaluating the implicit Jacobian");
    return -1;
  }
  long nnz = 0;
  for (long k = 0; k < cells; k++) {
    const long l0 = k > 0 ? k - 1 : 0, l1 = k + 1 < cells ? k + 1 : k;
    for (int a = 0; a < m; a++)
      for (long l = l0; l <= l1; l++) {
        const double *b = sys->blocks + ((size_t)k * 3 + (size_t)(l - k + 1)) * (size_t)m * m + (size_t)a * m;
        for (int c = 0; c < m; c++) values[nnz++] = b[c];
      }
  }
  return 0;
}
