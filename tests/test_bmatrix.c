/* B from sizes and the cubic law: model.md section 2 check values. */
#include <math.h>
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

  /* B x by columns: every row's sum in the order of a row-by-row product,
   * so the same bits (the runs' outputs stay bit-for-bit those of the
   * row-wise code); values with many significant bits, of both signs, so
   * that any other order of the sums would round differently */
  unsigned long long state = 12345;
  double M[17 * 17], MT[17 * 17], absMT[17 * 17], x[17], y[17];
  int differ = 0;
  for (int n = 1; n <= 17; n++) {
    for (int k = 0; k < n * n; k++) {
      state = state * 6364136223846793005ULL + 1442695040888963407ULL;
      M[k] = ((double)(state >> 11) / 9007199254740992.0 - 0.5) * 3.1;
    }
    for (int k = 0; k < n; k++) {
      state = state * 6364136223846793005ULL + 1442695040888963407ULL;
      x[k] = (double)(state >> 11) / 9007199254740992.0;
    }
    sc_bmatrix_transpose(n, M, 0, MT);
    sc_bmatrix_transpose(n, M, 1, absMT);
    for (int i = 0; i < n; i++)
      for (int j = 0; j < n; j++) {
        EXPECT(MT[j * n + i] == M[i * n + j], "transpose n=%d (%d,%d)", n, i, j);
        EXPECT(absMT[j * n + i] == fabs(M[i * n + j]), "|B|^T n=%d (%d,%d)", n, i, j);
      }
    for (int rows = n - 1; rows <= n; rows++) {
      if (rows < 1) continue;
      for (int i = 0; i < 17; i++) y[i] = -1;
      sc_bmatrix_times(n, rows, MT, x, y);
      for (int i = 0; i < rows; i++) {
        double s = 0;
        for (int j = 0; j < n; j++) s += M[i * n + j] * x[j];
        EXPECT(y[i] == s, "B x by columns, n=%d rows=%d row %d: %.17g, row-wise %.17g", n, rows, i, y[i], s);
        /* the other order of the same sum rounds differently somewhere */
        double r = 0;
        for (int j = n - 1; j >= 0; j--) r += M[i * n + j] * x[j];
        differ += r != s;
      }
      for (int i = rows; i < 17; i++) EXPECT(y[i] == -1, "n=%d rows=%d: row %d written", n, rows, i);
    }
  }
  EXPECT(differ > 10, "the test values are sensitive to the order of a sum (%d rows)", differ);
  return t_finish("test_bmatrix");
}
