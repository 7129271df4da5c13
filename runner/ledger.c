#include "ledger.h"

#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "artifact.h"
#include "db.h"
#include "jetsim.h"

/* which failure classes are tried again (up to --retries more attempts) */
#define RETRYABLE_SQL "(failure IN ('crash', 'timeout', 'io', 'artifact') AND attempts <= ?2)"
#define RUNNABLE_SQL                                                                                         \
  "study_id = ?1 AND (status IN ('pending', 'interrupted') OR (status = 'failed' AND " RETRYABLE_SQL "))"

double sw_now(void) {
  struct timespec ts;
  clock_gettime(CLOCK_REALTIME, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

long long sw_start_ticks(long long pid) {
  char path[64], buf[1024];
  snprintf(path, sizeof path, "/proc/%lld/stat", pid);
  FILE *f = fopen(path, "r");
  if (!f) return -1;
  size_t n = fread(buf, 1, sizeof buf - 1, f);
  fclose(f);
  buf[n] = '\0';
  char *p = strrchr(buf, ')'); /* the command name may hold spaces */
  if (!p) return -1;
  long long v = -1;
  int field = 2;
  char *save = NULL;
  for (char *tok = strtok_r(p + 1, " ", &save); tok; tok = strtok_r(NULL, " ", &save))
    if (++field == 22) {
      v = atoll(tok);
      break;
    }
  return v;
}

void sw_lease_self(sw_lease *lease, const char *backend, char *host) {
  if (gethostname(host, 256) != 0) snprintf(host, 256, "unknown");
  host[255] = '\0';
  *lease = (sw_lease){.backend = backend, .pid = getpid(), .ticks = sw_start_ticks(getpid()), .host = host};
}

js_status sw_ledger_recover(sqlite3 *db, long long study_id, int *found, js_error *err) {
  *found = 0;
  char host[256];
  sw_lease self;
  sw_lease_self(&self, "local", host);
  if (sw_db_begin(db, err) != JS_OK) return JS_ERR_IO;
  sqlite3_stmt *s = NULL, *u = NULL;
  js_status st = JS_OK;
  if (sqlite3_prepare_v2(db,
                         "SELECT id, pid, lease_start, host, heartbeat FROM runs WHERE study_id = ?1 AND "
                         "status = 'running' AND backend = 'local'",
                         -1, &s, NULL) != SQLITE_OK ||
      sqlite3_prepare_v2(
          db,
          /* the runner died, not the engine: its claim was no attempt of the run's own */
          "UPDATE runs SET status = 'interrupted', pid = NULL, attempts = max(attempts - 1, 0) WHERE id = ?1 "
          "AND status = 'running' AND pid IS ?2 AND lease_start IS ?3",
          -1, &u, NULL) != SQLITE_OK)
    st = sw_db_fail(db, err);
  if (st == JS_OK) sqlite3_bind_int64(s, 1, study_id);
  bool row = true;
  while (st == JS_OK && (st = sw_db_step(db, s, &row, err)) == JS_OK && row) {
    long long pid = sqlite3_column_int64(s, 1);
    double lease = sqlite3_column_double(s, 2);
    const char *run_host = (const char *)sqlite3_column_text(s, 3);
    bool alive;
    if (run_host && !strcmp(run_host, host))
      alive = sw_start_ticks(pid) == (long long)lease;
    else
      alive = sqlite3_column_type(s, 4) != SQLITE_NULL &&
              sw_now() - sqlite3_column_double(s, 4) < SW_LEASE_TIMEOUT_S;
    if (alive) continue;
    sqlite3_bind_text(u, 1, (const char *)sqlite3_column_text(s, 0), -1, SQLITE_TRANSIENT);
    sqlite3_bind_value(u, 2, sqlite3_column_value(s, 1));
    sqlite3_bind_value(u, 3, sqlite3_column_value(s, 2));
    if ((st = sw_db_write(db, u, err)) == JS_OK) *found += sqlite3_changes(db);
    sqlite3_reset(u);
  }
  sqlite3_finalize(s);
  sqlite3_finalize(u);
  return sw_db_end(db, st, err);
}

js_status sw_ledger_release(sqlite3 *db, long long study_id, int *released, js_error *err) {
  *released = 0;
  sqlite3_stmt *u = NULL;
  if (sqlite3_prepare_v2(
          db,
          /* the runner stopped, not the engine: its claim was no attempt of the run's own */
          "UPDATE runs SET status = 'interrupted', pid = NULL, attempts = max(attempts - 1, 0) "
          "WHERE study_id = ?1 AND status = 'running' AND backend = 'local' AND pid = ?2 "
          "AND lease_start = ?3",
          -1, &u, NULL) != SQLITE_OK)
    return sw_db_fail(db, err);
  sqlite3_bind_int64(u, 1, study_id);
  sqlite3_bind_int64(u, 2, (long long)getpid());
  sqlite3_bind_int64(u, 3, sw_start_ticks(getpid()));
  js_status st = sw_db_write(db, u, err);
  if (st == JS_OK) *released = sqlite3_changes(db);
  sqlite3_finalize(u);
  return st;
}

js_status sw_ledger_heartbeat(sqlite3 *db, const sw_lease *lease, js_error *err) {
  if (sw_db_begin(db, err) != JS_OK) return JS_ERR_IO;
  sqlite3_stmt *s;
  js_status st = JS_OK;
  if (sqlite3_prepare_v2(
          db,
          "UPDATE runs SET heartbeat = ?4 WHERE status = 'running' AND pid = ?1 AND lease_start = ?2 "
          "AND host = ?3",
          -1, &s, NULL) != SQLITE_OK)
    return sw_db_end(db, sw_db_fail(db, err), err);
  sqlite3_bind_int64(s, 1, lease->pid);
  sqlite3_bind_double(s, 2, (double)lease->ticks);
  sqlite3_bind_text(s, 3, lease->host, -1, SQLITE_STATIC);
  sqlite3_bind_double(s, 4, sw_now());
  st = sw_db_write(db, s, err);
  sqlite3_finalize(s);
  return sw_db_end(db, st, err);
}

js_status sw_ledger_claim(sqlite3 *db, long long study_id, int retries, const sw_lease *lease, int max,
                          char (*ids)[17], char **points, int *n, js_error *err) {
  *n = 0;
  if (sw_db_begin(db, err) != JS_OK) return JS_ERR_IO;
  sqlite3_stmt *s = NULL, *u = NULL;
  js_status st = JS_OK;
  if (sqlite3_prepare_v2(db, "SELECT id, point FROM runs WHERE " RUNNABLE_SQL " ORDER BY rowid LIMIT ?3", -1,
                         &s, NULL) != SQLITE_OK ||
      sqlite3_prepare_v2(
          db,
          "UPDATE runs SET status = 'running', backend = ?2, pid = ?3, host = ?4, lease_start = ?5, "
          "started = ?6, heartbeat = ?6, slurm_job = NULL, slurm_task = NULL, attempts = attempts + 1 "
          "WHERE id = ?1",
          -1, &u, NULL) != SQLITE_OK)
    st = sw_db_fail(db, err);
  if (st == JS_OK) {
    sqlite3_bind_int64(s, 1, study_id);
    sqlite3_bind_int(s, 2, retries);
    sqlite3_bind_int(s, 3, max);
  }
  bool row = true;
  while (st == JS_OK && *n < max && (st = sw_db_step(db, s, &row, err)) == JS_OK && row) {
    snprintf(ids[*n], 17, "%s", (const char *)sqlite3_column_text(s, 0));
    if (!(points[*n] = strdup((const char *)sqlite3_column_text(s, 1)))) {
      st = js_error_set(err, JS_ERR_NOMEM, "out of memory");
      break;
    }
    sqlite3_bind_text(u, 1, ids[*n], -1, SQLITE_STATIC);
    sqlite3_bind_text(u, 2, lease->backend, -1, SQLITE_STATIC);
    sqlite3_bind_int64(u, 3, lease->pid);
    sqlite3_bind_text(u, 4, lease->host, -1, SQLITE_STATIC);
    sqlite3_bind_double(u, 5, (double)lease->ticks);
    sqlite3_bind_double(u, 6, sw_now());
    st = sw_db_write(db, u, err);
    sqlite3_reset(u);
    ++*n;
  }
  sqlite3_finalize(s);
  sqlite3_finalize(u);
  st = sw_db_end(db, st, err);
  if (st != JS_OK) {
    for (int k = 0; k < *n; k++) free(points[k]);
    *n = 0;
  }
  return st;
}

/* The last lines of the engine's log (its error message), at most len bytes. */
static void log_tail(const char *dir, char *out, size_t len) {
  char path[2100];
  snprintf(path, sizeof path, "%s/engine.log", dir);
  out[0] = '\0';
  FILE *f = fopen(path, "r");
  if (!f) return;
  fseek(f, 0, SEEK_END);
  long size = ftell(f), from = size > (long)len - 1 ? size - (long)len + 1 : 0;
  fseek(f, from, SEEK_SET);
  size_t n = fread(out, 1, len - 1, f);
  out[n] = '\0';
  fclose(f);
}

static void bind_or_null(sqlite3_stmt *s, int i, double v) {
  if (isnan(v))
    sqlite3_bind_null(s, i);
  else
    sqlite3_bind_double(s, i, v);
}

static const char *classify(int code) {
  switch (code) {
  case 2:
    return "input";
  case 3:
    return "numerical";
  case 4:
    return "io";
  default:
    return "crash";
  }
}

/* Test hook, compiled only into the tests' jetsweep (build/jetsweep-hooks, -DSW_TEST_HOOKS) as
 * SQLite compiles its own: JETSWEEP_FAULT=before-ingest|during-ingest|after-ingest makes the
 * runner die (SIGKILL) at that moment of recording a finished run, so that tests can show that
 * no moment loses or duplicates a result (tests/test_runner.c). bin/jetsweep never reads it. */
#ifdef SW_TEST_HOOKS
static void fault_point(const char *moment) {
  const char *fault = getenv("JETSWEEP_FAULT");
  if (fault && !strcmp(fault, moment)) raise(SIGKILL);
}
#else
static void fault_point(const char *moment) { (void)moment; }
#endif

js_status sw_ledger_finish(sqlite3 *db, const char *id, const char *dir, const sw_outcome *o,
                           sw_run_counts *counts, js_error *err) {
  fault_point("before-ingest");
  sw_artifact a = {0};
  char why[600] = "";
  const char *failure = o->failure;
  if (!failure && o->code == 0 && !sw_artifact_read(dir, &a, why, sizeof why))
    failure = "artifact";
  else if (!failure && o->code != 0)
    failure = classify(o->code);
  if (sw_db_begin(db, err) != JS_OK) return sw_artifact_free(&a), JS_ERR_IO;
  js_status st = failure ? JS_OK : sw_artifact_record(db, id, &a, err);
  if (!failure) fault_point("during-ingest"); /* the results row written, the transaction still open */
  char tail[2048] = "", artifact_path[2100];
  sqlite3_stmt *s = NULL;
  if (st == JS_OK) {
    if (failure) {
      log_tail(dir, tail, 600);
      const char *note = o->note ? o->note : why[0] ? why : NULL; /* what the runner saw */
      if (note) {
        size_t used = strlen(tail);
        snprintf(tail + used, sizeof tail - used, "%s%s", used ? "\n" : "", note);
      }
    }
    snprintf(artifact_path, sizeof artifact_path, "%s/run.h5", dir);
    st = sw_db_prepare(
        db,
        "UPDATE runs SET status = ?5, pid = NULL, finished = ?6, exit_code = ?2, wall_s = ?3, "
        "cpu_s = ?4, failure = ?7, error = ?8, artifact = ?9, engine_version = ?10 WHERE id = ?1",
        &s, err);
  }
  if (st == JS_OK) {
    sqlite3_bind_text(s, 1, id, -1, SQLITE_STATIC);
    sqlite3_bind_int(s, 2, o->code);
    bind_or_null(s, 3, o->wall_s);
    bind_or_null(s, 4, o->cpu_s);
    sqlite3_bind_text(s, 5, failure ? "failed" : "done", -1, SQLITE_STATIC);
    sqlite3_bind_double(s, 6, sw_now());
    if (failure) {
      sqlite3_bind_text(s, 7, failure, -1, SQLITE_STATIC);
      sqlite3_bind_text(s, 8, tail, -1, SQLITE_TRANSIENT);
    }
    sqlite3_bind_text(s, 9, artifact_path, -1, SQLITE_TRANSIENT);
    if (!failure) sqlite3_bind_text(s, 10, a.version, -1, SQLITE_TRANSIENT);
    st = sw_db_write(db, s, err);
    sqlite3_finalize(s);
  }
  sw_artifact_free(&a);
  st = sw_db_end(db, st, err);
  fault_point("after-ingest");
  if (st == JS_OK && !failure)
    counts->done++;
  else if (st == JS_OK)
    counts->failed++;
  return st;
}

js_status sw_ledger_interrupt(sqlite3 *db, const char *id, bool not_an_attempt, sw_run_counts *counts,
                              js_error *err) {
  if (sw_db_begin(db, err) != JS_OK) return JS_ERR_IO;
  sqlite3_stmt *s;
  js_status st = JS_OK;
  if (sqlite3_prepare_v2(db,
                         "UPDATE runs SET status = 'interrupted', pid = NULL, attempts = attempts - ?2 "
                         "WHERE id = ?1 AND status = 'running'",
                         -1, &s, NULL) != SQLITE_OK)
    return sw_db_end(db, sw_db_fail(db, err), err);
  sqlite3_bind_text(s, 1, id, -1, SQLITE_STATIC);
  sqlite3_bind_int(s, 2, not_an_attempt ? 1 : 0);
  st = sw_db_write(db, s, err);
  sqlite3_finalize(s);
  st = sw_db_end(db, st, err);
  if (st == JS_OK && !not_an_attempt) counts->interrupted++;
  return st;
}

js_status sw_ledger_runnable(sqlite3 *db, long long study_id, int retries, int *n, js_error *err) {
  sqlite3_stmt *s;
  bool row = false;
  *n = 0;
  js_status st = sw_db_prepare(db, "SELECT count(*) FROM runs WHERE " RUNNABLE_SQL, &s, err);
  if (st == JS_OK) {
    sqlite3_bind_int64(s, 1, study_id);
    sqlite3_bind_int(s, 2, retries);
    st = sw_db_step(db, s, &row, err);
  }
  if (st == JS_OK && row) *n = sqlite3_column_int(s, 0);
  sqlite3_finalize(s);
  return st;
}

js_status sw_ledger_newest_artifact(sqlite3 *db, long long study_id, char *path, size_t len, js_error *err) {
  sqlite3_stmt *s;
  bool row = true;
  path[0] = '\0';
  js_status st =
      sw_db_prepare(db,
                    "SELECT artifact FROM runs WHERE study_id = ?1 AND status = 'done' AND artifact IS "
                    "NOT NULL ORDER BY finished DESC LIMIT 8",
                    &s, err);
  if (st == JS_OK) sqlite3_bind_int64(s, 1, study_id);
  while (st == JS_OK && !path[0] && (st = sw_db_step(db, s, &row, err)) == JS_OK && row) {
    const char *artifact = (const char *)sqlite3_column_text(s, 0);
    js_error ignored; /* a file HDF5 cannot open would make the engine refuse its arguments */
    hid_t f = artifact && strlen(artifact) < len && access(artifact, R_OK) == 0
                  ? js_h5_open(artifact, &ignored)
                  : H5I_INVALID_HID;
    if (f >= 0) snprintf(path, len, "%s", artifact), H5Fclose(f);
  }
  sqlite3_finalize(s);
  return st;
}

js_status sw_ledger_failed_for_good(sqlite3 *db, long long study_id, int retries, int *n, js_error *err) {
  sqlite3_stmt *s;
  *n = 0;
  js_status st = sw_db_prepare(
      db, "SELECT count(*) FROM runs WHERE study_id = ?1 AND status = 'failed' AND NOT " RETRYABLE_SQL, &s,
      err);
  if (st == JS_OK) {
    sqlite3_bind_int64(s, 1, study_id);
    sqlite3_bind_int(s, 2, retries);
    bool row = false;
    st = sw_db_step(db, s, &row, err);
    if (st == JS_OK && row) *n = sqlite3_column_int(s, 0);
  }
  sqlite3_finalize(s);
  return st;
}

js_status sw_ledger_set_slurm_jobs(sqlite3 *db, char (*ids)[17], int n, long long job, js_error *err) {
  if (sw_db_begin(db, err) != JS_OK) return JS_ERR_IO;
  sqlite3_stmt *u;
  js_status st = sw_db_prepare(db, "UPDATE runs SET slurm_job = ?2, slurm_task = ?3 WHERE id = ?1", &u, err);
  for (int k = 0; st == JS_OK && k < n; k++) {
    sqlite3_bind_text(u, 1, ids[k], -1, SQLITE_STATIC);
    sqlite3_bind_int64(u, 2, job);
    sqlite3_bind_int(u, 3, k);
    st = sw_db_write(db, u, err);
    sqlite3_reset(u);
  }
  sqlite3_finalize(u);
  return sw_db_end(db, st, err);
}

js_status sw_ledger_set_artifact(sqlite3 *db, const char *id, const char *artifact, js_error *err) {
  if (sw_db_begin(db, err) != JS_OK) return JS_ERR_IO;
  sqlite3_stmt *u;
  js_status st = sw_db_prepare(db, "UPDATE runs SET artifact = ?2 WHERE id = ?1", &u, err);
  if (st == JS_OK) {
    sqlite3_bind_text(u, 1, id, -1, SQLITE_STATIC);
    sqlite3_bind_text(u, 2, artifact, -1, SQLITE_TRANSIENT);
    st = sw_db_write(db, u, err);
  }
  sqlite3_finalize(u);
  return sw_db_end(db, st, err);
}

/* Grows *rows (of size elem) to hold one more than n; false when out of memory. */
js_status sw_ledger_slurm_running(sqlite3 *db, long long study_id, sw_slurm_run **runs, int *n,
                                  js_error *err) {
  sqlite3_stmt *q;
  *runs = NULL, *n = 0;
  int cap = 0;
  bool row = true;
  js_status st =
      sw_db_prepare(db,
                    "SELECT id, slurm_job, slurm_task, artifact, pid, lease_start, host FROM runs "
                    "WHERE study_id = ?1 AND status = 'running' AND backend = 'slurm' ORDER BY rowid",
                    &q, err);
  if (st == JS_OK) sqlite3_bind_int64(q, 1, study_id);
  while (st == JS_OK && (st = sw_db_step(db, q, &row, err)) == JS_OK && row) {
    if (!sw_grow_rows((void **)runs, *n, &cap, sizeof **runs)) {
      st = js_error_set(err, JS_ERR_NOMEM, "out of memory");
      break;
    }
    sw_slurm_run *r = &(*runs)[(*n)++];
    const char *artifact = (const char *)sqlite3_column_text(q, 3),
               *host = (const char *)sqlite3_column_text(q, 6);
    snprintf(r->id, sizeof r->id, "%s", (const char *)sqlite3_column_text(q, 0));
    r->has_job = sqlite3_column_type(q, 1) != SQLITE_NULL;
    r->job = sqlite3_column_int64(q, 1);
    r->task = sqlite3_column_int(q, 2);
    snprintf(r->artifact, sizeof r->artifact, "%s", artifact ? artifact : "");
    r->pid = sqlite3_column_int64(q, 4);
    r->ticks = (long long)sqlite3_column_double(q, 5);
    snprintf(r->host, sizeof r->host, "%s", host ? host : "");
  }
  sqlite3_finalize(q);
  if (st != JS_OK) free(*runs), *runs = NULL, *n = 0;
  return st;
}

js_status sw_ledger_slurm_jobs(sqlite3 *db, long long study_id, long long **jobs, int *n, js_error *err) {
  sqlite3_stmt *q;
  *jobs = NULL, *n = 0;
  int cap = 0;
  bool row = true;
  js_status st =
      sw_db_prepare(db,
                    "SELECT DISTINCT slurm_job FROM runs WHERE study_id = ?1 AND status = 'running' "
                    "AND backend = 'slurm' AND slurm_job IS NOT NULL ORDER BY slurm_job",
                    &q, err);
  if (st == JS_OK) sqlite3_bind_int64(q, 1, study_id);
  while (st == JS_OK && (st = sw_db_step(db, q, &row, err)) == JS_OK && row) {
    if (!sw_grow_rows((void **)jobs, *n, &cap, sizeof **jobs)) {
      st = js_error_set(err, JS_ERR_NOMEM, "out of memory");
      break;
    }
    (*jobs)[(*n)++] = sqlite3_column_int64(q, 0);
  }
  sqlite3_finalize(q);
  if (st != JS_OK) free(*jobs), *jobs = NULL, *n = 0;
  return st;
}
