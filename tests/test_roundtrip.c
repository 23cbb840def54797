/* Every number of every text table of real runs, read back: each field must
 * be the shortest text that reads back to its double (t_shortest_of, an
 * oracle of strtod and snprintf), and that double must be the one the run
 * computed: bit for bit against run.nc (written in binary by NetCDF) and
 * against the history of the same run made in this process without files;
 * the tables' derived numbers (segregation distance, sizes.csv, events.csv)
 * against their definitions recomputed here from run.nc.
 *   A  cases/thesis/ten_realistic_D0.1_P0.1.yaml at the field speed (the
 *      thesis' 10-species case): column.csv, segregation.csv;
 *   B  cases/thesis/ten_breakage.yaml: also sizes.csv and events.csv;
 *   C  a 2D shear box with a physical block and field output: field.csv and
 *      the columns in seconds and metres.
 * argv[1]: the cases directory. */
#include <math.h>
#include <netcdf.h>
#include <stdlib.h>
#include <string.h>

#include "support.h"

/* A CSV table: its header's names and every field as a number (NAN for the
 * columns of text). */
typedef struct table {
  int ncols;
  long nrows;
  char names[32][32];
  double *v; /* nrows x ncols */
} table;

static double at(const table *t, long r, int c) { return t->v[(size_t)r * t->ncols + c]; }

static int col(const table *t, const char *name) {
  for (int c = 0; c < t->ncols; c++)
    if (!strcmp(t->names[c], name)) return c;
  return -1;
}

static long fields_checked = 0, not_shortest = 0;

/* Reads dir/name; columns named in text (NULL-terminated) stay text. Every
 * other field must be a whole number's text: the shortest of its double. */
static int read_table(const char *dir, const char *name, const char *const *text, table *t) {
  char path[512];
  snprintf(path, sizeof path, "%s/%s", dir, name);
  memset(t, 0, sizeof *t);
  FILE *f = fopen(path, "r");
  EXPECT(f, "%s missing", path);
  if (!f) return -1;
  static char line[1 << 16];
  if (!fgets(line, sizeof line, f)) {
    fclose(f);
    return -1;
  }
  line[strcspn(line, "\n")] = 0;
  for (char *p = line, *q; p && t->ncols < 32; p = q ? q + 1 : NULL) {
    q = strchr(p, ',');
    if (q) *q = 0;
    snprintf(t->names[t->ncols++], sizeof t->names[0], "%.31s", p);
  }
  int is_text[32] = {0};
  for (int c = 0; c < t->ncols; c++)
    for (const char *const *s = text; s && *s; s++) is_text[c] |= !strcmp(t->names[c], *s);
  size_t cap = 1024;
  t->v = malloc(cap * t->ncols * sizeof *t->v);
  while (fgets(line, sizeof line, f)) {
    if ((size_t)t->nrows == cap) t->v = realloc(t->v, (cap *= 2) * t->ncols * sizeof *t->v);
    const char *p = line;
    for (int c = 0; c < t->ncols; c++) {
      const size_t len = strcspn(p, ",\n");
      double x = NAN;
      if (!is_text[c]) {
        char *end;
        x = strtod(p, &end);
        fields_checked++;
        if (end != p + len || !isfinite(x) || !t_shortest_of(p, len, x)) {
          if (not_shortest++ < 5)
            fprintf(stderr, "%s:%ld: field '%.*s' of %s is not the shortest text of a finite double\n", path,
                    t->nrows + 2, (int)len, p, t->names[c]);
        }
      }
      t->v[(size_t)t->nrows * t->ncols + c] = x;
      p += len + (p[len] == ',');
    }
    t->nrows++;
  }
  fclose(f);
  return 0;
}

/* A run.nc variable, whole (caller frees); NULL if missing. */
static double *nc_var(int ncid, const char *name) {
  int v, nd, dims[8];
  if (nc_inq_varid(ncid, name, &v) || nc_inq_varndims(ncid, v, &nd) || nc_inq_vardimid(ncid, v, dims)) return NULL;
  size_t n = 1;
  for (int d = 0; d < nd; d++) {
    size_t len;
    nc_inq_dimlen(ncid, dims[d], &len);
    n *= len;
  }
  double *x = malloc(n * sizeof *x);
  if (nc_get_var_double(ncid, v, x)) {
    free(x);
    return NULL;
  }
  return x;
}

static long mismatches = 0;
static void same(double text, double run, const char *what, long row) {
  if (memcmp(&text, &run, sizeof text) != 0 && mismatches++ < 5)
    fprintf(stderr, "%s, row %ld: the table reads %.17g, the run computed %.17g\n", what, row + 2, text, run);
}

typedef struct run_files {
  int nt, n, nz, nx;
  double *time, *z, *phi, *sizes; /* run.nc: time(nt), z(nz), phi(nt, n, nz), species_size(n) */
} run_files;

static void run_case(const sc_scene *s, sc_run_report *rep, run_files *r) {
  const sc_config *c = sc_scene_config(s);
  char err[2048], path[512];
  const sc_run_options opt = {.quiet = 1};
  EXPECT(sc_run(s, &opt, rep, err, sizeof err) == SC_OK, "%s: %s", c->name, err);
  snprintf(path, sizeof path, "%s/run.nc", c->out_dir);
  int ncid = -1;
  EXPECT(nc_open(path, NC_NOWRITE, &ncid) == NC_NOERR, "%s: open", path);
  r->n = c->n, r->nz = c->nz, r->nx = c->nx;
  r->time = nc_var(ncid, "time"), r->z = nc_var(ncid, "z"), r->phi = nc_var(ncid, "phi");
  r->sizes = nc_var(ncid, "species_size");
  int dim;
  size_t nt = 0;
  nc_inq_dimid(ncid, "time", &dim), nc_inq_dimlen(ncid, dim, &nt);
  r->nt = (int)nt;
  nc_close(ncid);
}

static void free_run(run_files *r) {
  free(r->time), free(r->z), free(r->phi), free(r->sizes);
}

/* column.csv against run.nc and against the in-process history */
static void check_column(const sc_scene *s, const run_files *r) {
  const sc_config *c = sc_scene_config(s);
  table t;
  if (read_table(c->out_dir, "column.csv", NULL, &t)) return;
  long nout = 0;
  double *h = t_history(s, &nout, NULL);
  EXPECT(t.nrows == (long)r->nt * r->nz && nout == r->nt, "%s: column.csv has %ld rows, run.nc %d x %d, history %ld",
         c->name, t.nrows, r->nt, r->nz, nout);
  for (long row = 0; row < t.nrows && row < (long)r->nt * r->nz; row++) {
    const long k = row / r->nz, i = row % r->nz;
    same(at(&t, row, 0), r->time[k], "column.csv t", row);
    same(at(&t, row, 1), r->z[i], "column.csv z", row);
    for (int q = 0; q < r->n; q++) {
      same(at(&t, row, 2 + q), r->phi[((size_t)k * r->n + q) * r->nz + i], "column.csv phi against run.nc", row);
      if (h) same(at(&t, row, 2 + q), h[((size_t)k * r->nz + i) * r->n + q], "column.csv phi against the history", row);
    }
  }
  free(h);
  free(t.v);
}

/* segregation.csv: t, and the distance from the segregated state
 * (docs/verification.md) recomputed from run.nc's column */
static void check_distance(const sc_scene *s, const run_files *r) {
  const sc_config *c = sc_scene_config(s);
  table t;
  if (read_table(c->out_dir, "segregation.csv", NULL, &t)) return;
  EXPECT(t.nrows == r->nt, "%s: segregation.csv has %ld rows for %d outputs", c->name, t.nrows, r->nt);
  int *order = malloc((size_t)r->n * sizeof *order);
  sc_species_by_size(c, order, 1);
  const double dz = 1.0 / r->nz;
  double worst = 0;
  for (long k = 0; k < t.nrows && k < r->nt; k++) {
    same(at(&t, k, 0), r->time[k], "segregation.csv t", k);
    double top = 1, d = 0;
    for (int rk = 0; rk < r->n; rk++) {
      const double *p = r->phi + ((size_t)k * r->n + order[rk]) * r->nz;
      double v = 0;
      for (int i = 0; i < r->nz; i++) v += p[i] * dz;
      for (int i = 0; i < r->nz; i++) {
        const double a = fmax(i * dz, top - v), b = fmin((i + 1) * dz, top);
        d += fabs(p[i] - (b > a ? (b - a) / dz : 0)) * dz;
      }
      top -= v;
    }
    worst = fmax(worst, fabs(at(&t, k, 1) - d / 2));
  }
  printf("%s: segregation distance against its definition: max |difference| %.3g\n", c->name, worst);
  EXPECT(worst <= 1e-15, "%s: segregation.csv differs from the distance by %.3g", c->name, worst);
  free(order);
  free(t.v);
}

static void case_realistic(const char *cases) {
  char path[1024];
  snprintf(path, sizeof path, "%s/thesis/ten_realistic_D0.1_P0.1.yaml", cases);
  const char *sets[] = {"solver.local_speed=field", "output.format=both", "output.dir=out_rt_realistic"};
  sc_scene *s = NULL;
  char err[2048];
  EXPECT(sc_scene_load(path, sets, 3, &s, err, sizeof err) == SC_OK, "%s", err);
  if (!s) return;
  sc_run_report rep;
  run_files r;
  run_case(s, &rep, &r);
  if (r.time && r.z && r.phi) {
    check_column(s, &r);
    check_distance(s, &r);
  }
  free_run(&r);
  sc_scene_free(&s);
}

static void case_breakage(const char *cases) {
  char path[1024];
  snprintf(path, sizeof path, "%s/thesis/ten_breakage.yaml", cases);
  const char *sets[] = {"output.format=both", "output.dir=out_rt_breakage"};
  sc_scene *s = NULL;
  char err[2048];
  EXPECT(sc_scene_load(path, sets, 2, &s, err, sizeof err) == SC_OK, "%s", err);
  if (!s) return;
  const sc_config *c = sc_scene_config(s);
  sc_run_report rep;
  run_files r;
  run_case(s, &rep, &r);
  if (r.time && r.z && r.phi && r.sizes) {
    check_column(s, &r);
    check_distance(s, &r);
    /* sizes.csv: t, species, size, volume, cdf: the mean of each class over the column, ascending size */
    const char *text[] = {"species", NULL};
    table t;
    if (!read_table(c->out_dir, "sizes.csv", text, &t)) {
      EXPECT(t.nrows == (long)r.nt * r.n, "sizes.csv: %ld rows", t.nrows);
      int *order = malloc((size_t)r.n * sizeof *order);
      sc_species_by_size(c, order, 0);
      double worst = 0;
      for (long row = 0; row < t.nrows && row < (long)r.nt * r.n; row++) {
        const long k = row / r.n;
        const int q = order[row % r.n];
        same(at(&t, row, 0), r.time[k], "sizes.csv t", row);
        same(at(&t, row, 2), r.sizes[q], "sizes.csv size", row);
        double v = 0, cdf = 0;
        for (int i = 0; i < r.nz; i++) v += r.phi[((size_t)k * r.n + q) * r.nz + i];
        for (long j = row - row % r.n; j <= row; j++) cdf += at(&t, j, 3);
        worst = fmax(worst, fmax(fabs(at(&t, row, 3) - v / r.nz), fabs(at(&t, row, 4) - cdf)));
      }
      printf("sizes.csv against the volumes of run.nc: max |difference| %.3g\n", worst);
      EXPECT(worst <= 1e-15, "sizes.csv differs from run.nc's volumes by %.3g", worst);
      free(order);
      free(t.v);
    }
    /* events.csv: t, kind, species, cells, volume_moved; their volumes add up to the run's */
    const char *etext[] = {"kind", "species", NULL};
    if (!read_table(c->out_dir, "events.csv", etext, &t)) {
      double moved = 0, off = 0;
      for (long row = 0; row < t.nrows; row++) {
        moved += at(&t, row, 4);
        const double k = nearbyint(at(&t, row, 0) / 0.04); /* every: 0.04 from 0.04 to 0.16 */
        off = fmax(off, fabs(at(&t, row, 0) - 0.04 * k));
        EXPECT(at(&t, row, 3) == r.nz, "events.csv row %ld: %g cells, not every one", row + 2, at(&t, row, 3));
      }
      EXPECT(t.nrows == 10 * rep.events && rep.events == 4, "events.csv: %ld rows for %ld events of 10 parents", t.nrows,
             rep.events);
      EXPECT(off < 1e-15 && fabs(moved - rep.volume_moved) <= 1e-15 * rep.volume_moved,
             "events.csv: times off the schedule by %.3g; volumes sum to %.17g, the run moved %.17g", off, moved,
             rep.volume_moved);
      free(t.v);
    }
  }
  free_run(&r);
  sc_scene_free(&s);
}

/* 2D with a physical block: field.csv and the columns in seconds and metres */
static void case_physical_2d(void) {
  const char *sets[] = {"output.format=both", "output.dir=out_rt_physical", "output.field=true"};
  sc_scene *s = t_scene("name: rt2d\nspecies: {sizes: [1.5, 1.2, 1.0], names: [L, M, S]}\n"
                        "physical: {s: 0.1, T: 2, c: 400, d: 0.02, rho: 1600, stress: 800}\n"
                        "grid: {nz: 7, nx: 4, lx: 3}\n"
                        "initial: {phi: [0.3, 0.3, 0.4], patches: [{x: [0, 1], z: [0, 0.5], phi: [0.8, 0.1, 0.1]}]}\n"
                        "velocity: {profile: cyclic, U: 0.5, T: 1}\n"
                        "time: {t_end: 0.3, output_dt: 0.01}\nsolver: {method: heun, dt: 0.0005}\n",
                        sets, 3);
  const sc_config *c = sc_scene_config(s);
  sc_run_report rep;
  run_files r;
  run_case(s, &rep, &r);
  char path[512];
  snprintf(path, sizeof path, "%s/run.nc", c->out_dir);
  int ncid = -1;
  nc_open(path, NC_NOWRITE, &ncid);
  double *field = nc_var(ncid, "phi_field"), *x = nc_var(ncid, "x"), *ts = nc_var(ncid, "time_seconds"),
         *zm = nc_var(ncid, "z_metres"), *xm = nc_var(ncid, "x_metres");
  nc_close(ncid);
  EXPECT(field && x && ts && zm && xm, "run.nc lacks phi_field, x or the physical axes");
  table t;
  if (field && x && ts && zm && xm && r.time && r.z && !read_table(c->out_dir, "field.csv", NULL, &t)) {
    /* t, column, cell, x, z, L, M, S, t_s, x_m, z_m; cells column after column */
    const int cells = r.nz * r.nx, its = col(&t, "t_s"), ixm = col(&t, "x_m"), izm = col(&t, "z_m");
    EXPECT(t.nrows == (long)r.nt * cells && t.ncols == 11 && its == 8 && ixm == 9 && izm == 10,
           "field.csv: %ld rows, %d columns", t.nrows, t.ncols);
    for (long row = 0; row < t.nrows && row < (long)r.nt * cells && t.ncols == 11; row++) {
      const long k = row / cells, j = (row % cells) / r.nz, i = row % r.nz;
      same(at(&t, row, 0), r.time[k], "field.csv t", row);
      same(at(&t, row, 1), (double)j, "field.csv column", row);
      same(at(&t, row, 2), (double)i, "field.csv cell", row);
      same(at(&t, row, 3), x[j], "field.csv x", row);
      same(at(&t, row, 4), r.z[i], "field.csv z", row);
      for (int q = 0; q < r.n; q++)
        same(at(&t, row, 5 + q), field[(((size_t)k * r.n + q) * r.nz + i) * r.nx + j], "field.csv phi", row);
      same(at(&t, row, its), ts[k], "field.csv t_s", row);
      same(at(&t, row, ixm), xm[j], "field.csv x_m", row);
      same(at(&t, row, izm), zm[i], "field.csv z_m", row);
    }
    free(t.v);
  }
  if (ts && zm && r.time && r.z && r.phi && !read_table(c->out_dir, "column.csv", NULL, &t)) {
    /* t, z, L, M, S, t_s, z_m: the central columns' mean (nx even) */
    EXPECT(t.nrows == (long)r.nt * r.nz && col(&t, "t_s") == 5 && col(&t, "z_m") == 6, "column.csv: %ld rows", t.nrows);
    for (long row = 0; row < t.nrows && row < (long)r.nt * r.nz && t.ncols == 7; row++) {
      const long k = row / r.nz, i = row % r.nz;
      same(at(&t, row, 0), r.time[k], "column.csv t", row);
      same(at(&t, row, 1), r.z[i], "column.csv z", row);
      for (int q = 0; q < r.n; q++) same(at(&t, row, 2 + q), r.phi[((size_t)k * r.n + q) * r.nz + i], "column.csv phi", row);
      same(at(&t, row, 5), ts[k], "column.csv t_s", row);
      same(at(&t, row, 6), zm[i], "column.csv z_m", row);
    }
    free(t.v);
  }
  if (ts && r.time && !read_table(c->out_dir, "segregation.csv", NULL, &t)) {
    for (long k = 0; k < t.nrows && k < r.nt; k++) {
      same(at(&t, k, 0), r.time[k], "segregation.csv t", k);
      same(at(&t, k, 2), ts[k], "segregation.csv t_s", k);
    }
    free(t.v);
  }
  free(field), free(x), free(ts), free(zm), free(xm);
  free_run(&r);
  sc_scene_free(&s);
}

int main(int argc, char **argv) {
  const char *cases = argc > 1 ? argv[1] : "cases";
  case_realistic(cases);
  case_breakage(cases);
  case_physical_2d();
  printf("test_roundtrip: %ld numbers read back, %ld not the shortest text of their double, %ld differ from the run's\n",
         fields_checked, not_shortest, mismatches);
  EXPECT(fields_checked > 70000 && not_shortest == 0 && mismatches == 0, "see above");
  return t_finish("test_roundtrip");
}
