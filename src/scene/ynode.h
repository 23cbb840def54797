/* A YAML document as a small tree whose every node remembers where it came
 * from (file, line, column), so that scene errors read like compiler errors
 * (style.md: libyaml's "problem with its mark"). Parsing is libyaml's; this
 * file only keeps what the scene checker needs. */
#ifndef SC_YNODE_H
#define SC_YNODE_H

#include <stddef.h>

typedef enum { SC_YSCALAR, SC_YSEQ, SC_YMAP } sc_ykind;

typedef struct sc_ynode {
  sc_ykind kind;
  const char *origin; /* file name or "--set key"; owned by the scene */
  int line, col;      /* 1-based */
  char *text;         /* scalars */
  int quoted;         /* scalar written in quotes: a string, never a number */
  size_t len, cap;    /* sequences and mappings */
  struct sc_ynode **items;
  char **keys;        /* mappings: keys[i] names items[i] */
  int *key_line, *key_col;
} sc_ynode;

/* Parses text into a tree. On a syntax error returns NULL and writes
 * "origin:line:col: error: ..." into err. */
sc_ynode *sc_ynode_parse(const char *text, size_t len, const char *origin,
                         char *err, size_t errlen);
void sc_ynode_free(sc_ynode *node);

sc_ynode *sc_ynode_new_scalar(const char *text, const char *origin, int line, int col);
sc_ynode *sc_ynode_new_container(sc_ykind kind, const char *origin, int line, int col);
/* Appends (seq: key NULL) or replaces (map, existing key) a child; takes
 * ownership of child. Returns 0 or -1 on memory failure. */
int sc_ynode_put(sc_ynode *parent, const char *key, sc_ynode *child);
sc_ynode *sc_ynode_get(const sc_ynode *map, const char *key);
/* Removes key (and its subtree) from map, if there. */
void sc_ynode_remove(sc_ynode *map, const char *key);
/* Index of key in map, or -1. */
long sc_ynode_find(const sc_ynode *map, const char *key);

/* A deep copy whose nodes all name `origin` (which the caller keeps alive). */
sc_ynode *sc_ynode_clone(const sc_ynode *node, const char *origin);

/* The node as one line of flow YAML ("[1, 1.5]", "{C: 2, D: 0.1}") into buf
 * (truncated to len); returns the length the whole text needs. */
size_t sc_ynode_flow(const sc_ynode *node, char *buf, size_t len);

/* Writes the tree as block YAML through libyaml's emitter. Returns 0 on success. */
int sc_ynode_emit(const sc_ynode *root, const char *path, char *err, size_t errlen);

#endif
