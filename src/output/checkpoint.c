/* checkpoint.nc (docs/checkpoint.md): the NetCDF itself is written and read
 * by segcrush_netcdf.so (netcdf_checkpoint.c); here the CRC-32s, the
 * temporary name, fsync and rename that make a checkpoint whole or absent. */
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
