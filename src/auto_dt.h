/* solver.dt: auto for heun (docs/scenes.md): the largest step below
 * solver.dt_safety (default 0.9) times heun's explicit stability bound over
 * every state the run can reach (sc_operator_explicit_bound: the simplex,
 * the largest shear-rate factor and velocity over the run) that divides
 * time.output_dt and every breakage event time into whole steps; t_end is
 * a whole multiple of output_dt (the scene reader demands it), so every
 * output and event time is a whole number of steps. It is resolved after
 * loading and before the pre-flight checks read dt. The chosen dt replaces
 * `auto` in the scene's tree, so scene.resolved.yaml records it and a run
 * of that file is bit-identical. */
#ifndef SC_AUTO_DT_H
#define SC_AUTO_DT_H

#include "scene/scene.h"

/* Resolves solver.dt: auto in place; SC_OK when there is none. SC_ERR_SCENE
 * (file:line:col) when no usable step exists, SC_ERR_RUN when memory runs out. */
sc_status sc_scene_resolve_dt(sc_scene *scene, char *err, size_t errlen);

#endif
