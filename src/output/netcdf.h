/* run.nc: the history in CF-style NetCDF-4, written to run.nc.tmp and renamed
 * when the run ends, so a killed run never leaves a truncated run.nc. */
#ifndef SC_NETCDF_H
#define SC_NETCDF_H

#include <stddef.h>

#include "config/config.h"

typedef struct sc_netcdf_writer {
  int ncid, phi_var, time_var;
  int u_var, field_var; /* -1 when absent: no velocity; a column */
  int time_s_var;       /* physical scenes: time in seconds; else -1 */
  size_t nrec;
  int n, nz, nx;
  const sc_config *cfg;
  double *frame; /* n x nz x nx: phi(species, z[, x]) of one time */
  char tmp[4096], path[4096];
} sc_netcdf_writer;

/* scene_text: the resolved scene, kept as a global attribute. */
int sc_netcdf_open(sc_netcdf_writer *w, const char *dir, const sc_config *cfg, const char *scene_text, char *err,
                   size_t errlen);
/* phi: the recorded column (nz x n); field: every cell (ncells x n) on a 2D
 * grid, else NULL. With a velocity, u(t, z) at the cell centres too. */
int sc_netcdf_write(sc_netcdf_writer *w, double t, const double *phi, const double *field, char *err, size_t errlen);
/* Makes what is written so far durable (at checkpoints and at the end; not
 * after every output, which made NetCDF output several times slower). */
int sc_netcdf_sync(sc_netcdf_writer *w, char *err, size_t errlen);
/* The records (output times) a run.nc holds; -1 when it cannot be read. */
long sc_netcdf_records(const char *path);
/* A resumed run: copies the first nrec records of every record variable
 * from the earlier run's file into the freshly opened w. */
int sc_netcdf_copy_records(sc_netcdf_writer *w, const char *from, size_t nrec, char *err, size_t errlen);
/* Closes run.nc.tmp and, with finish, renames it to run.nc; without (a
 * write failed) it keeps its temporary name, as it may be incomplete. */
int sc_netcdf_close(sc_netcdf_writer *w, int finish, char *err, size_t errlen);

#endif
