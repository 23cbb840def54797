/* solver.dt: auto for heun (docs/scenes.md): the largest step below
 * SC_AUTO_DT_SAFETY times heun's estimated explicit stability limit on the
 * initial state (the estimate the pre-flight check uses, simulate.c) that
 * divides time.output_dt into whole steps; t_end is a whole multiple of
 * output_dt (the scene reader demands it), so every output time is a whole
 * number of steps. The chosen dt replaces `auto` in the scene's tree, so
 * scene.resolved.yaml records it and a run of that file is bit-identical. */
#ifndef SC_AUTO_DT_H
#define SC_AUTO_DT_H

#include "scene/scene.h"

#define SC_AUTO_DT_SAFETY 0.9

/* Resolves solver.dt: auto in place; SC_OK when there is none. SC_ERR_SCENE
 * (file:line:col) when no usable step exists, SC_ERR_RUN when memory runs out. */
sc_status sc_scene_resolve_dt(sc_scene *scene, char *err, size_t errlen);

#endif
