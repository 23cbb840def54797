/* The generic pass over a scene's tree: every key checked against the key
 * table (keys.c) for its type and range, defaults added, required keys
 * demanded; errors at a node's file:line:col; and the scalar conversions
 * and small readers that more than one section uses. */
#include <ctype.h>
#include <errno.h>
#include <float.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "output/paths.h"
#include "reader.h"

/* ---- error reporting ---- */

sc_status sc_scene_failf(sc_read_ctx *c, const char *origin, int line, int col, const char *fmt, ...) {
  if (c->fallback && (!strcmp(origin, "default") || !strcmp(origin, "derived")))
    origin = c->fallback->origin, line = c->fallback->line, col = c->fallback->col;
  int k = snprintf(c->err, c->errlen, "%s:%d:%d: error: ", origin, line, col);
  if (k < 0) k = 0;
  if ((size_t)k < c->errlen) {
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(c->err + k, c->errlen - (size_t)k, fmt, ap);
    va_end(ap);
  }
  sc_utf8_trim(c->err); /* a long message cut short ends on a whole character */
  return SC_ERR_SCENE;
}

/* ---- scalar conversion ---- */

int sc_scene_parse_double(const sc_ynode *n, double *out) {
  if (n->kind != SC_YSCALAR || n->quoted || !n->text[0]) return -1;
  errno = 0;
  char *end;
  double v = strtod(n->text, &end);
  if (*end || errno == ERANGE || !isfinite(v)) return -1;
  /* reject hex floats and words strtod accepts ("inf", "nan") */
  for (const char *p = n->text; *p; p++)
    if (!(isdigit((unsigned char)*p) || strchr("+-.eE", *p))) return -1;
  *out = v;
  return 0;
}

int sc_scene_parse_long(const sc_ynode *n, long *out) {
  double v;
  if (sc_scene_parse_double(n, &v) || v != floor(v) || fabs(v) > 9e15) return -1;
  *out = (long)v;
  return 0;
}

sc_numtext sc_nt(double v) {
  sc_numtext t;
  for (int prec = 15; prec <= 17; prec++) {
    snprintf(t.s, sizeof t.s, "%.*g", prec, v);
    if (strtod(t.s, NULL) == v) break;
  }
  return t;
}

void sc_scene_range_text(const key_spec *k, char *buf, size_t len) {
  const char *lo_op = (k->flags & LO_OPEN) ? ">" : ">=";
  const char *hi_op = (k->flags & HI_OPEN) ? "<" : "<=";
  if (k->lo != NOLO && k->hi != NOHI)
    snprintf(buf, len, "%s %s and %s %s", lo_op, sc_nt(k->lo).s, hi_op, sc_nt(k->hi).s);
  else if (k->lo != NOLO)
    snprintf(buf, len, "%s %s", lo_op, sc_nt(k->lo).s);
  else if (k->hi != NOHI)
    snprintf(buf, len, "%s %s", hi_op, sc_nt(k->hi).s);
  else
    snprintf(buf, len, "any finite value");
}

static sc_status check_number(sc_read_ctx *c, const key_spec *k, const char *path, const sc_ynode *n, int integer) {
  double v;
  long iv;
  if (integer ? sc_scene_parse_long(n, &iv) : sc_scene_parse_double(n, &v)) {
    /* a number strtod reads as below the smallest normal double (1e-308, 1e-320): say so */
    const double tiny = n->kind == SC_YSCALAR && !n->quoted ? strtod(n->text, NULL) : 0;
    if (!integer && fabs(tiny) < DBL_MIN && tiny != 0 && isfinite(tiny))
      return FAIL_AT(c, n, "%s = %s is below the smallest normal number (%g): too small to compute with; use 0 or a "
                           "larger value",
                     path, n->text, DBL_MIN);
    return FAIL_AT(c, n, "%s must be %s (got '%s')", path, integer ? "a whole number" : "a finite number",
                   n->kind == SC_YSCALAR ? n->text : (n->kind == SC_YSEQ ? "a list" : "a mapping"));
  }
  if (integer) v = (double)iv;
  const int below = (k->flags & LO_OPEN) ? !(v > k->lo) : !(v >= k->lo);
  const int above = (k->flags & HI_OPEN) ? !(v < k->hi) : v > k->hi;
  if (below || above) {
    char r[96];
    sc_scene_range_text(k, r, sizeof r);
    return FAIL_AT(c, n, "%s must be %s (got %s)", path, r, n->text);
  }
  return SC_OK;
}

/* ---- the generic pass over the key table ---- */

/* path: the key table's path of map (list entries as "[]"); shown: the
 * same with each entry's index, as errors name it (initial.layers[1]) */
static sc_status check_map(sc_read_ctx *c, sc_ynode *map, const char *path, const char *shown);

/* path: the value's key as errors name it (shown) */
static sc_status check_value(sc_read_ctx *c, const key_spec *k, sc_ynode *v, const char *path) {
  switch (k->type) {
    case K_STR:
      if (v->kind != SC_YSCALAR) return FAIL_AT(c, v, "%s must be a string", path);
      return SC_OK;
    case K_NUM: return check_number(c, k, path, v, 0);
    case K_NUM_OR_AUTO:
      if (v->kind == SC_YSCALAR && !v->quoted && !strcmp(v->text, "auto")) return SC_OK;
      return check_number(c, k, path, v, 0);
    case K_INT: return check_number(c, k, path, v, 1);
    case K_ENUM: {
      if (v->kind == SC_YSCALAR) {
        const size_t L = strlen(v->text);
        for (const char *p = k->choices; p;) {
          const char *bar = strchr(p, '|');
          const size_t cl = bar ? (size_t)(bar - p) : strlen(p);
          if (cl == L && strncmp(p, v->text, L) == 0) return SC_OK;
          p = bar ? bar + 1 : NULL;
        }
      }
      return FAIL_AT(c, v, "%s: '%s' is not allowed (allowed: %s)", path,
                     v->kind == SC_YSCALAR ? v->text : "a container", k->choices);
    }
    case K_NUM_OR_LIST:
      if (v->kind == SC_YSCALAR) return check_number(c, k, path, v, 0);
      __attribute__((fallthrough)); /* a list of numbers */
    case K_NUMLIST:
      if (v->kind != SC_YSEQ) return FAIL_AT(c, v, "%s must be a list of numbers, e.g. [1, 1.5]", path);
      for (size_t i = 0; i < v->len; i++) {
        char ip[200];
        snprintf(ip, sizeof ip, "%s[%zu]", path, i);
        sc_status s = check_number(c, k, ip, v->items[i], 0);
        if (s) return s;
      }
      return SC_OK;
    case K_STRLIST:
      if (v->kind != SC_YSEQ) return FAIL_AT(c, v, "%s must be a list of strings", path);
      for (size_t i = 0; i < v->len; i++)
        if (v->items[i]->kind != SC_YSCALAR || !v->items[i]->text[0])
          return FAIL_AT(c, v->items[i], "%s[%zu] must be a non-empty string", path, i);
      return SC_OK;
    case K_MATRIX:
      if (v->kind != SC_YSEQ) return FAIL_AT(c, v, "%s must be a list of rows, e.g. [[0, 0.6], [-0.6, 0]]", path);
      for (size_t i = 0; i < v->len; i++) {
        const sc_ynode *row = v->items[i];
        if (row->kind != SC_YSEQ) return FAIL_AT(c, row, "%s row %zu must be a list of numbers", path, i + 1);
        for (size_t j = 0; j < row->len; j++) {
          char ip[200];
          snprintf(ip, sizeof ip, "%s[%zu][%zu]", path, i, j);
          sc_status s = check_number(c, k, ip, row->items[j], 0);
          if (s) return s;
        }
      }
      return SC_OK;
    case K_NUM_OR_EXPR:
      if (v->kind == SC_YSCALAR && sc_scene_parse_double(v, &(double){0})) { /* not a plain number: an expression */
        if (!v->text[0]) return FAIL_AT(c, v, "%s must be a number or an expression (got an empty string)", path);
        return SC_OK;
      }
      return check_number(c, k, path, v, 0);
    case K_EXPR:
      if (v->kind != SC_YSCALAR || !v->text[0])
        return FAIL_AT(c, v, "%s must be an expression (text, e.g. \"0.2*(s-4)^2*(s-1)\")", path);
      return SC_OK;
    case K_MAP:
      if (v->kind != SC_YMAP) return FAIL_AT(c, v, "%s must be a mapping of keys", path);
      if (k->flags & FREE_KEYS) { /* the user's names, each a number */
        const key_spec any = {k->path, K_NUM, 0, NULL, NOLO, NOHI, NULL, NULL};
        for (size_t i = 0; i < v->len; i++) {
          char ip[160];
          snprintf(ip, sizeof ip, "%s.%s", path, v->keys[i]);
          const sc_status s = check_number(c, &any, ip, v->items[i], 0);
          if (s) return s;
        }
        return SC_OK;
      }
      return check_map(c, v, k->path, path);
    case K_MAPLIST: {
      if (v->kind != SC_YSEQ || v->len == 0)
        return FAIL_AT(c, v, "%s must be a non-empty list of mappings", path);
      char ip[160], shown[200];
      snprintf(ip, sizeof ip, "%s[]", k->path);
      for (size_t i = 0; i < v->len; i++) {
        if (v->items[i]->kind != SC_YMAP) return FAIL_AT(c, v->items[i], "%s[%zu] must be a mapping", path, i);
        snprintf(shown, sizeof shown, "%s[%zu]", path, i);
        sc_status s = check_map(c, v->items[i], ip, shown);
        if (s) return s;
      }
      return SC_OK;
    }
  }
  return SC_OK;
}

sc_status sc_scene_check_map(sc_read_ctx *c, sc_ynode *map, const char *path) { return check_map(c, map, path, path); }

/* shown + "." + key, as errors name it */
static void shown_key(char *buf, size_t len, const char *shown, const char *key) {
  snprintf(buf, len, "%s%s%s", shown, shown[0] ? "." : "", key);
}

static sc_status check_map(sc_read_ctx *c, sc_ynode *map, const char *path, const char *shown) {
  char allowed[512], sk[128];
  for (size_t i = 0; i < map->len; i++) {
    const key_spec *k = sc_scene_find_key(path, map->keys[i]);
    if (!k) {
      sc_scene_allowed_keys(path, allowed, sizeof allowed);
      return sc_scene_failf(c, map->items[i]->origin, map->key_line[i], map->key_col[i], "%s%s%sunknown key '%s' (allowed: %s)",
                   shown[0] ? "in " : "", shown, shown[0] ? ": " : "", map->keys[i], allowed);
    }
    shown_key(sk, sizeof sk, shown, map->keys[i]);
    sc_status s = check_value(c, k, map->items[i], sk);
    if (s) return s;
  }
  /* required keys, defaults, maps created so that their defaults appear */
  const size_t pl = strlen(path);
  size_t nkeys;
  const key_spec *keys = sc_scene_keys(&nkeys);
  for (size_t i = 0; i < nkeys; i++) {
    const key_spec *k = &keys[i];
    const char *name = k->path;
    if (pl) {
      if (strncmp(name, path, pl) || name[pl] != '.') continue;
      name += pl + 1;
    }
    if (strchr(name, '.')) continue;
    if (sc_ynode_find(map, name) >= 0) continue;
    if (k->flags & REQUIRED) {
      sc_scene_allowed_keys(path, allowed, sizeof allowed);
      return FAIL_AT(c, map, "%s%s%smissing required key '%s'%s%s", pl ? "in " : "", shown, pl ? ": " : "", name,
                     k->help ? ": " : "", k->help ? k->help : "");
    }
    sc_ynode *d = NULL;
    if (k->defval)
      d = sc_ynode_new_scalar(k->defval, "default", map->line, map->col);
    else if (k->flags & AUTOCREATE)
      d = sc_ynode_new_container(SC_YMAP, "default", map->line, map->col);
    if (!d) continue;
    if (sc_ynode_put(map, name, d)) {
      sc_ynode_free(d);
      return FAIL_AT(c, map, "out of memory");
    }
    if (d->kind == SC_YMAP) {
      shown_key(sk, sizeof sk, shown, name);
      sc_status s = check_map(c, d, k->path, sk);
      if (s) return s;
    }
  }
  return SC_OK;
}
/* ---- what a run needs ---- */

/* Bytes per cell as measured (docs/performance.md, 10 species: heun 800,
 * imex 17.2 k, bdf 24.9 k) and scaled with the species: the explicit
 * methods' vectors grow as n, the implicit ones' dense Jacobian blocks,
 * sparse matrix and KLU factors as n^2. A little above the measurements.
 * heun: the 8 of ARKStep's 14 state vectors that a fixed explicit step
 * writes (the other 6 only reserve address space), the operator's full
 * states and the scene's initial state: 64 m + 16 n <= 80 n bytes. */
double sc_memory_per_cell(int n, const char *method) {
  if (!strcmp(method, "imex")) return 180.0 * n * n + 200.0 * n;
  if (!strcmp(method, "bdf")) return 260.0 * n * n + 200.0 * n;
  if (!strcmp(method, "erk")) return 200.0 * n + 64; /* Dormand-Prince's seven stages and the error vector */
  return 80.0 * n + 64;                             /* heun */
}

double sc_physical_memory(void) {
  const long pages = sysconf(_SC_PHYS_PAGES), size = sysconf(_SC_PAGESIZE);
  return pages > 0 && size > 0 ? (double)pages * (double)size : -1;
}

/* ---- small readers more than one section uses ---- */

double sc_scene_num(const sc_ynode *map, const char *key) {
  double v = 0;
  const sc_ynode *n = sc_ynode_get(map, key);
  if (n) sc_scene_parse_double(n, &v);
  return v;
}

sc_status sc_scene_read_phi(sc_read_ctx *c, const sc_ynode *list, int n, const char *what, double *out) {
  if ((int)list->len != n)
    return FAIL_AT(c, list, "%s has %zu entries; it needs one per species (%d)", what, list->len, n);
  double sum = 0;
  for (int k = 0; k < n; k++) {
    sc_scene_parse_double(list->items[k], &out[k]);
    sum += out[k];
  }
  if (fabs(sum - 1) > 1e-9)
    return FAIL_AT(c, list, "%s sums to %s; volume fractions must sum to 1 within 1e-9", what, sc_nt(sum).s);
  return SC_OK;
}

int sc_is_multiple(double a, double b) {
  const double r = a / b;
  /* absolute 1e-9 for small ratios; at large ones only rounding is forgiven */
  return fabs(r - nearbyint(r)) <= fmax(1e-9, 1e-12 * r) && nearbyint(r) >= 1;
}

sc_status sc_scene_read_square(sc_read_ctx *c, const sc_ynode *m, const char *key, int n, double *out) {
  if ((int)m->len != n) return FAIL_AT(c, m, "%s has %zu rows; it must be %d x %d", key, m->len, n, n);
  for (int i = 0; i < n; i++) {
    const sc_ynode *row = m->items[i];
    if ((int)row->len != n) return FAIL_AT(c, row, "%s row %d has %zu entries; it must be %d x %d", key, i + 1, row->len, n, n);
    for (int j = 0; j < n; j++) sc_scene_parse_double(row->items[j], &out[(size_t)i * n + j]);
  }
  return SC_OK;
}
