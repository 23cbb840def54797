/* YAML -> tree with marks, and tree -> YAML, both through libyaml. */
#include "ynode.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <yaml.h>

#include "output/paths.h"

static char *dup_str(const char *s) {
  size_t n = strlen(s) + 1;
  char *d = malloc(n);
  if (d) memcpy(d, s, n);
  return d;
}

sc_ynode *sc_ynode_new_scalar(const char *text, const char *origin, int line, int col) {
  sc_ynode *n = calloc(1, sizeof *n);
  if (!n) return NULL;
  n->kind = SC_YSCALAR;
  n->origin = origin;
  n->line = line;
  n->col = col;
  n->text = dup_str(text);
  if (!n->text) {
    free(n);
    return NULL;
  }
  return n;
}

sc_ynode *sc_ynode_new_container(sc_ykind kind, const char *origin, int line, int col) {
  sc_ynode *n = calloc(1, sizeof *n);
  if (!n) return NULL;
  n->kind = kind;
  n->origin = origin;
  n->line = line;
  n->col = col;
  return n;
}

void sc_ynode_free(sc_ynode *node) {
  if (!node) return;
  for (size_t i = 0; i < node->len; i++) {
    sc_ynode_free(node->items[i]);
    if (node->keys) free(node->keys[i]);
  }
  free(node->items);
  free(node->keys);
  free(node->key_line);
  free(node->key_col);
  free(node->text);
  free(node);
}

long sc_ynode_find(const sc_ynode *map, const char *key) {
  if (!map || map->kind != SC_YMAP) return -1;
  for (size_t i = 0; i < map->len; i++)
    if (strcmp(map->keys[i], key) == 0) return (long)i;
  return -1;
}

sc_ynode *sc_ynode_get(const sc_ynode *map, const char *key) {
  long i = sc_ynode_find(map, key);
  return i < 0 ? NULL : map->items[i];
}

static int grow(sc_ynode *p) {
  if (p->len < p->cap) return 0;
  size_t cap = p->cap ? 2 * p->cap : 4;
  sc_ynode **items = realloc(p->items, cap * sizeof *items);
  if (!items) return -1;
  p->items = items;
  if (p->kind == SC_YMAP) {
    char **keys = realloc(p->keys, cap * sizeof *keys);
    if (!keys) return -1;
    p->keys = keys;
    int *kl = realloc(p->key_line, cap * sizeof *kl);
    if (!kl) return -1;
    p->key_line = kl;
    int *kc = realloc(p->key_col, cap * sizeof *kc);
    if (!kc) return -1;
    p->key_col = kc;
  }
  p->cap = cap;
  return 0;
}

int sc_ynode_put(sc_ynode *parent, const char *key, sc_ynode *child) {
  if (parent->kind == SC_YMAP) {
    long i = sc_ynode_find(parent, key);
    if (i >= 0) {
      sc_ynode_free(parent->items[i]);
      parent->items[i] = child;
      return 0;
    }
  }
  if (grow(parent)) return -1;
  if (parent->kind == SC_YMAP) {
    parent->keys[parent->len] = dup_str(key);
    if (!parent->keys[parent->len]) return -1;
    parent->key_line[parent->len] = child->line;
    parent->key_col[parent->len] = child->col;
  }
  parent->items[parent->len++] = child;
  return 0;
}

void sc_ynode_remove(sc_ynode *map, const char *key) {
  const long i = sc_ynode_find(map, key);
  if (i < 0) return;
  sc_ynode_free(map->items[i]);
  free(map->keys[i]);
  for (size_t k = (size_t)i + 1; k < map->len; k++) {
    map->items[k - 1] = map->items[k];
    map->keys[k - 1] = map->keys[k];
    map->key_line[k - 1] = map->key_line[k];
    map->key_col[k - 1] = map->key_col[k];
  }
  map->len--;
}

void sc_ynode_set_item(sc_ynode *seq, size_t i, sc_ynode *child) {
  sc_ynode_free(seq->items[i]);
  seq->items[i] = child;
}

/* ---- dotted keys ---- */

static int ykey_fail(size_t *bad, size_t at, char *why, size_t whylen, const char *fmt, const char *a, int alen) {
  *bad = at;
  snprintf(why, whylen, fmt, alen, a);
  return -1;
}

int sc_ykey_parse(const char *key, size_t len, sc_ykey_step *steps, size_t max, size_t *nsteps, size_t *bad,
                  char *why, size_t whylen) {
  size_t n = 0, p = 0;
  *nsteps = 0;
  while (1) {
    /* a mapping key: up to '.', '[' or the end */
    size_t q = p;
    while (q < len && key[q] != '.' && key[q] != '[' && key[q] != ']') q++;
    if (q == p)
      return ykey_fail(bad, p, why, whylen, "empty key in '%.*s' (a key is names joined by '.', each with any list "
                       "indices [i] after it)", key, (int)len);
    if (q < len && key[q] == ']') return ykey_fail(bad, q, why, whylen, "']' without '[' in '%.*s'", key, (int)len);
    if (q - p >= 200) return ykey_fail(bad, p, why, whylen, "over-long key in '%.*s'", key, (int)len);
    if (n == max) return ykey_fail(bad, p, why, whylen, "too many parts in '%.*s'", key, (int)len);
    steps[n++] = (sc_ykey_step){p, q - p, -1};
    p = q;
    while (p < len && key[p] == '[') {
      size_t e = p + 1;
      while (e < len && key[e] != ']') e++;
      const char *in = key + p + 1;
      const int il = (int)(e - p - 1);
      if (e == len) return ykey_fail(bad, p, why, whylen, "'[' without ']' in '%.*s'", key, (int)len);
      if (il == 0)
        return ykey_fail(bad, p, why, whylen, "empty index '[]': give the element's position, counted from 0", in, 0);
      if (in[0] == '-')
        return ykey_fail(bad, p, why, whylen, "negative index [%.*s]: list elements are counted from 0", in, il);
      for (int k = 0; k < il; k++)
        if (in[k] < '0' || in[k] > '9')
          return ykey_fail(bad, p, why, whylen,
                           "index [%.*s] is not a whole number: list elements are named by their position, counted "
                           "from 0",
                           in, il);
      if (il > 9) return ykey_fail(bad, p, why, whylen, "index [%.*s] is too large", in, il);
      if (n == max) return ykey_fail(bad, p, why, whylen, "too many parts in '%.*s'", key, (int)len);
      steps[n++] = (sc_ykey_step){p, e + 1 - p, strtol(in, NULL, 10)};
      p = e + 1;
    }
    if (p == len) break;
    if (key[p] != '.')
      return ykey_fail(bad, p, why, whylen, "'%.*s' is not a key: after an index ']' comes '.', '[' or the end",
                       key, (int)len);
    p++;
  }
  *nsteps = n;
  return 0;
}

sc_ynode *sc_ynode_step(const sc_ynode *node, const char *key, const sc_ykey_step *step, const sc_ykey_step *prev,
                        char *why, size_t whylen) {
  /* the node's own name: the previous step's key with its indices ("events[1]") */
  const size_t name_end = prev ? prev->off + prev->len : 0;
  size_t name_off = name_end;
  while (name_off > 0 && key[name_off - 1] != '.') name_off--;
  const int nl = (int)(name_end - name_off);
  const char *name = key + name_off;
  if (step->index < 0) {
    char k[256];
    if (step->len >= sizeof k) return NULL; /* sc_ykey_parse refuses it */
    memcpy(k, key + step->off, step->len);
    k[step->len] = 0;
    if (node->kind != SC_YMAP) {
      if (why) snprintf(why, whylen, "'%.*s' is not a mapping", nl, name);
      return NULL;
    }
    sc_ynode *child = sc_ynode_get(node, k);
    if (!child && why) snprintf(why, whylen, "no key '%s'%s%.*s", k, nl ? " in " : "", nl, name);
    return child;
  }
  if (node->kind != SC_YSEQ) {
    if (why) snprintf(why, whylen, "'%.*s' is not a list (it has no element %.*s)", nl, name, (int)step->len, key + step->off);
    return NULL;
  }
  if ((size_t)step->index >= node->len) {
    if (why) {
      if (node->len == 0)
        snprintf(why, whylen, "index %ld is out of range: %.*s has no elements", step->index, (int)step->off, key);
      else
        snprintf(why, whylen, "index %ld is out of range: %.*s has %zu element%s (indices 0 to %zu)", step->index,
                 (int)step->off, key, node->len, node->len == 1 ? "" : "s", node->len - 1);
    }
    return NULL;
  }
  return node->items[step->index];
}

sc_ynode *sc_ynode_at(const sc_ynode *root, const char *key, const sc_ynode **deepest, char *why, size_t whylen) {
  sc_ykey_step steps[SC_YKEY_MAX_STEPS];
  size_t n, bad;
  char local[256];
  if (!why) why = local, whylen = sizeof local;
  if (deepest) *deepest = root;
  if (!*key || sc_ykey_parse(key, strlen(key), steps, SC_YKEY_MAX_STEPS, &n, &bad, why, whylen)) {
    if (!*key) snprintf(why, whylen, "empty key");
    return NULL;
  }
  const sc_ynode *node = root;
  for (size_t i = 0; i < n; i++) {
    const sc_ynode *next = sc_ynode_step(node, key, &steps[i], i ? &steps[i - 1] : NULL, why, whylen);
    if (!next) return NULL;
    node = next;
    if (deepest) *deepest = node;
  }
  return (sc_ynode *)node;
}

/* The tree is built from libyaml's event stream, not its document API, so
 * that a hostile file is refused as soon as it is: nesting deeper than
 * MAX_DEPTH, more than MAX_NODES nodes, an alias (whose expansion can grow
 * exponentially), or a second document. */
enum { MAX_DEPTH = 64, MAX_NODES = 1000000 };

typedef struct builder {
  const char *origin;
  char *err;
  size_t errlen;
  sc_ynode *stack[MAX_DEPTH + 1];
  int depth;
  char *pending_key; /* a mapping's key waiting for its value */
  int key_line, key_col;
  long nodes;
  sc_ynode *root;
} builder;

static int fail_at(builder *b, const yaml_mark_t *m, const char *msg) {
  snprintf(b->err, b->errlen, "%s:%zu:%zu: error: %s", b->origin, m->line + 1, m->column + 1, msg);
  return -1;
}

/* Attaches a finished or opened node to its parent (or makes it the root). */
static int attach(builder *b, sc_ynode *n, const yaml_mark_t *m) {
  if (++b->nodes > MAX_NODES) {
    sc_ynode_free(n);
    return fail_at(b, m, "more than 1000000 YAML nodes; a scene is far smaller");
  }
  if (b->depth == 0) {
    if (b->root) {
      sc_ynode_free(n);
      return fail_at(b, m, "more than one top-level node");
    }
    b->root = n;
    return 0;
  }
  sc_ynode *parent = b->stack[b->depth - 1];
  if (parent->kind == SC_YMAP) {
    if (!b->pending_key) {
      /* n is a key: only scalars are keys */
      if (n->kind != SC_YSCALAR) {
        sc_ynode_free(n);
        return fail_at(b, m, "a key must be a plain name");
      }
      if (sc_ynode_find(parent, n->text) >= 0) {
        char msg[300];
        snprintf(msg, sizeof msg, "duplicate key '%.*s'", sc_utf8_prefix(n->text, 200), n->text);
        sc_ynode_free(n);
        return fail_at(b, m, msg);
      }
      b->pending_key = n->text;
      n->text = NULL;
      b->key_line = n->line;
      b->key_col = n->col;
      sc_ynode_free(n);
      return 0;
    }
    const int rc = sc_ynode_put(parent, b->pending_key, n);
    free(b->pending_key);
    b->pending_key = NULL;
    if (rc) {
      sc_ynode_free(n);
      return fail_at(b, m, "out of memory");
    }
    parent->key_line[parent->len - 1] = b->key_line;
    parent->key_col[parent->len - 1] = b->key_col;
    return 0;
  }
  if (sc_ynode_put(parent, NULL, n)) {
    sc_ynode_free(n);
    return fail_at(b, m, "out of memory");
  }
  return 0;
}

sc_ynode *sc_ynode_parse(const char *text, size_t len, const char *origin, char *err, size_t errlen) {
  yaml_parser_t parser;
  if (!yaml_parser_initialize(&parser)) {
    snprintf(err, errlen, "%s: cannot initialise the YAML parser", origin);
    return NULL;
  }
  yaml_parser_set_input_string(&parser, (const unsigned char *)text, len);
  builder b = {.origin = origin, .err = err, .errlen = errlen};
  int documents = 0, done = 0, rc = 0;
  while (!done && !rc) {
    yaml_event_t ev;
    if (!yaml_parser_parse(&parser, &ev)) {
      const yaml_mark_t m = parser.problem_mark;
      snprintf(err, errlen, "%s:%zu:%zu: error: %s%s%s (YAML syntax)", origin, m.line + 1, m.column + 1,
               parser.context ? parser.context : "", parser.context ? " " : "",
               parser.problem ? parser.problem : "invalid YAML");
      rc = -1;
      break;
    }
    const yaml_mark_t *m = &ev.start_mark;
    const int line = (int)m->line + 1, col = (int)m->column + 1;
    switch (ev.type) {
      case YAML_STREAM_END_EVENT: done = 1; break;
      case YAML_DOCUMENT_START_EVENT:
        if (++documents > 1) rc = fail_at(&b, m, "a scene file holds one YAML document (found a second '---')");
        break;
      case YAML_ALIAS_EVENT: rc = fail_at(&b, m, "anchors and aliases (*name) are not allowed in a scene"); break;
      case YAML_SCALAR_EVENT: {
        sc_ynode *n = sc_ynode_new_scalar((const char *)ev.data.scalar.value, origin, line, col);
        if (!n) rc = fail_at(&b, m, "out of memory");
        else {
          n->quoted = ev.data.scalar.style != YAML_PLAIN_SCALAR_STYLE;
          rc = attach(&b, n, m);
        }
        break;
      }
      case YAML_SEQUENCE_START_EVENT:
      case YAML_MAPPING_START_EVENT: {
        if (b.depth >= MAX_DEPTH) {
          rc = fail_at(&b, m, "nesting deeper than 64 levels");
          break;
        }
        sc_ynode *n = sc_ynode_new_container(ev.type == YAML_MAPPING_START_EVENT ? SC_YMAP : SC_YSEQ, origin, line, col);
        if (!n) {
          rc = fail_at(&b, m, "out of memory");
          break;
        }
        if (b.depth > 0 && b.stack[b.depth - 1]->kind == SC_YMAP && !b.pending_key) {
          sc_ynode_free(n);
          rc = fail_at(&b, m, "a key must be a plain name");
          break;
        }
        rc = attach(&b, n, m);
        if (!rc) b.stack[b.depth++] = n;
        break;
      }
      case YAML_SEQUENCE_END_EVENT:
      case YAML_MAPPING_END_EVENT: b.depth--; break;
      default: break;
    }
    yaml_event_delete(&ev);
  }
  yaml_parser_delete(&parser);
  free(b.pending_key);
  if (!rc && !b.root) {
    snprintf(err, errlen, "%s:1:1: error: the file is empty (expected a mapping of scene keys)", origin);
    rc = -1;
  }
  if (rc) {
    sc_ynode_free(b.root);
    return NULL;
  }
  return b.root;
}

sc_ynode *sc_ynode_clone(const sc_ynode *node, const char *origin) {
  sc_ynode *c = node->kind == SC_YSCALAR ? sc_ynode_new_scalar(node->text, origin, node->line, node->col)
                                         : sc_ynode_new_container(node->kind, origin, node->line, node->col);
  if (!c) return NULL;
  c->quoted = node->quoted;
  for (size_t i = 0; i < node->len; i++) {
    sc_ynode *child = sc_ynode_clone(node->items[i], origin);
    if (!child || sc_ynode_put(c, node->kind == SC_YMAP ? node->keys[i] : NULL, child)) {
      sc_ynode_free(child);
      sc_ynode_free(c);
      return NULL;
    }
    if (node->kind == SC_YMAP) {
      c->key_line[i] = node->key_line[i];
      c->key_col[i] = node->key_col[i];
    }
  }
  return c;
}

/* ---- emitter ---- */

static int emit_scalar(yaml_emitter_t *e, const char *text, int quoted) {
  yaml_event_t ev;
  if (!yaml_scalar_event_initialize(&ev, NULL, NULL, (yaml_char_t *)text, (int)strlen(text),
                                    !quoted, 1,
                                    quoted ? YAML_DOUBLE_QUOTED_SCALAR_STYLE : YAML_ANY_SCALAR_STYLE))
    return -1;
  return yaml_emitter_emit(e, &ev) ? 0 : -1;
}

static int emit_node(yaml_emitter_t *e, const sc_ynode *n) {
  yaml_event_t ev;
  if (n->kind == SC_YSCALAR) return emit_scalar(e, n->text, n->quoted);
  /* Sequences of scalars read best in flow style: [1, 1.2, 1.4]. */
  int flow = 0;
  if (n->kind == SC_YSEQ) {
    flow = 1;
    for (size_t i = 0; i < n->len; i++)
      if (n->items[i]->kind == SC_YMAP) flow = 0;
    if (!yaml_sequence_start_event_initialize(&ev, NULL, NULL, 1,
                                              flow ? YAML_FLOW_SEQUENCE_STYLE : YAML_BLOCK_SEQUENCE_STYLE) ||
        !yaml_emitter_emit(e, &ev))
      return -1;
    for (size_t i = 0; i < n->len; i++)
      if (emit_node(e, n->items[i])) return -1;
    if (!yaml_sequence_end_event_initialize(&ev) || !yaml_emitter_emit(e, &ev)) return -1;
    return 0;
  }
  if (!yaml_mapping_start_event_initialize(&ev, NULL, NULL, 1, YAML_BLOCK_MAPPING_STYLE) ||
      !yaml_emitter_emit(e, &ev))
    return -1;
  for (size_t i = 0; i < n->len; i++)
    if (emit_scalar(e, n->keys[i], 0) || emit_node(e, n->items[i])) return -1;
  if (!yaml_mapping_end_event_initialize(&ev) || !yaml_emitter_emit(e, &ev)) return -1;
  return 0;
}

int sc_ynode_emit(const sc_ynode *root, const char *path, char *err, size_t errlen) {
  FILE *f = fopen(path, "wb");
  if (!f) {
    snprintf(err, errlen, "%s: cannot write", path);
    return -1;
  }
  yaml_emitter_t e;
  yaml_event_t ev;
  int rc = -1;
  err[0] = 0;
  if (!yaml_emitter_initialize(&e)) goto done_file;
  yaml_emitter_set_output_file(&e, f);
  yaml_emitter_set_unicode(&e, 1);
  if (!yaml_stream_start_event_initialize(&ev, YAML_UTF8_ENCODING) || !yaml_emitter_emit(&e, &ev)) goto done;
  if (!yaml_document_start_event_initialize(&ev, NULL, NULL, NULL, 1) || !yaml_emitter_emit(&e, &ev)) goto done;
  if (emit_node(&e, root)) goto done;
  if (!yaml_document_end_event_initialize(&ev, 1) || !yaml_emitter_emit(&e, &ev)) goto done;
  if (!yaml_stream_end_event_initialize(&ev) || !yaml_emitter_emit(&e, &ev)) goto done;
  rc = 0;
done:
  if (rc && e.problem) snprintf(err, errlen, "%s: cannot write the resolved scene: %s", path, e.problem);
  yaml_emitter_delete(&e);
done_file:
  if (fclose(f) != 0) rc = -1;
  if (rc && !err[0]) snprintf(err, errlen, "%s: cannot write the resolved scene", path);
  return rc;
}

/* ---- flow text ---- */

static void flow_put(char *buf, size_t len, size_t *k, const char *s) {
  for (; *s; s++, (*k)++)
    if (*k + 1 < len) buf[*k] = *s;
  if (len) buf[*k + 1 < len ? *k : len - 1] = 0;
}

static void flow_node(const sc_ynode *n, char *buf, size_t len, size_t *k) {
  if (n->kind == SC_YSCALAR) {
    if (n->quoted) flow_put(buf, len, k, "'");
    flow_put(buf, len, k, n->text);
    if (n->quoted) flow_put(buf, len, k, "'");
    return;
  }
  flow_put(buf, len, k, n->kind == SC_YSEQ ? "[" : "{");
  for (size_t i = 0; i < n->len; i++) {
    if (i) flow_put(buf, len, k, ", ");
    if (n->kind == SC_YMAP) {
      flow_put(buf, len, k, n->keys[i]);
      flow_put(buf, len, k, ": ");
    }
    flow_node(n->items[i], buf, len, k);
  }
  flow_put(buf, len, k, n->kind == SC_YSEQ ? "]" : "}");
}

size_t sc_ynode_flow(const sc_ynode *node, char *buf, size_t len) {
  size_t k = 0;
  if (len) buf[0] = 0;
  flow_node(node, buf, len, &k);
  return k;
}
