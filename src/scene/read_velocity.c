/* The velocity section (model.md section 4): the profile and, for a table,
 * its CSV of u over t and z; then the largest shear-rate factor and the
 * well-posedness bound on |B| that depends on it (model.md section 3). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "physics/expr.h"
#include "physics/velocity.h"
#include "reader.h"

static sc_status read_velocity_table(sc_read_ctx *c, sc_scene *s, const sc_ynode *mark, const char *path) {
  sc_velocity_table *tb = &s->vtable;
  sc_csvgrid g;
  if (sc_scene_read_csv(c, mark, "velocity.file", path, &g)) return SC_ERR_SCENE;
  sc_status st = SC_OK;
  const int nzt = g.ncols - 1;
  if (nzt < 1 || g.nrows < 1) {
    st = sc_scene_failf(c, path, 1, 1, "a velocity table needs a header t, z_1, ..., z_k and at least one row of t, u_1, ..., u_k");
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
      st = sc_scene_failf(c, path, 1, g.header_col[i + 1], "header entry %d, '%s', must be a height in [0, 1] above the one before it",
                 i + 2, g.header[i + 1]);
      goto done;
    }
  }
  for (int k = 0; k < tb->nt; k++) {
    tb->t[k] = g.value[(size_t)k * g.ncols];
    if (k > 0 && !(tb->t[k] > tb->t[k - 1])) {
      st = sc_scene_failf(c, path, (int)g.line[k], 1, "t = %s is not after the row before (%s); times must increase", sc_nt(tb->t[k]).s,
                 sc_nt(tb->t[k - 1]).s);
      goto done;
    }
    memcpy(tb->u + (size_t)k * nzt, g.value + (size_t)k * g.ncols + 1, (size_t)nzt * sizeof *tb->u);
  }
  sc_velocity_table_derive(tb);
done:
  sc_csvgrid_free(&g);
  return st;
}

/* The heights at which an expression profile is checked: the cell centres
 * and the interior faces, every stride-th of them on a tall grid (at most
 * about 2 x 1024), and the plate z = 1 (reversal events read u there). */
static int sample_heights(int nz, double *z, int cap) {
  const int stride = nz > 1024 ? nz / 1024 : 1;
  int k = 0;
  for (int i = 0; i < nz && k + 3 <= cap; i += stride) {
    z[k++] = (i + 0.5) / nz;
    if (i > 0) z[k++] = (double)i / nz;
  }
  z[k++] = 1;
  return k;
}

/* The times at which an expression is checked: [0, t_end] evenly, as many
 * as keep the samples near 2 x 10^4 (at least 65, at most 4097). */
static int sample_times(double t_end, int nheights, int q, double *t) {
  int nt = 20000 / (nheights > 0 ? nheights : 1);
  nt = nt < 65 ? 65 : nt > 4097 ? 4097 : nt;
  if (t) *t = t_end * q / (nt - 1);
  return nt;
}

/* velocity: profile: expression, couette or exponential: u(z, t) as an
 * expression, checked finite at every sample, its largest |u| (with a 10 %
 * margin, as u between samples may exceed them) the x-transport's bound. */
static sc_status read_expression(sc_read_ctx *c, sc_scene *s, sc_ynode *vel, const char *profile) {
  sc_config *cfg = &s->cfg;
  sc_velocity *v = &cfg->velocity;
  static const char *const vars[] = {"z", "t"};
  const sc_ynode *mark = sc_ynode_get(vel, "u");
  sc_status st;
  if (!strcmp(profile, "expression")) {
    if (!mark) return FAIL_AT(c, vel, "velocity: profile: expression needs u (an expression in z and t)");
    st = sc_scene_expr(c, s, mark, "velocity.u", 2, vars, &v->u);
  } else {
    /* couette: simple shear, u linear from the base to the plate; exponential:
     * u decays from the plate over ell, as in dense granular shear flows */
    mark = sc_ynode_get(vel, "profile");
    static const char *const cn[] = {"U", "ell", "pi", "e"};
    const double cv[] = {v->U, sc_scene_num(vel, "ell"), M_PI, M_E};
    st = sc_scene_family_expr(c, s, mark, !strcmp(profile, "couette") ? "U*z" : "U*exp(-(1-z)/ell)", 2, vars, 4,
                              cn, cv, &v->u);
  }
  if (st) return st;
  const double t_end = sc_scene_num(sc_ynode_get(s->tree, "time"), "t_end");
  double zs[2 * 1024 + 8];
  const int nzs = sample_heights(cfg->nz, zs, (int)(sizeof zs / sizeof zs[0]));
  const int nt = sample_times(t_end, nzs, 0, NULL);
  double umax = 0;
  for (int q = 0; q < nt; q++) {
    double t;
    sample_times(t_end, nzs, q, &t);
    for (int i = 0; i < nzs; i++) {
      const double uv = sc_velocity_u(v, zs[i], t);
      if (!isfinite(uv))
        return FAIL_AT(c, mark, "velocity: u = %g at z = %s, t = %s: not a finite number (checked at %d heights x %d times in [0, t_end])",
                       uv, sc_nt(zs[i]).s, sc_nt(t).s, nzs, nt);
      umax = fmax(umax, fabs(uv));
    }
  }
  v->umax = 1.1 * umax;
  return SC_OK;
}

static sc_status read_profile(sc_read_ctx *c, sc_scene *s) {
  sc_config *cfg = &s->cfg;
  sc_ynode *vel = sc_ynode_get(s->tree, "velocity");
  const char *profile = sc_ynode_get(vel, "profile")->text;
  cfg->velocity_profile = profile;
  sc_velocity *v = &cfg->velocity;
  v->kind = !strcmp(profile, "none")         ? SC_VEL_NONE
            : !strcmp(profile, "plug")       ? SC_VEL_PLUG
            : !strcmp(profile, "hyperbolic") ? SC_VEL_HYPERBOLIC
            : !strcmp(profile, "cyclic")     ? SC_VEL_CYCLIC
            : !strcmp(profile, "table")      ? SC_VEL_TABLE
                                             : SC_VEL_EXPRESSION;
  v->U = sc_scene_num(vel, "U");
  v->beta = sc_scene_num(vel, "beta");
  v->T = sc_scene_num(vel, "T");
  const sc_ynode *file = sc_ynode_get(vel, "file");
  const sc_ynode *u = sc_ynode_get(vel, "u");
  if (u && strcmp(profile, "expression"))
    return FAIL_AT(c, u, "velocity.u goes with profile: expression (this profile is %s)", profile);
  if (v->kind == SC_VEL_EXPRESSION) {
    if (file) return FAIL_AT(c, file, "velocity.file goes with profile: table (this profile is %s)", profile);
    return read_expression(c, s, vel, profile);
  }
  if (v->kind != SC_VEL_TABLE) {
    if (file) return FAIL_AT(c, file, "velocity.file goes with profile: table (this profile is %s)", profile);
    return SC_OK;
  }
  if (!file) return FAIL_AT(c, vel, "velocity: profile: table needs file (a CSV of u over t and z)");
  const char *path;
  sc_status st = sc_scene_resolve_file(c, s, vel, "file", &path);
  if (st) return st;
  cfg->input_files[1] = path;
  file = sc_ynode_get(vel, "file");
  st = read_velocity_table(c, s, file, path);
  if (st) return st;
  sc_velocity_table *tb = &s->vtable;
  tb->periodic = !strcmp(sc_ynode_get(vel, "periodic")->text, "true");
  if (tb->periodic && tb->nt < 2)
    return FAIL_AT(c, sc_ynode_get(vel, "periodic"), "periodic: true needs at least two rows (the period is t_last - t_first)");
  const double tend = sc_scene_num(sc_ynode_get(s->tree, "time"), "t_end");
  if (!tb->periodic && (tb->t[0] > 0 || tb->t[tb->nt - 1] < tend * (1 - 1e-12)))
    return FAIL_AT(c, file, "the table covers t in [%s, %s] but the run needs [0, %s]; extend it or set velocity.periodic: true",
                   sc_nt(tb->t[0]).s, sc_nt(tb->t[tb->nt - 1]).s, sc_nt(tend).s);
  v->table = tb;
  return SC_OK;
}

/* The shear rate |du/dz| of the profile at time t and height z, for the
 * samples: where the profile is not an expression, the analytic or tabled one. */
static double shear_rate(const sc_velocity *v, double z, double t) { return fabs(sc_velocity_dudz(v, z, t)); }

/* Shear-rate B with an expression profile or factor: the largest factor
 * over the interior faces and the sample times in [0, t_end], every
 * shear rate and factor finite and the factor >= 0; the error at the
 * expression that failed (returns -1 then). */
static double expression_shear_max(sc_read_ctx *c, sc_scene *s, const sc_ynode *sr) {
  const sc_config *cfg = &s->cfg;
  const sc_velocity *v = &cfg->velocity;
  const double t_end = sc_scene_num(sc_ynode_get(s->tree, "time"), "t_end");
  const int stride = cfg->nz > 1024 ? cfg->nz / 1024 : 1;
  const int nfaces = (cfg->nz - 1 + stride - 1) / stride;
  const int periodic = v->kind == SC_VEL_CYCLIC; /* |du/dz| has period T: one period is enough */
  const int nt = periodic ? 4096 : sample_times(t_end, nfaces, 0, NULL);
  const sc_ynode *vel = sc_ynode_get(s->tree, "velocity"), *vu = sc_ynode_get(vel, "u");
  const sc_ynode *vmark = vu ? vu : sc_ynode_get(vel, "profile"); /* the expression, or the family's name */
  const sc_ynode *fmark = sc_ynode_get(sr, "expression");
  double smax = 0;
  for (int q = 0; q < nt; q++) {
    double t;
    if (periodic) t = v->T * q / nt;
    else sample_times(t_end, nfaces, q, &t);
    for (int i = stride; i < cfg->nz; i += stride) {
      const double z = (double)i / cfg->nz, g = shear_rate(v, z, t);
      if (!isfinite(g)) {
        FAIL_AT(c, vmark, "velocity: du/dz = %g at z = %s, t = %s: not a finite number", g, sc_nt(z).s,
                sc_nt(t).s);
        return -1;
      }
      const double f = cfg->shear_factor ? sc_expr_eval1(cfg->shear_factor, g) : cfg->B0 + sqrt(g);
      if (!(f >= 0) || !isfinite(f)) {
        FAIL_AT(c, fmark, "flux.shear_rate_B: the factor is %g at gamma_dot = %s (z = %s, t = %s); it must be a finite number >= 0",
                f, sc_nt(g).s, sc_nt(z).s, sc_nt(t).s);
        return -1;
      }
      smax = fmax(smax, f);
    }
  }
  return smax;
}

/* The largest factor B0 + sqrt|du/dz| at the faces: exact for steady
 * profiles; sampled at 4096 times over one period for cyclic (|du/dz| has
 * period T); at the table's nodes for tables (bilinear, so its extremes are
 * there). Then the well-posedness bound of model.md section 3. */
static sc_status check_shear_rate(sc_read_ctx *c, sc_scene *s, const sc_ynode *bsource) {
  sc_config *cfg = &s->cfg;
  const int n = cfg->n;
  double smax = 1;
  if (cfg->shear_rate_B) {
    const sc_ynode *sr = sc_ynode_get(sc_ynode_get(s->tree, "flux"), "shear_rate_B");
    const sc_velocity *v = &cfg->velocity;
    if (v->kind == SC_VEL_NONE)
      return FAIL_AT(c, sr, "flux.shear_rate_B needs a velocity profile (velocity.profile is none)");
    double rmax = 0;
    if (v->kind == SC_VEL_EXPRESSION || cfg->shear_factor) {
      smax = expression_shear_max(c, s, sr);
      if (!(smax >= 0)) return SC_ERR_SCENE;
    } else if (v->kind == SC_VEL_TABLE) {
      for (long k = 0; k < (long)v->table->nt * v->table->nzt; k++) rmax = fmax(rmax, fabs(v->table->dudz[k]));
    } else {
      const int ntimes = v->kind == SC_VEL_CYCLIC ? 4096 : 1;
      for (int q = 0; q < ntimes; q++) {
        const double t = v->T * q / ntimes;
        for (int i = 1; i < cfg->nz; i++) rmax = fmax(rmax, fabs(sc_velocity_dudz(v, (double)i / cfg->nz, t)));
      }
    }
    if (v->kind != SC_VEL_EXPRESSION && !cfg->shear_factor) smax = cfg->B0 + sqrt(rmax);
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
                         sc_nt(smax * fabs(cfg->B[(size_t)i * n + j])).s, cfg->names[i], cfg->names[j],
                         !cfg->shear_rate_B ? ""
                         : cfg->shear_factor ? " at the largest shear-rate factor F(gamma_dot) over the samples"
                                             : " at the largest shear-rate factor B0 + sqrt|du/dz|");
  return SC_OK;
}

sc_status sc_read_velocity(sc_read_ctx *c, sc_scene *s, const sc_ynode *bsource) {
  const sc_status st = read_profile(c, s);
  return st ? st : check_shear_rate(c, s, bsource);
}
