/* The species section: grain sizes, names, and the segregation matrix B,
 * from the cubic size-ratio law (eq. 4.1, physics/bmatrix.c) or given
 * (antisymmetric, model.md section 2). */
#include <ctype.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "physics/bmatrix.h"
#include "physics/expr.h"
#include "output/paths.h"
#include "reader.h"

/* A key of species.law the user gave (not a default the key table added). */
static const sc_ynode *given(const sc_ynode *law, const char *key) {
  const sc_ynode *v = sc_ynode_get(law, key);
  return v && strcmp(v->origin, "default") ? v : NULL;
}

/* B from the law: the cubic family in C (eq. 4.1, physics/bmatrix.c), the
 * others through an expression in s, evaluated at every size ratio of the
 * scene (the only points the law is used at, so the only ones it is checked at). */
static sc_status read_law(sc_read_ctx *c, sc_scene *s, sc_ynode *law, const sc_ynode **bsource) {
  sc_config *cfg = &s->cfg;
  const int n = cfg->n;
  const sc_ynode *expr = sc_ynode_get(law, "expression");
  const char *family = sc_ynode_get(law, "family")->text;
  const sc_ynode *fam = given(law, "family"), *alpha = given(law, "alpha"), *s0 = given(law, "s0");
  static const char *const vars[] = {"s"};
  sc_expr *e = NULL;
  if (expr) {
    const sc_ynode *other = fam ? fam : alpha ? alpha : s0;
    if (other)
      return FAIL_AT(c, other, "species.law: give expression or family/alpha/s0, not both");
    /* the table's defaults do not apply to an expression: not in scene.resolved.yaml either */
    sc_ynode_remove(law, "family");
    sc_ynode_remove(law, "alpha");
    sc_ynode_remove(law, "s0");
    const sc_status st = sc_scene_expr(c, s, expr, "species.law.expression", 1, vars, &e);
    if (st) return st;
    *bsource = expr;
  } else if (!strcmp(family, "cubic")) {
    sc_bmatrix_from_sizes(n, s->sizes, sc_scene_num(law, "alpha"), sc_scene_num(law, "s0"), cfg->B);
    return SC_OK;
  } else {
    if (s0) return FAIL_AT(c, s0, "species.law.s0 goes with family: cubic (this family is %s)", family);
    sc_ynode_remove(law, "s0");
    static const char *const cn[] = {"alpha", "pi", "e"};
    const double cv[] = {sc_scene_num(law, "alpha"), M_PI, M_E};
    /* log: B grows as the logarithm of the size ratio; linear: in proportion to its excess over 1 */
    const char *text = !strcmp(family, "log") ? "alpha*ln(s)" : "alpha*(s-1)";
    const sc_status st = sc_scene_family_expr(c, s, law, text, 1, vars, 3, cn, cv, &e);
    if (st) return st;
  }
  for (int nu = 0; nu < n; nu++)
    for (int mu = 0; mu < n; mu++) {
      const double a = s->sizes[nu], b = s->sizes[mu];
      if (a == b) continue;
      const double r = a > b ? a / b : b / a, bf = sc_expr_eval1(e, r);
      if (!isfinite(bf))
        return FAIL_AT(c, *bsource, "species.law gives Bf(s) = %g at s = %s (species %s and %s): not a finite number",
                       bf, sc_nt(r).s, cfg->names[a > b ? nu : mu], cfg->names[a > b ? mu : nu]);
      cfg->B[(size_t)nu * n + mu] = a > b ? bf : -bf;
    }
  return SC_OK;
}

sc_status sc_read_species(sc_read_ctx *c, sc_scene *s, const sc_ynode **bsource_out) {
  sc_ynode *root = s->tree;
  sc_config *cfg = &s->cfg;
  sc_ynode *sp = sc_ynode_get(root, "species");
  const sc_ynode *sizes = sc_ynode_get(sp, "sizes");
  const int n = (int)sizes->len;
  if (n < 2) return FAIL_AT(c, sizes, "species.sizes has %d entries; at least 2 species are needed", n);
  cfg->n = n;
  s->sizes = malloc((size_t)n * sizeof *s->sizes);
  cfg->B = calloc((size_t)n * n, sizeof *cfg->B);
  cfg->names = calloc((size_t)n, sizeof *cfg->names);
  if (!s->sizes || !cfg->B || !cfg->names) return FAIL_AT(c, sizes, "out of memory");
  for (int k = 0; k < n; k++) sc_scene_parse_double(sizes->items[k], &s->sizes[k]);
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
        return FAIL_AT(c, names->items[k], "species name '%s' has '%.*s'; names may contain letters, digits and _ . + -",
                       cfg->names[k], sc_utf8_char_len(p), p);
    for (int j = 0; j < k; j++)
      if (strcmp(cfg->names[j], cfg->names[k]) == 0)
        return FAIL_AT(c, names->items[k], "species name '%s' is given twice; names must be unique", cfg->names[k]);
    /* the tables' own columns (column.csv, field.csv, a physical scene's units) */
    static const char *const columns[] = {"t", "z", "x", "column", "cell", "t_s", "z_m", "x_m"};
    for (size_t q = 0; q < sizeof columns / sizeof columns[0]; q++)
      if (!strcmp(cfg->names[k], columns[q]))
        return FAIL_AT(c, names->items[k],
                       "species name '%s' is a column of the output tables (t, z, x, column, cell, t_s, z_m, x_m); "
                       "choose another name",
                       cfg->names[k]);
  }

  sc_ynode *law = sc_ynode_get(sp, "law");
  const sc_ynode *Bn = sc_ynode_get(sp, "B");
  const sc_ynode *bsource = Bn;
  if (law && Bn) return FAIL_AT(c, Bn, "species: give either law or B, not both");
  if (Bn) {
    const sc_status st = sc_scene_read_square(c, Bn, "species.B", n, cfg->B);
    if (st) return st;
    for (int i = 0; i < n; i++)
      for (int j = 0; j <= i; j++)
        if (fabs(cfg->B[(size_t)i * n + j] + cfg->B[(size_t)j * n + i]) > 1e-12)
          return FAIL_AT(c, Bn->items[i]->items[j],
                         "species.B is not antisymmetric: B[%d][%d] = %s but B[%d][%d] = %s (need B_ij = -B_ji, zero diagonal)",
                         i + 1, j + 1, sc_nt(cfg->B[(size_t)i * n + j]).s, j + 1, i + 1, sc_nt(cfg->B[(size_t)j * n + i]).s);
  } else {
    if (!law) {
      law = sc_ynode_new_container(SC_YMAP, "default", sp->line, sp->col);
      if (!law || sc_ynode_put(sp, "law", law)) return FAIL_AT(c, sp, "out of memory");
      sc_status st = sc_scene_check_map(c, law, "species.law");
      if (st) return st;
    }
    bsource = strcmp(law->origin, "default") ? law : sizes; /* the law as given, or the sizes it turns into B */
    const sc_status st = read_law(c, s, law, &bsource);
    if (st) return st;
  }

  for (size_t e = 0; e < (size_t)n * n; e++)
    if (!isfinite(cfg->B[e]))
      return FAIL_AT(c, bsource, "the segregation matrix has a non-finite entry B[%zu][%zu] = %g (check the law and sizes)",
                     e / n + 1, e % n + 1, cfg->B[e]);
  *bsource_out = bsource;
  return SC_OK;
}
