/* segcrush command line. Exit status: 0 success, 1 the run went wrong (its
 * output so far is kept), 2 bad scene or command line (nothing written),
 * 3 an output file could not be written, 128 + N stopped by signal N after
 * writing a checkpoint (SIGINT 130, SIGTERM 143, SIGUSR1 138). */
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <errno.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "cli/heap.h"
#include "cli/signals.h"
#include "output/lines.h"
#include "output/manifest.h"
#include "output/plot.h"
#include "output/writer.h"
#include "scene/scene.h"
#include "sweep_cmd.h"
#include "fit_cmd.h"
#include "auto_dt.h"
#include "simulate.h"
#include "tribreak.h"
#include "segcrush/segcrush.h"

/* The files a run left in dir, from its manifest (which also names the
 * temporary and checkpoint files a run may write): those that exist, directly
 * in dir (sub NULL) or in its subdirectory sub, as a comma-separated list in
 * out (ending in ", ..." when they do not fit); their number, or 0 without a
 * manifest. */
static int written_files(const char *dir, const char *sub, char *out, size_t outlen) {
  char path[4200];
  snprintf(path, sizeof path, "%s/segcrush.manifest", dir);
  out[0] = 0;
  FILE *f = fopen(path, "r");
  if (!f) return 0;
  int n = 0;
  size_t used = 0;
  char line[1024];
  while (fgets(line, sizeof line, f)) {
    line[strcspn(line, "\n")] = 0;
    if (!strncmp(line, "kept\t", 5)) continue; /* a picture of plot --out, not the run's */
    const size_t sublen = sub ? strlen(sub) : 0;
    if (sub ? strncmp(line, sub, sublen) || line[sublen] != '/' : strchr(line, '/') != NULL) continue;
    struct stat sb;
    snprintf(path, sizeof path, "%s/%s", dir, line);
    if (!line[0] || stat(path, &sb) || !S_ISREG(sb.st_mode)) continue;
    const char *name = line + (sub ? sublen + 1 : 0);
    if (used + strlen(name) + 8 < outlen) {
      used += (size_t)sprintf(out + used, "%s%s", n ? ", " : "", name);
    } else if (used + 5 < outlen && !strstr(out, ", ...")) {
      used += (size_t)sprintf(out + used, ", ...");
    }
    n++;
  }
  fclose(f);
  return n;
}

/* What the command line says when a run ends other than completed; the exit status. */
static int report_end(const char *name, const char *dir, sc_status st, const sc_run_report *rep, const char *err) {
  if (st == SC_ERR_SCENE) {
    fprintf(stderr, "%s\n", err); /* file:line:col: error: ... */
    return st;
  }
  if (st == SC_INTERRUPTED) {
    fprintf(stderr, "segcrush: %s: stopped by signal %d at t = %.17g; checkpoint written (%s/checkpoint.nc); continue with: segcrush resume %s\n",
            name, rep->signal, rep->t_final, dir, dir);
    return 128 + rep->signal;
  }
  fprintf(stderr, "segcrush: %s: %s\n", name, err);
  char written[4200];
  snprintf(written, sizeof written, "%s/scene.resolved.yaml", dir);
  if (st == SC_ERR_RUN && access(written, F_OK) == 0)
    fprintf(stderr, "segcrush: output up to t = %.17g kept in %s\n", rep->t_final, dir);
  else if (st == SC_ERR_RUN)
    fprintf(stderr, "segcrush: nothing was written (the run stopped before its outputs were opened)\n");
  return st;
}

/* segcrush resume DIR [--set key=value]... [--checkpoint-every T] [--quiet] */
static int resume_command(int argc, char **argv) {
  const char *dir = NULL;
  int quiet = 0;
  const char **sets = calloc((size_t)argc + 1, sizeof *sets);
  char *every_set = NULL;
  size_t nsets = 0;
  if (!sets) return SC_ERR_RUN;
  int rc = -1;
  for (int i = 2; i < argc && rc < 0; i++) {
    const char *a = argv[i];
    if (!strcmp(a, "--quiet") || !strcmp(a, "-q")) {
      quiet = 1;
    } else if (!strcmp(a, "--set") || !strcmp(a, "--checkpoint-every")) {
      if (i + 1 >= argc) {
        fprintf(stderr, "segcrush: resume: %s needs a value\n", a);
        rc = SC_ERR_SCENE;
      } else if (!strcmp(a, "--set")) {
        sets[nsets++] = argv[++i];
      } else if (!every_set) {
        const char *v = argv[++i];
        every_set = malloc(strlen(v) + 32);
        if (!every_set) rc = SC_ERR_RUN;
        else sprintf(every_set, "output.checkpoint_every=%s", v), sets[nsets++] = every_set;
      } else {
        fprintf(stderr, "segcrush: resume: --checkpoint-every given twice\n");
        rc = SC_ERR_SCENE;
      }
    } else if (a[0] == '-' && a[1]) {
      fprintf(stderr, "segcrush: resume: unknown option '%s' (see segcrush --help)\n", a);
      rc = SC_ERR_SCENE;
    } else if (!dir) {
      dir = a;
    } else {
      fprintf(stderr, "segcrush: resume: more than one run directory ('%s' and '%s')\n", dir, a);
      rc = SC_ERR_SCENE;
    }
  }
  if (rc < 0 && !dir) {
    fprintf(stderr, "segcrush: resume needs a run directory (one that holds checkpoint.nc)\n");
    rc = SC_ERR_SCENE;
  }
  if (rc < 0) {
    const volatile sig_atomic_t *stop_signal = sc_cli_catch_stop_signals();
    const sc_run_options opt = {.quiet = quiet, .stop = stop_signal};
    sc_run_report rep;
    char err[2048];
    const sc_status st = sc_resume(dir, sets, nsets, &opt, &rep, err, sizeof err);
    if (st == SC_OK) {
      if (!quiet)
        fprintf(stderr, "segcrush: %s: resumed to t = %g (%ld steps, %ld RHS evaluations in all); outputs appended\n",
                dir, rep.t_final, rep.steps, rep.rhs_evals);
      rc = 0;
    } else {
      rc = report_end(dir, dir, st, &rep, err);
    }
  }
  free(sets);
  free(every_set);
  return rc;
}

static void usage(FILE *f) {
  fprintf(f,
          "usage: segcrush run [SCENE.yaml] [--out DIR] [--set key.path=value]... [--checkpoint-every T] [--restart-at T] [--plot] [--quiet]\n"
          "       segcrush plot RUN_DIR [--diff OTHER_RUN_DIR] [--common-range] [--out DIR]\n"
          "                [--snapshots t1,t2,...] [--frames [--every K]]\n"
          "       segcrush distance OUT.png RUN_DIR...\n"
          "       segcrush resume RUN_DIR [--set key.path=value]... [--checkpoint-every T] [--quiet]\n"
          "       segcrush check SCENE.yaml [--set key.path=value]...\n"
          "       segcrush sweep SWEEP.yaml [--out DIR] [-j N] [--set key.path=value]... [--plot] [--quiet]\n"
          "       segcrush fit FIT.yaml [--out DIR] [-j N] [--set key.path=value]... [--plot] [--quiet]\n"
          "       segcrush workprec SCENE.yaml [--out DIR] [--methods heun,erk,imex,bdf]\n"
          "                [--tols 1e-3,1e-4,1e-5,1e-6] [--ref-rtol 1e-9] [--heun-dts 4] [--repeats 3] [--set ...]\n"
          "       segcrush convergence SCENE.yaml [--nz 20,40,80,160] [--rtol 1e-9] [--observable NAME] [--out DIR] [--set ...]\n"
          "       segcrush tribreak [--triangles 10] [--p 0.8] [--steps 3,10,100] [--seed 1] [--d10-filter] [--out DIR]\n"
          "       segcrush keys [--markdown]\n"
          "       segcrush --help | --version\n"
          "\n"
          "  run     integrate the scene (without SCENE: the built-in default, the thesis'\n"
          "          10-species 'realistic' distribution) and write DIR/column.csv,\n"
          "          DIR/summary.json, DIR/scene.resolved.yaml and DIR/segregation.csv\n"
          "          (2D grids: the central column; output.field: DIR/field.csv; breakage:\n"
          "          DIR/events.csv, DIR/sizes.csv; output.format netcdf or both: DIR/run.nc),\n"
          "          and name every file it wrote\n"
          "  resume  continue a run from RUN_DIR/checkpoint.nc (written every T of simulated\n"
          "          time with --checkpoint-every T or output.checkpoint_every, at the end, and\n"
          "          when SIGINT, SIGTERM or SIGUSR1 stops a run): every output is cut back to\n"
          "          the checkpoint and appended to; --set may change time.t_end,\n"
          "          time.output_dt, output.checkpoint_every and solver.max_steps only\n"
          "  check   validate the scene and print where its output would go\n"
          "  sweep   run every member of a sweep file (docs/sweeps.md), each into\n"
          "          DIR/members/NAME, N at a time (-j; or dealt to MPI ranks under\n"
          "          mpirun), and write DIR/sweep.csv and DIR/sweep.json (default DIR\n"
          "          out/NAME); a rerun skips members completed with the same scene;\n"
          "          exit 0 all completed, 1 a member failed, 2 bad sweep file, 128 + N\n"
          "          stopped by signal N (the same command again resumes the members)\n"
          "  fit     fit free scene keys to measured profiles or observables (docs/fit.md):\n"
          "          MINPACK's Levenberg-Marquardt, the Jacobian's runs on N workers (-j);\n"
          "          writes DIR/fit.json (values, standard errors, correlations, flags),\n"
          "          DIR/fit.csv (every evaluation), DIR/residuals.csv and DIR/best\n"
          "          (default DIR out/NAME); exit 0 converged, 1 failed or max_evals\n"
          "  workprec  error against wall time for each method: a bdf reference at --ref-rtol,\n"
          "          then each method at each tolerance (heun: its stable step, halved); says\n"
          "          first how long the explicit rows will take, marks a row whose error is\n"
          "          within 10x of the reference's own; writes DIR/workprec.csv, workprec.png,\n"
          "          workprec.json (default DIR out/NAME/workprec)\n"
          "  convergence  the spatial error: the scene at each nz (its erk, imex or bdf, or erk\n"
          "          for heun, at rtol; atol 1e-3 rtol), every output averaged onto the coarsest\n"
          "          grid, against the finest's (max over t) and by Richardson; writes\n"
          "          DIR/convergence.csv and convergence.png (default DIR out/NAME/convergence)\n"
          "  plot    pictures of a run directory (default DIR: RUN_DIR/plots): heat maps of\n"
          "          phi(z, t), one PNG per species and all_species.png, a panel in\n"
          "          descending size; terminal_profiles.png, every species' phi(z) at the\n"
          "          last output (the first dashed); a breakage run also sizes_cdf.png,\n"
          "          the cumulative volume over grain size from sizes.csv, one curve per\n"
          "          distinct distribution (at most 8);\n"
          "          --diff: only the difference maps RUN - OTHER, species matched by name;\n"
          "          each map's colour bar spans its own species' range (differences:\n"
          "          +-its own largest); --common-range: one shared bar, 0-1 (differences:\n"
          "          +-the largest of all); --own-range: the default, accepted as before;\n"
          "          --snapshots t1,t2,...: only x-z maps of every species of a 2D run at\n"
          "          the outputs nearest those times (needs output.field: true; field.csv);\n"
          "          x across the box [0, lx], the plate velocity u_s(t) in each heading;\n"
          "          --frames: every output (--every K: every K-th) as\n"
          "          DIR/frames/frame_NNNN.png and all of them as DIR/frames/animation.gif;\n"
          "          of a workprec directory: its work-precision picture; of a tribreak\n"
          "          directory: cdf.png again from its cdf.csv (default DIR: the directory)\n"
          "  distance  the segregation distance over time (each run's segregation.csv:\n"
          "          half the L1 distance from the fully segregated state) of several runs\n"
          "  tribreak  the triangle toy model (thesis 5.2): writes DIR/tribreak.csv (counts\n"
          "          per class and sides), cdf.csv (step,size,cdf: area passing each size)\n"
          "          and its picture cdf.png (default DIR out/tribreak)\n"
          "  keys    list every scene key, its default and allowed values\n"
          "\n"
          "  --out DIR            write into DIR (overrides output.dir)\n"
          "  --set key.path=value override a scene key, e.g. --set params.P0=0.2; a list\n"
          "                       element by its position from 0, e.g.\n"
          "                       --set 'breakage.events[1].strength.sigma_ref=50'\n"
          "  --plot               run: draw the heat maps into DIR/plots at the end; fit: the data\n"
          "                       against the best run, the residuals and chi2 (docs/fit.md)\n"
          "  --quiet              no progress line on stderr\n"
          "\n"
          "  --checkpoint-every T  run: write RUN_DIR/checkpoint.nc every T of simulated time\n"
          "  --restart-at T       run: restart the integrator after the output at T exactly as a\n"
          "                       resume from a checkpoint there does (the reference a resume\n"
          "                       of erk, imex or bdf is compared with)\n"
          "\n"
          "exit status: 0 done, 1 the run went wrong (output so far kept), 2 bad scene or\n"
          "command line (nothing written), 3 output could not be written, 128 + N stopped\n"
          "by signal N (130 SIGINT, 143 SIGTERM, 138 SIGUSR1) with a checkpoint to resume from\n");
}

static int parse_count(const char *v, long *out, const char *what) {
  char *end;
  const long n = strtol(v, &end, 10);
  if (*end || n < 1 || n > 16) {
    fprintf(stderr, "segcrush: %s takes a whole number from 1 to 16 (got '%s')\n", what, v);
    return -1;
  }
  *out = n;
  return 0;
}

static sc_status parse_methods(const char *list, unsigned *mask) {
  static const char *const names[] = {"heun", "erk", "imex", "bdf"};
  *mask = 0;
  for (const char *p = list; *p;) {
    const size_t len = strcspn(p, ",");
    int found = 0;
    for (unsigned k = 0; k < 4; k++)
      if (strlen(names[k]) == len && !strncmp(p, names[k], len)) *mask |= 1u << k, found = 1;
    if (!found) {
      fprintf(stderr, "segcrush: --methods: unknown method '%.*s' (allowed: heun, erk, imex, bdf)\n", (int)len, p);
      return SC_ERR_SCENE;
    }
    p += len + (p[len] == ',');
  }
  if (!*mask) {
    fprintf(stderr, "segcrush: --methods: name at least one method\n");
    return SC_ERR_SCENE;
  }
  return SC_OK;
}

static sc_status parse_tols(const char *list, double *tols, int *n) {
  *n = 0;
  for (const char *p = list; *p;) {
    char *end;
    const double v = strtod(p, &end);
    if (end == p || (*end && *end != ',') || !(v > 0 && v < 1) || *n >= 32) {
      fprintf(stderr, "segcrush: --tols takes up to 32 comma-separated tolerances in (0, 1) (got '%s')\n", list);
      return SC_ERR_SCENE;
    }
    tols[(*n)++] = v;
    p = *end ? end + 1 : end;
  }
  return *n ? SC_OK : SC_ERR_SCENE;
}

static int scene_writes_csv(const sc_scene *scene) { return sc_scene_config(scene)->write_csv; }

/* segcrush tribreak --triangles 10 --p 0.8 --steps 3,10,100 --seed 1 [--d10-filter] --out DIR */
static int tribreak_command(int argc, char **argv) {
  long triangles = 10, steps[64];
  int nsteps = 0;
  double p = 0.8;
  unsigned long long seed = 1;
  int filter = 0;
  const char *out = "out/tribreak", *steps_text = "3,10,100";
  for (int i = 2; i < argc; i++) {
    const char *a = argv[i], *v = i + 1 < argc ? argv[i + 1] : NULL;
    char *end = NULL;
    if (!strcmp(a, "--d10-filter")) {
      filter = 1;
      continue;
    }
    if (!v) {
      fprintf(stderr, "segcrush: tribreak: %s needs a value (see segcrush --help)\n", a);
      return SC_ERR_SCENE;
    }
    i++;
    if (!strcmp(a, "--triangles")) triangles = strtol(v, &end, 10);
    else if (!strcmp(a, "--p")) p = strtod(v, &end);
    else if (!strcmp(a, "--seed")) seed = strtoull(v, &end, 10);
    else if (!strcmp(a, "--steps")) steps_text = v, end = (char *)"";
    else if (!strcmp(a, "--out")) out = v, end = (char *)"";
    else {
      fprintf(stderr, "segcrush: tribreak: unknown option '%s'\n", a);
      return SC_ERR_SCENE;
    }
    if (!end || *end || triangles < 1 || triangles > 1000000 || !(p >= 0 && p <= 1)) {
      fprintf(stderr, "segcrush: tribreak: %s '%s' is not allowed (triangles 1..1e6, p in [0, 1], seed a whole number)\n", a, v);
      return SC_ERR_SCENE;
    }
  }
  for (const char *q = steps_text; *q && nsteps < 64;) {
    char *end;
    const long v = strtol(q, &end, 10);
    if (end == q || v < 0 || v > 100000 || (nsteps && v <= steps[nsteps - 1]) || (*end && *end != ',')) {
      fprintf(stderr, "segcrush: tribreak: --steps takes ascending whole numbers, e.g. 3,10,100 (got '%s')\n", steps_text);
      return SC_ERR_SCENE;
    }
    steps[nsteps++] = v;
    q = *end ? end + 1 : end;
  }
  const sc_tribreak_options o = {triangles, p, steps, nsteps, seed, filter, out};
  char err[1024];
  const sc_status st = sc_tribreak_run(&o, err, sizeof err);
  if (st) fprintf(stderr, "segcrush: tribreak: %s\n", err);
  else fprintf(stderr, "segcrush: tribreak: wrote %s/tribreak.csv, cdf.csv, cdf.png\n", out);
  return st;
}

/* A run directory's run description, from the scene.resolved.yaml it holds. 0, or 2 with err set. */
static int load_run_scene(const char *run_dir, sc_scene **scene, char *err, size_t errlen) {
  char path[4096];
  if (sc_path_join(path, sizeof path, run_dir, "scene.resolved.yaml")) {
    snprintf(err, errlen, "%s: path too long", run_dir);
    return 2;
  }
  return sc_scene_load(path, NULL, 0, scene, err, errlen) ? 2 : 0;
}

/* A run directory's pictures are guarded like its files (output/manifest.h):
 * drawn into a staging directory in mdir, then moved to mdir/msub, unless a
 * file of the user's there has one of their names. begin: 0, or 3 with err
 * set; end: the drawing's rc when it failed, else 0, 2 (a user's file:
 * nothing written) or 3. When nothing is drawn, the directories staging
 * made are removed again. */
typedef struct pictures {
  const char *mdir;
  int keep; /* listed as kept: pictures of plot --out, which no run there removes */
  char stage[4096];
  char made[4096]; /* the outermost directory of mdir that did not exist ("": none) */
} pictures;
static int pictures_begin(const char *mdir, int keep, pictures *pc, char *err, size_t errlen) {
  char p[4096];
  struct stat st;
  pc->mdir = mdir;
  pc->keep = keep;
  pc->made[0] = 0;
  snprintf(p, sizeof p, "%s", mdir);
  while (p[0] && stat(p, &st) != 0) {
    snprintf(pc->made, sizeof pc->made, "%s", p);
    char *slash = strrchr(p, '/');
    if (!slash) break;
    *slash = 0;
  }
  return sc_manifest_stage(mdir, pc->stage, sizeof pc->stage, err, errlen) ? SC_ERR_IO : 0;
}
static int pictures_end(int rc, pictures *pc, const char *msub, char *err, size_t errlen) {
  if (!rc) {
    const int prc = sc_manifest_place(pc->mdir, msub, pc->stage, pc->keep, err, errlen);
    rc = prc == -2 ? SC_ERR_SCENE : prc ? SC_ERR_IO : 0;
  }
  sc_manifest_unstage(pc->stage);
  if (rc && pc->made[0]) { /* mdir and the directories above it that staging made, if empty */
    char p[4096];
    snprintf(p, sizeof p, "%s", pc->mdir);
    while (rmdir(p) == 0 && strcmp(p, pc->made)) {
      char *slash = strrchr(p, '/');
      if (!slash) break;
      *slash = 0;
    }
  }
  return rc;
}

/* The pictures of a run directory (and with other_dir, the difference from it). Return codes of sc_plot_run. */
static int plot_run_dir(const char *run_dir, const char *other_dir, const char *to, const sc_plot_options *po, char *err,
                        size_t errlen) {
  sc_scene *scene = NULL, *other = NULL;
  int rc = load_run_scene(run_dir, &scene, err, errlen);
  if (!rc && other_dir) rc = load_run_scene(other_dir, &other, err, errlen);
  if (!rc)
    rc = sc_plot_run(run_dir, sc_scene_config(scene), other_dir, other ? sc_scene_config(other) : NULL, to, po, err,
                     errlen);
  sc_scene_free(&scene);
  sc_scene_free(&other);
  return rc;
}

static int plot_command(int argc, char **argv) {
  const char *run_dir = NULL, *out = NULL, *other = NULL;
  sc_plot_options po = {0};
  int own_range = 0, frames = 0;
  long every = 0; /* --every K: every K-th output a frame */
  const char *snapshots = NULL;
  for (int i = 2; i < argc; i++) {
    if (!strcmp(argv[i], "--out") && i + 1 < argc) out = argv[++i];
    else if (!strcmp(argv[i], "--diff") && i + 1 < argc) other = argv[++i];
    else if (!strcmp(argv[i], "--common-range")) po.common_range = 1;
    else if (!strcmp(argv[i], "--snapshots") && i + 1 < argc) snapshots = argv[++i];
    else if (!strcmp(argv[i], "--frames")) frames = 1;
    else if (!strcmp(argv[i], "--every")) {
      char *end = NULL;
      every = i + 1 < argc ? strtol(argv[i + 1], &end, 10) : 0;
      if (i + 1 >= argc || end == argv[i + 1] || *end || every < 1 || every > 1000000) {
        fprintf(stderr, "segcrush: plot: --every takes a whole number K >= 1 (every K-th output a frame)%s%s\n",
                i + 1 < argc ? ", got " : "", i + 1 < argc ? argv[i + 1] : "");
        return SC_ERR_SCENE;
      }
      i++;
    }
    else if (!strcmp(argv[i], "--own-range")) own_range = 1; /* the default now; kept so old commands run */
    else if (argv[i][0] == '-') {
      fprintf(stderr, "segcrush: plot: unknown option '%s' (see segcrush --help)\n", argv[i]);
      return SC_ERR_SCENE;
    } else if (!run_dir) run_dir = argv[i];
    else {
      fprintf(stderr, "segcrush: plot: more than one run directory\n");
      return SC_ERR_SCENE;
    }
  }
  if (!run_dir) {
    fprintf(stderr, "segcrush: plot needs a run directory (one that segcrush run wrote)\n");
    return SC_ERR_SCENE;
  }
  if (every && !frames) {
    fprintf(stderr, "segcrush: plot: --every K goes with --frames (every K-th output a frame)\n");
    return SC_ERR_SCENE;
  }
  if (frames) frames = every ? (int)every : 1;
  char dir[4096], err[2048];
  /* a workprec directory gets its work-precision picture, a tribreak one its
   * CDF; both are drawn next to their tables unless --out says otherwise */
  snprintf(dir, sizeof dir, "%s/workprec.csv", run_dir);
  const int is_workprec = access(dir, F_OK) == 0;
  snprintf(dir, sizeof dir, "%s/tribreak.csv", run_dir);
  const int is_tribreak = !is_workprec && access(dir, F_OK) == 0;
  if (own_range && po.common_range) {
    fprintf(stderr, "segcrush: plot: --own-range and --common-range contradict each other\n");
    return SC_ERR_SCENE;
  }
  if ((is_workprec || is_tribreak) && (other || po.common_range || own_range)) {
    fprintf(stderr, "segcrush: plot: --diff, --common-range and --own-range are for run directories; %s is a %s directory\n", run_dir,
            is_workprec ? "workprec" : "tribreak");
    return SC_ERR_SCENE;
  }
  snprintf(dir, sizeof dir, is_workprec || is_tribreak ? "%s" : "%s/plots", run_dir);
  const char *to = out ? out : dir;
  /* a run directory's pictures go through its manifest (RUN_DIR/plots, or
   * --out when it is the run directory or lies under it), else through that
   * of the directory --out names, as kept (a run there later leaves them) */
  char within[4096];
  const int in_run = out && sc_manifest_within(run_dir, out, within, sizeof within);
  const char *mdir = out && !in_run ? out : run_dir, *msub = !out ? "plots" : in_run ? within : "";
  const int keep = out && !in_run;
  pictures pc;
  if (snapshots || frames) {
    /* x-z snapshots (and frames) of a 2D run, in place of the other pictures */
    double times[64];
    int ntimes = 0;
    for (const char *q = snapshots; q && *q;) {
      char *end;
      const double v = strtod(q, &end);
      if (end == q || (*end && *end != ',') || !isfinite(v) || ntimes == 64) {
        fprintf(stderr, "segcrush: plot: --snapshots takes up to 64 times, e.g. 0,10,20 (got '%s')\n", snapshots);
        return SC_ERR_SCENE;
      }
      times[ntimes++] = v;
      q = *end ? end + 1 : end;
    }
    if (is_workprec || is_tribreak || other) {
      fprintf(stderr, "segcrush: plot: --snapshots and --frames are for a 2D run directory, without --diff\n");
      return SC_ERR_SCENE;
    }
    sc_scene *scene = NULL;
    int rc = load_run_scene(run_dir, &scene, err, sizeof err);
    if (!rc && sc_scene_config(scene)->nx < 2) {
      snprintf(err, sizeof err, "%s is a 1D run (nx 1): snapshots are x-z maps of a 2D one", run_dir);
      rc = SC_ERR_SCENE;
    }
    if (!rc && !(rc = pictures_begin(mdir, keep, &pc, err, sizeof err))) {
      rc = sc_plot_snapshots(run_dir, sc_scene_config(scene), times, ntimes, frames, &po, pc.stage, err, sizeof err);
      rc = pictures_end(rc, &pc, msub, err, sizeof err);
    }
    sc_scene_free(&scene);
    if (rc) fprintf(stderr, "segcrush: plot: %s\n", err);
    else if (frames)
      fprintf(stderr, "segcrush: pictures in %s, the animation in %s/frames/animation.gif; for a video:\n"
              "  ffmpeg -framerate 10 -i %s/frames/frame_%%04d.png -pix_fmt yuv420p %s/animation.mp4\n", to, to, to, to);
    else fprintf(stderr, "segcrush: pictures in %s\n", to);
    return rc;
  }
  int rc = 0;
  if (is_workprec) rc = sc_plot_workprec(run_dir, to, err, sizeof err);
  else if (is_tribreak) rc = sc_plot_tribreak(run_dir, to, err, sizeof err);
  else if (!(rc = pictures_begin(mdir, keep, &pc, err, sizeof err)))
    rc = pictures_end(plot_run_dir(run_dir, other, pc.stage, &po, err, sizeof err), &pc, msub, err, sizeof err);
  if (rc) fprintf(stderr, "segcrush: plot: %s\n", err);
  else fprintf(stderr, "segcrush: pictures in %s\n", to);
  return rc;
}

/* segcrush convergence SCENE [--nz 20,40,80,160] [--rtol 1e-9] [--out DIR] [--set k=v]... [--quiet] */
static int convergence_command(int argc, char **argv) {
  const char *scene_path = NULL, *out = NULL, *nz_text = "20,40,80,160", *observable = NULL;
  double rtol = 1e-9;
  int quiet = 0;
  const char **sets = calloc((size_t)argc + 1, sizeof *sets);
  size_t nsets = 0;
  if (!sets) return SC_ERR_RUN;
  int rc = 0;
  for (int i = 2; i < argc && !rc; i++) {
    const char *a = argv[i];
    if (!strcmp(a, "--quiet") || !strcmp(a, "-q")) quiet = 1;
    else if ((!strcmp(a, "--nz") || !strcmp(a, "--out") || !strcmp(a, "--rtol") || !strcmp(a, "--set") ||
              !strcmp(a, "--observable")) && i + 1 >= argc) {
      fprintf(stderr, "segcrush: convergence: %s needs a value\n", a);
      rc = SC_ERR_SCENE;
    } else if (!strcmp(a, "--nz")) nz_text = argv[++i];
    else if (!strcmp(a, "--out")) out = argv[++i];
    else if (!strcmp(a, "--set")) sets[nsets++] = argv[++i];
    else if (!strcmp(a, "--observable")) observable = argv[++i];
    else if (!strcmp(a, "--rtol")) {
      char *end;
      rtol = strtod(argv[++i], &end);
      if (*end || !(rtol > 0 && rtol < 1)) {
        fprintf(stderr, "segcrush: convergence: --rtol takes a number in (0, 1) (got '%s')\n", argv[i]);
        rc = SC_ERR_SCENE;
      }
    } else if (a[0] == '-' && a[1]) {
      fprintf(stderr, "segcrush: convergence: unknown option '%s' (see segcrush --help)\n", a);
      rc = SC_ERR_SCENE;
    } else if (!scene_path) scene_path = a;
    else {
      fprintf(stderr, "segcrush: convergence: more than one scene given ('%s' and '%s')\n", scene_path, a);
      rc = SC_ERR_SCENE;
    }
  }
  int nz[16], nnz = 0;
  for (const char *q = nz_text; !rc && *q;) {
    char *end;
    const long v = strtol(q, &end, 10);
    if (end == q || (*end && *end != ',') || v < 3 || v > 10000000 || nnz == 16) {
      fprintf(stderr, "segcrush: convergence: --nz takes 3 to 16 whole numbers >= 3, e.g. 20,40,80,160 (got '%s')\n",
              nz_text);
      rc = SC_ERR_SCENE;
      break;
    }
    nz[nnz++] = (int)v;
    q = *end ? end + 1 : end;
  }
  if (!rc && !scene_path) {
    fprintf(stderr, "segcrush: convergence needs a scene file\n");
    rc = SC_ERR_SCENE;
  }
  char err[2048];
  sc_scene *scene = NULL;
  if (!rc) {
    rc = sc_scene_load(scene_path, sets, nsets, &scene, err, sizeof err);
    if (rc) fprintf(stderr, "%s\n", err);
  }
  free(sets);
  if (rc) return rc;
  char dir[4096];
  snprintf(dir, sizeof dir, "%s/convergence", sc_scene_output_dir(scene));
  const sc_convergence_options co = {out ? out : dir, nz, nnz, rtol, quiet, observable};
  rc = sc_convergence(scene, &co, err, sizeof err);
  if (rc) fprintf(stderr, "segcrush: convergence: %s\n", err);
  else if (!quiet) fprintf(stderr, "segcrush: convergence: wrote %s/convergence.csv, convergence.png\n", co.out_dir);
  sc_scene_free(&scene);
  return rc;
}

/* segcrush distance OUT.png RUN_DIR...: segregation distance over time */
static int distance_command(int argc, char **argv) {
  if (argc < 4) {
    fprintf(stderr, "segcrush: distance needs OUT.png and at least one run directory\n");
    return SC_ERR_SCENE;
  }
  char err[2048];
  const int rc = sc_plot_distance(argv[2], (const char *const *)argv + 3, argc - 3, err, sizeof err);
  if (rc) fprintf(stderr, "segcrush: distance: %s\n", err);
  else fprintf(stderr, "segcrush: wrote %s\n", argv[2]);
  return rc;
}

int main(int argc, char **argv) {
  sc_cli_heap_prefer_huge_pages(); /* first, before the program allocates a run: cli/heap.h */
  if (argc < 2) {
    usage(stderr);
    return SC_ERR_SCENE;
  }
  const char *cmd = argv[1];
  if (!strcmp(cmd, "--help") || !strcmp(cmd, "-h") || !strcmp(cmd, "help")) {
    usage(stdout);
    return 0;
  }
  if (!strcmp(cmd, "--version")) {
    printf("segcrush %s\n", sc_version());
    return 0;
  }
  /* --help after any command is the usage, as it is for run (a value given to --set is a value) */
  for (int i = 2; i < argc; i++)
    if ((!strcmp(argv[i], "--help") || !strcmp(argv[i], "-h")) && strcmp(argv[i - 1], "--set")) {
      usage(stdout);
      return 0;
    }
  if (!strcmp(cmd, "keys")) {
    if (argc > 2 && !strcmp(argv[2], "--markdown")) sc_scene_print_schema_markdown(stdout);
    else sc_scene_print_schema(stdout);
    return 0;
  }
  if (!strcmp(cmd, "plot")) return plot_command(argc, argv);
  if (!strcmp(cmd, "distance")) return distance_command(argc, argv);
  if (!strcmp(cmd, "tribreak")) return tribreak_command(argc, argv);
  if (!strcmp(cmd, "resume")) return resume_command(argc, argv);
  if (!strcmp(cmd, "sweep")) return sc_cli_sweep(argc, argv);
  if (!strcmp(cmd, "fit")) return sc_cli_fit(argc, argv);
  if (!strcmp(cmd, "convergence")) return convergence_command(argc, argv);
  if (strcmp(cmd, "run") && strcmp(cmd, "check") && strcmp(cmd, "workprec")) {
    fprintf(stderr, "segcrush: unknown command '%s' (allowed: run, resume, check, sweep, fit, workprec, convergence, plot, distance, tribreak, keys)\n", cmd);
    return SC_ERR_SCENE;
  }
  const int check_only = !strcmp(cmd, "check");
  const int workprec = !strcmp(cmd, "workprec");
  const char *methods = "heun,erk,imex,bdf", *tols = "1e-3,1e-4,1e-5,1e-6", *ref_rtol = NULL;
  long heun_dts = 4, repeats = 3;
  const char *scene_path = NULL, *out = NULL;
  int quiet = 0, plot = 0;
  double restart_at = 0;
  const char **sets = calloc((size_t)argc + 1, sizeof *sets);
  char *out_set = NULL, *every_set = NULL;
  size_t nsets = 0;
  if (!sets) return SC_ERR_RUN;
  for (int i = 2; i < argc; i++) {
    const char *a = argv[i];
    if (!strcmp(a, "--help") || !strcmp(a, "-h")) {
      usage(stdout);
      free(sets);
      return 0;
    } else if (!strcmp(a, "--quiet") || !strcmp(a, "-q")) {
      quiet = 1;
    } else if (!strcmp(a, "--plot") && !workprec && !check_only) {
      plot = 1;
    } else if (!strcmp(a, "--restart-at") && !workprec && !check_only) {
      char *end = NULL;
      restart_at = i + 1 < argc ? strtod(argv[i + 1], &end) : 0;
      if (i + 1 >= argc || end == argv[i + 1] || *end || !(restart_at > 0) || !isfinite(restart_at)) {
        fprintf(stderr, "segcrush: --restart-at needs a time T > 0 (an output time before time.t_end)%s%s\n",
                i + 1 < argc ? ", got " : "", i + 1 < argc ? argv[i + 1] : "");
        free(sets);
        free(every_set);
        return SC_ERR_SCENE;
      }
      i++;
    } else if (!strcmp(a, "--checkpoint-every") && !workprec && !check_only) {
      if (i + 1 >= argc || every_set) {
        fprintf(stderr, "segcrush: --checkpoint-every %s\n", every_set ? "given twice" : "needs a value");
        free(sets);
        free(every_set);
        return SC_ERR_SCENE;
      }
      const char *v = argv[++i];
      every_set = malloc(strlen(v) + 32);
      if (!every_set) {
        free(sets);
        return SC_ERR_RUN;
      }
      sprintf(every_set, "output.checkpoint_every=%s", v);
      sets[nsets++] = every_set;
    } else if (!strcmp(a, "--set") || !strcmp(a, "--out") ||
               (workprec && (!strcmp(a, "--methods") || !strcmp(a, "--tols") || !strcmp(a, "--ref-rtol") || !strcmp(a, "--heun-dts") ||
                             !strcmp(a, "--repeats")))) {
      if (i + 1 >= argc) {
        fprintf(stderr, "segcrush: %s needs a value\n", a);
        free(sets);
        return SC_ERR_SCENE;
      }
      const char *v = argv[++i];
      if (!strcmp(a, "--set")) sets[nsets++] = v;
      else if (!strcmp(a, "--out")) out = v;
      else if (!strcmp(a, "--methods")) methods = v;
      else if (!strcmp(a, "--tols")) tols = v;
      else if (!strcmp(a, "--ref-rtol")) ref_rtol = v;
      else if (parse_count(v, !strcmp(a, "--heun-dts") ? &heun_dts : &repeats, a)) {
        free(sets);
        return SC_ERR_SCENE;
      }
    } else if (a[0] == '-' && a[1]) {
      fprintf(stderr, "segcrush: unknown option '%s' (see segcrush --help)\n", a);
      free(sets);
      return SC_ERR_SCENE;
    } else if (!scene_path) {
      scene_path = a;
    } else {
      fprintf(stderr, "segcrush: more than one scene given ('%s' and '%s')\n", scene_path, a);
      free(sets);
      return SC_ERR_SCENE;
    }
  }
  if ((check_only || workprec) && !scene_path) {
    fprintf(stderr, "segcrush: %s needs a scene file\n", cmd);
    free(sets);
    return SC_ERR_SCENE;
  }
  if (out && strchr(out, '\n')) {
    fprintf(stderr, "segcrush: --out: a directory name with a newline is not allowed\n");
    free(sets);
    free(every_set);
    return SC_ERR_SCENE;
  }
  if (out && !workprec) {
    /* a single-quoted YAML string takes any directory name */
    const size_t len = strlen(out);
    out_set = malloc(2 * len + 16);
    if (!out_set) {
      free(sets);
      return SC_ERR_RUN;
    }
    char *p = out_set + sprintf(out_set, "output.dir='");
    for (const char *q = out; *q; q++) {
      if (*q == '\'') *p++ = '\'';
      *p++ = *q;
    }
    strcpy(p, "'");
    sets[nsets++] = out_set;
  }
  char err[2048];
  sc_scene *scene = NULL;
  struct stat sst;
  const int missing = scene_path && stat(scene_path, &sst) != 0;
  if (missing || (scene_path && S_ISDIR(sst.st_mode))) {
    /* the place is the command line: say so (a scene's own errors carry file:line:col) */
    if (missing)
      fprintf(stderr, "segcrush: command line: the scene file '%s' cannot be opened: %s\n", scene_path, strerror(errno));
    else
      fprintf(stderr, "segcrush: command line: the scene file '%s' is a directory, not a scene (a YAML file)\n", scene_path);
    free(sets);
    free(out_set);
    free(every_set);
    return SC_ERR_SCENE;
  }
  sc_status st = sc_scene_load(scene_path, sets, nsets, &scene, err, sizeof err);
  free(sets);
  free(out_set);
  free(every_set);
  if (!st) st = sc_scene_resolve_dt(scene, err, sizeof err); /* solver.dt: auto */
  if (st) {
    fprintf(stderr, "%s\n", err);
    sc_scene_free(&scene);
    return st;
  }
  if (workprec) {
    double tol_values[32];
    sc_workprec_options wo = {.heun_dts = (int)heun_dts, .repeats = (int)repeats, .quiet = quiet, .tols = tol_values};
    st = parse_methods(methods, &wo.methods);
    if (!st) st = parse_tols(tols, tol_values, &wo.ntols);
    if (!st && ref_rtol) {
      char *end;
      wo.ref_rtol = strtod(ref_rtol, &end);
      if (end == ref_rtol || *end || !(wo.ref_rtol >= 1e-14 && wo.ref_rtol < 1e-2)) {
        fprintf(stderr, "segcrush: --ref-rtol takes a tolerance in [1e-14, 1e-2) (got '%s')\n", ref_rtol);
        st = SC_ERR_SCENE;
      }
    }
    char dir[4096];
    snprintf(dir, sizeof dir, "%s/workprec", sc_scene_output_dir(scene));
    wo.out_dir = out ? out : dir;
    if (!st) st = sc_workprec(scene, &wo, err, sizeof err);
    if (st) fprintf(stderr, "segcrush: workprec: %s\n", err);
    sc_scene_free(&scene);
    return st;
  }
  double gC, gD, gP0;
  if (sc_scene_groups(scene, &gC, &gD, &gP0) && (!quiet || check_only))
    fprintf(check_only ? stdout : stderr, "segcrush: %s: the physical block gives C = %.17g, D = %.17g, P0 = %.17g (eq. 2.25)\n",
            sc_scene_name(scene), gC, gD, gP0);
  {
    /* outputs that would not fit on the disk: a warning, the run may still be meant */
    const double need = sc_output_bytes(sc_scene_config(scene)), have = sc_free_bytes(sc_scene_output_dir(scene));
    if (have >= 0 && need > have)
      fprintf(stderr, "segcrush: warning: %s: the outputs would take about %.3g GB, and %s has %.3g GB free (fewer outputs: a larger time.output_dt)\n",
              sc_scene_name(scene), need / 1e9, sc_scene_output_dir(scene), have / 1e9);
  }
  if (check_only) {
    /* the pre-flight checks a run makes before it writes anything */
    double limit;
    st = sc_scene_check(scene, &limit, err, sizeof err);
    if (st) {
      fprintf(stderr, "%s\n", err);
      sc_scene_free(&scene);
      return st;
    }
    char grid[64];
    if (sc_scene_columns(scene) > 1) snprintf(grid, sizeof grid, "%d x %d cells", sc_scene_cells(scene), sc_scene_columns(scene));
    else snprintf(grid, sizeof grid, "%d cells", sc_scene_cells(scene));
    printf("%s: ok (scene '%s', %d species, %s, output to %s)\n", scene_path, sc_scene_name(scene),
           sc_scene_species(scene), grid, sc_scene_output_dir(scene));
    sc_scene_free(&scene);
    return 0;
  }
  if (plot && !scene_writes_csv(scene)) {
    fprintf(stderr, "segcrush: --plot draws from column.csv, which output.format: netcdf does not write (use csv or both)\n");
    sc_scene_free(&scene);
    return SC_ERR_SCENE;
  }
  if (restart_at > 0) {
    /* a resume starts from a checkpoint at an output time: so does this restart */
    const sc_config *c = sc_scene_config(scene);
    if (!(restart_at < c->t_end * (1 - 1e-12)) || !sc_is_multiple(restart_at, c->output_dt)) {
      fprintf(stderr,
              "segcrush: --restart-at %.15g is not an output time before time.t_end = %.15g (the outputs are the "
              "multiples of time.output_dt = %.15g)\n",
              restart_at, c->t_end, c->output_dt);
      sc_scene_free(&scene);
      return SC_ERR_SCENE;
    }
  }
  const volatile sig_atomic_t *stop_signal = sc_cli_catch_stop_signals();
  sc_run_options opt = {.quiet = quiet, .stop = stop_signal, .restart_at = restart_at};
  sc_run_report rep;
  st = sc_run(scene, &opt, &rep, err, sizeof err);
  if (st == SC_OK) {
    if (!quiet)
    {
      char files[2048];
      const int nfiles = written_files(sc_scene_output_dir(scene), NULL, files, sizeof files);
      fprintf(stderr, "segcrush: %s: t = %g in %ld steps (%ld RHS evaluations, %.3g s); wrote %d files in %s: %s\n",
              sc_scene_name(scene), rep.t_final, rep.steps, rep.rhs_evals, rep.wall_seconds, nfiles,
              sc_scene_output_dir(scene), files);
    }
    if (plot) {
      char dir[4096];
      const char *run_dir = sc_scene_output_dir(scene);
      snprintf(dir, sizeof dir, "%s/plots", run_dir);
      /* the pictures go into the run's manifest, so the next run replaces them (and never a user's file) */
      pictures pc;
      int prc = pictures_begin(run_dir, 0, &pc, err, sizeof err);
      if (!prc) {
        prc = sc_plot_run(run_dir, sc_scene_config(scene), NULL, NULL, pc.stage, NULL, err, sizeof err);
        prc = pictures_end(prc, &pc, "plots", err, sizeof err);
      }
      if (prc) {
        fprintf(stderr, "segcrush: plot: %s\n", err);
        st = SC_ERR_IO;
      } else if (!quiet) {
        char files[2048];
        const int nfiles = written_files(sc_scene_output_dir(scene), "plots", files, sizeof files);
        fprintf(stderr, "segcrush: drew %d pictures in %s: %s\n", nfiles, dir, files);
      }
    }
    sc_scene_free(&scene);
    return st;
  }
  const int rc = report_end(sc_scene_name(scene), sc_scene_output_dir(scene), st, &rep, err);
  sc_scene_free(&scene);
  return rc;
}
