/* libFuzzer target: the checkpoint reader (sc_checkpoint_read,
 * src/output/checkpoint.c and netcdf_checkpoint.c). The input is a
 * checkpoint file's bytes (seeds: real checkpoints, checkpoint_seeds/).
 * Read as it is, a changed byte stops at the CRC-32 of the whole file; so
 * the same bytes are read a second time with both CRC-32s made to fit
 * (sc_checkpoint_seal), which takes the input through NetCDF to the
 * contents' checks and every variable's shape. The sealing opens the
 * damaged file with HDF5, which crashes or hangs on some damaged files:
 * it runs in a child with a time limit, and an input HDF5 cannot take is
 * skipped (the whole-file CRC-32 keeps such files from HDF5 in segcrush).
 * The limit is the parent's: it kills a child still running after
 * SEAL_SECONDS. (An alarm in the child does not do it, as the child
 * inherits libFuzzer's SIGALRM handler, which ignores an alarm before
 * libFuzzer's own -timeout.)
 * A successful read is checked for the shapes it promises. docs/fuzzing.md. */
#include <errno.h>
#include <signal.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <sanitizer/common_interface_defs.h>

#include "output/checkpoint.h"
#include "output/netcdf.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);
int LLVMFuzzerInitialize(int *argc, char ***argv);

/* the NetCDF module loaded before the first input, so that libFuzzer counts
 * its coverage (it registers the modules there are when it starts) */
int LLVMFuzzerInitialize(int *argc, char ***argv) {
  (void)argc, (void)argv;
  char err[1024];
  if (!sc_netcdf_module_load("fuzz", err, sizeof err)) {
    fprintf(stderr, "%s\n", err);
    abort();
  }
  return 0;
}

static int fd = -1;
static char path[64];

static void remove_path(void) { unlink(path); }

/* a real file (HDF5 does not open a memfd's /proc/self/fd path), in memory
 * where /dev/shm is there */
static void open_file(void) {
  snprintf(path, sizeof path, "/dev/shm/segcrush-fuzz-ck-XXXXXX");
  fd = mkstemp(path);
  if (fd < 0) {
    snprintf(path, sizeof path, "/tmp/segcrush-fuzz-ck-XXXXXX");
    fd = mkstemp(path);
  }
  if (fd < 0) abort();
  atexit(remove_path);
}

static void read_and_check(void) {
  sc_checkpoint ck;
  char err[2048];
  err[0] = 0;
  if (sc_checkpoint_read(path, &ck, err, sizeof err) == 0) {
    if (ck.ncells < 1 || ck.m < 1 || ck.m > ck.n || ck.nroots < 0 || ck.nfiles < 0 || ck.nfiles > SC_CHECKPOINT_FILES ||
        !ck.y || !ck.mass0 || !ck.scene_text)
      abort();
    volatile double sum = 0; /* every entry is there to be read */
    for (long i = 0; i < ck.ncells * ck.m; i++) sum += ck.y[i];
    for (int k = 0; k < ck.n; k++) sum += ck.mass0[k];
    for (int k = 0; k < ck.nroots; k++) sum += ck.gprev[k] + ck.armed[k];
    for (int k = 0; k < ck.nfiles; k++)
      if (ck.file_rows[k] < 1 || ck.file_bytes[k] < 0 || strlen(ck.file_name[k]) >= sizeof ck.file_name[k]) abort();
    (void)sum;
  } else if (!err[0]) {
    abort(); /* a refusal says why */
  }
  sc_checkpoint_free(&ck);
}

static void child_died(void) { _exit(3); }

enum { SEAL_SECONDS = 5 };

/* the child's status; -1 after killing it at the limit (or if it cannot
 * be waited for). SEAL_SECONDS stays well below libFuzzer's -timeout (60 s
 * in scripts/sanitize). */
static int wait_or_kill(pid_t pid) {
  const struct timespec pause = {0, 1000000}; /* 1 ms */
  struct timespec start, now;
  clock_gettime(CLOCK_MONOTONIC, &start);
  for (;;) {
    int status = 0;
    const pid_t r = waitpid(pid, &status, WNOHANG);
    if (r == pid) return status;
    if (r < 0 && errno != EINTR) return -1;
    clock_gettime(CLOCK_MONOTONIC, &now);
    if ((double)(now.tv_sec - start.tv_sec) + 1e-9 * (double)(now.tv_nsec - start.tv_nsec) >= SEAL_SECONDS) {
      fprintf(stderr, "fuzz_checkpoint: sealing ran over %d s (HDF5 hangs on this input): skipped\n", SEAL_SECONDS);
      kill(pid, SIGKILL);
      while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
      }
      return -1;
    }
    nanosleep(&pause, NULL);
  }
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  if (fd < 0) open_file();
  if (ftruncate(fd, 0) || (size && pwrite(fd, data, size, 0) != (ssize_t)size)) abort();
  read_and_check();
  fflush(NULL);
  const pid_t parent = getpid();
  const pid_t pid = fork();
  if (pid < 0) return 0;
  if (pid == 0) {
    /* a child hung in HDF5 must not outlive a parent that libFuzzer or CI
     * stopped (it would hold the log's pipe open) */
    if (prctl(PR_SET_PDEATHSIG, SIGKILL) != 0 || getppid() != parent) _exit(1);
    /* HDF5 crashing here is HDF5's, and not a finding: no crash file */
    __sanitizer_set_death_callback(child_died);
    char err[2048];
    _exit(sc_checkpoint_seal(path, 1, err, sizeof err) ? 1 : 0);
  }
  const int status = wait_or_kill(pid);
  if (status >= 0 && WIFEXITED(status) && WEXITSTATUS(status) == 0) read_and_check();
  return 0;
}
