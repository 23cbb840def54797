/* What can be said of a run description without reading any file. */
#include "config.h"

void sc_species_by_size(const sc_config *cfg, int *order, int descending) {
  for (int k = 0; k < cfg->n; k++) order[k] = k;
  for (int a = 1; a < cfg->n; a++) /* insertion sort: n is small, and it keeps ties in order */
    for (int b = a; b > 0; b--) {
      const double x = cfg->sizes[order[b]], y = cfg->sizes[order[b - 1]];
      if (!(descending ? x > y : x < y)) break;
      const int tmp = order[b];
      order[b] = order[b - 1];
      order[b - 1] = tmp;
    }
}
