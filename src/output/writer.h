/* Run output: column.csv (the history of every species over depth and time)
 * and summary.json. Floating point at full precision: the shortest text that
 * reads back to the same double (output/shortest.h). */
#ifndef SC_WRITER_H
#define SC_WRITER_H

#include <stdio.h>

#include "config/config.h"
#include "output/paths.h"
#include "output/shortest.h"
#include "segcrush/segcrush.h"


/* ---- text rows ---- */

/* Room one number takes in a row: its separator and its text. */
#define SC_NUMBER_ROOM (SC_SHORTEST_MAX + 1)
/* Writes sep (none when 0) and x's shortest round-trip text at p, which has
 * SC_NUMBER_ROOM bytes of room; returns the end (no NUL). */
char *sc_put_number(char *p, char sep, double x);
/* The same for a whole number (at most 21 characters). */
char *sc_put_integer(char *p, char sep, long v);
/* x's shortest round-trip text to f; fputs' result. */
int sc_fput_number(FILE *f, double x);

/* ---- buffering of the output tables ----
 * Each table has a buffer of SC_TABLE_BUFFER bytes; the run flushes all of
 * them together after an output time when one holds SC_FLUSH_PENDING bytes
 * or SC_FLUSH_SECONDS have passed since the last flush (and at checkpoints
 * and the end), so what is on disk ends at an output time of every table. */
#define SC_TABLE_BUFFER (64 * 1024)
#define SC_FLUSH_PENDING (32 * 1024)
#define SC_FLUSH_SECONDS 1.0
/* Gives f a buffer of SC_TABLE_BUFFER bytes; returns it, to be freed after
 * f is closed (NULL when there is no memory for it: f keeps stdio's own). */
char *sc_table_buffer(FILE *f);
/* Bytes f holds that are not yet written. */
size_t sc_table_pending(FILE *f);

typedef struct sc_column_writer {
  FILE *f;
  int n, nz;
  double t_scale, z_scale; /* physical scenes: also t in s and z in m at the end of each row; else 0 */
  char *row;               /* one row's text */
  char *ztext;             /* nz x SC_NUMBER_ROOM: ",z" (and ",z_m" after it) of each cell, NUL-terminated */
  char *buffer;            /* f's buffer (sc_table_buffer) */
  long length;             /* the bytes handed to f: its length once flushed, known without a system call */
  char path[4096];
} sc_column_writer;

int sc_column_open(sc_column_writer *w, const char *dir, const sc_config *cfg, char *err, size_t errlen);
/* Opens an existing column.csv of a resumed run, cut back to its first bytes. */
int sc_column_reopen(sc_column_writer *w, const char *dir, const sc_config *cfg, long bytes, char *err, size_t errlen);
/* path cut back to its first bytes and opened for appending; NULL with err set. */
FILE *sc_table_reopen(const char *path, long bytes, char *err, size_t errlen);
/* Writes the rows of one output time (phi: nz x n, cell-major) into f's
 * buffer; the run flushes (see above). -1 with err set when a write failed. */
int sc_column_write(sc_column_writer *w, double t, const double *phi, char *err, size_t errlen);
/* Closes f (if still open) and frees the writer's memory. */
int sc_column_close(sc_column_writer *w, char *err, size_t errlen);

/* What summary.json and sweep.csv keep of one observable's series
 * (docs/verification.md, "Observables"). */
typedef struct sc_observable_reduction {
  double final, min, max, t_min, t_max;
  double t90; /* the first output time after which the value stays within 10 % of |final - first| of final */
} sc_observable_reduction;

typedef struct sc_summary {
  const sc_config *cfg;
  const char *terms;
  const sc_run_report *report;
  const double *mass_drift; /* n relative drifts */
  const sc_observable_reduction *observables; /* cfg->nobservables, or NULL */
} sc_summary;

/* About how many bytes the run's outputs take (every table and run.nc, at
 * about 25 characters a CSV number), and the free bytes where dir is or
 * would be created (-1: unknown); for a warning before a run. */
double sc_output_bytes(const sc_config *cfg);
double sc_free_bytes(const char *dir);

/* Reserves room for summary.json on the disk (its temporary file, 16 KiB
 * allocated), so that a run stopped by a full disk can still say why. */
int sc_summary_reserve(const char *dir, char *err, size_t errlen);
/* summary.json's content (a new JSON object); dir is where a resume would
 * continue (NULL: a run kept in memory, which has none). */
struct json_t;
struct json_t *sc_summary_json(const char *dir, const sc_summary *s);
/* Writes DIR/summary.json through a temporary file and a rename. */
int sc_summary_write(const char *dir, const sc_summary *s, char *err, size_t errlen);

#endif
