/* segcrush_netcdf.so, checkpoint.nc as NetCDF-4 (docs/checkpoint.md lists
 * every variable and attribute). One CRC-32 over every dimension, variable
 * and attribute (checkpoint_crc32) is verified before anything in the file
 * is used, and every variable is read into room sized from its own shape
 * and checked against the dimensions it must have. The state is also stored
 * with HDF5's Fletcher-32 filter and with its own CRC-32 beside it (checked
 * by the core, checkpoint.c, which also syncs and renames the file). */
#include <errno.h>
#include <netcdf.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <zlib.h>

#include "output/netcdf_module.h"
#include "segcrush/segcrush.h"

#define FORMAT_NAME "segcrush checkpoint"
#define FORMAT_VERSION 2 /* 1: before checkpoint_crc32 */
#define CONTENT_CRC "checkpoint_crc32"
/* no variable or attribute of a checkpoint is larger (a 10-species state of
 * 13 million cells); a file that says otherwise is refused before reading */
#define MAX_BYTES ((size_t)1 << 30)

/* ---- the CRC-32 over the file's contents ----
 * Fed, in the file's own order: each dimension's name and length; each
 * global attribute (but checkpoint_crc32) and each variable with its type,
 * dimensions, attributes and values. Strings with their NUL, numbers as
 * 8-byte little- or big-endian as the machine has them (a checkpoint is
 * verified where it is resumed, by the same build). */
typedef struct digest {
  int ncid;
  uLong crc;
  int status; /* the first NetCDF error, or NC_ENOMEM, NC_EMAXDIMS for "too large" */
} digest;

static void feed(digest *d, const void *p, size_t n) {
  const unsigned char *b = p;
  while (n > 0) {
    const uInt k = n > (1u << 30) ? (1u << 30) : (uInt)n;
    d->crc = crc32(d->crc, b, k);
    b += k;
    n -= k;
  }
}
static void feed_size(digest *d, size_t v) {
  const uint64_t x = v;
  feed(d, &x, sizeof x);
}
static void feed_text(digest *d, const char *s) { feed(d, s, strlen(s) + 1); }
static int failed(digest *d, int st) {
  if (st != NC_NOERR && d->status == NC_NOERR) d->status = st;
  return st != NC_NOERR;
}

/* len values of type (strings: pointers) into fresh room; NULL when too large */
static void *room(digest *d, nc_type type, size_t len, size_t *size) {
  size_t one = 0;
  if (type < NC_BYTE || type > NC_STRING) { /* the atomic types only: no user types here */
    failed(d, NC_EBADTYPE);
    return NULL;
  }
  if (failed(d, nc_inq_type(d->ncid, type, NULL, &one))) return NULL;
  if (one == 0 || (len && one > MAX_BYTES / len)) {
    failed(d, NC_EMAXDIMS);
    return NULL;
  }
  *size = one * len;
  void *p = malloc(*size + 1);
  if (!p) failed(d, NC_ENOMEM);
  return p;
}

static void feed_values(digest *d, nc_type type, size_t len, void *values, size_t size) {
  if (type == NC_STRING) {
    char **v = values;
    for (size_t k = 0; k < len; k++) feed_text(d, v[k] ? v[k] : "");
    nc_free_string(len, v);
  } else {
    feed(d, values, size);
  }
}

static void feed_atts(digest *d, int ncid, int var, int natts) {
  for (int a = 0; a < natts && d->status == NC_NOERR; a++) {
    char name[NC_MAX_NAME + 1];
    nc_type type;
    size_t len, size;
    if (failed(d, nc_inq_attname(ncid, var, a, name)) || failed(d, nc_inq_att(ncid, var, name, &type, &len))) return;
    if (var == NC_GLOBAL && !strcmp(name, CONTENT_CRC)) continue;
    feed_text(d, name);
    feed_size(d, (size_t)type);
    feed_size(d, len);
    void *v = room(d, type, len, &size);
    if (!v) return;
    if (!failed(d, nc_get_att(ncid, var, name, v))) feed_values(d, type, len, v, size);
    free(v);
  }
}

static uLong content_crc(int ncid, int *status) {
  digest d = {ncid, crc32(0L, Z_NULL, 0), NC_NOERR};
  int ndims, nvars, natts, unlim;
  int dimids[NC_MAX_DIMS];
  if (failed(&d, nc_inq(ncid, &ndims, &nvars, &natts, &unlim))) goto done;
  if (ndims > NC_MAX_DIMS) {
    failed(&d, NC_EMAXDIMS);
    goto done;
  }
  if (failed(&d, nc_inq_dimids(ncid, &ndims, dimids, 0))) goto done;
  for (int k = 0; k < ndims; k++) {
    char name[NC_MAX_NAME + 1];
    size_t len;
    if (failed(&d, nc_inq_dim(ncid, dimids[k], name, &len))) goto done;
    feed_text(&d, name);
    feed_size(&d, len);
  }
  feed_atts(&d, ncid, NC_GLOBAL, natts);
  for (int v = 0; v < nvars && d.status == NC_NOERR; v++) {
    char name[NC_MAX_NAME + 1];
    nc_type type;
    int nd, vd[NC_MAX_VAR_DIMS], na;
    if (failed(&d, nc_inq_varndims(ncid, v, &nd))) break;
    if (nd > NC_MAX_VAR_DIMS) {
      failed(&d, NC_EMAXDIMS);
      break;
    }
    if (failed(&d, nc_inq_var(ncid, v, name, &type, &nd, vd, &na))) break;
    feed_text(&d, name);
    feed_size(&d, (size_t)type);
    size_t count = 1;
    for (int k = 0; k < nd; k++) {
      size_t len;
      if (failed(&d, nc_inq_dimlen(ncid, vd[k], &len))) goto done;
      feed_size(&d, (size_t)vd[k]);
      count = len && count > MAX_BYTES / len ? MAX_BYTES + 1 : count * len;
    }
    feed_atts(&d, ncid, v, na);
    size_t size;
    void *values = d.status == NC_NOERR ? room(&d, type, count, &size) : NULL;
    if (!values) break;
    if (!failed(&d, count ? nc_get_var(ncid, v, values) : NC_NOERR)) feed_values(&d, type, count, values, size);
    free(values);
  }
done:
  *status = d.status;
  return d.crc;
}

/* NetCDF's message, and the system's cause where there is one (HDF5 says
 * only "HDF error" for a full disk) */
static void write_failed(const char *tmp, int status, int e, char *err, size_t errlen) {
  snprintf(err, errlen, "%s: writing the checkpoint failed: %s%s%s%s%s", tmp, e ? strerror(e) : nc_strerror(status),
           e ? " (" : "", e ? nc_strerror(status) : "", e ? ")" : "",
           e == ENOSPC ? "; the disk is full, and the previous checkpoint is kept" : "");
}
#define NCW(call)                                       \
  do {                                                  \
    errno = 0;                                          \
    const int nc_status_ = (call);                      \
    if (nc_status_ != NC_NOERR) {                       \
      write_failed(tmp, nc_status_, errno, err, errlen); \
      goto fail;                                        \
    }                                                   \
  } while (0)

static int put_long(int ncid, const char *name, long v) {
  const long long x = v;
  return nc_put_att_longlong(ncid, NC_GLOBAL, name, NC_INT64, 1, &x);
}
static int put_double(int ncid, const char *name, double v) {
  return nc_put_att_double(ncid, NC_GLOBAL, name, NC_DOUBLE, 1, &v);
}
static int put_text(int ncid, int var, const char *name, const char *value) {
  return nc_put_att_text(ncid, var, name, strlen(value), value);
}

int sc_ncmod_checkpoint_write(const char *tmp, const sc_checkpoint *ck, char *err, size_t errlen) {
  int ncid = -1;
  NCW(nc_create(tmp, NC_CLOBBER | NC_NETCDF4, &ncid));
  int dcell, dcomp, dsp, vstate, vmass, droot = -1, varmed = -1, vgprev = -1, dfile = -1, vfname = -1, vfrows = -1,
                                        vfbytes = -1;
  NCW(nc_def_dim(ncid, "cell", (size_t)ck->ncells, &dcell));
  NCW(nc_def_dim(ncid, "component", (size_t)ck->m, &dcomp));
  NCW(nc_def_dim(ncid, "species", (size_t)ck->n, &dsp));
  const int sdims[2] = {dcell, dcomp};
  NCW(nc_def_var(ncid, "state", NC_DOUBLE, 2, sdims, &vstate));
  NCW(nc_def_var_fletcher32(ncid, vstate, NC_FLETCHER32));
  NCW(put_text(ncid, vstate, "long_name", "the evolved unknowns of every cell (cells column after column, base first)"));
  NCW(put_text(ncid, vstate, "comment", "thesis pressure form: the first n - 1 species (the last is 1 - sum); else all n"));
  NCW(nc_def_var(ncid, "mass0", NC_DOUBLE, 1, &dsp, &vmass));
  NCW(put_text(ncid, vmass, "long_name", "initial mean volume fraction of each species (for the mass drift)"));
  if (ck->nroots > 0) {
    NCW(nc_def_dim(ncid, "root", (size_t)ck->nroots, &droot));
    NCW(nc_def_var(ncid, "trigger_armed", NC_INT, 1, &droot, &varmed));
    NCW(put_text(ncid, varmed, "long_name", "state trigger armed (1) or waiting to fall below its criterion (0)"));
    NCW(nc_def_var(ncid, "trigger_last", NC_DOUBLE, 1, &droot, &vgprev));
    NCW(put_text(ncid, vgprev, "long_name", "each trigger criterion's value at the last step"));
  }
  if (ck->nfiles > 0) {
    NCW(nc_def_dim(ncid, "file", (size_t)ck->nfiles, &dfile));
    NCW(nc_def_var(ncid, "file_name", NC_STRING, 1, &dfile, &vfname));
    NCW(nc_def_var(ncid, "file_rows", NC_INT64, 1, &dfile, &vfrows));
    NCW(put_text(ncid, vfrows, "long_name", "lines the output file holds at the checkpoint, header included"));
    NCW(nc_def_var(ncid, "file_bytes", NC_INT64, 1, &dfile, &vfbytes));
    NCW(put_text(ncid, vfbytes, "long_name", "bytes the output file holds at the checkpoint"));
  }
  NCW(put_text(ncid, NC_GLOBAL, "format", FORMAT_NAME));
  NCW(put_long(ncid, "format_version", FORMAT_VERSION));
  NCW(put_text(ncid, NC_GLOBAL, "source", "segcrush " SC_VERSION));
  NCW(put_double(ncid, "t", ck->t));
  NCW(put_double(ncid, "output_dt", ck->output_dt));
  NCW(put_double(ncid, "output_t_base", ck->t_base));
  NCW(put_long(ncid, "output_k_base", ck->k_base));
  NCW(put_long(ncid, "output_next_k", ck->next_k));
  NCW(put_long(ncid, "next_event", ck->next_event));
  NCW(put_text(ncid, NC_GLOBAL, "method", ck->method));
  NCW(put_double(ncid, "dt", ck->dt));
  NCW(put_double(ncid, "rtol", ck->rtol));
  NCW(put_double(ncid, "atol", ck->atol));
  NCW(put_long(ncid, "steps", ck->steps));
  NCW(put_long(ncid, "error_test_fails", ck->error_test_fails));
  NCW(put_long(ncid, "conv_fails", ck->conv_fails));
  NCW(put_long(ncid, "rhs_explicit", ck->rhs_explicit));
  NCW(put_long(ncid, "rhs_implicit", ck->rhs_implicit));
  NCW(put_long(ncid, "newton_iters", ck->newton_iters));
  NCW(put_long(ncid, "lin_setups", ck->lin_setups));
  NCW(put_long(ncid, "jac_evals", ck->jac_evals));
  NCW(put_long(ncid, "klu_factorizations", ck->klu_factorizations));
  NCW(put_double(ncid, "last_step", ck->last_step));
  NCW(put_long(ncid, "events", ck->events));
  NCW(put_double(ncid, "volume_moved", ck->volume_moved));
  NCW(put_double(ncid, "max_sum_error", ck->max_sum_error));
  NCW(put_double(ncid, "wall_seconds", ck->wall_seconds));
  NCW(put_long(ncid, "checkpoints", ck->checkpoints));
  NCW(put_long(ncid, "signal", ck->signal));
  NCW(put_long(ncid, "netcdf_records", ck->netcdf_records));
  if (ck->netcdf_crc_known) NCW(put_long(ncid, "netcdf_records_crc32", (long)ck->netcdf_crc));
  NCW(put_long(ncid, "state_crc32", (long)ck->state_crc));
  NCW(put_long(ncid, "scene_crc32", (long)ck->scene_crc));
  NCW(put_text(ncid, NC_GLOBAL, "scene", ck->scene_text));
  NCW(nc_enddef(ncid));
  NCW(nc_put_var_double(ncid, vstate, ck->y));
  NCW(nc_put_var_double(ncid, vmass, ck->mass0));
  if (ck->nroots > 0) {
    NCW(nc_put_var_int(ncid, varmed, ck->armed));
    NCW(nc_put_var_double(ncid, vgprev, ck->gprev));
  }
  for (int f = 0; f < ck->nfiles; f++) {
    const size_t at = (size_t)f;
    const char *name = ck->file_name[f];
    const long long rows = ck->file_rows[f], bytes = ck->file_bytes[f];
    NCW(nc_put_var1_string(ncid, vfname, &at, &name));
    NCW(nc_put_var1_longlong(ncid, vfrows, &at, &rows));
    NCW(nc_put_var1_longlong(ncid, vfbytes, &at, &bytes));
  }
  {
    int st;
    const uLong crc = content_crc(ncid, &st);
    NCW(st);
    NCW(put_long(ncid, CONTENT_CRC, (long)crc));
  }
  {
    errno = 0;
    const int st = nc_close(ncid);
    ncid = -1;
    if (st != NC_NOERR) {
      write_failed(tmp, st, errno, err, errlen);
      goto fail;
    }
  }
  return 0;
fail:
  if (ncid >= 0) nc_close(ncid);
  return -1;
}

#define NCR(call, what)                                                                            \
  do {                                                                                             \
    const int nc_status_ = (call);                                                                 \
    if (nc_status_ != NC_NOERR) {                                                                  \
      snprintf(err, errlen, "%s: not a readable segcrush checkpoint (%s: %s)", path, what,         \
               nc_strerror(nc_status_));                                                           \
      goto fail;                                                                                   \
    }                                                                                              \
  } while (0)

/* a global attribute holding one number (of any numeric type) */
static int scalar_att(int ncid, const char *name) {
  nc_type type;
  size_t len;
  const int st = nc_inq_att(ncid, NC_GLOBAL, name, &type, &len);
  return st != NC_NOERR ? st : len != 1 || type == NC_CHAR || type == NC_STRING ? NC_EBADTYPE : NC_NOERR;
}
static int get_long(int ncid, const char *name, long *v) {
  long long x = 0;
  int st = scalar_att(ncid, name);
  if (st == NC_NOERR) st = nc_get_att_longlong(ncid, NC_GLOBAL, name, &x);
  *v = (long)x;
  return st;
}
static int get_double(int ncid, const char *name, double *v) {
  const int st = scalar_att(ncid, name);
  return st != NC_NOERR ? st : nc_get_att_double(ncid, NC_GLOBAL, name, v);
}

/* A text attribute as a fresh NUL-terminated string, or NULL. */
static char *get_text(int ncid, const char *name) {
  size_t len = 0;
  nc_type type;
  if (nc_inq_att(ncid, NC_GLOBAL, name, &type, &len) != NC_NOERR || type != NC_CHAR || len > MAX_BYTES) return NULL;
  char *s = malloc(len + 1);
  if (!s) return NULL;
  if (nc_get_att_text(ncid, NC_GLOBAL, name, s) != NC_NOERR) {
    free(s);
    return NULL;
  }
  s[len] = 0;
  return s;
}

static int dim_len(int ncid, const char *name, size_t *len) {
  int d;
  const int st = nc_inq_dimid(ncid, name, &d);
  return st != NC_NOERR ? st : nc_inq_dimlen(ncid, d, len);
}

/* The variable name, if its shape is exactly the dimensions dims (names, n
 * of them); its id. NC_EBADDIM when it has another shape. */
static int shaped_var(int ncid, const char *name, const char *const *dims, int n, int *v) {
  int st = nc_inq_varid(ncid, name, v), nd;
  if (st == NC_NOERR) st = nc_inq_varndims(ncid, *v, &nd);
  if (st != NC_NOERR) return st;
  int vd[NC_MAX_VAR_DIMS];
  if (nd != n || nc_inq_vardimid(ncid, *v, vd) != NC_NOERR) return NC_EBADDIM;
  for (int k = 0; k < n; k++) {
    int want;
    if (nc_inq_dimid(ncid, dims[k], &want) != NC_NOERR || vd[k] != want) return NC_EBADDIM;
  }
  return NC_NOERR;
}

int sc_ncmod_checkpoint_read(const char *path, sc_checkpoint *ck, char *err, size_t errlen) {
  int ncid = -1, v;
  NCR(nc_open(path, NC_NOWRITE, &ncid), "open");
  char *format = get_text(ncid, "format");
  const int ours = format && !strcmp(format, FORMAT_NAME);
  free(format);
  long version = 0;
  if (!ours || get_long(ncid, "format_version", &version) || version != FORMAT_VERSION) {
    snprintf(err, errlen, "%s: not a segcrush checkpoint of format version %d%s", path, FORMAT_VERSION,
             ours && version == 1 ? " (version 1 carries no checksum over its contents, so it cannot be verified: "
                                    "run the scene again)"
                                  : "");
    goto fail;
  }
  /* everything in the file checked before any of it is used */
  {
    long stored = 0;
    int st;
    const uLong crc = content_crc(ncid, &st);
    if (st != NC_NOERR) {
      snprintf(err, errlen, "%s: not a readable segcrush checkpoint (reading it whole: %s); the checkpoint is corrupt", path,
               st == NC_EMAXDIMS ? "a variable or attribute is larger than a checkpoint's can be" : nc_strerror(st));
      goto fail;
    }
    if (get_long(ncid, CONTENT_CRC, &stored) || (unsigned long)stored != (unsigned long)crc) {
      snprintf(err, errlen, "%s: the CRC-32 over its contents does not match the one stored with it (%s); the checkpoint is corrupt",
               path, CONTENT_CRC);
      goto fail;
    }
  }
  size_t ncells, m, n, nroots = 0, nfiles = 0;
  NCR(dim_len(ncid, "cell", &ncells), "dimension cell");
  NCR(dim_len(ncid, "component", &m), "dimension component");
  NCR(dim_len(ncid, "species", &n), "dimension species");
  dim_len(ncid, "root", &nroots);
  dim_len(ncid, "file", &nfiles);
  if (nfiles > SC_CHECKPOINT_FILES) {
    snprintf(err, errlen, "%s: %zu output files listed; at most %d", path, nfiles, SC_CHECKPOINT_FILES);
    goto fail;
  }
  if (ncells == 0 || m == 0 || m > n || n > 100000 || nroots > 100000 || ncells > MAX_BYTES / sizeof(double) / m) {
    snprintf(err, errlen, "%s: not a segcrush checkpoint (%zu cells x %zu unknowns, %zu species, %zu triggers)", path,
             ncells, m, n, nroots);
    goto fail;
  }
  static const char *const state_dims[] = {"cell", "component"}, *const sp_dims[] = {"species"},
                           *const root_dims[] = {"root"}, *const file_dims[] = {"file"};
  ck->ncells = (long)ncells, ck->m = (int)m, ck->n = (int)n, ck->nroots = (int)nroots, ck->nfiles = (int)nfiles;
  ck->y = malloc(ncells * m * sizeof *ck->y);
  ck->mass0 = malloc(n * sizeof *ck->mass0);
  ck->armed = malloc((nroots + 1) * sizeof *ck->armed);
  ck->gprev = malloc((nroots + 1) * sizeof *ck->gprev);
  if (!ck->y || !ck->mass0 || !ck->armed || !ck->gprev) {
    snprintf(err, errlen, "%s: out of memory reading the checkpoint", path);
    goto fail;
  }
  /* each read into room its variable's shape fills exactly */
  NCR(shaped_var(ncid, "state", state_dims, 2, &v), "variable state(cell, component)");
  NCR(nc_get_var_double(ncid, v, ck->y), "reading the state (a checksum failure means the file is corrupt)");
  NCR(shaped_var(ncid, "mass0", sp_dims, 1, &v), "variable mass0(species)");
  NCR(nc_get_var_double(ncid, v, ck->mass0), "reading mass0");
  if (nroots) {
    NCR(shaped_var(ncid, "trigger_armed", root_dims, 1, &v), "variable trigger_armed(root)");
    NCR(nc_get_var_int(ncid, v, ck->armed), "reading trigger_armed");
    NCR(shaped_var(ncid, "trigger_last", root_dims, 1, &v), "variable trigger_last(root)");
    NCR(nc_get_var_double(ncid, v, ck->gprev), "reading trigger_last");
  }
  if (nfiles) {
    int vn, vr, vb;
    nc_type tn;
    NCR(shaped_var(ncid, "file_name", file_dims, 1, &vn), "variable file_name(file)");
    NCR(nc_inq_vartype(ncid, vn, &tn), "variable file_name");
    NCR(tn == NC_STRING ? NC_NOERR : NC_EBADTYPE, "variable file_name");
    NCR(shaped_var(ncid, "file_rows", file_dims, 1, &vr), "variable file_rows(file)");
    NCR(shaped_var(ncid, "file_bytes", file_dims, 1, &vb), "variable file_bytes(file)");
    for (size_t f = 0; f < nfiles; f++) {
      char *name = NULL;
      long long rows, bytes;
      NCR(nc_get_var1_string(ncid, vn, &f, &name), "reading file_name");
      snprintf(ck->file_name[f], sizeof ck->file_name[f], "%s", name ? name : "");
      nc_free_string(1, &name);
      NCR(nc_get_var1_longlong(ncid, vr, &f, &rows), "reading file_rows");
      NCR(nc_get_var1_longlong(ncid, vb, &f, &bytes), "reading file_bytes");
      if (rows < 1 || bytes < 0) {
        snprintf(err, errlen, "%s: not a segcrush checkpoint (%s: %lld lines, %lld bytes)", path, ck->file_name[f], rows,
                 bytes);
        goto fail;
      }
      ck->file_rows[f] = (long)rows, ck->file_bytes[f] = (long)bytes;
    }
  }
  long next_event = 0, sig = 0, state_crc = 0, scene_crc = 0;
  NCR(get_double(ncid, "t", &ck->t), "attribute t");
  NCR(get_double(ncid, "output_dt", &ck->output_dt), "attribute output_dt");
  NCR(get_double(ncid, "output_t_base", &ck->t_base), "attribute output_t_base");
  NCR(get_long(ncid, "output_k_base", &ck->k_base), "attribute output_k_base");
  NCR(get_long(ncid, "output_next_k", &ck->next_k), "attribute output_next_k");
  NCR(get_long(ncid, "next_event", &next_event), "attribute next_event");
  NCR(get_double(ncid, "dt", &ck->dt), "attribute dt");
  NCR(get_double(ncid, "rtol", &ck->rtol), "attribute rtol");
  NCR(get_double(ncid, "atol", &ck->atol), "attribute atol");
  NCR(get_long(ncid, "steps", &ck->steps), "attribute steps");
  NCR(get_long(ncid, "error_test_fails", &ck->error_test_fails), "attribute error_test_fails");
  NCR(get_long(ncid, "conv_fails", &ck->conv_fails), "attribute conv_fails");
  NCR(get_long(ncid, "rhs_explicit", &ck->rhs_explicit), "attribute rhs_explicit");
  NCR(get_long(ncid, "rhs_implicit", &ck->rhs_implicit), "attribute rhs_implicit");
  NCR(get_long(ncid, "newton_iters", &ck->newton_iters), "attribute newton_iters");
  NCR(get_long(ncid, "lin_setups", &ck->lin_setups), "attribute lin_setups");
  NCR(get_long(ncid, "jac_evals", &ck->jac_evals), "attribute jac_evals");
  NCR(get_long(ncid, "klu_factorizations", &ck->klu_factorizations), "attribute klu_factorizations");
  NCR(get_double(ncid, "last_step", &ck->last_step), "attribute last_step");
  NCR(get_long(ncid, "events", &ck->events), "attribute events");
  NCR(get_double(ncid, "volume_moved", &ck->volume_moved), "attribute volume_moved");
  NCR(get_double(ncid, "max_sum_error", &ck->max_sum_error), "attribute max_sum_error");
  NCR(get_double(ncid, "wall_seconds", &ck->wall_seconds), "attribute wall_seconds");
  NCR(get_long(ncid, "checkpoints", &ck->checkpoints), "attribute checkpoints");
  NCR(get_long(ncid, "signal", &sig), "attribute signal");
  NCR(get_long(ncid, "netcdf_records", &ck->netcdf_records), "attribute netcdf_records");
  NCR(get_long(ncid, "state_crc32", &state_crc), "attribute state_crc32");
  NCR(get_long(ncid, "scene_crc32", &scene_crc), "attribute scene_crc32");
  /* absent from the checkpoints of versions before run.nc's records had a checksum */
  long netcdf_crc = 0;
  ck->netcdf_crc_known = nc_inq_att(ncid, NC_GLOBAL, "netcdf_records_crc32", NULL, NULL) == NC_NOERR;
  if (ck->netcdf_crc_known) NCR(get_long(ncid, "netcdf_records_crc32", &netcdf_crc), "attribute netcdf_records_crc32");
  ck->netcdf_crc = (unsigned long)netcdf_crc & 0xffffffffUL;
  ck->next_event = (int)next_event, ck->signal = (int)sig;
  ck->state_crc = (unsigned long)state_crc, ck->scene_crc = (unsigned long)scene_crc;
  char *method = get_text(ncid, "method");
  snprintf(ck->method, sizeof ck->method, "%s", method ? method : "");
  free(method);
  char *scene = get_text(ncid, "scene");
  if (!scene) {
    snprintf(err, errlen, "%s: not a readable segcrush checkpoint (no scene attribute)", path);
    goto fail;
  }
  ck->scene_text = scene;
  nc_close(ncid);
  return 0;
fail:
  if (ncid >= 0) nc_close(ncid);
  return -1;
}

int sc_ncmod_checkpoint_seal(const char *path, char *err, size_t errlen) {
  int ncid, st = nc_open(path, NC_WRITE, &ncid);
  if (st == NC_NOERR) {
    const uLong crc = content_crc(ncid, &st);
    if (st == NC_NOERR) st = put_long(ncid, CONTENT_CRC, (long)crc);
    const int cst = nc_close(ncid);
    if (st == NC_NOERR) st = cst;
  }
  if (st != NC_NOERR) snprintf(err, errlen, "%s: %s (sealing the checkpoint)", path, nc_strerror(st));
  return st == NC_NOERR ? 0 : -1;
}
