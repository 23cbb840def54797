/* A small numeric CSV reader for scene inputs (velocity tables, initial
 * fields): one header row of names, then rows of numbers. Errors carry
 * file:line:col of the offending cell. */
#ifndef SC_CSVGRID_H
#define SC_CSVGRID_H
#include <stddef.h>

typedef struct sc_csvgrid {
  int ncols;
  long nrows;     /* data rows, after the header */
  char **header;  /* ncols names */
  double *value;  /* nrows x ncols, row-major */
  long *line;     /* the file line of each data row, for messages */
  int *header_col; /* ncols: the 1-based character column where each header entry starts */
  int *col;       /* nrows x ncols: where each data cell starts */
} sc_csvgrid;

/* Reads path. Returns 0; -2 with "path:line:col: error: ..." in err for a
 * fault in the file's text; -1 with "path: ..." when the file cannot be
 * opened or read at all (the caller adds where it was named). */
int sc_csvgrid_read(const char *path, sc_csvgrid *g, char *err, size_t errlen);
void sc_csvgrid_free(sc_csvgrid *g);
/* The column whose header is name, or -1. */
int sc_csvgrid_column(const sc_csvgrid *g, const char *name);

#endif
