/* Scheduled breakage (model.md section 6):
 *  - 100 events conserve total volume to 1e-12, and each parent's loss is the
 *    volume events.csv reports for it;
 *  - event times are exact for erk and imex (the integrator stops there);
 *  - a run with an event equals the same run split at the event time by hand
 *    (run, edit the state, restart): to round-off for heun, to tolerance for
 *    erk;
 *  - a fragment matrix splits the broken volume as its column says. */
#include <stdlib.h>
#include <string.h>

#include "segcrush/segcrush.h"
#include "simulate.h"
#include "support.h"

static const char *tri =
    "name: brk\nspecies: {sizes: [1.5, 1.2, 1.0], names: [L, M, S]}\nparams: {C: 2, D: 0.2, P0: 0.5}\n"
    "grid: {nz: 16}\ninitial: {layers: [{top: 0.5, phi: [0.5, 0.3, 0.2]}, {top: 1, phi: [0.2, 0.3, 0.5]}]}\n"
    "time: {t_end: 1, output_dt: 0.05}\nsolver: {method: heun, dt: 0.001}\n";

typedef struct {
  double t[256];
  int n;
} times;

static int record_time(void *ctx, double t, const char *kind, int species, int cells, double volume, char *err,
                       size_t errlen) {
  times *r = ctx;
  (void)kind, (void)species, (void)cells, (void)volume, (void)err, (void)errlen;
  if (r->n < 256) r->t[r->n++] = t;
  return 0;
}

static double *read_csv_masses(const char *path, int n, int nz, int frame, double *mass) {
  /* mass of each species at output number `frame` from column.csv */
  FILE *f = fopen(path, "r");
  char line[1024];
  long row = 0;
  for (int q = 0; q < n; q++) mass[q] = 0;
  if (f && fgets(line, sizeof line, f))
    while (fgets(line, sizeof line, f)) {
      if (row / nz == frame) {
        char *p = line, *end;
        strtod(p, &end);
        strtod(end + 1, &end);
        for (int q = 0; q < n; q++) mass[q] += strtod(end + 1, &end) / nz;
      }
      row++;
    }
  if (f) fclose(f);
  return mass;
}

int main(void) {
  /* 100 events: from L and M to S, every 0.01 */
  {
    const char *sets[] = {"output.dir=out_breakage_100", "breakage.fragments.to=S",
                          "breakage.events=[{every: 0.01, from: [L, M], fraction: [0.01, 0.02]}]"};
    sc_scene *s = t_scene(tri, sets, 3);
    sc_run_options opt = {.quiet = 1};
    sc_run_report rep;
    char err[1024];
    EXPECT(sc_run(s, &opt, &rep, err, sizeof err) == SC_OK, "%s", err);
    EXPECT(rep.events == 100, "%ld events", rep.events);
    double m0[3], m1[3];
    read_csv_masses("out_breakage_100/column.csv", 3, 16, 0, m0);
    read_csv_masses("out_breakage_100/column.csv", 3, 16, 20, m1);
    const double total = (m1[0] + m1[1] + m1[2]) - (m0[0] + m0[1] + m0[2]);
    /* what events.csv says was moved, per parent */
    double moved[3] = {0};
    FILE *f = fopen("out_breakage_100/events.csv", "r");
    char line[256];
    int rows = 0;
    if (f && fgets(line, sizeof line, f))
      while (fgets(line, sizeof line, f)) {
        char kind[32], name[32];
        double t, v;
        int cells;
        if (sscanf(line, "%lf,%31[^,],%31[^,],%d,%lf", &t, kind, name, &cells, &v) == 5) {
          moved[name[0] == 'L' ? 0 : name[0] == 'M' ? 1 : 2] += v;
          rows++;
        }
      }
    if (f) fclose(f);
    printf("100 events: total volume change %.3g; L lost %.17g (events.csv %.17g), M lost %.17g (%.17g), S gained %.17g\n",
           total, m0[0] - m1[0], moved[0], m0[1] - m1[1], moved[1], m1[2] - m0[2]);
    EXPECT(rows == 200, "events.csv rows %d", rows);
    EXPECT(fabs(total) <= 1e-12, "total volume changed by %.3g", total);
    EXPECT(fabs((m0[0] - m1[0]) - moved[0]) <= 1e-12, "L: lost %.17g, reported %.17g", m0[0] - m1[0], moved[0]);
    EXPECT(fabs((m0[1] - m1[1]) - moved[1]) <= 1e-12, "M: lost %.17g, reported %.17g", m0[1] - m1[1], moved[1]);
    EXPECT(fabs((m1[2] - m0[2]) - (moved[0] + moved[1])) <= 1e-12, "S gained what L and M lost");
    sc_scene_free(&s);
  }
  /* event times exact for erk and imex */
  const char *methods[2] = {"erk", "imex"};
  for (int k = 0; k < 2; k++) {
    char m[64];
    snprintf(m, sizeof m, "solver.method=%s", methods[k]);
    const char *sets[] = {m, "breakage.fragments.to=S", "breakage.events=[{at: [0.0123, 0.3456, 0.777], from: [L], fraction: 0.1}]"};
    sc_scene *s = t_scene(tri, sets, 3);
    times r = {.n = 0};
    sc_run_report rep;
    char err[1024];
    const sc_run_options opt = {.quiet = 1};
    EXPECT(sc_simulate(s, &opt, NULL, record_time, &r, &rep, NULL, 0, NULL, err, sizeof err) == SC_OK, "%s", err);
    const double want[3] = {0.0123, 0.3456, 0.777};
    double worst = 0;
    for (int j = 0; j < r.n && j < 3; j++) worst = fmax(worst, fabs(r.t[j] - want[j]) / want[j]);
    printf("%s: events at %.17g, %.17g, %.17g; worst relative offset %.3g\n", methods[k], r.t[0], r.t[1], r.t[2], worst);
    EXPECT(r.n == 3 && worst <= 1e-12, "%s: %d events, offset %.3g", methods[k], r.n, worst);
    sc_scene_free(&s);
  }
  /* split by hand: heun to round-off, erk to tolerance */
  for (int k = 0; k < 2; k++) {
    const char *method = k ? "solver.method=erk" : "solver.method=heun";
    const char *with_event[] = {method, "solver.rtol=1e-9", "solver.atol=1e-12", "time.t_end=0.6",
                                "breakage.fragments.to=S", "breakage.events=[{at: [0.3], from: [L, M], fraction: [0.2, 0.1]}]"};
    const char *first_half[] = {method, "solver.rtol=1e-9", "solver.atol=1e-12", "time.t_end=0.3"};
    sc_scene *sa = t_scene(tri, with_event, 6), *sb = t_scene(tri, first_half, 4);
    long na, nb;
    double *ha = t_history(sa, &na, NULL), *hb = t_history(sb, &nb, NULL); /* the simulation loop applies events */
    double *a = ha + (na - 1) * 48, *b = hb + (nb - 1) * 48;
    for (int i = 0; i < 16; i++) { /* the jump by hand */
      double *cell = b + 3 * i;
      const double l = 0.2 * cell[0], mm = 0.1 * cell[1];
      cell[0] -= l, cell[1] -= mm, cell[2] += l + mm;
    }
    sc_scene *sc = t_scene(tri, first_half, 4); /* the second half: 0.3 more from the edited state */
    memcpy(sc->cfg.phi0, b, 16 * 3 * sizeof *b);
    long nc;
    double *hc = t_history(sc, &nc, NULL), *c2 = hc + (nc - 1) * 48;
    const double d = t_maxdiff(a, c2, 48);
    printf("%s: run with the event at 0.3 against the run split there by hand: max difference %.3g\n", method + 14, d);
    EXPECT(d <= (k ? 1e-7 : 1e-13), "%s split run differs by %.3g", method, d);
    free(ha), free(hb), free(hc);
    sc_scene_free(&sa), sc_scene_free(&sb), sc_scene_free(&sc);
  }
  /* a fragment matrix: L breaks 0.25 to M and 0.75 to S; M all to S */
  {
    const char *sets[] = {"breakage.fragments.matrix=[[0, 0, 0], [0.25, 0, 0], [0.75, 1, 0]]",
                          "breakage.events=[{at: [0.001], from: [L], fraction: 0.5}]", "time.t_end=0.001",
                          "time.output_dt=0.001"};
    sc_scene *s = t_scene(tri, sets, 4);
    long nout;
    double *h = t_history(s, &nout, NULL);
    /* after one heun step and the event: compare the masses with those after the step alone */
    const char *plain[] = {"time.t_end=0.001", "time.output_dt=0.001"};
    sc_scene *p = t_scene(tri, plain, 2);
    long np;
    double *g = t_history(p, &np, NULL);
    double dl = 0, dm = 0, ds = 0, l = 0;
    for (int i = 0; i < 16; i++) {
      l += g[48 + 3 * i] / 16;
      dl += (h[48 + 3 * i] - g[48 + 3 * i]) / 16;
      dm += (h[48 + 3 * i + 1] - g[48 + 3 * i + 1]) / 16;
      ds += (h[48 + 3 * i + 2] - g[48 + 3 * i + 2]) / 16;
    }
    printf("fragment matrix: L changed by %.6f of its %.6f, M by %.6f, S by %.6f\n", dl, l, dm, ds);
    EXPECT(nout == 2 && np == 2, "outputs");
    EXPECT(fabs(dl + 0.5 * l) <= 1e-15 && fabs(dm - 0.125 * l) <= 1e-15 && fabs(ds - 0.375 * l) <= 1e-15,
           "matrix split: %.17g %.17g %.17g of %.17g", dl, dm, ds, l);
    free(h), free(g);
    sc_scene_free(&s), sc_scene_free(&p);
  }
  return t_finish("test_breakage");
}
