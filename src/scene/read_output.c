/* The output section: the directory (default out/NAME), the format,
 * whether a 2D run writes its whole field, and how often it checkpoints. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "reader.h"

sc_status sc_read_output(sc_read_ctx *c, sc_scene *s) {
  sc_config *cfg = &s->cfg;
  sc_ynode *out = sc_ynode_get(s->tree, "output");
  sc_ynode *dir = sc_ynode_get(out, "dir");
  if (!dir) {
    const size_t len = strlen(cfg->name) + 8;
    char *buf = malloc(len);
    if (!buf) return FAIL_AT(c, out, "out of memory");
    snprintf(buf, len, "out/%s", cfg->name);
    dir = sc_ynode_new_scalar(buf, "default", out->line, out->col);
    free(buf);
    if (!dir || sc_ynode_put(out, "dir", dir)) return FAIL_AT(c, out, "out of memory");
  }
  if (!dir->text[0]) return FAIL_AT(c, dir, "output.dir must not be empty");
  cfg->out_dir = dir->text;
  const char *format = sc_ynode_get(out, "format")->text;
  cfg->write_csv = strcmp(format, "netcdf") != 0;
  cfg->write_netcdf = strcmp(format, "csv") != 0;
  cfg->write_field = !strcmp(sc_ynode_get(out, "field")->text, "true");
  if (cfg->write_field && cfg->nx == 1)
    return FAIL_AT(c, sc_ynode_get(out, "field"), "output.field: true needs a 2D grid (grid.nx > 1); a column's field is column.csv");
  const sc_ynode *ck = sc_ynode_get(out, "checkpoint_every");
  cfg->checkpoint_every = ck ? sc_scene_num(out, "checkpoint_every") : 0;
  return SC_OK;
}
