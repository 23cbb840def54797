/* Dotted keys with list indices (scene/ynode.h): how a key splits into
 * steps, what each step reaches in a tree, the refusals (negative,
 * non-numeric and out-of-range indices, with the list's length), and --set
 * through them reaching the scene's run description: the event's strength,
 * a layer's top and a size each changed alone, the rest as written. */
#include <string.h>

#include "scene/reader.h"
#include "scene/ynode.h"
#include "support.h"

static const char *const scene_text =
    "name: ykey\n"
    "species: {sizes: [2.0, 1.6, 1.3, 1.0], names: [coarse, medium, fine, dust]}\n"
    "params: {C: 2, D: 0.05, P0: 1.0}\n"
    "grid: {nz: 20}\n"
    "initial:\n"
    "  layers: [{top: 0.5, phi: [0.7, 0.1, 0.1, 0.1]}, {top: 1, phi: [0.1, 0.2, 0.3, 0.4]}]\n"
    "time: {t_end: 0.1, output_dt: 0.02}\n"
    "solver: {method: imex}\n"
    "breakage:\n"
    "  fragments: {to: dust}\n"
    "  events:\n"
    "    - {when: load, species: [coarse], strength: {sigma_ref: 5.36}, fraction: 0.05}\n"
    "    - {when: load, species: [medium], strength: {sigma_ref: 7, weibull_m: 4}, fraction: 0.1}\n";

static void parse_ok(void) {
  sc_ykey_step st[SC_YKEY_MAX_STEPS];
  size_t n = 0, bad = 99;
  char why[256] = "";
  const char *k = "breakage.events[1].strength.sigma_ref";
  EXPECT(!sc_ykey_parse(k, strlen(k), st, SC_YKEY_MAX_STEPS, &n, &bad, why, sizeof why), "%s", why);
  EXPECT(n == 5, "%zu steps", n);
  EXPECT(st[0].index == -1 && st[0].off == 0 && st[0].len == 8, "breakage: %zu %zu %ld", st[0].off, st[0].len,
         st[0].index);
  EXPECT(st[1].index == -1 && !strncmp(k + st[1].off, "events", st[1].len) && st[1].len == 6, "events");
  EXPECT(st[2].index == 1 && st[2].off == 15 && st[2].len == 3, "[1]: off %zu len %zu", st[2].off, st[2].len);
  EXPECT(st[4].index == -1 && !strncmp(k + st[4].off, "sigma_ref", st[4].len), "sigma_ref");
  /* nested indices: a list in a list */
  const char *m = "species.B[2][10]";
  EXPECT(!sc_ykey_parse(m, strlen(m), st, SC_YKEY_MAX_STEPS, &n, &bad, why, sizeof why), "%s", why);
  EXPECT(n == 4 && st[2].index == 2 && st[3].index == 10 && st[3].off == 12, "B[2][10]: %zu steps", n);
}

static void parse_refused(void) {
  static const struct {
    const char *key, *want;
    size_t at;
  } cases[] = {
      {"initial.layers[-1].top", "negative index [-1]", 14},
      {"initial.layers[a].top", "index [a] is not a whole number", 14},
      {"initial.layers[1.5].top", "index [1.5] is not a whole number", 14},
      {"initial.layers[].top", "empty index", 14},
      {"initial.layers[0", "'[' without ']'", 14},
      {"initial.layers]0", "']' without '['", 14},
      {"initial.layers[0]top", "after an index ']' comes '.', '[' or the end", 17},
      {"initial..top", "empty key", 8},
      {"[0].top", "empty key", 0},
      {"params.", "empty key", 7},
  };
  for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
    sc_ykey_step st[SC_YKEY_MAX_STEPS];
    size_t n, bad = 99;
    char why[256] = "";
    const int rc = sc_ykey_parse(cases[i].key, strlen(cases[i].key), st, SC_YKEY_MAX_STEPS, &n, &bad, why, sizeof why);
    EXPECT(rc == -1, "%s accepted", cases[i].key);
    EXPECT(strstr(why, cases[i].want), "%s: '%s' lacks '%s'", cases[i].key, why, cases[i].want);
    EXPECT(bad == cases[i].at, "%s: fault at %zu, expected %zu", cases[i].key, bad, cases[i].at);
  }
}

static void lookups(void) {
  char err[512];
  sc_ynode *t = sc_ynode_parse(scene_text, strlen(scene_text), "t.yaml", err, sizeof err);
  EXPECT(t, "%s", err);
  if (!t) return;
  const sc_ynode *n = sc_ynode_at(t, "breakage.events[1].strength.weibull_m", NULL, NULL, 0);
  EXPECT(n && !strcmp(n->text, "4") && n->line == 13, "events[1].strength.weibull_m");
  n = sc_ynode_at(t, "initial.layers[0].phi[0]", NULL, NULL, 0);
  EXPECT(n && !strcmp(n->text, "0.7"), "layers[0].phi[0]");
  n = sc_ynode_at(t, "species.sizes[3]", NULL, NULL, 0);
  EXPECT(n && !strcmp(n->text, "1.0"), "sizes[3]");
  /* where a key stops, and why: the deepest node reached and the list's length */
  const sc_ynode *deep = NULL;
  char why[256] = "";
  EXPECT(!sc_ynode_at(t, "breakage.events[2].strength", &deep, why, sizeof why), "events[2] found");
  EXPECT(deep && deep->kind == SC_YSEQ && deep->len == 2, "deepest: the events list");
  EXPECT(strstr(why, "index 2 is out of range: breakage.events has 2 elements (indices 0 to 1)"), "%s", why);
  EXPECT(!sc_ynode_at(t, "species.sizes[4]", NULL, why, sizeof why), "sizes[4] found");
  EXPECT(strstr(why, "species.sizes has 4 elements (indices 0 to 3)"), "%s", why);
  EXPECT(!sc_ynode_at(t, "params.C[0]", NULL, why, sizeof why) && strstr(why, "'C' is not a list"), "%s", why);
  EXPECT(!sc_ynode_at(t, "initial.layers.top", NULL, why, sizeof why) && strstr(why, "'layers' is not a mapping"),
         "%s", why);
  EXPECT(!sc_ynode_at(t, "breakage.events[0].x", NULL, why, sizeof why) && strstr(why, "no key 'x' in events[0]"),
         "%s", why);
  EXPECT(!sc_ynode_at(t, "initial.layers[-1]", &deep, why, sizeof why) && deep == t && strstr(why, "negative"),
         "%s", why);
  sc_ynode_free(t);
}

/* --set through the resolver changes the one element named, checked in
 * the run description the section readers built from it. */
static void set_reaches_config(void) {
  char err[1024];
  sc_scene *base = NULL, *s = NULL;
  EXPECT(!sc_scene_load_text(scene_text, strlen(scene_text), "t.yaml", NULL, 0, &base, err, sizeof err), "%s", err);
  const char *sets[] = {"breakage.events[1].strength.sigma_ref=50", "initial.layers[0].top=0.4",
                        "species.sizes[2]=1.25"};
  EXPECT(!sc_scene_load_text(scene_text, strlen(scene_text), "t.yaml", sets, 3, &s, err, sizeof err), "%s", err);
  if (!base || !s) return;
  /* the trigger of event 1 watches medium (species 1); its strength is sigma_ref (d/d_ref)^(-3/m) */
  const double want_medium = 50 * pow(1.6, -3.0 / 4), was_medium = 7 * pow(1.6, -3.0 / 4);
  EXPECT(s->cfg.ntriggers == 2 && s->cfg.triggers[1].species[0] == 1, "the triggers");
  EXPECT_NEAR(s->cfg.triggers[1].sigma[0], want_medium, 1e-12 * want_medium);
  EXPECT_NEAR(base->cfg.triggers[1].sigma[0], was_medium, 1e-12 * was_medium);
  EXPECT(s->cfg.triggers[0].sigma[0] == base->cfg.triggers[0].sigma[0], "event 0's strength changed: %.17g",
         s->cfg.triggers[0].sigma[0]);
  EXPECT(s->cfg.sizes[2] == 1.25 && base->cfg.sizes[2] == 1.3 && s->cfg.sizes[1] == 1.6, "sizes %g %g", s->cfg.sizes[2],
         s->cfg.sizes[1]);
  /* layer 0 now ends at 0.4: of 20 cells (centres 0.025, 0.075, ...) 8 take it, not 10 */
  const int n = s->cfg.n;
  EXPECT(s->cfg.phi0[7 * n] == 0.7 && s->cfg.phi0[8 * n] == 0.1, "cell 7: %g, cell 8: %g", s->cfg.phi0[7 * n],
         s->cfg.phi0[8 * n]);
  EXPECT(base->cfg.phi0[9 * n] == 0.7 && base->cfg.phi0[10 * n] == 0.1, "base cells 9, 10");
  sc_scene_free(&s);
  /* refusals: located at the index, with the list's length, and nothing built */
  const char *far[] = {"breakage.events[2].strength.sigma_ref=50"};
  EXPECT(sc_scene_load_text(scene_text, strlen(scene_text), "t.yaml", far, 1, &s, err, sizeof err) == SC_ERR_SCENE && !s,
         "events[2] accepted");
  EXPECT(strstr(err, "--set breakage.events[2].strength.sigma_ref:1:16: error: index 2 is out of range: "
                     "breakage.events has 2 elements (indices 0 to 1)"),
         "%s", err);
  const char *neg[] = {"species.sizes[-1]=1"};
  EXPECT(sc_scene_load_text(scene_text, strlen(scene_text), "t.yaml", neg, 1, &s, err, sizeof err) == SC_ERR_SCENE,
         "sizes[-1] accepted");
  EXPECT(strstr(err, "--set species.sizes[-1]:1:14: error: negative index [-1]"), "%s", err);
  sc_scene_free(&base);
}

int main(void) {
  parse_ok();
  parse_refused();
  lookups();
  set_reaches_config();
  return t_finish("ykey");
}
