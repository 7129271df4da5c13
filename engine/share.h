#pragma once
/* The shared settle (settle.share_dir): the points of a study that differ only in the grains'
 * material, the press, the fall or the jet start from one settled pile per geometry and seed,
 * made once with the scene file's own material and kept in settle.share_dir; each run then
 * settles that pile again with its own material (settle.min_time, then at rest) before it
 * presses. This file says which keys a point may change, which scene the pile is settled from
 * and what it is called; process.c makes it. doc/time-to-result.md, "One settle per study",
 * says what sharing costs in the result. */

#include <stdbool.h>
#include <stddef.h>

#include "scene.h"

/* Whether the key (a name or an alias) may differ between runs that share a pile: its row in the
 * key table says so (JS_KEY_PER_POINT): a material key (grain, wall, contact, the ball's
 * friction) or one the settle never reads (press, fall, jet, output, run.time, process.height,
 * process.cache_dir, settle.share_dir). */
bool js_share_point_key(const char *key_name);

/* The scene the shared pile is settled from: scene's file with those of its overrides that
 * are not point keys (the geometry, the fill, the seed, the numerics stay the run's). It has
 * no share or cache of its own and writes no checkpoint or snapshot. The caller frees *base
 * with js_scene_free after success. */
js_status js_share_open_base(const js_scene *scene, js_scene *base, js_error *err);

/* The pile's path in scene's settle.share_dir: a hash of the base scene's preparation keys,
 * the engine version and the file's format, so that no other set-up or version reuses it. */
js_status js_share_pile_path(const js_scene *scene, const js_config *base, char *path, size_t len,
                             js_error *err);
