#pragma once
/* Named accuracy/cost settings (numerics.preset), chosen from the accuracy study
 * (studies/accuracy.study, `jetsweep report accuracy`; README, "Accuracy against cost"):
 *   fast       the cheapest settings that kept the quick scene's early V_jet within 5 %
 *   default    within 2 %
 *   converged  within 1 %
 * A preset sets its keys unless the scene or an override gives them explicitly. */

#include "error.h"
#include "scene.h"

typedef enum {
  JS_PRESET_NONE = 0,
  JS_PRESET_FAST = 1,
  JS_PRESET_DEFAULT = 2,
  JS_PRESET_CONVERGED = 3
} js_preset;

/* Applies scene->cfg.numerics.preset to the keys not in scene->given. */
js_status js_preset_apply(js_scene *scene, js_error *err);

/* The preset's "key=value" assignments, NULL-terminated; NULL for JS_PRESET_NONE. */
const char *const *js_preset_assignments(js_preset preset);
