#include "json.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

json_t *sc_json_real(double v, const char *name, json_t *notes) {
  if (isfinite(v)) return json_real(v);
  if (notes)
    json_object_set_new(notes, name,
                        json_string(isnan(v) ? "not a number" : v > 0 ? "+infinity" : "-infinity"));
  return json_null();
}

int sc_json_write_file(const char *path, json_t *root, char *err, size_t errlen) {
  char tmp[4200];
  snprintf(tmp, sizeof tmp, "%s.tmp", path);
  FILE *f = fopen(tmp, "w");
  if (!f) {
    snprintf(err, errlen, "%s: cannot write: %s", tmp, strerror(errno));
    json_decref(root);
    return -1;
  }
  int bad = fputs("{\n", f) < 0;
  const char *key;
  json_t *value;
  size_t k = 0, n = json_object_size(root);
  json_object_foreach(root, key, value) {
    json_t *jkey = json_string(key);
    char *ks = jkey ? json_dumps(jkey, JSON_ENCODE_ANY) : NULL;
    char *vs = json_dumps(value, JSON_ENCODE_ANY | JSON_REAL_PRECISION(17));
    if (!ks || !vs) bad = 1;
    else bad |= fprintf(f, "  %s: %s%s\n", ks, vs, ++k < n ? "," : "") < 0;
    free(ks);
    free(vs);
    json_decref(jkey);
  }
  bad |= fputs("}\n", f) < 0;
  const int e = errno;
  bad |= ferror(f);
  bad |= fclose(f) != 0;
  json_decref(root);
  if (bad || rename(tmp, path) != 0) {
    snprintf(err, errlen, "%s: cannot write: %s", path, strerror(bad ? (e ? e : EIO) : errno));
    remove(tmp);
    return -1;
  }
  return 0;
}
