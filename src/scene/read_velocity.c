/* The velocity section (model.md section 4): the profile and, for a table,
 * its CSV of u over t and z; then the largest shear-rate factor and the
 * well-posedness bound on |B| that depends on it (model.md section 3). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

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
                                             : SC_VEL_TABLE;
  v->U = sc_scene_num(vel, "U");
  v->beta = sc_scene_num(vel, "beta");
  v->T = sc_scene_num(vel, "T");
  const sc_ynode *file = sc_ynode_get(vel, "file");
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
                         sc_nt(smax * fabs(cfg->B[(size_t)i * n + j])).s, cfg->names[i], cfg->names[j],
                         cfg->shear_rate_B ? " at the largest shear-rate factor B0 + sqrt|du/dz|" : "");
  return SC_OK;
}

sc_status sc_read_velocity(sc_read_ctx *c, sc_scene *s, const sc_ynode *bsource) {
  const sc_status st = read_profile(c, s);
  return st ? st : check_shear_rate(c, s, bsource);
}
