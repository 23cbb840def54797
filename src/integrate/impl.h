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
  SUNMatrix A;         /* CSR (imex) or CSC (bdf), fixed pattern: banded blocks of half width w */
  SUNLinearSolver LS;
  SUNNonlinearSolver NLS; /* imex: our Newton solver, for its convergence test */
  double nls_crate, nls_delp; /* that test's rate and last correction norm, within one stage */
  int w;
  int rows;            /* it->A in compressed rows (imex), else columns */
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

/* KLU for it->A (imex): SUNDIALS' KLU solver with KLU's row scaling and
 * input check off, in the natural order (see sparse.c). NULL on failure. */
SUNLinearSolver sc_sparse_klu(sc_integrator *it);

/* Builds it->A and it->blocks for half width w: by rows if it->rows is
 * set, the pattern written here; by columns, the pattern comes with every
 * fill. No values until sc_sparse_fill_newton. 0 or -1. */
int sc_sparse_create(sc_integrator *it, int w);
/* Writes I - gamma J (J: it->blocks) into it->A: the values, and the
 * pattern where it is not there (by rows: written at creation, and again
 * only after a SUNMatZero; by columns: every time). */
void sc_sparse_fill_newton(sc_integrator *it, double gamma);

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
