#pragma once
/* Checkpoints: the full state of a run at a step boundary (grains in storage order with the
 * forces of the last evaluation and the positions of the last list build, pair and wall
 * histories, walls, energy bookkeeping, the time series), written
 * atomically as DIR/checkpoint_<step>.h5. A run restored from one continues bit for bit as
 * the run that wrote it: the neighbour list is rebuilt from the saved build positions, so
 * pairs, their order and every sum come out the same. The layer that drives the run adds its own
 * state as a section (js_checkpoint_section). Each carries two fingerprints: of the
 * physics keys (to resume) and of the preparation keys (to reuse a prepared state). */

#include "error.h"
#include "keys.h"
#include "run_dir.h" /* js_checkpoint_newest */
#include "scene.h"
#include "series.h"
#include "sim.h"

/* What the layer that drives a run (the process) keeps in each checkpoint: n doubles as the
 * dataset `name`, written from and read back into values; none when values is NULL. */
typedef struct {
  const char *name;
  double *values;
  long n;
} js_checkpoint_section;

/* Progress of the run driver that a checkpoint carries. */
typedef struct {
  int n_snapshots;
  double snapshot_times[4096];
  double snapshot_walls[4096];   /* the walls each snapshot drew (js_output_snapshot) */
  js_checkpoint_section section; /* the driver's state (the process's) */
} js_run_progress;

/* Writes dir/checkpoint_<step>.h5 with the sim, the series of the list and progress; keeps
 * the newest `keep`. */
js_status js_checkpoint_write(const char *dir, const js_sim *sim, js_series *const *series, int n_series,
                              const js_run_progress *progress, int keep, js_error *err);

/* The same into an explicit path (written as path.tmp and renamed). */
js_status js_checkpoint_write_path(const char *path, const js_sim *sim, js_series *const *series,
                                   int n_series, const js_run_progress *progress, js_error *err);

/* Whether the checkpoint (or prepared state, or shared pile) at path matches its seal. */
bool js_checkpoint_intact(const char *path);

/* Renames the checkpoint at path to path.damaged and prints why on stderr (a warning). */
void js_checkpoint_set_aside(const char *path, const char *why);

/* Restores sim (created here for cfg; free with js_sim_free) and the series of the list
 * (initialised with their columns; a group the file lacks stays empty) from path. The keys
 * of `must_match` (JS_KEYS_PHYSICS to resume, JS_KEYS_PREPARATION to reuse a prepared
 * state) must have the values they had; else JS_ERR_INPUT. */
js_status js_checkpoint_read(const char *path, const js_config *cfg, js_keys_filter must_match, js_sim *sim,
                             js_series *const *series, int n_series, js_run_progress *progress,
                             js_error *err);

/* The grains of sim with their contact histories and the walls, as a checkpoint holds them but
 * without a driver's section, the series or any wall-clock time, so that the same state gives the same
 * bytes (a shared pile, share.h); written as path.tmp and renamed. */
js_status js_checkpoint_write_grains(const char *path, const js_sim *sim, js_error *err);

/* A new run from the grains of the checkpoint at path and their contact histories, the tangential
 * springs included (a shared pile, share.h): positions, velocities, spins, radii, with cfg's
 * material and walls, stepping by rule (NULL: js_step_rule_scene). Its time starts anew (and the
 * driver's state and the series are the caller's). Lists and histories are restored, the forces not yet
 * evaluated: the caller then calls js_sim_begin. It frees sim with js_sim_free, also after a failure. */
js_status js_checkpoint_read_grains(const char *path, const js_config *cfg, const js_step_rule *rule,
                                    js_sim *sim, js_error *err);

/* Removes every checkpoint in dir (after a completed run). */
void js_checkpoint_remove_all(const char *dir);
