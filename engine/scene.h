#pragma once
/* A scene: an INI file of keys (keys.c), plus command-line overrides, resolved into a
 * validated js_config. */

#include "config.h"
#include "error.h"

typedef struct {
  js_config cfg;
  char path[JS_PATH_MAX];
  char *text;           /* the scene file's bytes, NUL-terminated (owned) */
  char *overrides;      /* the --set overrides as "k=v\n" lines, in order (owned) */
  unsigned char *given; /* per key of the table (js_keys): set by the file or an override (owned) */
} js_scene;

/* Loads path (no cross-key validation: call js_scene_validate after the overrides). Errors (JS_ERR_INPUT,
 * JS_ERR_IO) name file:line and key. On success the caller owns *scene and frees it with js_scene_free. */
js_status js_scene_load(js_scene *scene, const char *path, js_error *err);

/* Applies one "key=value" override (section.key or alias); err names the override. */
js_status js_scene_set(js_scene *scene, const char *assignment, js_error *err);

/* Checks relations between keys (box lo < hi, walls that fit, ...). Call after overrides. */
js_status js_scene_validate(const js_scene *scene, js_error *err);

/* load + each override + the preset (numerics.preset, preset.h) + validate: what `jetsim
 * run/info` do. */
js_status js_scene_open(js_scene *scene, const char *path, const char *const *sets, int n_sets,
                        js_error *err);

void js_scene_free(js_scene *scene);
