/* PETSc TS on segcrush's semi-discrete system (the public sc_system_* API:
 * the same explicit and implicit parts, the same analytic implicit Jacobian
 * and the full Jacobian bdf factors), against segcrush's own imex and bdf on
 * the same scene, over a ladder of tolerances: steps, rejected steps, RHS
 * evaluations, Newton iterations, Jacobians, wall time (best of N) and the
 * max error over all outputs against bdf at rtol 1e-11. Then, for each
 * target error, the cheapest run of each method reaching it, and the ratios
 * PETSc / segcrush and TSBDF / segcrush bdf; and the same again for the
 * cheapest run from which every tighter rung of its method reaches the
 * target too (the robust pick: not a lucky rung).
 *   petsc_ts SCENE.yaml [options] [PETSc options]
 *   -sc_methods imex,imex_ark436,bdf  segcrush methods: METHOD[_TABLE][+KEY=VALUE...] (none: PETSc's alone)
 *   -sc_set KEY=VALUE,...             overrides for every segcrush run
 *   -sc_rtols 1e-3,1e-4,...           the tolerance ladder (atol 1e-9 throughout)
 *   -sc_targets 1e-4,1e-6             the target errors of the summary
 *   -sc_repeat 3                      wall time: best of this many runs
 *   -sc_reference FILE                the reference from FILE if it exists, else computed and saved there
 *   -sc_variants a,b                  PETSc variants, each reading its options with the prefix a_, b_
 *                                     (e.g. -a_ts_arkimex_type 4 -b_ts_type bdf); without: one, no
 *                                     prefix; none: segcrush's runs alone
 * A variant whose TS type is ARKIMEX gets the explicit part as RHS function
 * and the implicit part as IFunction with its Jacobian; any other type (bdf)
 * the whole right-hand side as IFunction with the full Jacobian. LU by
 * PETSc's own AIJ factorisation unless the options say otherwise. Built only
 * when PETSc is found. Wall times depend on the machine's load: the load
 * average is printed with them (docs/performance.md). */
#include <math.h>
#include <petscts.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "segcrush/segcrush.h"

typedef struct pattern {
  long nnz;
  PetscInt *row_ptr, *col_idx;
} pattern;

/* the reference run: outputs x cells x n fractions */
typedef struct reference {
  long nout, frame;
  double *times, *phi;
} reference;

typedef struct bench {
  sc_system *sys;
  long N, nfe, nfi, njac;
  int full; /* the whole RHS implicit (a non-ARKIMEX variant) */
  pattern imp, all;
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

/* F = Udot - R_implicit(t, U), or Udot - R(t, U) for a fully implicit variant */
static PetscErrorCode ifunction(TS ts, PetscReal t, Vec U, Vec Udot, Vec F, void *ctx) {
  bench *b = ctx;
  const PetscScalar *u, *ud;
  PetscScalar *f;
  PetscCall(VecGetArrayRead(U, &u));
  PetscCall(VecGetArrayRead(Udot, &ud));
  PetscCall(VecGetArray(F, &f));
  const int rc = sc_system_rhs(b->sys, t, u, f, b->full ? SC_RHS_FULL : SC_RHS_IMPLICIT, b->err, sizeof b->err);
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

/* A = shift I - dR/dU (of the implicit part, or of the whole RHS), on the fixed pattern */
static PetscErrorCode ijacobian(TS ts, PetscReal t, Vec U, Vec Udot, PetscReal shift, Mat A, Mat P, void *ctx) {
  bench *b = ctx;
  const PetscScalar *u;
  (void)ts, (void)Udot, (void)A;
  const pattern *p = b->full ? &b->all : &b->imp;
  PetscCall(VecGetArrayRead(U, &u));
  const int rc = b->full ? sc_system_full_jacobian(b->sys, t, u, b->vals, b->err, sizeof b->err)
                         : sc_system_implicit_jacobian(b->sys, t, u, b->vals, b->err, sizeof b->err);
  PetscCall(VecRestoreArrayRead(U, &u));
  PetscCheck(rc == 0, PETSC_COMM_SELF, PETSC_ERR_USER, "%s", b->err);
  b->njac++;
  for (long r = 0; r < b->N; r++)
    for (PetscInt q = p->row_ptr[r]; q < p->row_ptr[r + 1]; q++) {
      b->vals[q] = -b->vals[q];
      if (p->col_idx[q] == r) b->vals[q] += shift;
    }
  /* straight into the AIJ values: preallocated from this CSR pattern (columns ascending), the order is ours */
  PetscScalar *a;
  PetscCall(MatSeqAIJGetArray(P, &a));
  memcpy(a, b->vals, (size_t)p->nnz * sizeof *a);
  PetscCall(MatSeqAIJRestoreArray(P, &a));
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

#define MAXSETS 32

/* spec: METHOD[_TABLE][+KEY=VALUE...]; common: KEY=VALUE,... (may be empty) */
static sc_results *segcrush_run(const char *path, const char *spec, const char *common, const char *rtol,
                                const char *atol, sc_run_report *rep) {
  char buf[MAXSETS][160], err[2048], mspec[512], cspec[1024];
  const char *sets[MAXSETS];
  size_t ns = 0;
  snprintf(mspec, sizeof mspec, "%s", spec);
  snprintf(cspec, sizeof cspec, "%s", common ? common : "");
  char *extra = strchr(mspec, '+');
  if (extra) *extra++ = 0;
  const char *table = strchr(mspec, '_');
  snprintf(buf[ns++], sizeof buf[0], "solver.method=%.*s", table ? (int)(table - mspec) : (int)strlen(mspec), mspec);
  if (table) snprintf(buf[ns++], sizeof buf[0], "solver.imex_table=%s", table + 1);
  snprintf(buf[ns++], sizeof buf[0], "solver.rtol=%s", rtol);
  snprintf(buf[ns++], sizeof buf[0], "solver.atol=%s", atol);
  for (char *tok = strtok(cspec, ","); tok && ns < MAXSETS; tok = strtok(NULL, ",")) snprintf(buf[ns++], sizeof buf[0], "%s", tok);
  for (char *tok = extra ? strtok(extra, "+") : NULL; tok && ns < MAXSETS; tok = strtok(NULL, "+"))
    snprintf(buf[ns++], sizeof buf[0], "%s", tok);
  for (size_t k = 0; k < ns; k++) sets[k] = buf[k];
  sc_scene *scene = NULL;
  if (sc_scene_load(path, sets, ns, &scene, err, sizeof err) != SC_OK) {
    fprintf(stderr, "%s\n", err);
    exit(2);
  }
  sc_run_options quiet = {.quiet = 1};
  sc_results *res = NULL;
  if (sc_run_collect(scene, &quiet, 0, &res, rep, err, sizeof err) != SC_OK) {
    fprintf(stderr, "segcrush %s rtol %s: %s\n", spec, rtol, err);
    sc_results_free(&res);
    res = NULL;
  }
  sc_scene_free(&scene);
  return res;
}

static double results_error(const sc_results *a, const reference *ref) {
  if (!a) return NAN;
  double e = 0;
  if (sc_results_outputs(a) != ref->nout) return NAN;
  for (long k = 0; k < ref->nout * ref->frame; k++) e = fmax(e, fabs(sc_results_phi(a)[k] - ref->phi[k]));
  return e;
}

/* The reference from file when it is there (written by an earlier run with
 * the same file), else bdf at rtol 1e-11, saved to file if one is named:
 * runs under callgrind then count only the runs they measure. */
static int load_reference(const char *scene, const char *file, long frame, reference *ref) {
  FILE *f = file[0] ? fopen(file, "rb") : NULL;
  ref->frame = frame;
  if (f) {
    const int ok = fread(&ref->nout, sizeof ref->nout, 1, f) == 1 && ref->nout > 0 && ref->nout < 100000000 &&
                   (ref->times = malloc((size_t)ref->nout * sizeof *ref->times)) &&
                   (ref->phi = malloc((size_t)(ref->nout * frame) * sizeof *ref->phi)) &&
                   fread(ref->times, sizeof *ref->times, (size_t)ref->nout, f) == (size_t)ref->nout &&
                   fread(ref->phi, sizeof *ref->phi, (size_t)(ref->nout * frame), f) == (size_t)(ref->nout * frame);
    fclose(f);
    if (!ok) fprintf(stderr, "petsc_ts: %s is not a reference of this scene\n", file);
    return ok ? 0 : -1;
  }
  sc_run_report rep;
  sc_results *res = segcrush_run(scene, "bdf", "", "1e-11", "1e-14", &rep);
  if (!res) return -1;
  ref->nout = sc_results_outputs(res);
  ref->times = malloc((size_t)ref->nout * sizeof *ref->times);
  ref->phi = malloc((size_t)(ref->nout * frame) * sizeof *ref->phi);
  memcpy(ref->times, sc_results_times(res), (size_t)ref->nout * sizeof *ref->times);
  memcpy(ref->phi, sc_results_phi(res), (size_t)(ref->nout * frame) * sizeof *ref->phi);
  sc_results_free(&res);
  if (file[0] && (f = fopen(file, "wb"))) {
    fwrite(&ref->nout, sizeof ref->nout, 1, f);
    fwrite(ref->times, sizeof *ref->times, (size_t)ref->nout, f);
    fwrite(ref->phi, sizeof *ref->phi, (size_t)(ref->nout * frame), f);
    fclose(f);
  }
  return 0;
}

static double load1(void) {
  double l = NAN;
  FILE *f = fopen("/proc/loadavg", "r");
  if (f) {
    if (fscanf(f, "%lf", &l) != 1) l = NAN;
    fclose(f);
  }
  return l;
}

/* comma-separated list into at most max pointers into buf (modified) */
static int split(char *buf, const char **out, int max) {
  int n = 0;
  for (char *tok = strtok(buf, ","); tok && n < max; tok = strtok(NULL, ",")) out[n++] = tok;
  return n;
}

typedef struct row {
  char label[96];
  int petsc, bdf; /* PETSc's; a BDF (segcrush bdf, or a TS type other than ARKIMEX) */
  double rtol, seconds, error, load;
  long steps, failed, nfe, nfi, newton, jac;
} row;

static void print_row(const row *r) {
  printf("%-34s %7.0e %6ld %6ld %8ld %8ld %7ld %5ld %9.4f %9.2e %5.2f\n", r->label, r->rtol, r->steps, r->failed,
         r->nfe, r->nfi, r->newton, r->jac, r->seconds, r->error, r->load);
  fflush(stdout);
}

static void pattern_alloc(pattern *p, long N, long nnz, void (*fill)(const sc_system *, long *, long *),
                          const sc_system *sys) {
  long *rp = malloc((size_t)(N + 1) * sizeof *rp), *ci = malloc((size_t)nnz * sizeof *ci);
  p->nnz = nnz;
  p->row_ptr = malloc((size_t)(N + 1) * sizeof *p->row_ptr);
  p->col_idx = malloc((size_t)nnz * sizeof *p->col_idx);
  fill(sys, rp, ci);
  for (long k = 0; k <= N; k++) p->row_ptr[k] = (PetscInt)rp[k];
  for (long k = 0; k < nnz; k++) p->col_idx[k] = (PetscInt)ci[k];
  free(rp), free(ci);
}

/* One PETSc run; returns 0, or 1 when TS gave up (row->error NAN) */
static PetscErrorCode petsc_run(bench *b, const char *prefix, double rtol, const reference *ref, long cells, int m,
                                int n, row *r, int *failed) {
  const long nout = ref->nout;
  const double *times = ref->times;
  TS ts;
  SNES snes;
  KSP ksp;
  PC pc;
  PetscCall(TSCreate(PETSC_COMM_SELF, &ts));
  if (prefix[0]) PetscCall(TSSetOptionsPrefix(ts, prefix));
  PetscCall(TSSetType(ts, TSARKIMEX));
  PetscCall(TSSetTolerances(ts, 1e-9, NULL, rtol, NULL));
  PetscCall(TSSetMaxSteps(ts, 10000000));
  PetscCall(TSSetMaxStepRejections(ts, 1000));
  PetscCall(TSSetMaxSNESFailures(ts, -1));
  PetscCall(TSSetExactFinalTime(ts, TS_EXACTFINALTIME_MATCHSTEP));
  PetscCall(TSSetErrorIfStepFails(ts, PETSC_FALSE));
  PetscCall(TSGetSNES(ts, &snes));
  PetscCall(SNESGetKSP(snes, &ksp));
  PetscCall(KSPSetType(ksp, KSPPREONLY));
  PetscCall(KSPGetPC(ksp, &pc));
  PetscCall(PCSetType(pc, PCLU));
  PetscCall(TSSetTimeStep(ts, 1e-6));
  PetscCall(TSSetFromOptions(ts));
  TSType type;
  PetscCall(TSGetType(ts, &type));
  b->full = strcmp(type, TSARKIMEX) != 0;
  const pattern *p = b->full ? &b->all : &b->imp;
  Mat A;
  PetscCall(MatCreateSeqAIJ(PETSC_COMM_SELF, (PetscInt)b->N, (PetscInt)b->N, 0, NULL, &A));
  for (long k = 0; k < p->nnz; k++) b->vals[k] = 0;
  PetscCall(MatSeqAIJSetPreallocationCSR(A, p->row_ptr, p->col_idx, b->vals));
  if (!b->full) PetscCall(TSSetRHSFunction(ts, NULL, rhs_explicit, b));
  PetscCall(TSSetIFunction(ts, NULL, ifunction, b));
  PetscCall(TSSetIJacobian(ts, A, A, ijacobian, b));
  Vec U;
  PetscCall(VecCreateSeq(PETSC_COMM_SELF, (PetscInt)b->N, &U));
  double *y;
  PetscCall(VecGetArray(U, &y));
  sc_system_initial_state(b->sys, y);
  double e = output_error(y, ref->phi, cells, m, n);
  PetscCall(VecRestoreArray(U, &y));
  PetscCall(TSSetTime(ts, times[0]));
  b->nfe = b->nfi = b->njac = 0;
  *failed = 0;
  PetscLogDouble t0, t1;
  PetscCall(PetscTime(&t0));
  for (long k = 1; k < nout && !*failed; k++) {
    PetscCall(TSSetMaxTime(ts, times[k]));
    PetscCall(TSSolve(ts, U));
    TSConvergedReason reason;
    PetscCall(TSGetConvergedReason(ts, &reason));
    if (reason < 0) *failed = 1;
    PetscCall(VecGetArray(U, &y));
    e = fmax(e, output_error(y, ref->phi + (size_t)k * cells * n, cells, m, n));
    PetscCall(VecRestoreArray(U, &y));
  }
  PetscCall(PetscTime(&t1));
  PetscInt steps, rejected, snesits;
  PetscCall(TSGetStepNumber(ts, &steps));
  PetscCall(TSGetStepRejections(ts, &rejected));
  PetscCall(TSGetSNESIterations(ts, &snesits));
  char sub[32] = "";
  if (!b->full) {
    TSARKIMEXType at;
    PetscCall(TSARKIMEXGetType(ts, &at));
    snprintf(sub, sizeof sub, " %s", at);
  }
  snprintf(r->label, sizeof r->label, "PETSc %s%s%s%s%s", prefix[0] ? "[" : "", prefix, prefix[0] ? "] " : "", type,
           sub);
  r->petsc = 1;
  r->bdf = b->full;
  r->rtol = rtol;
  r->steps = steps;
  r->failed = rejected;
  r->nfe = b->nfe;
  r->nfi = b->nfi;
  r->newton = snesits;
  r->jac = b->njac;
  r->seconds = t1 - t0;
  r->error = *failed ? NAN : e;
  PetscCall(VecDestroy(&U));
  PetscCall(MatDestroy(&A));
  PetscCall(TSDestroy(&ts));
  return 0;
}

/* Row i reaches the target; robust: so does every run of its label at a
 * tighter rtol (the error need not fall with rtol, so the cheapest run
 * reaching a target can be a lucky rung between two that miss it). */
static int reaches(const row *rows, int nrows, int i, double target, int robust) {
  if (!(rows[i].error <= target)) return 0;
  for (int j = 0; robust && j < nrows; j++)
    if (!strcmp(rows[j].label, rows[i].label) && rows[j].rtol < rows[i].rtol && !(rows[j].error <= target)) return 0;
  return 1;
}

static void summary(const row *rows, int nrows, double target, int robust) {
  printf("\nmax error <= %g: the cheapest run of each method%s\n", target,
         robust ? " from which every tighter rung reaches it too" : "");
  const row *best_sc = NULL, *best_pt = NULL, *best_scb = NULL, *best_ptb = NULL;
  for (int i = 0; i < nrows; i++) {
    const row *r = rows + i;
    if (!reaches(rows, nrows, i, target, robust)) continue;
    int first = 1; /* the cheapest of this label */
    for (int j = 0; j < nrows; j++)
      if (j != i && !strcmp(rows[j].label, r->label) && reaches(rows, nrows, j, target, robust) &&
          (rows[j].seconds < r->seconds || (rows[j].seconds == r->seconds && j < i)))
        first = 0;
    if (!first) continue;
    print_row(r);
    const row **best = r->petsc ? &best_pt : &best_sc, **bestb = r->petsc ? &best_ptb : &best_scb;
    if (!*best || r->seconds < (*best)->seconds) *best = r;
    if (r->bdf && (!*bestb || r->seconds < (*bestb)->seconds)) *bestb = r;
  }
  if (best_sc && best_pt)
    printf("best PETSc (%s) / best segcrush (%s): %.4f / %.4f s = %.2fx\n", best_pt->label, best_sc->label,
           best_pt->seconds, best_sc->seconds, best_pt->seconds / best_sc->seconds);
  if (best_scb && best_ptb)
    printf("PETSc BDF (%s) / segcrush bdf: %.4f / %.4f s = %.2fx\n", best_ptb->label, best_ptb->seconds,
           best_scb->seconds, best_ptb->seconds / best_scb->seconds);
}

int main(int argc, char **argv) {
  if (argc < 2 || argv[1][0] == '-') {
    fprintf(stderr, "usage: petsc_ts SCENE.yaml [-sc_methods ...] [-sc_set ...] [-sc_rtols ...] [-sc_targets ...] "
                    "[-sc_repeat N] [-sc_variants ...] [PETSc options]\n");
    return 2;
  }
  const char *path = argv[1];
  PetscCall(PetscInitialize(&argc, &argv, NULL, NULL));
  char methods_s[2048] = "imex,imex_ark436,bdf", set_s[1024] = "", rtols_s[256] = "1e-3,1e-4,1e-5,1e-6,1e-7",
       targets_s[128] = "1e-4,1e-6", variants_s[512] = "", ref_s[1024] = "";
  PetscInt repeat = 3;
  PetscCall(PetscOptionsGetString(NULL, NULL, "-sc_methods", methods_s, sizeof methods_s, NULL));
  PetscCall(PetscOptionsGetString(NULL, NULL, "-sc_set", set_s, sizeof set_s, NULL));
  PetscCall(PetscOptionsGetString(NULL, NULL, "-sc_rtols", rtols_s, sizeof rtols_s, NULL));
  PetscCall(PetscOptionsGetString(NULL, NULL, "-sc_targets", targets_s, sizeof targets_s, NULL));
  PetscCall(PetscOptionsGetString(NULL, NULL, "-sc_variants", variants_s, sizeof variants_s, NULL));
  PetscCall(PetscOptionsGetInt(NULL, NULL, "-sc_repeat", &repeat, NULL));
  PetscCall(PetscOptionsGetString(NULL, NULL, "-sc_reference", ref_s, sizeof ref_s, NULL));
  const char *methods[32], *rtols[32], *targets[8], *variants[16];
  const int nmethods = strcmp(methods_s, "none") ? split(methods_s, methods, 32) : 0, nrtols = split(rtols_s, rtols, 32),
            ntargets = split(targets_s, targets, 8);
  int nvariants = split(variants_s, variants, 16);
  if (nvariants == 1 && !strcmp(variants[0], "none")) nvariants = 0; /* segcrush alone */
  else if (nvariants == 0) variants[nvariants++] = "";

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
  pattern_alloc(&b.imp, b.N, sc_system_jacobian_nnz(b.sys), sc_system_jacobian_pattern, b.sys);
  pattern_alloc(&b.all, b.N, sc_system_full_jacobian_nnz(b.sys), sc_system_full_jacobian_pattern, b.sys);
  b.vals = malloc((size_t)b.all.nnz * sizeof *b.vals);

  sc_run_report rep;
  reference ref;
  if (load_reference(path, ref_s, cells * n, &ref)) return 1;
  printf("%s: %ld cells x %d unknowns, %ld / %ld Jacobian entries (implicit / full); reference bdf rtol 1e-11, "
         "%ld outputs; wall: best of %d; load: 1-minute average at the row\n",
         sc_scene_name(scene), cells, m, b.imp.nnz, b.all.nnz, ref.nout, (int)repeat);
  printf("%-34s %7s %6s %6s %8s %8s %7s %5s %9s %9s %5s\n", "method", "rtol", "steps", "failed", "RHS expl",
         "RHS impl", "Newton", "Jacs", "seconds", "max error", "load");
  row *rows = calloc((size_t)nrtols * (size_t)(nmethods + nvariants), sizeof *rows);
  int nrows = 0;
  for (int r = 0; r < nrtols; r++) {
    for (int k = 0; k < nmethods; k++) {
      row *w = rows + nrows++;
      w->seconds = INFINITY;
      for (int q = 0; q < repeat; q++) {
        sc_results *res = segcrush_run(path, methods[k], set_s, rtols[r], "1e-9", &rep);
        if (q == 0) w->error = results_error(res, &ref);
        sc_results_free(&res);
        if (!(w->error >= 0)) break;
        w->seconds = fmin(w->seconds, rep.wall_seconds);
      }
      snprintf(w->label, sizeof w->label, "segcrush %s", methods[k]);
      w->bdf = !strncmp(methods[k], "bdf", 3);
      w->rtol = atof(rtols[r]);
      w->steps = rep.steps;
      w->failed = rep.failed_steps;
      w->nfe = rep.rhs_explicit;
      w->nfi = rep.rhs_implicit;
      w->newton = rep.newton_iters;
      w->jac = rep.jac_evals;
      w->load = load1();
      print_row(w);
    }
    for (int v = 0; v < nvariants; v++) {
      char prefix[64] = "";
      if (variants[v][0]) snprintf(prefix, sizeof prefix, "%s_", variants[v]);
      row *w = rows + nrows++, one;
      w->seconds = INFINITY;
      for (int q = 0; q < repeat; q++) {
        int failed = 0;
        PetscCall(petsc_run(&b, prefix, atof(rtols[r]), &ref, cells, m, n, &one, &failed));
        const double best = fmin(w->seconds, one.seconds);
        *w = one;
        w->seconds = best;
        if (failed) break;
      }
      w->load = load1();
      print_row(w);
    }
  }
  for (int robust = 0; robust < 2; robust++)
    for (int t = 0; t < ntargets; t++) summary(rows, nrows, atof(targets[t]), robust);
  free(rows);
  free(ref.times), free(ref.phi);
  sc_system_free(&b.sys);
  sc_scene_free(&scene);
  free(b.imp.row_ptr), free(b.imp.col_idx), free(b.all.row_ptr), free(b.all.col_idx), free(b.vals);
  PetscCall(PetscFinalize());
  return 0;
}
