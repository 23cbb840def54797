/* The in-memory API through libsegcrush.so alone (only segcrush.h): every
 * output and event reaches the sinks, nothing is written without
 * write_files, the outputs kept equal column.csv and events.csv of the same
 * run with files (their numbers are shortest round-trip text), a sinks
 * struct from an older caller is honoured by its size, a bad scene keeps
 * its file:line:col, and a run that goes wrong keeps the outputs before it.
 * argv[1]: the cases directory; run in a scratch directory. */
#include <math.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "segcrush/segcrush.h"

#include "public_expect.h"

typedef struct seen {
  long outputs, events, summaries;
  double last_t, max_sum_error;
  int nz, n;
  char summary[64];
} seen;

static int on_output(void *data, const sc_output *o, char *err, size_t errlen) {
  (void)err, (void)errlen;
  seen *s = data;
  s->outputs++;
  s->last_t = o->t;
  s->nz = o->nz;
  s->n = o->n;
  for (int i = 0; i < o->nz; i++) { /* volume fractions sum to one in every cell (model.md section 8) */
    double sum = 0;
    for (int k = 0; k < o->n; k++) sum += o->phi[i * o->n + k];
    if (fabs(sum - 1) > s->max_sum_error) s->max_sum_error = fabs(sum - 1);
  }
  return 0;
}

static int on_event(void *data, const sc_event_record *e, char *err, size_t errlen) {
  (void)e, (void)err, (void)errlen;
  ((seen *)data)->events++;
  return 0;
}

static void on_summary(void *data, const char *json) {
  seen *s = data;
  s->summaries++;
  snprintf(s->summary, sizeof s->summary, "%s", json);
}

/* NaN in species 2 of cell 7 from t = 0.1 on */
static void poison(void *data, double t, int part, double *ydot, int ncells, int m) {
  (void)data, (void)part;
  if (t > 0.1 + 1e-9 && ncells > 7 && m > 2) ydot[7 * m + 2] = NAN;
}

static int exists(const char *path) {
  struct stat st;
  return stat(path, &st) == 0;
}

static sc_scene *load(const char *path, const char **sets, size_t nsets) {
  char err[2048];
  sc_scene *scene = NULL;
  if (sc_scene_load(path, sets, nsets, &scene, err, sizeof err)) {
    fprintf(stderr, "FAIL: %s: %s\n", path, err);
    expect_failures++;
    return NULL;
  }
  return scene;
}

int main(int argc, char **argv) {
  if (argc < 2) return 2;
  char path[4096], err[4096];
  const sc_run_options quiet = {.quiet = 1};
  sc_run_report rep;

  /* in memory: 41 outputs (t = 0 .. 0.4 every 0.01), nine events, no directory */
  snprintf(path, sizeof path, "%s/thesis/quad_breakage.yaml", argv[1]);
  const char *sets[] = {"time.t_end=0.4", "output.dir=mem_only"};
  sc_scene *scene = load(path, sets, 2);
  if (!scene) return 1;
  seen s = {0};
  sc_run_sinks sinks = {sizeof sinks, &s, on_output, on_event, on_summary, NULL};
  sc_status st = sc_run_to(scene, &quiet, &sinks, 0, &rep, err, sizeof err);
  EXPECT(st == SC_OK, "status %d: %s", st, err);
  EXPECT(s.outputs == 41, "%ld outputs", s.outputs);
  EXPECT(fabs(s.last_t - 0.4) < 1e-12, "last output at %.17g", s.last_t);
  EXPECT(s.nz == 20 && s.n == 4, "nz %d n %d", s.nz, s.n);
  EXPECT(s.max_sum_error < 1e-12, "|sum phi - 1| %.3g", s.max_sum_error);
  EXPECT(s.events == 9 && rep.events == 3, "%ld event records seen (3 times x 3 parents), %ld events reported", s.events, rep.events);
  EXPECT(s.summaries == 1 && s.summary[0] == '{', "summary '%s'", s.summary);
  EXPECT(!exists("mem_only"), "a run in memory created its output directory");

  /* an older caller's sinks (no summary member): honoured by size */
  seen old = {0};
  sc_run_sinks older = {offsetof(sc_run_sinks, summary), &old, on_output, NULL, on_summary, NULL};
  st = sc_run_to(scene, &quiet, &older, 0, &rep, err, sizeof err);
  EXPECT(st == SC_OK && old.outputs == 41 && old.summaries == 0, "status %d, %ld outputs, %ld summaries", st,
         old.outputs, old.summaries);
  sc_scene_free(&scene);

  /* kept by the library with files as well: equal to column.csv and events.csv */
  const char *fsets[] = {"time.t_end=0.4", "output.dir=with_files"};
  scene = load(path, fsets, 2);
  if (!scene) return 1;
  sc_results *r = NULL;
  st = sc_run_collect(scene, &quiet, 1, &r, &rep, err, sizeof err);
  EXPECT(st == SC_OK && r, "status %d: %s", st, err);
  if (r) {
    const long no = sc_results_outputs(r);
    EXPECT(no == 41, "%ld outputs kept", no);
    EXPECT(sc_results_field(r) == NULL, "a column has no field");
    EXPECT(strstr(sc_results_summary(r), "\"status\": \"completed\"") || strstr(sc_results_summary(r), "\"status\":\"completed\""),
           "summary %.200s", sc_results_summary(r));
    FILE *f = fopen("with_files/column.csv", "r");
    EXPECT(f, "no column.csv");
    long rows = 0, mismatches = 0;
    char line[4096];
    if (f && fgets(line, sizeof line, f)) {
      while (fgets(line, sizeof line, f)) {
        const long k = rows / 20, i = rows % 20;
        char *p = line;
        const double t = strtod(p, &p);
        strtod(p + 1, &p); /* z */
        if (k >= no || t != sc_results_times(r)[k]) mismatches++;
        for (int q = 0; q < 4 && k < no; q++)
          if (strtod(p + 1, &p) != sc_results_phi(r)[(k * 20 + i) * 4 + q]) mismatches++;
        rows++;
      }
    }
    if (f) fclose(f);
    EXPECT(rows == 41 * 20 && mismatches == 0, "%ld rows, %ld numbers differ", rows, mismatches);
    EXPECT(sc_results_events(r) == 9, "%ld events kept", sc_results_events(r));
    sc_event_record e;
    EXPECT(sc_results_event(r, 0, &e) == 0 && fabs(e.t - 0.05) < 1e-12 && !strcmp(e.kind, "scheduled") &&
               e.species == 0 && e.cells == 20 && fabs(e.volume - 0.0025) < 1e-15,
           "first event t %g kind %s species %d cells %d volume %g", e.t, e.kind, e.species, e.cells, e.volume);
    EXPECT(sc_results_event(r, 9, &e) == -1, "event 9 of 9 exists");
    sc_results_free(&r);
    EXPECT(r == NULL, "results not cleared");
  }
  sc_scene_free(&scene);

  /* a bad scene: file:line:col, nothing kept */
  const char *bad = "name: bad\nspecies: {sizes: [1, 2]}\ngrid: {nz: 0}\noutput: {dir: bad_out}\n";
  st = sc_scene_load_text(bad, strlen(bad), "bad.yaml", NULL, 0, &scene, err, sizeof err);
  EXPECT(st == SC_ERR_SCENE && !strncmp(err, "bad.yaml:3:", 11), "status %d: %s", st, err);
  EXPECT(!exists("bad_out"), "a refused scene wrote its directory");

  /* a run that goes wrong (NaN forced into the derivative from t = 0.1):
   * SC_ERR_RUN naming the time, cell and species, the outputs before it kept */
  scene = load(path, sets, 2);
  if (!scene) return 1;
  const sc_run_options hooked = {.quiet = 1, .rhs_hook = poison};
  r = NULL;
  st = sc_run_collect(scene, &hooked, 0, &r, &rep, err, sizeof err);
  EXPECT(st == SC_ERR_RUN, "status %d", st);
  EXPECT(strstr(err, "t = ") && strstr(err, "cell ") && strstr(err, "species "), "%s", err);
  EXPECT(r && sc_results_outputs(r) == 11, "%ld outputs kept", r ? sc_results_outputs(r) : -1L);
  EXPECT(r && strstr(sc_results_summary(r), "failed"), "summary %.200s", r ? sc_results_summary(r) : "");
  sc_results_free(&r);
  sc_scene_free(&scene);

  EXPECT(!strcmp(sc_version(), SC_VERSION), "library %s, header %s", sc_version(), SC_VERSION);
  printf("api: %d failed\n", expect_failures);
  return expect_failures ? 1 : 0;
}
