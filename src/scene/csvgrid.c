#include "csvgrid.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "output/paths.h"

/* as the scene reader's: a table of inputs is never this large */
#define SC_CSV_MAX_BYTES (16u << 20)

static char *trim(char *s) {
  while (*s == ' ' || *s == '\t') s++;
  char *e = s + strlen(s);
  while (e > s && (e[-1] == ' ' || e[-1] == '\t' || e[-1] == '\r' || e[-1] == '\n')) *--e = 0;
  return s;
}

void sc_csvgrid_free(sc_csvgrid *g) {
  if (g->header)
    for (int k = 0; k < g->ncols; k++) free(g->header[k]);
  free(g->header);
  free(g->value);
  free(g->line);
  free(g->header_col);
  free(g->col);
  memset(g, 0, sizeof *g);
}

int sc_csvgrid_column(const sc_csvgrid *g, const char *name) {
  for (int k = 0; k < g->ncols; k++)
    if (!strcmp(g->header[k], name)) return k;
  return -1;
}

int sc_csvgrid_read(const char *path, sc_csvgrid *g, char *err, size_t errlen) {
  memset(g, 0, sizeof *g);
  FILE *f = sc_fopen_regular(path, "r", SC_CSV_MAX_BYTES, "table", err, errlen);
  if (!f) return -1;
  int whole_file = 0; /* a failure of the file itself (not of a cell): the caller names where it was asked for */
  char *buf = NULL;
  size_t cap = 0;
  long lineno = 0, rowcap = 0;
  int rc = -1;
  ssize_t len;
  while ((len = getline(&buf, &cap, f)) >= 0) {
    lineno++;
    char *s = trim(buf);
    if (!*s || *s == '#') continue; /* blank lines and comments */
    if (!g->header) {
      int n = 1;
      for (char *p = s; *p; p++) n += *p == ',';
      g->header = calloc((size_t)n, sizeof *g->header);
      g->header_col = malloc((size_t)n * sizeof *g->header_col);
      if (!g->header || !g->header_col) goto oom;
      g->ncols = n;
      char *p = s;
      for (int k = 0; k < n; k++) { /* split at every comma: empty entries stay */
        char *comma = strchr(p, ',');
        if (comma) *comma = 0;
        const char *name = trim(p);
        g->header_col[k] = (int)(name - buf) + 1;
        g->header[k] = strdup(name);
        if (!g->header[k]) goto oom;
        p = comma ? comma + 1 : p + strlen(p);
      }
      continue;
    }
    if (g->nrows == rowcap) {
      rowcap = rowcap ? 2 * rowcap : 64;
      double *v = realloc(g->value, (size_t)rowcap * g->ncols * sizeof *v);
      if (!v) goto oom;
      g->value = v;
      long *l = realloc(g->line, (size_t)rowcap * sizeof *l);
      if (!l) goto oom;
      g->line = l;
      int *cc = realloc(g->col, (size_t)rowcap * g->ncols * sizeof *cc);
      if (!cc) goto oom;
      g->col = cc;
    }
    double *row = g->value + (size_t)g->nrows * g->ncols;
    char *p = s;
    for (int k = 0; k < g->ncols; k++) {
      const long col = (long)(p - buf) + 1;
      char *comma = strchr(p, ',');
      if (comma) *comma = 0;
      char *cell = trim(p), *end;
      g->col[(size_t)g->nrows * g->ncols + k] = (int)(cell - buf) + 1;
      errno = 0;
      row[k] = strtod(cell, &end);
      if (!*cell || *end || (errno && fabs(row[k]) > 1) || !isfinite(row[k])) { /* underflow is fine */
        char shown[96], header[96];
        snprintf(err, errlen, "%s:%ld:%ld: error: '%s' is not a finite number (column '%s'; every data cell is a number)",
                 path, lineno, col, sc_escape_text(shown, sizeof shown, cell, strlen(cell)),
                 sc_escape_text(header, sizeof header, g->header[k], strlen(g->header[k])));
        goto done;
      }
      if (!comma && k + 1 < g->ncols) {
        snprintf(err, errlen, "%s:%ld:%ld: error: %d values in this row; the header has %d columns", path, lineno,
                 (long)strlen(buf), k + 1, g->ncols);
        goto done;
      }
      p = comma ? comma + 1 : p + strlen(p);
      if (k + 1 == g->ncols && comma) {
        snprintf(err, errlen, "%s:%ld:%ld: error: more values in this row than the header's %d columns", path, lineno,
                 (long)(comma - buf) + 1, g->ncols);
        goto done;
      }
    }
    g->line[g->nrows++] = lineno;
  }
  if (ferror(f)) { /* e.g. a directory */
    snprintf(err, errlen, "%s: cannot read: %s", path, strerror(errno));
    whole_file = 1;
    goto done;
  }
  if (!g->header) {
    snprintf(err, errlen, "%s:1:1: error: the file is empty; it needs a header row and rows of numbers", path);
    goto done;
  }
  rc = 0;
  goto done;
oom:
  snprintf(err, errlen, "%s: out of memory", path);
  whole_file = 1;
done:
  free(buf);
  fclose(f);
  if (rc) sc_csvgrid_free(g);
  return rc && whole_file ? -1 : rc ? -2 : 0;
}
