/* The imposed shear velocity u(z, t) of model.md section 4 and its shear
 * rate du/dz: analytic for plug, hyperbolic and cyclic, finite differences
 * of the table for a measured (or generated) profile. */
#ifndef SC_VELOCITY_H
#define SC_VELOCITY_H

typedef enum { SC_VEL_NONE, SC_VEL_PLUG, SC_VEL_HYPERBOLIC, SC_VEL_CYCLIC, SC_VEL_TABLE } sc_velocity_kind;

/* u on a (t, z) grid: u[k * nzt + i] at time t[k], height z[i]; both
 * strictly increasing. Bilinear in between; periodic in t with period
 * t[nt-1] - t[0] when periodic, else t must stay within [t[0], t[nt-1]].
 * Below z[0] and above z[nzt-1] u keeps its end value (and du/dz is 0). */
typedef struct sc_velocity_table {
  int nt, nzt;
  double *t, *z, *u;
  double *dudz; /* nt x nzt: nodal shear rates (one-sided at the ends, central inside) */
  int periodic;
} sc_velocity_table;

typedef struct sc_velocity {
  sc_velocity_kind kind;
  double U, beta, T;
  const sc_velocity_table *table;
} sc_velocity;

/* The hyperbolic shape at time t: surface velocity u_s and shape beta
 * (steady: U and beta; cyclic: U sin(pi t/T) and 5 cos(2 pi t/T) + 5.5). */
void sc_velocity_shape(const sc_velocity *v, double t, double *us, double *beta);
double sc_velocity_u(const sc_velocity *v, double z, double t);
double sc_velocity_dudz(const sc_velocity *v, double z, double t);
/* A bound on |u| over all z and t (for the explicit x-transport limit). */
double sc_velocity_max_speed(const sc_velocity *v);
/* Fills the table's nodal shear rates. */
void sc_velocity_table_derive(sc_velocity_table *tb);

#endif
