/* YAML -> tree with marks, and tree -> YAML, both through libyaml. */
#include "ynode.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <yaml.h>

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

/* Converts libyaml's document graph into our tree; depth-limited so that a
 * hostile file cannot exhaust the stack. */
static sc_ynode *convert(yaml_document_t *doc, yaml_node_t *yn, const char *origin,
                         int depth, char *err, size_t errlen) {
  const int line = (int)yn->start_mark.line + 1, col = (int)yn->start_mark.column + 1;
  if (depth > 64) {
    snprintf(err, errlen, "%s:%d:%d: error: nesting deeper than 64 levels", origin, line, col);
    return NULL;
  }
  if (yn->type == YAML_SCALAR_NODE) {
    sc_ynode *n = sc_ynode_new_scalar((const char *)yn->data.scalar.value, origin, line, col);
    if (!n) {
      snprintf(err, errlen, "%s: out of memory", origin);
      return NULL;
    }
    n->quoted = yn->data.scalar.style != YAML_PLAIN_SCALAR_STYLE;
    return n;
  }
  if (yn->type == YAML_SEQUENCE_NODE) {
    sc_ynode *n = sc_ynode_new_container(SC_YSEQ, origin, line, col);
    if (!n) goto oom;
    for (yaml_node_item_t *it = yn->data.sequence.items.start; it < yn->data.sequence.items.top; it++) {
      sc_ynode *c = convert(doc, yaml_document_get_node(doc, *it), origin, depth + 1, err, errlen);
      if (!c || sc_ynode_put(n, NULL, c)) {
        sc_ynode_free(c);
        sc_ynode_free(n);
        return NULL;
      }
    }
    return n;
  }
  if (yn->type == YAML_MAPPING_NODE) {
    sc_ynode *n = sc_ynode_new_container(SC_YMAP, origin, line, col);
    if (!n) goto oom;
    for (yaml_node_pair_t *p = yn->data.mapping.pairs.start; p < yn->data.mapping.pairs.top; p++) {
      yaml_node_t *k = yaml_document_get_node(doc, p->key);
      const int kl = (int)k->start_mark.line + 1, kc = (int)k->start_mark.column + 1;
      if (k->type != YAML_SCALAR_NODE) {
        snprintf(err, errlen, "%s:%d:%d: error: a key must be a plain name", origin, kl, kc);
        sc_ynode_free(n);
        return NULL;
      }
      const char *key = (const char *)k->data.scalar.value;
      if (sc_ynode_find(n, key) >= 0) {
        snprintf(err, errlen, "%s:%d:%d: error: duplicate key '%s'", origin, kl, kc, key);
        sc_ynode_free(n);
        return NULL;
      }
      sc_ynode *c = convert(doc, yaml_document_get_node(doc, p->value), origin, depth + 1, err, errlen);
      if (!c || sc_ynode_put(n, key, c)) {
        sc_ynode_free(c);
        sc_ynode_free(n);
        return NULL;
      }
      n->key_line[n->len - 1] = kl;
      n->key_col[n->len - 1] = kc;
    }
    return n;
  }
  snprintf(err, errlen, "%s:%d:%d: error: empty node", origin, line, col);
  return NULL;
oom:
  snprintf(err, errlen, "%s: out of memory", origin);
  return NULL;
}

sc_ynode *sc_ynode_parse(const char *text, size_t len, const char *origin, char *err,
                         size_t errlen) {
  yaml_parser_t parser;
  yaml_document_t doc;
  if (!yaml_parser_initialize(&parser)) {
    snprintf(err, errlen, "%s: cannot initialise the YAML parser", origin);
    return NULL;
  }
  yaml_parser_set_input_string(&parser, (const unsigned char *)text, len);
  if (!yaml_parser_load(&parser, &doc)) {
    const yaml_mark_t m = parser.problem_mark;
    if (parser.context)
      snprintf(err, errlen, "%s:%zu:%zu: error: %s %s (YAML syntax)", origin, m.line + 1,
               m.column + 1, parser.context, parser.problem ? parser.problem : "");
    else
      snprintf(err, errlen, "%s:%zu:%zu: error: %s (YAML syntax)", origin, m.line + 1,
               m.column + 1, parser.problem ? parser.problem : "invalid YAML");
    yaml_parser_delete(&parser);
    return NULL;
  }
  yaml_node_t *root = yaml_document_get_root_node(&doc);
  sc_ynode *tree = NULL;
  if (!root)
    snprintf(err, errlen, "%s:1:1: error: the file is empty (expected a mapping of scene keys)", origin);
  else
    tree = convert(&doc, root, origin, 0, err, errlen);
  yaml_document_delete(&doc);
  yaml_parser_delete(&parser);
  return tree;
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
