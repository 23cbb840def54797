/* segcrush: granular size segregation coupled with crushing in a sheared,
 * normally loaded shear box. Public API (model: docs/model.md).
 *
 * Every function that can fail returns an sc_status and writes a message with
 * its context into the caller's buffer. Handles are opaque; *_free takes T**
 * and sets it to NULL. */
#ifndef SEGCRUSH_H
#define SEGCRUSH_H

#include <signal.h>
#include <stddef.h>

/* The version of this header; sc_version() gives the library's (the same
 * for a matching build). CMakeLists.txt reads the project's version here. */
#define SC_VERSION "0.1.0"

#ifdef __cplusplus
extern "C" {
#endif

/* What the shared library exports: this header's functions and nothing
 * else (the rest of the library is built with hidden visibility). */
#if defined(__GNUC__)
#define SC_API __attribute__((visibility("default")))
#else
#define SC_API
#endif

/* Exit statuses of the command line use the same numbers. */
typedef enum {
  SC_OK = 0,
  SC_ERR_RUN = 1,   /* the run went wrong: NaN, negative fraction, solver failure */
  SC_ERR_SCENE = 2, /* bad scene or command line: nothing was written */
  SC_ERR_IO = 3,    /* an output file could not be written */
  SC_INTERRUPTED = 4 /* stopped by a signal after writing a checkpoint; the command line exits 128 + the signal */
} sc_status;

typedef struct sc_scene sc_scene;

/* Loads and validates a scene. path NULL loads the built-in default scene.
 * sets are "a.b=value" overrides applied before validation (value is YAML:
 * a number, a string, or a flow list such as [1, 2]). */
SC_API sc_status sc_scene_load(const char *path, const char *const *sets, size_t nsets,
                        sc_scene **out, char *err, size_t errlen);
/* The same from text in memory; origin names it in messages. */
SC_API sc_status sc_scene_load_text(const char *text, size_t len, const char *origin,
                             const char *const *sets, size_t nsets, sc_scene **out,
                             char *err, size_t errlen);
SC_API void sc_scene_free(sc_scene **scene);
SC_API const char *sc_scene_name(const sc_scene *scene);
SC_API const char *sc_scene_output_dir(const sc_scene *scene);
/* Number of species, cells per column and columns (1 for a single column),
 * for callers that inspect results. */
SC_API int sc_scene_species(const sc_scene *scene);
SC_API int sc_scene_cells(const sc_scene *scene);
SC_API int sc_scene_columns(const sc_scene *scene);
/* The non-dimensional groups the run uses; returns 1 when they were derived
 * from the scene's physical block (eq. 2.25), 0 when given as params. */
SC_API int sc_scene_groups(const sc_scene *scene, double *C, double *D, double *P0);

/* The library's version ("0.1.0"), for bindings that load it at run time. */
SC_API const char *sc_version(void);
/* Species k's name and grain size (k from 0; NULL and NaN out of range). */
SC_API const char *sc_scene_species_name(const sc_scene *scene, int k);
SC_API double sc_scene_species_size(const sc_scene *scene, int k);
/* The width of a 2D grid (grid.lx; 1 for a single column). */
SC_API double sc_scene_width(const sc_scene *scene);
/* A physical scene's time and length scales (T in s, s in m: t and z times
 * these are dimensional); returns 1 for a physical scene, else 0 (both 0). */
SC_API int sc_scene_scales(const sc_scene *scene, double *time_scale, double *length_scale);
/* Resolves solver.dt: auto in place, as the command line does after loading
 * (SC_OK when the scene has none); SC_ERR_SCENE with file:line:col when no
 * usable step exists. */
SC_API sc_status sc_scene_resolve_dt(sc_scene *scene, char *err, size_t errlen);

/* Which part of the right-hand side an evaluation computed. */
enum { SC_RHS_EXPLICIT = 1, SC_RHS_IMPLICIT = 2, SC_RHS_FULL = 3 };

/* Called after every right-hand-side evaluation with the derivative of the
 * evolved state (cell-major: ydot[cell * m + species], m evolved species) and
 * the part evaluated. For tests that need to force a failure; NULL in normal
 * runs. */
typedef void (*sc_rhs_hook)(void *data, double t, int part, double *ydot, int ncells, int m);

typedef struct sc_run_options {
  int quiet;           /* no progress line */
  sc_rhs_hook rhs_hook;
  void *hook_data;
  /* When *stop becomes nonzero (a signal handler sets it to the signal's
   * number), the run finishes its step, writes a checkpoint and stops with
   * SC_INTERRUPTED. NULL: never. */
  const volatile sig_atomic_t *stop;
  /* For tests: restart the integrator after the output at this time (> 0)
   * exactly as a resume from a checkpoint there does, so that a resumed run
   * can be compared bit for bit. 0: never. */
  double restart_at;
  /* For tests: called with hook_data and the stage's name at each step at
   * which a run or a resume changes its files ("moved-aside",
   * "records-copied", "before-rename", ...: src/run.c), so that a test can
   * kill the process there. NULL: never. */
  void (*stage_hook)(void *data, const char *stage);
} sc_run_options;

typedef struct sc_run_report {
  sc_status status;
  double t_final;       /* time reached */
  long steps, failed_steps, rhs_evals;
  long error_test_fails, conv_fails;  /* failed_steps = their sum */
  long rhs_explicit, rhs_implicit;    /* rhs_evals = their sum */
  long newton_iters, lin_setups, jac_evals, klu_factorizations;
  double last_step;
  double heun_dt_limit; /* heun: the estimated explicit limit checked before the run */
  long events;          /* breakage events applied (one per event and time) */
  double volume_moved;  /* total volume moved by them */
  double wall_seconds;
  double max_sum_error; /* max over outputs and cells of |sum phi - 1| */
  /* the active RHS terms and each one's share of the RHS time (sampled on
   * one evaluation in 8), and the mean seconds of a sampled evaluation */
  int nterms;
  char term_names[16][32];
  double term_share[16];
  double rhs_seconds_per_eval;
  long checkpoints;     /* checkpoints written by this run and the runs it resumes */
  double t_checkpoint;  /* time of the last one (-1: none) */
  int signal;           /* status SC_INTERRUPTED: the signal that stopped the run */
  char reason[1024];    /* "completed" or what went wrong, where and when */
} sc_run_report;

/* Runs a scene and writes column.csv, summary.json and scene.resolved.yaml
 * into its output directory. A failed run keeps what it had written and
 * says why in report->reason and summary.json. */
SC_API sc_status sc_run(const sc_scene *scene, const sc_run_options *options, sc_run_report *report,
                 char *err, size_t errlen);

/* ---- runs kept in memory ---- */

/* One output as a run hands it over (valid for the call only). The library
 * fills it: members added later (the observables) go at the end. */
typedef struct sc_output {
  double t;
  const double *phi;   /* the recorded column: nz x n, cell-major (phi[i * n + k]) */
  const double *field; /* a 2D grid's whole field, nx * nz x n, column after column; else NULL */
  int nz, nx, n;
} sc_output;

/* One applied breakage event and parent. */
typedef struct sc_event_record {
  double t;            /* the time reached */
  const char *kind;    /* "scheduled", ... */
  int species;         /* the parent (from 0) */
  int cells;           /* cells it acted on */
  double volume;       /* volume moved */
} sc_event_record;

/* The scene's observables (observe:): how many, and the name of the k-th
 * (from 0; NULL out of range). */
SC_API int sc_scene_observables(const sc_scene *scene);
SC_API const char *sc_scene_observable_name(const sc_scene *scene, int k);

/* Where a run's results go. size is sizeof(sc_run_sinks) as the caller was
 * compiled: members added later (an observables receiver) are appended and
 * ignored for a caller whose size does not reach them. Any receiver may be
 * NULL. output and event return nonzero to stop the run (an I/O failure
 * with err set). summary receives summary.json's text (JSON) at the end,
 * whatever the status. */
typedef struct sc_run_sinks {
  size_t size;
  void *data;
  int (*output)(void *data, const sc_output *out, char *err, size_t errlen);
  int (*event)(void *data, const sc_event_record *event, char *err, size_t errlen);
  void (*summary)(void *data, const char *json);
  /* every output's observables (the scene's observe: list, n of them, in
   * its order: sc_scene_observable_name), after output */
  int (*observables)(void *data, double t, const double *values, int n, char *err, size_t errlen);
} sc_run_sinks;

/* Runs a scene handing every output, event and the summary to sinks. With
 * write_files 0 nothing is written anywhere (checkpoints neither: an
 * interrupted run stops with SC_INTERRUPTED); with 1 the scene's output
 * directory is written as by sc_run as well. Errors as sc_run: a bad scene
 * SC_ERR_SCENE with file:line:col before any output; a run that goes wrong
 * SC_ERR_RUN with the time, cell and species in err and report->reason,
 * after the outputs it reached. */
SC_API sc_status sc_run_to(const sc_scene *scene, const sc_run_options *options, const sc_run_sinks *sinks,
                          int write_files, sc_run_report *report, char *err, size_t errlen);

/* The same, kept by the library in its own buffers (for bindings: nothing
 * calls back into the caller during the run). *results is set whenever the
 * run started, so a failed or interrupted run's outputs can be read; NULL
 * when the scene was refused. */
typedef struct sc_results sc_results;
SC_API sc_status sc_run_collect(const sc_scene *scene, const sc_run_options *options, int write_files,
                                sc_results **results, sc_run_report *report, char *err, size_t errlen);
SC_API long sc_results_outputs(const sc_results *results);
SC_API const double *sc_results_times(const sc_results *results);  /* outputs */
SC_API const double *sc_results_phi(const sc_results *results);    /* outputs x nz x n */
SC_API const double *sc_results_field(const sc_results *results);  /* outputs x nx * nz x n; NULL for a column */
SC_API long sc_results_events(const sc_results *results);
/* Event i (from 0) into *event (its kind valid while results lives); -1 out of range. */
SC_API int sc_results_event(const sc_results *results, long i, sc_event_record *event);
SC_API const char *sc_results_summary(const sc_results *results); /* JSON; "" when none */
/* outputs x the scene's observables (sc_scene_observables); NULL without any */
SC_API const double *sc_results_observables(const sc_results *results);
SC_API void sc_results_free(sc_results **results);

/* segcrush sweep SWEEP.yaml (docs/sweeps.md): loads and validates every
 * member (a bad one: 2 with file:line:col in err, nothing written), then
 * runs them, jobs at a time, into out_dir (NULL: the sweep's own, out/NAME),
 * whose path goes into dir (dirlen bytes; dir may be NULL). Returns the
 * command line's exit status: 0 all completed, 1 a member failed (the
 * others ran), 2 refused, 3 the sweep's files could not be written, 128 + N
 * when signal N (*stop) stopped it. */
SC_API int sc_sweep_run(const char *path, const char *const *sets, size_t nsets, const char *out_dir, int jobs,
                        int quiet, const volatile sig_atomic_t *stop, char *dir, size_t dirlen, char *err,
                        size_t errlen);

/* segcrush fit FIT.yaml (docs/fit.md): fits the fit file's free scene keys
 * to its data, the Jacobian's runs on jobs forked workers, and writes
 * fit.json, fit.csv and best/ into out_dir (NULL: out/NAME), whose path
 * goes into dir (dirlen bytes; dir may be NULL). Returns the command
 * line's exit status: 0 converged, 1 failed or max_evals (fit.json says
 * which), 2 refused (file:line:col in err, nothing written), 3 the output
 * could not be written, 128 + N when signal N (*stop) stopped it after an
 * evaluation (the best so far written). */
SC_API int sc_fit(const char *path, const char *const *sets, size_t nsets, const char *out_dir, int jobs, int quiet,
                  const volatile sig_atomic_t *stop, char *dir, size_t dirlen, char *err, size_t errlen);

/* Continues the run in dir from its checkpoint.nc (docs/checkpoint.md):
 * every output file is cut back to what it held at the checkpoint and
 * appended to. sets may change only time.t_end, time.output_dt,
 * output.checkpoint_every and solver.max_steps; anything else, a checkpoint
 * that is missing or corrupt, or one whose scene is not dir's
 * scene.resolved.yaml, is refused with SC_ERR_SCENE before any file is
 * touched. */
SC_API sc_status sc_resume(const char *dir, const char *const *sets, size_t nsets, const sc_run_options *options,
                    sc_run_report *report, char *err, size_t errlen);

/* segcrush workprec: what accuracy costs in time for each method. */
typedef struct sc_workprec_options {
  const char *out_dir;    /* writes workprec.csv, workprec.png, workprec.json, scene.resolved.yaml */
  unsigned methods;       /* bit k: method k of heun, erk, imex, bdf */
  const double *tols;     /* relative tolerances for erk, imex, bdf (atol = 1e-3 rtol) */
  int ntols;
  double ref_rtol;        /* the bdf reference's rtol; 0: 1e-9 (not tied to tols) */
  int heun_dts;           /* how many halvings of heun's step below its stability limit */
  int repeats;            /* wall time is the median of this many runs */
  int quiet;
} sc_workprec_options;

SC_API sc_status sc_workprec(const sc_scene *scene, const sc_workprec_options *options, char *err, size_t errlen);

/* segcrush convergence: the spatial error against nz (src/convergence.c). */
typedef struct sc_convergence_options {
  const char *out_dir; /* writes convergence.csv and convergence.png */
  const int *nz;       /* ascending, each a multiple of the first; 3 to 16 of them */
  int nnz;
  double rtol;         /* of the adaptive method (atol = 1e-3 rtol): the time error kept negligible */
  int quiet;
  const char *observable; /* NULL: compare the state; else the scene's observable of this name at every output */
} sc_convergence_options;

SC_API sc_status sc_convergence(const sc_scene *scene, const sc_convergence_options *options, char *err, size_t errlen);

/* Prints the scene keys, their types, defaults and allowed values. */
SC_API void sc_scene_print_schema(void *stream);
/* The same as a Markdown reference (docs/scenes.md). */
SC_API void sc_scene_print_schema_markdown(void *stream);

/* The semi-discrete system dy/dt = R(t, y) = R_explicit + R_implicit that
 * segcrush integrates, for other integrators (PETSc TS, SciPy, Julia): the
 * scene's operator with exactly its terms. y is cell-major, column after
 * column: y[(j * nz + i) * m + k], column j, cell i from the base, k < m
 * unknowns per cell (m = n, or n - 1 where the scene's form evolves n - 1
 * fractions and the last is 1 - their sum). The explicit part holds the
 * convective and source terms, the implicit part the diffusive ones (what
 * solver.method imex treats implicitly). Breakage events and state checks
 * belong to a run, not to the system. A system is not thread-safe (it keeps
 * workspace): one per thread. */
typedef struct sc_system sc_system;
SC_API sc_status sc_system_create(const sc_scene *scene, sc_system **out, char *err, size_t errlen);
SC_API void sc_system_free(sc_system **sys);
SC_API long sc_system_cells(const sc_system *sys);            /* nx * nz */
SC_API int sc_system_unknowns_per_cell(const sc_system *sys); /* m */
SC_API long sc_system_size(const sc_system *sys);             /* cells * m */
/* The scene's initial state (size doubles). */
SC_API void sc_system_initial_state(const sc_system *sys, double *y0);
/* ydot = the parts of R(t, y): SC_RHS_EXPLICIT, SC_RHS_IMPLICIT or
 * SC_RHS_FULL. Returns 0; 1 when the implicit part alone is not finite (a
 * Newton iterate outside the physical states: retry with a smaller step);
 * -1 with err naming the time, cell and species (a non-finite value). */
SC_API int sc_system_rhs(sc_system *sys, double t, const double *y, double *ydot, int part, char *err,
                         size_t errlen);
/* d(R_implicit)/dy in compressed sparse rows with a fixed pattern: every
 * entry of the m x m blocks coupling cells k and l with |k - l| <= 1,
 * structural zeros included, so a sparse LU's symbolic analysis holds for
 * the whole run. sc_system_jacobian_nnz gives the number of entries;
 * sc_system_jacobian_pattern fills row_ptr (size + 1) and col_idx (nnz),
 * columns ascending in each row; sc_system_implicit_jacobian fills values
 * (nnz) in that order at (t, y). Without diffusive terms the Jacobian is
 * zero (the pattern stays). Return 0, or -1 with err. */
SC_API long sc_system_jacobian_nnz(const sc_system *sys);
SC_API void sc_system_jacobian_pattern(const sc_system *sys, long *row_ptr, long *col_idx);
SC_API int sc_system_implicit_jacobian(sc_system *sys, double t, const double *y, double *values, char *err,
                                       size_t errlen);
/* d R/dy, the whole right-hand side, for integrators that treat all of it
 * implicitly (BDF): the same CSR layout on the wider pattern of the blocks
 * coupling cells |k - l| <= 2 (the convective term's limited slopes reach
 * two cells), (5 cells - 6) m^2 entries for cells >= 2. The implicit part is
 * the analytic Jacobian above; the explicit part is forward differences
 * with a column colouring, 5 m evaluations of that part (what segcrush's
 * bdf factors). 2D grids with x-transport are refused (-1 with err). */
SC_API long sc_system_full_jacobian_nnz(const sc_system *sys);
SC_API void sc_system_full_jacobian_pattern(const sc_system *sys, long *row_ptr, long *col_idx);
SC_API int sc_system_full_jacobian(sc_system *sys, double t, const double *y, double *values, char *err,
                                   size_t errlen);

#ifdef __cplusplus
}
#endif

#endif
