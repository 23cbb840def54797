/* When two times of the loop are one: events, outputs, checkpoints and
 * t_end computed by different sums (12 x 0.05 = 0.6000000000000001 against
 * an event at 0.6) must not make the loop ask an integrator for a step of a
 * few ulps, which ARKODE and CVODE refuse as "tout too close to t0". */
#ifndef SC_TIMES_H
#define SC_TIMES_H

#include <float.h>
#include <math.h>

/* The tolerance, in units of the larger time's ulp. */
#define SC_TIME_ULPS 64

/* 1 when a and b are the same time: within SC_TIME_ULPS ulps of the
 * larger. HUGE_VAL (no time) is the same only as itself. */
static inline int sc_time_same(double a, double b) {
  if (isinf(a) || isinf(b)) return a == b;
  return fabs(a - b) <= SC_TIME_ULPS * DBL_EPSILON * fmax(fabs(a), fabs(b));
}

/* a before b, and not the same time. */
static inline int sc_time_before(double a, double b) { return a < b && !sc_time_same(a, b); }

#endif
