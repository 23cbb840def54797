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

/* Replaces item i (< len) of a sequence by child, which it takes. */
void sc_ynode_set_item(sc_ynode *seq, size_t i, sc_ynode *child);

/* ---- dotted keys ----
 * One reading of a key for every place that names a node by one (--set, a
 * sweep's vary and members' set, the marks of run-time errors, a sweep's
 * columns): mapping keys joined by '.', each followed by any number of list
 * indices counted from 0, as in breakage.events[1].strength.sigma_ref or
 * initial.layers[0].phi[2]. */
typedef struct sc_ykey_step {
  size_t off, len; /* the step's text in the key: a mapping key, or "[i]" */
  long index;      /* -1: a mapping key; else the list index */
} sc_ykey_step;
enum { SC_YKEY_MAX_STEPS = 64 };

/* Splits key (len bytes) into at most max steps. 0, or -1 with *bad the
 * offset of the fault in key and why saying what is wrong and allowed. */
int sc_ykey_parse(const char *key, size_t len, sc_ykey_step *steps, size_t max, size_t *nsteps, size_t *bad,
                  char *why, size_t whylen);

/* One step from node: the child it names, or NULL with why ("'C' is not a
 * mapping", "index 5 is out of range: breakage.events has 2 elements
 * (indices 0 to 1)", "no key 'x'"). key is the whole key the step is of. */
sc_ynode *sc_ynode_step(const sc_ynode *node, const char *key, const sc_ykey_step *step, const sc_ykey_step *prev,
                        char *why, size_t whylen);

/* Follows key from root as far as it goes: the node the whole key names,
 * or NULL, with *deepest (may be NULL) the last node reached (root when
 * none) and why (may be NULL) the reason it stopped. A malformed key names
 * nothing. */
sc_ynode *sc_ynode_at(const sc_ynode *root, const char *key, const sc_ynode **deepest, char *why, size_t whylen);

/* A deep copy whose nodes all name `origin` (which the caller keeps alive). */
sc_ynode *sc_ynode_clone(const sc_ynode *node, const char *origin);

/* The node as one line of flow YAML ("[1, 1.5]", "{C: 2, D: 0.1}") into buf
 * (truncated to len); returns the length the whole text needs. */
size_t sc_ynode_flow(const sc_ynode *node, char *buf, size_t len);

/* Writes the tree as block YAML through libyaml's emitter. Returns 0 on success. */
int sc_ynode_emit(const sc_ynode *root, const char *path, char *err, size_t errlen);

#endif
