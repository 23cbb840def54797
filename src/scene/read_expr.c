/* Constants and expressions (docs/scenes.md, "Expressions"): the top-level
 * constants every expression may use, and the compiling of an expression
 * with its errors placed at the character of the YAML string where they are. */
#include <ctype.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "numerics/speed.h"
#include "physics/pressure.h"
#include "physics/velocity.h"
#include "reader.h"

/* names that would change what muparser reads: its functions and its own constants */
static const char *const reserved[] = {"sin", "cos", "tan", "asin", "acos", "atan", "sinh", "cosh", "tanh", "asinh",
                                       "acosh", "atanh", "exp", "ln", "log", "log2", "log10", "sqrt", "abs", "sign",
                                       "rint", "min", "max", "sum", "avg", "_pi", "_e"};

sc_status sc_read_constants(sc_read_ctx *c, sc_scene *s) {
  const sc_ynode *map = sc_ynode_get(s->tree, "constants");
  const int nuser = map ? (int)map->len : 0;
  s->cnames = malloc((size_t)(nuser + 2) * sizeof *s->cnames);
  s->cvalues = malloc((size_t)(nuser + 2) * sizeof *s->cvalues);
  if (!s->cnames || !s->cvalues) return FAIL_AT(c, s->tree, "out of memory");
  s->cnames[0] = "pi", s->cvalues[0] = M_PI;
  s->cnames[1] = "e", s->cvalues[1] = M_E;
  s->nconst = 2;
  for (int k = 0; k < nuser; k++) {
    const char *name = map->keys[k];
    const int line = map->key_line[k], col = map->key_col[k];
    const char *origin = map->items[k]->origin;
    int ok = isalpha((unsigned char)name[0]) != 0;
    for (const char *p = name; *p && ok; p++) ok = isalnum((unsigned char)*p) || *p == '_';
    if (!ok)
      return sc_scene_failf(c, origin, line, col,
                            "constants: '%s' is not a name (a letter, then letters, digits or _)", name);
    if (!strcmp(name, "pi") || !strcmp(name, "e"))
      return sc_scene_failf(c, origin, line, col, "constants: '%s' is predefined (%s) and cannot be given", name,
                            name[0] == 'p' ? "3.14159..." : "2.71828...");
    for (size_t r = 0; r < sizeof reserved / sizeof reserved[0]; r++)
      if (!strcmp(name, reserved[r]))
        return sc_scene_failf(c, origin, line, col, "constants: '%s' is the name of a function; choose another", name);
    s->cnames[s->nconst] = name;
    sc_scene_parse_double(map->items[k], &s->cvalues[s->nconst]);
    s->nconst++;
  }
  return SC_OK;
}

static sc_status keep(sc_read_ctx *c, sc_scene *s, const sc_ynode *mark, sc_expr *e) {
  sc_expr **p = realloc(s->exprs, (size_t)(s->nexprs + 1) * sizeof *p);
  if (!p) {
    sc_expr_free(e);
    return FAIL_AT(c, mark, "out of memory");
  }
  s->exprs = p;
  s->exprs[s->nexprs++] = e;
  return SC_OK;
}

/* The column of character pos of a scalar's text: after the opening quote
 * of a quoted one. A text over several lines (folded or a block scalar)
 * cannot be mapped back character for character: its start then. */
static int text_col(const sc_ynode *n, int pos) {
  if (pos < 0 || strchr(n->text, '\n') || n->line <= 0) return n->col;
  return n->col + (n->quoted ? 1 : 0) + pos;
}

sc_status sc_scene_expr(sc_read_ctx *c, sc_scene *s, const sc_ynode *node, const char *key, int nvars,
                        const char *const *vars, sc_expr **out) {
  /* a constant named like a variable would hide it: refused at the constant */
  const sc_ynode *map = sc_ynode_get(s->tree, "constants");
  for (int k = 0; map && k < (int)map->len; k++)
    for (int v = 0; v < nvars; v++)
      if (!strcmp(map->keys[k], vars[v])) {
        char list[128] = "";
        for (int q = 0; q < nvars; q++)
          snprintf(list + strlen(list), sizeof list - strlen(list), "%s%s", q ? ", " : "", vars[q]);
        return sc_scene_failf(c, map->items[k]->origin, map->key_line[k], map->key_col[k],
                              "constants: '%s' shadows the variable %s of %s (its variables: %s); rename the constant",
                              vars[v], vars[v], key, list);
      }
  int pos;
  char msg[768];
  sc_expr *e = sc_expr_compile(node->text, nvars, vars, s->nconst, s->cnames, s->cvalues, &pos, msg, sizeof msg);
  if (!e) {
    if (pos >= 0 && strchr(node->text, '\n'))
      return FAIL_AT(c, node, "%s: at character %d of \"%s\": %s", key, pos + 1, node->text, msg);
    return sc_scene_failf(c, node->origin, node->line, text_col(node, pos), "%s: %s", key, msg);
  }
  *out = e;
  return keep(c, s, node, e);
}

sc_status sc_scene_family_expr(sc_read_ctx *c, sc_scene *s, const sc_ynode *mark, const char *text, int nvars,
                               const char *const *vars, int nconst, const char *const *cnames, const double *cvalues,
                               sc_expr **out) {
  int pos;
  char msg[768];
  sc_expr *e = sc_expr_compile(text, nvars, vars, nconst, cnames, cvalues, &pos, msg, sizeof msg);
  if (!e) return FAIL_AT(c, mark, "%s", msg); /* only the module can be missing */
  *out = e;
  return keep(c, s, mark, e);
}

/* params.D over the samples: the interior faces (every k-th on a grid of
 * more than 1024 cells), times evenly over [0, t_end] (about 5 x 10^4
 * points with the mean sizes), the shear rate of the velocity there, and 9
 * mean sizes from the smallest grain to the largest. */
static sc_status check_diffusivity(sc_read_ctx *c, sc_scene *s) {
  sc_config *cfg = &s->cfg;
  const sc_ynode *mark = sc_ynode_get(sc_ynode_get(s->tree, "params"), "D");
  double dmin = cfg->sizes[0], dmax = cfg->sizes[0];
  for (int k = 1; k < cfg->n; k++) dmin = fmin(dmin, cfg->sizes[k]), dmax = fmax(dmax, cfg->sizes[k]);
  const double t_end = sc_scene_num(sc_ynode_get(s->tree, "time"), "t_end");
  const int stride = cfg->nz > 1024 ? cfg->nz / 1024 : 1, nd = 9;
  const int nfaces = (cfg->nz - 1 + stride - 1) / stride;
  int nt = 50000 / (nfaces * nd);
  nt = nt < 17 ? 17 : nt > 4097 ? 4097 : nt;
  double Dmax = 0;
  for (int q = 0; q < nt; q++) {
    const double t = t_end * q / (nt - 1);
    for (int i = stride; i < cfg->nz; i += stride) {
      const double z = (double)i / cfg->nz;
      const double g = cfg->velocity.kind == SC_VEL_NONE ? 0 : fabs(sc_velocity_dudz(&cfg->velocity, z, t));
      for (int k = 0; k < nd; k++) {
        const double dbar = dmin + (dmax - dmin) * k / (nd - 1), x[4] = {z, t, g, dbar};
        const double D = sc_expr_eval(cfg->D_law, x);
        if (!(D >= 0) || !isfinite(D))
          return FAIL_AT(c, mark,
                         "params.D = %g at z = %s, t = %s, gamma_dot = %s, dbar = %s: a diffusivity must be a finite "
                         "number >= 0",
                         D, sc_nt(z).s, sc_nt(t).s, sc_nt(g).s, sc_nt(dbar).s);
        Dmax = fmax(Dmax, D);
      }
    }
  }
  cfg->D_law_max = 1.1 * Dmax;
  return SC_OK;
}

/* A state of the simplex for the partition's samples: q < n its corners,
 * then the midpoints of its edges, its centre, then states spread over it
 * (normalised exponentials of a fixed sequence). 0 when q is past them all. */
static int simplex_state(int n, int q, double *phi, unsigned long *seed) {
  const int edges = n * (n - 1) / 2;
  for (int k = 0; k < n; k++) phi[k] = 0;
  if (q < n) {
    phi[q] = 1;
    return 1;
  }
  q -= n;
  if (q < edges) {
    int a = 0, b = 1;
    for (int r = 0; r < q; r++)
      if (++b == n) b = ++a + 1;
    phi[a] = phi[b] = 0.5;
    return 1;
  }
  q -= edges;
  if (q == 0) {
    for (int k = 0; k < n; k++) phi[k] = 1.0 / n;
    return 1;
  }
  if (q > 256) return 0;
  double sum = 0;
  for (int k = 0; k < n; k++) {
    *seed = *seed * 6364136223846793005ul + 1442695040888963407ul;
    const double u = ((double)(*seed >> 11) + 0.5) / 9007199254740992.0;
    phi[k] = -log(u);
    sum += phi[k];
  }
  for (int k = 0; k < n; k++) phi[k] /= sum;
  return 1;
}

/* flux.stress_partition over the simplex at the smallest, middle and largest
 * shear-rate factor: finite, a positive sum, every f^nu in [0, 1]; the
 * largest spectral radius of df/dphi (its eigenvalues are those of the
 * pressure diffusion; the normalisation adds the eigenvalue 0, left
 * eigenvector (1, ..., 1), as sum f = 1 at every state) */
static sc_status check_partition(sc_read_ctx *c, sc_scene *s) {
  sc_config *cfg = &s->cfg;
  const int n = cfg->n;
  const sc_ynode *mark = sc_ynode_get(sc_ynode_get(sc_ynode_get(s->tree, "flux"), "stress_partition"), "expression");
  const sc_physics ph = {n, n, cfg->B, cfg->C, cfg->D, cfg->P0};
  double *buf = malloc((size_t)(5 * n + 2 * n * n) * sizeof *buf);
  sc_eigen_work *ew = sc_eigen_work_new(n);
  if (!buf || !ew) {
    free(buf);
    sc_eigen_work_free(ew);
    return FAIL_AT(c, mark, "out of memory");
  }
  double *phi = buf, *F = phi + n, *f = F + n, *w = f + n, *J = w + 2 * n, *A = J + (size_t)n * n;
  double slo = 1, shi = 1;
  if (cfg->shear_rate_B) {
    slo = cfg->shear_factor ? sc_expr_eval1(cfg->shear_factor, 0) : cfg->B0;
    shi = cfg->bscale_max;
  }
  const double scales[3] = {slo, (slo + shi) / 2, shi};
  unsigned long seed = 12345;
  double bound = 0;
  sc_status st = SC_OK;
  for (int q = 0; !st && simplex_state(n, q, phi, &seed); q++)
    for (int r = 0; r < 3 && !st; r++) {
      const double S = sc_partition_law(cfg->partition, &ph, cfg->sizes, phi, scales[r], F, f, J, w);
      char state[256] = "[";
      for (int k = 0; k < n && strlen(state) < sizeof state - 32; k++)
        snprintf(state + strlen(state), sizeof state - strlen(state), "%s%.4g", k ? ", " : "", phi[k]);
      strcat(state, "]");
      if (!isfinite(S) || !(S > 0)) {
        st = FAIL_AT(c, mark, "flux.stress_partition: the sum of F over the species is %g at phi = %s%s%s; it must be "
                              "a finite number > 0", S, state, cfg->shear_rate_B ? ", shear-rate factor " : "",
                     cfg->shear_rate_B ? sc_nt(scales[r]).s : "");
        break;
      }
      for (int nu = 0; nu < n && !st; nu++) {
        if (!(f[nu] >= -1e-12 && f[nu] <= 1 + 1e-12))
          st = FAIL_AT(c, mark, "flux.stress_partition gives f = %g for species %s at phi = %s%s%s: a partition must lie "
                                "in [0, 1]", f[nu], cfg->names[nu], state, cfg->shear_rate_B ? ", shear-rate factor " : "",
                       cfg->shear_rate_B ? sc_nt(scales[r]).s : "");
        double row = 0;
        for (int k = 0; k < n; k++) row += fabs(J[(size_t)nu * n + k]);
        if (!isfinite(row) && !st)
          st = FAIL_AT(c, mark, "flux.stress_partition: its derivative is not finite for species %s at phi = %s",
                       cfg->names[nu], state);
      }
      if (st) break;
      memcpy(A, J, (size_t)n * n * sizeof *A); /* the transpose: the same eigenvalues */
      double rho = sc_spectral_radius(ew, A);
      if (!(rho >= 0)) rho = sc_gershgorin_bound(n, J);
      bound = fmax(bound, rho);
    }
  free(buf);
  sc_eigen_work_free(ew);
  cfg->partition_bound = 1.1 * bound;
  return st;
}

sc_status sc_check_laws(sc_read_ctx *c, sc_scene *s) {
  sc_status st = s->cfg.D_law ? check_diffusivity(c, s) : SC_OK;
  if (!st && s->cfg.partition) st = check_partition(c, s);
  return st;
}
