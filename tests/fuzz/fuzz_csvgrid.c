/* libFuzzer target: the CSV reader of scene inputs (sc_csvgrid_read,
 * src/scene/csvgrid.c: velocity tables and initial fields). The input is
 * the file's bytes; it is written to a temporary file (in memory), because
 * the reader takes a path. A successful read is checked for the shape it
 * promises. docs/fuzzing.md. */
#define _GNU_SOURCE /* memfd_create */
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/mman.h>
#include <unistd.h>

#include "scene/csvgrid.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

/* One file for the whole run, in memory: a file on disk that is truncated
 * and rewritten for every input is flushed at every close (ext4), 3 ms an
 * input. */
static int fd = -1;
static char path[64];

static void remove_path(void) { unlink(path); }

static void open_file(void) {
  fd = memfd_create("segcrush-fuzz-csv", 0);
  if (fd >= 0) {
    snprintf(path, sizeof path, "/proc/self/fd/%d", fd);
    return;
  }
  snprintf(path, sizeof path, "/tmp/segcrush-fuzz-csv-XXXXXX");
  fd = mkstemp(path);
  if (fd < 0) abort();
  atexit(remove_path);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  if (fd < 0) open_file();
  if (ftruncate(fd, 0) || (size && pwrite(fd, data, size, 0) != (ssize_t)size)) abort();
  sc_csvgrid g;
  char err[1024];
  err[0] = 0;
  const int rc = sc_csvgrid_read(path, &g, err, sizeof err);
  if (rc == 0) {
    if (g.ncols < 1 || g.nrows < 0 || !g.header || !g.header_col) abort();
    volatile double sum = 0;
    for (long r = 0; r < g.nrows; r++) {
      if (g.line[r] < 2) abort();
      for (int k = 0; k < g.ncols; k++) sum += g.value[(size_t)r * g.ncols + k] + g.col[(size_t)r * g.ncols + k];
    }
    for (int k = 0; k < g.ncols; k++)
      if (sc_csvgrid_column(&g, g.header[k]) > k || g.header_col[k] < 1) abort();
    (void)sum;
    sc_csvgrid_free(&g);
  } else if ((rc != -1 && rc != -2) || !err[0]) {
    abort();
  }
  return 0;
}
