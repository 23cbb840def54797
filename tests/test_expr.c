/* The expression machinery (physics/expr.h): values against C's own
 * arithmetic, the derivative against analytic derivatives, and the
 * messages and positions of what it refuses. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "physics/expr.h"
#include "support.h"


static const char *const zt[] = {"z", "t"};
static const char *const knames[] = {"pi", "e", "k"};
static double kvalues[3]; /* pi, e and k = 2.5, set in main */

static sc_expr *compile(const char *text) {
  int pos;
  char msg[512];
  sc_expr *e = sc_expr_compile(text, 2, zt, 3, knames, kvalues, &pos, msg, sizeof msg);
  EXPECT(e != NULL, "'%s' did not compile: %s", text, msg);
  return e;
}

/* the message and position of a refused text */
static void refused(const char *text, int want_pos, const char *want_msg) {
  int pos = -7;
  char msg[512] = "";
  sc_expr *e = sc_expr_compile(text, 2, zt, 3, knames, kvalues, &pos, msg, sizeof msg);
  EXPECT(e == NULL, "'%s' compiled", text);
  sc_expr_free(e);
  EXPECT(pos == want_pos, "'%s': position %d, wanted %d (%s)", text, pos, want_pos, msg);
  EXPECT(strstr(msg, want_msg) != NULL, "'%s': message '%s' lacks '%s'", text, msg, want_msg);
}

int main(void) {
  const double pi = acos(-1), e_ = exp(1);
  kvalues[0] = pi, kvalues[1] = e_, kvalues[2] = 2.5;
  /* values: the same operations in C give the same bits */
  sc_expr *e = compile("k*(z-4)^2*(z-1) + sin(pi*t) - e");
  for (double z = 1; z < 4.5; z += 0.37)
    for (double t = 0; t < 1; t += 0.3) {
      const double c = 2.5 * ((z - 4) * (z - 4)) * (z - 1) + sin(pi * t) - e_;
      EXPECT_NEAR(sc_expr_eval2(e, z, t), c, 4e-15 * fmax(1, fabs(c)));
    }
  sc_expr_free(e);

  /* derivatives against the analytic ones: a polynomial, a smooth exponential,
   * and the stiff end of the hyperbolic profile (scale 0.02) */
  e = compile("(z-4)^2*(z-1)");
  for (double z = 1; z < 4.5; z += 0.31) {
    const double x[2] = {z, 0};
    EXPECT_NEAR(sc_expr_diff(e, x, 0), 2 * (z - 4) * (z - 1) + (z - 4) * (z - 4), 1e-11);
  }
  sc_expr_free(e);
  e = compile("exp(-3*z)*cos(2*t)");
  for (double z = 0; z <= 1; z += 0.125) {
    const double x[2] = {z, 0.4};
    EXPECT_NEAR(sc_expr_diff(e, x, 0), -3 * exp(-3 * z) * cos(0.8), 1e-12);
    EXPECT_NEAR(sc_expr_diff(e, x, 1), -2 * exp(-3 * z) * sin(0.8), 1e-12);
  }
  sc_expr_free(e);
  /* (1 - tanh(10/(pi z))): its scale |f/f'| is z^2 pi/20, 0.006 at z = 0.2 */
  e = compile("2/(1+exp(2*k*4/(pi*z)))");
  for (double z = 0.2; z <= 1; z += 0.05) {
    const double x[2] = {z, 0}, a = 10 / (pi * z), g = 2 / (1 + exp(2 * a));
    /* d/dz (1 - tanh a) = sech^2(a) a / z, sech^2 without cancellation */
    const double q = exp(-2 * a), exact = 4 * q / ((1 + q) * (1 + q)) * a / z;
    EXPECT(fabs(sc_expr_diff(e, x, 0) - exact) <= 1e-9 * fabs(exact) + 1e-14 * g, "z = %g: %.17g vs %.17g", z,
           sc_expr_diff(e, x, 0), exact);
  }
  sc_expr_free(e);
  /* one-sided where the law ends: sqrt(z) at z = 0.0005 (the central stencil reaches z < 0) */
  e = compile("sqrt(z)");
  {
    const double x[2] = {0.0005, 0};
    const double d = sc_expr_diff(e, x, 0), exact = 0.5 / sqrt(0.0005);
    EXPECT(fabs(d - exact) < 0.05 * exact, "one-sided derivative %.17g vs %.17g", d, exact);
    const double x1[2] = {0.25, 0};
    EXPECT_NEAR(sc_expr_diff(e, x1, 0), 1.0, 1e-11);
  }
  sc_expr_free(e);

  /* refusals: where, and what is allowed */
  refused("2*z+", 4, "ends too early");
  refused("k*zz", 2, "unknown name 'zz' (allowed variables: z, t; constants: pi, e, k; functions: sin");
  refused("sin(z", 5, "')' is missing");
  refused("z, t", 1, "not a list");
  refused("z = 3", 2, "'=' assigns");
  refused("z**2", 2, "unexpected operator");
  refused("\"abc\"", 5, "strings are not allowed");
  refused("", -1, "empty");
  /* comparisons and conditionals are allowed */
  e = compile("z >= 0.5 ? 1 : (z == 0 ? 2 : 3)");
  EXPECT(sc_expr_eval2(e, 0.7, 0) == 1 && sc_expr_eval2(e, 0, 0) == 2 && sc_expr_eval2(e, 0.2, 0) == 3, "conditional");
  sc_expr_free(e);
  return t_finish("expr");
}
