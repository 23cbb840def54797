/* checkpoint.nc: everything a run needs to continue (docs/checkpoint.md).
 * A layer beside the integrator (style.md, PETSc's TSTrajectory): the
 * simulation fills the record at an output time or a signal, run.c adds
 * what its files hold, and this file writes it as self-describing NetCDF-4
 * through a temporary name, fsync and rename, so that a crash leaves the
 * previous checkpoint whole. */
#ifndef SC_CHECKPOINT_H
#define SC_CHECKPOINT_H

#include <stddef.h>

#define SC_CHECKPOINT_FILES 8

typedef struct sc_checkpoint {
  /* where the run stands */
  double t;            /* time reached */
  double output_dt;    /* the output series: t_base + (k - k_base) output_dt */
  double t_base;
  long k_base, next_k; /* next_k: the index of the next output time */
  int next_event;      /* index of the next scheduled breakage event (sorted by time) */
  int nroots;          /* state triggers' root functions */
  int *armed;          /* nroots: armed (1) or disarmed (0) */
  double *gprev;       /* nroots: each criterion's last value (heun's crossing test) */
  long ncells;
  int m, n;            /* evolved unknowns per cell; species */
  double *y;           /* ncells x m: the evolved state */
  double *mass0;       /* n: initial volume of each species (for the mass drift) */
  /* the counters summary.json adds up */
  long steps, error_test_fails, conv_fails, rhs_explicit, rhs_implicit;
  long newton_iters, lin_setups, jac_evals, klu_factorizations;
  double last_step;
  long events;
  double volume_moved, max_sum_error, wall_seconds;
  long checkpoints;    /* this one included */
  int signal;          /* the signal that asked for it, or 0 */
  /* what the output files hold at this point (run.c) */
  int nfiles;
  char file_name[SC_CHECKPOINT_FILES][32];
  long file_rows[SC_CHECKPOINT_FILES], file_bytes[SC_CHECKPOINT_FILES];
  long netcdf_records; /* -1: no run.nc */
  unsigned long netcdf_crc; /* the checksum of run.nc's first netcdf_records records (netcdf.h) */
  int netcdf_crc_known;     /* 0: a checkpoint written before run.nc's records had one */
  /* the run */
  char method[8];
  double dt, rtol, atol;
  const char *scene_text; /* the resolved scene (owned by the caller when writing, by the record when read) */
  unsigned long scene_crc, state_crc; /* CRC-32 (zlib) of the scene text and of y's bytes */
} sc_checkpoint;

/* CRC-32 of len bytes. */
unsigned long sc_crc32(const void *data, size_t len);

/* Writes dir/checkpoint.nc (through checkpoint.nc.tmp, fsync, rename).
 * Sets ck's checksums. 0, or -1 with err naming the file and what failed. */
int sc_checkpoint_write(const char *dir, sc_checkpoint *ck, char *err, size_t errlen);

/* Reads path into ck (arrays and scene text allocated), verifying the
 * state's checksum. 0; -1 with err when the file is missing, unreadable,
 * of another format or corrupt. Free with sc_checkpoint_free either way. */
int sc_checkpoint_read(const char *path, sc_checkpoint *ck, char *err, size_t errlen);
void sc_checkpoint_free(sc_checkpoint *ck);

/* For tests and fuzzing: a checkpoint changed after it was written made to
 * pass the CRC-32 of the whole file again (and with contents, first the
 * CRC-32 over its contents), so that the checks behind them are reached. */
int sc_checkpoint_seal(const char *path, int contents, char *err, size_t errlen);

#endif
