/* The scene's key table: every key with its type, default, range and
 * meaning (style.md: the schema is a table; unknown keys are errors), the
 * lookups the generic checks make in it (check.c), and `segcrush keys`,
 * which prints it (as docs/scenes.md with --markdown). */
#include <stdio.h>
#include <string.h>

#include "reader.h"

static const key_spec schema[] = {
  {"name", K_STR, REQUIRED, NULL, 0, 0, NULL, "scene name (letters, digits, _ . + - =)"},
  {"constants", K_MAP, FREE_KEYS, NULL, 0, 0, NULL,
   "names of your own, each a finite number, that every expression may use (pi and e are predefined); --set constants.k=... and sweeps vary them like any key"},
  {"species", K_MAP, REQUIRED, NULL, 0, 0, NULL, "the grain-size classes"},
  {"species.sizes", K_NUMLIST, REQUIRED | LO_OPEN, NULL, 0, NOHI, NULL, "grain diameters d_nu > 0, any order, n >= 2"},
  {"species.names", K_STRLIST, 0, NULL, 0, 0, NULL, "n unique names (default s1..sn)"},
  {"species.law", K_MAP, 0, NULL, 0, 0, NULL, "the size-ratio law Bf(s), s = d_large/d_small >= 1, that gives B_num = sign(d_nu - d_mu) Bf(s): a family, or an expression"},
  {"species.law.family", K_ENUM, 0, "cubic", 0, 0, "cubic|log|linear",
   "cubic: alpha (s - s0)^2 (s - 1) (the thesis, eq. 4.1); log: alpha ln s; linear: alpha (s - 1)"},
  {"species.law.alpha", K_NUM, 0, "0.2", NOLO, NOHI, NULL, "law prefactor"},
  {"species.law.s0", K_NUM, 0, "4", 1, NOHI, NULL, "cubic: size ratio where segregation stops again (>= 1)"},
  {"species.law.expression", K_EXPR, 0, NULL, 0, 0, NULL, "Bf(s) in the variable s and the constants (instead of family, alpha, s0)"},
  {"species.B", K_MATRIX, 0, NULL, NOLO, NOHI, NULL, "explicit n x n antisymmetric segregation matrix (instead of law)"},
  {"flux", K_MAP, AUTOCREATE, NULL, 0, 0, NULL, "which flux terms"},
  {"flux.segregation", K_ENUM, 0, "pairwise", 0, 0, "pairwise|asymmetric",
   "segregation flux: pairwise (Thornton & Gray 2008), or asymmetric (Gajjar & Gray 2014, bi-disperse only)"},
  {"flux.kappa", K_NUM, HI_OPEN, "0", 0, 1, NULL, "asymmetric: kappa in [0, 1) (0: the symmetric flux)"},
  {"flux.A_kappa", K_NUM, LO_OPEN, NULL, 0, NOHI, NULL,
   "asymmetric: amplitude A_kappa (default: the one that makes the flux maximum that of the symmetric flux, 1/4 B/C)"},
  {"flux.shear_rate_B", K_MAP, 0, NULL, 0, 0, NULL, "shear-rate-dependent segregation, eq. 3.8: B = (B0 + sqrt|du/dz|) B_base at each face, or B = F(gamma_dot) B_base with an expression; needs a velocity"},
  {"flux.shear_rate_B.B0", K_NUM, 0, NULL, 0, NOHI, NULL, "background factor B0 >= 0 (give B0 or expression)"},
  {"flux.shear_rate_B.expression", K_EXPR, 0, NULL, 0, 0, NULL, "the factor F in the variable gamma_dot = abs(du/dz) and the constants (instead of B0)"},
  {"flux.stress_partition", K_MAP, 0, NULL, 0, 0, NULL,
   "a stress partition of one's own instead of eq. 2.15's f = phi (1 + Bphi); pressure: total only"},
  {"flux.stress_partition.expression", K_EXPR, REQUIRED, NULL, 0, 0, NULL,
   "F in phi (the species' fraction), Bphi (sum_mu B_num phi_mu, times the shear-rate factor) and d (its size); f^nu = F_nu / sum_mu F_mu"},
  {"flux.pressure", K_ENUM, 0, "total", 0, 0, "total|thesis|off", "pressure-diffusion form (model.md section 3)"},
  {"params", K_MAP, AUTOCREATE, NULL, 0, 0, NULL, "non-dimensional groups (eq. 2.25); or give physical instead"},
  {"params.C", K_NUM, LO_OPEN, "2", 0, NOHI, NULL, "inter-particle drag C > 0"},
  {"params.D", K_NUM_OR_EXPR, 0, "0", 0, NOHI, NULL, "diffusive remixing D >= 0, or an expression in z, t, gamma_dot and dbar"},
  {"params.P0", K_NUM, 0, "0", 0, NOHI, NULL, "confining pressure P0 >= 0"},
  {"physical", K_MAP, 0, NULL, 0, 0, NULL,
   "dimensional input instead of params: C = s c / (T g), D = d / (g s), P0 = stress / (rho g s) (eq. 2.25); "
   "the derived C, D, P0 are saved here in scene.resolved.yaml"},
  {"physical.s", K_NUM, REQUIRED | LO_OPEN, NULL, 0, NOHI, NULL, "layer height s [m]"},
  {"physical.T", K_NUM, REQUIRED | LO_OPEN, NULL, 0, NOHI, NULL, "shear period T [s] (the time scale)"},
  {"physical.c", K_NUM, REQUIRED | LO_OPEN, NULL, 0, NOHI, NULL, "inter-particle drag c [1/s]"},
  {"physical.d", K_NUM, 0, "0", 0, NOHI, NULL, "diffusivity d of eq. 2.25 [m^2/s^2, as D = d / (g s) is non-dimensional]"},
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
  {"solver.dt", K_NUM_OR_AUTO, LO_OPEN, NULL, 0, NOHI, NULL,
   "heun: the fixed step (required); auto: the largest step below solver.dt_safety x heun's stability bound over "
   "every state the run can reach that divides time.output_dt and every breakage event time (the resolved scene "
   "records it); others: first step (default and auto: estimated)"},
  {"solver.dt_safety", K_NUM, LO_OPEN, "0.9", 0, 1, NULL, "solver.dt: auto: the margin below heun's stability bound, in (0, 1]"},
  {"solver.rtol", K_NUM, LO_OPEN, "1e-6", 0, 1, NULL, "relative tolerance (erk, imex, bdf)"},
  {"solver.atol", K_NUM, LO_OPEN, "1e-9", 0, 1, NULL, "absolute tolerance (erk, imex, bdf)"},
  {"solver.local_speed", K_ENUM, 0, "eigen", 0, 0, "eigen|gershgorin|field", "Kurganov-Tadmor local speed (model.md section 5 step 3)"},
  {"solver.erk_table", K_ENUM, 0, "dormand_prince", 0, 0, "heun_euler|bogacki_shampine|dormand_prince|verner", "erk Butcher table: orders 2, 3, 5, 6"},
  {"solver.imex_table", K_ENUM, 0, "ark324", 0, 0, "ark324|ark436|ark548", "imex ARK pair (Kennedy-Carpenter ARK3(2)4L[2]SA, ARK4(3)6L[2]SA, ARK5(4)8L[2]SA)"},
  {"solver.predictor", K_INT, 0, "1", 0, 3, NULL, "imex: ARKODE's implicit-stage predictor (0 trivial, 1 maximum order, 2 variable order, 3 cutoff)"},
  {"solver.bdf_max_order", K_INT, 0, "5", 1, 5, NULL, "bdf: highest BDF order"},
  {"solver.lsetup_frequency", K_INT, 0, "0", 0, 1000000, NULL,
   "imex, bdf: steps between Newton-matrix (I - gamma J) updates and KLU refactorisations (0: the method's default, 20 for both)"},
  {"solver.jacobian_frequency", K_INT, 0, "0", 0, 1000000, NULL,
   "imex, bdf: steps a Jacobian J is kept: an update of the Newton matrix whose J is at least this many steps old re-evaluates it, the others rescale it by the new gamma (ARKStepSetJacEvalFrequency, CVodeSetJacEvalFrequency; 0: the method's default, imex 1: every update, bdf CVODE's 51)"},
  {"solver.adaptivity", K_ENUM, 0, "pid", 0, 0, "pid|pi|i|explicit_gustafsson|implicit_gustafsson|imex_gustafsson",
   "erk, imex: ARKODE's step-size controller (ARKStepSetAdaptivityMethod, its default parameters)"},
  {"solver.adaptivity_order", K_ENUM, 0, "embedding", 0, 0, "embedding|method",
   "erk, imex: the order the controller's exponents divide by: the embedding's (p, ARKODE's default) or the method's (q = p + 1, the error estimate's own order)"},
  {"solver.max_growth", K_NUM, LO_OPEN, "20", 1, 1e6, NULL,
   "erk, imex: the largest step factor after an accepted step (ARKStepSetMaxGrowth); above solver.step_hold"},
  {"solver.step_hold", K_NUM, 0, "1.5", 1, 100, NULL,
   "erk, imex: after an accepted step, a step factor from 1 up to this keeps the step as it was (ARKStepSetFixedStepBounds' upper bound; 1: always the controller's step)"},
  {"solver.error_bias", K_NUM, 0, "1.5", 1, 100, NULL,
   "erk, imex: factor on the error estimate before the controller sees it (ARKStepSetErrorBias; larger: smaller steps)"},
  {"solver.safety", K_NUM, LO_OPEN | HI_OPEN, "0.96", 0, 1, NULL, "erk, imex: safety factor on each new step size (ARKStepSetSafetyFactor)"},
  {"solver.max_efail_growth", K_NUM, LO_OPEN, "0.3", 0, 1, NULL,
   "erk, imex: the largest step factor after several error-test failures in one step (ARKStepSetMaxEFailGrowth)"},
  {"solver.max_cfail_growth", K_NUM, LO_OPEN, "0.25", 0, 1, NULL,
   "imex: the step factor after a Newton convergence failure (ARKStepSetMaxCFailGrowth)"},
  {"solver.max_newton_iters", K_INT, 0, "3", 1, 100, NULL,
   "imex (per implicit stage), bdf (per step): most Newton iterations before a convergence failure (ARKStepSetMaxNonlinIters, CVodeSetMaxNonlinIters)"},
  {"solver.newton_conv_coef", K_NUM, 0, "0", 0, 1, NULL,
   "imex, bdf: Newton convergence coefficient on the local error tolerance (0: the method's default, imex 0.01, bdf 0.1; ARKStepSetNonlinConvCoef, CVodeSetNonlinConvCoef)"},
  {"solver.phi_tol", K_NUM, 0, "1e-6", 0, 1, NULL, "stop when a fraction leaves [-phi_tol, 1 + phi_tol]"},
  {"solver.max_steps", K_INT, 0, "10000000", 1, 1e15, NULL, "erk, imex, bdf: most steps between two outputs"},
  {"velocity", K_MAP, AUTOCREATE, NULL, 0, 0, NULL,
   "the shear velocity u(z, t) (model.md section 4): x-transport on a 2D grid, shear-rate B, reversal events"},
  {"velocity.profile", K_ENUM, 0, "none", 0, 0, "none|plug|hyperbolic|cyclic|table|couette|exponential|expression",
   "none; plug u = U; hyperbolic u = U (tanh(beta/(pi z)) - 1)/(tanh(beta/pi) - 1); cyclic: the same with u_s(t) = U sin(pi t / T), beta(t) = 5 cos(2 pi t / T) + 5.5; table: from file; "
   "couette u = U z; exponential u = U exp(-(1 - z)/ell); expression: u as given"},
  {"velocity.u", K_EXPR, 0, NULL, 0, 0, NULL, "expression: u in the variables z and t and the constants; du/dz is its derivative"},
  {"velocity.ell", K_NUM, LO_OPEN, "0.1", 0, NOHI, NULL, "exponential: decay length below the plate"},
  {"velocity.file", K_STR, 0, NULL, 0, 0, NULL,
   "table: CSV relative to the scene; header t, z_1, ..., z_k (heights, increasing, in [0, 1]; u is held at its end values beyond them); each row a time (increasing) and u at those heights; bilinear"},
  {"velocity.periodic", K_ENUM, 0, "false", 0, 0, "false|true", "table: repeat the table in t with period t_last - t_first"},
  {"velocity.U", K_NUM, 0, "1", NOLO, NOHI, NULL, "velocity scale"},
  {"velocity.beta", K_NUM, LO_OPEN, "1.0816", 0, NOHI, NULL, "hyperbolic profile shape (steady)"},
  {"velocity.T", K_NUM, LO_OPEN, "1", 0, NOHI, NULL, "cyclic: the time between reversals, half the period of u_s = U sin(pi t/T) (the plate moves one way for T, back for T)"},
  {"breakage", K_MAP, 0, NULL, 0, 0, NULL, "crushing: volume moved from coarse classes to finer ones at scheduled times (model.md section 6)"},
  {"breakage.fragments", K_MAP, REQUIRED, NULL, 0, 0, NULL, "where broken volume goes: to one class, a fragment matrix, a family or an expression"},
  {"breakage.fragments.to", K_STR, 0, NULL, 0, 0, NULL, "the receiving class (name or 1-based index), finer than every parent"},
  {"breakage.fragments.matrix", K_MATRIX, 0, NULL, 0, 1, NULL, "b[receiver][parent]: each parent's column sums to 1, receivers finer than the parent"},
  {"breakage.fragments.family", K_ENUM, 0, NULL, 0, 0, "all_to_dust|gaudin_schuhmann|uniform",
   "all_to_dust: to the finest class (the thesis); gaudin_schuhmann: b proportional to (d/d_parent)^m; uniform: equal shares; each over the classes finer than the parent"},
  {"breakage.fragments.m", K_NUM, LO_OPEN, NULL, 0, NOHI, NULL, "gaudin_schuhmann: the distribution modulus m > 0 (default 1)"},
  {"breakage.fragments.expression", K_EXPR, 0, NULL, 0, 0, NULL,
   "the share g(d, d_parent) of a parent's broken volume that a finer class of size d receives, normalised over the classes finer than the parent"},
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
  {"observe", K_MAPLIST, 0, NULL, 0, 0, NULL, "named quantities computed at every output (observables.csv, summary.json's reductions)"},
  {"observe[].name", K_STR, REQUIRED, NULL, 0, 0, NULL, "the column's name: letters, digits and _ (not t, not a species name)"},
  {"observe[].kind", K_ENUM, REQUIRED, NULL, 0, 0, "phi|mean|centroid|segregation_distance|mass|trigger",
   "phi in the cell holding z; mean over a band of z; centroid height; the segregation distance; mass (sum phi dz); a trigger's criterion"},
  {"observe[].species", K_STR, 0, NULL, 0, 0, NULL, "the species (name or 1-based index): phi, mean, centroid, mass; trigger: the watched species of a load trigger"},
  {"observe[].z", K_NUM_OR_LIST, 0, NULL, 0, 1, NULL, "phi: the height in [0, 1]; mean: the band [z0, z1]"},
  {"observe[].x", K_NUM, 0, NULL, 0, NOHI, NULL, "phi on a 2D grid: the column holding x in [0, lx] (default: the recorded column)"},
  {"observe[].event", K_INT, 0, NULL, 0, 1000000, NULL, "trigger: the index of its when: event in breakage.events (0-based)"},
  {"breakage.rates", K_MAP, 0, NULL, 0, 0, NULL, "continuous breakage S = b K phi - K phi, k_nu = k0 max(0, load_nu/sigma_nu - 1)^exponent (model.md section 6)"},
  {"breakage.rates.k0", K_NUM, 0, NULL, 0, NOHI, NULL, "rate scale k0 >= 0 (give k0 or expression)"},
  {"breakage.rates.expression", K_EXPR, 0, NULL, 0, 0, NULL,
   "the rate k_nu in load (per grain), strength (sigma_nu), d (d_nu), gamma_dot (abs(du/dz) at the cell) and t, instead of k0 and exponent"},
  {"breakage.rates.exponent", K_NUM, 0, "1", 0, NOHI, NULL, "exponent >= 0 (0: k = k0 everywhere)"},
  {"breakage.rates.strength", K_MAP, REQUIRED, NULL, 0, 0, NULL, "grain strength sigma_nu = sigma_ref (d_nu/d_ref)^(-3/weibull_m)"},
  {"breakage.rates.strength.sigma_ref", K_NUM, REQUIRED | LO_OPEN, NULL, 0, NOHI, NULL, "strength of the reference size"},
  {"breakage.rates.strength.d_ref", K_NUM, LO_OPEN, "1", 0, NOHI, NULL, "reference size"},
  {"breakage.rates.strength.weibull_m", K_NUM, LO_OPEN, "3", 0, NOHI, NULL, "Weibull modulus m"},
  {"output", K_MAP, AUTOCREATE, NULL, 0, 0, NULL, "where results go"},
  {"output.dir", K_STR, 0, NULL, 0, 0, NULL, "output directory (default out/NAME)"},
  {"output.format", K_ENUM, 0, "csv", 0, 0, "csv|netcdf|both", "column.csv, run.nc (CF-style NetCDF-4), or both"},
  {"output.field", K_ENUM, 0, "false", 0, 0, "false|true", "2D: also write every cell at every output (field.csv; phi_field in run.nc)"},
  {"output.checkpoint_every", K_NUM, LO_OPEN, NULL, 0, NOHI, NULL,
   "simulated time between checkpoints (DIR/checkpoint.nc, written at the first output time at or after each multiple, and at the end), from which segcrush resume continues (docs/checkpoint.md); default none"},
};
static const size_t nschema = sizeof schema / sizeof schema[0];

const key_spec *sc_scene_keys(size_t *count) {
  *count = nschema;
  return schema;
}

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
    case K_NUM_OR_AUTO: return "a number or auto";
    case K_EXPR: return "an expression";
    case K_NUM_OR_EXPR: return "a number or an expression";
  }
  return "?";
}
/* The direct children of a section: "grid" has "grid.nz", "" has "name". */
static int is_child(const char *path, const char *section) {
  const size_t sl = strlen(section);
  if (sl && (strncmp(path, section, sl) || path[sl] != '.')) return 0;
  return strchr(path + (sl ? sl + 1 : 0), '.') == NULL;
}

/* The part of docs/scenes.md on expressions and the named families. */
static const char expressions_text[] =
    "\n## Expressions\n\n"
    "A law of one's own is written as an expression, a string in the scene, parsed once when the scene is read\n"
    "(by muparser, MIT licence, loaded as the module `segcrush_expr.so` by the first scene that has an\n"
    "expression) and evaluated where the law is used. An expression has numbers, its variables, the\n"
    "constants, `+ - * / ^`, parentheses, the comparisons `< <= > >= == !=`, `&&`, `||`, the conditional\n"
    "`cond ? a : b` and the functions sin cos tan asin acos atan sinh cosh tanh asinh acosh atanh exp ln\n"
    "log (= ln) log2 log10 sqrt abs sign rint min max sum avg. Nothing else: no assignment, no strings, one\n"
    "expression (not a comma-separated list), so nothing in a scene can run code.\n\n"
    "**Constants.** `pi` and `e` are predefined; top-level `constants:` adds names of one's own (a letter,\n"
    "then letters, digits or `_`), each a finite number, that every expression may use, and that\n"
    "`--set constants.k=...` and sweeps vary like any key. A constant named like a variable of an expression\n"
    "that the scene has (e.g. `z` with `velocity.u`), like `pi` or `e`, or like a function is refused.\n\n"
    "**Errors.** A syntax error is reported at the character inside the YAML string (`file:line:col`, the\n"
    "column counted after the opening quote; for a string over several lines, at the string with the\n"
    "character's number); an unknown name lists the variables, constants and functions allowed there.\n\n"
    "| where | variables | the law |\n|---|---|---|\n"
    "| `velocity: {profile: expression, u: ...}` | `z`, `t` | u(z, t); du/dz (shear-rate B) is its derivative in z |\n"
    "| `species.law: {expression: ...}` | `s` | Bf(s) at the size ratio s = d_large/d_small >= 1; B_num = sign(d_nu - d_mu) Bf(s) |\n"
    "| `params.D: \"...\"` | `z`, `t`, `gamma_dot`, `dbar` | the diffusivity D at a face (height z, time t), gamma_dot = abs(du/dz) there (0 without a velocity), dbar = sum_nu d_nu phi_nu of the face's mean state; e.g. D proportional to gamma_dot dbar^2 (Savage and Lun 1988; Fan et al. 2014); a plain number is the constant D |\n"
    "| `flux.stress_partition: {expression: ...}` | `phi`, `Bphi`, `d` | F with f^nu = F(phi_nu, Bphi_nu, d_nu) / sum_mu F(...) (the total form normalises by the sum, so that the pressure fluxes sum to zero; eq. 2.15 is `phi*(1+Bphi)`, whose sum is 1 already); pressure: total only; df/dphi for the Jacobian from the expression's derivatives in phi and Bphi |\n"
    "| `breakage.rates: {expression: ...}` | `load`, `strength`, `d`, `gamma_dot`, `t` | the rate k_nu of a class that breaks: load = (P0 + 1 - z)(1 + Bphi_nu) its load per grain in the cell, strength = sigma_nu (breakage.rates.strength), d = d_nu, gamma_dot = abs(du/dz) at the cell centre (0 without a velocity); k0 max(0, load/strength - 1)^exponent is the built-in |\n"
    "| `breakage.fragments: {expression: ...}` | `d`, `d_parent` | b[r][p] = g(d_r, d_p) / sum of g(d_q, d_p) over the classes q finer than p (each column sums to 1; coarser or equal classes get nothing) |\n"
    "| `flux.shear_rate_B: {expression: ...}` | `gamma_dot` | the factor F with B = F(gamma_dot) B_base at a face, gamma_dot = abs(du/dz) there (instead of B0 + sqrt(gamma_dot)) |\n"
    "\n"
    "**Derivatives** are central differences of the expression: the fourth-order stencil on steps h and h/2,\n"
    "h = 2^-10 (about 1e-3) times the power of two at or below max(1, abs(x)), combined by Richardson\n"
    "extrapolation: about 1e-12 of the law's size per unit of x for laws that vary on scales of 0.01 or\n"
    "more (six evaluations). Where the stencil meets a value that is not finite (a law undefined past the\n"
    "edge of its domain, e.g. sqrt(z) at z near 0) the one-sided second-order difference on the other side,\n"
    "extrapolated the same way (about 1e-9).\n\n"
    "**Checks at load.** Every expression is evaluated where the run will use it, before anything runs:\n"
    "Bf at every size ratio of the scene's species; u at the cell centres, the interior faces and the plate\n"
    "(every k-th of them on a grid of more than 1024 cells) at 65 to 4097 times evenly over [0, t_end] (about\n"
    "2 x 10^4 points); the shear rate and the factor at the interior faces at as many times (4096 over one\n"
    "period for the built-in cyclic profile). A value that is not finite, a negative factor, and\n"
    "abs(B_num) > 1 with the pressure term on (at the largest factor) are errors that name the value and\n"
    "the point. params.D is checked at the interior faces and the sample times, at the shear rate there\n"
    "and at 9 mean sizes evenly over [min d, max d] (every mean size the species can make): a value that is\n"
    "not finite or negative is an error; 1.1 times the largest is heun's diffusion bound.\n"
    "flux.stress_partition is checked on the simplex (its n corners, the midpoints of its edges, its\n"
    "centre and 256 further states spread over it) at the smallest, middle and largest shear-rate factor:\n"
    "F not finite, a sum <= 0 or an f^nu outside [0, 1] is an error; 1.1 times the largest spectral\n"
    "radius of df/dphi there is heun's pressure bound.\n"
    "breakage.rates is checked for every class that breaks at 17 loads from 0 to (P0 + 1)(1 + the largest\n"
    "B_num), 17 times over [0, t_end] and the shear rates at up to 16 cell centres: a rate that is not\n"
    "finite or negative is an error. breakage.fragments as an expression or family is checked at every\n"
    "pair of classes: a share not finite or negative, or no share for any finer class, is an error.\n"
    "The largest factor over these samples is the one heun's stability limit and `solver.dt: auto`\n"
    "use (as for the built-in cyclic profile); the x-transport's speed bound is 1.1 times the largest\n"
    "abs(u) sampled (the margin for u between the samples).\n\n"
    "### Named families\n\n"
    "Laws asked for by name, made of the same expressions (and checked the same way):\n\n"
    "| key | family | law | source |\n|---|---|---|---|\n"
    "| `species.law.family` | `cubic` (default) | alpha (s - s0)^2 (s - 1) | the thesis, eq. 4.1 (computed in C, no expression) |\n"
    "| | `log` | alpha ln s | segregation velocity proportional to the logarithm of the size ratio: Schlick et al. (2015), J. Fluid Mech. 765, 632-652 |\n"
    "| | `linear` | alpha (s - 1) | the first term of any smooth law about s = 1 (equal sizes do not segregate); ln s and the cubic law are this near s = 1 |\n"
    "| `breakage.fragments.family` | `all_to_dust` | 1 for the finest class, 0 otherwise | the thesis' breakage: every fragment joins the finest class (`to: <finest>`) |\n"
    "| | `gaudin_schuhmann` | (d/d_parent)^m | the Gaudin-Schuhmann law, cumulative passing P(x) = (x/d_parent)^m (Gaudin 1926, Trans. AIME 73, 253-316; Schuhmann 1940, AIME Tech. Publ. 1189): with classes evenly spaced in log d, the volume per class is proportional to d^m |\n"
    "| | `uniform` | 1 | equal shares to every finer class |\n"
    "| `velocity.profile` | `couette` | U z | plane Couette (simple) shear: the plate at z = 1 moves at U over a fixed base |\n"
    "| | `exponential` | U exp(-(1 - z)/ell) | shear localised at the moving boundary with an exponential tail into the bulk: Komatsu et al. (2001), Phys. Rev. Lett. 86, 1757; GDR MiDi (2004), Eur. Phys. J. E 14, 341-365 |\n"
    "\n`cases/laws/` has a scene for each family and each place an expression can stand.\n";

void sc_scene_print_schema_markdown(void *stream) {
  FILE *f = stream;
  fprintf(f, "# Scene keys\n\n"
             "Generated by `segcrush keys --markdown` from the parser's own key table\n"
             "(`src/scene/keys.c`); `tests/cli_test.sh` checks that this file is that output,\n"
             "so the reference cannot drift from the parser. Unknown keys are errors;\n"
             "`[]` marks the entries of a list of mappings. A key given to `--set` or a\n"
             "sweep's `vary` names one entry of a list by its position from 0:\n"
             "`breakage.events[1].strength.sigma_ref`, `species.sizes[2]`.\n");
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
      else if (k->type == K_NUM || k->type == K_INT || k->type == K_NUMLIST || k->type == K_MATRIX ||
               k->type == K_NUM_OR_EXPR)
        sc_scene_range_text(k, allowed, sizeof allowed);
      else if (k->type == K_NUM_OR_AUTO) {
        sc_scene_range_text(k, allowed, sizeof allowed);
        snprintf(allowed + strlen(allowed), sizeof allowed - strlen(allowed), ", or auto");
      }
      for (char *p = allowed; *p; p++)
        if (*p == '|') *p = '/';
      fprintf(f, "| `%s` | %s | %s | %s | %s |\n", k->path, type_name(k->type),
              k->defval ? k->defval : ((k->flags & REQUIRED) ? "required" : "-"), allowed[0] ? allowed : "-",
              k->help);
    }
    if (!header)
      fprintf(f, "%s\n", sec >= 0 && (schema[sec].flags & FREE_KEYS) ? "(keys of your own: each a finite number)"
                                                                     : "(only the sections below)");
  }
  fputs(expressions_text, f);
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
/* ---- lookups ---- */

const key_spec *sc_scene_find_key(const char *parent, const char *key) {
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

void sc_scene_allowed_keys(const char *parent, char *buf, size_t len) {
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
