/* JSON files through jansson (summary.json, workprec.json): every value is
 * encoded by the library; a non-finite number, which JSON cannot hold,
 * becomes null and is named in a "notes" object. */
#ifndef SC_JSON_H
#define SC_JSON_H

#include <jansson.h>
#include <stddef.h>

/* v as a JSON real; null when v is not finite, with notes[name] saying what it was. */
json_t *sc_json_real(double v, const char *name, json_t *notes);

/* Writes root (an object) to path through path.tmp and a rename, one
 * top-level key per line and each value on that line, as the files have
 * always looked (scripts read them with grep). Reals at 17 significant
 * digits. Steals root. 0, or -1 with err naming the file and the cause. */
int sc_json_write_file(const char *path, json_t *root, char *err, size_t errlen);

#endif
