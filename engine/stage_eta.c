#include "stage_eta.h"

#include <math.h>
#include <stdio.h>

#include "h5io.h"

void js_stage_eta_init(js_stage_eta *e) {
  e->stage = -1;
  e->q = e->t = 0.0;
  e->rate = NAN;
  for (int k = 0; k < JS_ETA_MAX_STAGES; k++) e->expect_steps[k] = NAN;
}

js_status js_stage_eta_read(js_stage_eta *e, const char *run_h5, const char *const *names, int n,
                            js_error *err) {
  js_error why;
  hid_t f = js_h5_open(run_h5, &why);
  if (f < 0)
    return js_error_set(err, JS_ERR_INPUT, "--eta-from %s: not a readable run.h5 (%s)", run_h5, why.msg);
  for (int k = 0; k < n && k < JS_ETA_MAX_STAGES; k++) {
    char name[64];
    snprintf(name, sizeof name, "cost_%s_steps", names[k]);
    double v;
    js_error ignored;
    if (H5Aexists(f, name) > 0 && js_h5_get_attr_double(f, name, &v, &ignored) == JS_OK && v >= 0)
      e->expect_steps[k] = v;
  }
  H5Fclose(f);
  return JS_OK;
}

/* The rate of q per simulated second since the last line of this stage (kept for the next line
 * when q did not move: a pile's energy is noisy), then this line becomes the last one. */
static double rate_since_last(js_stage_eta *e, int stage, double t, double q) {
  if (e->stage != stage)
    e->rate = NAN;
  else if (t > e->t && q != e->q)
    e->rate = (q - e->q) / (t - e->t);
  e->stage = stage, e->q = q, e->t = t;
  return e->rate;
}

double js_stage_eta_linear(js_stage_eta *e, int stage, double t, double q, double target) {
  const double rate = rate_since_last(e, stage, t, q);
  const double left = (target - q) / rate;
  return isfinite(left) && left >= 0 ? left : NAN;
}

double js_stage_eta_exponential(js_stage_eta *e, int stage, double t, double q, double target) {
  if (!(q > 0) || !(target > 0)) return NAN;
  const double rate = rate_since_last(e, stage, t, log(q)); /* d ln q / dt */
  const double left = log(target / q) / rate;
  return isfinite(left) && left >= 0 ? left : NAN;
}
