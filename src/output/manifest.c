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

/* A manifest line "kept\tNAME" is a picture segcrush plot --out put there:
 * segcrush's own (never a user's file), but not the run's to remove. */
#define KEPT "kept\t"
static const char *entry_name(const char *line) {
  return strncmp(line, KEPT, sizeof KEPT - 1) ? line : line + sizeof KEPT - 1;
}

void sc_manifest_clear(const char *dir, const char *const *inputs, int n) {
  char mpath[4096], line[4096], path[4096];
  if (sc_path_join(mpath, sizeof mpath, dir, MANIFEST)) return;
  FILE *f = fopen(mpath, "r");
  if (!f) return;
  char *kept = NULL; /* the kept lines, written back */
  size_t nkept = 0;
  while (fgets(line, sizeof line, f)) {
    line[strcspn(line, "\n")] = 0;
    if (entry_name(line) != line) {
      char *k = realloc(kept, nkept + strlen(line) + 2);
      if (k) nkept += (size_t)sprintf((kept = k) + nkept, "%s\n", line);
      continue;
    }
    /* only names inside dir: no absolute paths, no way up */
    if (!line[0] || line[0] == '/' || strstr(line, "..")) continue;
    if (sc_manifest_is_input(dir, line, inputs, n)) continue;
    if (!sc_path_join(path, sizeof path, dir, line)) remove(path);
  }
  fclose(f);
  FILE *w = nkept ? fopen(mpath, "w") : NULL;
  if (w) {
    fwrite(kept, 1, nkept, w);
    fclose(w);
  } else {
    remove(mpath);
  }
  free(kept);
}

/* 1 when name is already listed */
static int listed(const char *mpath, const char *name) {
  FILE *f = fopen(mpath, "r");
  char line[4096];
  int hit = 0;
  while (f && !hit && fgets(line, sizeof line, f)) {
    line[strcspn(line, "\n")] = 0;
    hit = !strcmp(entry_name(line), name);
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

static int add_names(const char *dir, const char *const *names, int n, int keep, char *err, size_t errlen) {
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
    bad = fprintf(f, "%s%s\n", keep ? KEPT : "", names[k]) < 0 || fflush(f) != 0;
  }
  if (f && fclose(f) != 0) bad = 1;
  if (bad) snprintf(err, errlen, "%s: write failed: %s", mpath, strerror(errno));
  return bad ? -1 : 0;
}

int sc_manifest_add(const char *dir, const char *const *names, int n, char *err, size_t errlen) {
  return add_names(dir, names, n, 0, err, errlen);
}

/* 1 when dir's manifest lists a run's files (scene.resolved.yaml) but
 * nothing under plots/ (a run now lists plots/ itself): a run directory of a
 * version whose segcrush plot did not list its pictures, so the plots/ files
 * under the names segcrush draws there are its own. */
static int unlisted_pictures(const char *dir) {
  char mpath[4096], line[4096];
  if (sc_path_join(mpath, sizeof mpath, dir, MANIFEST)) return 0;
  FILE *f = fopen(mpath, "r");
  int run = 0, pictures = 0;
  while (f && fgets(line, sizeof line, f)) {
    line[strcspn(line, "\n")] = 0;
    const char *name = entry_name(line);
    run |= !strcmp(name, "scene.resolved.yaml");
    pictures |= !strncmp(name, "plots/", 6);
  }
  if (f) fclose(f);
  return run && !pictures;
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
  int keep; /* listed as kept (a later run leaves them) */
  int legacy; /* unlisted_pictures(dir) */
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
      if (sc_manifest_foreign(p->dir, names, 1) == 0 && !(p->legacy && !strncmp(name, "plots/", 6))) {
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
    if ((slash && sc_mkdir_p(parent, p->err, p->errlen)) || add_names(p->dir, names, 1, p->keep, p->err, p->errlen)) {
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

int sc_manifest_place(const char *dir, const char *sub, const char *stage, int keep, char *err, size_t errlen) {
  placing p = {dir, sub ? sub : "", stage, 0, keep, unlisted_pictures(dir), err, errlen};
  int rc = place_tree(&p, ".", 0);
  if (!rc) {
    p.move = 1;
    rc = place_tree(&p, ".", 0);
  }
  sc_manifest_unstage(stage);
  return rc;
}

int sc_manifest_within(const char *dir, const char *path, char *rel, size_t len) {
  char head[4096], tail[4096] = "";
  if (snprintf(head, sizeof head, "%s", path) >= (int)sizeof head) return 0;
  /* path need not exist yet: the real path of its longest existing head, then the rest */
  char *real = NULL;
  while (!(real = realpath(head[0] ? head : ".", NULL))) {
    char *slash = strrchr(head, '/');
    const char *last = slash ? slash + 1 : head;
    char t[4096];
    if (!strcmp(last, "..") || !strcmp(last, ".") || !head[0]) return 0;
    if (snprintf(t, sizeof t, "%s%s%s", last, tail[0] ? "/" : "", tail) >= (int)sizeof t) return 0;
    memcpy(tail, t, sizeof tail);
    if (slash) *slash = 0;
    else head[0] = 0;
    if (slash == head) {
      head[0] = '/', head[1] = 0; /* an absolute path's root */
    }
  }
  char *rdir = realpath(dir, NULL);
  const size_t n = rdir ? strlen(rdir) : 0;
  char full[8200];
  snprintf(full, sizeof full, "%s%s%s", real, tail[0] ? "/" : "", tail);
  int in = rdir && !strncmp(full, rdir, n) && (full[n] == 0 || full[n] == '/' || (n == 1 && rdir[0] == '/'));
  if (in) {
    const char *r = full + n + (full[n] == '/');
    if (n == 1) r = full + 1;
    in = snprintf(rel, len, "%s", r) < (int)len;
  }
  free(real);
  free(rdir);
  return in;
}
