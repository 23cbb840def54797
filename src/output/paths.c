/* Paths of output files (paths.h). Also built into segcrush_plot.so. */
#include "paths.h"

#include <errno.h>
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>
#include <fcntl.h>
#include <stdlib.h>
#include <sys/file.h>
#include <unistd.h>

int sc_path_join(char *buf, size_t len, const char *dir, const char *name) {
  const int k = snprintf(buf, len, "%s/%s", dir, name);
  return (k < 0 || (size_t)k >= len) ? -1 : 0;
}

int sc_sync_path(const char *path, int directory) {
  const int fd = open(path, directory ? O_RDONLY | O_DIRECTORY : O_RDONLY);
  if (fd < 0) return -1;
  const int rc = fsync(fd);
  const int e = errno;
  close(fd);
  errno = e;
  return rc;
}

int sc_mkdir_p(const char *path, char *err, size_t errlen) {
  char buf[4096];
  const size_t len = strlen(path);
  if (len == 0 || len >= sizeof buf) {
    snprintf(err, errlen, "%s: output directory name empty or too long", path);
    return -1;
  }
  memcpy(buf, path, len + 1);
  for (size_t i = 1; i <= len; i++) {
    if (buf[i] != '/' && buf[i] != 0) continue;
    const char c = buf[i];
    buf[i] = 0;
    if (mkdir(buf, 0777) != 0 && errno != EEXIST) {
      snprintf(err, errlen, "%s: cannot create the output directory: %s", buf, strerror(errno));
      return -1;
    }
    buf[i] = c;
  }
  struct stat st;
  if (stat(path, &st) != 0 || !S_ISDIR(st.st_mode)) {
    snprintf(err, errlen, "%s: exists and is not a directory", path);
    return -1;
  }
  return 0;
}

#define SC_LOCK_NAME "segcrush.lock"

int sc_dir_lock(const char *dir, char *err, size_t errlen) {
  char path[4096];
  if (sc_path_join(path, sizeof path, dir, SC_LOCK_NAME)) {
    snprintf(err, errlen, "%s: path too long", dir);
    return -1;
  }
  for (int attempt = 0; attempt < 100; attempt++) {
    const int fd = open(path, O_RDWR | O_CREAT | O_CLOEXEC | O_NOFOLLOW, 0666);
    if (fd < 0) {
      snprintf(err, errlen, "%s: cannot create the directory's lock: %s", path, strerror(errno));
      return -1;
    }
    if (flock(fd, LOCK_EX | LOCK_NB) != 0) {
      const int e = errno;
      char pid[32] = "";
      const ssize_t k = e == EWOULDBLOCK ? pread(fd, pid, sizeof pid - 1, 0) : -1;
      close(fd);
      if (e != EWOULDBLOCK) {
        snprintf(err, errlen, "%s: cannot lock: %s", path, strerror(e));
        return -1;
      }
      pid[k > 0 ? k : 0] = 0;
      pid[strcspn(pid, "\n")] = 0;
      snprintf(err, errlen,
               "%s: another segcrush (pid %s) is writing into this directory (it holds %s); wait for it to end or "
               "choose another output directory",
               dir, pid[0] ? pid : "unknown", SC_LOCK_NAME);
      return -2;
    }
    /* the holder before us may have removed the file after we opened it:
     * then our lock is on a name no one else sees, and we start again */
    struct stat a, b;
    if (fstat(fd, &a) == 0 && stat(path, &b) == 0 && a.st_ino == b.st_ino && a.st_dev == b.st_dev) {
      char pid[32];
      const int len = snprintf(pid, sizeof pid, "%ld\n", (long)getpid());
      if (ftruncate(fd, 0) != 0 || pwrite(fd, pid, (size_t)len, 0) != len) {
        snprintf(err, errlen, "%s: cannot write the lock: %s", path, strerror(errno));
        close(fd);
        return -1;
      }
      return fd;
    }
    close(fd);
  }
  snprintf(err, errlen, "%s: cannot lock: it keeps being removed", path);
  return -1;
}

void sc_dir_unlock(const char *dir, int fd) {
  if (fd < 0) return;
  char path[4096];
  if (!sc_path_join(path, sizeof path, dir, SC_LOCK_NAME)) unlink(path); /* while held: see sc_dir_lock */
  close(fd);
}
