#include "process_state.h"

#include <math.h>
#include <string.h>

void js_process_state_init(js_process_state *ps) {
  memset(ps, 0, sizeof *ps);
  ps->full_load_z = NAN;
  ps->full_contact_z = NAN;
  ps->settle_soft_end_t = NAN;
  ps->focus_width = ps->focus_spread = NAN;
  ps->release_ball_z = NAN;
}

const char *js_end_reason_word(char stage, double reason) {
  static const char *const press[] = {"none", "target", "overlap_limit"},
                           *const hold[] = {"none", "at_rest", "hold_max_time"},
                           *const fall[] = {"no_fall", "at_rest", "fall_max_time", "whole_fall"};
  const int k = (int)reason, n = stage == 'f' ? 4 : 3;
  const char *const *words = stage == 'p' ? press : stage == 'h' ? hold : fall;
  return reason == (double)k && k >= 0 && k < n ? words[k] : "?";
}
