/* Small helpers shared by the C tests: a failure counter and a way to run a
 * scene through the operator and integrator without writing files. */
#ifndef SC_TEST_SUPPORT_H
#define SC_TEST_SUPPORT_H

#include <math.h>
#include <stdio.h>

#include "integrate/integrator.h"
#include "numerics/kt.h"
#include "scene/scene.h"

extern int t_failures;

#define EXPECT(cond, ...)                                              \
  do {                                                                 \
    if (!(cond)) {                                                     \
      t_failures++;                                                    \
      fprintf(stderr, "FAIL %s:%d: %s: ", __FILE__, __LINE__, #cond);  \
      fprintf(stderr, __VA_ARGS__);                                    \
      fputc('\n', stderr);                                             \
    }                                                                  \
  } while (0)

#define EXPECT_NEAR(a, b, tol)                                                             \
  EXPECT(fabs((double)(a) - (double)(b)) <= (tol), "%s = %.17g, %s = %.17g, |diff| %.3g > %.3g", #a, \
         (double)(a), #b, (double)(b), fabs((double)(a) - (double)(b)), (double)(tol))

/* Exits 0 when nothing failed; prints a ctest-friendly last line. */
int t_finish(const char *name);

/* Loads scene text (with --set style overrides); aborts the test on error. */
sc_scene *t_scene(const char *yaml, const char *const *sets, size_t nsets);

/* Runs a scene to t_end with its own method and returns the full final
 * state (ncells x n, every column, caller frees). rhs_evals and steps may be NULL. */
double *t_run(const sc_scene *scene, long *rhs_evals, long *steps);

/* Runs a scene through the simulation core (all checks, no files) and
 * returns every output of the recorded column (nout x nz x n, caller
 * frees); report may be NULL. */
double *t_history(const sc_scene *scene, long *nout, sc_run_report *report);

/* 1 when text (len characters) reads back through strtod to x exactly (the
 * same bits) and no text of fewer significant digits does: the shortest
 * round-trip text of x. An oracle built from strtod and snprintf alone. */
int t_shortest_of(const char *text, size_t len, double x);

/* Whether some decimal of k significant digits reads back to x (the oracle behind t_shortest_of). */
int t_k_digits_round_trip(double x, int k);

/* max |a - b| over len entries */
double t_maxdiff(const double *a, const double *b, size_t len);

#endif
