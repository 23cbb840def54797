/* segcrush command line. Exit status: 0 success, 1 the run went wrong (its
 * output so far is kept), 2 bad scene or command line (nothing written),
 * 3 an output file could not be written. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "segcrush/segcrush.h"

static void usage(FILE *f) {
  fprintf(f,
          "usage: segcrush run [SCENE.yaml] [--out DIR] [--set key.path=value]... [--quiet]\n"
          "       segcrush check SCENE.yaml [--set key.path=value]...\n"
          "       segcrush keys\n"
          "       segcrush --help | --version\n"
          "\n"
          "  run     integrate the scene (without SCENE: the built-in default, the thesis'\n"
          "          10-species 'realistic' distribution) and write DIR/column.csv,\n"
          "          DIR/summary.json and DIR/scene.resolved.yaml\n"
          "  check   validate the scene and print where its output would go\n"
          "  keys    list every scene key, its default and allowed values\n"
          "\n"
          "  --out DIR            write into DIR (overrides output.dir)\n"
          "  --set key.path=value override a scene key, e.g. --set params.P0=0.2\n"
          "  --quiet              no progress line on stderr\n"
          "\n"
          "exit status: 0 done, 1 the run went wrong (output so far kept), 2 bad scene or\n"
          "command line (nothing written), 3 output could not be written\n");
}

int main(int argc, char **argv) {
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
    printf("segcrush %s\n", SC_VERSION);
    return 0;
  }
  if (!strcmp(cmd, "keys")) {
    sc_scene_print_schema(stdout);
    return 0;
  }
  if (strcmp(cmd, "run") && strcmp(cmd, "check")) {
    fprintf(stderr, "segcrush: unknown command '%s' (allowed: run, check, keys)\n", cmd);
    return SC_ERR_SCENE;
  }
  const int check_only = !strcmp(cmd, "check");
  const char *scene_path = NULL, *out = NULL;
  int quiet = 0;
  const char **sets = calloc((size_t)argc + 1, sizeof *sets);
  char *out_set = NULL;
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
    } else if (!strcmp(a, "--set") || !strcmp(a, "--out")) {
      if (i + 1 >= argc) {
        fprintf(stderr, "segcrush: %s needs a value\n", a);
        free(sets);
        return SC_ERR_SCENE;
      }
      if (!strcmp(a, "--set")) sets[nsets++] = argv[++i];
      else out = argv[++i];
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
  if (check_only && !scene_path) {
    fprintf(stderr, "segcrush: check needs a scene file\n");
    free(sets);
    return SC_ERR_SCENE;
  }
  if (out) {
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
  sc_status st = sc_scene_load(scene_path, sets, nsets, &scene, err, sizeof err);
  free(sets);
  free(out_set);
  if (st) {
    fprintf(stderr, "%s\n", err);
    return st;
  }
  if (check_only) {
    printf("%s: ok (scene '%s', %d species, %d cells, output to %s)\n", scene_path, sc_scene_name(scene),
           sc_scene_species(scene), sc_scene_cells(scene), sc_scene_output_dir(scene));
    sc_scene_free(&scene);
    return 0;
  }
  sc_run_options opt = {.quiet = quiet};
  sc_run_report rep;
  st = sc_run(scene, &opt, &rep, err, sizeof err);
  if (st == SC_OK) {
    if (!quiet)
      fprintf(stderr, "segcrush: %s: t = %g in %ld steps (%ld RHS evaluations, %.3g s); wrote %s/column.csv, summary.json, scene.resolved.yaml\n",
              sc_scene_name(scene), rep.t_final, rep.steps, rep.rhs_evals, rep.wall_seconds, sc_scene_output_dir(scene));
  } else if (st == SC_ERR_SCENE) {
    fprintf(stderr, "%s\n", err); /* file:line:col: error: ... */
  } else {
    fprintf(stderr, "segcrush: %s: %s\n", sc_scene_name(scene), err);
    if (st == SC_ERR_RUN) fprintf(stderr, "segcrush: output up to t = %.17g kept in %s\n", rep.t_final, sc_scene_output_dir(scene));
  }
  sc_scene_free(&scene);
  return st;
}
