/* A sweep file: a base scene and how its members differ from it
 * (style.md "Anchors for studies": the member description, independent of
 * how the members are run, which is src/sweep/).
 *
 *   name: thesis_batch
 *   scene: base.yaml                 # relative to the sweep file
 *   vary: {params.D: [0.1, 0.2], params.P0: [0.1, 0.5]}
 *   combine: grid                    # grid (default) | zip
 *   labels: {params.D: [low, high]}  # optional: names for the values
 *   members: [{name: slow, set: {params.C: 4}}]
 *   plot: {species: large, rows: params.D, columns: params.P0,
 *          y: dust_base, x: params.P0, series: params.D}
 *
 * Every member's scene is loaded and validated here, before anything runs:
 * values are applied like --set key=value, with errors at the sweep file's
 * line:col. Only src/scene/ reads YAML; the runner gets plain values.
 * A member's scene is built, checked and freed one at a time: what is kept
 * per member is its name, directory and values (sweep.csv's columns), and
 * sc_sweep_member_scene builds the scene again when the member runs, from
 * the base scene's text read once here (so 10,000 members do not hold
 * 10,000 scenes in the sweep's process and every MPI rank). */
#ifndef SC_SCENE_SWEEP_H
#define SC_SCENE_SWEEP_H

#include "scene.h"

typedef struct sc_sweep_member {
  char *name;     /* also the member scene's name */
  char *dir;      /* its directory DIR/members/NAME (the scene's output.dir) */
  char **values;  /* nkeys: each varied key's value in the resolved scene, as flow YAML */
  char **labels;  /* nkeys: the label of the value (labels: or the value itself) */
} sc_sweep_member;

typedef struct sc_sweep {
  char *name;
  char *path;      /* the sweep file */
  char *text;      /* its text */
  char *out_dir;   /* DIR (--out, or out/NAME) */
  char **keys;     /* the varied keys (vary, then members' set keys), dotted */
  size_t nkeys;
  sc_sweep_member *members;
  size_t nmembers;
  /* pictures: the species of the small multiples and the keys of their rows
   * and columns (indices into keys, -1 when not given) */
  char *plot_species;
  int plot_rows, plot_cols;
  /* an outcome against a varied key: plot.y (an observable's name or
   * segregation_distance; NULL: no such picture) over key plot_x, a line
   * per value of key plot_series (-1: one line) */
  char *plot_y;
  int plot_x, plot_series;
  struct sc_sweep_source *source; /* what the member scenes are built from (read_sweep.c) */
} sc_sweep;

/* Reads the sweep file, applies sets (--set on the command line) to the base
 * scene and every member's values on top, and validates every member scene;
 * then hands each to prepare (may be NULL), which runs the pre-flight checks
 * and may replace the scene (solver.dt: auto resolved). out_dir NULL:
 * out/NAME. SC_ERR_SCENE with "file:line:col: error: ..." on any fault;
 * nothing is written. */
typedef sc_status (*sc_sweep_check_fn)(sc_scene **scene, char *err, size_t errlen);
sc_status sc_sweep_load(const char *path, const char *const *sets, size_t nsets, const char *out_dir,
                        sc_sweep_check_fn check, sc_sweep **out, char *err, size_t errlen);
void sc_sweep_free(sc_sweep **sweep);
/* Member i's scene as sc_sweep_load validated it (and handed it to prepare);
 * the caller frees it. An error only when a file the scene names changed
 * since (SC_ERR_SCENE, with its message). */
sc_status sc_sweep_member_scene(const sc_sweep *sweep, size_t i, sc_scene **out, char *err, size_t errlen);

#endif
