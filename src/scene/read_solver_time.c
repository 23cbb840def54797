/* The solver and time sections: the method and its settings, the end time
 * and the output interval, with the whole-step checks heun needs. */
#include <stdio.h>
#include <string.h>

#include "reader.h"

sc_status sc_read_solver_time(sc_read_ctx *c, sc_scene *s) {
  sc_ynode *root = s->tree;
  sc_config *cfg = &s->cfg;
  sc_ynode *solver = sc_ynode_get(root, "solver");
  const char *method = sc_ynode_get(solver, "method")->text;
  cfg->method = strcmp(method, "heun") == 0   ? SC_METHOD_HEUN
                : strcmp(method, "erk") == 0  ? SC_METHOD_ERK
                : strcmp(method, "imex") == 0 ? SC_METHOD_IMEX
                                              : SC_METHOD_BDF;
  const char *ls = sc_ynode_get(solver, "local_speed")->text;
  cfg->local_speed = strcmp(ls, "eigen") == 0 ? SC_SPEED_EIGEN
                     : strcmp(ls, "gershgorin") == 0 ? SC_SPEED_GERSHGORIN : SC_SPEED_FIELD;
  cfg->erk_table = sc_ynode_get(solver, "erk_table")->text;
  cfg->imex_table = sc_ynode_get(solver, "imex_table")->text;
  long lv;
  sc_scene_parse_long(sc_ynode_get(solver, "predictor"), &lv);
  cfg->predictor = (int)lv;
  sc_scene_parse_long(sc_ynode_get(solver, "bdf_max_order"), &lv);
  cfg->bdf_max_order = (int)lv;
  sc_scene_parse_long(sc_ynode_get(solver, "lsetup_frequency"), &cfg->lsetup_frequency);
  sc_scene_parse_long(sc_ynode_get(solver, "jacobian_frequency"), &cfg->jacobian_frequency);
  static const char *const controllers[] = {"pid", "pi", "i", "explicit_gustafsson", "implicit_gustafsson",
                                             "imex_gustafsson"};
  const char *adapt = sc_ynode_get(solver, "adaptivity")->text;
  for (int k = 0; k < (int)(sizeof controllers / sizeof *controllers); k++)
    if (strcmp(adapt, controllers[k]) == 0) cfg->adaptivity = k; /* ARKODE's numbering */
  cfg->adaptivity_order = strcmp(sc_ynode_get(solver, "adaptivity_order")->text, "method") == 0;
  cfg->max_growth = sc_scene_num(solver, "max_growth");
  cfg->step_hold = sc_scene_num(solver, "step_hold");
  if ((cfg->method == SC_METHOD_ERK || cfg->method == SC_METHOD_IMEX) && !(cfg->max_growth > cfg->step_hold)) {
    /* ARKODE caps the new step at max_growth x the last and then keeps the last wherever the factor is under
     * step_hold: with max_growth at or below it no step after the first could ever grow (the run crawls) */
    const sc_ynode *mg = sc_ynode_get(solver, "max_growth"), *sh = sc_ynode_get(solver, "step_hold");
    return FAIL_AT(c, strcmp(mg->origin, "default") ? mg : sh,
                   "solver.max_growth = %s is not above solver.step_hold = %s: every factor a step may grow by "
                   "would keep the step as it was, so no step could grow; give max_growth > step_hold",
                   mg->text, sh->text);
  }
  cfg->error_bias = sc_scene_num(solver, "error_bias");
  cfg->safety = sc_scene_num(solver, "safety");
  cfg->max_efail_growth = sc_scene_num(solver, "max_efail_growth");
  cfg->max_cfail_growth = sc_scene_num(solver, "max_cfail_growth");
  sc_scene_parse_long(sc_ynode_get(solver, "max_newton_iters"), &lv);
  cfg->max_newton_iters = (int)lv;
  cfg->newton_conv_coef = sc_scene_num(solver, "newton_conv_coef");
  cfg->rtol = sc_scene_num(solver, "rtol");
  cfg->atol = sc_scene_num(solver, "atol");
  cfg->phi_tol = sc_scene_num(solver, "phi_tol");
  cfg->dt_safety = sc_scene_num(solver, "dt_safety");
  sc_scene_parse_long(sc_ynode_get(solver, "max_steps"), &cfg->max_steps);
  const sc_ynode *dtn = sc_ynode_get(solver, "dt");
  const int is_auto = dtn && dtn->kind == SC_YSCALAR && !strcmp(dtn->text, "auto");
  cfg->dt = dtn && !is_auto ? sc_scene_num(solver, "dt") : 0;
  cfg->dt_auto = is_auto && cfg->method == SC_METHOD_HEUN;
  if (is_auto && !cfg->dt_auto) dtn = NULL; /* other methods: the first step estimated, as without dt */
  if (cfg->method == SC_METHOD_HEUN && !dtn)
    return FAIL_AT(c, solver, "in solver: missing required key 'dt': method heun%s takes a fixed step",
                   strcmp(sc_ynode_get(solver, "method")->origin, "default") ? "" : " (the default)");

  sc_ynode *time = sc_ynode_get(root, "time");
  cfg->t_end = sc_scene_num(time, "t_end");
  sc_ynode *odt = sc_ynode_get(time, "output_dt");
  if (odt) {
    cfg->output_dt = sc_scene_num(time, "output_dt");
  } else {
    char buf[40];
    cfg->output_dt = dtn && !cfg->dt_auto ? cfg->dt : cfg->t_end / 100;
    snprintf(buf, sizeof buf, "%.17g", cfg->output_dt);
    odt = sc_ynode_new_scalar(buf, "default", time->line, time->col);
    if (!odt || sc_ynode_put(time, "output_dt", odt)) return FAIL_AT(c, time, "out of memory");
  }
  /* keep counts representable and runs finite */
  if (cfg->t_end / cfg->output_dt > 1e7)
    return FAIL_AT(c, odt, "time.t_end / time.output_dt = %s outputs; at most 1e7 are allowed",
                   sc_nt(cfg->t_end / cfg->output_dt).s);
  if (cfg->dt_auto) {
    /* the step is chosen later (sc_scene_resolve_dt) as output_dt / k, so
     * every output is a whole number of steps when t_end is one of them */
    if (!sc_is_multiple(cfg->t_end, cfg->output_dt))
      return FAIL_AT(c, sc_ynode_get(time, "t_end"),
                     "time.t_end = %s is not a whole multiple of time.output_dt = %s (solver.dt: auto divides "
                     "output_dt into whole heun steps)", sc_nt(cfg->t_end).s, sc_nt(cfg->output_dt).s);
    return SC_OK;
  }
  if (cfg->method == SC_METHOD_HEUN && cfg->t_end / cfg->dt > 1e12)
    return FAIL_AT(c, sc_ynode_get(solver, "dt"), "time.t_end / solver.dt = %s heun steps; at most 1e12 are allowed",
                   sc_nt(cfg->t_end / cfg->dt).s);
  if (cfg->method == SC_METHOD_HEUN) {
    if (!sc_is_multiple(cfg->output_dt, cfg->dt))
      return FAIL_AT(c, odt, "time.output_dt = %s is not a whole multiple of solver.dt = %s (method heun writes at step boundaries)",
                     sc_nt(cfg->output_dt).s, sc_nt(cfg->dt).s);
    if (!sc_is_multiple(cfg->t_end, cfg->dt))
      return FAIL_AT(c, sc_ynode_get(time, "t_end"), "time.t_end = %s is not a whole multiple of solver.dt = %s (method heun takes whole steps)",
                     sc_nt(cfg->t_end).s, sc_nt(cfg->dt).s);
  }

  return SC_OK;
}
