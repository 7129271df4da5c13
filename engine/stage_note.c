#include "stage_note.h"

#include <math.h>
#include <stdio.h>

#include "pile.h"
#include "stage.h"

_Static_assert((int)JS_STAGE_DONE <= (int)JS_ETA_MAX_STAGES, "js_stage_eta holds a value per stage");

/* Where the stage stands (into buf) and the simulated seconds it has left (NaN: not known from
 * its criterion alone). */
static double stage_progress(const js_sim *sim, const js_process_state *ps, js_stage_eta *eta, char *buf,
                             size_t len) {
  const js_process_config *pc = &sim->cfg.process;
  const js_stage stage = (js_stage)ps->stage;
  const double t = js_sim_time(sim), t_stage = t - ps->stage_start, D = sim->cfg.grain.diameter;
  const js_wall *ball = js_pile_wall((js_sim *)sim, "ball");
  if (stage == JS_STAGE_JET || (stage == JS_STAGE_FALL && pc->fall_end == JS_FALL_END_TIME)) {
    const double end = stage == JS_STAGE_JET ? pc->jet_time : js_fall_duration(&sim->cfg);
    snprintf(buf, len, "%.3g of %.3g ms", 1e3 * t_stage, 1e3 * end);
    return fmax(0.0, end - t_stage);
  }
  if (stage == JS_STAGE_PRESS && pc->press_mode == JS_PRESS_OVERLAP) {
    const double q = js_pile_mean_overlap(sim);
    snprintf(buf, len, "mean overlap %.3g of %.3g D", q, pc->press_overlap);
    return js_stage_eta_exponential(eta, stage, t, q, pc->press_overlap);
  }
  if (stage == JS_STAGE_PRESS && pc->press_mode == JS_PRESS_FORCE) {
    const double q = ball->force[2] / ps->pile_weight;
    snprintf(buf, len, "ball load %.3g of %.3g pile weights", q, pc->press_force);
    return js_stage_eta_exponential(eta, stage, t, q, pc->press_force);
  }
  if (stage == JS_STAGE_PRESS) {
    const double q = (ps->z_surface - (ball->origin[2] - sim->cfg.ball.radius)) / D;
    snprintf(buf, len, "ball bottom %.3g D below the surface", q);
    if (pc->press_mode != JS_PRESS_DEPTH) return NAN; /* contact mode: its end is a first touch */
    return js_stage_eta_linear(eta, stage, t, q,
                               (pc->press_depth * sim->cfg.ball.radius) / D + pc->press_beyond);
  }
  /* settle, hold, a fall that ends at rest: the kinetic energy decaying to its threshold, after
   * settle.min_time at least */
  const double ke = js_pile_kinetic_per_grain(sim) / js_pile_rest_energy_unit(&sim->cfg);
  int k = snprintf(buf, len, "kinetic energy %.3g of %.3g m g D", ke, pc->settle_ke);
  if (stage == JS_STAGE_HOLD && pc->press_mode == JS_PRESS_OVERLAP && k > 0 && (size_t)k < len)
    snprintf(buf + k, len - (size_t)k,
             ", mean overlap %.3g D (%.3g +- %.0f %%), ball %.3g D below the press end",
             js_pile_mean_overlap(sim), ps->hold_overlap, 100 * pc->press_tolerance,
             (ps->press_end_z - ball->origin[2]) / D);
  const double left = js_stage_eta_exponential(eta, stage, t, ke, pc->settle_ke);
  if (ke < pc->settle_ke) return fmax(0.0, pc->settle_min_time - t_stage); /* at rest: the time bound */
  return isnan(left) ? NAN : fmax(left, pc->settle_min_time - t_stage);
}

/* The steps of stage k (after the current one) by its bound, or by the earlier run's; NaN: unknown. */
static double later_stage_steps(const js_sim *sim, const js_stage_eta *eta, js_stage k) {
  const js_process_config *pc = &sim->cfg.process;
  if (k == JS_STAGE_JET) return pc->jet_time / sim->d.dt;
  if (k == JS_STAGE_FALL && (pc->fall_end == JS_FALL_END_TIME || js_fall_duration(&sim->cfg) == 0.0))
    return js_fall_duration(&sim->cfg) / sim->d.dt_preparation;
  return eta->expect_steps[k];
}

static void format_wall(char *buf, size_t len, double seconds, bool at_least) {
  if (!isfinite(seconds))
    snprintf(buf, len, "?");
  else
    snprintf(buf, len, "%s%.0f s", at_least ? ">= " : "", seconds);
}

void js_stage_note(const js_sim *sim, const js_process_state *ps, js_stage_eta *eta, double steps_per_s,
                   char *buf, size_t len) {
  const js_stage stage = (js_stage)ps->stage;
  int n = snprintf(buf, len, "stage %d/5 %s: ", (int)stage + 1, js_stage_name(stage));
  if (n < 0 || (size_t)n >= len) return;
  char where[256];
  double left_steps = stage_progress(sim, ps, eta, where, sizeof where) / sim->dt;
  /* as long as the earlier run's stage where the criterion tells nothing, and in the press always:
   * how fast its overlap or load grows changes as the ball goes in, and the extrapolation from
   * the last two lines is off by a factor of a few */
  const double expect = eta->expect_steps[stage],
               earlier = isfinite(expect) ? fmax(0.0, expect - ((double)sim->step - ps->stage_step0)) : NAN;
  if (isfinite(earlier) && (!isfinite(left_steps) || stage == JS_STAGE_PRESS)) left_steps = earlier;
  bool unknown = !isfinite(left_steps); /* then the run's ETA is at least that of the stages after */
  double run_steps = unknown ? 0.0 : left_steps;
  for (int k = (int)stage + 1; k < JS_STAGE_DONE; k++) {
    const double s = later_stage_steps(sim, eta, (js_stage)k);
    if (isfinite(s))
      run_steps += s;
    else
      unknown = true;
  }
  const double rate = fmax(steps_per_s, 1e-9);
  char stage_eta[32], run_eta[40];
  format_wall(stage_eta, sizeof stage_eta, left_steps / rate, false);
  format_wall(run_eta, sizeof run_eta, run_steps / rate, unknown);
  snprintf(buf + n, len - (size_t)n, "%s; ETA %s for the stage, %s for the run", where, stage_eta, run_eta);
}
