#pragma once
/* Checkpoints: the full state of a run at a step boundary (grains in storage order with the
 * forces of the last evaluation and the positions of the last list build, pair and wall
 * histories, walls, energy bookkeeping, the time series), written atomically as
 * DIR/checkpoint_<step>.h5. A run restored from one continues bit for bit as the run that
 * wrote it: the neighbour list is rebuilt from the saved build positions, so pairs, their
 * order and every sum come out the same. */

#include "error.h"
#include "scene.h"
#include "series.h"
#include "sim.h"

/* Progress of the run driver that a checkpoint carries. */
typedef struct {
  int n_snapshots;
  double snapshot_times[4096];
} js_run_progress;

js_status js_checkpoint_write(const char *dir, const js_sim *sim, const js_series *series,
                              const js_run_progress *progress, int keep, js_error *err);

/* Path of the newest readable checkpoint in dir (fails with JS_ERR_IO if none). */
js_status js_checkpoint_newest(const char *dir, char *path, size_t len, js_error *err);

/* Restores sim (created here for cfg; free with js_sim_free) and series from path. Fails
 * with JS_ERR_INPUT when the checkpoint was written for other keys. */
js_status js_checkpoint_read(const char *path, const js_config *cfg, js_sim *sim, js_series *series,
                             js_run_progress *progress, js_error *err);

/* Removes every checkpoint in dir (after a completed run). */
void js_checkpoint_remove_all(const char *dir);
