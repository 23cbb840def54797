/* run.nc: the history in CF-style NetCDF-4, written to run.nc.tmp and renamed
 * when the run ends, so a killed run never leaves a truncated run.nc. The
 * NetCDF calls are in segcrush_netcdf.so (netcdf_module.h), loaded by the
 * first sc_netcdf_open, sc_netcdf_records or checkpoint of a process. */
#ifndef SC_NETCDF_H
#define SC_NETCDF_H

#include <stddef.h>

#include "config/config.h"

struct sc_netcdf_module;

typedef struct sc_netcdf_writer {
  const struct sc_netcdf_module *mod; /* the loaded module; NULL before open */
  void *nc;                           /* the module's writer */
  size_t nrec;                        /* records written */
  int opened;                         /* run.nc.tmp was set up whole (so it is renamed when finished) */
  const sc_config *cfg;
  double *u; /* nz: the velocity at the cell centres of one time; NULL without one */
  char tmp[4096], path[4096];
} sc_netcdf_writer;

/* The NetCDF module, loaded (HDF5's exit handler switched off before HDF5
 * is first used); what: the file it is needed for, for the message. NULL
 * with err set when it cannot be loaded. */
const struct sc_netcdf_module *sc_netcdf_module_load(const char *what, char *err, size_t errlen);

/* scene_text: the resolved scene, kept as a global attribute. */
int sc_netcdf_open(sc_netcdf_writer *w, const char *dir, const sc_config *cfg, const char *scene_text, char *err,
                   size_t errlen);
/* phi: the recorded column (nz x n); field: every cell (ncells x n) on a 2D
 * grid, else NULL. With a velocity, u(t, z) at the cell centres too. */
int sc_netcdf_write(sc_netcdf_writer *w, double t, const double *phi, const double *field, char *err, size_t errlen);
/* The observables of the record sc_netcdf_write wrote last (cfg->nobservables values). */
int sc_netcdf_write_observables(sc_netcdf_writer *w, const double *values, char *err, size_t errlen);
/* Makes what is written so far durable (at checkpoints and at the end; not
 * after every output, which made NetCDF output several times slower). */
int sc_netcdf_sync(sc_netcdf_writer *w, char *err, size_t errlen);
/* The records (output times) a run.nc holds; -1 with err set when it (or
 * the module) cannot be read. */
long sc_netcdf_records(const char *path, char *err, size_t errlen);
/* A resumed run: copies the first nrec records of every record variable
 * from the earlier run's file into the freshly opened w. */
int sc_netcdf_copy_records(sc_netcdf_writer *w, const char *from, size_t nrec, char *err, size_t errlen);
/* run.nc's records' checksum: a CRC-32 chained over them in order (a
 * checkpoint keeps it, a resume checks the file it carries records over
 * from against it): of what w wrote or carried over so far, and of the
 * first nrec records of the file path of a run of cfg (0, or -1 with err set
 * when it cannot be read or holds fewer). */
unsigned long sc_netcdf_records_crc(const sc_netcdf_writer *w);
int sc_netcdf_file_records_crc(const char *path, const sc_config *cfg, size_t nrec, unsigned long *crc, char *err,
                               size_t errlen);
/* Closes run.nc.tmp and, with finish, renames it to run.nc; without (a
 * write failed) it keeps its temporary name, as it may be incomplete. */
int sc_netcdf_close(sc_netcdf_writer *w, int finish, char *err, size_t errlen);

#endif
