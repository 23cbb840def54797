/* Benchmark (not a test): a scene run in memory through libsegcrush.so's
 * public API, the C baseline of the Python module's overhead
 * (bench/bench_python.py, docs/performance.md).
 *   bench_api [SCENE.yaml|-] [repeats] [--set key=value]...
 * loads the scene once (- or nothing: the built-in default), then runs it
 * `repeats` times (default 5) with sc_run_to, no sinks, nothing written,
 * and prints one line per run: "wall_s cpu_s". */
#define _POSIX_C_SOURCE 200809L /* clock_gettime */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "segcrush/segcrush.h"

static double clock_s(clockid_t id) {
  struct timespec ts;
  clock_gettime(id, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

int main(int argc, char **argv) {
  const char *path = argc > 1 && strcmp(argv[1], "-") ? argv[1] : NULL;
  const int repeats = argc > 2 ? atoi(argv[2]) : 5;
  const char *sets[64];
  size_t nsets = 0;
  for (int i = 3; i + 1 < argc && nsets < 64; i += 2)
    if (!strcmp(argv[i], "--set")) sets[nsets++] = argv[i + 1];
  char err[4096];
  sc_scene *scene = NULL;
  if (sc_scene_load(path, sets, nsets, &scene, err, sizeof err) || sc_scene_resolve_dt(scene, err, sizeof err)) {
    fprintf(stderr, "%s\n", err);
    return 2;
  }
  const sc_run_options quiet = {.quiet = 1};
  for (int k = 0; k < repeats; k++) {
    sc_run_report rep;
    const double w0 = clock_s(CLOCK_MONOTONIC), c0 = clock_s(CLOCK_PROCESS_CPUTIME_ID);
    const sc_status st = sc_run_to(scene, &quiet, NULL, 0, &rep, err, sizeof err);
    const double w1 = clock_s(CLOCK_MONOTONIC), c1 = clock_s(CLOCK_PROCESS_CPUTIME_ID);
    if (st) {
      fprintf(stderr, "%s\n", err);
      return 1;
    }
    printf("%.6f %.6f\n", w1 - w0, c1 - c0);
  }
  sc_scene_free(&scene);
  return 0;
}
