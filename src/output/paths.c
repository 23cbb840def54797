/* Paths of output files (paths.h). Also built into segcrush_plot.so. */
#include "paths.h"

#include <errno.h>
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>
#include <fcntl.h>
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
