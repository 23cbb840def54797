/* PETSc TS ARKIMEX on segcrush's semi-discrete system (the public
 * sc_system_* API: the same explicit and implicit parts and the same
 * analytic implicit Jacobian), against segcrush's own imex and bdf on the
 * same scene: steps, rejected steps, RHS evaluations, Newton iterations,
 * wall time and the max error over all outputs against bdf at rtol 1e-11.
 *   petsc_ts SCENE.yaml [PETSc options]
 * PETSc options apply to every PETSc run (e.g. -ts_arkimex_type 4
 * -pc_factor_mat_ordering_type natural -snes_lag_jacobian 20
 * -snes_lag_jacobian_persists). Built only when PETSc is found. Wall times
 * depend on the machine's load: record it with them (docs/performance.md). */
#include <math.h>
#include <petscts.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "segcrush/segcrush.h"

typedef struct bench {
  sc_system *sys;
  long N, nnz, nfe, nfi, njac;
  PetscInt *row_ptr, *col_idx;
  double *vals;
  char err[1024];
} bench;

static PetscErrorCode rhs_explicit(TS ts, PetscReal t, Vec U, Vec F, void *ctx) {
  bench *b = ctx;
  const PetscScalar *u;
  PetscScalar *f;
  (void)ts;
  PetscCall(VecGetArrayRead(U, &u));
  PetscCall(VecGetArray(F, &f));
  const int rc = sc_system_rhs(b->sys, t, u, f, SC_RHS_EXPLICIT, b->err, sizeof b->err);
  b->nfe++;
  PetscCall(VecRestoreArray(F, &f));
  PetscCall(VecRestoreArrayRead(U, &u));
  PetscCheck(rc == 0, PETSC_COMM_SELF, PETSC_ERR_USER, "%s", b->err);
  return 0;
}

/* F = Udot - R_implicit(t, U) */
static PetscErrorCode ifunction(TS ts, PetscReal t, Vec U, Vec Udot, Vec F, void *ctx) {
  bench *b = ctx;
  const PetscScalar *u, *ud;
  PetscScalar *f;
  (void)ts;
  PetscCall(VecGetArrayRead(U, &u));
  PetscCall(VecGetArrayRead(Udot, &ud));
  PetscCall(VecGetArray(F, &f));
  const int rc = sc_system_rhs(b->sys, t, u, f, SC_RHS_IMPLICIT, b->err, sizeof b->err);
  b->nfi++;
  for (long i = 0; i < b->N; i++) f[i] = ud[i] - f[i];
  PetscCall(VecRestoreArray(F, &f));
  PetscCall(VecRestoreArrayRead(Udot, &ud));
  PetscCall(VecRestoreArrayRead(U, &u));
  if (rc > 0) {
    SNES snes; /* a smaller step may cure it */
    PetscCall(TSGetSNES(ts, &snes));
    PetscCall(SNESSetFunctionDomainError(snes));
    return 0;
  }
  PetscCheck(rc == 0, PETSC_COMM_SELF, PETSC_ERR_USER, "%s", b->err);
  return 0;
}

/* A = shift I - d R_implicit / dU, on the fixed pattern */
static PetscErrorCode ijacobian(TS ts, PetscReal t, Vec U, Vec Udot, PetscReal shift, Mat A, Mat P, void *ctx) {
  bench *b = ctx;
  const PetscScalar *u;
  (void)ts, (void)Udot, (void)A;
  PetscCall(VecGetArrayRead(U, &u));
  const int rc = sc_system_implicit_jacobian(b->sys, t, u, b->vals, b->err, sizeof b->err);
  PetscCall(VecRestoreArrayRead(U, &u));
  PetscCheck(rc == 0, PETSC_COMM_SELF, PETSC_ERR_USER, "%s", b->err);
  b->njac++;
  for (long r = 0; r < b->N; r++)
    for (PetscInt q = b->row_ptr[r]; q < b->row_ptr[r + 1]; q++) {
      b->vals[q] = -b->vals[q];
      if (b->col_idx[q] == r) b->vals[q] += shift;
    }
  for (PetscInt r = 0; r < (PetscInt)b->N; r++)
    PetscCall(MatSetValues(P, 1, &r, b->row_ptr[r + 1] - b->row_ptr[r], b->col_idx + b->row_ptr[r],
                           b->vals + b->row_ptr[r], INSERT_VALUES));
  PetscCall(MatAssemblyBegin(P, MAT_FINAL_ASSEMBLY));
  PetscCall(MatAssemblyEnd(P, MAT_FINAL_ASSEMBLY));
  return 0;
}

/* max |phi - ref| at one output, y of m unknowns per cell against n fractions */
static double output_error(const double *y, const double *ref, long cells, int m, int n) {
  double e = 0;
  for (long i = 0; i < cells; i++) {
    double s = 0;
    for (int k = 0; k < m; k++) {
      e = fmax(e, fabs(y[i * m + k] - ref[i * n + k]));
      s += y[i * m + k];
    }
    if (m < n) e = fmax(e, fabs(1 - s - ref[i * n + n - 1]));
  }
  return e;
}

/* method: heun, erk, imex, bdf, or imex_TABLE (imex with solver.imex_table TABLE) */
static sc_results *segcrush_run(const char *path, const char *method, const char *rtol, const char *atol,
                                sc_run_report *rep) {
  char s1[64], s2[64], s3[64], s4[64], err[2048];
  const char *table = strchr(method, '_');
  snprintf(s1, sizeof s1, "solver.method=%.*s", table ? (int)(table - method) : (int)strlen(method), method);
  snprintf(s4, sizeof s4, "solver.imex_table=%s", table ? table + 1 : "ark324");
  snprintf(s2, sizeof s2, "solver.rtol=%s", rtol);
  snprintf(s3, sizeof s3, "solver.atol=%s", atol);
  const char *sets[4] = {s1, s2, s3, s4};
  sc_scene *scene = NULL;
  if (sc_scene_load(path, sets, table ? 4 : 3, &scene, err, sizeof err) != SC_OK) {
    fprintf(stderr, "%s\n", err);
    exit(2);
  }
  sc_run_options quiet = {.quiet = 1};
  sc_results *res = NULL;
  if (sc_run_collect(scene, &quiet, 0, &res, rep, err, sizeof err) != SC_OK) {
    fprintf(stderr, "segcrush %s rtol %s: %s\n", method, rtol, err);
    exit(1);
  }
  sc_scene_free(&scene);
  return res;
}

static double results_error(const sc_results *a, const sc_results *ref, long cells, int n) {
  double e = 0;
  const long no = sc_results_outputs(ref);
  for (long k = 0; k < no * cells * n; k++) e = fmax(e, fabs(sc_results_phi(a)[k] - sc_results_phi(ref)[k]));
  return sc_results_outputs(a) == no ? e : NAN;
}

int main(int argc, char **argv) {
  if (argc < 2) {
    fprintf(stderr, "usage: petsc_ts SCENE.yaml [PETSc options]\n");
    return 2;
  }
  const char *path = argv[1];
  PetscCall(PetscInitialize(&argc, &argv, NULL, NULL));
  char err[2048];
  sc_scene *scene = NULL;
  if (sc_scene_load(path, NULL, 0, &scene, err, sizeof err) != SC_OK) {
    fprintf(stderr, "%s\n", err);
    return 2;
  }
  if (sc_scene_columns(scene) != 1) {
    fprintf(stderr, "petsc_ts: a single column only\n");
    return 2;
  }
  bench b = {0};
  if (sc_system_create(scene, &b.sys, err, sizeof err) != SC_OK) {
    fprintf(stderr, "%s\n", err);
    return 1;
  }
  const int n = sc_scene_species(scene), m = sc_system_unknowns_per_cell(b.sys);
  const long cells = sc_system_cells(b.sys);
  b.N = sc_system_size(b.sys);
  b.nnz = sc_system_jacobian_nnz(b.sys);
  long *rp = malloc((size_t)(b.N + 1) * sizeof *rp), *ci = malloc((size_t)b.nnz * sizeof *ci);
  b.row_ptr = malloc((size_t)(b.N + 1) * sizeof *b.row_ptr);
  b.col_idx = malloc((size_t)b.nnz * sizeof *b.col_idx);
  b.vals = malloc((size_t)b.nnz * sizeof *b.vals);
  sc_system_jacobian_pattern(b.sys, rp, ci);
  for (long k = 0; k <= b.N; k++) b.row_ptr[k] = (PetscInt)rp[k];
  for (long k = 0; k < b.nnz; k++) b.col_idx[k] = (PetscInt)ci[k];
  free(rp), free(ci);

  sc_run_report rep;
  sc_results *ref = segcrush_run(path, "bdf", "1e-11", "1e-14", &rep);
  const long nout = sc_results_outputs(ref);
  const double *times = sc_results_times(ref);
  printf("%s: %ld cells x %d unknowns, %ld Jacobian entries; reference bdf rtol 1e-11, %ld outputs\n",
         sc_scene_name(scene), cells, m, b.nnz, nout);
  printf("%-22s %6s %6s %6s %8s %8s %8s %9s %9s\n", "method", "rtol", "steps", "failed", "RHS expl", "RHS impl",
         "Newton", "seconds", "max error");
  const char *rtols[2] = {"1e-4", "1e-6"};
  const char *methods[3] = {"imex", "imex_ark436", "bdf"};
  for (int r = 0; r < 2; r++)
    for (int k = 0; k < 3; k++) {
      sc_results *res = segcrush_run(path, methods[k], rtols[r], "1e-9", &rep);
      printf("segcrush %-13s %6s %6ld %6ld %8ld %8ld %8ld %9.3f %9.2e\n", methods[k], rtols[r], rep.steps,
             rep.failed_steps, rep.rhs_explicit, rep.rhs_implicit, rep.newton_iters, rep.wall_seconds,
             results_error(res, ref, cells, n));
      sc_results_free(&res);
    }

  Mat A;
  PetscCall(MatCreateSeqAIJ(PETSC_COMM_SELF, (PetscInt)b.N, (PetscInt)b.N, 0, NULL, &A));
  for (long k = 0; k < b.nnz; k++) b.vals[k] = 0;
  PetscCall(MatSeqAIJSetPreallocationCSR(A, b.row_ptr, b.col_idx, b.vals));
  Vec U;
  PetscCall(VecCreateSeq(PETSC_COMM_SELF, (PetscInt)b.N, &U));
  for (int r = 0; r < 2; r++) {
    TS ts;
    PetscCall(TSCreate(PETSC_COMM_SELF, &ts));
    PetscCall(TSSetType(ts, TSARKIMEX));
    PetscCall(TSSetRHSFunction(ts, NULL, rhs_explicit, &b));
    PetscCall(TSSetIFunction(ts, NULL, ifunction, &b));
    PetscCall(TSSetIJacobian(ts, A, A, ijacobian, &b));
    PetscCall(TSSetTolerances(ts, 1e-9, NULL, atof(rtols[r]), NULL));
    PetscCall(TSSetMaxSteps(ts, 10000000));
    PetscCall(TSSetMaxStepRejections(ts, 1000));
    PetscCall(TSSetMaxSNESFailures(ts, -1));
    PetscCall(TSSetExactFinalTime(ts, TS_EXACTFINALTIME_MATCHSTEP));
    SNES snes;
    KSP ksp;
    PC pc;
    PetscCall(TSGetSNES(ts, &snes));
    PetscCall(SNESGetKSP(snes, &ksp));
    PetscCall(KSPSetType(ksp, KSPPREONLY));
    PetscCall(KSPGetPC(ksp, &pc));
    PetscCall(PCSetType(pc, PCLU));
    PetscCall(TSSetTimeStep(ts, 1e-6));
    PetscCall(TSSetFromOptions(ts));
    double *y;
    PetscCall(VecGetArray(U, &y));
    sc_system_initial_state(b.sys, y);
    double e = output_error(y, sc_results_phi(ref), cells, m, n);
    PetscCall(VecRestoreArray(U, &y));
    PetscCall(TSSetTime(ts, times[0]));
    b.nfe = b.nfi = b.njac = 0;
    PetscLogDouble t0, t1;
    PetscCall(PetscTime(&t0));
    for (long k = 1; k < nout; k++) {
      PetscCall(TSSetMaxTime(ts, times[k]));
      PetscCall(TSSolve(ts, U));
      PetscCall(VecGetArray(U, &y));
      e = fmax(e, output_error(y, sc_results_phi(ref) + (size_t)k * cells * n, cells, m, n));
      PetscCall(VecRestoreArray(U, &y));
    }
    PetscCall(PetscTime(&t1));
    PetscInt steps, rejected, snesits;
    PetscCall(TSGetStepNumber(ts, &steps));
    PetscCall(TSGetStepRejections(ts, &rejected));
    PetscCall(TSGetSNESIterations(ts, &snesits));
    TSARKIMEXType type;
    PetscCall(TSARKIMEXGetType(ts, &type));
    char label[64];
    snprintf(label, sizeof label, "PETSc ARKIMEX %s", type);
    printf("%-22s %6s %6ld %6ld %8ld %8ld %8ld %9.3f %9.2e\n", label, rtols[r], (long)steps, (long)rejected, b.nfe,
           b.nfi, (long)snesits, t1 - t0, e);
    PetscCall(TSDestroy(&ts));
  }
  PetscCall(VecDestroy(&U));
  PetscCall(MatDestroy(&A));
  sc_results_free(&ref);
  sc_system_free(&b.sys);
  sc_scene_free(&scene);
  free(b.row_ptr), free(b.col_idx), free(b.vals);
  PetscCall(PetscFinalize());
  return 0;
}
