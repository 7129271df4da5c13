#pragma once
/* Named accuracy/cost settings (numerics.preset), chosen from the accuracy study
 * (studies/accuracy.study, `jetsweep report accuracy`; doc/accuracy.md):
 *   fast       t_c/30 and quicker preparation (settle at 1e-2 m g D, press at 0.1 m/s)
 *   default    the engine's defaults: t_c/50, 1e-3 m g D, 0.05 m/s
 *   converged  the study's references: t_c/200, 1e-4 m g D, 0.02 m/s
 * A preset sets its keys unless the scene or an override gives them explicitly. */

#include "config.h"
#include "error.h"

typedef enum {
  JS_PRESET_NONE = 0,
  JS_PRESET_FAST = 1,
  JS_PRESET_DEFAULT = 2,
  JS_PRESET_CONVERGED = 3
} js_preset;

/* Applies cfg->numerics.preset to the keys not marked in given (one flag per key of the table,
 * js_keys: set by the scene file or an override). */
js_status js_preset_apply(js_config *cfg, const unsigned char *given, js_error *err);

/* The preset's "key=value" assignments, NULL-terminated; NULL for JS_PRESET_NONE. */
const char *const *js_preset_assignments(js_preset preset);
