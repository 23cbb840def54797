/* The observe: section: the named quantities a study asks of every output
 * (docs/scenes.md; computed by src/timeloop/observables.c). The key table
 * has checked types and ranges; here each kind's keys, the species, the
 * band, the cell, the trigger, and the names (unique, not t, not a species:
 * they become the columns of observables.csv beside t). */
#include <stdlib.h>
#include <string.h>

#include "reader.h"

static const char *const kind_names[] = {"phi", "mean", "centroid", "segregation_distance", "mass", "trigger"};

/* the keys each kind takes beyond name and kind */
static const char *const kind_keys[] = {"species z x", "species z", "species", "", "species", "event species"};

static int takes(sc_observable_kind kind, const char *key) {
  const char *list = kind_keys[kind], *p = strstr(list, key);
  const size_t len = strlen(key);
  return p && (p == list || p[-1] == ' ') && (p[len] == ' ' || !p[len]);
}

static sc_status read_species(sc_read_ctx *c, const sc_config *cfg, const sc_ynode *item, size_t i, int *species) {
  const sc_ynode *sp = sc_ynode_get(item, "species");
  if (!sp) return FAIL_AT(c, item, "observe[%zu] (%s) needs species", i, sc_ynode_get(item, "kind")->text);
  *species = sc_species_index(cfg, sp->text);
  if (*species < 0) {
    char names[512] = "";
    for (int k = 0; k < cfg->n && strlen(names) + strlen(cfg->names[k]) + 3 < sizeof names; k++)
      strcat(strcat(names, k ? ", " : ""), cfg->names[k]);
    return FAIL_AT(c, sp, "observe[%zu].species: no species '%s' (allowed: %s, or 1-based indices)", i, sp->text, names);
  }
  return SC_OK;
}

/* the cell holding z: [i dz, (i + 1) dz), the top cell holding z = 1 */
static long cell_of(double z, int nz) {
  const long i = (long)(z * nz);
  return i < nz ? i : nz - 1;
}

static sc_status read_place(sc_read_ctx *c, const sc_config *cfg, const sc_ynode *item, size_t i, sc_observable *o) {
  const sc_ynode *z = sc_ynode_get(item, "z"), *x = sc_ynode_get(item, "x");
  if (o->kind == SC_OBS_PHI) {
    if (!z || z->kind != SC_YSCALAR) return FAIL_AT(c, z ? z : item, "observe[%zu] (phi) needs z, one height in [0, 1]", i);
    o->cell = cell_of(sc_scene_num(item, "z"), cfg->nz);
    if (x) {
      const double xv = sc_scene_num(item, "x");
      if (cfg->nx == 1) return FAIL_AT(c, x, "observe[%zu].x: the grid has one column (grid.nx: 1); leave x out", i);
      if (xv > cfg->lx) return FAIL_AT(c, x, "observe[%zu].x = %s is outside [0, lx = %s]", i, sc_nt(xv).s, sc_nt(cfg->lx).s);
      const long j = (long)(xv / cfg->lx * cfg->nx);
      o->cell += (j < cfg->nx ? j : cfg->nx - 1) * cfg->nz;
      o->in_field = 1;
    }
  } else if (o->kind == SC_OBS_MEAN) {
    if (!z || z->kind != SC_YSEQ || z->len != 2)
      return FAIL_AT(c, z ? z : item, "observe[%zu] (mean) needs z: [z0, z1], a band with 0 <= z0 < z1 <= 1", i);
    sc_scene_parse_double(z->items[0], &o->z0);
    sc_scene_parse_double(z->items[1], &o->z1);
    if (!(o->z0 < o->z1))
      return FAIL_AT(c, z, "observe[%zu].z = [%s, %s] is an empty band; it needs z0 < z1", i, sc_nt(o->z0).s, sc_nt(o->z1).s);
  }
  return SC_OK;
}

static sc_status read_trigger(sc_read_ctx *c, const sc_config *cfg, const sc_ynode *item, size_t i, sc_observable *o) {
  const sc_ynode *ev = sc_ynode_get(item, "event");
  if (!ev) return FAIL_AT(c, item, "observe[%zu] (trigger) needs event, the index of a when: event in breakage.events", i);
  long e;
  sc_scene_parse_long(ev, &e);
  o->trigger = -1;
  for (int t = 0; t < cfg->ntriggers; t++)
    if (cfg->triggers[t].listed == e) o->trigger = t;
  if (o->trigger < 0)
    return FAIL_AT(c, ev, "observe[%zu].event = %ld is not a when: event (breakage.events has %d triggers%s)", i, e,
                   cfg->ntriggers, cfg->ntriggers ? ", at the indices of their when: entries" : "");
  const sc_trigger *tr = &cfg->triggers[o->trigger];
  if (tr->reversal) {
    if (sc_ynode_get(item, "species")) return FAIL_AT(c, sc_ynode_get(item, "species"), "observe[%zu]: a when: reversal trigger has one criterion; leave species out", i);
    return SC_OK;
  }
  if (tr->nspecies == 1 && !sc_ynode_get(item, "species")) {
    o->species = tr->species[0];
    return SC_OK;
  }
  const sc_status st = read_species(c, cfg, item, i, &o->species);
  if (st) return st;
  int watched = 0;
  for (int k = 0; k < tr->nspecies; k++)
    if (tr->species[k] == o->species) o->slot = k, watched = 1;
  if (!watched)
    return FAIL_AT(c, sc_ynode_get(item, "species"), "observe[%zu].species: breakage.events[%ld] does not watch %s", i, e,
                   cfg->names[o->species]);
  return SC_OK;
}

sc_status sc_read_observe(sc_read_ctx *c, sc_scene *s) {
  sc_config *cfg = &s->cfg;
  const sc_ynode *list = sc_ynode_get(s->tree, "observe");
  if (!list) return SC_OK;
  cfg->observables = calloc(list->len, sizeof *cfg->observables);
  if (!cfg->observables) return FAIL_AT(c, list, "out of memory");
  for (size_t i = 0; i < list->len; i++) {
    const sc_ynode *item = list->items[i], *name = sc_ynode_get(item, "name");
    sc_observable *o = &cfg->observables[i];
    const char *kind = sc_ynode_get(item, "kind")->text;
    for (size_t k = 0; k < sizeof kind_names / sizeof kind_names[0]; k++)
      if (!strcmp(kind, kind_names[k])) o->kind = (sc_observable_kind)k;
    *o = (sc_observable){.name = name->text, .kind = o->kind, .species = -1};
    /* a column name a script can use, and that no other column has */
    if (!name->text[0] || strspn(name->text, "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_") != strlen(name->text))
      return FAIL_AT(c, name, "observe[%zu].name '%s': a name has letters, digits and _ only", i, name->text);
    if (!strcmp(name->text, "t")) return FAIL_AT(c, name, "observe[%zu].name 't' is the time column's", i);
    /* the variables of run.nc beside which each observable is one */
    static const char *const taken[] = {"time", "z", "x", "species", "species_size", "phi", "phi_field", "u",
                                        "time_seconds", "z_metres", "x_metres"};
    for (size_t k = 0; k < sizeof taken / sizeof taken[0]; k++)
      if (!strcmp(name->text, taken[k]))
        return FAIL_AT(c, name, "observe[%zu].name '%s' is a variable of run.nc; choose another", i, name->text);
    for (int k = 0; k < cfg->n; k++)
      if (!strcmp(name->text, cfg->names[k]))
        return FAIL_AT(c, name, "observe[%zu].name '%s' is a species name; choose another", i, name->text);
    for (size_t j = 0; j < i; j++)
      if (!strcmp(name->text, cfg->observables[j].name))
        return FAIL_AT(c, name, "observe[%zu].name '%s' is observe[%zu]'s too; names must differ", i, name->text, j);
    static const char *const optional[] = {"species", "z", "x", "event"};
    for (size_t k = 0; k < sizeof optional / sizeof optional[0]; k++) {
      const sc_ynode *v = sc_ynode_get(item, optional[k]);
      if (v && !takes(o->kind, optional[k]))
        return FAIL_AT(c, v, "observe[%zu] (%s) takes no %s (it takes: name, kind%s%s)", i, kind, optional[k],
                       kind_keys[o->kind][0] ? ", " : "", kind_keys[o->kind]);
    }
    sc_status st = SC_OK;
    if (o->kind == SC_OBS_TRIGGER) st = read_trigger(c, cfg, item, i, o);
    else if (o->kind != SC_OBS_SEGREGATION) st = read_species(c, cfg, item, i, &o->species);
    if (!st) st = read_place(c, cfg, item, i, o);
    if (st) return st;
  }
  cfg->nobservables = (int)list->len;
  return SC_OK;
}
