/* Reading a sweep file (sweep.h): the base scene, the varied keys and the
 * explicit members, expanded into member scenes that are each loaded like
 * `segcrush run BASE --set key=value ...` and validated before anything
 * runs. Errors read like a scene's: file:line:col of the sweep file. */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "output/paths.h"
#include "reader.h"
#include "sweep.h"

enum { MAX_MEMBERS = 100000 };

static char *dup_str(const char *s) {
  char *d = malloc(strlen(s) + 1);
  if (d) strcpy(d, s);
  return d;
}

static sc_status read_text(const char *path, char **text, size_t *len, char *err, size_t errlen) {
  FILE *f = sc_fopen_regular(path, "rb", 0, "sweep file", err, errlen);
  if (!f) return SC_ERR_SCENE;
  const size_t cap = 4u << 20;
  char *buf = malloc(cap + 1);
  *len = buf ? fread(buf, 1, cap, f) : 0;
  const int bad = !buf || ferror(f) || *len == cap;
  fclose(f);
  if (bad) {
    free(buf);
    snprintf(err, errlen, "%s: cannot read the sweep file (or it is larger than 4 MiB)", path);
    return SC_ERR_SCENE;
  }
  buf[*len] = 0;
  *text = buf;
  return SC_OK;
}

/* The key mark of map's i-th entry. */
#define KEY_FAIL(c, map, i, ...) sc_scene_failf((c), (map)->items[i]->origin, (map)->key_line[i], (map)->key_col[i], __VA_ARGS__)

static sc_status check_keys(sc_read_ctx *c, const sc_ynode *map, const char *where, const char *const *allowed) {
  for (size_t i = 0; i < map->len; i++) {
    int ok = 0;
    for (const char *const *a = allowed; *a; a++) ok |= !strcmp(*a, map->keys[i]);
    if (!ok) {
      char list[256] = "";
      for (const char *const *a = allowed; *a; a++)
        snprintf(list + strlen(list), sizeof list - strlen(list), "%s%s", a == allowed ? "" : ", ", *a);
      return KEY_FAIL(c, map, i, "%sunknown key '%s' (allowed: %s)", where, map->keys[i], list);
    }
  }
  return SC_OK;
}

/* A value as a piece of a member name: its label, or <last key part>=<value>
 * (P0=0.1: with '-' between them, P0-0.1 read as a number minus another);
 * letters, digits and _ . + - = only, so that a name is a safe file name. A
 * label that starts like a signed number takes the key too. */
static void name_piece(const char *key, const sc_ynode *label, const sc_ynode *value, char *buf, size_t len) {
  char text[256];
  size_t k = 0;
  const char *last = strrchr(key, '.');
  if (label && label->text[0] != '-' && label->text[0] != '+') {
    snprintf(text, sizeof text, "%s", label->text);
  } else {
    for (const char *p = last ? last + 1 : key; *p && k + 2 < len; p++)
      if (*p != '[' && *p != ']') buf[k++] = *p; /* sizes[2]: sizes2 */
    buf[k++] = '=';
    if (label) snprintf(text, sizeof text, "%s", label->text);
    else sc_ynode_flow(value, text, sizeof text);
  }
  for (const char *p = text; *p && k + 1 < len; p++) {
    const char ch = *p;
    if ((ch >= 'a' && ch <= 'z') || (ch >= 'A' && ch <= 'Z') || (ch >= '0' && ch <= '9') || strchr("._+-=", ch))
      buf[k++] = ch;
    else if (ch == ',') buf[k++] = '+';
    else if (ch == ':') buf[k++] = '=';
    else if (ch == ' ' || strchr("[]{}'\"", ch)) continue;
    else buf[k++] = '_';
  }
  buf[k] = 0;
}

typedef struct member_spec {
  const sc_ynode *name; /* explicit members: their name node (may be NULL) */
  char gen[512];        /* the generated name */
  sc_scene_override *ov;
  size_t nov;
} member_spec;

static void append_note(char *err, size_t errlen, const char *path, const sc_ynode *mark, const char *member) {
  const size_t k = strlen(err);
  if (k < errlen)
    snprintf(err + k, errlen - k, "\n%s:%d:%d: note: in sweep member '%s'", path, mark->line, mark->col, member);
  sc_utf8_trim(err);
}

/* The top level of the sweep file: name, scene, combine, vary, labels,
 * members, plot; fills s and the nodes the expansion reads. */
typedef struct sweep_nodes {
  const sc_ynode *vary, *labels, *members, *plot;
  int zip;
  size_t ncombos;
  char *base;
} sweep_nodes;

/* What the member scenes are built from, kept for sc_sweep_member_scene. */
typedef struct sc_sweep_source {
  sc_ynode *tree; /* the sweep file's; nd points into it */
  sweep_nodes nd;
  char *base_text; /* the base scene's text, read once */
  size_t base_len;
  char **sets; /* the command line's --set */
  size_t nsets;
  sc_sweep_check_fn prepare;
} sc_sweep_source;

void sc_sweep_free(sc_sweep **sweep) {
  if (!sweep || !*sweep) return;
  sc_sweep *s = *sweep;
  for (size_t i = 0; i < s->nmembers; i++) {
    sc_sweep_member *m = &s->members[i];
    free(m->name);
    free(m->dir);
    for (size_t k = 0; m->values && k < s->nkeys; k++) free(m->values[k]);
    for (size_t k = 0; m->labels && k < s->nkeys; k++) free(m->labels[k]);
    free(m->values);
    free(m->labels);
  }
  free(s->members);
  for (size_t k = 0; k < s->nkeys; k++) free(s->keys[k]);
  free(s->keys);
  free(s->name);
  free(s->path);
  free(s->text);
  free(s->out_dir);
  free(s->plot_species);
  free(s->plot_y);
  if (s->source) {
    for (size_t k = 0; k < s->source->nsets; k++) free(s->source->sets[k]);
    free(s->source->sets);
    free(s->source->base_text);
    free(s->source->nd.base);
    sc_ynode_free(s->source->tree);
    free(s->source);
  }
  free(s);
  *sweep = NULL;
}

static long key_index(const sc_sweep *s, const char *key) {
  for (size_t k = 0; k < s->nkeys; k++)
    if (!strcmp(s->keys[k], key)) return (long)k;
  return -1;
}

static int add_key(sc_sweep *s, const char *key) {
  if (key_index(s, key) >= 0) return 0;
  char **k = realloc(s->keys, (s->nkeys + 1) * sizeof *k);
  if (!k) return -1;
  s->keys = k;
  if (!(s->keys[s->nkeys] = dup_str(key))) return -1;
  s->nkeys++;
  return 0;
}

static sc_status read_top(sc_read_ctx *c, sc_sweep *s, const sc_ynode *tree, const char *out_dir) {
  sc_sweep_source *src = s->source;
  sweep_nodes *nd = &src->nd;
  static const char *const top[] = {"name", "scene", "vary", "combine", "labels", "members", "plot", NULL};
  sc_status st = check_keys(c, tree, "", top);
  if (st) return st;
  const sc_ynode *name = sc_ynode_get(tree, "name");
  if (name) {
    if (name->kind != SC_YSCALAR || !name->text[0]) return FAIL_AT(c, name, "name must be a non-empty string");
    for (const char *p = name->text; *p; p++)
      if (!((*p >= 'a' && *p <= 'z') || (*p >= 'A' && *p <= 'Z') || (*p >= '0' && *p <= '9') || strchr("_.+-", *p)))
        return FAIL_AT(c, name, "name '%s' has '%.*s'; a name may contain letters, digits and _ . + -", name->text,
                       sc_utf8_char_len(p), p);
    if (strspn(name->text, ".") == strlen(name->text)) return FAIL_AT(c, name, "name '%s' is only dots", name->text);
    s->name = dup_str(name->text);
  } else {
    const char *b = strrchr(s->path, '/');
    b = b ? b + 1 : s->path;
    s->name = dup_str(b);
    if (s->name) {
      char *dot = strrchr(s->name, '.');
      if (dot && dot != s->name) *dot = 0;
    }
  }
  s->out_dir = out_dir ? dup_str(out_dir) : malloc(strlen(s->name ? s->name : "") + 8);
  if (!s->name || !s->out_dir) return FAIL_AT(c, tree, "out of memory");
  if (!out_dir) sprintf(s->out_dir, "out/%s", s->name);

  const sc_ynode *scene = sc_ynode_get(tree, "scene");
  if (!scene) return FAIL_AT(c, tree, "missing required key 'scene': the base scene, relative to this file");
  if (scene->kind != SC_YSCALAR || !scene->text[0])
    return FAIL_AT(c, scene, "scene must be the path of a scene file, relative to this sweep file");
  const char *slash = strrchr(s->path, '/');
  const size_t dl = scene->text[0] != '/' && slash ? (size_t)(slash - s->path) + 1 : 0;
  nd->base = malloc(dl + strlen(scene->text) + 1);
  if (!nd->base) return FAIL_AT(c, scene, "out of memory");
  memcpy(nd->base, s->path, dl);
  strcpy(nd->base + dl, scene->text);
  char why[1024];
  if (sc_scene_read_text(nd->base, &src->base_text, &src->base_len, why, sizeof why))
    return FAIL_AT(c, scene, "scene: cannot open '%s' (%s)", nd->base, why);

  const sc_ynode *combine = sc_ynode_get(tree, "combine");
  if (combine && (combine->kind != SC_YSCALAR || (strcmp(combine->text, "grid") && strcmp(combine->text, "zip"))))
    return FAIL_AT(c, combine, "combine: '%s' is not allowed (allowed: grid, every combination of the vary lists; "
                   "zip, the lists side by side)", combine->kind == SC_YSCALAR ? combine->text : "a container");
  nd->zip = combine && !strcmp(combine->text, "zip");

  nd->vary = sc_ynode_get(tree, "vary");
  nd->ncombos = 0;
  if (nd->vary) {
    if (nd->vary->kind != SC_YMAP || !nd->vary->len)
      return FAIL_AT(c, nd->vary, "vary must map dotted scene keys to lists of values, e.g. params.D: [0.1, 0.2]");
    nd->ncombos = 1;
    for (size_t i = 0; i < nd->vary->len; i++) {
      const sc_ynode *v = nd->vary->items[i];
      if (v->kind != SC_YSEQ || !v->len)
        return FAIL_AT(c, v, "vary.%s must be a non-empty list of values (a list value in a list: [[1, 1.5], [1, 2]])",
                       nd->vary->keys[i]);
      if (nd->zip && v->len != nd->vary->items[0]->len)
        return FAIL_AT(c, v, "combine: zip takes lists of equal length; vary.%s has %zu values, vary.%s %zu",
                       nd->vary->keys[i], v->len, nd->vary->keys[0], nd->vary->items[0]->len);
      if (nd->zip) nd->ncombos = v->len;
      else if ((nd->ncombos *= v->len) > MAX_MEMBERS)
        return FAIL_AT(c, v, "the grid has more than %d members", MAX_MEMBERS);
      if (add_key(s, nd->vary->keys[i])) return FAIL_AT(c, v, "out of memory");
    }
  }
  nd->labels = sc_ynode_get(tree, "labels");
  if (nd->labels) {
    if (nd->labels->kind != SC_YMAP)
      return FAIL_AT(c, nd->labels, "labels must map varied keys to lists of names, one per value");
    for (size_t i = 0; i < nd->labels->len; i++) {
      const sc_ynode *l = nd->labels->items[i];
      const sc_ynode *v = nd->vary ? sc_ynode_get(nd->vary, nd->labels->keys[i]) : NULL;
      if (!v) return KEY_FAIL(c, nd->labels, i, "labels.%s: not a key of vary", nd->labels->keys[i]);
      if (l->kind != SC_YSEQ || l->len != v->len)
        return FAIL_AT(c, l, "labels.%s must be a list of %zu names, one per value of vary.%s", nd->labels->keys[i],
                       v->len, nd->labels->keys[i]);
      for (size_t j = 0; j < l->len; j++)
        if (l->items[j]->kind != SC_YSCALAR || !l->items[j]->text[0])
          return FAIL_AT(c, l->items[j], "labels.%s[%zu] must be a non-empty name", nd->labels->keys[i], j);
    }
  }
  nd->members = sc_ynode_get(tree, "members");
  if (nd->members) {
    static const char *const mkeys[] = {"name", "set", NULL};
    if (nd->members->kind != SC_YSEQ)
      return FAIL_AT(c, nd->members, "members must be a list of {name: ..., set: {key: value, ...}}");
    if (nd->ncombos + nd->members->len > MAX_MEMBERS)
      return FAIL_AT(c, nd->members, "more than %d members", MAX_MEMBERS);
    for (size_t j = 0; j < nd->members->len; j++) {
      const sc_ynode *m = nd->members->items[j];
      if (m->kind != SC_YMAP) return FAIL_AT(c, m, "members[%zu] must be a mapping {name: ..., set: {...}}", j);
      if ((st = check_keys(c, m, "in members: ", mkeys))) return st;
      const sc_ynode *nm = sc_ynode_get(m, "name"), *set = sc_ynode_get(m, "set");
      if (nm && (nm->kind != SC_YSCALAR || !nm->text[0]))
        return FAIL_AT(c, nm, "members[%zu].name must be a non-empty name", j);
      if (set && set->kind != SC_YMAP)
        return FAIL_AT(c, set, "members[%zu].set must map dotted scene keys to values", j);
      if (!nm && (!set || !set->len))
        return FAIL_AT(c, m, "members[%zu] needs a name or a set to be named by", j);
      for (size_t i = 0; set && i < set->len; i++)
        if (add_key(s, set->keys[i])) return FAIL_AT(c, set, "out of memory");
    }
  }
  if (!nd->ncombos && !(nd->members && nd->members->len))
    return FAIL_AT(c, tree, "a sweep needs vary (keys with lists of values) or members (each with a set)");
  s->plot_rows = s->plot_cols = s->plot_x = s->plot_series = -1;
  nd->plot = sc_ynode_get(tree, "plot");
  if (nd->plot) {
    static const char *const pkeys[] = {"species", "rows", "columns", "y", "x", "series", NULL};
    if (nd->plot->kind != SC_YMAP)
      return FAIL_AT(c, nd->plot, "plot must be a mapping {species: NAME, rows: KEY, columns: KEY, y: OUTCOME, x: KEY, "
                                  "series: KEY}");
    if ((st = check_keys(c, nd->plot, "in plot: ", pkeys))) return st;
    const sc_ynode *sp = sc_ynode_get(nd->plot, "species");
    if (sp) {
      if (sp->kind != SC_YSCALAR) return FAIL_AT(c, sp, "plot.species must be a species name");
      if (!(s->plot_species = dup_str(sp->text))) return FAIL_AT(c, sp, "out of memory");
    }
    const char *which[4] = {"rows", "columns", "x", "series"};
    int *dst[4] = {&s->plot_rows, &s->plot_cols, &s->plot_x, &s->plot_series};
    for (int w = 0; w < 4; w++) {
      const sc_ynode *k = sc_ynode_get(nd->plot, which[w]);
      if (!k) continue;
      const long idx = k->kind == SC_YSCALAR ? key_index(s, k->text) : -1;
      if (idx < 0) return FAIL_AT(c, k, "plot.%s must be one of the varied keys", which[w]);
      *dst[w] = (int)idx;
    }
    const sc_ynode *y = sc_ynode_get(nd->plot, "y");
    if (y) {
      if (y->kind != SC_YSCALAR || !y->text[0])
        return FAIL_AT(c, y, "plot.y must name an observable of the scene (observe:) or be segregation_distance");
      if (s->plot_x < 0) return FAIL_AT(c, y, "plot.y needs plot.x, the varied key along the x axis");
      if (!(s->plot_y = dup_str(y->text))) return FAIL_AT(c, y, "out of memory");
    } else if (s->plot_x >= 0 || s->plot_series >= 0) {
      return FAIL_AT(c, nd->plot, "plot.x and plot.series go with plot.y, the outcome drawn against plot.x");
    }
  }
  return SC_OK;
}

/* plot.y names segregation_distance or an observable of the member scenes'
 * observe: lists (checked when the scenes have one; else when drawing):
 * what the members seen so far observe. */
typedef struct observed {
  int listed, found; /* some member scene has an observe: list; one has plot.y in it */
  char names[512];   /* the first such list's names, for the message */
} observed;

static void note_observed(const sc_sweep *s, const sc_scene *scene, observed *o) {
  if (!s->plot_y || !strcmp(s->plot_y, "segregation_distance") || o->found) return;
  const sc_ynode *obs = sc_ynode_at(scene->tree, "observe", NULL, NULL, 0);
  if (!obs || obs->kind != SC_YSEQ) return;
  for (size_t i = 0; i < obs->len && !o->found; i++) {
    const sc_ynode *nm = sc_ynode_get(obs->items[i], "name");
    if (!nm || nm->kind != SC_YSCALAR) continue;
    if (!strcmp(nm->text, s->plot_y)) o->found = 1;
    else if (!o->listed) snprintf(o->names + strlen(o->names), sizeof o->names - strlen(o->names), ", %s", nm->text);
  }
  o->listed = 1;
}

static sc_status check_plot_y(sc_read_ctx *c, const sc_sweep *s, const observed *o) {
  if (!s->plot_y || !strcmp(s->plot_y, "segregation_distance") || !o->listed || o->found) return SC_OK;
  return FAIL_AT(c, sc_ynode_get(s->source->nd.plot, "y"),
                 "plot.y: '%s' is observed by no member (allowed: segregation_distance%s)", s->plot_y, o->names);
}

/* The overrides and generated name of grid/zip combination idx. */
static int combo_spec(const sweep_nodes *nd, size_t idx, member_spec *m) {
  const sc_ynode *vary = nd->vary;
  m->ov = calloc(vary->len + 2, sizeof *m->ov);
  if (!m->ov) return -1;
  size_t rest = idx, k = 0;
  /* grid: the first key varies slowest, like nested loops in the listed order */
  size_t *pick = calloc(vary->len, sizeof *pick);
  if (!pick) return -1;
  for (size_t i = vary->len; i-- > 0;) {
    const size_t L = vary->items[i]->len;
    pick[i] = nd->zip ? idx : rest % L;
    rest = nd->zip ? rest : rest / L;
  }
  for (size_t i = 0; i < vary->len; i++) {
    const sc_ynode *v = vary->items[i]->items[pick[i]];
    const sc_ynode *lab = nd->labels ? sc_ynode_get(nd->labels, vary->keys[i]) : NULL;
    m->ov[m->nov++] = (sc_scene_override){vary->keys[i], v, vary->key_line[i], vary->key_col[i]};
    char piece[256];
    name_piece(vary->keys[i], lab ? lab->items[pick[i]] : NULL, v, piece, sizeof piece);
    k += (size_t)snprintf(m->gen + k, k < sizeof m->gen ? sizeof m->gen - k : 0, "%s%s", i ? "_" : "", piece);
    if (k >= sizeof m->gen) k = sizeof m->gen - 1;
  }
  free(pick);
  return 0;
}

static int member_spec_of(const sc_ynode *mnode, member_spec *m) {
  const sc_ynode *set = sc_ynode_get(mnode, "set");
  m->name = sc_ynode_get(mnode, "name");
  m->ov = calloc((set ? set->len : 0) + 2, sizeof *m->ov);
  if (!m->ov) return -1;
  size_t k = 0;
  for (size_t i = 0; set && i < set->len; i++) {
    m->ov[m->nov++] = (sc_scene_override){set->keys[i], set->items[i], set->key_line[i], set->key_col[i]};
    char piece[256];
    name_piece(set->keys[i], NULL, set->items[i], piece, sizeof piece);
    k += (size_t)snprintf(m->gen + k, k < sizeof m->gen ? sizeof m->gen - k : 0, "%s%s", i ? "_" : "", piece);
    if (k >= sizeof m->gen) k = sizeof m->gen - 1;
  }
  return 0;
}

/* Member j's overrides and generated name (the caller frees spec->ov). */
static int spec_of(const sweep_nodes *nd, size_t j, member_spec *spec) {
  memset(spec, 0, sizeof *spec);
  return j < nd->ncombos ? combo_spec(nd, j, spec) : member_spec_of(nd->members->items[j - nd->ncombos], spec);
}

/* The mark of member j in the sweep file: its name, its first value, or the file. */
static const sc_ynode *spec_mark(const sc_sweep *s, const member_spec *spec) {
  return spec->name ? spec->name : (spec->nov ? spec->ov[0].value : s->source->tree);
}

/* Member j's scene: base + sets + its overrides + name and output.dir, then prepare. */
static sc_status build_scene(sc_read_ctx *c, const sc_sweep *s, size_t j, member_spec *spec, sc_scene **out) {
  const sc_sweep_source *src = s->source;
  const sc_sweep_member *m = &s->members[j];
  const sc_ynode *tree = src->tree, *mark = spec_mark(s, spec);
  *out = NULL;
  sc_ynode *nn = sc_ynode_new_scalar(m->name, s->path, mark->line, mark->col);
  sc_ynode *dn = sc_ynode_new_scalar(m->dir, s->path, tree->line, tree->col);
  sc_status st = SC_OK;
  if (!nn || !dn) st = FAIL_AT(c, tree, "out of memory");
  if (!st) {
    nn->quoted = dn->quoted = 1;
    spec->ov[spec->nov++] = (sc_scene_override){"name", nn, mark->line, mark->col};
    spec->ov[spec->nov++] = (sc_scene_override){"output.dir", dn, tree->line, tree->col};
    st = sc_scene_load_text_with(src->base_text, src->base_len, src->nd.base, (const char *const *)src->sets,
                                 src->nsets, spec->ov, spec->nov, out, c->err, c->errlen);
    if (!st && src->prepare) st = src->prepare(out, c->err, c->errlen);
    if (st) {
      sc_scene_free(out);
      append_note(c->err, c->errlen, s->path, mark, m->name);
    }
    spec->nov -= 2;
  }
  sc_ynode_free(nn);
  sc_ynode_free(dn);
  return st;
}

sc_status sc_sweep_member_scene(const sc_sweep *sweep, size_t i, sc_scene **out, char *err, size_t errlen) {
  sc_read_ctx c = {err, errlen, NULL};
  *out = NULL;
  if (i >= sweep->nmembers) {
    snprintf(err, errlen, "%s: no member %zu (the sweep has %zu)", sweep->path, i + 1, sweep->nmembers);
    return SC_ERR_SCENE;
  }
  member_spec spec;
  sc_status st = spec_of(&sweep->source->nd, i, &spec) ? FAIL_AT(&c, sweep->source->tree, "out of memory") : SC_OK;
  if (!st) st = build_scene(&c, sweep, i, &spec, out);
  free(spec.ov);
  return st;
}

/* Member j: its name and directory, its scene built and validated, the
 * values sweep.csv shows; the scene is noted for plot.y and freed. */
static sc_status load_member(sc_read_ctx *c, sc_sweep *s, member_spec *spec, size_t j, observed *obs) {
  const sweep_nodes *nd = &s->source->nd;
  const sc_ynode *tree = s->source->tree;
  sc_sweep_member *m = &s->members[j];
  const char *name = spec->name ? spec->name->text : spec->gen;
  /* generated names that collide take their index */
  char uniq[600];
  snprintf(uniq, sizeof uniq, "%.*s", sc_utf8_prefix(name, sizeof uniq - 1), name);
  for (size_t i = 0; i < j; i++)
    if (!strcmp(s->members[i].name, uniq)) {
      if (spec->name) return FAIL_AT(c, spec->name, "member name '%s' is used twice (also member %zu)", name, i + 1);
      snprintf(uniq, sizeof uniq, "%.*s_%zu", sc_utf8_prefix(name, 500), name, j + 1);
      i = (size_t)-1; /* check again */
    }
  if (!(m->name = dup_str(uniq)) || !(m->dir = malloc(strlen(s->out_dir) + strlen(uniq) + 16)))
    return FAIL_AT(c, tree, "out of memory");
  sprintf(m->dir, "%s/members/%s", s->out_dir, uniq);
  sc_scene *scene;
  const sc_status st = build_scene(c, s, j, spec, &scene);
  if (st) return st;
  note_observed(s, scene, obs);
  m->values = calloc(s->nkeys + 1, sizeof *m->values);
  m->labels = calloc(s->nkeys + 1, sizeof *m->labels);
  int oom = !m->values || !m->labels;
  for (size_t k = 0; !oom && k < s->nkeys; k++) {
    const sc_ynode *v = sc_ynode_at(scene->tree, s->keys[k], NULL, NULL, 0);
    char buf[4096] = "";
    if (v) sc_ynode_flow(v, buf, sizeof buf);
    const char *label = buf;
    /* a label given for this member's value of a vary key */
    const sc_ynode *lab = nd->labels ? sc_ynode_get(nd->labels, s->keys[k]) : NULL;
    const sc_ynode *vl = nd->vary ? sc_ynode_get(nd->vary, s->keys[k]) : NULL;
    for (size_t q = 0; lab && vl && q < spec->nov; q++)
      if (!strcmp(spec->ov[q].key, s->keys[k]))
        for (size_t i = 0; i < vl->len; i++)
          if (vl->items[i] == spec->ov[q].value) label = lab->items[i]->text;
    oom = !(m->values[k] = dup_str(buf)) || !(m->labels[k] = dup_str(label));
  }
  sc_scene_free(&scene);
  return oom ? FAIL_AT(c, tree, "out of memory") : SC_OK;
}

sc_status sc_sweep_load(const char *path, const char *const *sets, size_t nsets, const char *out_dir,
                        sc_sweep_check_fn prepare, sc_sweep **out, char *err, size_t errlen) {
  sc_read_ctx c = {err, errlen, NULL};
  *out = NULL;
  sc_sweep *s = calloc(1, sizeof *s);
  sc_sweep_source *src = s ? calloc(1, sizeof *src) : NULL;
  if (s) s->source = src;
  if (!src || !(s->path = dup_str(path)) || !(src->sets = calloc(nsets + 1, sizeof *src->sets))) {
    sc_sweep_free(&s);
    snprintf(err, errlen, "%s: out of memory", path);
    return SC_ERR_SCENE;
  }
  src->prepare = prepare;
  size_t len;
  sc_status st = read_text(path, &s->text, &len, err, errlen);
  sc_ynode *tree = st ? NULL : sc_ynode_parse(s->text, len, s->path, err, errlen);
  src->tree = tree;
  if (!st && !tree) st = SC_ERR_SCENE;
  if (!st && tree->kind != SC_YMAP)
    st = FAIL_AT(&c, tree, "a sweep file is a mapping of keys (name, scene, vary, combine, labels, members, plot)");
  for (size_t k = 0; !st && k < nsets; k++, src->nsets++)
    if (!(src->sets[k] = dup_str(sets[k]))) st = FAIL_AT(&c, tree, "out of memory");
  if (!st) st = read_top(&c, s, tree, out_dir);
  const sweep_nodes *nd = &src->nd;
  const size_t total = st ? 0 : nd->ncombos + (nd->members ? nd->members->len : 0);
  if (!st && !(s->members = calloc(total, sizeof *s->members))) st = FAIL_AT(&c, tree, "out of memory");
  observed obs = {0};
  for (size_t j = 0; !st && j < total; j++) {
    member_spec spec;
    if (spec_of(nd, j, &spec)) st = FAIL_AT(&c, tree, "out of memory");
    s->nmembers = j + 1;
    if (!st) st = load_member(&c, s, &spec, j, &obs);
    free(spec.ov);
  }
  if (!st) st = check_plot_y(&c, s, &obs);
  if (st) {
    sc_sweep_free(&s);
    return st;
  }
  *out = s;
  return SC_OK;
}
