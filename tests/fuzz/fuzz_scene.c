/* libFuzzer target: the scene parser (sc_scene_load_text: libyaml through
 * src/scene/ynode.c, the key table, every section's reader, --set
 * overrides and the run description built from them).
 *
 * The input is a scene file's text. Leading lines "#set key.path=value"
 * (YAML comments, so a scene stays a scene) are passed as --set overrides
 * too, at most 8. Files a scene names (velocity.file, initial.field) are
 * resolved against the working directory; scripts/sanitize runs the target
 * in a directory holding the CSV files of cases/. docs/fuzzing.md. */
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include <segcrush/segcrush.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  char *text = malloc(size + 1);
  if (!text) return 0;
  memcpy(text, data, size);
  text[size] = 0;
  const char *sets[8];
  size_t nsets = 0;
  char *p = text, *const end = text + size;
  while (nsets < 8 && (size_t)(end - p) > 5 && !memcmp(p, "#set ", 5)) {
    char *nl = memchr(p, '\n', (size_t)(end - p));
    if (!nl) break;
    *nl = 0;
    sets[nsets++] = p + 5;
    p = nl + 1;
  }
  sc_scene *scene = NULL;
  char err[2048];
  err[0] = 0;
  const sc_status st = sc_scene_load_text(p, (size_t)(end - p), "fuzz.yaml", sets, nsets, &scene, err, sizeof err);
  if (st == SC_OK) {
    /* what callers ask of a loaded scene */
    if (!sc_scene_name(scene) || !sc_scene_output_dir(scene)) abort();
    double C, D, P0;
    (void)sc_scene_groups(scene, &C, &D, &P0);
    if (sc_scene_species(scene) < 2 || sc_scene_cells(scene) < 1 || sc_scene_columns(scene) < 1) abort();
    sc_scene_free(&scene);
    if (scene) abort();
  } else if (scene || !err[0] || !memchr(err, 0, sizeof err)) {
    abort(); /* a refusal leaves no scene and always says why */
  }
  free(text);
  return 0;
}
