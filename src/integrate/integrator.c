/* ARKStep behind the integrator interface (CVODE's BDF is in cvode_bdf.c).
 *
 * heun: ARKStep in explicit mode with ARKODE_HEUN_EULER_2_1_2 at a fixed step,
 *   one step per call (ARK_ONE_STEP), so that every output is a step boundary
 *   and nothing is interpolated. Not ERKStep: on SUNDIALS 5.8-6.6 it reuses
 *   the last stage as f(y_{n+1}) for this table (upstream issue #311), which
 *   is not Heun (shared/docs/sundials-notes.md). Two RHS calls per step.
 * erk: ARKStep in explicit mode, adaptive, with a named table.
 * imex: ARKStep with the convective and source terms explicit and the
 *   diffusive terms implicit; Newton with the analytic block-tridiagonal
 *   Jacobian of the implicit part, solved by KLU; the Newton matrix
 *   I - gamma J is written by our linear-system function (sparse.c). ARKStepSetLinear is not
 *   used: the pressure-diffusion coefficient depends on phi.
 * Every output time is a stop time, so outputs are ends of real steps. */
#include <arkode/arkode_arkstep.h>
#include <math.h>
#include <sunnonlinsol/sunnonlinsol_newton.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "impl.h"

static int fe_adapter(sunrealtype t, N_Vector y, N_Vector ydot, void *user_data) {
  sc_integrator *it = user_data;
  sc_ode_rhs f = it->cfg.method == SC_METHOD_IMEX ? it->ode.explicit_part : it->ode.full;
  return f(t, N_VGetArrayPointer(y), N_VGetArrayPointer(ydot), it->ode.ctx);
}

static int fi_adapter(sunrealtype t, N_Vector y, N_Vector ydot, void *user_data) {
  sc_integrator *it = user_data;
  return it->ode.implicit_part(t, N_VGetArrayPointer(y), N_VGetArrayPointer(ydot), it->ode.ctx);
}

/* The Newton matrix I - gamma J straight into KLU's matrix. jok: SUNDIALS
 * allows the Jacobian of an earlier setup (it->blocks) to be reused. */
static int linsys_adapter(sunrealtype t, N_Vector y, N_Vector fy, SUNMatrix A, SUNMatrix M, sunbooleantype jok,
                          sunbooleantype *jcur, sunrealtype gamma, void *user_data, N_Vector t1, N_Vector t2,
                          N_Vector t3) {
  sc_integrator *it = user_data;
  (void)fy, (void)A, (void)M, (void)t1, (void)t2, (void)t3;
  if (jok) {
    *jcur = SUNFALSE;
  } else {
    if (it->ode.implicit_jacobian(t, N_VGetArrayPointer(y), it->w, it->blocks, it->ode.ctx)) return -1;
    it->jac_evals++;
    *jcur = SUNTRUE;
  }
  return sc_newton_sum_fill(it->LS, gamma);
}

/* Newton convergence test of each implicit stage, in place of ARKODE's.
 * With the stage values of fi deduced (below), the error test does not see
 * an unconverged stage: what the Newton iteration leaves goes straight into
 * the solution. ARKODE's test is not strict enough for that once the Newton
 * matrix is kept over steps: it starts each stage from the convergence rate
 * of the previous one, so a stale matrix's first correction could be
 * accepted (up to tol / crate), and its coefficient, 0.1 of the local
 * tolerance, is what a linearly converging (reused-matrix) iteration just
 * reaches. Measured (docs/numerics.md): with the matrix kept 20 steps the
 * errors of cases/stiff/ten_P100_nz400.yaml rose 10-100x above those of a
 * fresh matrix at rtol 1e-3 and 1e-4; with the rate measured within the
 * stage and the coefficient 0.01 they are those of a fresh matrix again.
 * ARKODE's constants otherwise (crdown 0.3, rdiv 2.3). */
static int stage_conv_test(SUNNonlinearSolver NLS, N_Vector ycor, N_Vector del, sunrealtype tol, N_Vector ewt,
                           void *ctest_data) {
  sc_integrator *it = ctest_data;
  (void)ycor;
  int m = 0;
  if (SUNNonlinSolGetCurIter(NLS, &m) != SUN_NLS_SUCCESS) return -1;
  const double delnorm = N_VWrmsNorm(del, ewt);
  it->nls_crate = m == 0 ? 1 : fmax(0.3 * it->nls_crate, delnorm / it->nls_delp);
  if (fmin(it->nls_crate, 1) * delnorm <= tol) return SUN_NLS_SUCCESS;
  if (m >= 1 && delnorm > 2.3 * it->nls_delp) return SUN_NLS_CONV_RECVR;
  it->nls_delp = delnorm;
  return SUN_NLS_CONTINUE;
}

/* Error weights for fixed explicit steps: 0 once, then left alone. */
static int unit_weights(N_Vector y, N_Vector ewt, void *user_data) {
  sc_integrator *it = user_data;
  (void)y;
  if (!it->weights_set) {
    N_VConst(0, ewt);
    it->weights_set = 1;
  }
  return 0;
}

void sc_sun_err_handler(int code, const char *module, const char *function, char *msg, void *user_data) {
  sc_integrator *it = user_data;
  (void)code;
  snprintf(it->sun_msg, sizeof it->sun_msg, "%s/%s: %s", module, function, msg);
}

static int erk_table(const char *name) {
  if (!name || strcmp(name, "dormand_prince") == 0) return ARKODE_DORMAND_PRINCE_7_4_5;
  if (strcmp(name, "heun_euler") == 0) return ARKODE_HEUN_EULER_2_1_2;
  if (strcmp(name, "bogacki_shampine") == 0) return ARKODE_BOGACKI_SHAMPINE_4_2_3;
  if (strcmp(name, "verner") == 0) return ARKODE_VERNER_8_5_6;
  return -1;
}

/* The real stability interval of an explicit table: the largest r with
 * |R(-x)| <= 1 for x in [0, r], R(z) = 1 + z b^T (I - z A)^{-1} 1, by
 * forward substitution (A strictly lower) on a grid of 1e-4; 0 without the
 * table. Heun-Euler 2, Bogacki-Shampine 2.51, Dormand-Prince 3.31. */
static double real_stability_interval(int table) {
  ARKodeButcherTable B = ARKodeButcherTable_LoadERK(table);
  if (!B) return 0;
  const int s = B->stages;
  double g[16], r = 0;
  for (int k = 1; k <= 200000 && s <= 16; k++) {
    const double z = -1e-4 * k;
    double R = 1;
    for (int i = 0; i < s; i++) {
      double a = 0;
      for (int j = 0; j < i; j++) a += B->A[i][j] * g[j];
      g[i] = 1 + z * a;
      R += z * B->b[i] * g[i];
    }
    if (fabs(R) > 1 + 1e-12) break;
    r = -z;
  }
  ARKodeButcherTable_Free(B);
  return r;
}

int sc_integrator_erk_table_info(const char *name, int *stages, double *interval) {
  const int table = erk_table(name);
  ARKodeButcherTable B = table < 0 ? NULL : ARKodeButcherTable_LoadERK(table);
  if (!B) return -1;
  *stages = B->stages;
  ARKodeButcherTable_Free(B);
  *interval = real_stability_interval(table);
  return *interval > 0 ? 0 : -1;
}

/* ARKODE's explicit stability bound (it takes cfl x this as the largest
 * step): the table's interval times forward Euler's diffusive step */
static int erk_stability(N_Vector y, sunrealtype t, sunrealtype *hstab, void *user_data) {
  sc_integrator *it = user_data;
  (void)t;
  *hstab = it->erk_stab * it->ode.diffusive_step(N_VGetArrayPointer(y), it->ode.ctx);
  return 0;
}

/* ARK pairs: explicit and implicit tables of one method */
static int imex_tables(const char *name, int *etable, int *itable) {
  if (!name || strcmp(name, "ark324") == 0) {
    *etable = ARKODE_ARK324L2SA_ERK_4_2_3;
    *itable = ARKODE_ARK324L2SA_DIRK_4_2_3;
  } else if (strcmp(name, "ark436") == 0) {
    *etable = ARKODE_ARK436L2SA_ERK_6_3_4;
    *itable = ARKODE_ARK436L2SA_DIRK_6_3_4;
  } else if (strcmp(name, "ark548") == 0) {
    *etable = ARKODE_ARK548L2SA_ERK_8_4_5;
    *itable = ARKODE_ARK548L2SA_DIRK_8_4_5;
  } else {
    return -1;
  }
  return 0;
}

#define CHECK(call, what)                                                                           \
  do {                                                                                              \
    if ((call) != 0) {                                                                              \
      snprintf(err, errlen, "cannot set up the integrator: %s failed%s%s", what, it->sun_msg[0] ? ": " : "", \
               it->sun_msg);                                                                        \
      sc_integrator_free(&it);                                                                      \
      return -1;                                                                                    \
    }                                                                                               \
  } while (0)

int sc_integrator_create(const sc_integrator_config *cfg, const sc_ode *ode, double t0, const double *y0,
                         sc_integrator **out, char *err, size_t errlen) {
  *out = NULL;
  sc_integrator *it = calloc(1, sizeof *it);
  if (!it) {
    snprintf(err, errlen, "out of memory");
    return -1;
  }
  it->cfg = *cfg;
  it->ode = *ode;
  it->neq = (long)ode->ncells * ode->m;
  it->t0 = it->t = t0;
  CHECK(SUNContext_Create(SC_SUN_COMM, &it->ctx), "SUNContext_Create");
  it->y = N_VNew_Serial((sunindextype)it->neq, it->ctx);
  CHECK(it->y == NULL, "N_VNew_Serial");
  sc_nvector_fast_ops(it->y); /* before any clone */
  memcpy(N_VGetArrayPointer(it->y), y0, (size_t)it->neq * sizeof *y0);
  if (cfg->method == SC_METHOD_BDF) {
    if (sc_cvode_create(it, y0, err, errlen)) {
      sc_integrator_free(&it);
      return -1;
    }
    *out = it;
    return 0;
  }
  const int imex = cfg->method == SC_METHOD_IMEX && ode->implicit_part;
  it->mem = ARKStepCreate(fe_adapter, imex ? fi_adapter : NULL, t0, it->y, it->ctx);
  CHECK(it->mem == NULL, "ARKStepCreate");
  CHECK(ARKStepSetUserData(it->mem, it), "ARKStepSetUserData");
  CHECK(ARKStepSetErrHandlerFn(it->mem, sc_sun_err_handler, it), "ARKStepSetErrHandlerFn");
  if (cfg->method == SC_METHOD_HEUN) {
    CHECK(ARKStepSetTableNum(it->mem, ARKODE_DIRK_NONE, ARKODE_HEUN_EULER_2_1_2), "ARKStepSetTableNum(HEUN_EULER_2_1_2)");
    CHECK(ARKStepSetFixedStep(it->mem, cfg->dt), "ARKStepSetFixedStep");
    /* What a fixed explicit step does not need (SUNDIALS 6.4.1 cannot switch
     * interpolation off; ARK_INTERP_NONE comes later): the Lagrange module
     * of the lowest degree keeps one copy of y per step, where Hermite keeps
     * y and f(y) and makes ARKODE evaluate the full RHS at the end of each
     * step into a separate vector (copied into the next step's first stage);
     * and the error weights, which no fixed explicit step reads (no error
     * test, no Newton solve; ARKODE's "too much accuracy" norm is ignored at
     * a fixed step), are set to 0 once instead of recomputed from y after
     * every step (0 also halves the cost of that norm). Results are
     * bit-for-bit those of the default settings: column.csv of eight heun
     * scenes compared byte for byte (docs/performance.md), and the hand-loop
     * comparison and RHS count of tests/test_heun_parity.c. */
    CHECK(ARKStepSetInterpolantType(it->mem, ARK_INTERP_LAGRANGE), "ARKStepSetInterpolantType");
    CHECK(ARKStepSetInterpolantDegree(it->mem, 0), "ARKStepSetInterpolantDegree");
    CHECK(ARKStepWFtolerances(it->mem, unit_weights), "ARKStepWFtolerances");
    *out = it;
    return 0;
  }
  if (cfg->method == SC_METHOD_ERK) {
    const int table = erk_table(cfg->erk_table);
    CHECK(table < 0, "choosing the erk table");
    CHECK(ARKStepSetTableNum(it->mem, ARKODE_DIRK_NONE, table), "ARKStepSetTableNum");
    /* Steps inside the stability interval of the diffusive terms. The error
     * estimate does not see an unstable mode while it is small, so ARKODE's
     * controller takes steps beyond the interval where the solution is
     * smooth; the round-off in sum phi (and in every phi), a zigzag of the
     * grid's fastest diffusive mode, then grows by |R(h lambda)| per step
     * (7.5 for Bogacki-Shampine at h lambda = -4.3) until the error test
     * sees it at the level of the tolerances (docs/numerics.md). The bound
     * dz^2 / (2 K) is already below the grid's own; 0.99 of it (ARKODE
     * refuses a fraction of 1). */
    if (ode->diffusive_step) {
      it->erk_stab = real_stability_interval(table) / 2;
      CHECK(!(it->erk_stab > 0), "the stability interval of the erk table");
      CHECK(ARKStepSetStabilityFn(it->mem, erk_stability, it), "ARKStepSetStabilityFn");
      CHECK(ARKStepSetCFLFraction(it->mem, 0.99), "ARKStepSetCFLFraction");
    }
  } else {
    int etable, itable;
    CHECK(imex_tables(cfg->imex_table, &etable, &itable), "choosing the imex tables");
    /* without diffusive terms the scene has no implicit part: the explicit table alone */
    CHECK(ARKStepSetTableNum(it->mem, imex ? itable : ARKODE_DIRK_NONE, etable), "ARKStepSetTableNum");
    if (imex) {
      it->rows = 1; /* KLU then solves with the transposed factors: sparse.c */
      CHECK(sc_sparse_create(it, 1), "allocating the sparse Jacobian");
      it->LS = sc_newton_sum_create(it);
      CHECK(it->LS == NULL, "the KLU Newton solver");
      CHECK(ARKStepSetLinearSolver(it->mem, it->LS, sc_newton_sum_matrix(it->LS)), "ARKStepSetLinearSolver");
      CHECK(ARKStepSetLinSysFn(it->mem, linsys_adapter), "ARKStepSetLinSysFn");
      /* our own Newton solver, so that its convergence test can be ours
       * (ARKStepSetNonlinearSolver installs ARKODE's; it is replaced after) */
      it->NLS = SUNNonlinSol_Newton(it->y, it->ctx);
      CHECK(it->NLS == NULL, "SUNNonlinSol_Newton");
      CHECK(ARKStepSetNonlinearSolver(it->mem, it->NLS), "ARKStepSetNonlinearSolver");
      CHECK(SUNNonlinSolSetConvTestFn(it->NLS, stage_conv_test, it), "SUNNonlinSolSetConvTestFn");
      CHECK(ARKStepSetNonlinConvCoef(it->mem, cfg->newton_conv_coef > 0 ? cfg->newton_conv_coef : 0.01),
            "ARKStepSetNonlinConvCoef");
      CHECK(ARKStepSetPredictorMethod(it->mem, cfg->predictor), "ARKStepSetPredictorMethod");
      /* Take fi(z_j) of each solved stage from the stage equation instead of
       * evaluating it: an evaluation multiplies the Newton error by h |J|,
       * which at P0 = 1000 is 1e5, and at rtol 1e-3 that error spoiled later
       * stages until the error test failed at any step size. Deduced values
       * keep per-species mass and sum phi exact. The price: an unconverged
       * stage is no longer seen by the error test, so the Newton iteration
       * must be converged by its own test (stage_conv_test); with that test
       * the Newton matrix is kept up to 20 steps (solver.lsetup_frequency)
       * as ARKODE's default would (docs/numerics.md). */
      CHECK(ARKStepSetDeduceImplicitRhs(it->mem, SUNTRUE), "ARKStepSetDeduceImplicitRhs");
      if (cfg->max_newton_iters > 0)
        CHECK(ARKStepSetMaxNonlinIters(it->mem, cfg->max_newton_iters), "ARKStepSetMaxNonlinIters");
      CHECK(ARKStepSetLSetupFrequency(it->mem, cfg->lsetup_frequency > 0 ? (int)cfg->lsetup_frequency : 20),
            "ARKStepSetLSetupFrequency");
      /* A fresh J at every update of the Newton matrix (ARKODE keeps J for
       * 51 steps and only rescales gamma): the update already costs a KLU
       * refactorisation, about four evaluations of the analytic J. A stale
       * J costs Newton iterations and convergence failures, and what its
       * slower iteration leaves reaches the solution through the deduced
       * stage values (docs/numerics.md, "The Jacobian's age"). */
      CHECK(ARKStepSetJacEvalFrequency(it->mem, cfg->jacobian_frequency > 0 ? cfg->jacobian_frequency : 1),
            "ARKStepSetJacEvalFrequency");
    }
  }
  /* step control: ARKODE's defaults (PID over the embedding's order, bias
   * 1.5, safety 0.96, growth 20, steps within 1.5x kept, 0.3 and 0.25 after
   * error and convergence failures) unless the scene sets them */
  if (cfg->adaptivity > 0 || cfg->adaptivity_order)
    CHECK(ARKStepSetAdaptivityMethod(it->mem, cfg->adaptivity, 1, cfg->adaptivity_order, NULL),
          "ARKStepSetAdaptivityMethod");
  if (cfg->max_growth > 0) CHECK(ARKStepSetMaxGrowth(it->mem, cfg->max_growth), "ARKStepSetMaxGrowth");
  if (cfg->step_hold > 0) CHECK(ARKStepSetFixedStepBounds(it->mem, 1, cfg->step_hold), "ARKStepSetFixedStepBounds");
  if (cfg->error_bias > 0) CHECK(ARKStepSetErrorBias(it->mem, cfg->error_bias), "ARKStepSetErrorBias");
  if (cfg->safety > 0) CHECK(ARKStepSetSafetyFactor(it->mem, cfg->safety), "ARKStepSetSafetyFactor");
  if (cfg->max_efail_growth > 0) CHECK(ARKStepSetMaxEFailGrowth(it->mem, cfg->max_efail_growth), "ARKStepSetMaxEFailGrowth");
  if (cfg->max_cfail_growth > 0 && imex)
    CHECK(ARKStepSetMaxCFailGrowth(it->mem, cfg->max_cfail_growth), "ARKStepSetMaxCFailGrowth");
  CHECK(ARKStepSStolerances(it->mem, cfg->rtol, cfg->atol), "ARKStepSStolerances");
  CHECK(ARKStepSetMaxNumSteps(it->mem, cfg->max_steps), "ARKStepSetMaxNumSteps");
  if (cfg->fixed_step) CHECK(ARKStepSetFixedStep(it->mem, cfg->dt), "ARKStepSetFixedStep");
  else if (cfg->dt > 0) CHECK(ARKStepSetInitStep(it->mem, cfg->dt), "ARKStepSetInitStep");
  *out = it;
  return 0;
}

/* What a failure flag means, in words. */
static const char *explain(int flag) {
  switch (flag) {
    case ARK_CONV_FAILURE: return "the Newton iteration failed to converge repeatedly";
    case ARK_ERR_FAILURE: return "the error test failed repeatedly";
    case ARK_TOO_MUCH_WORK: return "more than solver.max_steps steps before the next output";
    case ARK_TOO_MUCH_ACC: return "the tolerances are too tight for double precision";
    case ARK_LSETUP_FAIL: return "the KLU factorisation of the Newton matrix failed";
    case ARK_LSOLVE_FAIL: return "the KLU solve failed";
    case ARK_RHSFUNC_FAIL: return "the right-hand side failed";
    case ARK_REPTD_RHSFUNC_ERR: return "the right-hand side failed repeatedly (recoverable errors)";
    case ARK_UNREC_RHSFUNC_ERR: return "the right-hand side failed and a smaller step did not help";
    case ARK_NLS_SETUP_FAIL: return "the Newton solver setup failed";
    default: return "the integrator failed";
  }
}

static int fail_step(sc_integrator *it, int flag, char *err, size_t errlen) {
  it->rhs_failed = flag == ARK_RHSFUNC_FAIL || flag == ARK_REPTD_RHSFUNC_ERR || flag == ARK_UNREC_RHSFUNC_ERR;
  sunrealtype h = 0;
  ARKStepGetCurrentStep(it->mem, &h);
  char *name = ARKStepGetReturnFlagName(flag); /* malloc'd by SUNDIALS */
  snprintf(err, errlen, "the integrator stopped at t = %.17g with step size %.3g: %s (ARKODE %s: %s)", it->t, h,
           explain(flag), name ? name : "?", it->sun_msg[0] ? it->sun_msg : "no message");
  free(name);
  return -1;
}

int sc_integrator_advance(sc_integrator *it, double tout, sc_step_check check, void *check_ctx, char *err,
                          size_t errlen) {
  if (it->is_cvode) return sc_cvode_advance(it, tout, check, check_ctx, err, errlen);
  sunrealtype t = it->t;
  if (it->cfg.method == SC_METHOD_HEUN) {
    const long target = lround((tout - it->t0) / it->cfg.dt);
    while (it->steps_taken < target) {
      /* any tout beyond the step: one-step mode never goes past one step (a
       * call per step costs ARKODE 250 instructions more than ARK_NORMAL
       * over many steps would, docs/performance.md; it keeps the check
       * after every step plain) */
      const int flag = ARKStepEvolve(it->mem, tout + it->cfg.dt, it->y, &t, ARK_ONE_STEP);
      it->t = t;
      if (flag < 0) return fail_step(it, flag, err, errlen);
      it->steps_taken++;
      const int c = check ? check(t, N_VGetArrayPointer(it->y), check_ctx) : 0;
      if (c == 2 || c == 4) return c; /* a criterion crossed zero at this step boundary; a stop was asked for */
      if (c) {
        snprintf(err, errlen, "stopped by the state check");
        return 1;
      }
    }
    return 0;
  }
  if (!(tout > it->t)) return 0;
  int flag = ARKStepSetStopTime(it->mem, tout);
  if (flag != 0) return fail_step(it, flag, err, errlen);
  /* with a check, one step at a time (the same steps: the stop time bounds
   * each), so that a stop asked for between outputs is honoured at once;
   * solver.max_steps, which ARKODE counts per call, is then counted here */
  for (long steps = 0;;) {
    flag = ARKStepEvolve(it->mem, tout, it->y, &t, check ? ARK_ONE_STEP : ARK_NORMAL);
    it->t = t;
    if (flag < 0) return fail_step(it, flag, err, errlen);
    if (flag == ARK_ROOT_RETURN) return 2;
    if (!check || flag == ARK_TSTOP_RETURN || !(t < tout)) return 0;
    if (check(t, N_VGetArrayPointer(it->y), check_ctx) == 4) return 4;
    if (++steps >= it->cfg.max_steps) return fail_step(it, ARK_TOO_MUCH_WORK, err, errlen);
  }
}

static int root_adapter(sunrealtype t, N_Vector y, sunrealtype *g, void *user_data) {
  sc_integrator *it = user_data;
  return it->root_fn(t, N_VGetArrayPointer(y), g, it->root_ctx);
}

int sc_integrator_set_roots(sc_integrator *it, int nroots, sc_root_fn g, void *ctx, int *directions, char *err,
                            size_t errlen) {
  it->root_fn = g;
  it->root_ctx = ctx;
  it->nroots = nroots;
  if (it->cfg.method == SC_METHOD_HEUN) return 0;
  int rc;
  if (it->is_cvode) rc = sc_cvode_set_roots(it, directions);
  else {
    rc = ARKStepRootInit(it->mem, nroots, root_adapter);
    if (rc == 0) rc = ARKStepSetRootDirection(it->mem, directions);
    if (rc == 0) rc = ARKStepSetNoInactiveRootWarn(it->mem);
  }
  if (rc) snprintf(err, errlen, "cannot set up rootfinding: %s", it->sun_msg[0] ? it->sun_msg : "SUNDIALS refused");
  return rc ? -1 : 0;
}

void sc_integrator_root_info(const sc_integrator *it, int *info) {
  if (it->is_cvode) sc_cvode_root_info(it, info);
  else ARKStepGetRootInfo(it->mem, info);
}

int sc_integrator_rhs_failed(const sc_integrator *it) { return it->rhs_failed; }

const double *sc_integrator_state(const sc_integrator *it) { return N_VGetArrayPointer(it->y); }
double sc_integrator_time(const sc_integrator *it) { return it->t; }

void sc_integrator_get_stats(const sc_integrator *it, sc_integrator_stats *s) {
  memset(s, 0, sizeof *s);
  if (it->is_cvode) {
    sc_cvode_stats(it, s);
    return;
  }
  long nfe = 0, nfi = 0;
  sunrealtype h = 0;
  ARKStepGetNumSteps(it->mem, &s->steps);
  ARKStepGetNumErrTestFails(it->mem, &s->error_test_fails);
  ARKStepGetNumRhsEvals(it->mem, &nfe, &nfi);
  ARKStepGetLastStep(it->mem, &h);
  s->rhs_explicit = nfe;
  s->rhs_implicit = nfi;
  s->last_step = h;
  if (it->LS) {
    ARKStepGetNumNonlinSolvIters(it->mem, &s->newton_iters);
    ARKStepGetNumNonlinSolvConvFails(it->mem, &s->conv_fails);
    ARKStepGetNumLinSolvSetups(it->mem, &s->lin_setups);
    s->jac_evals = it->jac_evals; /* the linear-system function's own count */
    s->klu_factorizations = s->lin_setups;
  }
}

void sc_integrator_free(sc_integrator **pit) {
  if (!pit || !*pit) return;
  sc_integrator *it = *pit;
  if (it->mem) {
    if (it->is_cvode) sc_cvode_free(it);
    else ARKStepFree(&it->mem);
  }
  if (it->NLS) SUNNonlinSolFree(it->NLS);
  if (it->LS) SUNLinSolFree(it->LS);
  if (it->A) SUNMatDestroy(it->A);
  if (it->y) N_VDestroy(it->y);
  if (it->ctx) SUNContext_Free(&it->ctx);
  free(it->blocks);
  free(it->fd_y);
  free(it);
  *pit = NULL;
}
