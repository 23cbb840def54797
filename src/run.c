/* segcrush run: the simulation with its outputs written to files. The
 * output directory is created only after the scene and the pre-flight
 * checks have passed, so a bad scene leaves nothing behind. */
#include <stdlib.h>
#include <string.h>

#include "output/writer.h"
#include "simulate.h"

static int column_sink(void *ctx, double t, const double *phi, char *err, size_t errlen) {
  return sc_column_write(ctx, t, phi, err, errlen);
}

sc_status sc_run(const sc_scene *scene, const sc_run_options *options, sc_run_report *report, char *err,
                 size_t errlen) {
  const sc_config *c = sc_scene_config(scene);
  memset(report, 0, sizeof *report);
  /* pre-flight first: nothing is written for a refused scene */
  const sc_status pre = sc_scene_check(scene, &report->heun_dt_limit, err, errlen);
  if (pre) {
    report->status = pre;
    return pre;
  }
  if (sc_mkdir_p(c->out_dir, err, errlen)) return SC_ERR_IO;
  char path[4096];
  if (sc_path_join(path, sizeof path, c->out_dir, "scene.resolved.yaml") ||
      sc_ynode_emit(scene->tree, path, err, errlen))
    return SC_ERR_IO;
  sc_column_writer col = {0};
  if (sc_column_open(&col, c->out_dir, c, err, errlen)) return SC_ERR_IO;
  char terms[256] = "";
  double *drift = calloc((size_t)c->n, sizeof *drift);
  if (!drift) {
    sc_column_close(&col, err, errlen);
    snprintf(err, errlen, "out of memory");
    return SC_ERR_RUN;
  }
  sc_status st = sc_simulate(scene, options, column_sink, &col, report, terms, sizeof terms, drift, err, errlen);
  char cerr[512];
  if (sc_column_close(&col, cerr, sizeof cerr) && st == SC_OK) {
    st = SC_ERR_IO;
    snprintf(err, errlen, "%s", cerr);
  }
  report->status = st;
  const sc_summary sum = {c, terms, report, drift};
  if (sc_summary_write(c->out_dir, &sum, cerr, sizeof cerr) && st == SC_OK) {
    st = SC_ERR_IO;
    snprintf(err, errlen, "%s", cerr);
  }
  report->status = st;
  free(drift);
  return st;
}
