/* segcrush_netcdf.so, run.nc: the history in CF-style NetCDF-4, written
 * to run.nc.tmp (the core renames it when the run ends). This file and
 * netcdf_checkpoint.c are the only ones that call NetCDF; the core loads
 * them through the table at the end (netcdf_module.h). */
#include <errno.h>
#include <netcdf.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <zlib.h>

#include "output/netcdf_module.h"
#include "segcrush/segcrush.h"

typedef struct nc_writer {
  int ncid, phi_var, time_var;
  int u_var, field_var; /* -1 when absent: no velocity; a column */
  int time_s_var;       /* physical scenes: time in seconds; else -1 */
  int n, nz, nx;
  int nobs;             /* observables: one variable each on the time dimension */
  int *obs_var;
  const sc_observable *obs;
  double time_scale;
  double *frame; /* n x nz x nx: phi(species, z[, x]) of one time */
  unsigned long crc; /* the records written, chained (records_chain) */
  char tmp[4096];
} nc_writer;

/* The records' checksum: a CRC-32 chained over the records in order, of
 * each the values of time, phi, time_seconds, phi_field and u (those the
 * file has) and then every observable, as stored. A checkpoint keeps the
 * chain of the records it counts, so a resume carries over only records
 * that are the ones written (not a changed byte, nor another run's). */
static unsigned long records_chain(unsigned long crc, const double *x, size_t n) {
  const unsigned char *p = (const unsigned char *)x;
  for (size_t left = n * sizeof *x; left > 0;) {
    const uInt chunk = left > (1u << 30) ? (1u << 30) : (uInt)left;
    crc = crc32(crc, p, chunk);
    p += chunk;
    left -= chunk;
  }
  return crc;
}

/* a NetCDF failure, naming the file, what was being done, and the system's
 * cause where there is one (HDF5 says only "HDF error" for a full disk) */
static int nc_failed(const nc_writer *w, int status, const char *what, char *err, size_t errlen) {
  const int e = errno;
  /* the system's cause first; NetCDF's own words (a system error it passes on, such as EACCES for a
     file it could not create on a full disk, would read as a second, wrong cause) after it */
  snprintf(err, errlen, "%s: %s failed: %s%s%s%s%s", w->tmp, what, e ? strerror(e) : nc_strerror(status),
           e && status != e ? " (" : "", e && status != e ? nc_strerror(status) : "", e && status != e ? ")" : "",
           e == ENOSPC ? " (the disk is full; run.nc keeps its temporary name)" : "");
  return -1;
}
#define NCOP(call, what)                                                     \
  do {                                                                       \
    errno = 0;                                                               \
    const int nc_status_ = (call);                                           \
    if (nc_status_ != NC_NOERR) return nc_failed(w, nc_status_, what, err, errlen); \
  } while (0)
#define NC(call) NCOP(call, "setting up run.nc")

static int put_text(int ncid, int var, const char *name, const char *value) {
  return nc_put_att_text(ncid, var, name, strlen(value), value);
}

static const char *method_name(sc_method m) {
  static const char *const names[] = {"heun", "erk", "imex", "bdf"};
  return names[m];
}

static int nc_open_run(void **nc, const char *tmp, const sc_config *c, const char *scene_text, char *err,
                       size_t errlen) {
  nc_writer *w = calloc(1, sizeof *w);
  *nc = w;
  if (!w) {
    snprintf(err, errlen, "%s: out of memory", tmp);
    return -1;
  }
  w->ncid = -1;
  w->n = c->n;
  w->nz = c->nz;
  w->nx = c->nx;
  w->time_scale = c->time_scale;
  w->u_var = w->field_var = w->time_s_var = -1;
  snprintf(w->tmp, sizeof w->tmp, "%s", tmp);
  w->frame = malloc((size_t)c->n * c->ncells * sizeof *w->frame);
  if (!w->frame) {
    snprintf(err, errlen, "%s: out of memory", tmp);
    return -1;
  }
  NC(nc_create(w->tmp, NC_CLOBBER | NC_NETCDF4, &w->ncid));
  int dt, dz, ds;
  NC(nc_def_dim(w->ncid, "time", NC_UNLIMITED, &dt));
  NC(nc_def_dim(w->ncid, "species", (size_t)c->n, &ds));
  NC(nc_def_dim(w->ncid, "z", (size_t)c->nz, &dz));
  int vz, vsize, vname;
  NC(nc_def_var(w->ncid, "time", NC_DOUBLE, 1, &dt, &w->time_var));
  NC(put_text(w->ncid, w->time_var, "long_name", "non-dimensional time"));
  NC(put_text(w->ncid, w->time_var, "units", "1"));
  NC(put_text(w->ncid, w->time_var, "axis", "T"));
  NC(nc_def_var(w->ncid, "z", NC_DOUBLE, 1, &dz, &vz));
  NC(put_text(w->ncid, vz, "long_name", "height of the cell centre above the base (non-dimensional)"));
  NC(put_text(w->ncid, vz, "units", "1"));
  NC(put_text(w->ncid, vz, "positive", "up"));
  NC(put_text(w->ncid, vz, "axis", "Z"));
  /* the species dimension's coordinate variable holds the names (xarray: .sel(species="s1")); the sizes are an
     auxiliary coordinate, named in the data variables' "coordinates" attribute (CF) */
  NC(nc_def_var(w->ncid, "species", NC_STRING, 1, &ds, &vname));
  NC(put_text(w->ncid, vname, "long_name", "species name"));
  NC(nc_def_var(w->ncid, "species_size", NC_DOUBLE, 1, &ds, &vsize));
  NC(put_text(w->ncid, vsize, "long_name", "grain diameter of the species"));
  const int dims[3] = {dt, ds, dz};
  NC(nc_def_var(w->ncid, "phi", NC_DOUBLE, 3, dims, &w->phi_var));
  NC(put_text(w->ncid, w->phi_var, "long_name", "solids volume fraction"));
  NC(put_text(w->ncid, w->phi_var, "units", "1"));
  NC(put_text(w->ncid, w->phi_var, "coordinates", "species_size"));
  if (c->nx > 1) NC(put_text(w->ncid, w->phi_var, "comment", "the recorded (central) column; phi_field holds every column"));
  int vx = -1;
  if (c->nx > 1) {
    int dx;
    NC(nc_def_dim(w->ncid, "x", (size_t)c->nx, &dx));
    NC(nc_def_var(w->ncid, "x", NC_DOUBLE, 1, &dx, &vx));
    NC(put_text(w->ncid, vx, "long_name", "horizontal position of the cell centre (non-dimensional, periodic)"));
    NC(put_text(w->ncid, vx, "units", "1"));
    NC(put_text(w->ncid, vx, "axis", "X"));
    const int fdims[4] = {dt, ds, dz, dx};
    NC(nc_def_var(w->ncid, "phi_field", NC_DOUBLE, 4, fdims, &w->field_var));
    NC(put_text(w->ncid, w->field_var, "long_name", "solids volume fraction, every cell"));
    NC(put_text(w->ncid, w->field_var, "units", "1"));
    NC(put_text(w->ncid, w->field_var, "coordinates", "species_size"));
  }
  if (c->velocity.kind != SC_VEL_NONE) {
    const int udims[2] = {dt, dz};
    NC(nc_def_var(w->ncid, "u", NC_DOUBLE, 2, udims, &w->u_var));
    NC(put_text(w->ncid, w->u_var, "long_name", "imposed shear velocity at the cell centres"));
    NC(put_text(w->ncid, w->u_var, "units", "1"));
    NC(put_text(w->ncid, w->u_var, "profile", c->velocity_profile));
  }
  int vz_m = -1, vx_m = -1;
  if (c->time_scale > 0) {
    /* a physical scene: the same axes in seconds and metres (physical.T, physical.s) */
    NC(nc_def_var(w->ncid, "time_seconds", NC_DOUBLE, 1, &dt, &w->time_s_var));
    NC(put_text(w->ncid, w->time_s_var, "long_name", "time (physical.T times the non-dimensional time)"));
    NC(put_text(w->ncid, w->time_s_var, "units", "s"));
    NC(nc_def_var(w->ncid, "z_metres", NC_DOUBLE, 1, &dz, &vz_m));
    NC(put_text(w->ncid, vz_m, "long_name", "height of the cell centre above the base (physical.s times z)"));
    NC(put_text(w->ncid, vz_m, "units", "m"));
    if (c->nx > 1) {
      int dx;
      NC(nc_inq_dimid(w->ncid, "x", &dx));
      NC(nc_def_var(w->ncid, "x_metres", NC_DOUBLE, 1, &dx, &vx_m));
      NC(put_text(w->ncid, vx_m, "long_name", "horizontal position of the cell centre (physical.s times x)"));
      NC(put_text(w->ncid, vx_m, "units", "m"));
    }
  }
  if (c->nobservables) {
    static const char *const kinds[] = {"phi", "mean", "centroid", "segregation_distance", "mass", "trigger"};
    w->obs = c->observables;
    w->obs_var = malloc((size_t)c->nobservables * sizeof *w->obs_var);
    if (!w->obs_var) {
      snprintf(err, errlen, "%s: out of memory", tmp);
      return -1;
    }
    for (int k = 0; k < c->nobservables; k++) {
      NC(nc_def_var(w->ncid, c->observables[k].name, NC_DOUBLE, 1, &dt, &w->obs_var[k]));
      NC(put_text(w->ncid, w->obs_var[k], "long_name", "observable of the scene's observe: list (observables.csv)"));
      NC(put_text(w->ncid, w->obs_var[k], "kind", kinds[c->observables[k].kind]));
      if (c->observables[k].species >= 0) NC(put_text(w->ncid, w->obs_var[k], "species", c->names[c->observables[k].species]));
      w->nobs++;
    }
  }
  NC(put_text(w->ncid, NC_GLOBAL, "Conventions", "CF-1.8"));
  NC(put_text(w->ncid, NC_GLOBAL, "title", c->name));
  NC(put_text(w->ncid, NC_GLOBAL, "source", "segcrush " SC_VERSION));
  NC(put_text(w->ncid, NC_GLOBAL, "method", method_name(c->method)));
  NC(nc_put_att_double(w->ncid, NC_GLOBAL, "C", NC_DOUBLE, 1, &c->C));
  if (c->D_text)
    NC(put_text(w->ncid, NC_GLOBAL, "D", c->D_text)); /* a law: its text, not the unused number */
  else
    NC(nc_put_att_double(w->ncid, NC_GLOBAL, "D", NC_DOUBLE, 1, &c->D));
  NC(nc_put_att_double(w->ncid, NC_GLOBAL, "P0", NC_DOUBLE, 1, &c->P0));
  NC(nc_put_att_double(w->ncid, NC_GLOBAL, "rtol", NC_DOUBLE, 1, &c->rtol));
  NC(nc_put_att_double(w->ncid, NC_GLOBAL, "atol", NC_DOUBLE, 1, &c->atol));
  if (c->method == SC_METHOD_HEUN) NC(nc_put_att_double(w->ncid, NC_GLOBAL, "dt", NC_DOUBLE, 1, &c->dt));
  NC(put_text(w->ncid, NC_GLOBAL, "scene", scene_text));
  NC(nc_enddef(w->ncid));
  const double cell = 1.0 / c->nz; /* the same expression as column.csv */
  for (int i = 0; i < c->nz; i++) w->frame[i] = (i + 0.5) * cell;
  NC(nc_put_var_double(w->ncid, vz, w->frame));
  if (vz_m >= 0) {
    for (int i = 0; i < c->nz; i++) w->frame[i] = (i + 0.5) * cell * c->length_scale; /* as column.csv's z_m */
    NC(nc_put_var_double(w->ncid, vz_m, w->frame));
  }
  if (vx >= 0) {
    for (int j = 0; j < c->nx; j++) w->frame[j] = (j + 0.5) * (c->lx / c->nx); /* as field.csv */
    NC(nc_put_var_double(w->ncid, vx, w->frame));
  }
  if (vx_m >= 0) {
    for (int j = 0; j < c->nx; j++) w->frame[j] = (j + 0.5) * (c->lx / c->nx) * c->length_scale;
    NC(nc_put_var_double(w->ncid, vx_m, w->frame));
  }
  NC(nc_put_var_double(w->ncid, vsize, c->sizes));
  NC(nc_put_var_string(w->ncid, vname, (const char **)c->names));
  return 0;
}

static int nc_write(void *nc, size_t rec, double t, const double *phi, const double *field, const double *u, char *err,
                    size_t errlen) {
  nc_writer *w = nc;
  for (int k = 0; k < w->n; k++)
    for (int i = 0; i < w->nz; i++) w->frame[(size_t)k * w->nz + i] = phi[(size_t)i * w->n + k];
  const size_t start[3] = {rec, 0, 0}, count[3] = {1, (size_t)w->n, (size_t)w->nz};
  NCOP(nc_put_vara_double(w->ncid, w->phi_var, start, count, w->frame), "writing an output of phi");
  NCOP(nc_put_vara_double(w->ncid, w->time_var, start, count, &t), "writing an output time");
  w->crc = records_chain(records_chain(w->crc, &t, 1), w->frame, (size_t)w->n * w->nz);
  if (w->time_s_var >= 0) {
    const double ts = t * w->time_scale;
    NCOP(nc_put_vara_double(w->ncid, w->time_s_var, start, count, &ts), "writing an output time");
    w->crc = records_chain(w->crc, &ts, 1);
  }
  if (w->field_var >= 0 && field) {
    /* (species, z, x) from the cell-major, column-after-column field */
    for (int k = 0; k < w->n; k++)
      for (int i = 0; i < w->nz; i++)
        for (int j = 0; j < w->nx; j++)
          w->frame[((size_t)k * w->nz + i) * w->nx + j] = field[((size_t)j * w->nz + i) * w->n + k];
    const size_t s4[4] = {rec, 0, 0, 0}, c4[4] = {1, (size_t)w->n, (size_t)w->nz, (size_t)w->nx};
    NCOP(nc_put_vara_double(w->ncid, w->field_var, s4, c4, w->frame), "writing an output of phi_field");
    w->crc = records_chain(w->crc, w->frame, (size_t)w->n * w->nz * w->nx);
  }
  if (w->u_var >= 0 && u) {
    const size_t s2[2] = {rec, 0}, c2[2] = {1, (size_t)w->nz};
    NCOP(nc_put_vara_double(w->ncid, w->u_var, s2, c2, u), "writing an output of u");
    w->crc = records_chain(w->crc, u, (size_t)w->nz);
  }
  return 0;
}

static int nc_write_observables(void *nc, size_t rec, const double *values, char *err, size_t errlen) {
  nc_writer *w = nc;
  const size_t start[1] = {rec}, count[1] = {1};
  for (int k = 0; k < w->nobs; k++) {
    NCOP(nc_put_vara_double(w->ncid, w->obs_var[k], start, count, &values[k]), "writing an observable");
    w->crc = records_chain(w->crc, &values[k], 1);
  }
  return 0;
}

static int nc_sync_run(void *nc, char *err, size_t errlen) {
  nc_writer *w = nc;
  NCOP(nc_sync(w->ncid), "syncing to disk");
  return 0;
}

static long nc_records(const char *path) {
  int ncid, dim;
  size_t len = 0;
  if (nc_open(path, NC_NOWRITE, &ncid) != NC_NOERR) return -1;
  const int bad = nc_inq_dimid(ncid, "time", &dim) != NC_NOERR || nc_inq_dimlen(ncid, dim, &len) != NC_NOERR;
  nc_close(ncid);
  return bad ? -1 : (long)len;
}

/* The record variables of a file, in the chain's order (time, phi,
 * time_seconds, phi_field, u; -1: absent), and its observables'. */
static const char *const record_names[] = {"time", "phi", "time_seconds", "phi_field", "u"};
enum { NRECORD_VARS = 5 };
typedef struct record_vars {
  int id[NRECORD_VARS];
  int *obs;
  int nobs;
} record_vars;

/* src's variables of the names the writer's present ones have (want[q] >= 0),
 * of the writer's shapes; -1 with err naming what is missing. */
static int find_record_vars(int src, const char *from, const int *want, const sc_observable *obs, int nobs,
                            record_vars *v, char *err, size_t errlen) {
  static const int ndims[NRECORD_VARS] = {1, 3, 1, 4, 2};
  for (int q = 0; q < NRECORD_VARS; q++) {
    int nd;
    v->id[q] = -1;
    if (want[q] < 0) continue;
    if (nc_inq_varid(src, record_names[q], &v->id[q]) != NC_NOERR || nc_inq_varndims(src, v->id[q], &nd) != NC_NOERR ||
        nd != ndims[q]) {
      snprintf(err, errlen, "%s: has no variable %s (of this run's shape) to carry over", from, record_names[q]);
      return -1;
    }
  }
  v->nobs = nobs;
  v->obs = calloc((size_t)nobs + 1, sizeof *v->obs);
  if (!v->obs) {
    snprintf(err, errlen, "%s: out of memory", from);
    return -1;
  }
  for (int k = 0; k < nobs; k++)
    if (nc_inq_varid(src, obs[k].name, &v->obs[k]) != NC_NOERR) {
      snprintf(err, errlen, "%s: has no variable %s to carry over", from, obs[k].name);
      return -1;
    }
  return 0;
}

/* Records [0, nrec) of src (its variables v) chained into *crc, record after
 * record, each also put into dst's variables dv when dst >= 0. frame: room
 * for n x nz x nx values. */
static int walk_records(int src, const char *from, const record_vars *v, int n, int nz, int nx, size_t nrec,
                        double *frame, int dst, const record_vars *dv, unsigned long *crc, char *err, size_t errlen) {
  /* time(time), phi(time, species, z), time_seconds(time), phi_field(time, species, z, x), u(time, z) */
  const size_t size[NRECORD_VARS] = {1, (size_t)n * nz, 1, (size_t)n * nz * nx, (size_t)nz};
  for (size_t r = 0; r < nrec; r++) {
    for (int q = 0; q < NRECORD_VARS + v->nobs; q++) {
      const int var = q < NRECORD_VARS ? v->id[q] : v->obs[q - NRECORD_VARS];
      if (var < 0) continue;
      size_t start[4] = {r, 0, 0, 0}, count[4] = {1, (size_t)n, (size_t)nz, (size_t)nx};
      if (q == 4) count[1] = (size_t)nz;
      int e = nc_get_vara_double(src, var, start, count, frame);
      if (e == NC_NOERR && dst >= 0)
        e = nc_put_vara_double(dst, q < NRECORD_VARS ? dv->id[q] : dv->obs[q - NRECORD_VARS], start, count, frame);
      if (e != NC_NOERR) {
        char name[NC_MAX_NAME + 1] = "";
        nc_inq_varname(src, var, name);
        snprintf(err, errlen, "%s: %s (%s record %zu of %s)", from, nc_strerror(e), dst >= 0 ? "carrying over" : "reading",
                 r, name);
        return -1;
      }
      *crc = records_chain(*crc, frame, q < NRECORD_VARS ? size[q] : 1);
    }
  }
  return 0;
}

static int nc_copy_records(void *nc, const char *from, size_t nrec, char *err, size_t errlen) {
  nc_writer *w = nc;
  int old;
  const int st = nc_open(from, NC_NOWRITE, &old);
  if (st != NC_NOERR) {
    snprintf(err, errlen, "%s: %s (reading the earlier run's records)", from, nc_strerror(st));
    return -1;
  }
  /* every record variable, one record at a time through the frame buffer */
  const record_vars mine = {{w->time_var, w->phi_var, w->time_s_var, w->field_var, w->u_var}, w->obs_var, w->nobs};
  record_vars theirs = {{-1, -1, -1, -1, -1}, NULL, 0};
  w->crc = 0;
  const int rc = find_record_vars(old, from, mine.id, w->obs, w->nobs, &theirs, err, errlen) ||
                 walk_records(old, from, &theirs, w->n, w->nz, w->nx, nrec, w->frame, w->ncid, &mine, &w->crc, err,
                              errlen)
                     ? -1
                     : 0;
  free(theirs.obs);
  nc_close(old);
  return rc;
}

static unsigned long nc_records_crc(void *nc) { return ((const nc_writer *)nc)->crc; }

static int nc_file_records_crc(const char *path, const sc_config *c, size_t nrec, unsigned long *crc, char *err,
                               size_t errlen) {
  int ncid, dim;
  size_t len = 0;
  int st = nc_open(path, NC_NOWRITE, &ncid);
  if (st != NC_NOERR) {
    snprintf(err, errlen, "%s: %s", path, nc_strerror(st));
    return -1;
  }
  if (nc_inq_dimid(ncid, "time", &dim) != NC_NOERR || nc_inq_dimlen(ncid, dim, &len) != NC_NOERR || len < nrec) {
    snprintf(err, errlen, "%s: holds %zu records, fewer than %zu", path, len, nrec);
    nc_close(ncid);
    return -1;
  }
  /* the variables such a run writes are those this file has */
  int want[NRECORD_VARS];
  for (int q = 0; q < NRECORD_VARS; q++) want[q] = nc_inq_varid(ncid, record_names[q], &dim) == NC_NOERR ? 0 : -1;
  record_vars v = {{-1, -1, -1, -1, -1}, NULL, 0};
  double *frame = malloc(((size_t)c->n * c->ncells + c->nz) * sizeof *frame);
  *crc = 0;
  int rc = frame ? 0 : -1;
  if (!frame) snprintf(err, errlen, "%s: out of memory", path);
  if (!rc) rc = find_record_vars(ncid, path, want, c->observables, c->nobservables, &v, err, errlen);
  if (!rc) rc = walk_records(ncid, path, &v, c->n, c->nz, c->nx, nrec, frame, -1, NULL, crc, err, errlen);
  free(v.obs);
  free(frame);
  nc_close(ncid);
  return rc;
}

static int nc_close_run(void *nc, int finish, char *err, size_t errlen) {
  nc_writer *w = nc;
  if (!w) return 0;
  free(w->frame);
  free(w->obs_var);
  w->frame = NULL;
  w->obs_var = NULL;
  if (w->ncid < 0) {
    free(w);
    return 0;
  }
  if (!finish) {
    /* a write failed (a full disk): closing would have HDF5 write its
     * metadata into no space, fail, and leave the library to crash at exit
     * (seen with Debian's HDF5 1.10). Abort instead: the file keeps its
     * temporary name and what the last sync made durable. */
    nc_abort(w->ncid);
    free(w);
    return 0;
  }
  errno = 0;
  const int st = nc_close(w->ncid);
  const int rc = st != NC_NOERR ? nc_failed(w, st, "closing", err, errlen) : 0;
  free(w);
  return rc;
}

/* the module's one exported symbol (module.h) */
__attribute__((visibility("default"))) const sc_netcdf_module sc_module_netcdf = {
    SC_MODULE_HEADER(sc_netcdf_module), nc_open_run, nc_write, nc_sync_run, nc_copy_records, nc_close_run, nc_records,
    sc_ncmod_checkpoint_write, sc_ncmod_checkpoint_read, sc_ncmod_checkpoint_seal, nc_write_observables,
    nc_records_crc, nc_file_records_crc};
