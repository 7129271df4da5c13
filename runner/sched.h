#pragma once
/* Running a study's runnable points through a backend, and the one small interface every
 * backend implements. The driver (sw_sched_run) owns everything but launching and watching:
 * the loop, stop requests, progress and the end condition; the run's life in the database
 * is runner/ledger.h, how an engine is started is runner/launch.h.
 *   local (runner/local.c)  a pool of engine processes on this machine
 *   slurm (runner/slurm.c)  job arrays on a Slurm cluster, watched with squeue */

#include <signal.h>
#include <sqlite3.h>
#include <stdbool.h>

#include "jetsim.h"
#include "ledger.h"
#include "study.h"

typedef struct {
  const char *jetsim;   /* the engine's path */
  const char *out_root; /* runs go to out_root/<study>/<run id>/ */
  int jobs, threads, retries;
  double timeout_s; /* per run, 0 = none (local; Slurm takes --time) */
  bool quiet;
  bool detach;                        /* slurm: return once the runs are submitted */
  const char *partition, *time_limit; /* slurm: sbatch --partition, --time (NULL: the cluster's) */
  int max_parallel;                   /* slurm: at most this many tasks of an array at once (0: no limit) */
  double poll_s;        /* slurm: seconds between squeue polls (backed off when slurmctld is slow) */
  const char *jetsweep; /* slurm: this executable, which runs each array task */
  const volatile sig_atomic_t *stop;
} sw_run_options;

/* What a backend works on: the database, the study and the options of this invocation. */
typedef struct {
  sqlite3 *db;
  const sw_study *study;
  long long study_id;
  const sw_run_options *opt;
  sw_run_counts *counts;
} sw_sweep;

typedef struct {
  const char *name;
  /* Claims runnable runs and launches as many as the backend takes now; *started counts them. */
  js_status (*start)(void *self, const sw_sweep *s, int *started, js_error *err);
  /* Records the runs that ended since the last call; *active counts those still going. */
  js_status (*watch)(void *self, const sw_sweep *s, int *active, js_error *err);
  /* Called once on Ctrl-C or SIGTERM. Returns true when it asked the active runs to
   * checkpoint and stop and the driver should wait for them to end (local), false when they
   * go on without the runner (Slurm: `jetsweep sync` collects them later). */
  bool (*stop)(void *self, const sw_sweep *s);
  /* Seconds to wait before the next start/watch round. */
  double (*pause_s)(const void *self);
  void (*destroy)(void *self);
} sw_backend_ops;

typedef struct {
  const sw_backend_ops *ops;
  void *self;
} sw_backend;

js_status sw_local_backend(sw_backend *b, const sw_sweep *s, js_error *err);
js_status sw_slurm_backend(sw_backend *b, const sw_sweep *s, js_error *err);

/* Runs watch/start rounds until no run is active or runnable (or, with detach, after the
 * first round: ingest what ended, submit what is runnable), then destroys the backend.
 * Counts go to s->counts. */
js_status sw_sched_run(const sw_sweep *s, sw_backend *b, js_error *err);
