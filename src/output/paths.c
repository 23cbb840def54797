/* Paths of output files (paths.h). Also built into segcrush_plot.so. */
#define _XOPEN_SOURCE 700 /* realpath */
#include "paths.h"

#include <errno.h>
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>
#include <fcntl.h>
#include <stdlib.h>
#include <pwd.h>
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

int sc_out_dir_dangerous(const char *dir, char *what, size_t len) {
  char *real = realpath(dir, NULL);
  if (!real) return 0;
  int hit = 0;
  if (!strcmp(real, "/")) {
    hit = 1;
    snprintf(what, len, "the file system's root");
  }
  const struct passwd *pw = getpwuid(getuid());
  const char *homes[2] = {getenv("HOME"), pw ? pw->pw_dir : NULL};
  for (int k = 0; k < 2 && !hit; k++) {
    char *home = homes[k] && homes[k][0] ? realpath(homes[k], NULL) : NULL;
    if (home) {
      const size_t n = strlen(real);
      if (!strcmp(real, home)) hit = 1, snprintf(what, len, "the home directory");
      else if (!strncmp(real, home, n) && home[n] == '/') hit = 1, snprintf(what, len, "above the home directory %s", home);
    }
    free(home);
  }
  free(real);
  return hit;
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
      char pid[32], had[32];
      const ssize_t k = a.st_size < (off_t)sizeof had ? pread(fd, had, sizeof had, 0) : -1;
      int ours = k >= 0;
      for (ssize_t i = 0; i < k; i++) ours &= (had[i] >= '0' && had[i] <= '9') || (had[i] == '\n' && i == k - 1);
      if (!ours) { /* not a pid: a file of the user's of that name */
        snprintf(err, errlen, "%s: exists and is not a lock segcrush left (it holds more than a pid); move it", path);
        close(fd);
        return -2;
      }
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

FILE *sc_fopen_regular(const char *path, const char *mode, size_t max_bytes, const char *what, char *err,
                       size_t errlen) {
  const int rw = strchr(mode, '+') != NULL;
  const int fd = open(path, (rw ? O_RDWR : O_RDONLY) | O_NONBLOCK | O_NOCTTY | O_CLOEXEC);
  if (fd < 0) {
    snprintf(err, errlen, "%s: cannot open the %s: %s", path, what, strerror(errno));
    return NULL;
  }
  struct stat st;
  const char *kind = NULL;
  if (fstat(fd, &st) != 0) kind = "a file that cannot be examined";
  else if (S_ISFIFO(st.st_mode)) kind = "a FIFO";
  else if (S_ISDIR(st.st_mode)) kind = "a directory";
  else if (S_ISCHR(st.st_mode) || S_ISBLK(st.st_mode)) kind = "a device";
  else if (S_ISSOCK(st.st_mode)) kind = "a socket";
  else if (!S_ISREG(st.st_mode)) kind = "not a regular file";
  if (kind) {
    snprintf(err, errlen, "%s: the %s is %s; it must be a regular file", path, what, kind);
    close(fd);
    return NULL;
  }
  if (max_bytes && (unsigned long long)st.st_size > max_bytes) {
    snprintf(err, errlen, "%s: the %s is larger than %zu MiB (%lld bytes)", path, what, max_bytes >> 20,
             (long long)st.st_size);
    close(fd);
    return NULL;
  }
  const int flags = fcntl(fd, F_GETFL);
  FILE *f = flags == -1 || fcntl(fd, F_SETFL, flags & ~O_NONBLOCK) == -1 ? NULL : fdopen(fd, mode);
  if (!f) {
    snprintf(err, errlen, "%s: cannot open the %s: %s", path, what, strerror(errno));
    close(fd);
  }
  return f;
}

/* the length of the valid UTF-8 sequence at s (of at most n bytes), 0 if none */
static size_t utf8_length(const unsigned char *s, size_t n) {
  size_t k = s[0] >= 0xf0 && s[0] <= 0xf4 ? 4 : s[0] >= 0xe0 ? 3 : s[0] >= 0xc2 && s[0] < 0xe0 ? 2 : 0;
  if (!k || k > n) return 0;
  for (size_t i = 1; i < k; i++)
    if ((s[i] & 0xc0) != 0x80) return 0;
  if (k == 3 && ((s[0] == 0xe0 && s[1] < 0xa0) || (s[0] == 0xed && s[1] >= 0xa0))) return 0; /* overlong, surrogate */
  if (k == 4 && ((s[0] == 0xf0 && s[1] < 0x90) || (s[0] == 0xf4 && s[1] >= 0x90))) return 0;
  return k;
}

char *sc_escape_text(char *buf, size_t len, const char *s, size_t n) {
  const unsigned char *u = (const unsigned char *)s;
  size_t o = 0;
  for (size_t i = 0; i < n && u[i]; i++) {
    char piece[8];
    size_t k = u[i] >= 0x80 ? utf8_length(u + i, n - i) : 0, w;
    if (k) {
      memcpy(piece, u + i, k);
      w = k;
      i += k - 1;
    } else if (u[i] >= 0x20 && u[i] < 0x7f) {
      piece[0] = (char)u[i];
      w = 1;
    } else {
      w = (size_t)snprintf(piece, sizeof piece, "\\x%02x", u[i]);
    }
    if (len < 4) break;
    if (o + w + 4 > len) { /* o + 4 <= len always: room for "..." and the NUL */
      memcpy(buf + o, "...", 3);
      o += 3;
      break;
    }
    memcpy(buf + o, piece, w);
    o += w;
  }
  if (len) buf[o] = 0;
  return buf;
}

static int utf8_continuation(char c) { return ((unsigned char)c & 0xC0) == 0x80; }

int sc_utf8_prefix(const char *s, size_t max) {
  size_t n = 0;
  while (n < max && s[n]) n++;
  if (n < max || !s[n]) return (int)n; /* not cut */
  /* s[n] continues a character: cut before its first byte */
  for (int back = 0; back < 3 && n > 0 && utf8_continuation(s[n]); back++) n--;
  return (int)n;
}

int sc_utf8_char_len(const char *p) {
  const unsigned char c = (unsigned char)*p;
  const int want = c < 0xC0 ? 1 : c < 0xE0 ? 2 : c < 0xF0 ? 3 : 4;
  int k = 1;
  while (k < want && utf8_continuation(p[k])) k++;
  return k == want ? want : 1;
}

void sc_utf8_trim(char *s) {
  const size_t n = strlen(s);
  size_t j = n;
  while (j > 0 && n - j < 3 && utf8_continuation(s[j - 1])) j--;
  if (j == 0) return;
  const unsigned char lead = (unsigned char)s[j - 1];
  const size_t want = lead < 0xC0 ? 1 : lead < 0xE0 ? 2 : lead < 0xF0 ? 3 : 4;
  if (n - (j - 1) < want) s[j - 1] = 0;
}
