/* Expressions (expr.h): the module's parser behind a small handle, the
 * messages for what it refuses, and the derivative. */
#include "expr.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "config/config.h"
#include "physics/expr_module.h"

struct sc_expr {
  const sc_expr_module *mod;
  void *parser;
  int nvars;
  double slot[SC_EXPR_MAXVARS]; /* the parser reads the variables here */
  char *text;
};

/* muparser's built-in functions, for the message on an unknown name */
static const char functions[] =
    "sin cos tan asin acos atan sinh cosh tanh asinh acosh atanh exp ln log log2 log10 sqrt abs sign rint min max sum avg";

static void names_text(int n, const char *const *names, char *buf, size_t len) {
  size_t used = 0;
  buf[0] = 0;
  for (int k = 0; k < n && used < len; k++)
    used += (size_t)snprintf(buf + used, len - used, "%s%s", k ? ", " : "", names[k]);
  if (!n) snprintf(buf, len, "none");
}

static void fault_message(const sc_expr_fault *f, int nvars, const char *const *vars, int nconst,
                          const char *const *cnames, char *msg, size_t len) {
  char v[256], k[512];
  names_text(nvars, vars, v, sizeof v);
  names_text(nconst, cnames, k, sizeof k);
  switch (f->code) {
    case SC_EXPR_ASSIGN: snprintf(msg, len, "'=' assigns, which a law may not (compare with ==)"); return;
    case SC_EXPR_LIST: snprintf(msg, len, "one expression is expected, not a list separated by commas"); return;
    case SC_EXPR_NOMEM: snprintf(msg, len, "out of memory"); return;
    case 1: /* ecUNASSIGNABLE_TOKEN */
      snprintf(msg, len, "unknown name '%s' (allowed variables: %s; constants: %s; functions: %s)", f->token, v, k,
               functions);
      return;
    case 0: snprintf(msg, len, "unexpected operator '%s'", f->token); return;
    case 2: snprintf(msg, len, "the expression ends too early"); return;
    case 3: snprintf(msg, len, "unexpected ','"); return;
    case 5: case 6: snprintf(msg, len, "unexpected '%s' (an operator is missing before it)", f->token); return;
    case 7: snprintf(msg, len, "unexpected parenthesis"); return;
    case 8: case 13: case 17: snprintf(msg, len, "strings are not allowed in a law"); return;
    case 11: snprintf(msg, len, "a ')' is missing"); return;
    case 12: snprintf(msg, len, "unexpected function '%s' (an operator is missing before it)", f->token); return;
    case 14: snprintf(msg, len, "too many arguments for '%s'", f->token); return;
    case 15: snprintf(msg, len, "too few arguments for '%s'", f->token); return;
    case 25: snprintf(msg, len, "the expression is empty"); return;
    case 32: case 33: case 34: snprintf(msg, len, "a conditional needs both parts: cond ? a : b"); return;
    default: snprintf(msg, len, "cannot be read at '%s' (muparser error %d)", f->token, f->code); return;
  }
}

sc_expr *sc_expr_compile(const char *text, int nvars, const char *const *vars, int nconst, const char *const *cnames,
                         const double *cvalues, int *pos, char *msg, size_t len) {
  *pos = -1;
  if (nvars > SC_EXPR_MAXVARS) {
    snprintf(msg, len, "too many variables (at most %d)", SC_EXPR_MAXVARS);
    return NULL;
  }
  const sc_expr_module *mod = sc_module_load("expr", "an expression in the scene", sizeof *mod, NULL, msg, len);
  if (!mod) return NULL;
  sc_expr *e = calloc(1, sizeof *e);
  if (!e || !(e->text = malloc(strlen(text) + 1))) {
    free(e);
    snprintf(msg, len, "out of memory");
    return NULL;
  }
  strcpy(e->text, text);
  e->mod = mod;
  e->nvars = nvars;
  sc_expr_fault f = {0, -1, ""};
  e->parser = mod->compile(text, nvars, vars, e->slot, nconst, cnames, cvalues, &f);
  if (!e->parser) {
    fault_message(&f, nvars, vars, nconst, cnames, msg, len);
    const int tl = (int)strlen(text);
    *pos = f.pos < 0 ? -1 : (f.pos > tl ? tl : f.pos);
    free(e->text);
    free(e);
    return NULL;
  }
  return e;
}

void sc_expr_free(sc_expr *e) {
  if (!e) return;
  e->mod->release(e->parser);
  free(e->text);
  free(e);
}

const char *sc_expr_text(const sc_expr *e) { return e->text; }

double sc_expr_eval(sc_expr *e, const double *x) {
  for (int k = 0; k < e->nvars; k++) e->slot[k] = x[k];
  return e->mod->eval(e->parser);
}

double sc_expr_eval1(sc_expr *e, double x0) {
  e->slot[0] = x0;
  return e->mod->eval(e->parser);
}

double sc_expr_eval2(sc_expr *e, double x0, double x1) {
  e->slot[0] = x0;
  e->slot[1] = x1;
  return e->mod->eval(e->parser);
}

/* the value with x_k moved by dx (the other slots as set) */
static double at(sc_expr *e, int k, double xk, double dx) {
  e->slot[k] = xk + dx;
  return e->mod->eval(e->parser);
}

double sc_expr_diff(sc_expr *e, const double *x, int k) {
  for (int q = 0; q < e->nvars; q++) e->slot[q] = x[q];
  /* a power of two near 1e-3 max(1, |x_k|): x_k +- h, h/2, 2h are then exact in all but rare cases */
  const double xk = x[k], h1 = ldexp(1.0, ilogb(fmax(1, fabs(xk))) - 10), h2 = h1 / 2;
  const double m2 = at(e, k, xk, -2 * h1), m1 = at(e, k, xk, -h1), mh = at(e, k, xk, -h2);
  const double ph = at(e, k, xk, h2), p1 = at(e, k, xk, h1), p2 = at(e, k, xk, 2 * h1);
  double d;
  if (isfinite(m2) && isfinite(m1) && isfinite(mh) && isfinite(ph) && isfinite(p1) && isfinite(p2)) {
    const double dh = (m2 - 8 * m1 + 8 * p1 - p2) / (12 * h1);  /* error -h^4 f5 / 30 */
    const double dh2 = (m1 - 8 * mh + 8 * ph - p1) / (6 * h1); /* the same on h/2 */
    d = (16 * dh2 - dh) / 15;
  } else {
    const double f0 = at(e, k, xk, 0);
    /* one side: (-3 f0 + 4 f(h) - f(2h)) / 2h, error h^2 f3 / 3 */
    const int up = isfinite(ph) && isfinite(p1) && isfinite(p2);
    const int down = isfinite(mh) && isfinite(m1) && isfinite(m2);
    if (!isfinite(f0) || (!up && !down)) d = NAN;
    else if (up) d = (4 * (-3 * f0 + 4 * ph - p1) / h1 - (-3 * f0 + 4 * p1 - p2) / (2 * h1)) / 3;
    else d = -(4 * (-3 * f0 + 4 * mh - m1) / h1 - (-3 * f0 + 4 * m1 - m2) / (2 * h1)) / 3;
  }
  e->slot[k] = xk;
  return d;
}
