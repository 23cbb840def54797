/* segcrush run: the simulation with its outputs written to files. The
 * output directory is created only after the scene and the pre-flight
 * checks have passed, so a bad scene leaves nothing behind. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "output/netcdf.h"
#include "output/writer.h"
#include "simulate.h"

typedef struct writers {
  const sc_config *cfg;
  sc_column_writer *csv;     /* NULL when not asked for */
  sc_netcdf_writer *netcdf;  /* NULL when not asked for */
  FILE *events, *sizes;      /* breakage runs only */
  FILE *field;               /* output.field only */
  FILE *distance;            /* segregation.csv */
  int *by_size_desc;         /* species in descending size, for the segregated state */
  int *by_size;              /* species in ascending size, for sizes.csv */
} writers;

/* sizes.csv: depth-integrated volume of every class and its cumulative
 * distribution over size (thesis Fig. 5.5), at every output time. */
static int write_sizes(const writers *w, double t, const double *phi, long ncells, char *err, size_t errlen) {
  const sc_config *c = w->cfg;
  double cdf = 0;
  for (int j = 0; j < c->n; j++) {
    const int q = w->by_size[j];
    double v = 0;
    for (long i = 0; i < ncells; i++) v += phi[(size_t)i * c->n + q];
    v /= (double)ncells;
    cdf += v;
    fprintf(w->sizes, "%.17g,%s,%.17g,%.17g,%.17g\n", t, c->names[q], c->sizes[q], v, cdf);
  }
  if (fflush(w->sizes) || ferror(w->sizes)) {
    snprintf(err, errlen, "sizes.csv: write failed");
    return -1;
  }
  return 0;
}

/* The segregation distance (thesis Fig. 3.8; docs/verification.md): half the
 * L1 distance of the recorded column from the fully segregated state with
 * the same volumes, the species stacked by size, largest on top:
 *   d = 1/2 sum_nu sum_i |phi_nu,i - phi^seg_nu,i| dz, in [0, 1].
 * phi^seg is taken cell-averaged (the part of cell i that species nu's band
 * covers), so a column that is exactly the segregated state gives 0. */
static double segregation_distance(const writers *w, const double *phi) {
  const sc_config *c = w->cfg;
  const int n = c->n, nz = c->nz;
  const double dz = 1.0 / nz;
  double top = 1, d = 0;
  for (int r = 0; r < n; r++) {
    const int q = w->by_size_desc[r];
    double v = 0;
    for (int i = 0; i < nz; i++) v += phi[(size_t)i * n + q] * dz;
    const double lo = top - v; /* the band [lo, top] */
    for (int i = 0; i < nz; i++) {
      const double a = fmax(i * dz, lo), b = fmin((i + 1) * dz, top);
      const double seg = b > a ? (b - a) / dz : 0;
      d += fabs(phi[(size_t)i * n + q] - seg) * dz;
    }
    top = lo;
  }
  return d / 2;
}

/* field.csv: every cell of a 2D grid at every output */
static int write_field(const writers *w, double t, const double *field, char *err, size_t errlen) {
  const sc_config *c = w->cfg;
  const double dx = c->lx / c->nx, dz = 1.0 / c->nz;
  for (long q = 0; q < c->ncells; q++) {
    const long j = q / c->nz, i = q % c->nz;
    fprintf(w->field, "%.17g,%ld,%ld,%.17g,%.17g", t, j, i, (j + 0.5) * dx, (i + 0.5) * dz);
    for (int k = 0; k < c->n; k++) fprintf(w->field, ",%.17g", field[(size_t)q * c->n + k]);
    fputc('\n', w->field);
  }
  if (fflush(w->field) || ferror(w->field)) {
    snprintf(err, errlen, "field.csv: write failed");
    return -1;
  }
  return 0;
}

static int output_sink(void *ctx, double t, const double *phi, const double *field, char *err, size_t errlen) {
  const writers *w = ctx;
  if (w->csv && sc_column_write(w->csv, t, phi, err, errlen)) return -1;
  if (w->netcdf && sc_netcdf_write(w->netcdf, t, phi, field, err, errlen)) return -1;
  /* sizes: the whole grid's volumes */
  if (w->sizes && write_sizes(w, t, field ? field : phi, field ? w->cfg->ncells : w->cfg->nz, err, errlen)) return -1;
  if (w->field && write_field(w, t, field, err, errlen)) return -1;
  fprintf(w->distance, "%.17g,%.17g\n", t, segregation_distance(w, phi));
  if (fflush(w->distance) || ferror(w->distance)) {
    snprintf(err, errlen, "segregation.csv: write failed");
    return -1;
  }
  return 0;
}

static int event_sink(void *ctx, double t, const char *kind, int species, int cells, double volume, char *err,
                      size_t errlen) {
  const writers *w = ctx;
  fprintf(w->events, "%.17g,%s,%s,%d,%.17g\n", t, kind, w->cfg->names[species], cells, volume);
  if (fflush(w->events) || ferror(w->events)) {
    snprintf(err, errlen, "events.csv: write failed");
    return -1;
  }
  return 0;
}

static FILE *open_table(const char *dir, const char *name, const char *header, char *err, size_t errlen) {
  char path[4096];
  FILE *f = sc_path_join(path, sizeof path, dir, name) ? NULL : fopen(path, "w");
  if (!f) snprintf(err, errlen, "%s/%s: cannot write", dir, name);
  else fprintf(f, "%s\n", header);
  return f;
}

/* The resolved scene as text, for run.nc's attribute. */
static char *read_text(const char *path) {
  FILE *f = fopen(path, "rb");
  if (!f) return NULL;
  char *buf = NULL;
  size_t len = 0, cap = 0;
  for (;;) {
    if (len + 4096 + 1 > cap) {
      cap = 2 * cap + 8192;
      char *nb = realloc(buf, cap);
      if (!nb) {
        free(buf);
        fclose(f);
        return NULL;
      }
      buf = nb;
    }
    const size_t k = fread(buf + len, 1, 4096, f);
    len += k;
    if (k < 4096) break;
  }
  fclose(f);
  buf[len] = 0;
  return buf;
}

/* Every file a run writes into its directory. */
static const char *const run_files[] = {"scene.resolved.yaml", "column.csv", "run.nc", "run.nc.tmp", "summary.json",
                                        "summary.json.tmp", "segregation.csv", "field.csv", "events.csv", "sizes.csv"};

static void remove_run_files(const char *dir) {
  char path[4096];
  for (size_t k = 0; k < sizeof run_files / sizeof run_files[0]; k++)
    if (!sc_path_join(path, sizeof path, dir, run_files[k])) remove(path);
}

/* Opens every output of the run (scene.resolved.yaml written first, as
 * run.nc keeps its text). 0, or -1 with err set; what was opened is closed
 * by close_outputs either way. */
static int open_outputs(const sc_scene *scene, writers *out, char *path, size_t pathlen, char *err, size_t errlen) {
  const sc_config *c = out->cfg;
  err[0] = 0;
  if (sc_path_join(path, pathlen, c->out_dir, "scene.resolved.yaml") || sc_ynode_emit(scene->tree, path, err, errlen))
    return -1;
  out->by_size_desc = malloc((size_t)c->n * sizeof *out->by_size_desc);
  out->by_size = malloc((size_t)c->n * sizeof *out->by_size);
  if (!out->by_size_desc || !out->by_size) {
    snprintf(err, errlen, "out of memory");
    return -1;
  }
  sc_species_by_size(c, out->by_size_desc, 1);
  sc_species_by_size(c, out->by_size, 0);
  out->distance = open_table(c->out_dir, "segregation.csv", "t,segregation_distance", err, errlen);
  if (!out->distance) return -1;
  if (c->write_field) {
    /* the header: t,column,cell,x,z and every species name */
    size_t len = 32;
    for (int q = 0; q < c->n; q++) len += strlen(c->names[q]) + 1;
    char *header = malloc(len);
    if (!header) {
      snprintf(err, errlen, "out of memory");
      return -1;
    }
    size_t k = (size_t)snprintf(header, len, "t,column,cell,x,z");
    for (int q = 0; q < c->n; q++) k += (size_t)snprintf(header + k, len - k, ",%s", c->names[q]);
    out->field = open_table(c->out_dir, "field.csv", header, err, errlen);
    free(header);
    if (!out->field) return -1;
  }
  if (c->nevents || c->ntriggers || c->has_rates) {
    out->events = open_table(c->out_dir, "events.csv", "t,kind,species,cells,volume_moved", err, errlen);
    if (!out->events) return -1;
    out->sizes = open_table(c->out_dir, "sizes.csv", "t,species,size,volume,cdf", err, errlen);
    if (!out->sizes) return -1;
  }
  if (out->csv && sc_column_open(out->csv, c->out_dir, c, err, errlen)) {
    out->csv = NULL; /* nothing open to close */
    return -1;
  }
  if (out->netcdf) {
    char *text = read_text(path);
    if (!text) {
      snprintf(err, errlen, "%s: cannot read back", path);
      return -1;
    }
    const int bad = sc_netcdf_open(out->netcdf, c->out_dir, c, text, err, errlen);
    free(text);
    if (bad) return -1;
  }
  return 0;
}

/* Closes and frees what open_outputs opened. 0, or -1 with err set (the first failure). */
static int close_outputs(writers *out, char *err, size_t errlen) {
  int rc = 0;
  FILE **files[] = {&out->events, &out->sizes, &out->field, &out->distance};
  for (size_t k = 0; k < sizeof files / sizeof files[0]; k++) {
    if (*files[k] && fclose(*files[k]) && !rc) {
      snprintf(err, errlen, "an output table could not be closed");
      rc = -1;
    }
    *files[k] = NULL;
  }
  free(out->by_size_desc);
  free(out->by_size);
  out->by_size_desc = out->by_size = NULL;
  char cerr[512];
  if (out->csv && sc_column_close(out->csv, cerr, sizeof cerr) && !rc) {
    snprintf(err, errlen, "%s", cerr);
    rc = -1;
  }
  if (out->netcdf && sc_netcdf_close(out->netcdf, cerr, sizeof cerr) && !rc) {
    snprintf(err, errlen, "%s", cerr);
    rc = -1;
  }
  out->csv = NULL;
  out->netcdf = NULL;
  return rc;
}

sc_status sc_run(const sc_scene *scene, const sc_run_options *options, sc_run_report *report, char *err,
                 size_t errlen) {
  const sc_config *c = sc_scene_config(scene);
  memset(report, 0, sizeof *report);
  /* the operator and the pre-flight checks first: nothing is written for a refused scene */
  sc_setup setup;
  const sc_status pre = sc_setup_init(&setup, scene, err, errlen);
  report->heun_dt_limit = setup.heun_limit;
  if (pre) {
    sc_setup_free(&setup);
    report->status = pre;
    return pre;
  }
  if (sc_mkdir_p(c->out_dir, err, errlen)) {
    sc_setup_free(&setup);
    return SC_ERR_IO;
  }
  /* nothing of an earlier run here stays beside this one's files */
  remove_run_files(c->out_dir);
  sc_column_writer col = {0};
  sc_netcdf_writer nc = {.ncid = -1};
  writers out = {c, c->write_csv ? &col : NULL, c->write_netcdf ? &nc : NULL, NULL, NULL, NULL, NULL, NULL, NULL};
  char path[4096], terms[256] = "";
  double *drift = NULL;
  if (open_outputs(scene, &out, path, sizeof path, err, errlen) ||
      !(drift = calloc((size_t)c->n, sizeof *drift))) {
    if (!drift && !err[0]) snprintf(err, errlen, "out of memory");
    char cerr[512];
    close_outputs(&out, cerr, sizeof cerr);
    remove_run_files(c->out_dir); /* a refused setup leaves no output */
    sc_setup_free(&setup);
    report->status = SC_ERR_IO;
    return SC_ERR_IO;
  }
  sc_status st = sc_simulate_setup(&setup, options, output_sink, out.events ? event_sink : NULL, &out, report, terms,
                                   sizeof terms, drift, err, errlen);
  sc_setup_free(&setup);
  char cerr[512];
  if (close_outputs(&out, cerr, sizeof cerr) && st == SC_OK) {
    st = SC_ERR_IO;
    snprintf(err, errlen, "%s", cerr);
  }
  report->status = st;
  const sc_summary sum = {c, terms, report, drift};
  if (sc_summary_write(c->out_dir, &sum, cerr, sizeof cerr) && st == SC_OK) {
    st = SC_ERR_IO;
    snprintf(err, errlen, "%s", cerr);
  }
  report->status = st;
  free(drift);
  return st;
}
