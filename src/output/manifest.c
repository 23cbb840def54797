#define _XOPEN_SOURCE 700 /* realpath */
#include "manifest.h"

#include <dirent.h>
#include <errno.h>
#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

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

/* ---- pictures through a staging directory ---- */

int sc_manifest_stage(const char *dir, char *stage, size_t len, char *err, size_t errlen) {
  if (sc_mkdir_p(dir, err, errlen)) return -1;
  if (sc_path_join(stage, len, dir, ".segcrush-pictures-XXXXXX")) {
    snprintf(err, errlen, "%s: path too long", dir);
    return -1;
  }
  if (!mkdtemp(stage)) {
    snprintf(err, errlen, "%s: cannot make a directory to draw in: %s", dir, strerror(errno));
    return -1;
  }
  return 0;
}

typedef struct placing {
  const char *dir, *sub, *stage;
  int move; /* 0: only check the names; 1: move them */
  char *err;
  size_t errlen;
} placing;

/* Each regular file under stage/rel (at most 3 levels down), checked or moved. */
static int place_tree(placing *p, const char *rel, int depth) {
  char from[4096];
  if (sc_path_join(from, sizeof from, p->stage, rel)) return -1;
  DIR *d = opendir(from);
  if (!d) return 0;
  int rc = 0;
  for (struct dirent *e; !rc && (e = readdir(d));) {
    if (!strcmp(e->d_name, ".") || !strcmp(e->d_name, "..")) continue;
    char r[4096], src[4096], name[4096], to[4096];
    struct stat st;
    if (sc_path_join(r, sizeof r, rel, e->d_name) || sc_path_join(src, sizeof src, p->stage, r) || lstat(src, &st))
      continue;
    if (S_ISDIR(st.st_mode)) {
      if (depth < 3) rc = place_tree(p, r, depth + 1);
      continue;
    }
    if (!S_ISREG(st.st_mode)) continue;
    /* the name in dir (and its manifest) */
    const char *rr = r[0] == '.' && r[1] == '/' ? r + 2 : r;
    if ((p->sub[0] ? sc_path_join(name, sizeof name, p->sub, rr) : (snprintf(name, sizeof name, "%s", rr), 0)) ||
        sc_path_join(to, sizeof to, p->dir, name)) {
      snprintf(p->err, p->errlen, "%s: path too long", p->dir);
      rc = -1;
      break;
    }
    const char *names[1] = {name};
    if (!p->move) {
      if (sc_manifest_foreign(p->dir, names, 1) == 0) {
        snprintf(p->err, p->errlen,
                 "%s is not a file segcrush wrote (%s/segcrush.manifest does not list it), and the pictures would "
                 "write over it; move it or draw them elsewhere (--out)",
                 to, p->dir);
        rc = -2;
      }
      continue;
    }
    char parent[4096];
    snprintf(parent, sizeof parent, "%s", to);
    char *slash = strrchr(parent, '/');
    if (slash) *slash = 0;
    if ((slash && sc_mkdir_p(parent, p->err, p->errlen)) || sc_manifest_add(p->dir, names, 1, p->err, p->errlen)) {
      rc = -1;
    } else if (rename(src, to)) {
      snprintf(p->err, p->errlen, "%s: cannot move into place: %s", to, strerror(errno));
      rc = -1;
    }
  }
  closedir(d);
  return rc;
}

/* Removes stage/rel and everything under it (3 levels, as drawn). */
static void remove_tree(const char *path, int depth) {
  DIR *d = opendir(path);
  if (d) {
    for (struct dirent *e; (e = readdir(d));) {
      char sub[4096];
      struct stat st;
      if (!strcmp(e->d_name, ".") || !strcmp(e->d_name, "..") || sc_path_join(sub, sizeof sub, path, e->d_name) ||
          lstat(sub, &st))
        continue;
      if (S_ISDIR(st.st_mode)) {
        if (depth < 3) remove_tree(sub, depth + 1);
      } else {
        remove(sub);
      }
    }
    closedir(d);
  }
  rmdir(path);
}

void sc_manifest_unstage(const char *stage) {
  if (stage && stage[0]) remove_tree(stage, 0);
}

int sc_manifest_place(const char *dir, const char *sub, const char *stage, char *err, size_t errlen) {
  placing p = {dir, sub ? sub : "", stage, 0, err, errlen};
  int rc = place_tree(&p, ".", 0);
  if (!rc) {
    p.move = 1;
    rc = place_tree(&p, ".", 0);
  }
  sc_manifest_unstage(stage);
  return rc;
}
