/* The imposed shear velocity u(z, t) of model.md section 4 and its shear
 * rate du/dz: analytic for plug, hyperbolic and cyclic, finite differences
 * of the table for a measured (or generated) profile, and of the expression
 * for one given as a law (expr.h). */
#ifndef SC_VELOCITY_H
#define SC_VELOCITY_H

#include "config/config.h" /* sc_velocity, sc_velocity_table */

/* The hyperbolic shape at time t: surface velocity u_s and shape beta
 * (steady: U and beta; cyclic: U sin(pi t/T) and 5 cos(2 pi t/T) + 5.5). */
void sc_velocity_shape(const sc_velocity *v, double t, double *us, double *beta);
double sc_velocity_u(const sc_velocity *v, double z, double t);
double sc_velocity_dudz(const sc_velocity *v, double z, double t);
/* A bound on |u| over all z and t (for the explicit x-transport limit; for
 * an expression its sampled largest value with a margin). */
double sc_velocity_max_speed(const sc_velocity *v);
/* Fills the table's nodal shear rates. */
void sc_velocity_table_derive(sc_velocity_table *tb);

#endif
