/* B from sizes and the cubic law: model.md section 2 check values. */
#include <stdlib.h>

#include "physics/bmatrix.h"
#include "support.h"

int main(void) {
  /* eq. 4.1, alpha = 0.2, s0 = 4 */
  EXPECT_NEAR(sc_size_ratio_law(1.1, 0.2, 4), 0.1682, 1e-14);
  EXPECT_NEAR(sc_size_ratio_law(1.2, 0.2, 4), 0.3136, 1e-14);
  EXPECT_NEAR(sc_size_ratio_law(1.25, 0.2, 4), 0.378125, 1e-14);
  EXPECT_NEAR(sc_size_ratio_law(1.5, 0.2, 4), 0.625, 1e-14);
  EXPECT_NEAR(sc_size_ratio_law(2, 0.2, 4), 0.8, 1e-14);
  EXPECT_NEAR(sc_size_ratio_law(1, 0.2, 4), 0, 0);
  EXPECT_NEAR(sc_size_ratio_law(4, 0.2, 4), 0, 0);
  /* eq. 5.11 peaks at s = 22/3: 0.001 (38/3)^2 (19/3) = 27.436/27 = 1.016 (model.md section 3) */
  EXPECT_NEAR(sc_size_ratio_law(22.0 / 3, 0.001, 20), 27.436 / 27, 1e-13);
  EXPECT(sc_size_ratio_law(22.0 / 3 + 1e-3, 0.001, 20) < 27.436 / 27, "maximum at 22/3");
  EXPECT(sc_size_ratio_law(22.0 / 3 - 1e-3, 0.001, 20) < 27.436 / 27, "maximum at 22/3");

  /* sizes in any order: the larger species rises (B > 0), antisymmetric */
  const double sizes[3] = {1.0, 1.5, 1.2};
  double B[9];
  sc_bmatrix_from_sizes(3, sizes, 0.2, 4, B);
  EXPECT_NEAR(B[1 * 3 + 0], 0.625, 1e-14);      /* 1.5 over 1.0 */
  EXPECT_NEAR(B[2 * 3 + 0], 0.3136, 1e-14);     /* 1.2 over 1.0 */
  EXPECT_NEAR(B[1 * 3 + 2], 0.378125, 1e-13);   /* 1.5 over 1.2 = 1.25 */
  for (int i = 0; i < 3; i++) {
    EXPECT(B[i * 3 + i] == 0, "diagonal %d", i);
    for (int j = 0; j < 3; j++) EXPECT(B[i * 3 + j] == -B[j * 3 + i], "antisymmetry %d %d", i, j);
  }
  /* equal sizes do not segregate */
  const double same[2] = {1.3, 1.3};
  sc_bmatrix_from_sizes(2, same, 0.2, 4, B);
  EXPECT(B[1] == 0 && B[2] == 0, "equal sizes give B = 0");
  return t_finish("test_bmatrix");
}
