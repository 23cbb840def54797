/* The grid and initial sections: nz cells over the height, nx columns over
 * the periodic length lx, and the initial volume fractions of every cell
 * (uniform phi, bottom-up layers, or a CSV field; patches on top). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <unistd.h>

#include "reader.h"

/* ---- grid ---- */

sc_status sc_read_grid(sc_read_ctx *c, sc_scene *s) {
  sc_config *cfg = &s->cfg;
  const sc_ynode *grid = sc_ynode_get(s->tree, "grid");
  long nz, nx;
  sc_scene_parse_long(sc_ynode_get(grid, "nz"), &nz);
  sc_scene_parse_long(sc_ynode_get(grid, "nx"), &nx);
  cfg->nz = (int)nz;
  cfg->nx = (int)nx;
  cfg->lx = sc_scene_num(grid, "lx");
  if ((double)nz * (double)nx > 1e8)
    return FAIL_AT(c, sc_ynode_get(grid, "nx"), "grid.nz * grid.nx = %s cells; at most 1e8 are allowed", sc_nt((double)nz * (double)nx).s);
  cfg->ncells = nz * nx;
  /* what the run will need, before anything is allocated (the initial
   * state alone is ncells x n doubles): refused beyond the machine's memory */
  const sc_ynode *method = sc_ynode_get(sc_ynode_get(s->tree, "solver"), "method");
  const int n = cfg->n, implicit = !strcmp(method->text, "imex") || !strcmp(method->text, "bdf");
  const double per_cell = sc_memory_per_cell(n, method->text);
  const double need = per_cell * (double)cfg->ncells, have = sc_physical_memory();
  if (have > 0 && need > have)
    return FAIL_AT(c, sc_ynode_get(grid, nx > 1 ? "nx" : "nz"),
                   "grid.nz * grid.nx = %s cells of %d species need about %.3g GB with method %s (%.0f bytes per cell%s, "
                   "docs/performance.md); this machine has %.3g GB of memory",
                   sc_nt((double)cfg->ncells).s, n, need / 1e9, method->text, per_cell,
                   implicit ? ", the Newton matrix's blocks growing as n^2" : "", have / 1e9);
  return SC_OK;
}

/* ---- initial state ---- */

static sc_status read_initial_field(sc_read_ctx *c, sc_scene *s, const sc_ynode *mark, const char *path) {
  sc_config *cfg = &s->cfg;
  const int n = cfg->n;
  sc_csvgrid g;
  if (sc_scene_read_csv(c, mark, "initial.field", path, &g)) return SC_ERR_SCENE;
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
      st = sc_scene_failf(c, path, 1, 1, "no column '%s'; the header needs column, cell and every species name",
                 k == 0 ? "column" : k == 1 ? "cell" : cfg->names[k - 2]);
      goto done;
    }
  for (long r = 0; r < g.nrows; r++) {
    const double *row = g.value + (size_t)r * g.ncols;
    const int *where = g.col + (size_t)r * g.ncols; /* character columns of the cells */
    const double j = row[col[0]], i = row[col[1]];
    const int jbad = j != floor(j) || j < 0 || j >= cfg->nx;
    if (jbad || i != floor(i) || i < 0 || i >= cfg->nz) {
      st = sc_scene_failf(c, path, (int)g.line[r], where[col[jbad ? 0 : 1]],
                 "column %g, cell %g is not a cell of the grid (column 0..%d, cell 0..%d)", j, i, cfg->nx - 1, cfg->nz - 1);
      goto done;
    }
    const long k = (long)j * cfg->nz + (long)i;
    if (seen[k]) {
      st = sc_scene_failf(c, path, (int)g.line[r], where[col[0]], "column %g, cell %g is given twice", j, i);
      goto done;
    }
    seen[k] = 1;
    double sum = 0;
    for (int q = 0; q < n; q++) {
      const double v = row[col[q + 2]];
      if (!(v >= 0 && v <= 1)) {
        st = sc_scene_failf(c, path, (int)g.line[r], where[col[q + 2]], "%s = %s is outside [0, 1]", cfg->names[q], sc_nt(v).s);
        goto done;
      }
      cfg->phi0[(size_t)k * n + q] = v;
      sum += v;
    }
    if (fabs(sum - 1) > 1e-9) {
      st = sc_scene_failf(c, path, (int)g.line[r], where[col[2]], "the fractions sum to %s; they must sum to 1 within 1e-9", sc_nt(sum).s);
      goto done;
    }
  }
  if (g.nrows != cfg->ncells)
    st = sc_scene_failf(c, path, 1, 1, "%ld rows for %ld cells (nx %d x nz %d); every cell must be given once", g.nrows, cfg->ncells,
               cfg->nx, cfg->nz);
done:
  free(col);
  free(seen);
  sc_csvgrid_free(&g);
  return st;
}

sc_status sc_read_initial(sc_read_ctx *c, sc_scene *s) {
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
    const sc_status st = sc_scene_resolve_file(c, s, init, "field", &path);
    if (st) return st;
    cfg->input_files[0] = path;
    return read_initial_field(c, s, sc_ynode_get(init, "field"), path);
  }
  if (phi) {
    sc_status st = sc_scene_read_phi(c, phi, n, "initial.phi", cfg->phi0);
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
      tops[l] = sc_scene_num(L, "top");
      char what[64];
      snprintf(what, sizeof what, "initial.layers[%zu].phi", l);
      st = sc_scene_read_phi(c, sc_ynode_get(L, "phi"), n, what, lphi + l * n);
      if (!st && l > 0 && !(tops[l] > tops[l - 1]))
        st = FAIL_AT(c, sc_ynode_get(L, "top"), "initial.layers[%zu].top = %s must be above the layer below (%s); list layers bottom-up",
                     l, sc_nt(tops[l]).s, sc_nt(tops[l - 1]).s);
    }
    if (!st && tops[layers->len - 1] < 1)
      st = FAIL_AT(c, sc_ynode_get(layers->items[layers->len - 1], "top"),
                   "the last layer's top is %s; it must reach the top plate (top: 1)", sc_nt(tops[layers->len - 1]).s);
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
      sc_scene_parse_double(xs->items[k], &x[k]);
      sc_scene_parse_double(zs->items[k], &z[k]);
    }
    if (!(x[0] < x[1]) || x[0] < 0 || x[1] > cfg->lx * (1 + 1e-12)) {
      st = FAIL_AT(c, xs, "initial.patches[%zu].x = [%s, %s] must be an increasing pair within [0, lx = %s]", p, sc_nt(x[0]).s,
                   sc_nt(x[1]).s, sc_nt(cfg->lx).s);
      break;
    }
    if (!(z[0] < z[1])) {
      st = FAIL_AT(c, zs, "initial.patches[%zu].z = [%s, %s] must be an increasing pair within [0, 1]", p, sc_nt(z[0]).s, sc_nt(z[1]).s);
      break;
    }
    char what[64];
    snprintf(what, sizeof what, "initial.patches[%zu].phi", p);
    st = sc_scene_read_phi(c, sc_ynode_get(P, "phi"), n, what, pphi);
    long hits = 0;
    for (long j = 0; j < cfg->nx && !st; j++)
      for (long i = 0; i < nz; i++) {
        const double xc = ((double)j + 0.5) * dx, zc = ((double)i + 0.5) * dz;
        if (xc < x[0] || xc >= x[1] || zc < z[0] || zc >= z[1]) continue;
        memcpy(cfg->phi0 + (j * nz + i) * n, pphi, (size_t)n * sizeof *pphi);
        hits++;
      }
    if (!st && !hits)
      st = FAIL_AT(c, P, "initial.patches[%zu] holds no cell centre (cells are %s wide and %s high)", p, sc_nt(dx).s, sc_nt(dz).s);
  }
  free(pphi);
  return st;
}
