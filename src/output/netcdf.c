/* run.nc on the core's side (netcdf.h): loads segcrush_netcdf.so, computes
 * what is not NetCDF (the paths, the velocity at the cell centres), renames
 * the finished file; the module does the NetCDF (netcdf_run.c). */
#include "netcdf.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "netcdf_module.h"
#include "physics/velocity.h"
#include "writer.h"

const sc_netcdf_module *sc_netcdf_module_load(const char *what, char *err, size_t errlen) {
  void *handle = NULL;
  const sc_netcdf_module *m = sc_module_load("netcdf", what, sizeof *m, &handle, err, errlen);
  if (!m) return NULL;
  /* HDF5 (under NetCDF-4) closes its open files at exit; one whose close
   * failed on a full disk makes that crash (Debian's HDF5 1.10: a segfault in
   * H5F__close_cb after the run had already cut its outputs back and said
   * why). Every file segcrush opens it also closes, so HDF5's exit handler
   * has nothing to do: switch it off, before HDF5's first use. It is a
   * library of the module's, so it is looked up there; a second call (the
   * module loaded already) only returns an error HDF5 keeps to itself. */
  int (*dont_atexit)(void) = NULL;
  void *sym = sc_module_symbol(handle, "H5dont_atexit");
  memcpy(&dont_atexit, &sym, sizeof dont_atexit);
  if (dont_atexit) dont_atexit();
  return m;
}

int sc_netcdf_open(sc_netcdf_writer *w, const char *dir, const sc_config *c, const char *scene_text, char *err,
                   size_t errlen) {
  memset(w, 0, sizeof *w);
  w->cfg = c;
  if (sc_path_join(w->path, sizeof w->path, dir, "run.nc") ||
      sc_path_join(w->tmp, sizeof w->tmp, dir, "run.nc.tmp")) {
    snprintf(err, errlen, "%s: path too long", dir);
    return -1;
  }
  if (c->velocity.kind != SC_VEL_NONE && !(w->u = malloc((size_t)c->nz * sizeof *w->u))) {
    snprintf(err, errlen, "%s: out of memory", w->tmp);
    return -1;
  }
  w->mod = sc_netcdf_module_load(w->path, err, errlen);
  if (!w->mod || w->mod->open(&w->nc, w->tmp, c, scene_text, err, errlen)) return -1;
  w->opened = 1;
  return 0;
}

int sc_netcdf_write(sc_netcdf_writer *w, double t, const double *phi, const double *field, char *err, size_t errlen) {
  if (w->u) {
    const double dz = 1.0 / w->cfg->nz;
    for (int i = 0; i < w->cfg->nz; i++) w->u[i] = sc_velocity_u(&w->cfg->velocity, (i + 0.5) * dz, t);
  }
  if (w->mod->write(w->nc, w->nrec, t, phi, field, w->u, err, errlen)) return -1;
  w->nrec++;
  return 0;
}

int sc_netcdf_write_observables(sc_netcdf_writer *w, const double *values, char *err, size_t errlen) {
  return w->nrec ? w->mod->write_observables(w->nc, w->nrec - 1, values, err, errlen) : 0;
}

int sc_netcdf_sync(sc_netcdf_writer *w, char *err, size_t errlen) { return w->mod->sync(w->nc, err, errlen); }

long sc_netcdf_records(const char *path, char *err, size_t errlen) {
  const sc_netcdf_module *m = sc_netcdf_module_load(path, err, errlen);
  const long n = m ? m->records(path) : -1;
  if (m && n < 0) snprintf(err, errlen, "%s: not a readable run.nc", path);
  return n;
}

int sc_netcdf_copy_records(sc_netcdf_writer *w, const char *from, size_t nrec, char *err, size_t errlen) {
  if (w->mod->copy_records(w->nc, from, nrec, err, errlen)) return -1;
  w->nrec = nrec;
  return 0;
}

unsigned long sc_netcdf_records_crc(const sc_netcdf_writer *w) { return w->mod ? w->mod->records_crc(w->nc) : 0; }

int sc_netcdf_file_records_crc(const char *path, const sc_config *cfg, size_t nrec, unsigned long *crc, char *err,
                               size_t errlen) {
  const sc_netcdf_module *m = sc_netcdf_module_load(path, err, errlen);
  return m ? m->file_records_crc(path, cfg, nrec, crc, err, errlen) : -1;
}

int sc_netcdf_close(sc_netcdf_writer *w, int finish, char *err, size_t errlen) {
  free(w->u);
  w->u = NULL;
  if (!w->mod) return 0;
  const int rc = w->mod->close(w->nc, finish, err, errlen);
  w->mod = NULL;
  w->nc = NULL;
  if (rc || !finish || !w->opened) return rc;
  if (rename(w->tmp, w->path) != 0) {
    snprintf(err, errlen, "%s: cannot rename to %s: %s", w->tmp, w->path, strerror(errno));
    return -1;
  }
  char dir[4096];
  snprintf(dir, sizeof dir, "%s", w->path);
  char *slash = strrchr(dir, '/');
  if (slash) {
    *slash = 0;
    sc_sync_path(dir, 1); /* the rename itself */
  }
  return 0;
}
