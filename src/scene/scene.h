/* The validated scene as plain values (the schema and its checks are in
 * scene.c; model.md section 5 lists the defaults). */
#ifndef SC_SCENE_H
#define SC_SCENE_H

#include "physics/velocity.h"
#include "segcrush/segcrush.h"
#include "ynode.h"

typedef enum { SC_PRESSURE_TOTAL, SC_PRESSURE_THESIS, SC_PRESSURE_OFF } sc_pressure_form;
typedef enum { SC_SPEED_EIGEN, SC_SPEED_GERSHGORIN, SC_SPEED_FIELD } sc_local_speed;
typedef enum { SC_METHOD_HEUN, SC_METHOD_ERK, SC_METHOD_IMEX, SC_METHOD_BDF } sc_method;
typedef enum { SC_SEGREGATION_PAIRWISE, SC_SEGREGATION_ASYMMETRIC } sc_segregation;

/* One scheduled breakage event at one time (model.md section 6). */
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

typedef struct sc_config {
  const char *name;
  int n;               /* species */
  const double *sizes; /* n grain diameters, any order */
  char **names;        /* n names */
  double *B;           /* n x n, row-major, B[nu*n+mu] > 0: nu rises relative to mu */
  sc_pressure_form pressure;
  double C, D, P0;
  int physical;        /* C, D, P0 derived from the physical block (eq. 2.25) */
  sc_segregation segregation;
  double kappa, A_kappa; /* asymmetric flux: kappa, and A_kappa as used (default resolved) */
  int shear_rate_B;    /* flux.shear_rate_B: B = (B0 + sqrt|du/dz|) B_base at the faces */
  double B0;
  double bscale_max;   /* the largest factor B0 + sqrt|du/dz| over faces and (sampled) times */
  int nz, nx;          /* cells per column; columns */
  double lx;
  long ncells;         /* nx * nz */
  double *phi0;        /* ncells x n, cell-major, column after column: phi0[((j*nz + i)*n + k] */
  double t_end, output_dt;
  sc_method method;
  double dt;           /* heun step; erk initial step (0: estimated) */
  double rtol, atol;
  double phi_tol;      /* a fraction outside [-phi_tol, 1 + phi_tol] stops the run */
  long max_steps;      /* per output interval (erk) */
  sc_local_speed local_speed;
  const char *erk_table;
  const char *imex_table;
  int bdf_max_order;
  int predictor;         /* imex */
  long lsetup_frequency; /* imex, bdf; 0: SUNDIALS default */
  const char *out_dir;
  int write_csv, write_netcdf; /* output.format */
  int write_field;     /* output.field: the whole 2D field at every output */
  /* breakage (absent: nevents 0, fragments NULL) */
  int nevents;
  sc_event *events;     /* sorted by time, listing order at equal times */
  double *fragments;    /* n x n, b[receiver * n + parent]; each used column sums to 1 */
  const char *velocity_profile; /* its name: none, plug, hyperbolic, cyclic, table */
  sc_velocity velocity;
  int ntriggers;
  sc_trigger *triggers;
  int has_rates;        /* continuous breakage (breakage.rates) */
  double rate_k0, rate_exponent;
  int *rate_parent;     /* n: breaks under the rates (has a fragment column) */
  double *strength;     /* n: sigma_nu */
} sc_config;

struct sc_scene {
  sc_ynode *tree;  /* resolved: defaults and --set applied */
  char **origins;  /* strings the tree's nodes point at */
  size_t norigins;
  double *sizes;
  int *event_parents;      /* storage behind cfg.events */
  double *event_fractions;
  double *trigger_sigma;
  sc_velocity_table vtable;
  sc_config cfg;
};

const sc_config *sc_scene_config(const sc_scene *scene);

/* The species indices in ascending (or descending) size, ties in listing order. */
void sc_species_by_size(const sc_config *cfg, int *order, int descending);

/* A new scene: the resolved tree of base with further --set overrides. */
sc_status sc_scene_reload(const sc_scene *base, const char *const *sets, size_t nsets, sc_scene **out, char *err,
                          size_t errlen);

/* A scene error found after loading (e.g. by the run's pre-flight checks),
 * at the mark of the dotted key path. Returns SC_ERR_SCENE. */
sc_status sc_scene_error_at(const sc_scene *scene, const char *path, char *err, size_t errlen, const char *fmt, ...)
    __attribute__((format(printf, 5, 6)));

#endif
