/* ARKODE behind the integrator interface.
 *
 * heun: ARKStep in explicit mode with ARKODE_HEUN_EULER_2_1_2 at a fixed step,
 *   one step per call (ARK_ONE_STEP), so that every output is a step boundary
 *   and nothing is interpolated. Not ERKStep: on SUNDIALS 5.8-6.6 it reuses
 *   the last stage as f(y_{n+1}) for this table (upstream issue #311), which
 *   is not Heun (shared/docs/sundials-notes.md). Two RHS calls per step.
 * erk: ARKStep in explicit mode, adaptive, with a named table; each output
 *   time is a stop time, so outputs are integrator steps that end exactly there.
 */
#include "integrator.h"

#include <arkode/arkode_arkstep.h>
#include <math.h>
#include <nvector/nvector_serial.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sundials/sundials_context.h>

#if SUNDIALS_VERSION_MAJOR >= 7
#define SC_SUN_COMM SUN_COMM_NULL
#else
#define SC_SUN_COMM NULL
#endif

struct sc_integrator {
  sc_integrator_config cfg;
  SUNContext ctx;
  N_Vector y;
  void *mem;
  sc_ode_rhs rhs;
  void *rhs_ctx;
  double t0, t;
  long steps_taken; /* heun: our own count, to land on step boundaries */
  char sun_msg[512]; /* last message from SUNDIALS */
};

static int rhs_adapter(sunrealtype t, N_Vector y, N_Vector ydot, void *user_data) {
  sc_integrator *it = user_data;
  return it->rhs(t, N_VGetArrayPointer(y), N_VGetArrayPointer(ydot), it->rhs_ctx);
}

static void err_handler(int code, const char *module, const char *function, char *msg, void *user_data) {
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

#define CHECK(call, what)                                                     \
  do {                                                                        \
    if ((call) != 0) {                                                        \
      snprintf(err, errlen, "cannot set up the integrator: %s failed%s%s", what, \
               it->sun_msg[0] ? ": " : "", it->sun_msg);                      \
      sc_integrator_free(&it);                                                \
      return -1;                                                              \
    }                                                                         \
  } while (0)

int sc_integrator_create(const sc_integrator_config *cfg, long neq, double t0, const double *y0,
                         sc_ode_rhs rhs, void *ctx, sc_integrator **out, char *err, size_t errlen) {
  *out = NULL;
  sc_integrator *it = calloc(1, sizeof *it);
  if (!it) {
    snprintf(err, errlen, "out of memory");
    return -1;
  }
  it->cfg = *cfg;
  it->rhs = rhs;
  it->rhs_ctx = ctx;
  it->t0 = it->t = t0;
  CHECK(SUNContext_Create(SC_SUN_COMM, &it->ctx), "SUNContext_Create");
  it->y = N_VNew_Serial((sunindextype)neq, it->ctx);
  CHECK(it->y == NULL, "N_VNew_Serial");
  memcpy(N_VGetArrayPointer(it->y), y0, (size_t)neq * sizeof *y0);
  it->mem = ARKStepCreate(rhs_adapter, NULL, t0, it->y, it->ctx);
  CHECK(it->mem == NULL, "ARKStepCreate");
  CHECK(ARKStepSetUserData(it->mem, it), "ARKStepSetUserData");
  CHECK(ARKStepSetErrHandlerFn(it->mem, err_handler, it), "ARKStepSetErrHandlerFn");
  if (cfg->method == SC_METHOD_HEUN) {
    CHECK(ARKStepSetTableNum(it->mem, ARKODE_DIRK_NONE, ARKODE_HEUN_EULER_2_1_2), "ARKStepSetTableNum(HEUN_EULER_2_1_2)");
    CHECK(ARKStepSetFixedStep(it->mem, cfg->dt), "ARKStepSetFixedStep");
  } else {
    const int table = erk_table(cfg->erk_table);
    CHECK(table < 0, "choosing the erk table");
    CHECK(ARKStepSetTableNum(it->mem, ARKODE_DIRK_NONE, table), "ARKStepSetTableNum");
    CHECK(ARKStepSStolerances(it->mem, cfg->rtol, cfg->atol), "ARKStepSStolerances");
    CHECK(ARKStepSetMaxNumSteps(it->mem, cfg->max_steps), "ARKStepSetMaxNumSteps");
    if (cfg->dt > 0) CHECK(ARKStepSetInitStep(it->mem, cfg->dt), "ARKStepSetInitStep");
  }
  *out = it;
  return 0;
}

static int fail_step(sc_integrator *it, int flag, char *err, size_t errlen) {
  snprintf(err, errlen, "the integrator stopped at t = %.17g (ARKODE flag %d: %s)", it->t, flag,
           it->sun_msg[0] ? it->sun_msg : ARKStepGetReturnFlagName(flag));
  return -1;
}

int sc_integrator_advance(sc_integrator *it, double tout, sc_step_check check, void *check_ctx, char *err,
                          size_t errlen) {
  sunrealtype t = it->t;
  if (it->cfg.method == SC_METHOD_HEUN) {
    const long target = lround((tout - it->t0) / it->cfg.dt);
    while (it->steps_taken < target) {
      /* any tout beyond the step; one step mode never goes past one step */
      const int flag = ARKStepEvolve(it->mem, tout + it->cfg.dt, it->y, &t, ARK_ONE_STEP);
      it->t = t;
      if (flag < 0) return fail_step(it, flag, err, errlen);
      it->steps_taken++;
      if (check && check(t, N_VGetArrayPointer(it->y), check_ctx)) {
        snprintf(err, errlen, "stopped by the state check");
        return 1;
      }
    }
    return 0;
  }
  if (!(tout > it->t)) return 0;
  int flag = ARKStepSetStopTime(it->mem, tout);
  if (flag != 0) return fail_step(it, flag, err, errlen);
  flag = ARKStepEvolve(it->mem, tout, it->y, &t, ARK_NORMAL);
  it->t = t;
  if (flag < 0) return fail_step(it, flag, err, errlen);
  return 0;
}

const double *sc_integrator_state(const sc_integrator *it) { return N_VGetArrayPointer(it->y); }
double sc_integrator_time(const sc_integrator *it) { return it->t; }

void sc_integrator_get_stats(const sc_integrator *it, sc_integrator_stats *s) {
  long nst = 0, netf = 0, nfe = 0, nfi = 0;
  sunrealtype h = 0;
  ARKStepGetNumSteps(it->mem, &nst);
  ARKStepGetNumErrTestFails(it->mem, &netf);
  ARKStepGetNumRhsEvals(it->mem, &nfe, &nfi);
  ARKStepGetLastStep(it->mem, &h);
  s->steps = nst;
  s->failed_steps = netf;
  s->rhs_evals = nfe + nfi;
  s->last_step = h;
}

void sc_integrator_free(sc_integrator **pit) {
  if (!pit || !*pit) return;
  sc_integrator *it = *pit;
  if (it->mem) ARKStepFree(&it->mem);
  if (it->y) N_VDestroy(it->y);
  if (it->ctx) SUNContext_Free(&it->ctx);
  free(it);
  *pit = NULL;
}
