#include "checkpoints.h"

#include <math.h>
#include <stdio.h>


static const char *method_name(sc_method m) {
  static const char *const names[] = {"heun", "erk", "imex", "bdf"};
  return names[m];
}

/* The next multiple of every after t. */
static double next_multiple(double t, double every) {
  return every > 0 ? (floor(t / every * (1 + 1e-12)) + 1) * every : HUGE_VAL;
}

void sc_checkpoints_init(sc_checkpoints *cp, const sc_config *c, sc_checkpoint_sink sink, void *ctx, double t0,
                         const sc_checkpoint *resumed, const double *mass0) {
  *cp = (sc_checkpoints){.cfg = c, .sink = sink, .ctx = ctx, .next = next_multiple(t0, c->checkpoint_every),
                         .resumed = resumed, .mass0 = mass0};
}

int sc_checkpoints_due(sc_checkpoints *cp, double t, int last, int stop) {
  if (!cp->sink) return 0;
  const double every = cp->cfg->checkpoint_every;
  if (!(stop || (every > 0 && (t >= cp->next * (1 - 1e-12) || last)))) return 0;
  cp->next = next_multiple(t, every);
  return 1;
}

int sc_checkpoints_take(sc_checkpoints *cp, const sc_stepper *s, const sc_events *ev, const sc_output_schedule *out,
                        long next_k, sc_run_report *rep, int signal, double wall0, char *err, size_t errlen) {
  const sc_config *c = cp->cfg;
  sc_stepper_report(s, rep);
  rep->checkpoints++;
  rep->t_checkpoint = sc_stepper_time(s);
  sc_checkpoint ck = {
      .t = sc_stepper_time(s),
      .output_dt = out->dt,
      .t_base = out->t_base,
      .k_base = out->k_base,
      .next_k = next_k,
      .next_event = ev->next_event,
      .nroots = ev->nroots,
      .armed = ev->armed,
      .gprev = ev->gprev,
      .ncells = c->ncells,
      .m = sc_operator_m(s->op),
      .n = c->n,
      .y = (double *)sc_stepper_state(s),
      .mass0 = (double *)cp->mass0,
      .steps = rep->steps,
      .error_test_fails = rep->error_test_fails,
      .conv_fails = rep->conv_fails,
      .rhs_explicit = rep->rhs_explicit,
      .rhs_implicit = rep->rhs_implicit,
      .newton_iters = rep->newton_iters,
      .lin_setups = rep->lin_setups,
      .jac_evals = rep->jac_evals,
      .klu_factorizations = rep->klu_factorizations,
      .last_step = rep->last_step,
      .events = rep->events,
      .volume_moved = rep->volume_moved,
      .max_sum_error = rep->max_sum_error,
      .wall_seconds = sc_monitors_now() - wall0 + (cp->resumed ? cp->resumed->wall_seconds : 0),
      .checkpoints = rep->checkpoints,
      .signal = signal,
      .dt = c->dt,
      .rtol = c->rtol,
      .atol = c->atol,
  };
  snprintf(ck.method, sizeof ck.method, "%s", method_name(c->method));
  return cp->sink(cp->ctx, &ck, err, errlen) ? -1 : 0;
}
