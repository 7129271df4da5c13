#pragma once
/* Running a study's points: a local pool of engine processes (fork/exec with an argv, never a
 * shell), at most `jobs` at once. Each run is claimed in the database with a lease (runner
 * pid, its start time, host) so that two runners never run the same point, and a dead
 * runner's runs are found and resumed from their engine checkpoints. Only the runner writes
 * the database; a run is done when the engine exited 0 and its run.h5 is complete, and its
 * results are ingested in one transaction. Failures are classified (input, numerical, io,
 * crash, timeout, artifact); crash, timeout, io and artifact are retried. */

#include <signal.h>
#include <sqlite3.h>
#include <stdbool.h>

#include "error.h"
#include "study.h"

typedef struct {
  const char *jetsim;   /* the engine's path */
  const char *out_root; /* runs go to out_root/<study>/<run id>/ */
  int jobs, threads, retries;
  double timeout_s;     /* per run, 0 = none */
  bool quiet;
  const volatile sig_atomic_t *stop;
} sw_run_options;

typedef struct {
  int done, failed, interrupted, ran;
} sw_run_counts;

/* Marks this host's runs whose runner is gone as interrupted (they resume from their
 * checkpoints). Returns how many in *found. */
js_status sw_sched_recover(sqlite3 *db, long long study_id, int *found, js_error *err);

js_status sw_sched_run(sqlite3 *db, const sw_study *study, long long study_id, const sw_run_options *opt,
                       sw_run_counts *counts, js_error *err);
