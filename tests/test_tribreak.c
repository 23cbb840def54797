/* The triangle toy model against the exact expectation. Without the D10
 * filter each corner breaks independently with probability p, so expected
 * counts follow a linear recurrence (sc_tribreak_expected):
 *   E'[j][s + K] += E[j][s] C(6-s, K) p^K (1-p)^(6-s-K),
 *   E'[j+1][3]   += E[j][s] (6 - s) p          (children start as triangles).
 * The recurrence is checked by hand for one step, and the mean count per class
 * over 2000 seeds must lie within 4 standard errors of it after 1..5 steps.
 * Total area is conserved exactly (every cut moves 9^-(j+1) to a child). */
#include <stdlib.h>
#include <string.h>

#include "support.h"
#include "tribreak.h"

int main(void) {
  const long tri = 10;
  const double p = 0.8;
  /* one step by hand: from 10 triangles, E[0][s] = 10 C(3, s-3) p^(s-3) (1-p)^(6-s), E[1][3] = 10 * 3p */
  static double E[SC_TRI_MAX_CLASS][4];
  sc_tribreak_expected(tri, p, 1, E, 8);
  EXPECT_NEAR(E[0][0], 10 * 0.008, 1e-12);
  EXPECT_NEAR(E[0][1], 10 * 3 * 0.8 * 0.04, 1e-12);
  EXPECT_NEAR(E[0][2], 10 * 3 * 0.64 * 0.2, 1e-12);
  EXPECT_NEAR(E[0][3], 10 * 0.512, 1e-12);
  EXPECT_NEAR(E[1][0], 24, 1e-12);

  enum { SEEDS = 2000, STEPS = 5, NC = 8 };
  static double sum[STEPS + 1][NC], sum2[STEPS + 1][NC];
  static sc_tribreak tb;
  double worst = 0;
  for (int seed = 0; seed < SEEDS; seed++) {
    sc_tribreak_init(&tb, tri, 1000 + (unsigned long long)seed * 7919);
    for (int t = 1; t <= STEPS; t++) {
      EXPECT(sc_tribreak_step(&tb, p, 0, 100000000LL) == 0, "step");
      double area = 0;
      for (int j = 0; j < NC; j++) {
        double c = 0;
        for (int s = 0; s < 4; s++) {
          c += (double)tb.count[j][s];
          area += (double)tb.count[j][s] * pow(9.0, -j) * (1 - s / 9.0);
        }
        sum[t][j] += c;
        sum2[t][j] += c * c;
      }
      if (seed == 0) EXPECT(fabs(area - tri) <= 1e-9, "area %.17g after step %d", area, t);
    }
  }
  for (int t = 1; t <= STEPS; t++) {
    sc_tribreak_expected(tri, p, t, E, NC);
    for (int j = 0; j < NC; j++) {
      const double mean = sum[t][j] / SEEDS, var = sum2[t][j] / SEEDS - mean * mean;
      const double se = sqrt(fmax(var, 0) / SEEDS), expect = E[j][0] + E[j][1] + E[j][2] + E[j][3];
      if (expect == 0 && mean == 0) continue;
      /* a class whose count cannot vary (class 0: shapes only gain sides) must match exactly */
      const double z = se > 0 ? fabs(mean - expect) / se : (fabs(mean - expect) <= 1e-9 * fmax(1, expect) ? 0 : INFINITY);
      worst = fmax(worst, z);
      EXPECT(z <= 4, "step %d class %d: mean %.4f, expected %.4f, %.2f standard errors", t, j, mean, expect, z);
      if (t == STEPS && j < 5) printf("step %d, class %d: mean %.3f over %d seeds, expected %.3f (%.2f SE)\n", t, j, mean, SEEDS, expect, z);
    }
  }
  printf("largest deviation over steps 1..5 and classes: %.2f standard errors\n", worst);
  return t_finish("test_tribreak");
}
