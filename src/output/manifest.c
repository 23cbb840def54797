#define _XOPEN_SOURCE 700 /* realpath */
#include "manifest.h"

#include <dirent.h>
#include <errno.h>
#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "writer.h"

#define MANIFEST "segcrush.manifest"

int sc_manifest_is_input(const char *dir, const char *name, const char *const *inputs, int n) {
  char path[4096];
  if (sc_path_join(path, sizeof path, dir, name)) return 0;
  char *real = realpath(path, NULL);
  if (!real) return 0;
  int hit = 0;
  for (int k = 0; k < n && !hit; k++) {
    if (!inputs[k]) continue;
    char *in = realpath(inputs[k], NULL);
    hit = in && !strcmp(in, real);
    free(in);
  }
  free(real);
  return hit;
}

void sc_manifest_clear(const char *dir, const char *const *inputs, int n) {
  char mpath[4096], line[4096], path[4096];
  if (sc_path_join(mpath, sizeof mpath, dir, MANIFEST)) return;
  FILE *f = fopen(mpath, "r");
  if (!f) return;
  while (fgets(line, sizeof line, f)) {
    line[strcspn(line, "\n")] = 0;
    /* only names inside dir: no absolute paths, no way up */
    if (!line[0] || line[0] == '/' || strstr(line, "..")) continue;
    if (sc_manifest_is_input(dir, line, inputs, n)) continue;
    if (!sc_path_join(path, sizeof path, dir, line)) remove(path);
  }
  fclose(f);
  remove(mpath);
}

/* 1 when name is already listed */
static int listed(const char *mpath, const char *name) {
  FILE *f = fopen(mpath, "r");
  char line[4096];
  int hit = 0;
  while (f && !hit && fgets(line, sizeof line, f)) {
    line[strcspn(line, "\n")] = 0;
    hit = !strcmp(line, name);
  }
  if (f) fclose(f);
  return hit;
}

int sc_manifest_foreign(const char *dir, const char *const *names, int n) {
  char mpath[4096], path[4096];
  if (sc_path_join(mpath, sizeof mpath, dir, MANIFEST)) return -1;
  for (int k = 0; k < n; k++) {
    struct stat st;
    if (!sc_path_join(path, sizeof path, dir, names[k]) && lstat(path, &st) == 0 && !listed(mpath, names[k])) return k;
  }
  return -1;
}

int sc_manifest_add(const char *dir, const char *const *names, int n, char *err, size_t errlen) {
  char mpath[4096];
  if (sc_path_join(mpath, sizeof mpath, dir, MANIFEST)) {
    snprintf(err, errlen, "%s: path too long", dir);
    return -1;
  }
  FILE *f = NULL;
  int bad = 0;
  for (int k = 0; k < n && !bad; k++) {
    if (listed(mpath, names[k])) continue;
    if (!f && !(f = fopen(mpath, "a"))) {
      snprintf(err, errlen, "%s: cannot write: %s", mpath, strerror(errno));
      return -1;
    }
    bad = fprintf(f, "%s\n", names[k]) < 0 || fflush(f) != 0;
  }
  if (f && fclose(f) != 0) bad = 1;
  if (bad) snprintf(err, errlen, "%s: write failed: %s", mpath, strerror(errno));
  return bad ? -1 : 0;
}

int sc_manifest_add_written_since(const char *dir, const char *sub, const struct timespec *since, char *err,
                                  size_t errlen) {
  char sdir[4096];
  if (sc_path_join(sdir, sizeof sdir, dir, sub)) {
    snprintf(err, errlen, "%s: path too long", dir);
    return -1;
  }
  DIR *d = opendir(sdir);
  if (!d) return 0;
  int rc = 0;
  for (struct dirent *e; !rc && (e = readdir(d));) {
    char path[4096], rel[4096];
    struct stat st;
    if (e->d_name[0] == '.' || sc_path_join(path, sizeof path, sdir, e->d_name) || stat(path, &st) || !S_ISREG(st.st_mode))
      continue;
    const int newer = st.st_mtim.tv_sec > since->tv_sec ||
                      (st.st_mtim.tv_sec == since->tv_sec && st.st_mtim.tv_nsec >= since->tv_nsec);
    if (!newer || sc_path_join(rel, sizeof rel, sub, e->d_name)) continue;
    const char *names[1] = {rel};
    rc = sc_manifest_add(dir, names, 1, err, errlen);
  }
  closedir(d);
  return rc;
}
