/* libFuzzer target: the sweep reader (sc_sweep_load, src/scene/read_sweep.c:
 * the sweep file, its vary lists, combine, labels, members and plot, every
 * member scene loaded from the base scene with its values). The input is a
 * sweep file's text, written to fuzz-sweep.yaml in the working directory so
 * that its base scene is found there (scripts/sanitize puts base.yaml and
 * cases/thesis/batch_base.yaml beside it; sweep_seeds/ has seeds). At most
 * 200 members are loaded (the check callback stops the load there), as each
 * is a whole scene. A loaded sweep is checked for what it promises, and its
 * last member's scene is built again as a run would.
 * docs/fuzzing.md. */
#include <fcntl.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "scene/sweep.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

#define MAX_LOADED 200

static int fd = -1;
static size_t loaded;

static sc_status count_member(sc_scene **scene, char *err, size_t errlen) {
  (void)scene;
  if (++loaded <= MAX_LOADED) return SC_OK;
  snprintf(err, errlen, "fuzz: more than %d members", MAX_LOADED);
  return SC_ERR_SCENE;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  if (fd < 0 && (fd = open("fuzz-sweep.yaml", O_RDWR | O_CREAT | O_TRUNC, 0644)) < 0) abort();
  if (ftruncate(fd, 0) || (size && pwrite(fd, data, size, 0) != (ssize_t)size)) abort();
  loaded = 0;
  sc_sweep *sw = NULL;
  char err[4096];
  err[0] = 0;
  const sc_status st = sc_sweep_load("fuzz-sweep.yaml", NULL, 0, "fuzz-out", count_member, &sw, err, sizeof err);
  if (st == SC_OK) {
    if (!sw || !sw->name || !sw->out_dir || sw->nmembers < 1 || !sw->members) abort();
    for (size_t i = 0; i < sw->nmembers; i++) {
      const sc_sweep_member *m = &sw->members[i];
      if (!m->name || !m->dir || !m->values || !m->labels || strchr(m->name, '/') || !strcmp(m->name, "..") ||
          !strcmp(m->name, "."))
        abort();
      for (size_t k = 0; k < sw->nkeys; k++)
        if (!m->values[k] || !m->labels[k]) abort();
      for (size_t j = 0; j < i; j++)
        if (!strcmp(sw->members[j].name, m->name)) abort(); /* one directory each */
    }
    if (sw->plot_rows >= (int)sw->nkeys || sw->plot_cols >= (int)sw->nkeys) abort();
    /* a member's scene built again when it runs is the one validated: same directory, no error */
    loaded = 0;
    sc_scene *scene = NULL;
    const sc_sweep_member *last = &sw->members[sw->nmembers - 1];
    if (sc_sweep_member_scene(sw, sw->nmembers - 1, &scene, err, sizeof err) ||
        strcmp(sc_scene_output_dir(scene), last->dir))
      abort();
    sc_scene_free(&scene);
    sc_sweep_free(&sw);
  } else if (sw || !err[0]) {
    abort();
  }
  return 0;
}
