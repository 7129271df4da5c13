#pragma once
/* One `jetsim run`: a run driver integrates the scene, sampling the time series, writing
 * snapshots and checkpoints as the output keys say, then run.h5. js_run runs a plain scene
 * for run.time; the paper's process (process.h) drives the same driver through its stages. */

#include <signal.h>
#include <stdbool.h>

#include "checkpoint.h"
#include "error.h"
#include "output.h"
#include "scene.h"
#include "series.h"
#include "sim.h"
#include "thermo.h"

typedef struct {
  const char *out_dir;
  bool resume;                       /* continue from the newest checkpoint in out_dir */
  bool quiet;                        /* no progress lines */
  const volatile sig_atomic_t *stop; /* set by a signal handler: checkpoint and stop */
  const char *pile;                  /* NULL, or start from the grains and contact histories of this
                                      * checkpoint (a shared pile, share.h), not init.* */
  const char *pile_out;              /* NULL, or a process ends with its settle and writes it here as a
                                      * checkpoint, with no run.h5 (share.h) */
  const js_step_rule *first_step;    /* how a new run steps from its start; NULL: js_step_rule_scene */
  const char *eta_from;              /* NULL, or an earlier run's run.h5: the steps its stages took
                                      * (cost_<stage>_steps) give the ETA of the stages to come */
  js_checkpoint_section section;     /* the driving layer's state in each checkpoint (the process's), or
                                      * none (values NULL): read back on a resume */
} js_run_options;

typedef struct {
  long steps;
  double t_end, wall_s, particle_steps_per_s;
  int n_grains;
  bool interrupted;                  /* stopped by *stop after writing a checkpoint */
  double v_jet_early, t_v_jet_early; /* process runs: the early jet velocity and its time */
} js_run_summary;

typedef struct js_driver js_driver;

/* What the progress line says of where a run stands, after the time, the step and the rate:
 * written into buf by the process (its stage and how far it is from its end), given the
 * current rate in steps per second. */
typedef void (*js_progress_note)(const js_driver *r, double steps_per_s, char *buf, size_t len);

/* The name of the stage a run is in, for its thermo log ("run" for a plain run). */
typedef const char *(*js_stage_label)(const js_driver *r);

/* The state of a run in progress, shared by the plain run and the process. */
struct js_driver {
  const js_scene *scene;
  const js_run_options *opt;
  js_sim sim;
  js_series main, jet;
  js_series *all[2];
  js_run_progress *progress;
  long every_sample, every_snap, every_ckpt;
  double t0, last_ckpt, last_progress;
  long start_step, last_progress_step;
  js_progress_note note;   /* NULL: a plain run, whose line gives the share of run.time and an ETA */
  js_stage_label stage;    /* NULL: a plain run */
  void *note_ctx;          /* what note keeps between two lines (the process's ETA) */
  void *caller_state;      /* the state of the layer that drives this run (the process's), or NULL */
  js_snapshot_clock clock; /* run.xdmf's time axis (the process moves it to the release) */
  bool interrupted;
  bool log_failed;    /* DIR/progress.log could not be written: the run goes on without it */
  bool thermo_failed; /* DIR/thermo.log could not be written: the run goes on without it */
};

/* Creates the sim (or restores it from the newest checkpoint with opt->resume, or from
 * `from` when not NULL: a prepared state, see process.c). */
js_status js_driver_open(js_driver *r, const js_scene *scene, const js_run_options *opt, const char *from,
                         js_error *err);

/* One step with sampling, guards, snapshots, periodic checkpoints, progress and the stop
 * request (r->interrupted is set after the checkpoint is written). */
js_status js_driver_step(js_driver *r, js_error *err);

/* Takes the following steps by rule (js_sim_set_step), the output intervals in its steps. */
void js_driver_set_step(js_driver *r, js_step_rule rule);

/* A checkpoint now. */
js_status js_driver_checkpoint(js_driver *r, js_error *err);

/* Writes run.h5 (with `extra` root attributes) and removes the checkpoints. */
js_status js_driver_finish(js_driver *r, js_output_extra extra, const void *ctx, js_error *err);

void js_driver_close(js_driver *r);

/* Seconds on a monotonic clock (wall time, for costs and progress). */
double js_clock_s(void);

js_status js_run(const js_scene *scene, const js_run_options *opt, js_run_summary *summary, js_error *err);
