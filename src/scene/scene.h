/* A scene: the YAML tree it was read from (every node with its file:line:col)
 * and the run description validated from it (config/config.h). Only
 * src/scene/ reads YAML; the layers below take the sc_config alone. The
 * key table is in keys.c, its generic checks in check.c, and one reader per
 * section of docs/scenes.md in read_*.c. */
#ifndef SC_SCENE_H
#define SC_SCENE_H

#include "config/config.h"
#include "physics/expr.h"
#include "segcrush/segcrush.h"
#include "ynode.h"

struct sc_scene {
  sc_ynode *tree;  /* resolved: defaults and --set applied */
  char **origins;  /* strings the tree's nodes point at */
  size_t norigins;
  double *sizes;
  int *event_parents;      /* storage behind cfg.events */
  double *event_fractions;
  double *trigger_sigma;
  sc_velocity_table vtable;
  /* the constants every expression may use: pi, e, then the scene's own (names in the tree) */
  int nconst;
  const char **cnames;
  double *cvalues;
  sc_expr **exprs; /* every expression compiled for this scene */
  int nexprs;
  sc_config cfg;
};

const sc_config *sc_scene_config(const sc_scene *scene);

/* A new scene: the resolved tree of base with further --set overrides. */
sc_status sc_scene_reload(const sc_scene *base, const char *const *sets, size_t nsets, sc_scene **out, char *err,
                          size_t errlen);

/* An override given as a YAML node (a sweep member's value): applied like
 * --set key=value, with the value's own marks, so that errors point at
 * where it was written; key_line:key_col is the mark of the key itself. */
typedef struct sc_scene_override {
  const char *key; /* dotted */
  const sc_ynode *value;
  int key_line, key_col;
} sc_scene_override;

/* sc_scene_load with further overrides applied after the --set ones. */
sc_status sc_scene_load_with(const char *path, const char *const *sets, size_t nsets, const sc_scene_override *ov,
                             size_t nov, sc_scene **out, char *err, size_t errlen);
/* The same from a scene file's text, read by sc_scene_read_text (origin: the
 * file's path, which files named in the scene are relative to). */
sc_status sc_scene_load_text_with(const char *text, size_t len, const char *origin, const char *const *sets,
                                  size_t nsets, const sc_scene_override *ov, size_t nov, sc_scene **out, char *err,
                                  size_t errlen);
/* A scene file's text (a regular file of at most 16 MiB), NUL-terminated;
 * the caller frees it. SC_ERR_SCENE with the reason. */
sc_status sc_scene_read_text(const char *path, char **text, size_t *len, char *err, size_t errlen);

/* a is a whole multiple (>= 1) of b, forgiving rounding. */
int sc_is_multiple(double a, double b);
/* Sets solver.dt to a number chosen after loading (solver.dt: auto; see
 * auto_dt.h), in the tree (so scene.resolved.yaml records it) and the run
 * description. SC_OK, or SC_ERR_RUN when memory runs out. */
sc_status sc_scene_set_dt(sc_scene *scene, double dt, char *err, size_t errlen);

/* A scene error found after loading (e.g. by the run's pre-flight checks),
 * at the mark of the dotted key path. Returns SC_ERR_SCENE. */
sc_status sc_scene_error_at(const sc_scene *scene, const char *path, char *err, size_t errlen, const char *fmt, ...)
    __attribute__((format(printf, 5, 6)));

#endif
