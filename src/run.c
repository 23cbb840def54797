/* segcrush run: the simulation with its outputs written to files. The
 * output directory is created only after the scene and the pre-flight
 * checks have passed, so a bad scene leaves nothing behind. */
#include <errno.h>
#include <jansson.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "output/checkpoint.h"
#include "output/manifest.h"
#include "output/netcdf.h"
#include "output/writer.h"
#include "api.h"
#include "simulate.h"

/* outputs between two flushes at most (each is remembered for the cut-back) */
#define SC_MARKS 64

enum { T_EVENTS, T_SIZES, T_FIELD, T_DISTANCE, T_TRIGGERS, T_OBSERVABLES, T_COUNT };

typedef struct writers {
  const sc_config *cfg;
  const sc_run_options *options; /* for its stage hook (tests) */
  const char *scene_text;    /* scene.resolved.yaml as written, for the checkpoints */
  long outputs, event_rows;  /* what the tables hold beyond their headers */
  /* each table's length (list_tables' order) after each output since the
   * last flush, oldest first: marks[0] is on disk; a write failure cuts every
   * table back to the newest mark that every file holds */
  long marks[SC_MARKS][SC_CHECKPOINT_FILES];
  int nmarks;
  sc_column_writer *csv;     /* NULL when not asked for */
  sc_netcdf_writer *netcdf;  /* NULL when not asked for */
  FILE *events, *sizes;      /* breakage runs only */
  FILE *field;               /* output.field only */
  FILE *distance;            /* segregation.csv */
  FILE *triggers;            /* triggers.csv: scenes with state triggers only */
  FILE *observables;         /* observables.csv: scenes with observe: only */
  /* the observables' series (t, and nobservables values per output), for summary.json's reductions */
  double *obs_t, *obs_v;
  size_t obs_len, obs_cap;
  int *by_size_desc;         /* species in descending size, for the segregated state */
  int *by_size;              /* species in ascending size, for sizes.csv */
  char *row;                 /* one row's text (field.csv, sizes.csv, segregation.csv, events.csv) */
  /* events, sizes, field, distance, triggers (T_EVENTS...): their stdio
   * buffers (sc_table_buffer) and the bytes handed to them, their length
   * without a system call */
  char *buffers[T_COUNT];
  long length[T_COUNT];
  long trigger_rows;         /* what triggers.csv holds beyond its header */
  double last_flush;         /* when the tables were last flushed together (CLOCK_MONOTONIC, s) */
  const sc_run_tee *tee;     /* where every output and event also goes (may be NULL) */
} writers;

/* A test's hook at a step where files change (sc_run_options.stage_hook). */
static void stage(const sc_run_options *o, const char *name) {
  if (o && o->stage_hook) o->stage_hook(o->hook_data, name);
}

/* "DIR/NAME: write failed: <the cause>", saying so plainly when the disk is full */
static void write_failed(const char *dir, const char *name, char *err, size_t errlen) {
  const int e = errno;
  snprintf(err, errlen, "%s/%s: write failed: %s%s", dir, name, strerror(e),
           e == ENOSPC ? " (the disk is full; every output is cut back to its last complete output time)" : "");
}

/* n bytes of s to table k, counted */
static void put(writers *w, int k, FILE *f, const char *s, size_t n) {
  fwrite(s, 1, n, f);
  w->length[k] += (long)n;
}

/* Writes the row text from w->row to p into table k (its stream f); -1
 * with err set when f has failed (a full disk: stdio writes a full buffer
 * as it goes). */
static int put_row(writers *w, int k, FILE *f, const char *name, const char *p, char *err, size_t errlen) {
  put(w, k, f, w->row, (size_t)(p - w->row));
  if (ferror(f)) {
    write_failed(w->cfg->out_dir, name, err, errlen);
    return -1;
  }
  return 0;
}

/* sizes.csv: depth-integrated volume of every class and its cumulative
 * distribution over size (thesis Fig. 5.5), at every output time. */
static int write_sizes(writers *w, double t, const double *phi, long ncells, char *err, size_t errlen) {
  const sc_config *c = w->cfg;
  double cdf = 0;
  for (int j = 0; j < c->n; j++) {
    const int q = w->by_size[j];
    double v = 0;
    for (long i = 0; i < ncells; i++) v += phi[(size_t)i * c->n + q];
    v /= (double)ncells;
    cdf += v;
    char *p = sc_put_number(w->row, 0, t);
    *p++ = ',';
    put(w, T_SIZES, w->sizes, w->row, (size_t)(p - w->row));
    put(w, T_SIZES, w->sizes, c->names[q], strlen(c->names[q]));
    p = sc_put_number(w->row, ',', c->sizes[q]);
    p = sc_put_number(p, ',', v);
    p = sc_put_number(p, ',', cdf);
    if (c->time_scale > 0) p = sc_put_number(p, ',', t * c->time_scale);
    *p++ = '\n';
    if (put_row(w, T_SIZES, w->sizes, "sizes.csv", p, err, errlen)) return -1;
  }
  return 0;
}

/* field.csv: every cell of a 2D grid at every output */
static int write_field(writers *w, double t, const double *field, char *err, size_t errlen) {
  const sc_config *c = w->cfg;
  const double dx = c->lx / c->nx, dz = 1.0 / c->nz;
  for (long q = 0; q < c->ncells; q++) {
    const long j = q / c->nz, i = q % c->nz;
    char *p = sc_put_number(w->row, 0, t);
    p = sc_put_integer(p, ',', j);
    p = sc_put_integer(p, ',', i);
    p = sc_put_number(p, ',', (j + 0.5) * dx);
    p = sc_put_number(p, ',', (i + 0.5) * dz);
    for (int k = 0; k < c->n; k++) p = sc_put_number(p, ',', field[(size_t)q * c->n + k]);
    if (c->time_scale > 0) {
      p = sc_put_number(p, ',', t * c->time_scale);
      p = sc_put_number(p, ',', (j + 0.5) * dx * c->length_scale);
      p = sc_put_number(p, ',', (i + 0.5) * dz * c->length_scale);
    }
    *p++ = '\n';
    if (put_row(w, T_FIELD, w->field, "field.csv", p, err, errlen)) return -1;
  }
  return 0;
}

static int flush_if_due(writers *w, char *err, size_t errlen);

static int output_sink(void *ctx, double t, const double *phi, const double *field, char *err, size_t errlen) {
  writers *w = ctx;
  if (w->csv && sc_column_write(w->csv, t, phi, err, errlen)) return -1;
  if (w->netcdf && sc_netcdf_write(w->netcdf, t, phi, field, err, errlen)) return -1;
  /* sizes: the whole grid's volumes */
  if (w->sizes && write_sizes(w, t, field ? field : phi, field ? w->cfg->ncells : w->cfg->nz, err, errlen)) return -1;
  if (w->field && write_field(w, t, field, err, errlen)) return -1;
  char *p = sc_put_number(w->row, 0, t);
  p = sc_put_number(p, ',', sc_segregation_distance(w->cfg, w->by_size_desc, phi));
  if (w->cfg->time_scale > 0) p = sc_put_number(p, ',', t * w->cfg->time_scale);
  *p++ = '\n';
  if (put_row(w, T_DISTANCE, w->distance, "segregation.csv", p, err, errlen)) return -1;
  w->outputs++;
  if (flush_if_due(w, err, errlen)) return -1;
  return w->tee && w->tee->sink ? w->tee->sink(w->tee->ctx, t, phi, field, err, errlen) : 0;
}

static int event_sink(void *ctx, double t, const char *kind, int species, int cells, double volume, char *err,
                      size_t errlen) {
  writers *w = ctx;
  if (w->tee && w->tee->event_sink && w->tee->event_sink(w->tee->ctx, t, kind, species, cells, volume, err, errlen))
    return -1;
  if (!w->events) return 0;
  char *p = sc_put_number(w->row, 0, t);
  *p++ = ',';
  put(w, T_EVENTS, w->events, w->row, (size_t)(p - w->row));
  put(w, T_EVENTS, w->events, kind, strlen(kind));
  put(w, T_EVENTS, w->events, ",", 1);
  put(w, T_EVENTS, w->events, w->cfg->names[species], strlen(w->cfg->names[species]));
  p = sc_put_integer(w->row, ',', cells);
  p = sc_put_number(p, ',', volume);
  if (w->cfg->time_scale > 0) p = sc_put_number(p, ',', t * w->cfg->time_scale);
  *p++ = '\n';
  if (put_row(w, T_EVENTS, w->events, "events.csv", p, err, errlen)) return -1;
  w->event_rows++;
  return 0;
}

/* One output's observables kept for the reductions. 0, or -1 when memory runs out. */
static int keep_observables(writers *w, double t, const double *values, int n) {
  if (w->obs_len == w->obs_cap) {
    const size_t cap = 2 * w->obs_cap + 64;
    double *nt = realloc(w->obs_t, cap * sizeof *nt);
    if (nt) w->obs_t = nt;
    double *nv = nt ? realloc(w->obs_v, cap * (size_t)n * sizeof *nv) : NULL;
    if (!nv) return -1;
    w->obs_v = nv;
    w->obs_cap = cap;
  }
  w->obs_t[w->obs_len] = t;
  memcpy(w->obs_v + w->obs_len * (size_t)n, values, (size_t)n * sizeof *values);
  w->obs_len++;
  return 0;
}

/* observables.csv: t and every observable of the scene's observe: list */
static int observable_sink(void *ctx, double t, const double *values, int n, char *err, size_t errlen) {
  writers *w = ctx;
  if (!w->observables) return 0; /* not reached: the sink is set with the table */
  char *p = sc_put_number(w->row, 0, t);
  for (int k = 0; k < n; k++) p = sc_put_number(p, ',', values[k]);
  if (w->cfg->time_scale > 0) p = sc_put_number(p, ',', t * w->cfg->time_scale);
  *p++ = '\n';
  if (put_row(w, T_OBSERVABLES, w->observables, "observables.csv", p, err, errlen)) return -1;
  if (w->netcdf && sc_netcdf_write_observables(w->netcdf, values, err, errlen)) return -1;
  if (w->tee && w->tee->observable_sink && w->tee->observable_sink(w->tee->ctx, t, values, n, err, errlen)) return -1;
  if (keep_observables(w, t, values, n)) {
    snprintf(err, errlen, "out of memory keeping the observables");
    return -1;
  }
  return 0;
}

/* A resumed run's series so far: the rows of observables.csv up to the
 * checkpoint's length (bytes), read back (shortest round-trip text: the
 * same doubles). 0, or -1 with err set. */
static int load_observables(writers *w, const char *path, long bytes, char *err, size_t errlen) {
  const int n = w->cfg->nobservables;
  FILE *f = fopen(path, "rb");
  char *text = f && bytes > 0 ? malloc((size_t)bytes + 1) : NULL;
  const int ok = text && fread(text, 1, (size_t)bytes, f) == (size_t)bytes;
  if (f) fclose(f);
  if (!ok) {
    free(text);
    snprintf(err, errlen, "%s: cannot read back its first %ld bytes", path, bytes);
    return -1;
  }
  text[bytes] = 0;
  double *values = malloc((size_t)n * sizeof *values);
  int rc = values ? 0 : -1;
  for (char *line = strchr(text, '\n'); !rc && line && line[1]; line = strchr(line + 1, '\n')) {
    char *p = line + 1;
    const double t = strtod(p, &p);
    for (int k = 0; k < n && *p == ','; k++) values[k] = strtod(p + 1, &p);
    rc = keep_observables(w, t, values, n);
  }
  if (rc) snprintf(err, errlen, "out of memory reading back %s", path);
  free(values);
  free(text);
  return rc;
}

/* triggers.csv: every trigger's criterion at every output, so that a user
 * can see why it fired or did not (timeloop/events.h, sc_trigger_row) */
static int trigger_sink(void *ctx, double t, const sc_trigger_row *rows, int nrows, char *err, size_t errlen) {
  writers *w = ctx;
  const sc_config *c = w->cfg;
  for (int r = 0; r < nrows; r++) {
    const sc_trigger_row *tr = &rows[r];
    char *p = sc_put_number(w->row, 0, t);
    p = sc_put_integer(p, ',', tr->event);
    *p++ = ',';
    put(w, T_TRIGGERS, w->triggers, w->row, (size_t)(p - w->row));
    put(w, T_TRIGGERS, w->triggers, tr->kind, strlen(tr->kind));
    put(w, T_TRIGGERS, w->triggers, ",", 1);
    if (tr->species >= 0) put(w, T_TRIGGERS, w->triggers, c->names[tr->species], strlen(c->names[tr->species]));
    p = sc_put_number(w->row, ',', tr->criterion);
    if (tr->cell >= 0) {
      const long i = tr->cell % c->nz, j = tr->cell / c->nz;
      p = sc_put_integer(p, ',', i);
      p = sc_put_number(p, ',', (i + 0.5) / c->nz);
      if (c->nx > 1) {
        p = sc_put_integer(p, ',', j);
        p = sc_put_number(p, ',', (j + 0.5) * c->lx / c->nx);
      }
    } else {
      p += sprintf(p, c->nx > 1 ? ",,,," : ",,");
    }
    p = sc_put_integer(p, ',', tr->armed);
    if (c->time_scale > 0) p = sc_put_number(p, ',', t * c->time_scale);
    *p++ = '\n';
    if (put_row(w, T_TRIGGERS, w->triggers, "triggers.csv", p, err, errlen)) return -1;
    w->trigger_rows++;
  }
  return 0;
}

/* The output tables a run writes, in the order checkpoints list them, with
 * the lines each holds (header included). */
typedef struct table_ref {
  const char *name;
  FILE *f;
  long rows;
  const long *length; /* the bytes handed to f (its length once flushed) */
} table_ref;

static int list_tables(const writers *w, table_ref *t) {
  const sc_config *c = w->cfg;
  int k = 0;
  if (w->csv) t[k++] = (table_ref){"column.csv", w->csv->f, 1 + (long)c->nz * w->outputs, &w->csv->length};
  t[k++] = (table_ref){"segregation.csv", w->distance, 1 + w->outputs, &w->length[T_DISTANCE]};
  if (w->field) t[k++] = (table_ref){"field.csv", w->field, 1 + c->ncells * w->outputs, &w->length[T_FIELD]};
  if (w->events) t[k++] = (table_ref){"events.csv", w->events, 1 + w->event_rows, &w->length[T_EVENTS]};
  if (w->sizes) t[k++] = (table_ref){"sizes.csv", w->sizes, 1 + (long)c->n * w->outputs, &w->length[T_SIZES]};
  if (w->triggers) t[k++] = (table_ref){"triggers.csv", w->triggers, 1 + w->trigger_rows, &w->length[T_TRIGGERS]};
  if (w->observables) t[k++] = (table_ref){"observables.csv", w->observables, 1 + w->outputs, &w->length[T_OBSERVABLES]};
  return k;
}

/* Every table's length now, after a whole output (flushed: as the first
 * mark, everything before it being on disk). */
static void mark_output(writers *w, int flushed) {
  table_ref t[SC_CHECKPOINT_FILES];
  const int n = list_tables(w, t);
  if (flushed) w->nmarks = 0;
  else if (w->nmarks == SC_MARKS) return; /* not reached: flush_if_due flushes first */
  for (int k = 0; k < n; k++) w->marks[w->nmarks][k] = *t[k].length;
  w->nmarks++;
}

static double monotonic_seconds(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* Every table flushed, and their lengths recorded (mark_complete); -1 with
 * err set when one cannot be written. */
static int flush_tables(writers *w, char *err, size_t errlen) {
  table_ref t[SC_CHECKPOINT_FILES];
  const int n = list_tables(w, t);
  for (int k = 0; k < n; k++)
    if (fflush(t[k].f) || ferror(t[k].f)) {
      write_failed(w->cfg->out_dir, t[k].name, err, errlen);
      return -1;
    }
  w->last_flush = monotonic_seconds();
  mark_output(w, 1);
  return 0;
}

/* After an output time: all tables flushed together when one of them holds
 * SC_FLUSH_PENDING bytes, SC_FLUSH_SECONDS have passed since the last flush
 * (output/writer.h) or SC_MARKS outputs, instead of after every output. */
static int flush_if_due(writers *w, char *err, size_t errlen) {
  table_ref t[SC_CHECKPOINT_FILES];
  const int n = list_tables(w, t);
  size_t most = 0;
  for (int k = 0; k < n; k++) {
    const size_t p = sc_table_pending(t[k].f);
    if (p > most) most = p;
  }
  if (most < SC_FLUSH_PENDING && w->nmarks < SC_MARKS && monotonic_seconds() - w->last_flush < SC_FLUSH_SECONDS) {
    mark_output(w, 0);
    return 0;
  }
  return flush_tables(w, err, errlen);
}

/* After a write failure: every table closed (closing first: the stream may
 * still hold part of a row that a later flush would append) and cut back to
 * the last output that every one of them holds whole on disk (the same
 * output time in each), so none ends inside a row. */
static void cut_back(writers *w) {
  table_ref t[SC_CHECKPOINT_FILES];
  const int n = list_tables(w, t);
  FILE **files[] = {&w->events, &w->sizes, &w->field, &w->distance, &w->triggers, &w->observables};
  for (size_t k = 0; k < sizeof files / sizeof files[0]; k++)
    if (*files[k]) fclose(*files[k]), *files[k] = NULL;
  if (w->csv && w->csv->f) fclose(w->csv->f), w->csv->f = NULL;
  char path[SC_CHECKPOINT_FILES][4096];
  long have[SC_CHECKPOINT_FILES];
  for (int k = 0; k < n; k++) {
    struct stat st;
    have[k] = sc_path_join(path[k], sizeof path[k], w->cfg->out_dir, t[k].name) || stat(path[k], &st) ? -1 : (long)st.st_size;
  }
  int j = w->nmarks - 1; /* the newest mark every file reaches (marks[0] is on disk) */
  for (int k = 0; k < n && j > 0; k++)
    if (w->marks[j][k] > have[k]) j--, k = -1; /* this one falls short: try the mark before, from the first file */
  for (int k = 0; k < n && j >= 0; k++)
    if (have[k] >= 0) {
      const int rc = truncate(path[k], (off_t)w->marks[j][k]);
      (void)rc; /* nothing more to do if it cannot be cut: the message already says the write failed */
    }
}

/* A checkpoint: every output made durable first (flushed and synced), its
 * length recorded, then checkpoint.nc; so after a crash the checkpoint
 * never names rows a file does not hold. */
static int checkpoint_sink(void *ctx, sc_checkpoint *ck, char *err, size_t errlen) {
  writers *w = ctx;
  table_ref t[SC_CHECKPOINT_FILES];
  ck->nfiles = list_tables(w, t);
  for (int k = 0; k < ck->nfiles; k++) {
    const long bytes = fflush(t[k].f) ? -1 : *t[k].length;
    if (bytes < 0 || fsync(fileno(t[k].f))) {
      snprintf(err, errlen, "%s/%s: cannot make it durable for the checkpoint: %s", w->cfg->out_dir, t[k].name,
               strerror(errno));
      return -1;
    }
    snprintf(ck->file_name[k], sizeof ck->file_name[k], "%s", t[k].name);
    ck->file_rows[k] = t[k].rows;
    ck->file_bytes[k] = bytes;
  }
  mark_output(w, 1); /* all flushed: the point a later failure cuts back to */
  ck->netcdf_records = w->netcdf ? (long)w->netcdf->nrec : -1;
  ck->netcdf_crc = w->netcdf ? sc_netcdf_records_crc(w->netcdf) : 0;
  ck->netcdf_crc_known = w->netcdf != NULL;
  if (w->netcdf && sc_netcdf_sync(w->netcdf, err, errlen)) return -1;
  ck->scene_text = w->scene_text;
  return sc_checkpoint_write(w->cfg->out_dir, ck, err, errlen);
}

static FILE *open_table(const char *dir, const char *name, const char *header, char **buffer, long *length,
                        char *err, size_t errlen) {
  char path[4096];
  FILE *f = sc_path_join(path, sizeof path, dir, name) ? NULL : fopen(path, "w");
  if (!f) {
    snprintf(err, errlen, "%s/%s: cannot write", dir, name);
    return NULL;
  }
  *buffer = sc_table_buffer(f);
  *length = fprintf(f, "%s\n", header);
  return f;
}

/* The resolved scene as text, for run.nc's attribute. */
static char *read_text(const char *path) {
  char why[512];
  FILE *f = sc_fopen_regular(path, "rb", 16u << 20, "scene", why, sizeof why);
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

/* The files this run may write into its directory (those it does not
 * create are simply absent); they go into the directory's manifest, which
 * is all a later run removes (output/manifest.h). */
static int run_files(const sc_config *c, const char **names) {
  int k = 0;
  names[k++] = "scene.resolved.yaml";
  names[k++] = "scene.resolved.yaml.tmp";
  names[k++] = "summary.json";
  names[k++] = "summary.json.tmp";
  names[k++] = "segregation.csv";
  names[k++] = "checkpoint.nc";
  names[k++] = "checkpoint.nc.tmp";
  if (c->write_csv) names[k++] = "column.csv";
  if (c->write_netcdf) names[k++] = "run.nc", names[k++] = "run.nc.tmp", names[k++] = "run.nc.prev";
  if (c->write_field) names[k++] = "field.csv";
  if (c->nevents || c->ntriggers || c->has_rates) names[k++] = "events.csv", names[k++] = "sizes.csv";
  if (c->ntriggers) names[k++] = "triggers.csv";
  if (c->nobservables) names[k++] = "observables.csv";
  return k;
}

/* A scene whose input file is one this run would write over is refused at the key that names it. */
static sc_status check_inputs(const sc_scene *scene, char *err, size_t errlen) {
  const sc_config *c = sc_scene_config(scene);
  const char *names[20];
  const int n = run_files(c, names);
  static const char *const keys[2] = {"initial.field", "velocity.file"};
  for (int i = 0; i < 2; i++)
    for (int k = 0; c->input_files[i] && k < n; k++)
      if (sc_manifest_is_input(c->out_dir, names[k], &c->input_files[i], 1))
        return sc_scene_error_at(scene, keys[i], err, errlen,
                                 "%s is %s/%s, which this run writes; move it or choose another output.dir", keys[i],
                                 c->out_dir, names[k]);
  return SC_OK;
}

/* The bytes a checkpoint records for one of its files; -1 when it lists none. */
static long checkpoint_bytes(const sc_checkpoint *ck, const char *name) {
  for (int k = 0; k < ck->nfiles; k++)
    if (!strcmp(ck->file_name[k], name)) return ck->file_bytes[k];
  return -1;
}

static long checkpoint_rows(const sc_checkpoint *ck, const char *name) {
  for (int k = 0; k < ck->nfiles; k++)
    if (!strcmp(ck->file_name[k], name)) return ck->file_rows[k];
  return -1;
}

/* Table k: new with its header, or for a resumed run (ck) the earlier one
 * cut back to the checkpoint; its stdio buffer (to free after it is closed)
 * and its length into w. */
static FILE *table(writers *w, int k, const sc_checkpoint *ck, const char *name, const char *header, char *err,
                   size_t errlen) {
  const char *dir = w->cfg->out_dir;
  char **buffer = &w->buffers[k];
  w->length[k] = ck ? checkpoint_bytes(ck, name) : 0;
  if (!ck) return open_table(dir, name, header, buffer, &w->length[k], err, errlen);
  char path[4096];
  if (sc_path_join(path, sizeof path, dir, name)) {
    snprintf(err, errlen, "%s: path too long", dir);
    return NULL;
  }
  FILE *f = sc_table_reopen(path, checkpoint_bytes(ck, name), err, errlen);
  if (f) *buffer = sc_table_buffer(f);
  return f;
}

/* Opens every output of the run (scene.resolved.yaml written first, as
 * run.nc and the checkpoints keep its text); a resumed run (ck) cuts the
 * earlier run's files back to the checkpoint and appends, and carries
 * run.nc's records over from prev_nc. 0, or -1 with err set; what was
 * opened is closed by close_outputs either way. */
static int open_outputs(const sc_scene *scene, writers *out, const sc_checkpoint *ck, const char *prev_nc, char *path,
                        size_t pathlen, char *err, size_t errlen) {
  const sc_config *c = out->cfg;
  err[0] = 0;
  /* a resumed run's scene.resolved.yaml is in place already (sc_resume) */
  if (sc_path_join(path, pathlen, c->out_dir, "scene.resolved.yaml")) {
    snprintf(err, errlen, "%.*s...: path too long", sc_utf8_prefix(c->out_dir, 60), c->out_dir);
    return -1;
  }
  if (!ck && sc_ynode_emit(scene->tree, path, err, errlen)) return -1;
  char *text = read_text(path);
  if (!text) {
    snprintf(err, errlen, "%s: cannot read back", path);
    return -1;
  }
  out->scene_text = text;
  out->by_size_desc = malloc((size_t)c->n * sizeof *out->by_size_desc);
  out->by_size = malloc((size_t)c->n * sizeof *out->by_size);
  out->row = malloc((size_t)(c->n + 8) * SC_NUMBER_ROOM + 2); /* the widest: field.csv's */
  if (!out->by_size_desc || !out->by_size || !out->row) {
    snprintf(err, errlen, "out of memory");
    return -1;
  }
  sc_species_by_size(c, out->by_size_desc, 1);
  sc_species_by_size(c, out->by_size, 0);
  if (ck) {
    out->outputs = checkpoint_rows(ck, "segregation.csv") - 1;
    out->event_rows = checkpoint_rows(ck, "events.csv") - 1;
    out->trigger_rows = checkpoint_rows(ck, "triggers.csv") - 1;
  }
  /* physical scenes: time in seconds (and z, x in metres) at the end of each row */
  const int dim = c->time_scale > 0;
  out->distance = table(out, T_DISTANCE, ck, "segregation.csv",
                        dim ? "t,segregation_distance,t_s" : "t,segregation_distance", err, errlen);
  if (!out->distance) return -1;
  if (c->write_field) {
    /* the header: t,column,cell,x,z and every species name */
    size_t len = 48;
    for (int q = 0; q < c->n; q++) len += strlen(c->names[q]) + 1;
    char *header = malloc(len);
    if (!header) {
      snprintf(err, errlen, "out of memory");
      return -1;
    }
    size_t k = (size_t)snprintf(header, len, "t,column,cell,x,z");
    for (int q = 0; q < c->n; q++) k += (size_t)snprintf(header + k, len - k, ",%s", c->names[q]);
    if (dim) snprintf(header + k, len - k, ",t_s,x_m,z_m");
    out->field = table(out, T_FIELD, ck, "field.csv", header, err, errlen);
    free(header);
    if (!out->field) return -1;
  }
  if (c->nevents || c->ntriggers || c->has_rates) {
    out->events = table(out, T_EVENTS, ck, "events.csv",
                        dim ? "t,kind,species,cells,volume_moved,t_s" : "t,kind,species,cells,volume_moved", err, errlen);
    if (!out->events) return -1;
    out->sizes = table(out, T_SIZES, ck, "sizes.csv", dim ? "t,species,size,volume,cdf,t_s" : "t,species,size,volume,cdf",
                       err, errlen);
    if (!out->sizes) return -1;
  }
  if (c->ntriggers) {
    const char *header = c->nx > 1 ? "t,event,kind,species,criterion,cell,z,column,x,armed" : "t,event,kind,species,criterion,cell,z,armed";
    char full[96];
    snprintf(full, sizeof full, "%s%s", header, dim ? ",t_s" : "");
    out->triggers = table(out, T_TRIGGERS, ck, "triggers.csv", full, err, errlen);
    if (!out->triggers) return -1;
  }
  if (c->nobservables) {
    size_t len = 8;
    for (int k = 0; k < c->nobservables; k++) len += strlen(c->observables[k].name) + 1;
    char *header = malloc(len), opath[4096];
    if (!header) {
      snprintf(err, errlen, "out of memory");
      return -1;
    }
    size_t at = (size_t)snprintf(header, len, "t");
    for (int k = 0; k < c->nobservables; k++) at += (size_t)snprintf(header + at, len - at, ",%s", c->observables[k].name);
    if (dim) snprintf(header + at, len - at, ",t_s");
    if (ck && (sc_path_join(opath, sizeof opath, c->out_dir, "observables.csv") ||
               load_observables(out, opath, checkpoint_bytes(ck, "observables.csv"), err, errlen))) {
      free(header);
      return -1;
    }
    out->observables = table(out, T_OBSERVABLES, ck, "observables.csv", header, err, errlen);
    free(header);
    if (!out->observables) return -1;
  }
  if (out->csv && (ck ? sc_column_reopen(out->csv, c->out_dir, c, checkpoint_bytes(ck, "column.csv"), err, errlen)
                      : sc_column_open(out->csv, c->out_dir, c, err, errlen))) {
    char cerr[512];
    sc_column_close(out->csv, cerr, sizeof cerr); /* its memory; no file is open */
    out->csv = NULL;
    return -1;
  }
  if (out->netcdf) {
    if (sc_netcdf_open(out->netcdf, c->out_dir, c, text, err, errlen)) return -1;
    stage(out->options, "netcdf-created");
    if (ck && ck->netcdf_records > 0) {
      if (sc_netcdf_copy_records(out->netcdf, prev_nc, (size_t)ck->netcdf_records, err, errlen)) return -1;
      /* checked before the resume began; again as they were read (the file may have changed since) */
      if (ck->netcdf_crc_known && sc_netcdf_records_crc(out->netcdf) != ck->netcdf_crc) {
        snprintf(err, errlen, "%s: its first %ld records are not the ones the checkpoint was written with (their "
                 "checksum differs): they changed while the resume carried them over",
                 prev_nc, ck->netcdf_records);
        return -1;
      }
      stage(out->options, "records-copied");
      /* durable before the earlier file is removed: a kill from here on
       * finds the records in run.nc.tmp, before it in run.nc.prev */
      if (sc_netcdf_sync(out->netcdf, err, errlen)) return -1;
      if (sc_sync_path(out->netcdf->tmp, 0)) {
        snprintf(err, errlen, "%s: fsync failed: %s", out->netcdf->tmp, strerror(errno));
        return -1;
      }
      stage(out->options, "records-synced");
    }
  }
  return 0;
}

/* Closes and frees what open_outputs opened. 0, or -1 with err set (the first failure). */
static int close_outputs(writers *out, int failed_write, char *err, size_t errlen) {
  int rc = 0;
  if (failed_write) cut_back(out);
  FILE **files[] = {&out->events, &out->sizes, &out->field, &out->distance, &out->triggers, &out->observables};
  for (size_t k = 0; k < sizeof files / sizeof files[0]; k++) {
    if (*files[k] && fclose(*files[k]) && !rc) {
      snprintf(err, errlen, "an output table could not be closed");
      rc = -1;
    }
    *files[k] = NULL;
  }
  free(out->by_size_desc);
  free(out->by_size);
  free((char *)out->scene_text);
  free(out->row);
  free(out->obs_t);
  free(out->obs_v);
  out->obs_t = out->obs_v = NULL;
  out->by_size_desc = out->by_size = NULL;
  out->scene_text = out->row = NULL;
  char cerr[512];
  if (out->csv && sc_column_close(out->csv, cerr, sizeof cerr) && !rc) {
    snprintf(err, errlen, "%s", cerr);
    rc = -1;
  }
  if (out->netcdf && sc_netcdf_close(out->netcdf, !failed_write, cerr, sizeof cerr) && !rc) {
    snprintf(err, errlen, "%s", cerr);
    rc = -1;
  }
  out->csv = NULL;
  out->netcdf = NULL;
  for (int k = 0; k < T_COUNT; k++) free(out->buffers[k]), out->buffers[k] = NULL; /* their files are closed */
  return rc;
}

/* The run proper, from a prepared setup into an existing directory: the
 * outputs opened (fresh, or cut back to ck), the simulation, the outputs
 * closed and summary.json. A setup failure removes what it wrote (fresh
 * runs only: a resumed run's earlier files are never removed). */
static sc_status run_with_outputs(const sc_scene *scene, sc_setup *setup, const sc_checkpoint *ck, const char *prev_nc,
                                  const sc_run_options *options, const sc_run_tee *tee, sc_run_report *report,
                                  char *err, size_t errlen) {
  const sc_config *c = sc_scene_config(scene);
  sc_column_writer col = {0};
  sc_netcdf_writer nc = {0};
  writers out = {.cfg = c, .options = options, .csv = c->write_csv ? &col : NULL, .netcdf = c->write_netcdf ? &nc : NULL,
                 .tee = tee};
  char path[4096], terms[256] = "";
  double *drift = NULL;
  if (sc_summary_reserve(c->out_dir, err, errlen) ||
      open_outputs(scene, &out, ck, prev_nc, path, sizeof path, err, errlen) ||
      !(drift = calloc((size_t)c->n, sizeof *drift))) {
    if (!drift && !err[0]) snprintf(err, errlen, "out of memory");
    char cerr[512];
    close_outputs(&out, 0, cerr, sizeof cerr);
    if (!ck) sc_manifest_clear(c->out_dir, c->input_files, 2); /* a refused setup leaves no output */
    report->status = SC_ERR_IO;
    return SC_ERR_IO;
  }
  if (prev_nc && ck && ck->netcdf_records >= 0 && remove(prev_nc) == 0) { /* its records are carried over */
    sc_sync_path(c->out_dir, 1);
    stage(options, "prev-removed");
  }
  {
    table_ref t[SC_CHECKPOINT_FILES];
    const int n = list_tables(&out, t);
    for (int k = 0; k < n; k++) fflush(t[k].f); /* the headers: the first point a failure cuts back to */
    mark_output(&out, 1);
    out.last_flush = monotonic_seconds();
  }
  const sc_sim_io io = {.sink = output_sink,
                        .event_sink = out.events || (tee && tee->event_sink) ? event_sink : NULL,
                        .checkpoint_sink = checkpoint_sink,
                        .trigger_sink = out.triggers ? trigger_sink : NULL,
                        .observable_sink = c->nobservables ? observable_sink : NULL,
                        .ctx = &out,
                        .resume = ck};
  sc_status st = sc_simulate_setup(setup, options, &io, report, terms, sizeof terms, drift, err, errlen);
  /* the observables' series reduced for summary.json (they are gone once the outputs close) */
  const int nobs = out.observables ? c->nobservables : 0;
  sc_observable_reduction *reductions = nobs ? calloc((size_t)nobs, sizeof *reductions) : NULL;
  for (int k = 0; reductions && k < nobs; k++)
    sc_observable_reduce(out.obs_t, out.obs_v + k, out.obs_len, (size_t)nobs, &reductions[k]);
  char cerr[512];
  stage(options, "closing");
  if (close_outputs(&out, st == SC_ERR_IO, cerr, sizeof cerr) && (st == SC_OK || st == SC_INTERRUPTED)) {
    st = SC_ERR_IO;
    snprintf(err, errlen, "%s", cerr);
    snprintf(report->reason, sizeof report->reason, "%s", cerr);
  }
  stage(options, "closed");
  report->status = st;
  const sc_summary sum = {c, terms, report, drift, reductions};
  if (sc_summary_write(c->out_dir, &sum, cerr, sizeof cerr) && (st == SC_OK || st == SC_INTERRUPTED)) {
    st = SC_ERR_IO;
    snprintf(err, errlen, "%s", cerr);
  }
  report->status = st;
  free(drift);
  free(reductions);
  return st;
}

sc_status sc_run(const sc_scene *scene, const sc_run_options *options, sc_run_report *report, char *err,
                 size_t errlen) {
  return sc_run_teed(scene, options, NULL, report, err, errlen);
}

sc_status sc_run_teed(const sc_scene *scene, const sc_run_options *options, const sc_run_tee *tee,
                      sc_run_report *report, char *err, size_t errlen) {
  const sc_config *c = sc_scene_config(scene);
  memset(report, 0, sizeof *report);
  /* the operator and the pre-flight checks first: nothing is written for a refused scene */
  sc_setup setup;
  sc_status pre = sc_setup_init(&setup, scene, err, errlen);
  report->heun_dt_limit = setup.heun_limit;
  if (!pre) pre = check_inputs(scene, err, errlen);
  char danger[4200];
  /* every file's path is the directory's, a slash and a name of at most 32 (paths of 4096 bytes) */
  if (!pre && strlen(c->out_dir) > 4096 - 40)
    pre = sc_scene_error_at(scene, "output.dir", err, errlen,
                            "output.dir '%.*s...' is %zu characters long; at most %d (its files' paths must fit in 4096)",
                            sc_utf8_prefix(c->out_dir, 60), c->out_dir, strlen(c->out_dir), 4096 - 40);
  if (!pre && sc_out_dir_dangerous(c->out_dir, danger, sizeof danger))
    pre = sc_scene_error_at(scene, "output.dir", err, errlen,
                            "output.dir %s is %s: a run's files would land among yours there; give a directory of "
                            "its own (the default is out/NAME)",
                            c->out_dir, danger);
  if (pre) {
    sc_setup_free(&setup);
    report->status = pre;
    return pre;
  }
  if (sc_mkdir_p(c->out_dir, err, errlen)) {
    sc_setup_free(&setup);
    return SC_ERR_IO;
  }
  /* one writer per directory: a second one would cut the first's files */
  const int lock = sc_dir_lock(c->out_dir, err, errlen);
  if (lock < 0) {
    sc_setup_free(&setup);
    report->status = lock == -2 ? SC_ERR_SCENE : SC_ERR_IO;
    return report->status;
  }
  /* nothing of an earlier run here stays beside this one's files; nothing
   * else here is touched, and a file of the user's under one of their
   * names (one the manifest does not list) stops the run before any is written */
  const char *names[20];
  const int nnames = run_files(c, names);
  const int foreign = sc_manifest_foreign(c->out_dir, names, nnames);
  sc_status st = SC_ERR_IO;
  if (foreign >= 0) {
    st = report->status = sc_scene_error_at(scene, "output.dir", err, errlen,
                                            "%s/%s is not a file segcrush wrote (%s/segcrush.manifest does not list "
                                            "it), and this run would write over it; move it or choose another "
                                            "output.dir",
                                            c->out_dir, names[foreign], c->out_dir);
    sc_setup_free(&setup);
    sc_dir_unlock(c->out_dir, lock);
    return st;
  }
  sc_manifest_clear(c->out_dir, c->input_files, 2);
  /* plots/ itself too: a manifest that lists the run's files but nothing
   * under plots/ is of a version that drew pictures without listing them */
  const char *const pictures_dir = "plots/";
  if (sc_manifest_add(c->out_dir, names, nnames, err, errlen) || sc_manifest_add(c->out_dir, &pictures_dir, 1, err, errlen))
    report->status = SC_ERR_IO;
  else
    st = run_with_outputs(scene, &setup, NULL, NULL, options, tee, report, err, errlen);
  sc_setup_free(&setup);
  sc_dir_unlock(c->out_dir, lock);
  return st;
}

/* ---- segcrush resume ---- */

/* The keys a resume may change: none of them changes the model. */
static const char *const resume_keys[] = {"time.t_end", "time.output_dt", "output.checkpoint_every", "solver.max_steps"};

static sc_status refuse(char *err, size_t errlen, const char *fmt, ...) __attribute__((format(printf, 3, 4)));
static sc_status refuse(char *err, size_t errlen, const char *fmt, ...) {
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(err, errlen, fmt, ap);
  va_end(ap);
  return SC_ERR_SCENE;
}

/* scene.resolved.yaml for a resume: rolled forward from its .tmp (roll: an
 * earlier resume stopped before renaming it), and when the scene with the
 * resume's --set is not the checkpoint's, the checkpoint rewritten with the
 * new text first, then the text renamed into place; so the two match after
 * a kill at any point, or the .tmp matches the checkpoint (which is what
 * roll picks up). */
static sc_status resume_scene(const char *dir, const sc_scene *scene, sc_checkpoint *ck, int roll, const char *scene_path,
                              const char *scene_tmp, const sc_run_options *options, char *err, size_t errlen) {
  if (roll) {
    if (rename(scene_tmp, scene_path)) {
      snprintf(err, errlen, "%s: cannot rename to %s: %s", scene_tmp, scene_path, strerror(errno));
      return SC_ERR_IO;
    }
    sc_sync_path(dir, 1);
    stage(options, "scene-rolled-forward");
  }
  if (sc_ynode_emit(scene->tree, scene_tmp, err, errlen)) return SC_ERR_IO;
  char *text = read_text(scene_tmp);
  if (!text) {
    snprintf(err, errlen, "%s: cannot read back", scene_tmp);
    return SC_ERR_IO;
  }
  if (!strcmp(text, ck->scene_text)) {
    free(text);
    remove(scene_tmp);
    return SC_OK;
  }
  if (sc_sync_path(scene_tmp, 0)) {
    snprintf(err, errlen, "%s: fsync failed: %s", scene_tmp, strerror(errno));
    free(text);
    return SC_ERR_IO;
  }
  free((char *)ck->scene_text);
  ck->scene_text = text; /* the record's own, freed with it */
  if (sc_checkpoint_write(dir, ck, err, errlen)) return SC_ERR_IO;
  stage(options, "scene-checkpointed");
  if (rename(scene_tmp, scene_path)) {
    snprintf(err, errlen, "%s: cannot rename to %s: %s", scene_tmp, scene_path, strerror(errno));
    return SC_ERR_IO;
  }
  sc_sync_path(dir, 1);
  stage(options, "scene-renamed");
  return SC_OK;
}

/* The earlier run's run.nc to carry records over from, in the order a
 * resume looks for it: one that a resume was carrying over when it stopped
 * (run.nc.prev), one a killed run left (run.nc.tmp), a finished one
 * (run.nc); the first that holds the checkpoint's records with the
 * checksum it recorded, so that a run.nc.prev another run left, or a file
 * whose records changed since, is passed over. NULL when none does, with
 * why each was passed over in why. */
static const char *earlier_netcdf(const char *dir, const sc_config *c, const sc_checkpoint *ck, char *path, size_t len,
                                  char *why, size_t whylen) {
  static const char *const names[] = {"run.nc.prev", "run.nc.tmp", "run.nc"};
  struct stat st;
  snprintf(why, whylen, "none there");
  size_t at = 0;
  for (size_t k = 0; k < 3; k++) { /* a FIFO or a device would block NetCDF's open, and is not one */
    if (sc_path_join(path, len, dir, names[k]) || stat(path, &st) != 0 || !S_ISREG(st.st_mode)) continue;
    if (ck->netcdf_records <= 0) return path; /* nothing to carry over */
    char e[1024] = "";
    unsigned long crc = 0;
    const long have = ck->netcdf_crc_known ? 0 : sc_netcdf_records(path, e, sizeof e);
    if (ck->netcdf_crc_known && !sc_netcdf_file_records_crc(path, c, (size_t)ck->netcdf_records, &crc, e, sizeof e)) {
      if (crc == ck->netcdf_crc) return path;
      snprintf(e, sizeof e, "%s: its first %ld records are not the ones the checkpoint was written with (their "
               "checksum differs: a changed byte, or another run's file)", names[k], ck->netcdf_records);
    } else if (!ck->netcdf_crc_known && have >= ck->netcdf_records) {
      return path;
    } else if (!ck->netcdf_crc_known && have >= 0) {
      snprintf(e, sizeof e, "%s: holds %ld records", names[k], have);
    }
    if (at < whylen) at += (size_t)snprintf(why + at, whylen - at, "%s%s", at ? "; " : "", e);
  }
  return NULL;
}

/* 1 when dir's summary.json says the run completed: a checkpoint at t_end
 * without it is a run stopped between its last checkpoint and its summary,
 * which a resume finishes. */
static int summary_completed(const char *dir) {
  char path[4096];
  json_error_t je;
  json_t *j = sc_path_join(path, sizeof path, dir, "summary.json") ? NULL : json_load_file(path, 0, &je);
  const char *status = j ? json_string_value(json_object_get(j, "status")) : NULL;
  const int done = status && !strcmp(status, "completed");
  json_decref(j);
  return done;
}

/* Every check a resume makes before it touches a file. */
static sc_status check_resume(const char *dir, const sc_scene *scene, const sc_setup *setup, const sc_checkpoint *ck,
                              const char *nc_path, const char *nc_why, char *err, size_t errlen) {
  const sc_config *c = sc_scene_config(scene);
  if (ck->n != c->n || ck->ncells != c->ncells || ck->m != sc_operator_m(&setup->op))
    return refuse(err, errlen, "%s/checkpoint.nc: holds %d species x %ld cells (%d unknowns each) but the scene has %d x %ld (%d)",
                  dir, ck->n, ck->ncells, ck->m, c->n, c->ncells, sc_operator_m(&setup->op));
  int nroots = 0;
  for (int t = 0; t < c->ntriggers; t++) nroots += c->triggers[t].reversal ? 1 : c->triggers[t].nspecies;
  if (ck->nroots != nroots || ck->next_event > c->nevents)
    return refuse(err, errlen, "%s/checkpoint.nc: its breakage schedule (%d triggers, next event %d) does not fit the scene's (%d, %d events)",
                  dir, ck->nroots, ck->next_event, nroots, c->nevents);
  if (!(ck->t < c->t_end * (1 - 1e-12)) && (summary_completed(dir) || ck->t > c->t_end * (1 + 1e-12)))
    return refuse(err, errlen, "%s: the checkpoint is at t = %.17g and time.t_end is %.17g: nothing is left to run (give --set time.t_end=T with T > %.17g)",
                  dir, ck->t, c->t_end, ck->t);
  const int want_csv[] = {c->write_csv, 1, c->write_field, c->nevents || c->ntriggers || c->has_rates,
                          c->nevents || c->ntriggers || c->has_rates, c->ntriggers, c->nobservables};
  static const char *const names[] = {"column.csv", "segregation.csv", "field.csv", "events.csv", "sizes.csv", "triggers.csv",
                                      "observables.csv"};
  for (int k = 0; k < 7; k++) {
    if (!want_csv[k]) continue;
    const long bytes = checkpoint_bytes(ck, names[k]);
    char path[4096], why[4600] = "missing";
    FILE *f = sc_path_join(path, sizeof path, dir, names[k]) ? NULL : sc_fopen_regular(path, "rb", 0, "table", why, sizeof why);
    long have = -1;
    if (f && fseek(f, 0, SEEK_END) == 0) have = ftell(f);
    if (f) fclose(f);
    if (!f && access(path, F_OK) == 0) return refuse(err, errlen, "%s", why);
    if (bytes < 0 || have < bytes)
      return refuse(err, errlen, "%s/%s: %s; the checkpoint needs its first %ld bytes", dir, names[k],
                    have < 0 ? "missing" : "shorter than the checkpoint says", bytes);
  }
  if (c->write_netcdf && ck->netcdf_records > 0 && !nc_path)
    return refuse(err, errlen, "%s: no run.nc, run.nc.tmp or run.nc.prev holds the %ld records the checkpoint counts "
                  "to carry over (%s)", dir, ck->netcdf_records, nc_why);
  return SC_OK;
}

static sc_status resume_locked(const char *dir, const char *const *sets, size_t nsets, const sc_run_options *options,
                               sc_run_report *report, char *err, size_t errlen) {
  for (size_t i = 0; i < nsets; i++) {
    const char *eq = strchr(sets[i], '=');
    const size_t kl = eq ? (size_t)(eq - sets[i]) : strlen(sets[i]);
    int ok = 0;
    for (size_t k = 0; k < sizeof resume_keys / sizeof resume_keys[0]; k++)
      ok |= strlen(resume_keys[k]) == kl && !strncmp(resume_keys[k], sets[i], kl);
    if (!ok)
      return refuse(err, errlen,
                    "--set %.*s:1:1: error: %.*s cannot change on resume: the checkpoint's state belongs to the model "
                    "and outputs as they were (allowed: time.t_end, time.output_dt, output.checkpoint_every, "
                    "solver.max_steps)",
                    (int)kl, sets[i], (int)kl, sets[i]);
  }
  char path[4096], scene_path[4096];
  if (sc_path_join(path, sizeof path, dir, "checkpoint.nc") || sc_path_join(scene_path, sizeof scene_path, dir, "scene.resolved.yaml"))
    return refuse(err, errlen, "%s: path too long", dir);
  char scene_tmp[4096];
  if (sc_path_join(scene_tmp, sizeof scene_tmp, dir, "scene.resolved.yaml.tmp"))
    return refuse(err, errlen, "%s: path too long", dir);
  sc_checkpoint ck;
  if (sc_checkpoint_read(path, &ck, err, errlen)) {
    sc_checkpoint_free(&ck);
    return SC_ERR_SCENE;
  }
  /* the scene must be the one the checkpoint was written with; or, after a
   * resume with --set stopped between writing the checkpoint with its new
   * scene and renaming scene.resolved.yaml.tmp into place, the .tmp is */
  char *text = read_text(scene_path);
  int roll = 0;
  if (!text || strcmp(text, ck.scene_text)) {
    char *next = read_text(scene_tmp);
    roll = next && !strcmp(next, ck.scene_text);
    free(next);
  }
  if (!roll && (!text || sc_crc32(text, strlen(text)) != ck.scene_crc || strcmp(text, ck.scene_text))) {
    const sc_status st = refuse(err, errlen, "%s: %s the scene the checkpoint was written with; resume continues that scene only (change it with --set for the keys a resume allows)",
                                scene_path, text ? "is not" : "is missing, so it cannot be checked against");
    free(text);
    sc_checkpoint_free(&ck);
    return st;
  }
  free(text);
  /* the scene again, in this directory, with the allowed changes */
  const size_t nall = nsets + 1;
  const char **all = malloc(nall * sizeof *all);
  char *dirset = malloc(2 * strlen(dir) + 16);
  if (!all || !dirset) {
    free(all);
    free(dirset);
    sc_checkpoint_free(&ck);
    return refuse(err, errlen, "out of memory");
  }
  for (size_t i = 0; i < nsets; i++) all[i] = sets[i];
  /* a single-quoted YAML string takes any directory name (as run's --out) */
  char *p = dirset + sprintf(dirset, "output.dir='");
  for (const char *q = dir; *q; q++) {
    if (*q == '\'') *p++ = '\'';
    *p++ = *q;
  }
  strcpy(p, "'");
  all[nsets] = dirset;
  sc_scene *scene = NULL;
  sc_status st = sc_scene_load(roll ? scene_tmp : scene_path, all, nall, &scene, err, errlen);
  free(all);
  free(dirset);
  sc_setup setup = {0};
  char nc_buf[4096], nc_why[2048] = "";
  const char *nc_path = st ? NULL : earlier_netcdf(dir, sc_scene_config(scene), &ck, nc_buf, sizeof nc_buf, nc_why,
                                                   sizeof nc_why);
  if (!st) st = sc_setup_init(&setup, scene, err, errlen);
  if (!st) st = check_resume(dir, scene, &setup, &ck, nc_path, nc_why, err, errlen);
  if (st) {
    report->status = st;
    sc_setup_free(&setup);
    sc_scene_free(&scene);
    sc_checkpoint_free(&ck);
    return st;
  }
  /* from here on files change, each step such that a kill after it leaves a
   * directory the next resume continues from */
  stage(options, "begin");
  st = resume_scene(dir, scene, &ck, roll, scene_path, scene_tmp, options, err, errlen);
  /* run.nc's records move aside to be carried over */
  char prev[4096] = "";
  if (!st && sc_scene_config(scene)->write_netcdf && ck.netcdf_records >= 0 && nc_path) {
    sc_path_join(prev, sizeof prev, dir, "run.nc.prev");
    if (strcmp(nc_path, prev)) {
      if (rename(nc_path, prev)) {
        snprintf(err, errlen, "%s: cannot move aside to %s: %s", nc_path, prev, strerror(errno));
        st = SC_ERR_IO;
      } else {
        sc_sync_path(dir, 1);
        stage(options, "moved-aside");
      }
    }
  }
  if (!st) st = run_with_outputs(scene, &setup, &ck, prev[0] ? prev : NULL, options, NULL, report, err, errlen);
  report->status = st;
  sc_setup_free(&setup);
  sc_scene_free(&scene);
  sc_checkpoint_free(&ck);
  return st;
}

sc_status sc_resume(const char *dir, const char *const *sets, size_t nsets, const sc_run_options *options,
                    sc_run_report *report, char *err, size_t errlen) {
  memset(report, 0, sizeof *report);
  report->status = SC_ERR_SCENE;
  struct stat st;
  if (stat(dir, &st) != 0 || !S_ISDIR(st.st_mode)) /* nothing to lock: refused for its missing checkpoint */
    return resume_locked(dir, sets, nsets, options, report, err, errlen);
  const int lock = sc_dir_lock(dir, err, errlen);
  if (lock < 0) return report->status = lock == -2 ? SC_ERR_SCENE : SC_ERR_IO;
  const sc_status rc = resume_locked(dir, sets, nsets, options, report, err, errlen);
  sc_dir_unlock(dir, lock);
  return rc;
}
