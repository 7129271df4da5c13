#include "process_state.h"

#include <math.h>
#include <string.h>

void js_process_state_init(js_process_state *ps) {
  memset(ps, 0, sizeof *ps);
  ps->full_load_z = NAN;
  ps->full_contact_z = NAN;
  ps->settle_soft_end_t = NAN;
}
