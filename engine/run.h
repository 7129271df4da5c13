#pragma once
/* One `jetsim run`: integrates the scene to run.time, sampling the time series, writing
 * snapshots and checkpoints as the output keys say, then run.h5. */

#include <signal.h>
#include <stdbool.h>

#include "error.h"
#include "scene.h"

typedef struct {
  const char *out_dir;
  bool resume;                       /* continue from the newest checkpoint in out_dir */
  bool quiet;                        /* no progress lines */
  const volatile sig_atomic_t *stop; /* set by a signal handler: checkpoint and stop */
} js_run_options;

typedef struct {
  long steps;
  double t_end, wall_s, particle_steps_per_s;
  int n_grains;
  bool interrupted; /* stopped by *stop after writing a checkpoint */
} js_run_summary;

js_status js_run(const js_scene *scene, const js_run_options *opt, js_run_summary *summary, js_error *err);
