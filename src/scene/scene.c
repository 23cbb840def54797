/* Loading a scene: the text parsed into a tree with marks (ynode.c), --set
 * overrides applied, the generic pass over the key table (check.c), then the
 * section readers (read_*.c) build the run description. Every error names
 * file:line:col, the key, what is wrong and what is allowed; nothing here
 * writes files. */
#define _XOPEN_SOURCE 700 /* realpath */
#include <ctype.h>
#include <errno.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "output/paths.h"
#include "reader.h"

/* ---- overrides: --set key=value and values given as YAML nodes ---- */

/* Puts v (owned) at the dotted key path of root (ynode.h: map keys joined by
 * '.', list elements by [i]), creating maps along it; a list element must
 * exist (the error says how many there are). Errors at (origin, line, col +
 * offset of the failing step); with mark_keys the created maps and the
 * leaf's key take that mark too (else --set's 1:1). */
static sc_status put_at_path(sc_read_ctx *c, sc_ynode *root, const char *path, size_t kl, sc_ynode *v,
                             const char *origin, int line, int col, int mark_keys) {
  sc_ykey_step steps[SC_YKEY_MAX_STEPS];
  size_t n, bad;
  char why[512];
  if (sc_ykey_parse(path, kl, steps, SC_YKEY_MAX_STEPS, &n, &bad, why, sizeof why)) {
    sc_ynode_free(v);
    return sc_scene_failf(c, origin, line, col + (int)bad, "%s", why);
  }
  char pathz[1024];
  if (kl >= sizeof pathz) {
    sc_ynode_free(v);
    return sc_scene_failf(c, origin, line, col, "over-long key '%.*s...'", sc_utf8_prefix(path, 40), path);
  }
  snprintf(pathz, sizeof pathz, "%.*s", (int)kl, path);
  sc_ynode *node = root;
  for (size_t i = 0; i < n; i++) {
    const sc_ykey_step *st = &steps[i], *prev = i ? &steps[i - 1] : NULL;
    const int kcol = col + (int)st->off;
    sc_ynode *next = sc_ynode_step(node, pathz, st, prev, why, sizeof why);
    const int missing_key = !next && st->index < 0 && node->kind == SC_YMAP;
    if (!next && !missing_key) {
      /* a node of the wrong kind is marked at its own step; an index out of range at the index */
      const int wrong_kind = node->kind != (st->index < 0 ? SC_YMAP : SC_YSEQ);
      sc_ynode_free(v);
      return sc_scene_failf(c, origin, line, wrong_kind && prev ? col + (int)prev->off : kcol,
                            "%s, so '%s' cannot be set", why, pathz);
    }
    if (i + 1 == n) { /* the leaf */
      if (st->index >= 0) {
        sc_ynode_set_item(node, (size_t)st->index, v);
        return SC_OK;
      }
      char key[256];
      snprintf(key, sizeof key, "%.*s", (int)st->len, pathz + st->off);
      if (sc_ynode_put(node, key, v)) {
        sc_ynode_free(v);
        return sc_scene_failf(c, origin, line, col, "out of memory");
      }
      if (mark_keys) {
        const long k = sc_ynode_find(node, key);
        node->key_line[k] = line;
        node->key_col[k] = kcol;
      }
      return SC_OK;
    }
    if (missing_key) {
      if (steps[i + 1].index >= 0) { /* a list is not made up: its elements would have no other keys */
        sc_ynode_free(v);
        return sc_scene_failf(c, origin, line, kcol, "%.*s is not given, so '%s' cannot be set (there is no list to "
                              "index; give the whole list)",
                              (int)(st->off + st->len), pathz, pathz);
      }
      char key[256];
      snprintf(key, sizeof key, "%.*s", (int)st->len, pathz + st->off);
      next = sc_ynode_new_container(SC_YMAP, origin, line, mark_keys ? kcol : 1);
      if (!next || sc_ynode_put(node, key, next)) {
        sc_ynode_free(next);
        sc_ynode_free(v);
        return sc_scene_failf(c, origin, line, col, "out of memory");
      }
    }
    node = next;
  }
  sc_ynode_free(v);
  return sc_scene_failf(c, origin, line, col, "empty key");
}

static sc_status apply_set(sc_read_ctx *c, sc_ynode *root, const char *set, char **origin_out) {
  const char *eq = strchr(set, '=');
  if (!eq || eq == set)
    return sc_scene_failf(c, "--set", 1, 1, "'%s' is not of the form key.path=value", set);
  const size_t kl = (size_t)(eq - set);
  char *origin = malloc(kl + 8);
  if (!origin) return sc_scene_failf(c, "--set", 1, 1, "out of memory");
  snprintf(origin, kl + 8, "--set %.*s", (int)kl, set);
  *origin_out = origin;
  const char *val = eq + 1;
  sc_ynode *v = sc_ynode_parse(val, strlen(val), origin, c->err, c->errlen);
  if (!v) {
    if (!*val) return sc_scene_failf(c, origin, 1, (int)kl + 2, "empty value");
    return SC_ERR_SCENE;
  }
  return put_at_path(c, root, set, kl, v, origin, 1, 1, 0);
}

/* An override given as a node: a copy of its value, marked where it was
 * written, at the dotted key (whose own mark is key_line:key_col). */
static sc_status apply_override(sc_read_ctx *c, sc_scene *s, const sc_scene_override *o) {
  char *origin = malloc(strlen(o->value->origin) + 1);
  if (!origin || sc_scene_push_origin(s, origin)) {
    free(origin);
    return sc_scene_failf(c, o->value->origin, o->key_line, o->key_col, "out of memory");
  }
  strcpy(origin, o->value->origin);
  sc_ynode *v = sc_ynode_clone(o->value, origin);
  if (!v) return sc_scene_failf(c, origin, o->key_line, o->key_col, "out of memory");
  return put_at_path(c, s->tree, o->key, strlen(o->key), v, origin, o->key_line, o->key_col, 1);
}

/* ---- the sections ---- */

/* The sections in the order their checks depend on each other: the
 * pressure form and the species decide the |B| bound that the velocity's
 * shear-rate factor tightens; the grid comes before the initial state;
 * time and the method before the breakage schedule. */
static sc_status build_config(sc_read_ctx *c, sc_scene *s) {
  sc_ynode *root = s->tree;
  sc_config *cfg = &s->cfg;
  const sc_ynode *name = sc_ynode_get(root, "name");
  for (const char *p = name->text; *p; p++)
    if (!(isalnum((unsigned char)*p) || strchr("_.+-=", *p)))
      return FAIL_AT(c, name, "name '%s' has '%.*s'; a name may contain letters, digits and _ . + - =", name->text,
                     sc_utf8_char_len(p), p);
  if (!name->text[0]) return FAIL_AT(c, name, "name must not be empty");
  if (strspn(name->text, ".") == strlen(name->text))
    return FAIL_AT(c, name, "name '%s' is only dots; it names the default output directory out/NAME", name->text);
  cfg->name = name->text;

  const sc_ynode *bsource;
  sc_status st = sc_read_constants(c, s);
  if (!st) st = sc_read_species(c, s, &bsource);
  if (!st) st = sc_read_flux_params(c, s);
  if (!st) st = sc_read_grid(c, s);
  if (!st) st = sc_read_velocity(c, s, bsource);
  if (!st) st = sc_check_laws(c, s);
  if (!st) st = sc_read_initial(c, s);
  if (!st) st = sc_read_solver_time(c, s);
  if (!st) st = sc_read_output(c, s);
  if (!st) st = sc_read_breakage(c, s);
  if (!st) st = sc_read_observe(c, s);
  return st;
}

/* ---- files named in a scene ---- */

/* A file named in the scene, relative to the scene file's directory (to the
 * working directory for --set values and the built-in scene). The absolute
 * path is written back, so that scene.resolved.yaml runs from anywhere. */
sc_status sc_scene_resolve_file(sc_read_ctx *c, sc_scene *s, sc_ynode *map, const char *key, const char **out) {
  sc_ynode *node = sc_ynode_get(map, key);
  const char *o = node->origin;
  const int from_file = strncmp(o, "--set", 5) && strcmp(o, "default") && strcmp(o, "derived") && o[0] != '<';
  const char *slash = from_file ? strrchr(o, '/') : NULL;
  const size_t dl = node->text[0] != '/' && slash ? (size_t)(slash - o) + 1 : 0;
  char *joined = malloc(dl + strlen(node->text) + 1);
  if (!joined) return FAIL_AT(c, node, "out of memory");
  memcpy(joined, o, dl);
  strcpy(joined + dl, node->text);
  char *abs = realpath(joined, NULL);
  if (!abs) {
    const sc_status st = FAIL_AT(c, node, "%s: cannot open '%s' (%s)", key, joined, strerror(errno));
    free(joined);
    return st;
  }
  free(joined);
  if (sc_scene_push_origin(s, abs)) {
    free(abs);
    return FAIL_AT(c, node, "out of memory");
  }
  sc_ynode *repl = sc_ynode_new_scalar(abs, node->origin, node->line, node->col);
  if (!repl || sc_ynode_put(map, key, repl)) return FAIL_AT(c, map, "out of memory");
  *out = abs;
  return SC_OK;
}

sc_status sc_scene_read_csv(sc_read_ctx *c, const sc_ynode *mark, const char *key, const char *path, sc_csvgrid *g) {
  char msg[1024];
  const int rc = sc_csvgrid_read(path, g, msg, sizeof msg);
  if (rc == -1) return FAIL_AT(c, mark, "%s: %s", key, msg);
  if (rc) {
    snprintf(c->err, c->errlen, "%s", msg); /* already path:line:col: error: ... */
    return SC_ERR_SCENE;
  }
  return SC_OK;
}

/* ---- public ---- */

int sc_scene_push_origin(sc_scene *s, char *o) {
  char **p = realloc(s->origins, (s->norigins + 1) * sizeof *p);
  if (!p) return -1;
  s->origins = p;
  s->origins[s->norigins++] = o;
  return 0;
}

/* The common end of loading: --set overrides, the key table, the config. */
static sc_status finish(sc_read_ctx *c, sc_scene *s, sc_status st, const char *const *sets, size_t nsets,
                        const sc_scene_override *ov, size_t nov, sc_scene **out) {
  for (size_t i = 0; !st && i < nsets; i++) {
    char *so = NULL;
    st = apply_set(c, s->tree, sets[i], &so);
    if (so && sc_scene_push_origin(s, so)) {
      free(so);
      st = sc_scene_failf(c, "--set", 1, 1, "out of memory");
    }
  }
  for (size_t i = 0; !st && i < nov; i++) st = apply_override(c, s, &ov[i]);
  if (!st) st = sc_scene_check_map(c, s->tree, "");
  if (!st) st = build_config(c, s);
  if (st) {
    sc_scene_free(&s);
    return st;
  }
  *out = s;
  return SC_OK;
}

static sc_status load_text(const char *text, size_t len, const char *origin, const char *const *sets, size_t nsets,
                           const sc_scene_override *ov, size_t nov, sc_scene **out, char *err, size_t errlen) {
  sc_read_ctx c = {err, errlen, NULL};
  *out = NULL;
  sc_scene *s = calloc(1, sizeof *s);
  char *o = s ? malloc(strlen(origin) + 1) : NULL;
  if (!o || sc_scene_push_origin(s, o)) {
    free(o);
    sc_scene_free(&s);
    snprintf(err, errlen, "%s: out of memory", origin);
    return SC_ERR_SCENE;
  }
  strcpy(o, origin);
  sc_status st = SC_OK;
  s->tree = sc_ynode_parse(text, len, o, err, errlen);
  if (!s->tree) st = SC_ERR_SCENE;
  else c.fallback = s->tree;
  if (s->tree && s->tree->kind != SC_YMAP)
    st = FAIL_AT(&c, s->tree, "a scene is a mapping of keys (name, species, params, grid, initial, time, solver, output)");
  return finish(&c, s, st, sets, nsets, ov, nov, out);
}

sc_status sc_scene_load_text(const char *text, size_t len, const char *origin, const char *const *sets,
                             size_t nsets, sc_scene **out, char *err, size_t errlen) {
  return load_text(text, len, origin, sets, nsets, NULL, 0, out, err, errlen);
}

sc_status sc_scene_reload(const sc_scene *base, const char *const *sets, size_t nsets, sc_scene **out, char *err,
                          size_t errlen) {
  sc_read_ctx c = {err, errlen, NULL};
  *out = NULL;
  sc_scene *s = calloc(1, sizeof *s);
  const size_t len = strlen(base->cfg.name) + 32;
  char *o = s ? malloc(len) : NULL;
  if (!o || sc_scene_push_origin(s, o)) {
    free(o);
    sc_scene_free(&s);
    snprintf(err, errlen, "out of memory");
    return SC_ERR_SCENE;
  }
  snprintf(o, len, "<resolved scene %s>", base->cfg.name);
  sc_status st = SC_OK;
  s->tree = sc_ynode_clone(base->tree, o);
  if (!s->tree) st = sc_scene_failf(&c, o, 1, 1, "out of memory");
  c.fallback = s->tree;
  return finish(&c, s, st, sets, nsets, NULL, 0, out);
}

#include "default_scene.h" /* generated from cases/default.yaml */

sc_status sc_scene_load(const char *path, const char *const *sets, size_t nsets, sc_scene **out, char *err,
                        size_t errlen) {
  return sc_scene_load_with(path, sets, nsets, NULL, 0, out, err, errlen);
}

sc_status sc_scene_read_text(const char *path, char **text, size_t *len, char *err, size_t errlen) {
  *text = NULL;
  *len = 0;
  FILE *f = sc_fopen_regular(path, "rb", 0, "scene file", err, errlen);
  if (!f) return SC_ERR_SCENE;
  const size_t cap = 16u << 20;
  char *buf = malloc(cap);
  size_t n = buf ? fread(buf, 1, cap, f) : 0;
  const int too_big = buf && n == cap;
  const int bad = !buf || ferror(f);
  fclose(f);
  if (bad || too_big) {
    free(buf);
    snprintf(err, errlen, "%s: %s", path, too_big ? "scene file larger than 16 MiB" : "cannot read the scene file");
    return SC_ERR_SCENE;
  }
  /* the text kept (a sweep keeps its base scene's) is only as large as it is */
  char *fit = realloc(buf, n + 1);
  *text = fit ? fit : buf;
  (*text)[n] = 0;
  *len = n;
  return SC_OK;
}

sc_status sc_scene_load_text_with(const char *text, size_t len, const char *origin, const char *const *sets,
                                  size_t nsets, const sc_scene_override *ov, size_t nov, sc_scene **out, char *err,
                                  size_t errlen) {
  return load_text(text, len, origin, sets, nsets, ov, nov, out, err, errlen);
}

sc_status sc_scene_load_with(const char *path, const char *const *sets, size_t nsets, const sc_scene_override *ov,
                             size_t nov, sc_scene **out, char *err, size_t errlen) {
  if (!path)
    return load_text((const char *)sc_default_scene, sizeof sc_default_scene, "<default scene: cases/default.yaml>",
                     sets, nsets, ov, nov, out, err, errlen);
  *out = NULL;
  char *buf;
  size_t len;
  sc_status st = sc_scene_read_text(path, &buf, &len, err, errlen);
  if (!st) st = load_text(buf, len, path, sets, nsets, ov, nov, out, err, errlen);
  free(buf);
  return st;
}

void sc_scene_free(sc_scene **scene) {
  if (!scene || !*scene) return;
  sc_scene *s = *scene;
  sc_ynode_free(s->tree);
  for (size_t i = 0; i < s->norigins; i++) free(s->origins[i]);
  free(s->origins);
  free(s->sizes);
  free(s->cfg.B);
  free(s->cfg.names);
  free(s->cfg.phi0);
  free(s->cfg.events);
  free(s->cfg.fragments);
  free(s->cfg.rate_parent);
  free(s->cfg.triggers);
  free(s->trigger_sigma);
  free(s->cfg.strength);
  free(s->cfg.observables);
  free(s->event_parents);
  free(s->event_fractions);
  free(s->vtable.t);
  free(s->vtable.z);
  free(s->vtable.u);
  for (int k = 0; k < s->nexprs; k++) sc_expr_free(s->exprs[k]);
  free(s->exprs);
  free(s->cnames);
  free(s->cvalues);
  free(s);
  *scene = NULL;
}

const sc_config *sc_scene_config(const sc_scene *scene) { return &scene->cfg; }

sc_status sc_scene_set_dt(sc_scene *s, double dt, char *err, size_t errlen) {
  sc_ynode *solver = sc_ynode_get(s->tree, "solver");
  sc_ynode *old = solver ? sc_ynode_get(solver, "dt") : NULL;
  if (!old) {
    snprintf(err, errlen, "the scene has no solver.dt to set");
    return SC_ERR_RUN;
  }
  sc_ynode *v = sc_ynode_new_scalar(sc_nt(dt).s, old->origin, old->line, old->col);
  if (!v || sc_ynode_put(solver, "dt", v)) {
    sc_ynode_free(v);
    snprintf(err, errlen, "out of memory");
    return SC_ERR_RUN;
  }
  s->cfg.dt = dt;
  s->cfg.dt_auto = 0;
  return SC_OK;
}

const char *sc_scene_name(const sc_scene *scene) { return scene->cfg.name; }
const char *sc_scene_output_dir(const sc_scene *scene) { return scene->cfg.out_dir; }
int sc_scene_species(const sc_scene *scene) { return scene->cfg.n; }
int sc_scene_cells(const sc_scene *scene) { return scene->cfg.nz; }
int sc_scene_columns(const sc_scene *scene) { return scene->cfg.nx; }
int sc_scene_groups(const sc_scene *scene, double *C, double *D, double *P0) {
  *C = scene->cfg.C;
  *D = scene->cfg.D;
  *P0 = scene->cfg.P0;
  return scene->cfg.physical;
}

sc_status sc_scene_error_at(const sc_scene *s, const char *path, char *err, size_t errlen, const char *fmt, ...) {
  /* the node of the dotted key, or the deepest one on it */
  const sc_ynode *node = s->tree;
  sc_ynode_at(s->tree, path, &node, NULL, 0);
  int k = snprintf(err, errlen, "%s:%d:%d: error: ", node->origin, node->line, node->col);
  if (k < 0) k = 0;
  if ((size_t)k < errlen) {
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(err + k, errlen - (size_t)k, fmt, ap);
    va_end(ap);
  }
  sc_utf8_trim(err);
  return SC_ERR_SCENE;
}
