/* checkpoint.nc (docs/checkpoint.md): the NetCDF itself is written and read
 * by segcrush_netcdf.so (netcdf_checkpoint.c); here the CRC-32s, the
 * temporary name, fsync and rename that make a checkpoint whole or absent,
 * and the trailer after the NetCDF-4 bytes: a CRC-32 of the whole file,
 * verified before NetCDF (HDF5) opens it, as HDF5 crashes or hangs on some
 * damaged files instead of failing. */
#include "checkpoint.h"

#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>
#include <zlib.h>

#include "netcdf.h"
#include "netcdf_module.h"
#include "writer.h"

/* "segcrush-crc32 CCCCCCCC LLLLLLLLLLLLLLLL\n": the CRC-32 and the length of
 * the bytes before it, in hex; HDF5 ignores bytes past its end */
#define TRAILER_MAGIC "segcrush-crc32 "
#define TRAILER_LEN 41
/* no checkpoint is larger (netcdf_checkpoint.c: 1 GiB a variable) */
#define MAX_FILE ((off_t)3 << 30)

/* the CRC-32 of the first len bytes of fd; 0 or -1 (errno set) */
static int fd_crc(int fd, off_t len, unsigned long *crc) {
  unsigned char buf[1 << 16];
  *crc = crc32(0L, Z_NULL, 0);
  for (off_t at = 0; at < len;) {
    const size_t want = len - at < (off_t)sizeof buf ? (size_t)(len - at) : sizeof buf;
    const ssize_t k = pread(fd, buf, want, at);
    if (k <= 0) {
      if (k == 0) errno = EIO;
      return -1;
    }
    *crc = crc32(*crc, buf, (uInt)k);
    at += k;
  }
  return 0;
}

/* The length of the NetCDF bytes before a well-formed trailer of fd (size
 * bytes), and the CRC it names; -1 when there is none. */
static off_t trailer(int fd, off_t size, unsigned long *crc) {
  char t[TRAILER_LEN + 1];
  if (size < TRAILER_LEN || pread(fd, t, TRAILER_LEN, size - TRAILER_LEN) != TRAILER_LEN) return -1;
  t[TRAILER_LEN] = 0;
  unsigned long c;
  unsigned long long len;
  char end;
  const size_t m = strlen(TRAILER_MAGIC);
  for (size_t i = m; i < TRAILER_LEN - 1; i++) /* exactly as written: lower-case hex digits, one space */
    if (i == m + 8 ? t[i] != ' ' : !((t[i] >= '0' && t[i] <= '9') || (t[i] >= 'a' && t[i] <= 'f'))) return -1;
  if (strncmp(t, TRAILER_MAGIC, m) || t[TRAILER_LEN - 1] != '\n' ||
      sscanf(t + strlen(TRAILER_MAGIC), "%8lx %16llx%c", &c, &len, &end) != 3 || end != '\n' ||
      len != (unsigned long long)(size - TRAILER_LEN))
    return -1;
  *crc = c;
  return (off_t)len;
}

/* Puts the trailer after path's NetCDF bytes (replacing one it has). 0, or
 * -1 with errno set. */
static int seal_file(const char *path) {
  const int fd = open(path, O_RDWR);
  struct stat st;
  if (fd < 0) return -1;
  unsigned long crc;
  int rc = fstat(fd, &st);
  off_t len = rc ? -1 : trailer(fd, st.st_size, &crc);
  if (!rc && len < 0) len = st.st_size;
  char t[TRAILER_LEN + 1];
  if (!rc) rc = fd_crc(fd, len, &crc);
  if (!rc) {
    snprintf(t, sizeof t, "%s%08lx %016llx\n", TRAILER_MAGIC, crc & 0xffffffffUL, (unsigned long long)len);
    rc = pwrite(fd, t, TRAILER_LEN, len) == TRAILER_LEN && ftruncate(fd, len + TRAILER_LEN) == 0 ? 0 : -1;
  }
  const int e = errno;
  close(fd);
  errno = e;
  return rc;
}

/* 0 when path ends with a trailer whose CRC-32 its bytes have; -1 with err set */
static int verify_file(const char *path, char *err, size_t errlen) {
  const int fd = open(path, O_RDONLY | O_NONBLOCK);
  struct stat st;
  if (fd < 0 || fstat(fd, &st) || !S_ISREG(st.st_mode)) {
    snprintf(err, errlen, "%s: %s", path, fd < 0 ? strerror(errno) : "not a regular file, so not a checkpoint");
    if (fd >= 0) close(fd);
    return -1;
  }
  unsigned long want, have;
  const off_t len = st.st_size > MAX_FILE ? -1 : trailer(fd, st.st_size, &want);
  int rc = 0;
  if (len < 0) {
    snprintf(err, errlen, "%s: not a segcrush checkpoint, or one cut short: it does not end with its CRC-32 (\"%s...\")",
             path, TRAILER_MAGIC);
    rc = -1;
  } else if (fd_crc(fd, len, &have)) {
    snprintf(err, errlen, "%s: cannot read: %s", path, strerror(errno));
    rc = -1;
  } else if (have != want) {
    snprintf(err, errlen, "%s: the CRC-32 of the whole file does not match the one at its end; the checkpoint is corrupt",
             path);
    rc = -1;
  }
  close(fd);
  return rc;
}

int sc_checkpoint_seal(const char *path, int contents, char *err, size_t errlen) {
  if (contents) {
    const sc_netcdf_module *nc = sc_netcdf_module_load(path, err, errlen);
    if (!nc) return -1;
    /* HDF5 may cut the file back to its own end (dropping the trailer) or write over it */
    const int fd = open(path, O_RDWR);
    struct stat st;
    unsigned long crc;
    off_t len = fd >= 0 && fstat(fd, &st) == 0 ? trailer(fd, st.st_size, &crc) : -1;
    if (len >= 0 && ftruncate(fd, len) != 0) len = -1;
    if (fd >= 0) close(fd);
    if (nc->checkpoint_seal(path, err, errlen)) return -1;
  }
  if (seal_file(path)) {
    snprintf(err, errlen, "%s: cannot seal: %s", path, strerror(errno));
    return -1;
  }
  return 0;
}

unsigned long sc_crc32(const void *data, size_t len) {
  unsigned long crc = crc32(0L, Z_NULL, 0);
  const unsigned char *p = data;
  while (len > 0) { /* zlib takes lengths as uInt */
    const uInt chunk = len > (1u << 30) ? (1u << 30) : (uInt)len;
    crc = crc32(crc, p, chunk);
    p += chunk;
    len -= chunk;
  }
  return crc;
}

int sc_checkpoint_write(const char *dir, sc_checkpoint *ck, char *err, size_t errlen) {
  char tmp[4096], path[4096];
  if (sc_path_join(path, sizeof path, dir, "checkpoint.nc") || sc_path_join(tmp, sizeof tmp, dir, "checkpoint.nc.tmp")) {
    snprintf(err, errlen, "%s: path too long", dir);
    return -1;
  }
  const sc_netcdf_module *nc = sc_netcdf_module_load(path, err, errlen);
  if (!nc) return -1;
  ck->state_crc = sc_crc32(ck->y, (size_t)ck->ncells * ck->m * sizeof *ck->y);
  ck->scene_crc = sc_crc32(ck->scene_text, strlen(ck->scene_text));
  if (nc->checkpoint_write(tmp, ck, err, errlen)) goto fail;
  if (seal_file(tmp)) {
    snprintf(err, errlen, "%s: cannot write its CRC-32: %s", tmp, strerror(errno));
    goto fail;
  }
  if (sc_sync_path(tmp, 0)) {
    snprintf(err, errlen, "%s: fsync failed: %s", tmp, strerror(errno));
    goto fail;
  }
  if (rename(tmp, path)) {
    snprintf(err, errlen, "%s: cannot rename to %s: %s", tmp, path, strerror(errno));
    goto fail;
  }
  sc_sync_path(dir, 1); /* the rename itself; a file system that cannot sync a directory loses nothing else */
  return 0;
fail:
  remove(tmp);
  return -1;
}

int sc_checkpoint_read(const char *path, sc_checkpoint *ck, char *err, size_t errlen) {
  memset(ck, 0, sizeof *ck);
  struct stat st;
  if (stat(path, &st)) {
    snprintf(err, errlen, "%s: no checkpoint (%s); a run writes one with output.checkpoint_every or when a signal stops it",
             path, strerror(errno));
    return -1;
  }
  if (!S_ISREG(st.st_mode)) { /* a FIFO would block NetCDF's open */
    snprintf(err, errlen, "%s: not a regular file, so not a checkpoint", path);
    return -1;
  }
  if (verify_file(path, err, errlen)) return -1;
  const sc_netcdf_module *nc = sc_netcdf_module_load(path, err, errlen);
  if (!nc || nc->checkpoint_read(path, ck, err, errlen)) return -1;
  if (sc_crc32(ck->y, (size_t)ck->ncells * ck->m * sizeof *ck->y) != ck->state_crc) {
    snprintf(err, errlen, "%s: the state's CRC-32 does not match the one stored with it; the checkpoint is corrupt", path);
    return -1;
  }
  if (sc_crc32(ck->scene_text, strlen(ck->scene_text)) != ck->scene_crc) {
    snprintf(err, errlen, "%s: the scene text's CRC-32 does not match the one stored with it; the checkpoint is corrupt", path);
    return -1;
  }
  return 0;
}

void sc_checkpoint_free(sc_checkpoint *ck) {
  free(ck->y);
  free(ck->mass0);
  free(ck->armed);
  free(ck->gprev);
  free((char *)ck->scene_text);
  memset(ck, 0, sizeof *ck);
}
