#include "stage.h"

#include <math.h>

const char *js_stage_name(js_stage stage) {
  static const char *names[] = {"settle", "press", "hold", "fall", "jet", "done"};
  return stage >= JS_STAGE_SETTLE && stage <= JS_STAGE_DONE ? names[stage] : "?";
}

double js_fall_duration(const js_config *cfg) {
  if (cfg->process.fall_mode == JS_FALL_SKIP || cfg->process.height <= 0) return 0.0;
  double full = sqrt(2.0 * cfg->process.height / cfg->gravity);
  return cfg->process.fall_mode == JS_FALL_SHORT ? cfg->process.fall_fraction * full : full;
}
