/* The species section: grain sizes, names, and the segregation matrix B,
 * from the cubic size-ratio law (eq. 4.1, physics/bmatrix.c) or given
 * (antisymmetric, model.md section 2). */
#include <ctype.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "physics/bmatrix.h"
#include "reader.h"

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
        return FAIL_AT(c, names->items[k], "species name '%s' has '%c'; names may contain letters, digits and _ . + -",
                       cfg->names[k], *p);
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
    sc_bmatrix_from_sizes(n, s->sizes, sc_scene_num(law, "alpha"), sc_scene_num(law, "s0"), cfg->B);
  }

  for (size_t e = 0; e < (size_t)n * n; e++)
    if (!isfinite(cfg->B[e]))
      return FAIL_AT(c, bsource, "the segregation matrix has a non-finite entry B[%zu][%zu] = %g (check the law and sizes)",
                     e / n + 1, e % n + 1, cfg->B[e]);
  *bsource_out = bsource;
  return SC_OK;
}
