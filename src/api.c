/* The public API beyond files: scene accessors for callers that inspect
 * results, runs whose outputs go to a caller's sinks or into the library's
 * own buffers (sc_results, for bindings), and a sweep in one call. */
#include "api.h"

#include <jansson.h>
#include <math.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "auto_dt.h"
#include "output/paths.h"
#include "output/writer.h"
#include "scene/sweep.h"
#include "sweep/sweep.h"

const char *sc_version(void) { return SC_VERSION; }

const char *sc_scene_species_name(const sc_scene *scene, int k) {
  const sc_config *c = sc_scene_config(scene);
  return k >= 0 && k < c->n ? c->names[k] : NULL;
}

double sc_scene_species_size(const sc_scene *scene, int k) {
  const sc_config *c = sc_scene_config(scene);
  return k >= 0 && k < c->n ? c->sizes[k] : NAN;
}

double sc_scene_width(const sc_scene *scene) { return sc_scene_config(scene)->lx; }

int sc_scene_scales(const sc_scene *scene, double *time_scale, double *length_scale) {
  const sc_config *c = sc_scene_config(scene);
  const int physical = c->time_scale > 0;
  if (time_scale) *time_scale = physical ? c->time_scale : 0;
  if (length_scale) *length_scale = physical ? c->length_scale : 0;
  return physical;
}

sc_status sc_sweep_prepare_member(sc_scene **scene, char *err, size_t errlen) {
  double limit;
  const sc_status st = sc_scene_resolve_dt(*scene, err, errlen);
  return st ? st : sc_scene_check(*scene, &limit, err, errlen);
}

/* ---- sinks ---- */

/* whether a caller's sc_run_sinks (of its size) reaches member m */
#define SINKS_HAVE(s, m) ((s)->size >= offsetof(sc_run_sinks, m) + sizeof((s)->m) && (s)->m)

typedef struct sink_adapter {
  const sc_config *cfg;
  const sc_run_sinks *sinks;
  /* in memory: the observables' series, for the summary's reductions */
  double *obs_t, *obs_v;
  long obs_len, obs_cap;
} sink_adapter;

static int adapt_output(void *ctx, double t, const double *phi, const double *field, char *err, size_t errlen) {
  const sink_adapter *a = ctx;
  const sc_output o = {.t = t, .phi = phi, .field = field, .nz = a->cfg->nz, .nx = a->cfg->nx, .n = a->cfg->n};
  return a->sinks->output(a->sinks->data, &o, err, errlen);
}

static int adapt_event(void *ctx, double t, const char *kind, int species, int cells, double volume, char *err,
                       size_t errlen) {
  const sink_adapter *a = ctx;
  const sc_event_record e = {.t = t, .kind = kind, .species = species, .cells = cells, .volume = volume};
  return a->sinks->event(a->sinks->data, &e, err, errlen);
}

static int adapt_observables(void *ctx, double t, const double *values, int n, char *err, size_t errlen) {
  sink_adapter *a = ctx;
  return SINKS_HAVE(a->sinks, observables) ? a->sinks->observables(a->sinks->data, t, values, n, err, errlen) : 0;
}

static int grow(void **p, long *cap, long need, size_t each);

/* in memory: the observables kept for the summary, then handed on */
static int keep_series(void *ctx, double t, const double *values, int n, char *err, size_t errlen) {
  sink_adapter *a = ctx;
  long ct = a->obs_cap, cv = a->obs_cap;
  if (grow((void **)&a->obs_t, &ct, a->obs_len + 1, sizeof *a->obs_t) ||
      grow((void **)&a->obs_v, &cv, a->obs_len + 1, (size_t)n * sizeof *a->obs_v)) {
    snprintf(err, errlen, "out of memory keeping the observables at t = %.17g", t);
    return -1;
  }
  a->obs_cap = ct;
  a->obs_t[a->obs_len] = t;
  memcpy(a->obs_v + (size_t)a->obs_len * (size_t)n, values, (size_t)n * sizeof *values);
  a->obs_len++;
  return adapt_observables(ctx, t, values, n, err, errlen);
}

/* the whole of a small text file, or NULL */
static char *read_small_file(const char *path) {
  FILE *f = fopen(path, "rb");
  if (!f) return NULL;
  size_t len = 0, cap = 16384;
  char *s = malloc(cap);
  while (s) {
    len += fread(s + len, 1, cap - 1 - len, f);
    if (len < cap - 1) break;
    char *g = realloc(s, cap *= 2);
    if (!g) free(s);
    s = g;
  }
  fclose(f);
  if (s) s[len] = 0;
  return s;
}

sc_status sc_run_to(const sc_scene *scene, const sc_run_options *options, const sc_run_sinks *sinks, int write_files,
                    sc_run_report *report, char *err, size_t errlen) {
  static const sc_run_sinks none = {.size = sizeof none};
  if (!sinks) sinks = &none;
  const sc_config *c = sc_scene_config(scene);
  sink_adapter a = {c, sinks, NULL, NULL, 0, 0};
  const int have_output = SINKS_HAVE(sinks, output), have_event = SINKS_HAVE(sinks, event);
  sc_status st;
  char *summary = NULL;
  if (write_files) {
    const sc_run_tee tee = {have_output ? adapt_output : NULL, have_event ? adapt_event : NULL,
                            SINKS_HAVE(sinks, observables) ? adapt_observables : NULL, &a};
    st = sc_run_teed(scene, options, &tee, report, err, errlen);
    if (st != SC_ERR_SCENE && SINKS_HAVE(sinks, summary)) {
      char path[4096];
      if (!sc_path_join(path, sizeof path, c->out_dir, "summary.json")) summary = read_small_file(path);
    }
  } else {
    char terms[256] = "";
    double *drift = calloc((size_t)c->n, sizeof *drift);
    if (!drift) {
      memset(report, 0, sizeof *report);
      snprintf(err, errlen, "out of memory");
      snprintf(report->reason, sizeof report->reason, "out of memory");
      report->status = SC_ERR_RUN;
      return SC_ERR_RUN;
    }
    sc_setup setup;
    st = sc_setup_init(&setup, scene, err, errlen);
    if (st == SC_OK) {
      const sc_sim_io io = {.sink = have_output ? adapt_output : NULL,
                            .event_sink = have_event ? adapt_event : NULL,
                            .observable_sink = c->nobservables ? keep_series : NULL,
                            .ctx = &a};
      st = sc_simulate_setup(&setup, options, &io, report, terms, sizeof terms, drift, err, errlen);
    } else {
      memset(report, 0, sizeof *report);
      report->status = st;
      snprintf(report->reason, sizeof report->reason, "%s", err);
    }
    sc_setup_free(&setup);
    if (st != SC_ERR_SCENE && SINKS_HAVE(sinks, summary)) {
      sc_observable_reduction *red = c->nobservables ? calloc((size_t)c->nobservables, sizeof *red) : NULL;
      for (int k = 0; red && k < c->nobservables; k++)
        sc_observable_reduce(a.obs_t, a.obs_v + k, (size_t)a.obs_len, (size_t)c->nobservables, &red[k]);
      const sc_summary sum = {c, terms, report, drift, red};
      json_t *root = sc_summary_json(NULL, &sum);
      summary = json_dumps(root, JSON_COMPACT | JSON_REAL_PRECISION(17));
      json_decref(root);
      free(red);
    }
    free(drift);
    free(a.obs_t);
    free(a.obs_v);
  }
  if (summary) sinks->summary(sinks->data, summary);
  free(summary);
  return st;
}

/* ---- results kept by the library ---- */

typedef struct stored_event {
  sc_event_record e;
  char kind[32];
} stored_event;

struct sc_results {
  long outputs, cap;
  size_t frame, field_frame; /* doubles per output of phi and of the field (0: a single column) */
  double *times, *phi, *field;
  long events, event_cap;
  stored_event *event;
  char *summary;
  int nobs;      /* observables per output */
  double *obs;   /* outputs x nobs */
  long obs_rows, obs_cap;
};

static int grow(void **p, long *cap, long need, size_t each) {
  if (need <= *cap) return 0;
  long c = *cap ? *cap : 16;
  while (c < need) c *= 2;
  void *q = realloc(*p, (size_t)c * each);
  if (!q) return -1;
  *p = q;
  *cap = c;
  return 0;
}

static int keep_output(void *data, const sc_output *o, char *err, size_t errlen) {
  sc_results *r = data;
  long cap = r->cap;
  const long k = r->outputs;
  /* times, phi and field grow together, by the same capacity */
  if (k + 1 > cap) {
    long ct = cap, cp = cap, cf = cap;
    if (grow((void **)&r->times, &ct, k + 1, sizeof *r->times) ||
        grow((void **)&r->phi, &cp, k + 1, r->frame * sizeof *r->phi) ||
        (r->field_frame && grow((void **)&r->field, &cf, k + 1, r->field_frame * sizeof *r->field))) {
      snprintf(err, errlen, "out of memory keeping output %ld (t = %.17g)", k, o->t);
      return -1;
    }
    r->cap = ct;
  }
  r->times[k] = o->t;
  memcpy(r->phi + (size_t)k * r->frame, o->phi, r->frame * sizeof *r->phi);
  if (r->field_frame && o->field) memcpy(r->field + (size_t)k * r->field_frame, o->field, r->field_frame * sizeof *r->field);
  r->outputs = k + 1;
  return 0;
}

static int keep_event(void *data, const sc_event_record *e, char *err, size_t errlen) {
  sc_results *r = data;
  if (grow((void **)&r->event, &r->event_cap, r->events + 1, sizeof *r->event)) {
    snprintf(err, errlen, "out of memory keeping event %ld (t = %.17g)", r->events, e->t);
    return -1;
  }
  stored_event *s = &r->event[r->events++];
  s->e = *e;
  snprintf(s->kind, sizeof s->kind, "%s", e->kind ? e->kind : "");
  s->e.kind = s->kind;
  return 0;
}

static int keep_observables(void *data, double t, const double *values, int n, char *err, size_t errlen) {
  sc_results *r = data;
  if (grow((void **)&r->obs, &r->obs_cap, r->obs_rows + 1, (size_t)n * sizeof *r->obs)) {
    snprintf(err, errlen, "out of memory keeping the observables at t = %.17g", t);
    return -1;
  }
  memcpy(r->obs + (size_t)r->obs_rows * (size_t)n, values, (size_t)n * sizeof *values);
  r->obs_rows++;
  return 0;
}

static void keep_summary(void *data, const char *json) {
  sc_results *r = data;
  free(r->summary);
  r->summary = strdup(json);
}

sc_status sc_run_collect(const sc_scene *scene, const sc_run_options *options, int write_files, sc_results **results,
                         sc_run_report *report, char *err, size_t errlen) {
  const sc_config *c = sc_scene_config(scene);
  *results = NULL;
  sc_results *r = calloc(1, sizeof *r);
  if (!r) {
    memset(report, 0, sizeof *report);
    snprintf(err, errlen, "out of memory");
    report->status = SC_ERR_RUN;
    return SC_ERR_RUN;
  }
  r->frame = (size_t)c->nz * (size_t)c->n;
  r->field_frame = c->nx > 1 ? (size_t)c->ncells * (size_t)c->n : 0;
  r->nobs = c->nobservables;
  const sc_run_sinks sinks = {sizeof sinks, r, keep_output, keep_event, keep_summary, keep_observables};
  const sc_status st = sc_run_to(scene, options, &sinks, write_files, report, err, errlen);
  if (st == SC_ERR_SCENE) sc_results_free(&r);
  *results = r;
  return st;
}

long sc_results_outputs(const sc_results *r) { return r->outputs; }
const double *sc_results_times(const sc_results *r) { return r->times; }
const double *sc_results_phi(const sc_results *r) { return r->phi; }
const double *sc_results_field(const sc_results *r) { return r->field_frame ? r->field : NULL; }
long sc_results_events(const sc_results *r) { return r->events; }
const char *sc_results_summary(const sc_results *r) { return r->summary ? r->summary : ""; }
const double *sc_results_observables(const sc_results *r) { return r->nobs ? r->obs : NULL; }

int sc_scene_observables(const sc_scene *scene) { return sc_scene_config(scene)->nobservables; }
const char *sc_scene_observable_name(const sc_scene *scene, int k) {
  const sc_config *c = sc_scene_config(scene);
  return k >= 0 && k < c->nobservables ? c->observables[k].name : NULL;
}

int sc_results_event(const sc_results *r, long i, sc_event_record *event) {
  if (i < 0 || i >= r->events) return -1;
  *event = r->event[i].e;
  return 0;
}

void sc_results_free(sc_results **results) {
  sc_results *r = *results;
  if (!r) return;
  free(r->times);
  free(r->phi);
  free(r->field);
  free(r->event);
  free(r->summary);
  free(r->obs);
  free(r);
  *results = NULL;
}

/* ---- sweeps ---- */

int sc_sweep_run(const char *path, const char *const *sets, size_t nsets, const char *out_dir, int jobs, int quiet,
                 const volatile sig_atomic_t *stop, char *dir, size_t dirlen, char *err, size_t errlen) {
  if (jobs < 1 || jobs > 1024) {
    snprintf(err, errlen, "jobs takes a whole number from 1 to 1024 (got %d)", jobs);
    return 2;
  }
  sc_sweep *sw = NULL;
  if (sc_sweep_load(path, sets, nsets, out_dir, sc_sweep_prepare_member, &sw, err, errlen)) return 2;
  if (dir && dirlen) snprintf(dir, dirlen, "%s", sw->out_dir);
  const sc_sweep_options o = {.jobs = jobs, .quiet = quiet, .mpi_size = 1, .sets = sets, .nsets = nsets, .stop = stop};
  err[0] = 0;
  const int rc = sc_sweep_execute(sw, &o, err, errlen);
  sc_sweep_free(&sw);
  return rc;
}
