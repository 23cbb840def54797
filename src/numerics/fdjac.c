#include "fdjac.h"

#include <float.h>
#include <math.h>
#include <string.h>

int sc_fd_block_jacobian(sc_fd_rhs f, void *ctx, double t, const double *y, const double *f0, int nz, int m, int w,
                         double *ywork, double *fwork, double *blocks) {
  const int width = 2 * w + 1;
  const size_t mm = (size_t)m * m, neq = (size_t)nz * m;
  const double sqrt_eps = sqrt(DBL_EPSILON);
  memcpy(ywork, y, neq * sizeof *y);
  for (int colour = 0; colour < width; colour++)
    for (int c = 0; c < m; c++) {
      for (int j = colour; j < nz; j += width) {
        const size_t k = (size_t)j * m + c;
        ywork[k] = y[k] + sqrt_eps * fmax(fabs(y[k]), 1e-2);
      }
      const int rc = f(t, ywork, fwork, ctx);
      if (rc) return rc;
      for (int j = colour; j < nz; j += width) {
        const size_t k = (size_t)j * m + c;
        const double h = ywork[k] - y[k]; /* the increment as represented */
        ywork[k] = y[k];
        const int lo = j - w < 0 ? 0 : j - w, hi = j + w >= nz ? nz - 1 : j + w;
        for (int i = lo; i <= hi; i++) {
          double *blk = blocks + ((size_t)i * width + (size_t)(j - i + w)) * mm;
          for (int r = 0; r < m; r++) {
            const size_t row = (size_t)i * m + r;
            blk[(size_t)r * m + c] += (fwork[row] - f0[row]) / h;
          }
        }
      }
    }
  return 0;
}
