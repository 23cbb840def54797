#include "tribreak.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "output/plot.h"
#include "output/writer.h"

static double uniform(unsigned long long *s) { /* splitmix64 */
  unsigned long long z = (*s += 0x9E3779B97F4A7C15ULL);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  z ^= z >> 31;
  return (double)(z >> 11) * 0x1.0p-53;
}

void sc_tribreak_init(sc_tribreak *tb, long triangles, unsigned long long seed) {
  memset(tb, 0, sizeof *tb);
  tb->count[0][0] = triangles;
  tb->nclass = 1;
  tb->rng = seed;
}

static double shape_area(int j, int sides) { return pow(9.0, -j) * (1 - (sides - 3) / 9.0); }

/* D10: the smallest class size at which the area passing reaches 10 % */
static double d10(const sc_tribreak *tb) {
  double total = 0;
  for (int j = 0; j < tb->nclass; j++)
    for (int s = 0; s < 4; s++) total += (double)tb->count[j][s] * shape_area(j, s + 3);
  double passing = 0;
  for (int j = tb->nclass - 1; j >= 0; j--) {
    for (int s = 0; s < 4; s++) passing += (double)tb->count[j][s] * shape_area(j, s + 3);
    if (passing >= 0.1 * total) return pow(3.0, -j);
  }
  return 1;
}

int sc_tribreak_step(sc_tribreak *tb, double p, int d10_filter, long long max_shapes) {
  static long long next[SC_TRI_MAX_CLASS][4];
  memset(next, 0, sizeof next);
  const double limit = d10_filter ? d10(tb) : 0;
  long long shapes = 0;
  int nclass = tb->nclass;
  for (int j = 0; j < tb->nclass; j++) {
    const int breaks = pow(3.0, -j) >= limit * (1 - 1e-12);
    long long children = 0;
    for (int s = 0; s < 4; s++) {
      const long long c = tb->count[j][s];
      const int corners = 3 - s;
      if (!c) continue;
      if (!breaks || !corners) {
        next[j][s] += c;
        continue;
      }
      for (long long k = 0; k < c; k++) {
        int K = 0;
        for (int q = 0; q < corners; q++) K += uniform(&tb->rng) < p;
        next[j][s + K]++;
        children += K;
      }
    }
    if (children) {
      if (j + 1 >= SC_TRI_MAX_CLASS) return -1;
      next[j + 1][0] += children;
      if (j + 2 > nclass) nclass = j + 2;
    }
  }
  for (int j = 0; j < nclass; j++)
    for (int s = 0; s < 4; s++) shapes += next[j][s];
  if (shapes > max_shapes) return -1;
  memcpy(tb->count, next, sizeof next);
  tb->nclass = nclass;
  return 0;
}

void sc_tribreak_expected(long triangles, double p, long steps, double (*E)[4], int nclass) {
  double next[SC_TRI_MAX_CLASS][4];
  for (int j = 0; j < nclass; j++)
    for (int s = 0; s < 4; s++) E[j][s] = 0;
  E[0][0] = (double)triangles;
  for (long t = 0; t < steps; t++) {
    memset(next, 0, sizeof next);
    for (int j = 0; j < nclass; j++)
      for (int s = 0; s < 4; s++) {
        const int corners = 3 - s;
        /* binomial(corners, p) over the number of breaks K */
        for (int K = 0; K <= corners; K++) {
          const double pk = (corners == 3 ? (K == 0 || K == 3 ? 1 : 3) : corners == 2 ? (K == 1 ? 2 : 1) : 1) *
                            pow(p, K) * pow(1 - p, corners - K);
          next[j][s + K] += E[j][s] * pk;
        }
        if (j + 1 < nclass) next[j + 1][0] += E[j][s] * corners * p;
      }
    for (int j = 0; j < nclass; j++)
      for (int s = 0; s < 4; s++) E[j][s] = next[j][s];
  }
}

sc_status sc_tribreak_run(const sc_tribreak_options *o, char *err, size_t errlen) {
  if (sc_mkdir_p(o->out_dir, err, errlen)) return SC_ERR_IO;
  char path[4096];
  FILE *tab = NULL, *cdf = NULL;
  if (!sc_path_join(path, sizeof path, o->out_dir, "tribreak.csv")) tab = fopen(path, "w");
  if (!sc_path_join(path, sizeof path, o->out_dir, "cdf.csv")) cdf = fopen(path, "w");
  if (!tab || !cdf) {
    if (tab) fclose(tab);
    if (cdf) fclose(cdf);
    snprintf(err, errlen, "%s: cannot write tribreak.csv or cdf.csv", o->out_dir);
    return SC_ERR_IO;
  }
  fprintf(tab, "step,class,size,sides,count\n");
  fprintf(cdf, "step,size,cdf\n");
  static sc_tribreak tb;
  sc_tribreak_init(&tb, o->triangles, o->seed);
  static double xs[16][SC_TRI_MAX_CLASS], ys[16][SC_TRI_MAX_CLASS];
  sc_plot_series series[16];
  char labels[16][32];
  int nseries = 0;
  long step = 0;
  sc_status st = SC_OK;
  for (int r = 0; r < o->nsteps && !st; r++) {
    while (step < o->steps[r]) {
      if (sc_tribreak_step(&tb, o->p, o->d10_filter, 100000000LL)) {
        snprintf(err, errlen, "step %ld would need more than 1e8 shapes or %d classes; use --d10-filter or fewer steps",
                 step + 1, SC_TRI_MAX_CLASS);
        st = SC_ERR_RUN;
        break;
      }
      step++;
    }
    if (st) break;
    double total = 0;
    for (int j = 0; j < tb.nclass; j++)
      for (int s = 0; s < 4; s++) {
        fprintf(tab, "%ld,%d,", step, j);
        sc_fput_number(tab, pow(3.0, -j));
        fprintf(tab, ",%d,%lld\n", s + 3, tb.count[j][s]);
        total += (double)tb.count[j][s] * shape_area(j, s + 3);
      }
    double passing = 0;
    int k = 0;
    for (int j = tb.nclass - 1; j >= 0; j--) {
      for (int s = 0; s < 4; s++) passing += (double)tb.count[j][s] * shape_area(j, s + 3);
      fprintf(cdf, "%ld,", step);
      sc_fput_number(cdf, pow(3.0, -j));
      fputc(',', cdf);
      sc_fput_number(cdf, passing / total);
      fputc('\n', cdf);
      if (nseries < 16) xs[nseries][k] = pow(3.0, -j), ys[nseries][k++] = passing / total;
    }
    if (nseries < 16) {
      snprintf(labels[nseries], sizeof labels[0], "step %ld", step);
      series[nseries] = (sc_plot_series){labels[nseries], k, xs[nseries], ys[nseries], NULL};
      nseries++;
    }
  }
  if (fclose(tab) | fclose(cdf) && !st) {
    snprintf(err, errlen, "%s: write failed", o->out_dir);
    st = SC_ERR_IO;
  }
  if (!st && nseries) {
    sc_path_join(path, sizeof path, o->out_dir, "cdf.png");
    char title[96];
    snprintf(title, sizeof title, "triangle breakage: %ld triangles, p = %g%s", o->triangles, o->p,
             o->d10_filter ? ", D10 filter" : "");
    if (sc_plot_semilogx(path, title, "size", "area passing (CDF)", series, nseries, err, errlen)) st = SC_ERR_IO;
  }
  return st;
}
