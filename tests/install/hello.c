/* A user's program against the installed library: the default scene for a
 * short time in memory, then with run.nc written (the NetCDF module loaded
 * from the installed tree). Prints the outputs kept and the last time. */
#include <stdio.h>
#include <string.h>

#include <segcrush/segcrush.h>

int main(int argc, char **argv) {
  if (argc < 2) return 2;
  char dir[4200], err[4096];
  snprintf(dir, sizeof dir, "output.dir=%s", argv[1]);
  const char *sets[] = {"time.t_end=0.05", "output.format=netcdf", dir};
  sc_scene *scene = NULL;
  if (sc_scene_load(NULL, sets, 3, &scene, err, sizeof err)) {
    fprintf(stderr, "%s\n", err);
    return 2;
  }
  const sc_run_options quiet = {.quiet = 1};
  sc_run_report rep;
  sc_results *r = NULL;
  sc_status st = sc_run_collect(scene, &quiet, 0, &r, &rep, err, sizeof err);
  const long in_memory = st ? -1 : sc_results_outputs(r);
  sc_results_free(&r);
  if (!st) st = sc_run_collect(scene, &quiet, 1, &r, &rep, err, sizeof err);
  if (st) {
    fprintf(stderr, "%s\n", err);
    return st;
  }
  printf("segcrush %s: %ld outputs in memory, %ld with files, last t = %.17g\n", sc_version(), in_memory,
         sc_results_outputs(r), sc_results_times(r)[sc_results_outputs(r) - 1]);
  sc_results_free(&r);
  sc_scene_free(&scene);
  return 0;
}
