#pragma once
/* The paper's process in one run (doc/process.md; doc/press-and-jet.md,
 * doc/time-to-result.md):
 *   fill    init.*: a seeded lattice at rest, or (init.mode = deposit) grains dropped one by
 *           one onto the pile
 *   settle  gravity until kinetic energy per grain < settle.ke_per_grain x m g D
 *   press   the ball comes down at press.speed until press.mode's criterion (default: the grain
 *           contacts' mean overlap reaches press.overlap)
 *   hold    settle again; in overlap mode the ball keeps the overlap within press.tolerance
 *   fall    the falling frame: no gravity, for sqrt(2H/g) (fall.mode full|short|skip), ended
 *           early once the pile is at rest (fall.end = rest)
 *   release at one instant: the ball is removed, every grain gets -sqrt(2 g H) along z (the
 *           tube stops), gravity returns
 *   jet     jet.time after release, measuring the tip (DBSCAN), L, V_jet = L/t, E_k
 * Each stage ends with a checkpoint and its cost (simulated time, steps, wall seconds) goes to
 * run.h5 and the table printed at the end. Keys each stage depends on: fill: init.*, tube.*,
 * grain size; settle: every grain, wall and contact key, gravity.g, numerics.*, settle.*; press
 * and hold: the same and ball.*, press.*; fall: process.height, fall.*; jet: jet.*. The state
 * after hold depends on JS_KEYS_PREPARATION (keys.h) and is reused from process.cache_dir. */

#include "error.h"
#include "process_state.h"
#include "run.h"
#include "series.h"
#include "stage.h"

/* The release: ball removed, -V_0 along z for every grain, gravity back. Exposed for tests. */
void js_process_release(js_sim *sim, js_process_state *ps);

/* The whole process of a scene validated by js_scene_open (js_scene_validate checks what the
 * process needs of its keys). */
js_status js_process_run(const js_scene *scene, const js_run_options *opt, js_run_summary *summary,
                         js_error *err);
