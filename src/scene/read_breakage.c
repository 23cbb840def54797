/* The breakage section (model.md section 6): where broken volume goes
 * (one receiver or a fragment matrix), scheduled events expanded into
 * instances sorted by time, state-triggered events (when: load, when:
 * reversal), and continuous rates with their grain strengths. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "physics/expr.h"
#include "physics/velocity.h"
#include "reader.h"

int sc_species_index(const sc_config *cfg, const char *text) {
  for (int k = 0; k < cfg->n; k++)
    if (!strcmp(cfg->names[k], text)) return k;
  char *end;
  const long v = strtol(text, &end, 10);
  if (*text && !*end && v >= 1 && v <= cfg->n) return (int)v - 1;
  return -1;
}

/* A fragment distribution as an expression g(d, d_parent), or a family made
 * of one: b[r][p] = g(d_r, d_p) / sum of g over the classes finer than p, for
 * every parent that has finer classes (a column of zeros for the finest).
 * g must be finite and >= 0 at every pair, and its sum over a parent's finer
 * classes > 0. */
static sc_status fragments_from_law(sc_read_ctx *c, sc_scene *s, const sc_ynode *frag) {
  sc_config *cfg = &s->cfg;
  const int n = cfg->n;
  static const char *const vars[] = {"d", "d_parent"};
  const sc_ynode *ex = sc_ynode_get(frag, "expression"), *fam = sc_ynode_get(frag, "family");
  const sc_ynode *mnode = sc_ynode_get(frag, "m");
  sc_expr *g = NULL;
  sc_status st;
  if (mnode && (!fam || strcmp(fam->text, "gaudin_schuhmann")))
    return FAIL_AT(c, mnode, "breakage.fragments.m goes with family: gaudin_schuhmann");
  if (ex) {
    st = sc_scene_expr(c, s, ex, "breakage.fragments.expression", 2, vars, &g);
  } else {
    double dmin = cfg->sizes[0];
    for (int k = 1; k < n; k++) dmin = fmin(dmin, cfg->sizes[k]);
    static const char *const cn[] = {"m", "d_min", "pi", "e"};
    const double cv[] = {mnode ? sc_scene_num(frag, "m") : 1, dmin, M_PI, M_E};
    const char *text = !strcmp(fam->text, "all_to_dust") ? "d == d_min ? 1 : 0"
                       : !strcmp(fam->text, "uniform")   ? "1"
                                                         : "(d/d_parent)^m";
    st = sc_scene_family_expr(c, s, fam, text, 2, vars, 4, cn, cv, &g);
  }
  if (st) return st;
  const sc_ynode *mark = ex ? ex : fam;
  for (int p = 0; p < n; p++) {
    double sum = 0;
    int finer = 0;
    for (int r = 0; r < n; r++) {
      if (!(cfg->sizes[r] < cfg->sizes[p])) continue;
      const double v = sc_expr_eval2(g, cfg->sizes[r], cfg->sizes[p]);
      if (!(v >= 0) || !isfinite(v))
        return FAIL_AT(c, mark, "breakage.fragments gives %g at d = %s, d_parent = %s (classes %s, %s): a share must be a "
                                "finite number >= 0", v, sc_nt(cfg->sizes[r]).s, sc_nt(cfg->sizes[p]).s, cfg->names[r],
                       cfg->names[p]);
      cfg->fragments[(size_t)r * n + p] = v;
      sum += v;
      finer++;
    }
    if (finer && !(sum > 0))
      return FAIL_AT(c, mark, "breakage.fragments gives no share to any class finer than %s (d = %s): the sum is %g",
                     cfg->names[p], sc_nt(cfg->sizes[p]).s, sum);
    for (int r = 0; r < n && finer; r++) cfg->fragments[(size_t)r * n + p] /= sum;
  }
  return SC_OK;
}

static int cmp_event(const void *a, const void *b) {
  const sc_event *x = a, *y = b;
  if (x->t != y->t) return x->t < y->t ? -1 : 1;
  return x->listed - y->listed;
}

/* The classes an event breaks (field "from" or "species", by name or 1-based
 * index), their fractions (one number or one per class), and their fragment
 * columns: set to the receiver with `to`, checked (finer receivers, column
 * sum 1) with a matrix. */
static sc_status read_parents(sc_read_ctx *c, sc_config *cfg, size_t e, const char *field, const sc_ynode *list,
                              const sc_ynode *fr, const sc_ynode *to, const sc_ynode *matrix, int receiver, int *parents,
                              double *fractions) {
  const int n = cfg->n, np = (int)list->len;
  if (np == 0) return FAIL_AT(c, list, "breakage.events[%zu].%s names no class", e, field);
  if (fr->kind == SC_YSEQ && (int)fr->len != np)
    return FAIL_AT(c, fr, "breakage.events[%zu].fraction has %zu entries; it needs one per parent (%d) or one number", e,
                   fr->len, np);
  for (int k = 0; k < np; k++) {
    const int p = parents[k] = sc_species_index(cfg, list->items[k]->text);
    if (p < 0)
      return FAIL_AT(c, list->items[k], "breakage.events[%zu].%s: no species '%s' (give names or 1-based indices)", e,
                     field, list->items[k]->text);
    sc_scene_parse_double(fr->kind == SC_YSEQ ? fr->items[k] : fr, &fractions[k]);
    if (to) {
      if (!(cfg->sizes[receiver] < cfg->sizes[p]))
        return FAIL_AT(c, to, "breakage.fragments.to: the receiver %s (d = %s) is not finer than the parent %s (d = %s)",
                       cfg->names[receiver], sc_nt(cfg->sizes[receiver]).s, cfg->names[p], sc_nt(cfg->sizes[p]).s);
      cfg->fragments[(size_t)receiver * n + p] = 1;
      continue;
    }
    double sum = 0;
    for (int r = 0; r < n; r++) {
      const double b = cfg->fragments[(size_t)r * n + p];
      sum += b;
      if (b != 0 && !(cfg->sizes[r] < cfg->sizes[p])) /* a law gives finer classes only: a written matrix */
        return FAIL_AT(c, matrix->items[r]->items[p],
                       "breakage.fragments.matrix[%d][%d] = %s sends volume from %s (d = %s) to %s (d = %s), which is not finer",
                       r + 1, p + 1, sc_nt(b).s, cfg->names[p], sc_nt(cfg->sizes[p]).s, cfg->names[r], sc_nt(cfg->sizes[r]).s);
    }
    if (fabs(sum - 1) > 1e-12) /* a law's columns sum to 1, or to 0 for a parent with no finer class */
      return FAIL_AT(c, matrix, "breakage.fragments%s: the column of parent %s sums to %s; each parent's column must sum to 1",
                     matrix->kind == SC_YSEQ ? ".matrix" : "", cfg->names[p], sc_nt(sum).s);
  }
  return SC_OK;
}

/* breakage.rates: k0 (and exponent), or an expression k(load, strength, d,
 * gamma_dot, t) checked for every class that breaks over the loads the
 * scene can give, the times and the velocity's shear rates at the cells. */
static sc_status rate_law(sc_read_ctx *c, sc_scene *s, sc_ynode *rates) {
  sc_config *cfg = &s->cfg;
  const int n = cfg->n;
  const sc_ynode *k0 = sc_ynode_get(rates, "k0"), *ex = sc_ynode_get(rates, "expression");
  const sc_ynode *exponent = sc_ynode_get(rates, "exponent");
  if (!!k0 == !!ex) return FAIL_AT(c, rates, "breakage.rates needs exactly one of k0 (with exponent) and expression");
  if (!ex) return SC_OK;
  if (exponent && strcmp(exponent->origin, "default"))
    return FAIL_AT(c, exponent, "breakage.rates.exponent goes with k0, not with expression");
  sc_ynode_remove(rates, "exponent"); /* the table's default does not apply */
  static const char *const vars[] = {"load", "strength", "d", "gamma_dot", "t"};
  const sc_status st = sc_scene_expr(c, s, ex, "breakage.rates.expression", 5, vars, &cfg->rate_law);
  if (st) return st;
  double bmax = 0;
  for (size_t e = 0; e < (size_t)n * n; e++) bmax = fmax(bmax, cfg->B[e]);
  const double lmax = (cfg->P0 + 1) * (1 + bmax);
  const int stride = cfg->nz > 16 ? cfg->nz / 16 : 1;
  for (int p = 0; p < n; p++) {
    if (!cfg->rate_parent[p]) continue;
    for (int a = 0; a < 17; a++)
      for (int q = 0; q < 17; q++) {
        const double load = lmax * a / 16, t = cfg->t_end * q / 16;
        for (int i = 0; i < cfg->nz; i += stride) {
          const double z = (i + 0.5) / cfg->nz;
          const double g = cfg->velocity.kind != SC_VEL_NONE ? fabs(sc_velocity_dudz(&cfg->velocity, z, t)) : 0;
          const double x[5] = {load, cfg->strength[p], cfg->sizes[p], g, t}, k = sc_expr_eval(cfg->rate_law, x);
          if (!(k >= 0) || !isfinite(k))
            return FAIL_AT(c, ex, "breakage.rates gives k = %g for %s at load = %s, strength = %s, d = %s, gamma_dot = %s, "
                                  "t = %s: a rate must be a finite number >= 0",
                           k, cfg->names[p], sc_nt(load).s, sc_nt(cfg->strength[p]).s, sc_nt(cfg->sizes[p]).s,
                           sc_nt(g).s, sc_nt(t).s);
        }
      }
  }
  return SC_OK;
}

sc_status sc_read_breakage(sc_read_ctx *c, sc_scene *s) {
  sc_config *cfg = &s->cfg;
  sc_ynode *br = sc_ynode_get(s->tree, "breakage");
  if (!br) return SC_OK;
  const int n = cfg->n;
  const sc_ynode *frag = sc_ynode_get(br, "fragments"), *events = sc_ynode_get(br, "events");
  const sc_ynode *rates = sc_ynode_get(br, "rates");
  const sc_ynode *to = sc_ynode_get(frag, "to"), *matrix = sc_ynode_get(frag, "matrix");
  const sc_ynode *law = sc_ynode_get(frag, "expression") ? sc_ynode_get(frag, "expression") : sc_ynode_get(frag, "family");
  if (!!to + !!matrix + !!sc_ynode_get(frag, "expression") + !!sc_ynode_get(frag, "family") != 1)
    return FAIL_AT(c, frag, "breakage.fragments needs exactly one of to, matrix, family and expression");
  if (!events && !rates) return FAIL_AT(c, br, "breakage needs events, rates or both");
  static const sc_ynode no_events = {.kind = SC_YSEQ};
  if (!events) events = &no_events;
  cfg->fragments = calloc((size_t)n * n, sizeof *cfg->fragments);
  size_t total = 0;
  for (size_t e = 0; e < events->len; e++) {
    const sc_ynode *from = sc_ynode_get(events->items[e], "from"), *sp = sc_ynode_get(events->items[e], "species");
    total += (from ? from->len : 0) + (sp ? sp->len : 0);
  }
  s->trigger_sigma = malloc((total + 1) * sizeof *s->trigger_sigma);
  cfg->triggers = malloc((events->len + 1) * sizeof *cfg->triggers);
  if (!s->trigger_sigma || !cfg->triggers) return FAIL_AT(c, br, "out of memory");
  s->event_parents = malloc((total + 1) * sizeof *s->event_parents);
  s->event_fractions = malloc((total + 1) * sizeof *s->event_fractions);
  if (!cfg->fragments || !s->event_parents || !s->event_fractions) return FAIL_AT(c, br, "out of memory");
  int receiver = -1;
  if (to) {
    receiver = sc_species_index(cfg, to->text);
    if (receiver < 0) return FAIL_AT(c, to, "breakage.fragments.to: no species '%s' (give a name or a 1-based index)", to->text);
  } else if (matrix) {
    const sc_status st = sc_scene_read_square(c, matrix, "breakage.fragments.matrix", n, cfg->fragments);
    if (st) return st;
  } else {
    const sc_status st = fragments_from_law(c, s, frag);
    if (st) return st;
    matrix = law; /* checked below as a matrix is, with errors at the law */
  }
  /* the listed events, expanded into instances */
  size_t used = 0, ninst = 0, cap = 16;
  cfg->events = malloc(cap * sizeof *cfg->events);
  if (!cfg->events) return FAIL_AT(c, br, "out of memory");
  for (size_t e = 0; e < events->len; e++) {
    const sc_ynode *ev = events->items[e];
    const sc_ynode *at = sc_ynode_get(ev, "at"), *every = sc_ynode_get(ev, "every");
    const sc_ynode *from = sc_ynode_get(ev, "from"), *fr = sc_ynode_get(ev, "fraction");
    const sc_ynode *when = sc_ynode_get(ev, "when");
    if (when && !strcmp(when->text, "reversal")) {
      if (at || every || sc_ynode_get(ev, "species") || sc_ynode_get(ev, "strength"))
        return FAIL_AT(c, ev, "breakage.events[%zu]: when: reversal takes from and fraction (not at, every, species or strength)", e);
      if (strcmp(cfg->velocity_profile, "cyclic") && strcmp(cfg->velocity_profile, "table") &&
          strcmp(cfg->velocity_profile, "expression"))
        return FAIL_AT(c, when, "when: reversal needs a velocity with sign changes (velocity.profile: cyclic, table or expression); this scene's is %s",
                       cfg->velocity_profile);
      if (!from) return FAIL_AT(c, ev, "breakage.events[%zu]: when: reversal needs from (the parents)", e);
      const int np = (int)from->len;
      int *parents = s->event_parents + used;
      double *fractions = s->event_fractions + used;
      const sc_status st = read_parents(c, cfg, e, "from", from, fr, to, matrix, receiver, parents, fractions);
      if (st) return st;
      used += (size_t)np;
      cfg->triggers[cfg->ntriggers++] = (sc_trigger){(int)e, np, parents, fractions, NULL, 1};
      continue;
    }
    if (when) {
      /* state-triggered: when: load */
      const sc_ynode *sp = sc_ynode_get(ev, "species"), *str = sc_ynode_get(ev, "strength");
      if (at || every || from || sc_ynode_get(ev, "from_time") || sc_ynode_get(ev, "until"))
        return FAIL_AT(c, ev, "breakage.events[%zu]: when: load takes species, strength and fraction (not at, every or from)", e);
      if (!sp || !str) return FAIL_AT(c, ev, "breakage.events[%zu]: when: load needs species and strength", e);
      const int ns = (int)sp->len;
      int *species = s->event_parents + used;
      double *fractions = s->event_fractions + used, *sigma = s->trigger_sigma + used;
      const sc_status st = read_parents(c, cfg, e, "species", sp, fr, to, matrix, receiver, species, fractions);
      if (st) return st;
      const double sref = sc_scene_num(str, "sigma_ref"), dref = sc_scene_num(str, "d_ref"), wm = sc_scene_num(str, "weibull_m");
      for (int k = 0; k < ns; k++) sigma[k] = sref * pow(cfg->sizes[species[k]] / dref, -3 / wm);
      used += (size_t)ns;
      cfg->triggers[cfg->ntriggers++] = (sc_trigger){(int)e, ns, species, fractions, sigma, 0};
      continue;
    }
    if (!from) return FAIL_AT(c, ev, "breakage.events[%zu] needs from (the parents) or when: load", e);
    if (!!at == !!every) return FAIL_AT(c, ev, "breakage.events[%zu] needs exactly one of at and every", e);
    if (at && (sc_ynode_get(ev, "from_time") || sc_ynode_get(ev, "until")))
      return FAIL_AT(c, ev, "breakage.events[%zu]: from_time and until go with every, not with at", e);
    int *parents = s->event_parents + used;
    double *fractions = s->event_fractions + used;
    const int np = (int)from->len;
    const sc_status pst = read_parents(c, cfg, e, "from", from, fr, to, matrix, receiver, parents, fractions);
    if (pst) return pst;
    used += (size_t)np;
    /* the times */
    size_t nt_ = 0;
    double start = 0, step = 0, until = 0;
    if (every) {
      step = sc_scene_num(ev, "every");
      start = sc_ynode_get(ev, "from_time") ? sc_scene_num(ev, "from_time") : step;
      until = sc_ynode_get(ev, "until") ? sc_scene_num(ev, "until") : cfg->t_end;
      const double count = floor((until - start) / step * (1 + 1e-12) + 1e-9) + 1;
      if (count > 1e6) return FAIL_AT(c, every, "breakage.events[%zu] would fire %s times; at most 1e6", e, sc_nt(count).s);
      nt_ = count > 0 ? (size_t)count : 0;
      if (!nt_)
        return FAIL_AT(c, every,
                       "breakage.events[%zu]: every %s from from_time %s until %s gives no event time (from_time is after "
                       "until); give an until at or after from_time, or leave the event out",
                       e, sc_nt(step).s, sc_nt(start).s, sc_nt(until).s);
    } else {
      nt_ = at->len;
    }
    for (size_t j = 0; j < nt_; j++) {
      const double t = every ? start + (double)j * step : 0;
      double tv = t;
      const sc_ynode *mark = every ? every : at->items[j];
      if (!every) sc_scene_parse_double(at->items[j], &tv);
      if (!(tv > 0) || tv > cfg->t_end * (1 + 1e-12))
        return FAIL_AT(c, mark, "breakage.events[%zu]: an event at t = %s is outside (0, t_end = %s]", e, sc_nt(tv).s,
                       sc_nt(cfg->t_end).s);
      /* (solver.dt: auto chooses a step that divides every event time, sc_scene_resolve_dt) */
      if (cfg->method == SC_METHOD_HEUN && !cfg->dt_auto && !sc_is_multiple(tv, cfg->dt))
        return FAIL_AT(c, mark, "breakage.events[%zu]: t = %s is not a whole multiple of solver.dt = %s (heun applies events at step boundaries)",
                       e, sc_nt(tv).s, sc_nt(cfg->dt).s);
      if (ninst == cap) {
        cap *= 2;
        sc_event *ne = realloc(cfg->events, cap * sizeof *ne);
        if (!ne) return FAIL_AT(c, br, "out of memory");
        cfg->events = ne;
      }
      cfg->events[ninst++] = (sc_event){tv, (int)e, np, parents, fractions};
    }
  }
  qsort(cfg->events, ninst, sizeof *cfg->events, cmp_event);
  cfg->nevents = (int)ninst;
  if (!rates) return SC_OK;
  /* continuous rates: every class with a fragment column breaks */
  if (to)
    for (int p = 0; p < n; p++)
      if (cfg->sizes[p] > cfg->sizes[receiver]) cfg->fragments[(size_t)receiver * n + p] = 1;
  cfg->rate_parent = calloc((size_t)n, sizeof *cfg->rate_parent);
  cfg->strength = malloc((size_t)n * sizeof *cfg->strength);
  if (!cfg->rate_parent || !cfg->strength) return FAIL_AT(c, rates, "out of memory");
  for (int p = 0; p < n; p++) {
    double sum = 0;
    for (int r = 0; r < n; r++) {
      const double b = cfg->fragments[(size_t)r * n + p];
      sum += b;
      if (matrix && b != 0 && !(cfg->sizes[r] < cfg->sizes[p]))
        return FAIL_AT(c, matrix->items[r]->items[p], "breakage.fragments.matrix[%d][%d] sends volume from %s to %s, which is not finer",
                       r + 1, p + 1, cfg->names[p], cfg->names[r]);
    }
    if (sum != 0 && fabs(sum - 1) > 1e-12)
      return FAIL_AT(c, matrix ? matrix : frag, "breakage.fragments: the column of %s sums to %s; with rates every column sums to 0 or 1",
                     cfg->names[p], sc_nt(sum).s);
    cfg->rate_parent[p] = sum != 0;
  }
  const sc_ynode *str = sc_ynode_get(rates, "strength");
  cfg->rate_k0 = sc_scene_num(rates, "k0");
  cfg->rate_exponent = sc_scene_num(rates, "exponent");
  const double sref = sc_scene_num(str, "sigma_ref"), dref = sc_scene_num(str, "d_ref"), wm = sc_scene_num(str, "weibull_m");
  for (int p = 0; p < n; p++) cfg->strength[p] = sref * pow(cfg->sizes[p] / dref, -3 / wm);
  cfg->has_rates = 1;
  return rate_law(c, s, sc_ynode_get(br, "rates"));
}
