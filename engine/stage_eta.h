#pragma once
/* How long a stage still has to run, for the progress lines: from its end criterion's progress
 * between two lines (a quantity moving linearly or exponentially to its target), and from the steps an
 * earlier run's stages took (jetsim run --eta-from). Only the lines read it: nothing here touches a run's
 * state. */

#include "error.h"

enum { JS_ETA_MAX_STAGES = 8 };

typedef struct {
  int stage;   /* the stage of the last line, -1 before the first */
  double q, t; /* the criterion's value and the simulated time at that line */
  double rate; /* the last rate measured in that stage (per s of simulated time), NaN before */
  double expect_steps[JS_ETA_MAX_STAGES]; /* an earlier run's steps per stage, NaN: unknown */
} js_stage_eta;

void js_stage_eta_init(js_stage_eta *e);

/* Fills expect_steps from an earlier run's run.h5 (its cost_<name>_steps attributes, names[k]
 * for stage k of n); a missing attribute leaves that stage unknown. */
js_status js_stage_eta_read(js_stage_eta *e, const char *run_h5, const char *const *names, int n,
                            js_error *err);

/* Simulated seconds left until q, now at time t in stage, reaches target, moving as it did since
 * the last line of the same stage; NaN when it did not move towards it (or at the first line). */
double js_stage_eta_linear(js_stage_eta *e, int stage, double t, double q, double target);

/* The same for a quantity that changes exponentially towards target (a settling pile's kinetic
 * energy decaying to its threshold; a pressed pile's overlap or load growing ever faster as the
 * ball goes in): ln(target / q) / the rate of ln q; NaN when it moves away from target. */
double js_stage_eta_exponential(js_stage_eta *e, int stage, double t, double q, double target);
