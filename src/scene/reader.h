/* What the files of src/scene/ share, and nothing outside it sees: the key
 * table's entry type (keys.c), errors at a node's mark and the generic type,
 * range and default pass over the table (check.c), files named in a scene
 * (scene.c), and the section readers (read_*.c), each turning its part of
 * the checked tree into its part of the sc_config.
 *
 * Every function here that can fail writes "file:line:col: error: ..." into
 * the context and returns SC_ERR_SCENE. */
#ifndef SC_SCENE_READER_H
#define SC_SCENE_READER_H

#include <math.h> /* HUGE_VAL */
#include <stddef.h>

#include "csvgrid.h"
#include "scene.h"

/* ---- the key table (keys.c) ---- */

typedef enum { K_STR, K_NUM, K_INT, K_ENUM, K_NUMLIST, K_STRLIST, K_MATRIX, K_MAP, K_MAPLIST, K_NUM_OR_LIST, K_NUM_OR_AUTO, K_EXPR, K_NUM_OR_EXPR } key_type;

/* FREE_KEYS: a mapping whose keys are the user's own names, each a finite number (constants) */
enum { REQUIRED = 1, AUTOCREATE = 2, LO_OPEN = 4, HI_OPEN = 8, FREE_KEYS = 16 };

typedef struct {
  const char *path; /* dotted; "[]" marks the items of a list of maps */
  key_type type;
  int flags;
  const char *defval; /* default as YAML text, NULL for none */
  double lo, hi;      /* range for numbers and list entries */
  const char *choices;
  const char *help;
} key_spec;

#define NOLO (-HUGE_VAL)
#define NOHI (HUGE_VAL)

/* Every key, sections before their keys, in the order docs/scenes.md lists them. */
const key_spec *sc_scene_keys(size_t *count);
/* The key named key directly inside the section parent ("" for the top level), or NULL. */
const key_spec *sc_scene_find_key(const char *parent, const char *key);
/* "a, b, c": the keys allowed directly inside parent. */
void sc_scene_allowed_keys(const char *parent, char *buf, size_t len);

/* ---- errors and the generic checks (check.c) ---- */

typedef struct {
  char *err;
  size_t errlen;
  /* where an error at a node the user did not write (a default or a derived
   * value, which sits at no place in a file) is reported: the scene's root */
  const sc_ynode *fallback;
} sc_read_ctx;

sc_status sc_scene_failf(sc_read_ctx *c, const char *origin, int line, int col, const char *fmt, ...)
    __attribute__((format(printf, 5, 6)));
#define FAIL_AT(c, node, ...) sc_scene_failf((c), (node)->origin, (node)->line, (node)->col, __VA_ARGS__)

/* A plain (unquoted) finite decimal number; a whole number. 0, or -1. */
int sc_scene_parse_double(const sc_ynode *n, double *out);
int sc_scene_parse_long(const sc_ynode *n, long *out);

/* The shortest decimal text that reads back as v, for messages. */
typedef struct {
  char s[32];
} sc_numtext;
sc_numtext sc_nt(double v);
/* "> 0 and <= 1": a key's range in words. */
void sc_scene_range_text(const key_spec *k, char *buf, size_t len);

/* Checks every key of map (the section path) against the table, then adds
 * the defaults of keys left out and refuses missing required ones. */
sc_status sc_scene_check_map(sc_read_ctx *c, sc_ynode *map, const char *path);

/* Bytes a run needs per cell with n species and the named method (heun, erk,
 * imex, bdf), from the measured figures; the machine's physical memory (-1: unknown). */
double sc_memory_per_cell(int n, const char *method);
double sc_physical_memory(void);

/* The number at map.key (already checked), 0 when absent. */
double sc_scene_num(const sc_ynode *map, const char *key);
/* n volume fractions summing to 1 (what names the list in messages). */
sc_status sc_scene_read_phi(sc_read_ctx *c, const sc_ynode *list, int n, const char *what, double *out);
/* An n x n matrix (a list of n rows of n numbers, already type-checked) into out, row-major. */
sc_status sc_scene_read_square(sc_read_ctx *c, const sc_ynode *m, const char *key, int n, double *out);

/* ---- files named in a scene (scene.c) ---- */

/* Keeps o (malloc'd) alive as long as the scene; 0 or -1. */
int sc_scene_push_origin(sc_scene *s, char *o);
/* map.key names a file relative to the scene; *out its absolute path, which replaces it in the tree. */
sc_status sc_scene_resolve_file(sc_read_ctx *c, sc_scene *s, sc_ynode *map, const char *key, const char **out);
/* sc_csvgrid_read, a failure of the file as a whole reported at mark, the key that names it. */
sc_status sc_scene_read_csv(sc_read_ctx *c, const sc_ynode *mark, const char *key, const char *path, sc_csvgrid *g);

/* ---- expressions (read_expr.c) ---- */

/* the predefined constants pi and e (the scene's and the named families') */
#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif
#ifndef M_E
#define M_E 2.7182818284590452354
#endif

/* The node at map.key (a scalar), compiled in the variables vars with the
 * scene's constants; the scene keeps it. Errors at the character of the
 * string where the expression goes wrong (file:line:col), an unknown name
 * with the allowed ones, a constant named like one of the variables at the
 * constant. */
sc_status sc_scene_expr(sc_read_ctx *c, sc_scene *s, const sc_ynode *node, const char *key, int nvars,
                        const char *const *vars, sc_expr **out);
/* The same for a law the scene names (a family): text made here, in its own
 * constants (the family's parameters, pi and e) alone; errors at mark. */
sc_status sc_scene_family_expr(sc_read_ctx *c, sc_scene *s, const sc_ynode *mark, const char *text, int nvars,
                               const char *const *vars, int nconst, const char *const *cnames, const double *cvalues,
                               sc_expr **out);

/* ---- the section readers, in the order a scene is read (scene.c calls them) ---- */

/* constants (read_expr.c): pi, e and the scene's own. */
sc_status sc_read_constants(sc_read_ctx *c, sc_scene *s);
/* The expression laws that need the whole scene (read_expr.c): params.D
 * sampled over the grid, the times, the velocity's shear rates and the
 * mean sizes the species can make. */
sc_status sc_check_laws(sc_read_ctx *c, sc_scene *s);

/* species (read_species.c): sizes, names, and B from law or given; *bsource
 * is the node that gave B, where |B| refusals point. */
sc_status sc_read_species(sc_read_ctx *c, sc_scene *s, const sc_ynode **bsource);
/* flux.pressure, then params or physical (eq. 2.25), then the rest of flux (read_flux_params.c). */
sc_status sc_read_flux_params(sc_read_ctx *c, sc_scene *s);
/* grid (read_grid_initial.c). */
sc_status sc_read_grid(sc_read_ctx *c, sc_scene *s);
/* velocity and its table (read_velocity.c), then the shear-rate factor and
 * the |B| bound of model.md section 3 (bsource as from sc_read_species). */
sc_status sc_read_velocity(sc_read_ctx *c, sc_scene *s, const sc_ynode *bsource);
/* initial: phi, layers or field, and patches (read_grid_initial.c). */
sc_status sc_read_initial(sc_read_ctx *c, sc_scene *s);
/* solver and time (read_solver_time.c). */
sc_status sc_read_solver_time(sc_read_ctx *c, sc_scene *s);
/* output (read_output.c). */
sc_status sc_read_output(sc_read_ctx *c, sc_scene *s);
/* breakage: fragments, scheduled and triggered events, rates (read_breakage.c). */
sc_status sc_read_breakage(sc_read_ctx *c, sc_scene *s);
/* observe: (read_observe.c), after breakage (a trigger observable names one). */
sc_status sc_read_observe(sc_read_ctx *c, sc_scene *s);
/* A species by name or 1-based index; -1 when there is none. */
int sc_species_index(const sc_config *cfg, const char *text);

#endif
