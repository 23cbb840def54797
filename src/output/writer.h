/* Run output: column.csv (the history of every species over depth and time)
 * and summary.json. Floating point at full precision (%.17g). */
#ifndef SC_WRITER_H
#define SC_WRITER_H

#include <stdio.h>

#include "config/config.h"
#include "segcrush/segcrush.h"

/* mkdir -p; 0 or -1 with err set. */
int sc_mkdir_p(const char *path, char *err, size_t errlen);
/* Joins dir and name into buf; -1 when it does not fit. */
int sc_path_join(char *buf, size_t len, const char *dir, const char *name);

typedef struct sc_column_writer {
  FILE *f;
  int n, nz;
  double t_scale, z_scale; /* physical scenes: also t in s and z in m at the end of each row; else 0 */
  char path[4096];
} sc_column_writer;

int sc_column_open(sc_column_writer *w, const char *dir, const sc_config *cfg, char *err, size_t errlen);
/* Opens an existing column.csv of a resumed run, cut back to its first bytes. */
int sc_column_reopen(sc_column_writer *w, const char *dir, const sc_config *cfg, long bytes, char *err, size_t errlen);
/* path cut back to its first bytes and opened for appending; NULL with err set. */
FILE *sc_table_reopen(const char *path, long bytes, char *err, size_t errlen);
/* Writes the rows of one output time (phi: nz x n, cell-major) and flushes,
 * so that a run that fails later keeps what it wrote. */
int sc_column_write(sc_column_writer *w, double t, const double *phi, char *err, size_t errlen);
int sc_column_close(sc_column_writer *w, char *err, size_t errlen);

typedef struct sc_summary {
  const sc_config *cfg;
  const char *terms;
  const sc_run_report *report;
  const double *mass_drift; /* n relative drifts */
} sc_summary;

/* About how many bytes the run's outputs take (every table and run.nc, at
 * about 25 characters a CSV number), and the free bytes where dir is or
 * would be created (-1: unknown); for a warning before a run. */
double sc_output_bytes(const sc_config *cfg);
double sc_free_bytes(const char *dir);

/* Reserves room for summary.json on the disk (its temporary file, 16 KiB
 * allocated), so that a run stopped by a full disk can still say why. */
int sc_summary_reserve(const char *dir, char *err, size_t errlen);
/* Writes DIR/summary.json through a temporary file and a rename. */
int sc_summary_write(const char *dir, const sc_summary *s, char *err, size_t errlen);

#endif
