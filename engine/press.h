#pragma once
/* The press and its servo (doc/press-and-jet.md): where the ball starts, how fast it comes down,
 * what ends the press (press.mode), and how the hold and the fall keep the stored overlap. */

#include <stdbool.h>

#include "error.h"
#include "process_state.h"
#include "sim.h"

/* The process checks its end conditions on kinetic energy and overlap every this many steps. */
enum { JS_CHECK_EVERY = 10 };

/* The lowest height of a ball of this radius, at least z_min, that clears every grain under it
 * by clear. */
double js_process_ball_start_z(const js_particles *p, double radius, double clear, double z_min);

/* Starts the press: the ball press.gap D above the settled surface on the axis and clear of
 * every grain under it by as much, coming down at press.speed; the pile's weight is taken. */
js_status js_press_start(js_sim *sim, js_process_state *ps, js_error *err);

/* press.speed_max: the ball's speed under load (every JS_CHECK_EVERY steps of the press). */
void js_press_speed_under_load(js_sim *sim, const js_process_state *ps);

/* Whether the press has reached press.mode's target, or press.overlap_limit (press_end_reason). */
bool js_press_done(js_sim *sim, js_process_state *ps);

/* The servo of the hold and the fall (overlap mode, every JS_CHECK_EVERY steps, once the press has
 * ended). Returns whether the overlap is kept; true where no servo acts this step. */
bool js_press_servo_step(js_sim *sim, const js_process_state *ps);
