#pragma once
/* The life of a run in the database, the same for every backend:
 *   pending -> running (claimed with a lease) -> done | failed | interrupted
 * failed runs of a retryable class (crash, timeout, io, artifact) and interrupted runs are
 * runnable again. A lease names the backend and the runner that holds it (pid, the pid's
 * start time in clock ticks since boot, host) and carries a heartbeat; for Slurm it also
 * names the array job and task. Every change is one BEGIN IMMEDIATE transaction. */

#include <sqlite3.h>
#include <stdbool.h>

#include "db.h" /* SW_LEASE_TIMEOUT_S */
#include "jetsim.h"

typedef struct {
  const char *backend; /* "local" or "slurm" */
  long long pid, ticks;
  const char *host;
} sw_lease;

typedef struct {
  int done, failed, interrupted, ran;
} sw_run_counts;

double sw_now(void);

/* A process's start time in clock ticks since boot (/proc/PID/stat, field 22), or -1. */
long long sw_start_ticks(long long pid);

/* This runner's lease (pid, start time, host) for backend. host must hold 256 bytes. */
void sw_lease_self(sw_lease *lease, const char *backend, char *host);

/* Marks the study's local runs whose runner is gone as interrupted: on this host, a pid that
 * no longer runs with the leased start time; on another host, a heartbeat older than
 * SW_LEASE_TIMEOUT_S. Slurm runs are left to the Slurm backend. *found counts them. */
js_status sw_ledger_recover(sqlite3 *db, long long study_id, int *found, js_error *err);

/* Marks the study's local runs that this runner (this process) claimed and still holds as
 * interrupted: a runner that stops on an error gives its claims back, so that no run shows as
 * running after it. *released counts them. */
js_status sw_ledger_release(sqlite3 *db, long long study_id, int *released, js_error *err);

/* Refreshes the heartbeat of the runs leased by lease. */
js_status sw_ledger_heartbeat(sqlite3 *db, const sw_lease *lease, js_error *err);

/* Claims up to max runnable runs of the study with lease, picking and leasing in one
 * transaction so that two runners never claim the same run. ids[k] (17 bytes each) and
 * points[k] (malloc'd, canonical "key=value" lines) are filled; *n is how many. */
js_status sw_ledger_claim(sqlite3 *db, long long study_id, int retries, const sw_lease *lease, int max,
                          char (*ids)[17], char **points, int *n, js_error *err);

/* How the engine of a run ended. code: its exit status, or -N after signal N. failure: NULL
 * to classify by code and artifact, or a class the backend knows better ("timeout",
 * "crash"); note: a line for the error column when the engine's log does not say it. */
typedef struct {
  int code;
  const char *failure, *note;
  double wall_s, cpu_s;
} sw_outcome;

/* Records a finished engine of run id (its directory dir): done when it exited 0 and its
 * run.h5 is complete (results ingested in the same transaction), else failed with its class
 * and the engine's last log lines. Updates counts. */
js_status sw_ledger_finish(sqlite3 *db, const char *id, const char *dir, const sw_outcome *o,
                           sw_run_counts *counts, js_error *err);

/* Marks a running run interrupted (it resumes from its checkpoint when next claimed).
 * not_an_attempt: the engine never started (a submission that failed), so the attempt the
 * claim counted is given back. */
js_status sw_ledger_interrupt(sqlite3 *db, const char *id, bool not_an_attempt, sw_run_counts *counts,
                              js_error *err);

/* How many runs of the study are runnable. */
js_status sw_ledger_runnable(sqlite3 *db, long long study_id, int retries, int *n, js_error *err);

/* Into path (len bytes), the run.h5 of the study's run that ended last and is still there, or ""
 * when it has none yet: its stages' steps give a new run's ETA (jetsim run --eta-from). */
js_status sw_ledger_newest_artifact(sqlite3 *db, long long study_id, char *path, size_t len, js_error *err);

/* Into *n, the study's runs that failed for good: failed with a class that is not retried, or
 * with no retries left (more than `retries` attempts). */
js_status sw_ledger_failed_for_good(sqlite3 *db, long long study_id, int retries, int *n, js_error *err);

/* Slurm: the array job and task index of each of n submitted runs (task k = ids[k]). */
js_status sw_ledger_set_slurm_jobs(sqlite3 *db, char (*ids)[17], int n, long long job, js_error *err);

/* The artifact a run will leave (its run.h5), known before it has run. */
js_status sw_ledger_set_artifact(sqlite3 *db, const char *id, const char *artifact, js_error *err);

/* A running Slurm run of a study, as the database knows it. */
typedef struct {
  char id[17];
  char artifact[4096]; /* "" when not recorded */
  char host[256];      /* of the runner that claimed it */
  long long job, pid, ticks;
  int task;
  bool has_job; /* false: claimed, not yet submitted */
} sw_slurm_run;

/* The study's running Slurm runs (*runs malloc'd, the caller frees it). */
js_status sw_ledger_slurm_running(sqlite3 *db, long long study_id, sw_slurm_run **runs, int *n,
                                  js_error *err);

/* The distinct array jobs of the study's running Slurm runs (*jobs malloc'd). */
js_status sw_ledger_slurm_jobs(sqlite3 *db, long long study_id, long long **jobs, int *n, js_error *err);
