/* The triangle toy model of thesis section 5.2 / Appendix E: triangles that
 * break corners. A shape of class j (size 3^-j) with s sides (3..6) has 6 - s
 * corners left; each breaks in a step with probability p, adding a side to
 * the shape and making a triangle of class j + 1, which does not break in
 * the step it was made in. A hexagon is done. Areas: a class-j triangle has
 * 9^-j, each cut takes 9^-(j+1) from it, so total area is conserved. */
#ifndef SC_TRIBREAK_H
#define SC_TRIBREAK_H

#include <stddef.h>

#include "segcrush/segcrush.h"

enum { SC_TRI_MAX_CLASS = 256 };

typedef struct sc_tribreak {
  long long count[SC_TRI_MAX_CLASS][4]; /* [class][sides - 3] */
  int nclass;                           /* classes in use */
  unsigned long long rng;
} sc_tribreak;

void sc_tribreak_init(sc_tribreak *tb, long triangles, unsigned long long seed);
/* One step. d10_filter: classes smaller than the 10 % area quantile D10 do
 * not break (the thesis' crude rule). Returns 0, or -1 when the shapes
 * would exceed max_shapes or the classes SC_TRI_MAX_CLASS. */
int sc_tribreak_step(sc_tribreak *tb, double p, int d10_filter, long long max_shapes);

/* Expected counts E[class][sides - 3] after `steps` steps without the filter,
 * from the linear recurrence on expectations (each corner breaks
 * independently, so the expected transitions are binomial). */
void sc_tribreak_expected(long triangles, double p, long steps, double (*E)[4], int nclass);

typedef struct sc_tribreak_options {
  long triangles;
  double p;
  const long *steps; /* requested steps, ascending */
  int nsteps;
  unsigned long long seed;
  int d10_filter;
  const char *out_dir;
} sc_tribreak_options;

/* Writes out_dir/tribreak.csv (step,class,size,sides,count), cdf.csv
 * (step,size,cdf: area passing each size) and cdf.png. */
sc_status sc_tribreak_run(const sc_tribreak_options *o, char *err, size_t errlen);

#endif
