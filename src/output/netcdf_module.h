/* The table of segcrush_netcdf.so (module.h): every NetCDF call of segcrush
 * is in that module (netcdf_run.c: run.nc; netcdf_checkpoint.c:
 * checkpoint.nc). The core side (netcdf.c, checkpoint.c) builds the paths,
 * computes what is not NetCDF (velocities, checksums), renames and syncs. */
#ifndef SC_NETCDF_MODULE_H
#define SC_NETCDF_MODULE_H

#include <stddef.h>

#include "config/config.h"
#include "output/checkpoint.h"
#include "output/module.h"

typedef struct sc_netcdf_module {
  sc_module_header header;
  /* run.nc: creates tmp (NetCDF-4) with every dimension, variable and
   * attribute; *nc the module's writer. 0, or -1 with err set (*nc may be
   * set all the same: close it). */
  int (*open)(void **nc, const char *tmp, const sc_config *cfg, const char *scene_text, char *err, size_t errlen);
  /* record rec: t, phi (nz x n, the recorded column), field (ncells x n; NULL
   * on a column), u (nz: the velocity at the cell centres; NULL without one) */
  int (*write)(void *nc, size_t rec, double t, const double *phi, const double *field, const double *u, char *err,
               size_t errlen);
  int (*sync)(void *nc, char *err, size_t errlen);
  /* the first nrec records of every record variable of the file from */
  int (*copy_records)(void *nc, const char *from, size_t nrec, char *err, size_t errlen);
  /* closes (finish) or abandons (a write failed) the file and frees nc */
  int (*close)(void *nc, int finish, char *err, size_t errlen);
  /* the records a run.nc holds; -1 when it cannot be read */
  long (*records)(const char *path);
  /* checkpoint.nc: ck written to tmp and closed (not synced, not renamed) */
  int (*checkpoint_write)(const char *tmp, const sc_checkpoint *ck, char *err, size_t errlen);
  /* path read into ck (arrays malloc'ed), checkpoint_crc32 verified first
   * (the core's CRC-32s of the whole file, the state and the scene not) */
  int (*checkpoint_read)(const char *path, sc_checkpoint *ck, char *err, size_t errlen);
  /* for tests and fuzzing: checkpoint_crc32 of an existing file (without
   * the core's trailer) set to what its contents are now */
  int (*checkpoint_seal)(const char *path, char *err, size_t errlen);
  /* record rec of every observable (cfg->nobservables values) */
  int (*write_observables)(void *nc, size_t rec, const double *values, char *err, size_t errlen);
  /* the checksum of the records written or carried over so far (netcdf.h) */
  unsigned long (*records_crc)(void *nc);
  /* the same of the first nrec records of the file path, a run of cfg's; 0,
   * or -1 with err set when it cannot be read or holds fewer */
  int (*file_records_crc)(const char *path, const sc_config *cfg, size_t nrec, unsigned long *crc, char *err,
                          size_t errlen);
} sc_netcdf_module;

/* inside the module: netcdf_checkpoint.c's two, for netcdf_run.c's table */
int sc_ncmod_checkpoint_write(const char *tmp, const sc_checkpoint *ck, char *err, size_t errlen);
int sc_ncmod_checkpoint_read(const char *path, sc_checkpoint *ck, char *err, size_t errlen);
int sc_ncmod_checkpoint_seal(const char *path, char *err, size_t errlen);

#endif
