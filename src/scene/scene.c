/* Scene parsing and validation: the key table, type and range checks,
 * defaults, --set overrides and the cross-field checks of the model
 * (model.md sections 2, 3 and 5). Every error names file:line:col, the key,
 * what is wrong and what is allowed; nothing here writes files. */
#define _XOPEN_SOURCE 700 /* realpath */
#include "scene.h"

#include <ctype.h>
#include <errno.h>
#include <float.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "csvgrid.h"
#include "physics/asymmetric.h"
#include "physics/bmatrix.h"

typedef enum { K_STR, K_NUM, K_INT, K_ENUM, K_NUMLIST, K_STRLIST, K_MATRIX, K_MAP, K_MAPLIST, K_NUM_OR_LIST } key_type;

enum { REQUIRED = 1, AUTOCREATE = 2, LO_OPEN = 4, HI_OPEN = 8 };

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

static const key_spec schema[] = {
  {"name", K_STR, REQUIRED, NULL, 0, 0, NULL, "scene name (letters, digits, _ . + -)"},
  {"species", K_MAP, REQUIRED, NULL, 0, 0, NULL, "the grain-size classes"},
  {"species.sizes", K_NUMLIST, REQUIRED | LO_OPEN, NULL, 0, NOHI, NULL, "grain diameters d_nu > 0, any order, n >= 2"},
  {"species.names", K_STRLIST, 0, NULL, 0, 0, NULL, "n unique names (default s1..sn)"},
  {"species.law", K_MAP, 0, NULL, 0, 0, NULL, "cubic size-ratio law Bf(s) = alpha (s - s0)^2 (s - 1) (default; eq. 4.1)"},
  {"species.law.alpha", K_NUM, 0, "0.2", NOLO, NOHI, NULL, "law prefactor"},
  {"species.law.s0", K_NUM, 0, "4", 1, NOHI, NULL, "size ratio where segregation stops again (>= 1)"},
  {"species.B", K_MATRIX, 0, NULL, NOLO, NOHI, NULL, "explicit n x n antisymmetric segregation matrix (instead of law)"},
  {"flux", K_MAP, AUTOCREATE, NULL, 0, 0, NULL, "which flux terms"},
  {"flux.segregation", K_ENUM, 0, "pairwise", 0, 0, "pairwise|asymmetric",
   "segregation flux: pairwise (Thornton & Gray 2008), or asymmetric (Gajjar & Gray 2014, bi-disperse only)"},
  {"flux.kappa", K_NUM, HI_OPEN, "0", 0, 1, NULL, "asymmetric: kappa in [0, 1) (0: the symmetric flux)"},
  {"flux.A_kappa", K_NUM, LO_OPEN, NULL, 0, NOHI, NULL,
   "asymmetric: amplitude A_kappa (default: the one that makes the flux maximum that of the symmetric flux, 1/4 B/C)"},
  {"flux.shear_rate_B", K_MAP, 0, NULL, 0, 0, NULL, "shear-rate-dependent segregation, eq. 3.8: B = (B0 + sqrt|du/dz|) B_base at each face; needs a velocity"},
  {"flux.shear_rate_B.B0", K_NUM, REQUIRED, NULL, 0, NOHI, NULL, "background factor B0 >= 0"},
  {"flux.pressure", K_ENUM, 0, "total", 0, 0, "total|thesis|off", "pressure-diffusion form (model.md section 3)"},
  {"params", K_MAP, AUTOCREATE, NULL, 0, 0, NULL, "non-dimensional groups (eq. 2.25); or give physical instead"},
  {"params.C", K_NUM, LO_OPEN, "2", 0, NOHI, NULL, "inter-particle drag C > 0"},
  {"params.D", K_NUM, 0, "0", 0, NOHI, NULL, "diffusive remixing D >= 0"},
  {"params.P0", K_NUM, 0, "0", 0, NOHI, NULL, "confining pressure P0 >= 0"},
  {"physical", K_MAP, 0, NULL, 0, 0, NULL,
   "dimensional input instead of params: C = s c / (T g), D = d / (g s), P0 = stress / (rho g s) (eq. 2.25); "
   "the derived C, D, P0 are saved here in scene.resolved.yaml"},
  {"physical.s", K_NUM, REQUIRED | LO_OPEN, NULL, 0, NOHI, NULL, "layer height s [m]"},
  {"physical.T", K_NUM, REQUIRED | LO_OPEN, NULL, 0, NOHI, NULL, "shear period T [s] (the time scale)"},
  {"physical.c", K_NUM, REQUIRED | LO_OPEN, NULL, 0, NOHI, NULL, "inter-particle drag c [1/s]"},
  {"physical.d", K_NUM, 0, "0", 0, NOHI, NULL, "diffusivity d of eq. 2.25 (D = d / (g s))"},
  {"physical.rho", K_NUM, REQUIRED | LO_OPEN, NULL, 0, NOHI, NULL, "bulk density rho [kg/m^3]"},
  {"physical.stress", K_NUM, 0, "0", 0, NOHI, NULL, "confining normal stress on the top plate [Pa]"},
  {"physical.g", K_NUM, LO_OPEN, "9.81", 0, NOHI, NULL, "gravity g [m/s^2]"},
  {"physical.C", K_NUM, 0, NULL, NOLO, NOHI, NULL, "derived (written by segcrush); if given it must equal s c / (T g)"},
  {"physical.D", K_NUM, 0, NULL, NOLO, NOHI, NULL, "derived (written by segcrush); if given it must equal d / (g s)"},
  {"physical.P0", K_NUM, 0, NULL, NOLO, NOHI, NULL, "derived (written by segcrush); if given it must equal stress / (rho g s)"},
  {"grid", K_MAP, REQUIRED, NULL, 0, 0, NULL, "the cells: nz over the height, nx columns over the periodic length lx"},
  {"grid.nz", K_INT, REQUIRED, NULL, 3, 10000000, NULL, "cells over the height, 3 <= nz <= 1e7"},
  {"grid.nx", K_INT, 0, "1", 1, 1000000, NULL, "columns in x (1: a single column; > 1: 2D, periodic in x, transported by the velocity; without one the columns evolve apart)"},
  {"grid.lx", K_NUM, LO_OPEN, "1", 0, NOHI, NULL, "periodic length in x"},
  {"initial", K_MAP, REQUIRED, NULL, 0, 0, NULL, "initial volume fractions: phi, layers or field; patches on top of phi or layers"},
  {"initial.phi", K_NUMLIST, 0, NULL, 0, 1, NULL, "n fractions in [0,1] summing to 1, everywhere"},
  {"initial.layers", K_MAPLIST, 0, NULL, 0, 0, NULL, "bottom-up layers; a cell takes the first layer whose top is above its centre"},
  {"initial.layers[].top", K_NUM, REQUIRED | LO_OPEN, NULL, 0, 1, NULL, "layer top in (0, 1]"},
  {"initial.layers[].phi", K_NUMLIST, REQUIRED, NULL, 0, 1, NULL, "n fractions in [0,1] summing to 1"},
  {"initial.field", K_STR, 0, NULL, 0, 0, NULL,
   "CSV file (relative to the scene) with columns column, cell and one per species name (others, e.g. x and z, are ignored): phi of every cell (column 0..nx-1, cell 0..nz-1 from the base), each once"},
  {"initial.patches", K_MAPLIST, 0, NULL, 0, 0, NULL, "rectangles in x-z with their own phi, over phi or layers; a cell takes the last patch holding its centre"},
  {"initial.patches[].x", K_NUMLIST, REQUIRED, NULL, NOLO, NOHI, NULL, "[x0, x1], x0 < x1 (within [0, lx])"},
  {"initial.patches[].z", K_NUMLIST, REQUIRED, NULL, 0, 1, NULL, "[z0, z1], z0 < z1 (within [0, 1])"},
  {"initial.patches[].phi", K_NUMLIST, REQUIRED, NULL, 0, 1, NULL, "n fractions in [0,1] summing to 1"},
  {"time", K_MAP, REQUIRED, NULL, 0, 0, NULL, "simulated time"},
  {"time.t_end", K_NUM, REQUIRED | LO_OPEN, NULL, 0, NOHI, NULL, "end time > 0"},
  {"time.output_dt", K_NUM, LO_OPEN, NULL, 0, NOHI, NULL, "output interval (default solver.dt, or t_end/100 without dt)"},
  {"solver", K_MAP, AUTOCREATE, NULL, 0, 0, NULL, "time integration"},
  {"solver.method", K_ENUM, 0, "heun", 0, 0, "heun|erk|imex|bdf",
   "heun: fixed-step parity scheme; erk: adaptive explicit Runge-Kutta; imex: ARK with implicit diffusion (Newton + KLU); bdf: CVODE BDF (Newton + KLU)"},
  {"solver.dt", K_NUM, LO_OPEN, NULL, 0, NOHI, NULL, "heun: the fixed step (required); others: first step (default: estimated)"},
  {"solver.rtol", K_NUM, LO_OPEN, "1e-6", 0, 1, NULL, "relative tolerance (erk, imex, bdf)"},
  {"solver.atol", K_NUM, LO_OPEN, "1e-9", 0, 1, NULL, "absolute tolerance (erk, imex, bdf)"},
  {"solver.local_speed", K_ENUM, 0, "eigen", 0, 0, "eigen|gershgorin|field", "Kurganov-Tadmor local speed (model.md section 5 step 3)"},
  {"solver.erk_table", K_ENUM, 0, "dormand_prince", 0, 0, "heun_euler|bogacki_shampine|dormand_prince|verner", "erk Butcher table: orders 2, 3, 5, 6"},
  {"solver.imex_table", K_ENUM, 0, "ark324", 0, 0, "ark324|ark436|ark548", "imex ARK pair (Kennedy-Carpenter ARK3(2)4L[2]SA, ARK4(3)6L[2]SA, ARK5(4)8L[2]SA)"},
  {"solver.predictor", K_INT, 0, "0", 0, 3, NULL, "imex: ARKODE's implicit-stage predictor (0 trivial, 1 maximum order, 2 variable order, 3 cutoff)"},
  {"solver.bdf_max_order", K_INT, 0, "5", 1, 5, NULL, "bdf: highest BDF order"},
  {"solver.lsetup_frequency", K_INT, 0, "0", 0, 1000000, NULL,
   "imex, bdf: steps between Newton-matrix (I - gamma J) updates and KLU refactorisations (0: the method's default, imex 1, bdf 20)"},
  {"solver.phi_tol", K_NUM, 0, "1e-6", 0, 1, NULL, "stop when a fraction leaves [-phi_tol, 1 + phi_tol]"},
  {"solver.max_steps", K_INT, 0, "10000000", 1, 1e15, NULL, "erk, imex, bdf: most steps between two outputs"},
  {"velocity", K_MAP, AUTOCREATE, NULL, 0, 0, NULL,
   "the shear velocity u(z, t) (model.md section 4): x-transport on a 2D grid, shear-rate B, reversal events"},
  {"velocity.profile", K_ENUM, 0, "none", 0, 0, "none|plug|hyperbolic|cyclic|table",
   "none; plug u = U; hyperbolic u = U (tanh(beta/(pi z)) - 1)/(tanh(beta/pi) - 1); cyclic: the same with u_s(t) = U sin(pi t / T), beta(t) = 5 cos(2 pi t / T) + 5.5; table: from file"},
  {"velocity.file", K_STR, 0, NULL, 0, 0, NULL,
   "table: CSV relative to the scene; header t, z_1, ..., z_k (heights, increasing, in [0, 1]; u is held at its end values beyond them); each row a time (increasing) and u at those heights; bilinear"},
  {"velocity.periodic", K_ENUM, 0, "false", 0, 0, "false|true", "table: repeat the table in t with period t_last - t_first"},
  {"velocity.U", K_NUM, 0, "1", NOLO, NOHI, NULL, "velocity scale"},
  {"velocity.beta", K_NUM, LO_OPEN, "1.0816", 0, NOHI, NULL, "hyperbolic profile shape (steady)"},
  {"velocity.T", K_NUM, LO_OPEN, "1", 0, NOHI, NULL, "cyclic period"},
  {"breakage", K_MAP, 0, NULL, 0, 0, NULL, "crushing: volume moved from coarse classes to finer ones at scheduled times (model.md section 6)"},
  {"breakage.fragments", K_MAP, REQUIRED, NULL, 0, 0, NULL, "where broken volume goes: to one class, or a fragment matrix"},
  {"breakage.fragments.to", K_STR, 0, NULL, 0, 0, NULL, "the receiving class (name or 1-based index), finer than every parent"},
  {"breakage.fragments.matrix", K_MATRIX, 0, NULL, 0, 1, NULL, "b[receiver][parent]: each parent's column sums to 1, receivers finer than the parent"},
  {"breakage.events", K_MAPLIST, 0, NULL, 0, 0, NULL, "scheduled events; events at one time apply in the order listed"},
  {"breakage.events[].at", K_NUMLIST, 0, NULL, 0, NOHI, NULL, "event times in (0, t_end] (or every)"},
  {"breakage.events[].every", K_NUM, LO_OPEN, NULL, 0, NOHI, NULL, "period: events at from_time, from_time + every, ... up to until"},
  {"breakage.events[].from_time", K_NUM, LO_OPEN, NULL, 0, NOHI, NULL, "first time of a periodic event (default every)"},
  {"breakage.events[].until", K_NUM, LO_OPEN, NULL, 0, NOHI, NULL, "last time of a periodic event, inclusive (default t_end)"},
  {"breakage.events[].from", K_STRLIST, 0, NULL, 0, 0, NULL, "scheduled: parent classes by name or 1-based index"},
  {"breakage.events[].when", K_ENUM, 0, NULL, 0, 0, "load|reversal",
   "state-triggered: load, when the load per grain of a species first exceeds its strength; reversal, at each zero crossing of the top-plate velocity u_s(t)"},
  {"breakage.events[].species", K_STRLIST, 0, NULL, 0, 0, NULL, "when: load: the classes watched (and broken, where the load exceeds the strength)"},
  {"breakage.events[].strength", K_MAP, 0, NULL, 0, 0, NULL, "when: load: sigma_nu = sigma_ref (d_nu/d_ref)^(-3/weibull_m)"},
  {"breakage.events[].strength.sigma_ref", K_NUM, REQUIRED | LO_OPEN, NULL, 0, NOHI, NULL, "strength of the reference size"},
  {"breakage.events[].strength.d_ref", K_NUM, LO_OPEN, "1", 0, NOHI, NULL, "reference size"},
  {"breakage.events[].strength.weibull_m", K_NUM, LO_OPEN, "3", 0, NOHI, NULL, "Weibull modulus m"},
  {"breakage.events[].fraction", K_NUM_OR_LIST, REQUIRED | HI_OPEN, NULL, 0, 1, NULL, "fraction of each parent broken, in [0, 1): one number or one per parent"},
  {"breakage.rates", K_MAP, 0, NULL, 0, 0, NULL, "continuous breakage S = b K phi - K phi, k_nu = k0 max(0, load_nu/sigma_nu - 1)^exponent (model.md section 6)"},
  {"breakage.rates.k0", K_NUM, REQUIRED, NULL, 0, NOHI, NULL, "rate scale k0 >= 0"},
  {"breakage.rates.exponent", K_NUM, 0, "1", 0, NOHI, NULL, "exponent >= 0 (0: k = k0 everywhere)"},
  {"breakage.rates.strength", K_MAP, REQUIRED, NULL, 0, 0, NULL, "grain strength sigma_nu = sigma_ref (d_nu/d_ref)^(-3/weibull_m)"},
  {"breakage.rates.strength.sigma_ref", K_NUM, REQUIRED | LO_OPEN, NULL, 0, NOHI, NULL, "strength of the reference size"},
  {"breakage.rates.strength.d_ref", K_NUM, LO_OPEN, "1", 0, NOHI, NULL, "reference size"},
  {"breakage.rates.strength.weibull_m", K_NUM, LO_OPEN, "3", 0, NOHI, NULL, "Weibull modulus m"},
  {"output", K_MAP, AUTOCREATE, NULL, 0, 0, NULL, "where results go"},
  {"output.dir", K_STR, 0, NULL, 0, 0, NULL, "output directory (default out/NAME)"},
  {"output.format", K_ENUM, 0, "csv", 0, 0, "csv|netcdf|both", "column.csv, run.nc (CF-style NetCDF-4), or both"},
  {"output.field", K_ENUM, 0, "false", 0, 0, "false|true", "2D: also write every cell at every output (field.csv; phi_field in run.nc)"},
};
static const size_t nschema = sizeof schema / sizeof schema[0];

static const char *type_name(key_type t) {
  switch (t) {
    case K_STR: return "a string";
    case K_NUM: return "a number";
    case K_INT: return "a whole number";
    case K_ENUM: return "one of the listed words";
    case K_NUMLIST: return "a list of numbers";
    case K_STRLIST: return "a list of strings";
    case K_MATRIX: return "a list of lists of numbers";
    case K_MAP: return "a mapping of keys";
    case K_MAPLIST: return "a list of mappings";
    case K_NUM_OR_LIST: return "a number or a list of numbers";
  }
  return "?";
}

static void range_text(const key_spec *k, char *buf, size_t len);

/* The direct children of a section: "grid" has "grid.nz", "" has "name". */
static int is_child(const char *path, const char *section) {
  const size_t sl = strlen(section);
  if (sl && (strncmp(path, section, sl) || path[sl] != '.')) return 0;
  return strchr(path + (sl ? sl + 1 : 0), '.') == NULL;
}

void sc_scene_print_schema_markdown(void *stream) {
  FILE *f = stream;
  fprintf(f, "# Scene keys\n\n"
             "Generated by `segcrush keys --markdown` from the parser's own key table\n"
             "(`src/scene/scene.c`); `tests/cli_test.sh` checks that this file is that output,\n"
             "so the reference cannot drift from the parser. Unknown keys are errors;\n"
             "`[]` marks the entries of a list of mappings.\n");
  for (long sec = -1; sec < (long)nschema; sec++) {
    if (sec >= 0 && schema[sec].type != K_MAP && schema[sec].type != K_MAPLIST) continue;
    char section[96] = "";
    if (sec >= 0)
      snprintf(section, sizeof section, "%s%s", schema[sec].path, schema[sec].type == K_MAPLIST ? "[]" : "");
    if (sec < 0) fprintf(f, "\n## top level\n\n");
    else
      fprintf(f, "\n## `%s`%s\n\n%s.\n\n", schema[sec].path, (schema[sec].flags & REQUIRED) ? " (required)" : "",
              schema[sec].help);
    int header = 0;
    for (size_t i = 0; i < nschema; i++) {
      const key_spec *k = &schema[i];
      if (k->type == K_MAP || k->type == K_MAPLIST || !is_child(k->path, section)) continue;
      if (!header) fprintf(f, "| key | type | default | allowed | meaning |\n|---|---|---|---|---|\n");
      header = 1;
      char allowed[128] = "";
      if (k->choices) snprintf(allowed, sizeof allowed, "%s", k->choices);
      else if (k->type == K_NUM || k->type == K_INT || k->type == K_NUMLIST || k->type == K_MATRIX)
        range_text(k, allowed, sizeof allowed);
      for (char *p = allowed; *p; p++)
        if (*p == '|') *p = '/';
      fprintf(f, "| `%s` | %s | %s | %s | %s |\n", k->path, type_name(k->type),
              k->defval ? k->defval : ((k->flags & REQUIRED) ? "required" : "-"), allowed[0] ? allowed : "-",
              k->help);
    }
    if (!header) fprintf(f, "(only the sections below)\n");
  }
}

void sc_scene_print_schema(void *stream) {
  FILE *f = stream;
  fprintf(f, "Scene keys (YAML). Unknown keys are errors.\n");
  for (size_t i = 0; i < nschema; i++) {
    const key_spec *k = &schema[i];
    if (k->type == K_MAP) {
      fprintf(f, "\n  %s%s: %s\n", k->path, (k->flags & REQUIRED) ? " (required)" : "", k->help);
      continue;
    }
    fprintf(f, "    %-24s %s: %s", k->path, type_name(k->type), k->help);
    if (k->choices) fprintf(f, "; one of %s", k->choices);
    if (k->defval) fprintf(f, "; default %s", k->defval);
    if (k->flags & REQUIRED) fprintf(f, "; required");
    fputc('\n', f);
  }
}

/* ---- error reporting ---- */

typedef struct {
  char *err;
  size_t errlen;
} ctx_t;

static sc_status failf(ctx_t *c, const char *origin, int line, int col, const char *fmt, ...) {
  int k = snprintf(c->err, c->errlen, "%s:%d:%d: error: ", origin, line, col);
  if (k < 0) k = 0;
  if ((size_t)k < c->errlen) {
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(c->err + k, c->errlen - (size_t)k, fmt, ap);
    va_end(ap);
  }
  return SC_ERR_SCENE;
}
#define FAIL_AT(c, node, ...) failf((c), (node)->origin, (node)->line, (node)->col, __VA_ARGS__)

/* ---- scalar conversion ---- */

static int parse_double(const sc_ynode *n, double *out) {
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

static int parse_long(const sc_ynode *n, long *out) {
  double v;
  if (parse_double(n, &v) || v != floor(v) || fabs(v) > 9e15) return -1;
  *out = (long)v;
  return 0;
}

/* The shortest decimal text that reads back as v, for messages. */
typedef struct {
  char s[32];
} numtext;
static numtext nt(double v) {
  numtext t;
  for (int prec = 15; prec <= 17; prec++) {
    snprintf(t.s, sizeof t.s, "%.*g", prec, v);
    if (strtod(t.s, NULL) == v) break;
  }
  return t;
}

static void range_text(const key_spec *k, char *buf, size_t len) {
  const char *lo_op = (k->flags & LO_OPEN) ? ">" : ">=";
  const char *hi_op = (k->flags & HI_OPEN) ? "<" : "<=";
  if (k->lo != NOLO && k->hi != NOHI)
    snprintf(buf, len, "%s %s and %s %s", lo_op, nt(k->lo).s, hi_op, nt(k->hi).s);
  else if (k->lo != NOLO)
    snprintf(buf, len, "%s %s", lo_op, nt(k->lo).s);
  else if (k->hi != NOHI)
    snprintf(buf, len, "%s %s", hi_op, nt(k->hi).s);
  else
    snprintf(buf, len, "any finite value");
}

static sc_status check_number(ctx_t *c, const key_spec *k, const char *path, const sc_ynode *n, int integer) {
  double v;
  long iv;
  if (integer ? parse_long(n, &iv) : parse_double(n, &v))
    return FAIL_AT(c, n, "%s must be %s (got '%s')", path, integer ? "a whole number" : "a finite number",
                   n->kind == SC_YSCALAR ? n->text : (n->kind == SC_YSEQ ? "a list" : "a mapping"));
  if (integer) v = (double)iv;
  const int below = (k->flags & LO_OPEN) ? !(v > k->lo) : !(v >= k->lo);
  const int above = (k->flags & HI_OPEN) ? !(v < k->hi) : v > k->hi;
  if (below || above) {
    char r[96];
    range_text(k, r, sizeof r);
    return FAIL_AT(c, n, "%s must be %s (got %s)", path, r, n->text);
  }
  return SC_OK;
}

/* ---- the generic pass over the key table ---- */

static const key_spec *find_spec(const char *parent, const char *key) {
  const size_t pl = strlen(parent);
  for (size_t i = 0; i < nschema; i++) {
    const char *p = schema[i].path;
    if (pl) {
      if (strncmp(p, parent, pl) || p[pl] != '.') continue;
      p += pl + 1;
    }
    if (strcmp(p, key) == 0) return &schema[i];
  }
  return NULL;
}

static void allowed_keys(const char *parent, char *buf, size_t len) {
  const size_t pl = strlen(parent);
  size_t used = 0;
  buf[0] = 0;
  for (size_t i = 0; i < nschema; i++) {
    const char *p = schema[i].path;
    if (pl) {
      if (strncmp(p, parent, pl) || p[pl] != '.') continue;
      p += pl + 1;
    }
    if (strchr(p, '.')) continue;
    int k = snprintf(buf + used, len - used, "%s%s", used ? ", " : "", p);
    if (k < 0 || (size_t)k >= len - used) break;
    used += (size_t)k;
  }
}

static sc_status check_map(ctx_t *c, sc_ynode *map, const char *path);

static sc_status check_value(ctx_t *c, const key_spec *k, sc_ynode *v, const char *path) {
  switch (k->type) {
    case K_STR:
      if (v->kind != SC_YSCALAR) return FAIL_AT(c, v, "%s must be a string", path);
      return SC_OK;
    case K_NUM: return check_number(c, k, path, v, 0);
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
        char ip[160];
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
          char ip[160];
          snprintf(ip, sizeof ip, "%s[%zu][%zu]", path, i, j);
          sc_status s = check_number(c, k, ip, row->items[j], 0);
          if (s) return s;
        }
      }
      return SC_OK;
    case K_MAP:
      if (v->kind != SC_YMAP) return FAIL_AT(c, v, "%s must be a mapping of keys", path);
      return check_map(c, v, k->path);
    case K_MAPLIST: {
      if (v->kind != SC_YSEQ || v->len == 0)
        return FAIL_AT(c, v, "%s must be a non-empty list of mappings", path);
      char ip[160];
      snprintf(ip, sizeof ip, "%s[]", k->path);
      for (size_t i = 0; i < v->len; i++) {
        if (v->items[i]->kind != SC_YMAP) return FAIL_AT(c, v->items[i], "%s[%zu] must be a mapping", path, i);
        sc_status s = check_map(c, v->items[i], ip);
        if (s) return s;
      }
      return SC_OK;
    }
  }
  return SC_OK;
}

static sc_status check_map(ctx_t *c, sc_ynode *map, const char *path) {
  char allowed[512];
  for (size_t i = 0; i < map->len; i++) {
    const key_spec *k = find_spec(path, map->keys[i]);
    if (!k) {
      allowed_keys(path, allowed, sizeof allowed);
      return failf(c, map->items[i]->origin, map->key_line[i], map->key_col[i], "%s%s%sunknown key '%s' (allowed: %s)",
                   path[0] ? "in " : "", path, path[0] ? ": " : "", map->keys[i], allowed);
    }
    sc_status s = check_value(c, k, map->items[i], k->path);
    if (s) return s;
  }
  /* required keys, defaults, maps created so that their defaults appear */
  const size_t pl = strlen(path);
  for (size_t i = 0; i < nschema; i++) {
    const key_spec *k = &schema[i];
    const char *name = k->path;
    if (pl) {
      if (strncmp(name, path, pl) || name[pl] != '.') continue;
      name += pl + 1;
    }
    if (strchr(name, '.')) continue;
    if (sc_ynode_find(map, name) >= 0) continue;
    if (k->flags & REQUIRED) {
      allowed_keys(path, allowed, sizeof allowed);
      return FAIL_AT(c, map, "%s%s%smissing required key '%s'%s%s", pl ? "in " : "", path, pl ? ": " : "", name,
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
      sc_status s = check_map(c, d, k->path);
      if (s) return s;
    }
  }
  return SC_OK;
}

/* ---- --set overrides ---- */

static sc_status apply_set(ctx_t *c, sc_ynode *root, const char *set, char **origin_out) {
  const char *eq = strchr(set, '=');
  if (!eq || eq == set)
    return failf(c, "--set", 1, 1, "'%s' is not of the form key.path=value", set);
  const size_t kl = (size_t)(eq - set);
  char *origin = malloc(kl + 8);
  if (!origin) return failf(c, "--set", 1, 1, "out of memory");
  snprintf(origin, kl + 8, "--set %.*s", (int)kl, set);
  *origin_out = origin;
  const char *val = eq + 1;
  sc_ynode *v = sc_ynode_parse(val, strlen(val), origin, c->err, c->errlen);
  if (!v) {
    if (!*val) return failf(c, origin, 1, (int)kl + 2, "empty value");
    return SC_ERR_SCENE;
  }
  /* walk and create maps along the dotted path */
  sc_ynode *map = root;
  const char *p = set;
  while (1) {
    const char *dot = memchr(p, '.', (size_t)(eq - p));
    const char *endk = dot ? dot : eq;
    char key[128];
    const size_t len = (size_t)(endk - p);
    if (len == 0 || len >= sizeof key) {
      sc_ynode_free(v);
      return failf(c, origin, 1, (int)(p - set) + 1, "empty or over-long key in '%.*s'", (int)kl, set);
    }
    memcpy(key, p, len);
    key[len] = 0;
    if (!dot) {
      if (sc_ynode_put(map, key, v)) {
        sc_ynode_free(v);
        return failf(c, origin, 1, 1, "out of memory");
      }
      return SC_OK;
    }
    sc_ynode *next = sc_ynode_get(map, key);
    if (!next) {
      next = sc_ynode_new_container(SC_YMAP, origin, 1, 1);
      if (!next || sc_ynode_put(map, key, next)) {
        sc_ynode_free(next);
        sc_ynode_free(v);
        return failf(c, origin, 1, 1, "out of memory");
      }
    } else if (next->kind != SC_YMAP) {
      sc_ynode_free(v);
      return failf(c, origin, 1, (int)(p - set) + 1, "'%s' is not a mapping, so '%.*s' cannot be set", key,
                   (int)kl, set);
    }
    map = next;
    p = dot + 1;
  }
}

/* ---- cross-field checks and the plain-value config ---- */

static double num(const sc_ynode *map, const char *key) {
  double v = 0;
  const sc_ynode *n = sc_ynode_get(map, key);
  if (n) parse_double(n, &v);
  return v;
}

static sc_status read_phi(ctx_t *c, const sc_ynode *list, int n, const char *what, double *out) {
  if ((int)list->len != n)
    return FAIL_AT(c, list, "%s has %zu entries; it needs one per species (%d)", what, list->len, n);
  double sum = 0;
  for (int k = 0; k < n; k++) {
    parse_double(list->items[k], &out[k]);
    sum += out[k];
  }
  if (fabs(sum - 1) > 1e-9)
    return FAIL_AT(c, list, "%s sums to %s; volume fractions must sum to 1 within 1e-9", what, nt(sum).s);
  return SC_OK;
}

static int is_multiple(double a, double b) {
  const double r = a / b;
  /* absolute 1e-9 for small ratios; at large ones only rounding is forgiven */
  return fabs(r - nearbyint(r)) <= fmax(1e-9, 1e-12 * r) && nearbyint(r) >= 1;
}

/* An n x n matrix (a list of n rows of n numbers, already type-checked) into out, row-major. */
static sc_status read_square(ctx_t *c, const sc_ynode *m, const char *key, int n, double *out) {
  if ((int)m->len != n) return FAIL_AT(c, m, "%s has %zu rows; it must be %d x %d", key, m->len, n, n);
  for (int i = 0; i < n; i++) {
    const sc_ynode *row = m->items[i];
    if ((int)row->len != n) return FAIL_AT(c, row, "%s row %d has %zu entries; it must be %d x %d", key, i + 1, row->len, n, n);
    for (int j = 0; j < n; j++) parse_double(row->items[j], &out[(size_t)i * n + j]);
  }
  return SC_OK;
}

static sc_status build_breakage(ctx_t *c, sc_scene *s);
static sc_status build_params(ctx_t *c, sc_scene *s);
static int push_origin(sc_scene *s, char *o);
static sc_status build_flux(ctx_t *c, sc_scene *s);
static sc_status build_velocity(ctx_t *c, sc_scene *s);
static sc_status check_shear_rate(ctx_t *c, sc_scene *s, const sc_ynode *bsource);
static sc_status build_initial(ctx_t *c, sc_scene *s);

static sc_status build_config(ctx_t *c, sc_scene *s) {
  sc_ynode *root = s->tree;
  sc_config *cfg = &s->cfg;
  const sc_ynode *name = sc_ynode_get(root, "name");
  for (const char *p = name->text; *p; p++)
    if (!(isalnum((unsigned char)*p) || strchr("_.+-", *p)))
      return FAIL_AT(c, name, "name '%s' has '%c'; a name may contain letters, digits and _ . + -", name->text, *p);
  if (!name->text[0]) return FAIL_AT(c, name, "name must not be empty");
  if (strspn(name->text, ".") == strlen(name->text))
    return FAIL_AT(c, name, "name '%s' is only dots; it names the default output directory out/NAME", name->text);
  cfg->name = name->text;

  /* species */
  sc_ynode *sp = sc_ynode_get(root, "species");
  const sc_ynode *sizes = sc_ynode_get(sp, "sizes");
  const int n = (int)sizes->len;
  if (n < 2) return FAIL_AT(c, sizes, "species.sizes has %d entries; at least 2 species are needed", n);
  cfg->n = n;
  s->sizes = malloc((size_t)n * sizeof *s->sizes);
  cfg->B = calloc((size_t)n * n, sizeof *cfg->B);
  cfg->names = calloc((size_t)n, sizeof *cfg->names);
  if (!s->sizes || !cfg->B || !cfg->names) return FAIL_AT(c, sizes, "out of memory");
  for (int k = 0; k < n; k++) parse_double(sizes->items[k], &s->sizes[k]);
  cfg->sizes = s->sizes;

  sc_ynode *names = sc_ynode_get(sp, "names");
  if (names) {
    if ((int)names->len != n)
      return FAIL_AT(c, names, "species.names has %zu entries; it needs one per size (%d)", names->len, n);
  } else {
    names = sc_ynode_new_container(SC_YSEQ, "default", sp->line, sp->col);
    if (!names || sc_ynode_put(sp, "names", names)) return FAIL_AT(c, sp, "out of memory");
    for (int k = 0; k < n; k++) {
      char buf[32];
      snprintf(buf, sizeof buf, "s%d", k + 1);
      sc_ynode *nm = sc_ynode_new_scalar(buf, "default", sp->line, sp->col);
      if (!nm || sc_ynode_put(names, NULL, nm)) return FAIL_AT(c, sp, "out of memory");
    }
  }
  for (int k = 0; k < n; k++) {
    cfg->names[k] = names->items[k]->text;
    for (const char *p = cfg->names[k]; *p; p++)
      if (!(isalnum((unsigned char)*p) || strchr("_.+-", *p)))
        return FAIL_AT(c, names->items[k], "species name '%s' has '%c'; names may contain letters, digits and _ . + -",
                       cfg->names[k], *p);
    for (int j = 0; j < k; j++)
      if (strcmp(cfg->names[j], cfg->names[k]) == 0)
        return FAIL_AT(c, names->items[k], "species name '%s' is given twice; names must be unique", cfg->names[k]);
  }

  sc_ynode *law = sc_ynode_get(sp, "law");
  const sc_ynode *Bn = sc_ynode_get(sp, "B");
  const sc_ynode *bsource = Bn;
  if (law && Bn) return FAIL_AT(c, Bn, "species: give either law or B, not both");
  if (Bn) {
    const sc_status st = read_square(c, Bn, "species.B", n, cfg->B);
    if (st) return st;
    for (int i = 0; i < n; i++)
      for (int j = 0; j <= i; j++)
        if (fabs(cfg->B[(size_t)i * n + j] + cfg->B[(size_t)j * n + i]) > 1e-12)
          return FAIL_AT(c, Bn->items[i]->items[j],
                         "species.B is not antisymmetric: B[%d][%d] = %s but B[%d][%d] = %s (need B_ij = -B_ji, zero diagonal)",
                         i + 1, j + 1, nt(cfg->B[(size_t)i * n + j]).s, j + 1, i + 1, nt(cfg->B[(size_t)j * n + i]).s);
  } else {
    if (!law) {
      law = sc_ynode_new_container(SC_YMAP, "default", sp->line, sp->col);
      if (!law || sc_ynode_put(sp, "law", law)) return FAIL_AT(c, sp, "out of memory");
      sc_status st = check_map(c, law, "species.law");
      if (st) return st;
    }
    bsource = law;
    sc_bmatrix_from_sizes(n, s->sizes, num(law, "alpha"), num(law, "s0"), cfg->B);
  }

  for (size_t e = 0; e < (size_t)n * n; e++)
    if (!isfinite(cfg->B[e]))
      return FAIL_AT(c, bsource, "the segregation matrix has a non-finite entry B[%zu][%zu] = %g (check the law and sizes)",
                     e / n + 1, e % n + 1, cfg->B[e]);

  /* flux and params (or the physical block, eq. 2.25) */
  const sc_ynode *flux = sc_ynode_get(root, "flux");
  const char *pf = sc_ynode_get(flux, "pressure")->text;
  cfg->pressure = strcmp(pf, "total") == 0 ? SC_PRESSURE_TOTAL
                  : strcmp(pf, "thesis") == 0 ? SC_PRESSURE_THESIS : SC_PRESSURE_OFF;
  sc_status st = build_params(c, s);
  if (st) return st;
  st = build_flux(c, s);
  if (st) return st;

  /* grid, velocity (the shear-rate check needs both), initial state */
  const sc_ynode *grid = sc_ynode_get(root, "grid");
  long nz, nx;
  parse_long(sc_ynode_get(grid, "nz"), &nz);
  parse_long(sc_ynode_get(grid, "nx"), &nx);
  cfg->nz = (int)nz;
  cfg->nx = (int)nx;
  cfg->lx = num(grid, "lx");
  if ((double)nz * (double)nx > 1e8)
    return FAIL_AT(c, sc_ynode_get(grid, "nx"), "grid.nz * grid.nx = %s cells; at most 1e8 are allowed", nt((double)nz * (double)nx).s);
  cfg->ncells = nz * nx;
  st = build_velocity(c, s);
  if (st) return st;
  st = check_shear_rate(c, s, bsource);
  if (st) return st;
  st = build_initial(c, s);
  if (st) return st;

  /* solver and time */
  sc_ynode *solver = sc_ynode_get(root, "solver");
  const char *method = sc_ynode_get(solver, "method")->text;
  cfg->method = strcmp(method, "heun") == 0   ? SC_METHOD_HEUN
                : strcmp(method, "erk") == 0  ? SC_METHOD_ERK
                : strcmp(method, "imex") == 0 ? SC_METHOD_IMEX
                                              : SC_METHOD_BDF;
  const char *ls = sc_ynode_get(solver, "local_speed")->text;
  cfg->local_speed = strcmp(ls, "eigen") == 0 ? SC_SPEED_EIGEN
                     : strcmp(ls, "gershgorin") == 0 ? SC_SPEED_GERSHGORIN : SC_SPEED_FIELD;
  cfg->erk_table = sc_ynode_get(solver, "erk_table")->text;
  cfg->imex_table = sc_ynode_get(solver, "imex_table")->text;
  long lv;
  parse_long(sc_ynode_get(solver, "predictor"), &lv);
  cfg->predictor = (int)lv;
  parse_long(sc_ynode_get(solver, "bdf_max_order"), &lv);
  cfg->bdf_max_order = (int)lv;
  parse_long(sc_ynode_get(solver, "lsetup_frequency"), &cfg->lsetup_frequency);
  cfg->rtol = num(solver, "rtol");
  cfg->atol = num(solver, "atol");
  cfg->phi_tol = num(solver, "phi_tol");
  parse_long(sc_ynode_get(solver, "max_steps"), &cfg->max_steps);
  const sc_ynode *dtn = sc_ynode_get(solver, "dt");
  cfg->dt = dtn ? num(solver, "dt") : 0;
  if (cfg->method == SC_METHOD_HEUN && !dtn)
    return FAIL_AT(c, solver, "in solver: missing required key 'dt': method heun takes a fixed step");

  sc_ynode *time = sc_ynode_get(root, "time");
  cfg->t_end = num(time, "t_end");
  sc_ynode *odt = sc_ynode_get(time, "output_dt");
  if (odt) {
    cfg->output_dt = num(time, "output_dt");
  } else {
    char buf[40];
    cfg->output_dt = dtn ? cfg->dt : cfg->t_end / 100;
    snprintf(buf, sizeof buf, "%.17g", cfg->output_dt);
    odt = sc_ynode_new_scalar(buf, "default", time->line, time->col);
    if (!odt || sc_ynode_put(time, "output_dt", odt)) return FAIL_AT(c, time, "out of memory");
  }
  /* keep counts representable and runs finite */
  if (cfg->t_end / cfg->output_dt > 1e7)
    return FAIL_AT(c, odt, "time.t_end / time.output_dt = %s outputs; at most 1e7 are allowed",
                   nt(cfg->t_end / cfg->output_dt).s);
  if (cfg->method == SC_METHOD_HEUN && cfg->t_end / cfg->dt > 1e12)
    return FAIL_AT(c, sc_ynode_get(solver, "dt"), "time.t_end / solver.dt = %s heun steps; at most 1e12 are allowed",
                   nt(cfg->t_end / cfg->dt).s);
  if (cfg->method == SC_METHOD_HEUN) {
    if (!is_multiple(cfg->output_dt, cfg->dt))
      return FAIL_AT(c, odt, "time.output_dt = %s is not a whole multiple of solver.dt = %s (method heun writes at step boundaries)",
                     nt(cfg->output_dt).s, nt(cfg->dt).s);
    if (!is_multiple(cfg->t_end, cfg->dt))
      return FAIL_AT(c, sc_ynode_get(time, "t_end"), "time.t_end = %s is not a whole multiple of solver.dt = %s (method heun takes whole steps)",
                     nt(cfg->t_end).s, nt(cfg->dt).s);
  }

  /* output */
  sc_ynode *out = sc_ynode_get(root, "output");
  sc_ynode *dir = sc_ynode_get(out, "dir");
  if (!dir) {
    const size_t len = strlen(cfg->name) + 8;
    char *buf = malloc(len);
    if (!buf) return FAIL_AT(c, out, "out of memory");
    snprintf(buf, len, "out/%s", cfg->name);
    dir = sc_ynode_new_scalar(buf, "default", out->line, out->col);
    free(buf);
    if (!dir || sc_ynode_put(out, "dir", dir)) return FAIL_AT(c, out, "out of memory");
  }
  if (!dir->text[0]) return FAIL_AT(c, dir, "output.dir must not be empty");
  cfg->out_dir = dir->text;
  const char *format = sc_ynode_get(out, "format")->text;
  cfg->write_csv = strcmp(format, "netcdf") != 0;
  cfg->write_netcdf = strcmp(format, "csv") != 0;
  cfg->write_field = !strcmp(sc_ynode_get(out, "field")->text, "true");
  if (cfg->write_field && cfg->nx == 1)
    return FAIL_AT(c, sc_ynode_get(out, "field"), "output.field: true needs a 2D grid (grid.nx > 1); a column's field is column.csv");
  return build_breakage(c, s);
}

/* ---- params or physical (eq. 2.25) ---- */

static sc_status build_params(ctx_t *c, sc_scene *s) {
  sc_ynode *root = s->tree;
  sc_config *cfg = &s->cfg;
  sc_ynode *params = sc_ynode_get(root, "params"), *phys = sc_ynode_get(root, "physical");
  if (!phys) {
    cfg->C = num(params, "C");
    cfg->D = num(params, "D");
    cfg->P0 = num(params, "P0");
    return SC_OK;
  }
  if (strcmp(params->origin, "default"))
    return FAIL_AT(c, params, "give either params (C, D, P0) or physical (s, T, c, d, rho, stress, g), not both");
  const double S = num(phys, "s"), T = num(phys, "T"), cd = num(phys, "c"), d = num(phys, "d"), rho = num(phys, "rho"),
               stress = num(phys, "stress"), g = num(phys, "g");
  const double derived[3] = {S * cd / (T * g), d / (g * S), stress / (rho * g * S)};
  static const char *const key[3] = {"C", "D", "P0"};
  for (int k = 0; k < 3; k++) {
    if (!isfinite(derived[k]))
      return FAIL_AT(c, phys, "physical gives a non-finite %s = %g; check the magnitudes", key[k], derived[k]);
    const sc_ynode *given = sc_ynode_get(phys, key[k]);
    double v;
    if (given && !parse_double(given, &v) && fabs(v - derived[k]) > 1e-12 * fmax(fabs(derived[k]), 1e-300))
      return FAIL_AT(c, given, "physical.%s = %s, but the block gives %s = %s; leave %s out (segcrush derives it)", key[k],
                     given->text, key[k], nt(derived[k]).s, key[k]);
    char buf[40];
    snprintf(buf, sizeof buf, "%.17g", derived[k]);
    sc_ynode *node = sc_ynode_new_scalar(buf, "derived", phys->line, phys->col);
    if (!node || sc_ynode_put(phys, key[k], node)) return FAIL_AT(c, phys, "out of memory");
  }
  if (!(derived[0] >= DBL_MIN) || !isfinite(1 / derived[0]))
    return FAIL_AT(c, phys, "physical gives C = s c / (T g) = %s; C must be a positive normal number (>= %g)",
                   nt(derived[0]).s, DBL_MIN);
  cfg->C = derived[0];
  cfg->D = derived[1];
  cfg->P0 = derived[2];
  cfg->physical = 1;
  /* the resolved scene keeps the physical block with its derived groups, so it runs again as it is */
  sc_ynode_remove(root, "params");
  return SC_OK;
}

/* ---- flux: segregation form, shear-rate B ---- */

static sc_status build_flux(ctx_t *c, sc_scene *s) {
  sc_config *cfg = &s->cfg;
  sc_ynode *flux = sc_ynode_get(s->tree, "flux");
  cfg->segregation = strcmp(sc_ynode_get(flux, "segregation")->text, "asymmetric") ? SC_SEGREGATION_PAIRWISE
                                                                                 : SC_SEGREGATION_ASYMMETRIC;
  cfg->kappa = num(flux, "kappa");
  const sc_ynode *A = sc_ynode_get(flux, "A_kappa");
  if (cfg->segregation == SC_SEGREGATION_ASYMMETRIC) {
    if (cfg->n != 2)
      return FAIL_AT(c, sc_ynode_get(flux, "segregation"), "segregation: asymmetric is bi-disperse only; this scene has %d species", cfg->n);
    if (cfg->pressure == SC_PRESSURE_THESIS)
      return FAIL_AT(c, sc_ynode_get(flux, "segregation"), "segregation: asymmetric goes with flux.pressure total or off, not thesis");
    cfg->A_kappa = A ? num(flux, "A_kappa") : sc_asymmetric_default_amplitude(cfg->kappa);
    if (!A) {
      char buf[40];
      snprintf(buf, sizeof buf, "%.17g", cfg->A_kappa);
      sc_ynode *node = sc_ynode_new_scalar(buf, "derived", flux->line, flux->col);
      if (!node || sc_ynode_put(flux, "A_kappa", node)) return FAIL_AT(c, flux, "out of memory");
    }
  } else if (A || cfg->kappa != 0) {
    return FAIL_AT(c, A ? A : sc_ynode_get(flux, "kappa"), "kappa and A_kappa belong to segregation: asymmetric");
  }
  const sc_ynode *sr = sc_ynode_get(flux, "shear_rate_B");
  if (sr) {
    cfg->shear_rate_B = 1;
    cfg->B0 = num(sr, "B0");
  }
  return SC_OK;
}

/* ---- velocity ---- */

/* A file named in the scene, relative to the scene file's directory (to the
 * working directory for --set values and the built-in scene). The absolute
 * path is written back, so that scene.resolved.yaml runs from anywhere. */
static sc_status resolve_file(ctx_t *c, sc_scene *s, sc_ynode *map, const char *key, const char **out) {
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
  if (push_origin(s, abs)) {
    free(abs);
    return FAIL_AT(c, node, "out of memory");
  }
  sc_ynode *repl = sc_ynode_new_scalar(abs, node->origin, node->line, node->col);
  if (!repl || sc_ynode_put(map, key, repl)) return FAIL_AT(c, map, "out of memory");
  *out = abs;
  return SC_OK;
}

/* sc_csvgrid_read, with a failure of the file as a whole reported at the key that names it */
static sc_status read_csv(ctx_t *c, const sc_ynode *mark, const char *key, const char *path, sc_csvgrid *g) {
  char msg[1024];
  const int rc = sc_csvgrid_read(path, g, msg, sizeof msg);
  if (rc == -1) return FAIL_AT(c, mark, "%s: %s", key, msg);
  if (rc) {
    snprintf(c->err, c->errlen, "%s", msg); /* already path:line:col: error: ... */
    return SC_ERR_SCENE;
  }
  return SC_OK;
}

static sc_status read_velocity_table(ctx_t *c, sc_scene *s, const sc_ynode *mark, const char *path) {
  sc_velocity_table *tb = &s->vtable;
  sc_csvgrid g;
  if (read_csv(c, mark, "velocity.file", path, &g)) return SC_ERR_SCENE;
  sc_status st = SC_OK;
  const int nzt = g.ncols - 1;
  if (nzt < 1 || g.nrows < 1) {
    st = failf(c, path, 1, 1, "a velocity table needs a header t, z_1, ..., z_k and at least one row of t, u_1, ..., u_k");
    goto done;
  }
  tb->nt = (int)g.nrows;
  tb->nzt = nzt;
  tb->t = malloc((size_t)tb->nt * sizeof *tb->t);
  tb->z = malloc((size_t)nzt * sizeof *tb->z);
  tb->u = malloc(2 * (size_t)tb->nt * nzt * sizeof *tb->u);
  if (!tb->t || !tb->z || !tb->u) {
    st = FAIL_AT(c, mark, "out of memory");
    goto done;
  }
  tb->dudz = tb->u + (size_t)tb->nt * nzt;
  for (int i = 0; i < nzt; i++) {
    char *end;
    tb->z[i] = strtod(g.header[i + 1], &end);
    if (!g.header[i + 1][0] || *end || !(tb->z[i] >= 0 && tb->z[i] <= 1) || (i > 0 && !(tb->z[i] > tb->z[i - 1]))) {
      st = failf(c, path, 1, g.header_col[i + 1], "header entry %d, '%s', must be a height in [0, 1] above the one before it",
                 i + 2, g.header[i + 1]);
      goto done;
    }
  }
  for (int k = 0; k < tb->nt; k++) {
    tb->t[k] = g.value[(size_t)k * g.ncols];
    if (k > 0 && !(tb->t[k] > tb->t[k - 1])) {
      st = failf(c, path, (int)g.line[k], 1, "t = %s is not after the row before (%s); times must increase", nt(tb->t[k]).s,
                 nt(tb->t[k - 1]).s);
      goto done;
    }
    memcpy(tb->u + (size_t)k * nzt, g.value + (size_t)k * g.ncols + 1, (size_t)nzt * sizeof *tb->u);
  }
  sc_velocity_table_derive(tb);
done:
  sc_csvgrid_free(&g);
  return st;
}

static sc_status build_velocity(ctx_t *c, sc_scene *s) {
  sc_config *cfg = &s->cfg;
  sc_ynode *vel = sc_ynode_get(s->tree, "velocity");
  const char *profile = sc_ynode_get(vel, "profile")->text;
  cfg->velocity_profile = profile;
  sc_velocity *v = &cfg->velocity;
  v->kind = !strcmp(profile, "none")         ? SC_VEL_NONE
            : !strcmp(profile, "plug")       ? SC_VEL_PLUG
            : !strcmp(profile, "hyperbolic") ? SC_VEL_HYPERBOLIC
            : !strcmp(profile, "cyclic")     ? SC_VEL_CYCLIC
                                             : SC_VEL_TABLE;
  v->U = num(vel, "U");
  v->beta = num(vel, "beta");
  v->T = num(vel, "T");
  const sc_ynode *file = sc_ynode_get(vel, "file");
  if (v->kind != SC_VEL_TABLE) {
    if (file) return FAIL_AT(c, file, "velocity.file goes with profile: table (this profile is %s)", profile);
    return SC_OK;
  }
  if (!file) return FAIL_AT(c, vel, "velocity: profile: table needs file (a CSV of u over t and z)");
  const char *path;
  sc_status st = resolve_file(c, s, vel, "file", &path);
  if (st) return st;
  file = sc_ynode_get(vel, "file");
  st = read_velocity_table(c, s, file, path);
  if (st) return st;
  sc_velocity_table *tb = &s->vtable;
  tb->periodic = !strcmp(sc_ynode_get(vel, "periodic")->text, "true");
  if (tb->periodic && tb->nt < 2)
    return FAIL_AT(c, sc_ynode_get(vel, "periodic"), "periodic: true needs at least two rows (the period is t_last - t_first)");
  const double tend = num(sc_ynode_get(s->tree, "time"), "t_end");
  if (!tb->periodic && (tb->t[0] > 0 || tb->t[tb->nt - 1] < tend * (1 - 1e-12)))
    return FAIL_AT(c, file, "the table covers t in [%s, %s] but the run needs [0, %s]; extend it or set velocity.periodic: true",
                   nt(tb->t[0]).s, nt(tb->t[tb->nt - 1]).s, nt(tend).s);
  v->table = tb;
  return SC_OK;
}

/* The largest factor B0 + sqrt|du/dz| at the faces: exact for steady
 * profiles; sampled at 4096 times over one period for cyclic (|du/dz| has
 * period T); at the table's nodes for tables (bilinear, so its extremes are
 * there). Then the well-posedness bound of model.md section 3. */
static sc_status check_shear_rate(ctx_t *c, sc_scene *s, const sc_ynode *bsource) {
  sc_config *cfg = &s->cfg;
  const int n = cfg->n;
  double smax = 1;
  if (cfg->shear_rate_B) {
    const sc_ynode *sr = sc_ynode_get(sc_ynode_get(s->tree, "flux"), "shear_rate_B");
    const sc_velocity *v = &cfg->velocity;
    if (v->kind == SC_VEL_NONE)
      return FAIL_AT(c, sr, "flux.shear_rate_B needs a velocity profile (velocity.profile is none)");
    double rmax = 0;
    if (v->kind == SC_VEL_TABLE) {
      for (long k = 0; k < (long)v->table->nt * v->table->nzt; k++) rmax = fmax(rmax, fabs(v->table->dudz[k]));
    } else {
      const int ntimes = v->kind == SC_VEL_CYCLIC ? 4096 : 1;
      for (int q = 0; q < ntimes; q++) {
        const double t = v->T * q / ntimes;
        for (int i = 1; i < cfg->nz; i++) rmax = fmax(rmax, fabs(sc_velocity_dudz(v, (double)i / cfg->nz, t)));
      }
    }
    smax = cfg->B0 + sqrt(rmax);
    cfg->bscale_max = smax;
    bsource = sr;
  }
  if (cfg->pressure != SC_PRESSURE_OFF)
    for (int i = 0; i < n; i++)
      for (int j = i + 1; j < n; j++)
        if (smax * fabs(cfg->B[(size_t)i * n + j]) > 1)
          return FAIL_AT(c, bsource,
                         "|B| = %s > 1 for species %s and %s%s: with the pressure term on, the stress partition "
                         "leaves [0,1] and the pressure diffusion can turn negative (allowed: every |B_num| <= 1, "
                         "or flux.pressure: off)",
                         nt(smax * fabs(cfg->B[(size_t)i * n + j])).s, cfg->names[i], cfg->names[j],
                         cfg->shear_rate_B ? " at the largest shear-rate factor B0 + sqrt|du/dz|" : "");
  return SC_OK;
}

/* ---- initial state ---- */

static sc_status read_initial_field(ctx_t *c, sc_scene *s, const sc_ynode *mark, const char *path) {
  sc_config *cfg = &s->cfg;
  const int n = cfg->n;
  sc_csvgrid g;
  if (read_csv(c, mark, "initial.field", path, &g)) return SC_ERR_SCENE;
  sc_status st = SC_OK;
  int *col = malloc((size_t)(n + 2) * sizeof *col);
  unsigned char *seen = calloc((size_t)cfg->ncells, 1);
  if (!col || !seen) {
    st = FAIL_AT(c, mark, "out of memory");
    goto done;
  }
  col[0] = sc_csvgrid_column(&g, "column");
  col[1] = sc_csvgrid_column(&g, "cell");
  for (int k = 0; k < n; k++) col[k + 2] = sc_csvgrid_column(&g, cfg->names[k]);
  for (int k = 0; k < n + 2; k++)
    if (col[k] < 0) {
      st = failf(c, path, 1, 1, "no column '%s'; the header needs column, cell and every species name",
                 k == 0 ? "column" : k == 1 ? "cell" : cfg->names[k - 2]);
      goto done;
    }
  for (long r = 0; r < g.nrows; r++) {
    const double *row = g.value + (size_t)r * g.ncols;
    const int *where = g.col + (size_t)r * g.ncols; /* character columns of the cells */
    const double j = row[col[0]], i = row[col[1]];
    const int jbad = j != floor(j) || j < 0 || j >= cfg->nx;
    if (jbad || i != floor(i) || i < 0 || i >= cfg->nz) {
      st = failf(c, path, (int)g.line[r], where[col[jbad ? 0 : 1]],
                 "column %g, cell %g is not a cell of the grid (column 0..%d, cell 0..%d)", j, i, cfg->nx - 1, cfg->nz - 1);
      goto done;
    }
    const long k = (long)j * cfg->nz + (long)i;
    if (seen[k]) {
      st = failf(c, path, (int)g.line[r], where[col[0]], "column %g, cell %g is given twice", j, i);
      goto done;
    }
    seen[k] = 1;
    double sum = 0;
    for (int q = 0; q < n; q++) {
      const double v = row[col[q + 2]];
      if (!(v >= 0 && v <= 1)) {
        st = failf(c, path, (int)g.line[r], where[col[q + 2]], "%s = %s is outside [0, 1]", cfg->names[q], nt(v).s);
        goto done;
      }
      cfg->phi0[(size_t)k * n + q] = v;
      sum += v;
    }
    if (fabs(sum - 1) > 1e-9) {
      st = failf(c, path, (int)g.line[r], where[col[2]], "the fractions sum to %s; they must sum to 1 within 1e-9", nt(sum).s);
      goto done;
    }
  }
  if (g.nrows != cfg->ncells)
    st = failf(c, path, 1, 1, "%ld rows for %ld cells (nx %d x nz %d); every cell must be given once", g.nrows, cfg->ncells,
               cfg->nx, cfg->nz);
done:
  free(col);
  free(seen);
  sc_csvgrid_free(&g);
  return st;
}

static sc_status build_initial(ctx_t *c, sc_scene *s) {
  sc_config *cfg = &s->cfg;
  const int n = cfg->n, nz = cfg->nz;
  cfg->phi0 = malloc((size_t)cfg->ncells * n * sizeof *cfg->phi0);
  if (!cfg->phi0) return FAIL_AT(c, s->tree, "out of memory");
  sc_ynode *init = sc_ynode_get(s->tree, "initial");
  const sc_ynode *phi = sc_ynode_get(init, "phi"), *layers = sc_ynode_get(init, "layers");
  const sc_ynode *field = sc_ynode_get(init, "field"), *patches = sc_ynode_get(init, "patches");
  if (!!phi + !!layers + !!field != 1) return FAIL_AT(c, init, "initial needs exactly one of phi, layers and field");
  if (field) {
    if (patches) return FAIL_AT(c, patches, "initial.patches go over phi or layers, not over a field");
    const char *path;
    const sc_status st = resolve_file(c, s, init, "field", &path);
    if (st) return st;
    return read_initial_field(c, s, sc_ynode_get(init, "field"), path);
  }
  if (phi) {
    sc_status st = read_phi(c, phi, n, "initial.phi", cfg->phi0);
    if (st) return st;
    for (long i = 1; i < nz; i++) memcpy(cfg->phi0 + i * n, cfg->phi0, (size_t)n * sizeof *cfg->phi0);
  } else {
    double *lphi = malloc(layers->len * (size_t)n * sizeof *lphi), *tops = malloc(layers->len * sizeof *tops);
    if (!lphi || !tops) {
      free(lphi);
      free(tops);
      return FAIL_AT(c, layers, "out of memory");
    }
    sc_status st = SC_OK;
    for (size_t l = 0; l < layers->len && !st; l++) {
      const sc_ynode *L = layers->items[l];
      tops[l] = num(L, "top");
      char what[64];
      snprintf(what, sizeof what, "initial.layers[%zu].phi", l);
      st = read_phi(c, sc_ynode_get(L, "phi"), n, what, lphi + l * n);
      if (!st && l > 0 && !(tops[l] > tops[l - 1]))
        st = FAIL_AT(c, sc_ynode_get(L, "top"), "initial.layers[%zu].top = %s must be above the layer below (%s); list layers bottom-up",
                     l, nt(tops[l]).s, nt(tops[l - 1]).s);
    }
    if (!st && tops[layers->len - 1] < 1)
      st = FAIL_AT(c, sc_ynode_get(layers->items[layers->len - 1], "top"),
                   "the last layer's top is %s; it must reach the top plate (top: 1)", nt(tops[layers->len - 1]).s);
    if (!st) {
      const double dz = 1.0 / (double)nz;
      for (long i = 0; i < nz; i++) {
        const double zc = ((double)i + 0.5) * dz;
        size_t l = 0;
        while (!(tops[l] > zc)) l++; /* terminates: the last top is >= 1 > zc */
        memcpy(cfg->phi0 + i * n, lphi + l * n, (size_t)n * sizeof *cfg->phi0);
      }
    }
    free(lphi);
    free(tops);
    if (st) return st;
  }
  /* every column starts as the first */
  for (long j = 1; j < cfg->nx; j++) memcpy(cfg->phi0 + j * nz * n, cfg->phi0, (size_t)nz * n * sizeof *cfg->phi0);
  if (!patches) return SC_OK;
  double *pphi = malloc((size_t)n * sizeof *pphi);
  if (!pphi) return FAIL_AT(c, patches, "out of memory");
  const double dz = 1.0 / nz, dx = cfg->lx / cfg->nx;
  sc_status st = SC_OK;
  for (size_t p = 0; p < patches->len && !st; p++) {
    const sc_ynode *P = patches->items[p];
    const sc_ynode *xs = sc_ynode_get(P, "x"), *zs = sc_ynode_get(P, "z");
    double x[2], z[2];
    if (xs->len != 2 || zs->len != 2) {
      st = FAIL_AT(c, xs->len != 2 ? xs : zs, "initial.patches[%zu]: x and z are [low, high] pairs", p);
      break;
    }
    for (int k = 0; k < 2; k++) {
      parse_double(xs->items[k], &x[k]);
      parse_double(zs->items[k], &z[k]);
    }
    if (!(x[0] < x[1]) || x[0] < 0 || x[1] > cfg->lx * (1 + 1e-12)) {
      st = FAIL_AT(c, xs, "initial.patches[%zu].x = [%s, %s] must be an increasing pair within [0, lx = %s]", p, nt(x[0]).s,
                   nt(x[1]).s, nt(cfg->lx).s);
      break;
    }
    if (!(z[0] < z[1])) {
      st = FAIL_AT(c, zs, "initial.patches[%zu].z = [%s, %s] must be an increasing pair within [0, 1]", p, nt(z[0]).s, nt(z[1]).s);
      break;
    }
    char what[64];
    snprintf(what, sizeof what, "initial.patches[%zu].phi", p);
    st = read_phi(c, sc_ynode_get(P, "phi"), n, what, pphi);
    long hits = 0;
    for (long j = 0; j < cfg->nx && !st; j++)
      for (long i = 0; i < nz; i++) {
        const double xc = ((double)j + 0.5) * dx, zc = ((double)i + 0.5) * dz;
        if (xc < x[0] || xc >= x[1] || zc < z[0] || zc >= z[1]) continue;
        memcpy(cfg->phi0 + (j * nz + i) * n, pphi, (size_t)n * sizeof *pphi);
        hits++;
      }
    if (!st && !hits)
      st = FAIL_AT(c, P, "initial.patches[%zu] holds no cell centre (cells are %s wide and %s high)", p, nt(dx).s, nt(dz).s);
  }
  free(pphi);
  return st;
}

/* ---- breakage (model.md section 6) ---- */

/* A species by name or 1-based index. */
static int species_index(const sc_config *cfg, const char *text) {
  for (int k = 0; k < cfg->n; k++)
    if (!strcmp(cfg->names[k], text)) return k;
  char *end;
  const long v = strtol(text, &end, 10);
  if (*text && !*end && v >= 1 && v <= cfg->n) return (int)v - 1;
  return -1;
}

static int cmp_event(const void *a, const void *b) {
  const sc_event *x = a, *y = b;
  if (x->t != y->t) return x->t < y->t ? -1 : 1;
  return x->listed - y->listed;
}

/* The classes an event breaks (field "from" or "species", by name or 1-based
 * index), their fractions (one number or one per class), and their fragment
 * columns: set to the receiver with `to`, checked (finer receivers, column
 * sum 1) with a matrix. */
static sc_status read_parents(ctx_t *c, sc_config *cfg, size_t e, const char *field, const sc_ynode *list,
                              const sc_ynode *fr, const sc_ynode *to, const sc_ynode *matrix, int receiver, int *parents,
                              double *fractions) {
  const int n = cfg->n, np = (int)list->len;
  if (np == 0) return FAIL_AT(c, list, "breakage.events[%zu].%s names no class", e, field);
  if (fr->kind == SC_YSEQ && (int)fr->len != np)
    return FAIL_AT(c, fr, "breakage.events[%zu].fraction has %zu entries; it needs one per parent (%d) or one number", e,
                   fr->len, np);
  for (int k = 0; k < np; k++) {
    const int p = parents[k] = species_index(cfg, list->items[k]->text);
    if (p < 0)
      return FAIL_AT(c, list->items[k], "breakage.events[%zu].%s: no species '%s' (give names or 1-based indices)", e,
                     field, list->items[k]->text);
    parse_double(fr->kind == SC_YSEQ ? fr->items[k] : fr, &fractions[k]);
    if (to) {
      if (!(cfg->sizes[receiver] < cfg->sizes[p]))
        return FAIL_AT(c, to, "breakage.fragments.to: the receiver %s (d = %s) is not finer than the parent %s (d = %s)",
                       cfg->names[receiver], nt(cfg->sizes[receiver]).s, cfg->names[p], nt(cfg->sizes[p]).s);
      cfg->fragments[(size_t)receiver * n + p] = 1;
      continue;
    }
    double sum = 0;
    for (int r = 0; r < n; r++) {
      const double b = cfg->fragments[(size_t)r * n + p];
      sum += b;
      if (b != 0 && !(cfg->sizes[r] < cfg->sizes[p]))
        return FAIL_AT(c, matrix->items[r]->items[p],
                       "breakage.fragments.matrix[%d][%d] = %s sends volume from %s (d = %s) to %s (d = %s), which is not finer",
                       r + 1, p + 1, nt(b).s, cfg->names[p], nt(cfg->sizes[p]).s, cfg->names[r], nt(cfg->sizes[r]).s);
    }
    if (fabs(sum - 1) > 1e-12)
      return FAIL_AT(c, matrix, "breakage.fragments.matrix: the column of parent %s sums to %s; each parent's column must sum to 1",
                     cfg->names[p], nt(sum).s);
  }
  return SC_OK;
}

static sc_status build_breakage(ctx_t *c, sc_scene *s) {
  sc_config *cfg = &s->cfg;
  sc_ynode *br = sc_ynode_get(s->tree, "breakage");
  if (!br) return SC_OK;
  const int n = cfg->n;
  const sc_ynode *frag = sc_ynode_get(br, "fragments"), *events = sc_ynode_get(br, "events");
  const sc_ynode *rates = sc_ynode_get(br, "rates");
  const sc_ynode *to = sc_ynode_get(frag, "to"), *matrix = sc_ynode_get(frag, "matrix");
  if (!!to == !!matrix) return FAIL_AT(c, frag, "breakage.fragments needs exactly one of to and matrix");
  if (!events && !rates) return FAIL_AT(c, br, "breakage needs events, rates or both");
  static const sc_ynode no_events = {.kind = SC_YSEQ};
  if (!events) events = &no_events;
  cfg->fragments = calloc((size_t)n * n, sizeof *cfg->fragments);
  size_t total = 0;
  for (size_t e = 0; e < events->len; e++) {
    const sc_ynode *from = sc_ynode_get(events->items[e], "from"), *sp = sc_ynode_get(events->items[e], "species");
    total += (from ? from->len : 0) + (sp ? sp->len : 0);
  }
  s->trigger_sigma = malloc((total + 1) * sizeof *s->trigger_sigma);
  cfg->triggers = malloc((events->len + 1) * sizeof *cfg->triggers);
  if (!s->trigger_sigma || !cfg->triggers) return FAIL_AT(c, br, "out of memory");
  s->event_parents = malloc((total + 1) * sizeof *s->event_parents);
  s->event_fractions = malloc((total + 1) * sizeof *s->event_fractions);
  if (!cfg->fragments || !s->event_parents || !s->event_fractions) return FAIL_AT(c, br, "out of memory");
  int receiver = -1;
  if (to) {
    receiver = species_index(cfg, to->text);
    if (receiver < 0) return FAIL_AT(c, to, "breakage.fragments.to: no species '%s' (give a name or a 1-based index)", to->text);
  } else {
    const sc_status st = read_square(c, matrix, "breakage.fragments.matrix", n, cfg->fragments);
    if (st) return st;
  }
  /* the listed events, expanded into instances */
  size_t used = 0, ninst = 0, cap = 16;
  cfg->events = malloc(cap * sizeof *cfg->events);
  if (!cfg->events) return FAIL_AT(c, br, "out of memory");
  for (size_t e = 0; e < events->len; e++) {
    const sc_ynode *ev = events->items[e];
    const sc_ynode *at = sc_ynode_get(ev, "at"), *every = sc_ynode_get(ev, "every");
    const sc_ynode *from = sc_ynode_get(ev, "from"), *fr = sc_ynode_get(ev, "fraction");
    const sc_ynode *when = sc_ynode_get(ev, "when");
    if (when && !strcmp(when->text, "reversal")) {
      if (at || every || sc_ynode_get(ev, "species") || sc_ynode_get(ev, "strength"))
        return FAIL_AT(c, ev, "breakage.events[%zu]: when: reversal takes from and fraction (not at, every, species or strength)", e);
      if (strcmp(cfg->velocity_profile, "cyclic") && strcmp(cfg->velocity_profile, "table"))
        return FAIL_AT(c, when, "when: reversal needs a velocity with sign changes (velocity.profile: cyclic or table); this scene's is %s",
                       cfg->velocity_profile);
      if (!from) return FAIL_AT(c, ev, "breakage.events[%zu]: when: reversal needs from (the parents)", e);
      const int np = (int)from->len;
      int *parents = s->event_parents + used;
      double *fractions = s->event_fractions + used;
      const sc_status st = read_parents(c, cfg, e, "from", from, fr, to, matrix, receiver, parents, fractions);
      if (st) return st;
      used += (size_t)np;
      cfg->triggers[cfg->ntriggers++] = (sc_trigger){(int)e, np, parents, fractions, NULL, 1};
      continue;
    }
    if (when) {
      /* state-triggered: when: load */
      const sc_ynode *sp = sc_ynode_get(ev, "species"), *str = sc_ynode_get(ev, "strength");
      if (at || every || from || sc_ynode_get(ev, "from_time") || sc_ynode_get(ev, "until"))
        return FAIL_AT(c, ev, "breakage.events[%zu]: when: load takes species, strength and fraction (not at, every or from)", e);
      if (!sp || !str) return FAIL_AT(c, ev, "breakage.events[%zu]: when: load needs species and strength", e);
      const int ns = (int)sp->len;
      int *species = s->event_parents + used;
      double *fractions = s->event_fractions + used, *sigma = s->trigger_sigma + used;
      const sc_status st = read_parents(c, cfg, e, "species", sp, fr, to, matrix, receiver, species, fractions);
      if (st) return st;
      const double sref = num(str, "sigma_ref"), dref = num(str, "d_ref"), wm = num(str, "weibull_m");
      for (int k = 0; k < ns; k++) sigma[k] = sref * pow(cfg->sizes[species[k]] / dref, -3 / wm);
      used += (size_t)ns;
      cfg->triggers[cfg->ntriggers++] = (sc_trigger){(int)e, ns, species, fractions, sigma, 0};
      continue;
    }
    if (!from) return FAIL_AT(c, ev, "breakage.events[%zu] needs from (the parents) or when: load", e);
    if (!!at == !!every) return FAIL_AT(c, ev, "breakage.events[%zu] needs exactly one of at and every", e);
    if (at && (sc_ynode_get(ev, "from_time") || sc_ynode_get(ev, "until")))
      return FAIL_AT(c, ev, "breakage.events[%zu]: from_time and until go with every, not with at", e);
    int *parents = s->event_parents + used;
    double *fractions = s->event_fractions + used;
    const int np = (int)from->len;
    const sc_status pst = read_parents(c, cfg, e, "from", from, fr, to, matrix, receiver, parents, fractions);
    if (pst) return pst;
    used += (size_t)np;
    /* the times */
    size_t nt_ = 0;
    double start = 0, step = 0, until = 0;
    if (every) {
      step = num(ev, "every");
      start = sc_ynode_get(ev, "from_time") ? num(ev, "from_time") : step;
      until = sc_ynode_get(ev, "until") ? num(ev, "until") : cfg->t_end;
      const double count = floor((until - start) / step * (1 + 1e-12) + 1e-9) + 1;
      if (count > 1e6) return FAIL_AT(c, every, "breakage.events[%zu] would fire %s times; at most 1e6", e, nt(count).s);
      nt_ = count > 0 ? (size_t)count : 0;
    } else {
      nt_ = at->len;
    }
    for (size_t j = 0; j < nt_; j++) {
      const double t = every ? start + (double)j * step : 0;
      double tv = t;
      const sc_ynode *mark = every ? every : at->items[j];
      if (!every) parse_double(at->items[j], &tv);
      if (!(tv > 0) || tv > cfg->t_end * (1 + 1e-12))
        return FAIL_AT(c, mark, "breakage.events[%zu]: an event at t = %s is outside (0, t_end = %s]", e, nt(tv).s,
                       nt(cfg->t_end).s);
      if (cfg->method == SC_METHOD_HEUN && !is_multiple(tv, cfg->dt))
        return FAIL_AT(c, mark, "breakage.events[%zu]: t = %s is not a whole multiple of solver.dt = %s (heun applies events at step boundaries)",
                       e, nt(tv).s, nt(cfg->dt).s);
      if (ninst == cap) {
        cap *= 2;
        sc_event *ne = realloc(cfg->events, cap * sizeof *ne);
        if (!ne) return FAIL_AT(c, br, "out of memory");
        cfg->events = ne;
      }
      cfg->events[ninst++] = (sc_event){tv, (int)e, np, parents, fractions};
    }
  }
  qsort(cfg->events, ninst, sizeof *cfg->events, cmp_event);
  cfg->nevents = (int)ninst;
  if (!rates) return SC_OK;
  /* continuous rates: every class with a fragment column breaks */
  if (to)
    for (int p = 0; p < n; p++)
      if (cfg->sizes[p] > cfg->sizes[receiver]) cfg->fragments[(size_t)receiver * n + p] = 1;
  cfg->rate_parent = calloc((size_t)n, sizeof *cfg->rate_parent);
  cfg->strength = malloc((size_t)n * sizeof *cfg->strength);
  if (!cfg->rate_parent || !cfg->strength) return FAIL_AT(c, rates, "out of memory");
  for (int p = 0; p < n; p++) {
    double sum = 0;
    for (int r = 0; r < n; r++) {
      const double b = cfg->fragments[(size_t)r * n + p];
      sum += b;
      if (matrix && b != 0 && !(cfg->sizes[r] < cfg->sizes[p]))
        return FAIL_AT(c, matrix->items[r]->items[p], "breakage.fragments.matrix[%d][%d] sends volume from %s to %s, which is not finer",
                       r + 1, p + 1, cfg->names[p], cfg->names[r]);
    }
    if (sum != 0 && fabs(sum - 1) > 1e-12)
      return FAIL_AT(c, matrix ? matrix : frag, "breakage.fragments: the column of %s sums to %s; with rates every column sums to 0 or 1",
                     cfg->names[p], nt(sum).s);
    cfg->rate_parent[p] = sum != 0;
  }
  const sc_ynode *str = sc_ynode_get(rates, "strength");
  cfg->rate_k0 = num(rates, "k0");
  cfg->rate_exponent = num(rates, "exponent");
  const double sref = num(str, "sigma_ref"), dref = num(str, "d_ref"), wm = num(str, "weibull_m");
  for (int p = 0; p < n; p++) cfg->strength[p] = sref * pow(cfg->sizes[p] / dref, -3 / wm);
  cfg->has_rates = 1;
  return SC_OK;
}

/* ---- public ---- */

static int push_origin(sc_scene *s, char *o) {
  char **p = realloc(s->origins, (s->norigins + 1) * sizeof *p);
  if (!p) return -1;
  s->origins = p;
  s->origins[s->norigins++] = o;
  return 0;
}

/* The common end of loading: --set overrides, the key table, the config. */
static sc_status finish(ctx_t *c, sc_scene *s, sc_status st, const char *const *sets, size_t nsets, sc_scene **out) {
  for (size_t i = 0; !st && i < nsets; i++) {
    char *so = NULL;
    st = apply_set(c, s->tree, sets[i], &so);
    if (so && push_origin(s, so)) {
      free(so);
      st = failf(c, "--set", 1, 1, "out of memory");
    }
  }
  if (!st) st = check_map(c, s->tree, "");
  if (!st) st = build_config(c, s);
  if (st) {
    sc_scene_free(&s);
    return st;
  }
  *out = s;
  return SC_OK;
}

sc_status sc_scene_load_text(const char *text, size_t len, const char *origin, const char *const *sets,
                             size_t nsets, sc_scene **out, char *err, size_t errlen) {
  ctx_t c = {err, errlen};
  *out = NULL;
  sc_scene *s = calloc(1, sizeof *s);
  char *o = s ? malloc(strlen(origin) + 1) : NULL;
  if (!o || push_origin(s, o)) {
    free(o);
    sc_scene_free(&s);
    snprintf(err, errlen, "%s: out of memory", origin);
    return SC_ERR_SCENE;
  }
  strcpy(o, origin);
  sc_status st = SC_OK;
  s->tree = sc_ynode_parse(text, len, o, err, errlen);
  if (!s->tree) st = SC_ERR_SCENE;
  else if (s->tree->kind != SC_YMAP)
    st = FAIL_AT(&c, s->tree, "a scene is a mapping of keys (name, species, params, grid, initial, time, solver, output)");
  return finish(&c, s, st, sets, nsets, out);
}

sc_status sc_scene_reload(const sc_scene *base, const char *const *sets, size_t nsets, sc_scene **out, char *err,
                          size_t errlen) {
  ctx_t c = {err, errlen};
  *out = NULL;
  sc_scene *s = calloc(1, sizeof *s);
  const size_t len = strlen(base->cfg.name) + 32;
  char *o = s ? malloc(len) : NULL;
  if (!o || push_origin(s, o)) {
    free(o);
    sc_scene_free(&s);
    snprintf(err, errlen, "out of memory");
    return SC_ERR_SCENE;
  }
  snprintf(o, len, "<resolved scene %s>", base->cfg.name);
  sc_status st = SC_OK;
  s->tree = sc_ynode_clone(base->tree, o);
  if (!s->tree) st = failf(&c, o, 1, 1, "out of memory");
  return finish(&c, s, st, sets, nsets, out);
}

#include "default_scene.h" /* generated from cases/default.yaml */

sc_status sc_scene_load(const char *path, const char *const *sets, size_t nsets, sc_scene **out, char *err,
                        size_t errlen) {
  if (!path)
    return sc_scene_load_text((const char *)sc_default_scene, sizeof sc_default_scene, "<default scene: cases/default.yaml>", sets, nsets, out, err,
                              errlen);
  *out = NULL;
  FILE *f = fopen(path, "rb");
  if (!f) {
    snprintf(err, errlen, "%s: cannot open the scene file: %s", path, strerror(errno));
    return SC_ERR_SCENE;
  }
  const size_t cap = 16u << 20;
  char *buf = malloc(cap);
  size_t len = buf ? fread(buf, 1, cap, f) : 0;
  const int too_big = buf && len == cap;
  const int bad = !buf || ferror(f);
  fclose(f);
  if (bad || too_big) {
    free(buf);
    snprintf(err, errlen, "%s: %s", path, too_big ? "scene file larger than 16 MiB" : "cannot read the scene file");
    return SC_ERR_SCENE;
  }
  sc_status st = sc_scene_load_text(buf, len, path, sets, nsets, out, err, errlen);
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
  free(s->event_parents);
  free(s->event_fractions);
  free(s->vtable.t);
  free(s->vtable.z);
  free(s->vtable.u);
  free(s);
  *scene = NULL;
}

const sc_config *sc_scene_config(const sc_scene *scene) { return &scene->cfg; }

void sc_species_by_size(const sc_config *cfg, int *order, int descending) {
  for (int k = 0; k < cfg->n; k++) order[k] = k;
  for (int a = 1; a < cfg->n; a++) /* insertion sort: n is small, and it keeps ties in order */
    for (int b = a; b > 0; b--) {
      const double x = cfg->sizes[order[b]], y = cfg->sizes[order[b - 1]];
      if (!(descending ? x > y : x < y)) break;
      const int tmp = order[b];
      order[b] = order[b - 1];
      order[b - 1] = tmp;
    }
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
  /* find the node of the dotted path, or the deepest map on it */
  const sc_ynode *node = s->tree;
  char key[128];
  for (const char *p = path; *p;) {
    const char *dot = strchr(p, '.');
    const size_t len = dot ? (size_t)(dot - p) : strlen(p);
    if (len >= sizeof key) break;
    memcpy(key, p, len);
    key[len] = 0;
    const sc_ynode *next = sc_ynode_get(node, key);
    if (!next) break;
    node = next;
    p += len + (dot ? 1 : 0);
  }
  int k = snprintf(err, errlen, "%s:%d:%d: error: ", node->origin, node->line, node->col);
  if (k < 0) k = 0;
  if ((size_t)k < errlen) {
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(err + k, errlen - (size_t)k, fmt, ap);
    va_end(ap);
  }
  return SC_ERR_SCENE;
}
