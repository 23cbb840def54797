/* The flux and params sections, and physical instead of params: which
 * pressure form, the non-dimensional groups C, D, P0 (given, or derived by
 * eq. 2.25), the segregation flux (pairwise or asymmetric, model.md
 * section 2) and shear-rate B (eq. 3.8). */
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "physics/asymmetric.h"
#include "reader.h"

/* ---- params or physical (eq. 2.25) ---- */

static sc_status read_params(sc_read_ctx *c, sc_scene *s) {
  sc_ynode *root = s->tree;
  sc_config *cfg = &s->cfg;
  sc_ynode *params = sc_ynode_get(root, "params"), *phys = sc_ynode_get(root, "physical");
  if (!phys) {
    cfg->C = sc_scene_num(params, "C");
    cfg->D = sc_scene_num(params, "D");
    cfg->P0 = sc_scene_num(params, "P0");
    const sc_ynode *D = sc_ynode_get(params, "D");
    if (sc_scene_parse_double(D, &(double){0})) { /* an expression (check.c let it through) */
      static const char *const vars[] = {"z", "t", "gamma_dot", "dbar"};
      cfg->D = 0;
      cfg->D_text = D->text;
      return sc_scene_expr(c, s, D, "params.D", 4, vars, &cfg->D_law);
    }
    return SC_OK;
  }
  if (strcmp(params->origin, "default"))
    return FAIL_AT(c, params, "give either params (C, D, P0) or physical (s, T, c, d, rho, stress, g), not both");
  const double S = sc_scene_num(phys, "s"), T = sc_scene_num(phys, "T"), cd = sc_scene_num(phys, "c");
  const double d = sc_scene_num(phys, "d"), rho = sc_scene_num(phys, "rho"), stress = sc_scene_num(phys, "stress");
  const double g = sc_scene_num(phys, "g");
  const double derived[3] = {S * cd / (T * g), d / (g * S), stress / (rho * g * S)};
  static const char *const key[3] = {"C", "D", "P0"};
  for (int k = 0; k < 3; k++) {
    if (!isfinite(derived[k]))
      return FAIL_AT(c, phys, "physical gives a non-finite %s = %g; check the magnitudes", key[k], derived[k]);
    const sc_ynode *given = sc_ynode_get(phys, key[k]);
    double v;
    if (given && !sc_scene_parse_double(given, &v) && fabs(v - derived[k]) > 1e-12 * fmax(fabs(derived[k]), 1e-300))
      return FAIL_AT(c, given, "physical.%s = %s, but the block gives %s = %s; leave %s out (segcrush derives it)", key[k],
                     given->text, key[k], sc_nt(derived[k]).s, key[k]);
    char buf[40];
    snprintf(buf, sizeof buf, "%.17g", derived[k]);
    sc_ynode *node = sc_ynode_new_scalar(buf, "derived", phys->line, phys->col);
    if (!node || sc_ynode_put(phys, key[k], node)) return FAIL_AT(c, phys, "out of memory");
  }
  if (!(derived[0] >= DBL_MIN) || !isfinite(1 / derived[0]))
    return FAIL_AT(c, phys, "physical gives C = s c / (T g) = %s; C must be a positive normal number (>= %g)",
                   sc_nt(derived[0]).s, DBL_MIN);
  cfg->C = derived[0];
  cfg->D = derived[1];
  cfg->P0 = derived[2];
  cfg->physical = 1;
  cfg->time_scale = T;
  cfg->length_scale = S;
  /* the resolved scene keeps the physical block with its derived groups, so it runs again as it is */
  sc_ynode_remove(root, "params");
  return SC_OK;
}

/* ---- flux: segregation form, shear-rate B ---- */

static sc_status read_flux(sc_read_ctx *c, sc_scene *s) {
  sc_config *cfg = &s->cfg;
  sc_ynode *flux = sc_ynode_get(s->tree, "flux");
  cfg->segregation = strcmp(sc_ynode_get(flux, "segregation")->text, "asymmetric") ? SC_SEGREGATION_PAIRWISE
                                                                                 : SC_SEGREGATION_ASYMMETRIC;
  cfg->kappa = sc_scene_num(flux, "kappa");
  const sc_ynode *A = sc_ynode_get(flux, "A_kappa");
  if (cfg->segregation == SC_SEGREGATION_ASYMMETRIC) {
    if (cfg->n != 2)
      return FAIL_AT(c, sc_ynode_get(flux, "segregation"), "segregation: asymmetric is bi-disperse only; this scene has %d species", cfg->n);
    if (cfg->pressure == SC_PRESSURE_THESIS)
      return FAIL_AT(c, sc_ynode_get(flux, "segregation"), "segregation: asymmetric goes with flux.pressure total or off, not thesis");
    cfg->A_kappa = A ? sc_scene_num(flux, "A_kappa") : sc_asymmetric_default_amplitude(cfg->kappa);
    if (!A) {
      char buf[40];
      snprintf(buf, sizeof buf, "%.17g", cfg->A_kappa);
      sc_ynode *node = sc_ynode_new_scalar(buf, "derived", flux->line, flux->col);
      if (!node || sc_ynode_put(flux, "A_kappa", node)) return FAIL_AT(c, flux, "out of memory");
    }
  } else if (A || cfg->kappa != 0) {
    return FAIL_AT(c, A ? A : sc_ynode_get(flux, "kappa"), "kappa and A_kappa belong to segregation: asymmetric");
  }
  const sc_ynode *sp = sc_ynode_get(flux, "stress_partition");
  if (sp) {
    if (cfg->pressure != SC_PRESSURE_TOTAL)
      return FAIL_AT(c, sp, "flux.stress_partition goes with pressure: total (pressure is %s; the thesis form is the "
                            "drop-last linearisation of eq. 2.15 itself)",
                     cfg->pressure == SC_PRESSURE_THESIS ? "thesis" : "off");
    static const char *const vars[] = {"phi", "Bphi", "d"};
    const sc_status st = sc_scene_expr(c, s, sc_ynode_get(sp, "expression"), "flux.stress_partition.expression", 3,
                                       vars, &cfg->partition);
    if (st) return st;
  }
  const sc_ynode *sr = sc_ynode_get(flux, "shear_rate_B");
  if (sr) {
    cfg->shear_rate_B = 1;
    cfg->B0 = sc_scene_num(sr, "B0");
    const sc_ynode *b0 = sc_ynode_get(sr, "B0"), *ex = sc_ynode_get(sr, "expression");
    if (b0 && ex) return FAIL_AT(c, ex, "flux.shear_rate_B: give B0 or expression, not both");
    if (!b0 && !ex)
      return FAIL_AT(c, sr, "flux.shear_rate_B needs B0 (B = (B0 + sqrt|du/dz|) B_base) or expression (B = F(gamma_dot) B_base)");
    static const char *const vars[] = {"gamma_dot"};
    if (ex) return sc_scene_expr(c, s, ex, "flux.shear_rate_B.expression", 1, vars, &cfg->shear_factor);
  }
  return SC_OK;
}

sc_status sc_read_flux_params(sc_read_ctx *c, sc_scene *s) {
  sc_ynode *root = s->tree;
  sc_config *cfg = &s->cfg;
  const sc_ynode *flux = sc_ynode_get(root, "flux");
  const char *pf = sc_ynode_get(flux, "pressure")->text;
  cfg->pressure = strcmp(pf, "total") == 0 ? SC_PRESSURE_TOTAL
                  : strcmp(pf, "thesis") == 0 ? SC_PRESSURE_THESIS : SC_PRESSURE_OFF;
  const sc_status st = read_params(c, s);
  return st ? st : read_flux(c, s);
}
