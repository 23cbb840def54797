/* The run description: a validated scene as plain values (model.md
 * sections 2-6 name them; docs/scenes.md lists the keys they come from).
 * It sits below everything else: physics, numerics, the integrators and
 * the outputs read only this, never the YAML that src/scene/ parses it from.
 * The scene owns every array here; nothing in this header allocates. */
#ifndef SC_CONFIG_H
#define SC_CONFIG_H

typedef enum { SC_PRESSURE_TOTAL, SC_PRESSURE_THESIS, SC_PRESSURE_OFF } sc_pressure_form;
typedef enum { SC_SPEED_EIGEN, SC_SPEED_GERSHGORIN, SC_SPEED_FIELD } sc_local_speed;
typedef enum { SC_METHOD_HEUN, SC_METHOD_ERK, SC_METHOD_IMEX, SC_METHOD_BDF } sc_method;
typedef enum { SC_SEGREGATION_PAIRWISE, SC_SEGREGATION_ASYMMETRIC } sc_segregation;

/* ---- the imposed shear velocity (model.md section 4) ---- */

typedef enum { SC_VEL_NONE, SC_VEL_PLUG, SC_VEL_HYPERBOLIC, SC_VEL_CYCLIC, SC_VEL_TABLE, SC_VEL_EXPRESSION } sc_velocity_kind;

/* An expression of the scene's (physics/expr.h); the scene owns it. */
struct sc_expr;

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
  struct sc_expr *u;   /* expression (and the named families couette, exponential): u(z, t) */
  double umax;         /* expression: the largest |u| over the load-time samples, with a margin (read_velocity.c) */
} sc_velocity;

/* ---- the breakage schedule (model.md section 6) ---- */

/* One scheduled breakage event at one time. */
typedef struct sc_event {
  double t;
  int listed;             /* its index in breakage.events: the order at equal times */
  int nparents;
  const int *parents;     /* species indices */
  const double *fractions; /* broken fraction of each parent, in [0, 1) */
} sc_event;

/* A state-triggered event. when: load fires for species k when the largest
 * load per grain over the column, (P0 + 1 - z)(1 + sum_mu B_num phi_mu),
 * rises through its strength sigma[k], and re-arms once it has fallen below;
 * when: reversal fires at every zero of the top-plate velocity u_s(t). */
typedef struct sc_trigger {
  int listed;
  int nspecies;
  const int *species;
  const double *fractions;
  const double *sigma;  /* load: the strengths; reversal: NULL */
  int reversal;         /* 1: when: reversal, fires at every zero of u_s(t), all cells, no arming */
} sc_trigger;

/* ---- what a study asks of every output (observe:) ---- */

typedef enum {
  SC_OBS_PHI,          /* phi of a species in the cell holding z (2D: and x; without x the recorded column) */
  SC_OBS_MEAN,         /* volume-weighted mean of phi over the band [z0, z1], cells counted by their overlap */
  SC_OBS_CENTROID,     /* sum phi z dz / sum phi dz, z at cell centres */
  SC_OBS_SEGREGATION,  /* the segregation distance of the recorded column (segregation.csv) */
  SC_OBS_MASS,         /* sum phi dz: the species' share of the column's volume */
  SC_OBS_TRIGGER       /* a breakage trigger's criterion (triggers.csv) */
} sc_observable_kind;

/* One named observable. 2D grids: mean, centroid and mass are over the
 * whole box (the mean over its columns). */
typedef struct sc_observable {
  const char *name;
  sc_observable_kind kind;
  int species;      /* phi, mean, centroid, mass; a load trigger's watched species; else -1 */
  long cell;        /* phi: the cell (j * nz + i with a column, i in the recorded column without) */
  int in_field;     /* phi: cell indexes the whole 2D field (x given) */
  double z0, z1;    /* mean: the band */
  int trigger, slot; /* trigger: index in triggers[], and the watched species' slot (0 for reversal) */
} sc_observable;

/* ---- the run ---- */

typedef struct sc_config {
  const char *name;
  /* species and the segregation matrix */
  int n;               /* species */
  const double *sizes; /* n grain diameters, any order */
  char **names;        /* n names */
  double *B;           /* n x n, row-major, B[nu*n+mu] > 0: nu rises relative to mu */
  /* flux terms and the non-dimensional groups */
  sc_pressure_form pressure;
  double C, D, P0;
  struct sc_expr *D_law; /* params.D as an expression in z, t, gamma_dot, dbar (D is then 0); NULL: D */
  double D_law_max;      /* its largest value over the load-time samples, times 1.1 (the explicit limit's bound) */
  const char *D_text;    /* the expression's text, for summaries and titles (owned by the scene); NULL: D */
  int physical;        /* C, D, P0 derived from the physical block (eq. 2.25) */
  double time_scale, length_scale; /* physical: T [s] and s [m], t and z times these are dimensional; else 0 */
  sc_segregation segregation;
  double kappa, A_kappa; /* asymmetric flux: kappa, and A_kappa as used (default resolved) */
  int shear_rate_B;    /* flux.shear_rate_B: B = (B0 + sqrt|du/dz|) B_base at the faces */
  double B0;
  struct sc_expr *partition; /* flux.stress_partition: F(phi, Bphi, d), f^nu = F_nu / sum F (total form); NULL: eq. 2.15 */
  double partition_bound; /* the largest spectral radius of df/dphi over the load-time samples, times 1.1 */
  struct sc_expr *shear_factor; /* or B = F(gamma_dot) B_base, F this expression in gamma_dot = |du/dz|; NULL: B0 + sqrt */
  double bscale_max;   /* the largest factor B0 + sqrt|du/dz| over faces and (sampled) times */
  /* grid and initial state */
  int nz, nx;          /* cells per column; columns */
  double lx;
  long ncells;         /* nx * nz */
  double *phi0;        /* ncells x n, cell-major, column after column: phi0[((j*nz + i)*n + k] */
  /* time and solver settings */
  double t_end, output_dt;
  sc_method method;
  double dt;           /* heun step; erk initial step (0: estimated) */
  int dt_auto;         /* heun with solver.dt: auto, not yet resolved (sc_scene_resolve_dt); dt is 0 */
  double dt_safety;    /* solver.dt: auto takes at most this fraction of the stability bound */
  double rtol, atol;
  double phi_tol;      /* a fraction outside [-phi_tol, 1 + phi_tol] stops the run */
  long max_steps;      /* per output interval (erk) */
  sc_local_speed local_speed;
  const char *erk_table;
  const char *imex_table;
  int bdf_max_order;
  int predictor;         /* imex */
  long lsetup_frequency; /* imex, bdf; 0: SUNDIALS default */
  long jacobian_frequency; /* imex, bdf; 0: the method's default (imex 1, bdf CVODE's 51) */
  /* step control and Newton settings (solver.adaptivity ...), ARKODE's and CVODE's defaults unless set */
  int adaptivity;        /* erk, imex: ARKODE's controller number 0..5 (0: PID) */
  int adaptivity_order;  /* erk, imex: 1: the method's order in the exponents (ARKODE's pq), 0: the embedding's */
  double max_growth, step_hold; /* erk, imex: ARKStepSetMaxGrowth, ARKStepSetFixedStepBounds' upper bound */
  double error_bias, safety, max_efail_growth, max_cfail_growth;
  int max_newton_iters;  /* imex, bdf */
  double newton_conv_coef; /* imex, bdf; 0: the method's default */
  /* the files the scene reads (initial.field, velocity.file), absolute; NULL when not used */
  const char *input_files[2];
  /* output */
  const char *out_dir;
  int write_csv, write_netcdf; /* output.format */
  int write_field;     /* output.field: the whole 2D field at every output */
  double checkpoint_every; /* output.checkpoint_every; 0: checkpoints only at a signal */
  /* breakage (absent: nevents 0, fragments NULL) */
  int nevents;
  sc_event *events;     /* sorted by time, listing order at equal times */
  double *fragments;    /* n x n, b[receiver * n + parent]; each used column sums to 1 */
  const char *velocity_profile; /* its name: none, plug, hyperbolic, cyclic, table, couette, exponential, expression */
  sc_velocity velocity;
  int ntriggers;
  sc_trigger *triggers;
  int has_rates;        /* continuous breakage (breakage.rates) */
  double rate_k0, rate_exponent;
  struct sc_expr *rate_law; /* breakage.rates.expression: k in load, strength, d, gamma_dot, t; NULL: k0, exponent */
  int *rate_parent;     /* n: breaks under the rates (has a fragment column) */
  double *strength;     /* n: sigma_nu */
  /* observe: (absent: nobservables 0) */
  int nobservables;
  sc_observable *observables;
} sc_config;

/* The species indices in ascending (or descending) size, ties in listing order. */
void sc_species_by_size(const sc_config *cfg, int *order, int descending);

#endif
