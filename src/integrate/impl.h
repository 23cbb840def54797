/* Private to src/integrate/: the integrator record and the sparse Newton
 * matrix shared by the ARKODE and CVODE back ends. */
#ifndef SC_INTEGRATE_IMPL_H
#define SC_INTEGRATE_IMPL_H

#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sundials/sundials_nonlinearsolver.h>
#include <sunlinsol/sunlinsol_klu.h>
#include <sunmatrix/sunmatrix_sparse.h>

#include "integrator.h"

#if SUNDIALS_VERSION_MAJOR >= 7
#define SC_SUN_COMM SUN_COMM_NULL
#else
#define SC_SUN_COMM NULL
#endif

struct sc_integrator {
  sc_integrator_config cfg;
  sc_ode ode;
  long neq;
  SUNContext ctx;
  N_Vector y;
  void *mem;           /* ARKStep or CVODE memory */
  int is_cvode;
  SUNMatrix A;         /* bdf: CSC, fixed pattern: banded blocks of half width w (imex: NULL, newton_sum.c) */
  SUNLinearSolver LS;
  SUNNonlinearSolver NLS; /* imex: our Newton solver, for its convergence test */
  double nls_crate, nls_delp; /* that test's rate and last correction norm, within one stage */
  int w;
  int rows;            /* imex: Newton matrices in compressed rows (newton_sum.c), else it->A by columns */
  double *blocks;      /* nz x (2w+1) x m x m */
  double *fd_y, *fd_f, *fd_f0; /* finite-difference work (bdf), one allocation */
  long fd_evals;       /* explicit-part evaluations made for the Jacobian */
  double t0, t;
  long steps_taken;    /* heun: our own count, to land on step boundaries */
  char sun_msg[512];   /* last message from SUNDIALS */
  int rhs_failed;      /* the last failure was the right-hand side's */
  sc_root_fn root_fn;  /* rootfinding, when set */
  void *root_ctx;
  int nroots;
  int weights_set;     /* heun: the constant error weights are in place */
  long jac_evals;      /* Jacobians built by the linear-system functions */
  double erk_stab;     /* erk: the table's real stability interval over forward Euler's (2) */
};

/* SUNDIALS' KLU solver for A with KLU's row scaling and input check off, in
 * the natural order (see sparse.c). NULL on failure. */
SUNLinearSolver sc_sparse_klu(N_Vector y, SUNMatrix A, SUNContext ctx);

/* SUNLinSolSetup of a KLU solver from sc_sparse_klu, then, on factors still
 * in KLU's own order, the rows of each column of L in decreasing order,
 * which klu_tsolve's backward solve takes faster (sparse.c). *refused is
 * set, and nothing is reordered from then on, where KLU's factors are not
 * laid out as expected. SUNLinSolSetup's return value. */
int sc_sparse_klu_setup(SUNLinearSolver LS, SUNMatrix A, int *refused);

/* Builds it->blocks for half width w and, by columns (bdf), it->A; no
 * values until sc_sparse_fill_newton. By rows (imex) the Newton solver
 * makes its own matrices (newton_sum.c). 0 or -1. */
int sc_sparse_create(sc_integrator *it, int w);
/* Writes I - gamma J (J: it->blocks) into it->A by columns, values and
 * pattern (bdf). */
void sc_sparse_fill_newton(sc_integrator *it, double gamma);
/* A band of half width w over nc cells of k unknowns, by rows, its pattern
 * written and no values (NULL on failure); and c J + d I written into such
 * a matrix of it->ode.m unknowns a cell. */
SUNMatrix sc_sparse_band_rows(SUNContext ctx, int nc, int k, int w);
void sc_sparse_fill_rows(sc_integrator *it, SUNMatrix A, double cj, double d);

/* imex's Newton solver (newton_sum.c): KLU in sum coordinates where the
 * Jacobian allows them, else on the whole matrix. The matrix to hand to
 * ARKODE (the solver ignores it and fills its own); the update of the
 * Newton matrix from it->blocks (0, or -1 when memory runs out); whether
 * the last update used the whole matrix. */
SUNLinearSolver sc_newton_sum_create(sc_integrator *it);
SUNMatrix sc_newton_sum_matrix(SUNLinearSolver S);
int sc_newton_sum_fill(SUNLinearSolver S, double gamma);
int sc_newton_sum_whole(SUNLinearSolver S);

/* Installs the project's serial vector operations (nvector_ops.c) in v's ops
 * table, which SUNDIALS copies to every vector it clones from v. */
void sc_nvector_fast_ops(N_Vector v);

/* Keeps SUNDIALS' last message in it->sun_msg (user data: the integrator). */
void sc_sun_err_handler(int code, const char *module, const char *function, char *msg, void *user_data);

int sc_cvode_create(sc_integrator *it, const double *y0, char *err, size_t errlen);
int sc_cvode_advance(sc_integrator *it, double tout, sc_step_check check, void *check_ctx, char *err, size_t errlen);
void sc_cvode_stats(const sc_integrator *it, sc_integrator_stats *s);
void sc_cvode_free(sc_integrator *it);
int sc_cvode_set_roots(sc_integrator *it, int *directions);
void sc_cvode_root_info(const sc_integrator *it, int *info);

#endif
