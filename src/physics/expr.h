/* Expressions for the laws a scene gives in its own words (docs/scenes.md,
 * "Expressions"): parsed once when the scene is read, by muparser in the
 * loadable module segcrush_expr.so (expr_module.h), and evaluated at the
 * values of their variables. Derivatives are central finite differences
 * with Richardson extrapolation (sc_expr_diff). A scene without an
 * expression never calls this file and loads no module. */
#ifndef SC_EXPR_H
#define SC_EXPR_H

#include <stddef.h>

typedef struct sc_expr sc_expr;

/* Compiles text in the variables vars[0 .. nvars-1] (at most SC_EXPR_MAXVARS)
 * with the constants cnames/cvalues. NULL on failure, with msg saying what
 * is wrong and what is allowed, and *pos the 0-based character of text
 * where it is (-1: the expression as a whole). The names must be distinct;
 * the caller checks that no constant is named like a variable. */
#define SC_EXPR_MAXVARS 8
sc_expr *sc_expr_compile(const char *text, int nvars, const char *const *vars, int nconst, const char *const *cnames,
                         const double *cvalues, int *pos, char *msg, size_t len);
void sc_expr_free(sc_expr *e);

/* The value at x[0 .. nvars-1]. */
double sc_expr_eval(sc_expr *e, const double *x);
double sc_expr_eval1(sc_expr *e, double x0);
double sc_expr_eval2(sc_expr *e, double x0, double x1);

/* d/dx_k at x: the fourth-order central difference on steps h and h/2,
 * h = 2^-10 (about 1e-3) times the power of two at or below max(1, |x_k|),
 * combined by Richardson extrapolation (error
 * O(h^6) plus about 3.3 eps |f| / h of rounding: near 1e-12 of |f| per unit
 * of x for laws that vary on scales of 0.01 or more; tests/test_expr.c).
 * Where the central stencil meets a non-finite value (a law undefined past
 * the edge of its domain) the one-sided second-order difference on that
 * side, extrapolated the same way (error O(h^3), near 1e-9). NaN when
 * neither side is finite. */
double sc_expr_diff(sc_expr *e, const double *x, int k);

/* The text it was compiled from. */
const char *sc_expr_text(const sc_expr *e);

#endif
