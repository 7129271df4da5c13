#pragma once
/* The process's stages (process.h describes them): their order and names, and how long the
 * stages bounded by time last. */

#include "config.h"

typedef enum {
  JS_STAGE_SETTLE = 0,
  JS_STAGE_PRESS = 1,
  JS_STAGE_HOLD = 2,
  JS_STAGE_FALL = 3,
  JS_STAGE_JET = 4,
  JS_STAGE_DONE = 5,
} js_stage;

const char *js_stage_name(js_stage stage);

/* The fall's simulated duration: sqrt(2 H / g) (fall.mode = full), fall.fraction of it (short),
 * 0 (skip, or H = 0). A fall that ends at rest (fall.end = rest) may end earlier. */
double js_fall_duration(const js_config *cfg);
