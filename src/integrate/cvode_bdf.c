/* CVODE BDF (orders 1-5) on the full right-hand side, Newton with KLU.
 * The Jacobian is the analytic one of the diffusive terms plus the
 * convective (explicit) part by finite differences with a column colouring
 * on its known stencil, cells i-2 .. i+2 (minmod slopes reach one cell
 * further than the interface fluxes): 5 m evaluations of the explicit part
 * per Jacobian. */
#include <cvode/cvode.h>
#include <cvode/cvode_ls.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "impl.h"
#include "numerics/fdjac.h"

static int f_full(sunrealtype t, N_Vector y, N_Vector ydot, void *user_data) {
  sc_integrator *it = user_data;
  return it->ode.full(t, N_VGetArrayPointer(y), N_VGetArrayPointer(ydot), it->ode.ctx);
}

/* J into it->blocks */
static int jac_blocks(sc_integrator *it, sunrealtype t, N_Vector y) {
  const double *yv = N_VGetArrayPointer(y);
  if (it->ode.implicit_jacobian) {
    if (it->ode.implicit_jacobian(t, yv, it->w, it->blocks, it->ode.ctx)) return -1;
  } else {
    memset(it->blocks, 0, (size_t)it->ode.ncells * (2 * it->w + 1) * it->ode.m * it->ode.m * sizeof *it->blocks);
  }
  int rc = it->ode.jacobian_explicit_part(t, yv, it->fd_f0, it->ode.ctx);
  if (rc == 0)
    rc = sc_fd_block_jacobian(it->ode.jacobian_explicit_part, it->ode.ctx, t, yv, it->fd_f0, it->ode.ncells, it->ode.m,
                              it->w, it->fd_y, it->fd_f, it->blocks);
  it->fd_evals += 1 + (long)(2 * it->w + 1) * it->ode.m;
  return rc;
}

/* The Newton matrix I - gamma J straight into KLU's matrix; with jok the
 * Jacobian of an earlier setup (it->blocks) is reused, as CVODE allows. */
static int linsys_full(sunrealtype t, N_Vector y, N_Vector fy, SUNMatrix A, sunbooleantype jok, sunbooleantype *jcur,
                       sunrealtype gamma, void *user_data, N_Vector t1, N_Vector t2, N_Vector t3) {
  sc_integrator *it = user_data;
  (void)fy, (void)A, (void)t1, (void)t2, (void)t3;
  if (jok) {
    *jcur = SUNFALSE;
  } else {
    const int rc = jac_blocks(it, t, y);
    if (rc) return rc;
    it->jac_evals++;
    *jcur = SUNTRUE;
  }
  sc_sparse_fill_newton(it, gamma);
  return 0;
}

#define CHECK(call, what)                                                                                   \
  do {                                                                                                      \
    if ((call) != 0) {                                                                                      \
      snprintf(err, errlen, "cannot set up CVODE: %s failed%s%s", what, it->sun_msg[0] ? ": " : "", it->sun_msg); \
      return -1;                                                                                            \
    }                                                                                                       \
  } while (0)

int sc_cvode_create(sc_integrator *it, const double *y0, char *err, size_t errlen) {
  const sc_integrator_config *cfg = &it->cfg;
  (void)y0;
  it->is_cvode = 1;
  it->mem = CVodeCreate(CV_BDF, it->ctx);
  CHECK(it->mem == NULL, "CVodeCreate");
  CHECK(CVodeInit(it->mem, f_full, it->t0, it->y), "CVodeInit");
  CHECK(CVodeSetUserData(it->mem, it), "CVodeSetUserData");
  CHECK(CVodeSetErrHandlerFn(it->mem, sc_sun_err_handler, it), "CVodeSetErrHandlerFn");
  CHECK(CVodeSStolerances(it->mem, cfg->rtol, cfg->atol), "CVodeSStolerances");
  CHECK(CVodeSetMaxNumSteps(it->mem, cfg->max_steps), "CVodeSetMaxNumSteps");
  CHECK(CVodeSetMaxOrd(it->mem, cfg->max_order > 0 ? cfg->max_order : 5), "CVodeSetMaxOrd");
  if (cfg->dt > 0) CHECK(CVodeSetInitStep(it->mem, cfg->dt), "CVodeSetInitStep");
  CHECK(sc_sparse_create(it, 2), "allocating the sparse Jacobian");
  it->fd_y = malloc(3 * (size_t)it->neq * sizeof *it->fd_y);
  CHECK(it->fd_y == NULL, "allocating finite-difference work");
  it->fd_f = it->fd_y + it->neq;
  it->fd_f0 = it->fd_f + it->neq;
  it->LS = SUNLinSol_KLU(it->y, it->A, it->ctx);
  CHECK(it->LS == NULL, "SUNLinSol_KLU");
  CHECK(CVodeSetLinearSolver(it->mem, it->LS, it->A), "CVodeSetLinearSolver");
  CHECK(CVodeSetLinSysFn(it->mem, linsys_full), "CVodeSetLinSysFn");
  if (cfg->lsetup_frequency > 0) CHECK(CVodeSetLSetupFrequency(it->mem, cfg->lsetup_frequency), "CVodeSetLSetupFrequency");
  /* bdf keeps CVODE's 51 steps: its J includes coloured differences of the
   * explicit part, 5 m explicit evaluations each (docs/numerics.md) */
  if (cfg->jacobian_frequency > 0)
    CHECK(CVodeSetJacEvalFrequency(it->mem, cfg->jacobian_frequency), "CVodeSetJacEvalFrequency");
  if (cfg->max_newton_iters > 0) CHECK(CVodeSetMaxNonlinIters(it->mem, cfg->max_newton_iters), "CVodeSetMaxNonlinIters");
  if (cfg->newton_conv_coef > 0) CHECK(CVodeSetNonlinConvCoef(it->mem, cfg->newton_conv_coef), "CVodeSetNonlinConvCoef");
  return 0;
}

static const char *explain(int flag) {
  switch (flag) {
    case CV_CONV_FAILURE: return "the Newton iteration failed to converge repeatedly";
    case CV_ERR_FAILURE: return "the error test failed repeatedly";
    case CV_TOO_MUCH_WORK: return "more than solver.max_steps steps before the next output";
    case CV_TOO_MUCH_ACC: return "the tolerances are too tight for double precision";
    case CV_LSETUP_FAIL: return "the KLU factorisation of the Newton matrix failed";
    case CV_LSOLVE_FAIL: return "the KLU solve failed";
    case CV_RHSFUNC_FAIL: return "the right-hand side failed";
    case CV_REPTD_RHSFUNC_ERR: return "the right-hand side failed repeatedly (recoverable errors)";
    case CV_UNREC_RHSFUNC_ERR: return "the right-hand side failed and a smaller step did not help";
    default: return "the integrator failed";
  }
}

int sc_cvode_advance(sc_integrator *it, double tout, sc_step_check check, void *check_ctx, char *err, size_t errlen) {
  if (!(tout > it->t)) return 0;
  sunrealtype t = it->t;
  int flag = CVodeSetStopTime(it->mem, tout);
  /* with a check, one step at a time, as in sc_integrator_advance (and
   * solver.max_steps counted here) */
  for (long steps = 0; flag == CV_SUCCESS;) {
    flag = CVode(it->mem, tout, it->y, &t, check ? CV_ONE_STEP : CV_NORMAL);
    it->t = t;
    if (flag < 0 || flag == CV_ROOT_RETURN || !check || flag == CV_TSTOP_RETURN || !(t < tout)) break;
    if (check(t, N_VGetArrayPointer(it->y), check_ctx) == 4) return 4;
    if (++steps >= it->cfg.max_steps) flag = CV_TOO_MUCH_WORK;
  }
  if (flag == CV_ROOT_RETURN) return 2;
  if (flag < 0) {
    it->rhs_failed = flag == CV_RHSFUNC_FAIL || flag == CV_REPTD_RHSFUNC_ERR || flag == CV_UNREC_RHSFUNC_ERR;
    sunrealtype h = 0;
    CVodeGetCurrentStep(it->mem, &h);
    char *name = CVodeGetReturnFlagName(flag); /* malloc'd by SUNDIALS */
    snprintf(err, errlen, "the integrator stopped at t = %.17g with step size %.3g: %s (CVODE %s: %s)", it->t, h,
             explain(flag), name ? name : "?", it->sun_msg[0] ? it->sun_msg : "no message");
    free(name);
    return -1;
  }
  return 0;
}

void sc_cvode_stats(const sc_integrator *it, sc_integrator_stats *s) {
  long nfe = 0;
  sunrealtype h = 0;
  CVodeGetNumSteps(it->mem, &s->steps);
  CVodeGetNumErrTestFails(it->mem, &s->error_test_fails);
  CVodeGetNumRhsEvals(it->mem, &nfe);
  CVodeGetLastStep(it->mem, &h);
  CVodeGetNumNonlinSolvIters(it->mem, &s->newton_iters);
  CVodeGetNumNonlinSolvConvFails(it->mem, &s->conv_fails);
  CVodeGetNumLinSolvSetups(it->mem, &s->lin_setups);
  s->jac_evals = it->jac_evals; /* the linear-system function's own count */
  s->rhs_explicit = nfe + it->fd_evals; /* full evaluations, plus the explicit part for the Jacobian */
  s->klu_factorizations = s->lin_setups;
  s->last_step = h;
}

void sc_cvode_free(sc_integrator *it) { CVodeFree(&it->mem); }

static int root_adapter(sunrealtype t, N_Vector y, sunrealtype *g, void *user_data) {
  sc_integrator *it = user_data;
  return it->root_fn(t, N_VGetArrayPointer(y), g, it->root_ctx);
}

int sc_cvode_set_roots(sc_integrator *it, int *directions) {
  int rc = CVodeRootInit(it->mem, it->nroots, root_adapter);
  if (rc == 0) rc = CVodeSetRootDirection(it->mem, directions);
  if (rc == 0) rc = CVodeSetNoInactiveRootWarn(it->mem);
  return rc;
}

void sc_cvode_root_info(const sc_integrator *it, int *info) { CVodeGetRootInfo(it->mem, info); }
