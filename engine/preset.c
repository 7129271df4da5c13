#include "preset.h"

#include <stdio.h>
#include <string.h>

#include "keys.h"

/* From the accuracy study (doc/accuracy.md): on the quick scene every choice
 * keeps the jet stage's E_k peak within 0.2 % of its reference, and no choice moves V_jet
 * beyond its seed scatter; the time step is then bounded by the two-body closed forms
 * (tests/test_impact.c): t_c/30 keeps rebound ratio and contact time within 3 %, t_c/50
 * within 1.1 %, t_c/200 within 0.07 %. The neighbour skin is left at 0.15: it only costs. */
static const char *const FAST[] = {"numerics.dt_fraction=0.0333",
                                   "numerics.preparation_dt_fraction=0.1",
                                   "numerics.preparation_damping_velocity=half",
                                   "settle.ke_per_grain=1e-2",
                                   "press.speed=0.1",
                                   NULL};
static const char *const DEFAULT[] = {"numerics.dt_fraction=0.02",
                                      "numerics.preparation_dt_fraction=0.1",
                                      "numerics.preparation_damping_velocity=half",
                                      "settle.ke_per_grain=1e-3",
                                      "press.speed=0.05",
                                      NULL};
/* the preparation as fine as the jet: t_c/200 with the predicted velocity in every stage */
static const char *const CONVERGED[] = {"numerics.dt_fraction=0.005",
                                        "numerics.preparation_dt_fraction=0.005",
                                        "numerics.preparation_damping_velocity=predicted",
                                        "settle.ke_per_grain=1e-4",
                                        "press.speed=0.02",
                                        NULL};

const char *const *js_preset_assignments(js_preset preset) {
  switch (preset) {
  case JS_PRESET_FAST:
    return FAST;
  case JS_PRESET_DEFAULT:
    return DEFAULT;
  case JS_PRESET_CONVERGED:
    return CONVERGED;
  default:
    return NULL;
  }
}

js_status js_preset_apply(js_config *cfg, const unsigned char *given, js_error *err) {
  const char *const *set = js_preset_assignments((js_preset)cfg->numerics.preset);
  size_t n_keys;
  const js_key *table = js_keys(&n_keys);
  for (; set && *set; set++) {
    char name[128];
    const char *eq = strchr(*set, '=');
    snprintf(name, sizeof name, "%.*s", (int)(eq - *set), *set);
    const js_key *key = js_key_find(name);
    if (given[key - table]) continue; /* explicit keys win */
    js_status st = js_key_set(cfg, key, eq + 1, err);
    if (st != JS_OK) return js_error_prefix(err, "numerics.preset"), st;
  }
  return JS_OK;
}
