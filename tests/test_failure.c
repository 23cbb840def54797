/* A run that goes wrong stops with the time, the cell and the species, and
 * keeps what it had written: a NaN forced into dphi/dt through the RHS hook
 * (heun and erk), and a fraction driven below -phi_tol. */
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "segcrush/segcrush.h"
#include "support.h"

typedef struct {
  double t_fire, value;
  int cell, species, add; /* add: ydot += value instead of = value */
  int only_part;          /* 0: every evaluation; else SC_RHS_IMPLICIT etc. */
} hook_spec;

static void hook(void *data, double t, int part, double *ydot, int ncells, int m) {
  const hook_spec *h = data;
  if (t < h->t_fire || h->cell >= ncells || h->species >= m || (h->only_part && part != h->only_part)) return;
  double *v = &ydot[h->cell * m + h->species];
  *v = h->add ? *v + h->value : h->value;
}

static long count_lines(const char *path, double *last_t) {
  FILE *f = fopen(path, "r");
  if (!f) return -1;
  char line[4096];
  long n = 0;
  while (fgets(line, sizeof line, f)) {
    if (n > 0) *last_t = strtod(line, NULL);
    n++;
  }
  fclose(f);
  return n;
}

static int file_contains(const char *path, const char *needle) {
  FILE *f = fopen(path, "r");
  if (!f) return 0;
  static char buf[1 << 16];
  const size_t len = fread(buf, 1, sizeof buf - 1, f);
  buf[len] = 0;
  fclose(f);
  return strstr(buf, needle) != NULL;
}

static void run_case(const char *method, hook_spec h, const char *expect_kind, const char *expect_where) {
  char dir[128], setm[64], setd[160];
  snprintf(dir, sizeof dir, "out_failure_%s_%s%s", method, h.add ? "negative" : "nan", h.only_part ? "_newton" : "");
  snprintf(setm, sizeof setm, "solver.method=%s", method);
  snprintf(setd, sizeof setd, "output.dir=%s", dir);
  const char *sets[] = {setm, setd};
  const char *text =
      "name: fail\nspecies: {sizes: [1.5, 1.2, 1.0]}\nparams: {C: 2, D: 0.2, P0: 0.5}\ngrid: {nz: 10}\n"
      "initial: {phi: [0.3, 0.3, 0.4]}\ntime: {t_end: 1, output_dt: 0.01}\nsolver: {dt: 0.001}\n";
  sc_scene *s = NULL;
  char err[1024];
  EXPECT(sc_scene_load_text(text, strlen(text), "<failure test>", sets, 2, &s, err, sizeof err) == 0, "%s", err);
  if (!s) return;
  sc_run_options opt = {.quiet = 1, .rhs_hook = hook, .hook_data = &h};
  sc_run_report rep;
  const sc_status st = sc_run(s, &opt, &rep, err, sizeof err);
  printf("%s, %s: status %d, reason: %s\n", method, expect_kind, (int)st, rep.reason);
  EXPECT(st == SC_ERR_RUN, "status %d", (int)st);
  EXPECT(strstr(rep.reason, expect_kind) != NULL, "reason '%s' lacks '%s'", rep.reason, expect_kind);
  EXPECT(strstr(rep.reason, expect_where) != NULL, "reason '%s' lacks '%s'", rep.reason, expect_where);
  const char *tp = strstr(rep.reason, "t = ");
  const double t_fail = tp ? strtod(tp + 4, NULL) : -1;
  EXPECT(t_fail >= h.t_fire && t_fail < h.t_fire + 0.02, "failure time %.17g, fired at %g", t_fail, h.t_fire);
  /* the outputs before the failure are kept, none after */
  char path[256];
  snprintf(path, sizeof path, "%s/column.csv", dir);
  double last_t = -1;
  const long lines = count_lines(path, &last_t);
  EXPECT(lines > 1 + 10, "column.csv has %ld lines", lines);
  EXPECT((lines - 1) % 10 == 0, "column.csv holds whole output times (%ld lines)", lines);
  EXPECT(last_t <= t_fail && last_t > t_fail - 0.0100001, "last output t = %.17g, failure at %.17g", last_t, t_fail);
  snprintf(path, sizeof path, "%s/summary.json", dir);
  EXPECT(file_contains(path, "\"exit_status\": 1"), "summary.json records the failure");
  EXPECT(file_contains(path, expect_where), "summary.json names where");
  sc_scene_free(&s);
}

int main(void) {
  /* NaN in cell 3, species s2, from t = 0.05 */
  run_case("heun", (hook_spec){0.05, NAN, 3, 1, 0, 0}, "non-finite", "cell 3 (z = 0.35), species s2");
  run_case("erk", (hook_spec){0.05, NAN, 3, 1, 0, 0}, "non-finite", "cell 3 (z = 0.35), species s2");
  /* a strong sink drives s1 negative in cell 5 */
  run_case("heun", (hook_spec){0.05, -50, 5, 0, 1, 0}, "out-of-range", "cell 5 (z = 0.55), species s1");
  /* imex: the implicit part turns non-finite from t = 0.05 on, so every Newton
   * iteration fails; the run stops naming the time, the step size and why */
  run_case("imex", (hook_spec){0.05, NAN, 3, 1, 0, SC_RHS_IMPLICIT}, "step size", "Newton iteration");
  return t_finish("test_failure");
}
