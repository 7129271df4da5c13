#include "db.h"

#include <ctype.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "jetsim.h"
#include "order.h"
#include "schema_sql.h" /* SW_SCHEMA_SQL: results/schema.sql as a string (Makefile) */

enum { SCHEMA_VERSION = 8 };

js_status sw_db_exec(sqlite3 *db, const char *sql, js_error *err) {
  char *msg = NULL;
  if (sqlite3_exec(db, sql, NULL, NULL, &msg) != SQLITE_OK) {
    js_status st = js_error_set(err, JS_ERR_IO, "database %s: %s", sqlite3_db_filename(db, "main"),
                                msg ? msg : sqlite3_errmsg(db));
    sqlite3_free(msg);
    return st;
  }
  return JS_OK;
}

js_status sw_db_fail(sqlite3 *db, js_error *err) {
  return js_error_set(err, JS_ERR_IO, "database %s: %s", sqlite3_db_filename(db, "main"), sqlite3_errmsg(db));
}

js_status sw_db_prepare(sqlite3 *db, const char *sql, sqlite3_stmt **s, js_error *err) {
  if (sqlite3_prepare_v2(db, sql, -1, s, NULL) == SQLITE_OK) return JS_OK;
  return sw_db_fail(db, err);
}

static int user_version(sqlite3 *db) {
  sqlite3_stmt *s;
  int v = -1;
  if (sqlite3_prepare_v2(db, "PRAGMA user_version", -1, &s, NULL) == SQLITE_OK &&
      sqlite3_step(s) == SQLITE_ROW)
    v = sqlite3_column_int(s, 0);
  sqlite3_finalize(s);
  return v;
}

/* MIGRATIONS[v] takes a database from user_version v to v + 1. results/schema.sql is always
 * the newest schema; a new file gets it whole. */
static const char *const MIGRATIONS[SCHEMA_VERSION] = {
    [1] = "ALTER TABLE runs ADD COLUMN heartbeat REAL;"
          "ALTER TABLE runs ADD COLUMN backend TEXT NOT NULL DEFAULT 'local' CHECK (backend IN ('local', "
          "'slurm'));"
          "ALTER TABLE runs ADD COLUMN slurm_job INTEGER;"
          "ALTER TABLE runs ADD COLUMN slurm_task INTEGER;",
    [2] = "ALTER TABLE results ADD COLUMN e_kin_peak REAL;"
          "ALTER TABLE results ADD COLUMN t_e_kin_peak REAL;",
    [3] = "ALTER TABLE results ADD COLUMN jet_formed INTEGER;"
          "ALTER TABLE results ADD COLUMN press_overlap_mean REAL;"
          "ALTER TABLE results ADD COLUMN press_overlap_max REAL;"
          "ALTER TABLE results ADD COLUMN press_elastic_per_grain REAL;"
          "ALTER TABLE results ADD COLUMN press_ball_load REAL;"
          "ALTER TABLE results ADD COLUMN release_overlap_mean REAL;"
          "ALTER TABLE results ADD COLUMN release_overlap_max REAL;"
          "ALTER TABLE results ADD COLUMN release_elastic_per_grain REAL;"
          "ALTER TABLE results ADD COLUMN release_ball_load REAL;"
          "DROP VIEW run_view;"
          "CREATE VIEW run_view AS"
          "  SELECT s.name AS study, r.id AS run, r.status, r.replicate, r.point, r.attempts, r.failure,"
          "         x.v_jet_early, x.t_v_jet_early, x.omega_n, x.kn, x.m_star, r.wall_s, r.artifact,"
          "         x.jet_formed, x.release_overlap_mean, x.release_ball_load"
          "  FROM runs r JOIN studies s ON s.id = r.study_id LEFT JOIN results x ON x.run_id = r.id;"
          "ALTER TABLE fits ADD COLUMN beta_ci95 REAL;"
          "ALTER TABLE fits ADD COLUMN no_jet INTEGER;"
          "DROP VIEW fit_view;"
          "CREATE VIEW fit_view AS"
          "  SELECT s.name AS study, f.kind, f.beta, f.beta_se, f.intercept, f.intercept_se, f.r2, f.n, "
          "f.fitted,"
          "         f.beta_ci95, f.no_jet"
          "  FROM fits f JOIN studies s ON s.id = f.study_id;",
    [4] = NULL, /* rekey_runs: run ids gain the study's name */
    [5] = "ALTER TABLE results ADD COLUMN press_end_reason INTEGER;"
          "ALTER TABLE results ADD COLUMN hold_end_reason INTEGER;",
    [6] = "ALTER TABLE results ADD COLUMN fall_end_reason INTEGER;"
          "ALTER TABLE results ADD COLUMN settle_packing_fraction REAL;",
    /* the reasons as words, read back from the numbers for the runs already recorded */
    [7] = "ALTER TABLE results ADD COLUMN press_end TEXT;"
          "ALTER TABLE results ADD COLUMN hold_end TEXT;"
          "ALTER TABLE results ADD COLUMN fall_end TEXT;"
          "UPDATE results SET"
          "  press_end = CASE press_end_reason WHEN 1 THEN 'target' WHEN 2 THEN 'overlap_limit' END,"
          "  hold_end = CASE hold_end_reason WHEN 1 THEN 'at_rest' WHEN 2 THEN 'hold_max_time' END,"
          "  fall_end = CASE fall_end_reason WHEN 0 THEN 'no_fall' WHEN 1 THEN 'at_rest' WHEN 2 THEN "
          "'fall_max_time' WHEN 3 THEN 'whole_fall' END;",
};

/* Schema 4 -> 5: a run's id was its point's hash alone, so that a second study sharing a point
 * with a first on the same scene found the run taken and ran nothing. Every id becomes
 * sw_run_id(old id, study name), in runs and in the tables that refer to it. (An interrupted
 * run's checkpoint stays in the directory named by its old id: it starts again.) */
static js_status rekey_runs(sqlite3 *db, js_error *err) {
  sqlite3_stmt *q = NULL, *u[3] = {NULL, NULL, NULL};
  static const char *const UPDATES[3] = {"UPDATE params SET run_id = ?2 WHERE run_id = ?1",
                                         "UPDATE results SET run_id = ?2 WHERE run_id = ?1",
                                         "UPDATE runs SET id = ?2 WHERE id = ?1"};
  js_status st = sw_db_exec(db, "PRAGMA defer_foreign_keys = ON", err);
  if (st == JS_OK)
    st = sw_db_prepare(db, "SELECT r.id, s.name FROM runs r JOIN studies s ON s.id = r.study_id", &q, err);
  for (int k = 0; k < 3 && st == JS_OK; k++) st = sw_db_prepare(db, UPDATES[k], &u[k], err);
  int n = 0, cap = 0;
  char(*ids)[2][17] = NULL;
  bool row = true;
  while (st == JS_OK && (st = sw_db_step(db, q, &row, err)) == JS_OK && row) {
    if (!sw_grow_rows((void **)&ids, n, &cap, sizeof *ids)) {
      st = js_error_set(err, JS_ERR_NOMEM, "out of memory");
      break;
    }
    snprintf(ids[n][0], 17, "%s", (const char *)sqlite3_column_text(q, 0));
    sw_run_id(ids[n][0], (const char *)sqlite3_column_text(q, 1), ids[n][1]);
    n++;
  }
  for (int i = 0; i < n && st == JS_OK; i++)
    for (int k = 0; k < 3 && st == JS_OK; k++) {
      sqlite3_bind_text(u[k], 1, ids[i][0], -1, SQLITE_STATIC);
      sqlite3_bind_text(u[k], 2, ids[i][1], -1, SQLITE_STATIC);
      st = sw_db_write(db, u[k], err);
      sqlite3_reset(u[k]);
    }
  free(ids);
  sqlite3_finalize(q);
  for (int k = 0; k < 3; k++) sqlite3_finalize(u[k]);
  return st;
}

/* Whether the results table of db has the column. */
static bool has_result_column(sqlite3 *db, const char *column) {
  sqlite3_stmt *q = NULL;
  bool found = sqlite3_prepare_v2(db, "SELECT 1 FROM pragma_table_info('results') WHERE name = ?1", -1, &q,
                                  NULL) == SQLITE_OK &&
               sqlite3_bind_text(q, 1, column, -1, SQLITE_STATIC) == SQLITE_OK &&
               sqlite3_step(q) == SQLITE_ROW;
  sqlite3_finalize(q);
  return found;
}

/* How many of the result table's columns the file's results table lacks; *first: the first of them. */
static int missing_result_columns(sqlite3 *db, const char **first) {
  size_t n;
  const js_result_field *fields = js_result_fields(&n);
  int missing = 0;
  *first = NULL;
  for (size_t k = 0; k < n; k++)
    if (!has_result_column(db, fields[k].column)) missing++, *first = *first ? *first : fields[k].column;
  return missing;
}

/* The results table's columns follow the engine's result table (engine/result_table.c): a column
 * the file lacks (a result this jetsweep keeps and the one that made the file did not) is added,
 * NULL for the runs already recorded. A new result needs no migration of its own. */
static js_status add_result_columns(sqlite3 *db, const char *path, js_error *err) {
  size_t n;
  const js_result_field *fields = js_result_fields(&n);
  const char *first;
  if (missing_result_columns(db, &first) == 0) return JS_OK;
  js_status st = sw_db_exec(db, "BEGIN IMMEDIATE", err);
  for (size_t k = 0; st == JS_OK && k < n; k++) {
    if (has_result_column(db, fields[k].column)) continue; /* another runner may have added it */
    char sql[256];
    snprintf(sql, sizeof sql, "ALTER TABLE results ADD COLUMN %s %s", fields[k].column,
             js_result_sql_type(fields[k].type));
    st = sw_db_exec(db, sql, err);
    if (st != JS_OK) js_error_prefix(err, "%s: adding the results column %s", path, fields[k].column);
  }
  return st == JS_OK ? sw_db_exec(db, "COMMIT", err) : (sw_db_exec(db, "ROLLBACK", &(js_error){0}), st);
}

/* For a query, which never changes a file: a results column the file lacks (a result this
 * jetsweep records and the one that made the file did not) is an error saying what adds it. */
static js_status check_result_columns(sqlite3 *db, const char *path, js_error *err) {
  const char *first;
  const int missing = missing_result_columns(db, &first);
  if (!missing) return JS_OK;
  return js_error_set(
      err, JS_ERR_IO,
      "%s: its results table lacks %s%s, which this jetsweep records: a query never changes a "
      "database; the next `jetsweep run` on it adds %s",
      path, first, missing > 1 ? " and more" : "", missing > 1 ? "them" : "it");
}

/* Brings the database from version v to SCHEMA_VERSION in one transaction. */
static js_status migrate(sqlite3 *db, const char *path, js_error *err) {
  js_status st = sw_db_exec(db, "BEGIN IMMEDIATE", err);
  if (st != JS_OK) return st;
  int v = user_version(db); /* another runner may have migrated it meanwhile */
  if (v == 0) {
    st = sw_db_exec(db, SW_SCHEMA_SQL, err);
    v = SCHEMA_VERSION;
  }
  for (; st == JS_OK && v < SCHEMA_VERSION; v++) {
    js_error why = {0};
    st = MIGRATIONS[v] ? sw_db_exec(db, MIGRATIONS[v], &why) : rekey_runs(db, &why);
    if (st != JS_OK)
      js_error_set(err, JS_ERR_IO, "%s: migration from schema version %d failed: %s", path, v, why.msg);
  }
  char sql[64];
  snprintf(sql, sizeof sql, "PRAGMA user_version = %d", SCHEMA_VERSION);
  if (st == JS_OK) st = sw_db_exec(db, sql, err);
  if (st == JS_OK) return sw_db_exec(db, "COMMIT", err);
  sw_db_exec(db, "ROLLBACK", NULL);
  return st;
}

/* Runs that a runner is working on now: status running, heartbeat within SW_LEASE_TIMEOUT_S.
 * 0 for a schema without heartbeats (version 1: no runner of it can be told alive). */
static int runs_in_progress(sqlite3 *db) {
  sqlite3_stmt *s = NULL;
  if (sqlite3_prepare_v2(db, "SELECT count(*) FROM runs WHERE status = 'running' AND heartbeat > ?1", -1, &s,
                         NULL) != SQLITE_OK) {
    sqlite3_finalize(s);
    return 0;
  }
  sqlite3_bind_double(s, 1, (double)time(NULL) - SW_LEASE_TIMEOUT_S);
  int n = sqlite3_step(s) == SQLITE_ROW ? sqlite3_column_int(s, 0) : 0;
  sqlite3_finalize(s);
  return n;
}

static int point_collation(void *unused, int la, const void *a, int lb, const void *b) {
  (void)unused;
  return sw_point_order(a, (size_t)la, b, (size_t)lb);
}

js_status sw_db_open(sqlite3 **db, const char *path, js_error *err) {
  if (sqlite3_open(path, db) != SQLITE_OK) {
    js_error_set(err, JS_ERR_IO, "%s: cannot open database: %s", path, sqlite3_errmsg(*db));
    sqlite3_close(*db);
    *db = NULL;
    return JS_ERR_IO;
  }
  sqlite3_busy_timeout(*db, 10000);
  /* "ORDER BY point COLLATE point" lists the points by their values (order.h); a collation lives in
   * this connection only, so the schema's views never name it and the sqlite3 shell reads them */
  if (sqlite3_create_collation(*db, "point", SQLITE_UTF8, NULL, point_collation) != SQLITE_OK) {
    js_error_set(err, JS_ERR_IO, "%s: cannot register the point order: %s", path, sqlite3_errmsg(*db));
    sqlite3_close(*db);
    *db = NULL;
    return JS_ERR_IO;
  }
  /* switching a new file to WAL needs an exclusive lock: a second runner starting at the same
   * moment retries for up to 10 s */
  int rc = SQLITE_BUSY;
  for (int tries = 0; tries < 200 && (rc == SQLITE_BUSY || rc == SQLITE_LOCKED); tries++) {
    rc = sqlite3_exec(*db, "PRAGMA journal_mode=WAL", NULL, NULL, NULL);
    if (rc == SQLITE_BUSY || rc == SQLITE_LOCKED) usleep(50000);
  }
  js_status st = rc == SQLITE_OK ? sw_db_exec(*db, "PRAGMA foreign_keys=ON;", err)
                                 : js_error_set(err, JS_ERR_IO, "%s: cannot switch to WAL: %s", path,
                                                sqlite3_errmsg(*db));
  int v = st == JS_OK ? user_version(*db) : -1, busy = 0;
  if (st == JS_OK && v > 0 && v < SCHEMA_VERSION && (busy = runs_in_progress(*db)) > 0)
    st =
        js_error_set(err, JS_ERR_IO,
                     "%s: schema version %d, older than this jetsweep's %d, with %d runs in progress (a "
                     "runner beat within the last %d s): upgrading it now would stop that runner at its next "
                     "write; let it finish or stop it, then run this command again",
                     path, v, SCHEMA_VERSION, busy, (int)SW_LEASE_TIMEOUT_S);
  else if (st == JS_OK && v >= 0 && v < SCHEMA_VERSION)
    st = migrate(*db, path, err);
  else if (st == JS_OK && v > SCHEMA_VERSION) {
    st = js_error_set(err, JS_ERR_IO, "%s: schema version %d is newer than this jetsweep (%d)", path, v,
                      SCHEMA_VERSION);
  }
  if (st == JS_OK) st = add_result_columns(*db, path, err);
  if (st != JS_OK) {
    if (err && !err->msg[0]) js_error_set(err, JS_ERR_IO, "%s: cannot set up the schema", path);
    sqlite3_close(*db);
    *db = NULL;
  }
  return st;
}

/* path as a file: URI (RFC 3986: every byte but the unreserved ones and '/' percent-encoded). */
static void file_uri(const char *path, const char *query, char *out, size_t len) {
  size_t k = (size_t)snprintf(out, len, "file:");
  for (const unsigned char *c = (const unsigned char *)path; *c && k + 4 < len; c++)
    if (isalnum(*c) || strchr("-._~/", *c))
      out[k++] = (char)*c;
    else
      k += (size_t)snprintf(out + k, len - k, "%%%02X", *c);
  snprintf(out + k, len - k, "%s", query);
}

js_status sw_db_open_query(sqlite3 **db, const char *path, js_error *err) {
  *db = NULL;
  char dir[4096], uri[3 * 4096 + 32];
  snprintf(dir, sizeof dir, "%s", path);
  char *slash = strrchr(dir, '/');
  if (slash) *slash = '\0';
  /* a WAL database is read through its -shm file, which a read-only directory cannot hold: there it
   * is read as immutable (no locks: what a runner writes meanwhile is not seen) */
  bool immutable = access(slash ? (dir[0] ? dir : "/") : ".", W_OK) != 0;
  file_uri(path, immutable ? "?immutable=1" : "", uri, sizeof uri);
  if (sqlite3_open_v2(uri, db, SQLITE_OPEN_READONLY | SQLITE_OPEN_URI, NULL) != SQLITE_OK) {
    js_error_set(err, JS_ERR_IO, "%s: cannot open database: %s", path, sqlite3_errmsg(*db));
    sqlite3_close(*db);
    *db = NULL;
    return JS_ERR_IO;
  }
  sqlite3_busy_timeout(*db, 10000);
  js_status st = JS_OK;
  if (sqlite3_create_collation(*db, "point", SQLITE_UTF8, NULL, point_collation) != SQLITE_OK)
    st = js_error_set(err, JS_ERR_IO, "%s: cannot register the point order: %s", path, sqlite3_errmsg(*db));
  int v = st == JS_OK ? user_version(*db) : -1;
  if (st == JS_OK && v < 0)
    st = js_error_set(err, JS_ERR_IO, "%s: cannot read the schema version: %s", path, sqlite3_errmsg(*db));
  else if (st == JS_OK && v < SCHEMA_VERSION)
    st = js_error_set(
        err, JS_ERR_IO,
        "%s: schema version %d, older than this jetsweep's %d: a query never changes a database; "
        "the next `jetsweep run` on it upgrades it",
        path, v, SCHEMA_VERSION);
  else if (st == JS_OK && v > SCHEMA_VERSION)
    st = js_error_set(err, JS_ERR_IO, "%s: schema version %d is newer than this jetsweep (%d)", path, v,
                      SCHEMA_VERSION);
  if (st == JS_OK) st = check_result_columns(*db, path, err);
  if (st != JS_OK) sqlite3_close(*db), *db = NULL;
  return st;
}

void sw_db_close(sqlite3 *db) { sqlite3_close(db); }

js_status sw_db_begin(sqlite3 *db, js_error *err) { return sw_db_exec(db, "BEGIN IMMEDIATE", err); }

js_status sw_db_end(sqlite3 *db, js_status st, js_error *err) {
  if (st == JS_OK) return sw_db_exec(db, "COMMIT", err);
  sw_db_exec(db, "ROLLBACK", NULL);
  return st;
}

js_status sw_db_study(sqlite3 *db, const sw_study *study, long long *study_id, js_error *err) {
  sqlite3_stmt *s;
  const char *sql = "INSERT INTO studies(name, file, scene, created) VALUES (?1, ?2, ?3, ?4) "
                    "ON CONFLICT(name) DO UPDATE SET file = ?2, scene = ?3 RETURNING id";
  js_status st = sw_db_begin(db, err);
  if (st != JS_OK) return st;
  if (sqlite3_prepare_v2(db, sql, -1, &s, NULL) != SQLITE_OK) return sw_db_end(db, sw_db_fail(db, err), err);
  sqlite3_bind_text(s, 1, study->name, -1, SQLITE_STATIC);
  sqlite3_bind_text(s, 2, study->path, -1, SQLITE_STATIC);
  sqlite3_bind_text(s, 3, study->scene, -1, SQLITE_STATIC);
  sqlite3_bind_double(s, 4, (double)time(NULL));
  if (sqlite3_step(s) == SQLITE_ROW)
    *study_id = sqlite3_column_int64(s, 0);
  else
    st = sw_db_fail(db, err);
  sqlite3_finalize(s);
  return sw_db_end(db, st, err);
}

js_status sw_db_add_points(sqlite3 *db, long long study_id, const sw_point *points, int n, int *added,
                           js_error *err) {
  *added = 0;
  js_status st = sw_db_begin(db, err);
  if (st != JS_OK) return st;
  sqlite3_stmt *run = NULL, *param = NULL;
  if (sqlite3_prepare_v2(
          db,
          "INSERT INTO runs(id, study_id, point, replicate, status) VALUES (?1, ?2, ?3, ?4, 'pending') "
          "ON CONFLICT(id) DO NOTHING",
          -1, &run, NULL) != SQLITE_OK ||
      sqlite3_prepare_v2(
          db, "INSERT OR IGNORE INTO params(run_id, key, value_real, value_text) VALUES (?1, ?2, ?3, ?4)", -1,
          &param, NULL) != SQLITE_OK)
    st = sw_db_fail(db, err);
  for (int i = 0; st == JS_OK && i < n; i++) {
    sqlite3_bind_text(run, 1, points[i].id, -1, SQLITE_STATIC);
    sqlite3_bind_int64(run, 2, study_id);
    sqlite3_bind_text(run, 3, points[i].canonical, -1, SQLITE_STATIC);
    sqlite3_bind_int(run, 4, points[i].replicate);
    st = sw_db_write(db, run, err);
    *added += sqlite3_changes(db) > 0;
    sqlite3_reset(run);
    /* parameters, typed: one row per "key=value" line */
    char *copy = strdup(points[i].canonical);
    if (!copy) st = js_error_set(err, JS_ERR_NOMEM, "out of memory");
    for (char *line = copy ? strtok(copy, "\n") : NULL; st == JS_OK && line; line = strtok(NULL, "\n")) {
      char *eq = strchr(line, '=');
      if (!eq) continue;
      *eq = '\0';
      char *end;
      double v = strtod(eq + 1, &end);
      sqlite3_bind_text(param, 1, points[i].id, -1, SQLITE_STATIC);
      sqlite3_bind_text(param, 2, line, -1, SQLITE_TRANSIENT);
      if (end != eq + 1 && *end == '\0')
        sqlite3_bind_double(param, 3, v);
      else
        sqlite3_bind_null(param, 3);
      sqlite3_bind_text(param, 4, eq + 1, -1, SQLITE_TRANSIENT);
      st = sw_db_write(db, param, err);
      sqlite3_reset(param);
    }
    free(copy);
  }
  sqlite3_finalize(run);
  sqlite3_finalize(param);
  return sw_db_end(db, st, err);
}

js_status sw_db_step(sqlite3 *db, sqlite3_stmt *s, bool *row, js_error *err) {
  int rc = sqlite3_step(s);
  *row = rc == SQLITE_ROW;
  if (rc == SQLITE_ROW || rc == SQLITE_DONE) return JS_OK;
  return sw_db_fail(db, err);
}

js_status sw_db_write(sqlite3 *db, sqlite3_stmt *s, js_error *err) {
  return sqlite3_step(s) == SQLITE_DONE ? JS_OK : sw_db_fail(db, err);
}

bool sw_grow_rows(void **rows, int n, int *cap, size_t elem) {
  if (n < *cap) return true;
  int more = *cap ? 2 * *cap : 64;
  void *bigger = realloc(*rows, (size_t)more * elem);
  if (!bigger) return false;
  *rows = bigger, *cap = more;
  return true;
}

js_status sw_db_study_id(sqlite3 *db, const char *name, long long *study_id, js_error *err) {
  sqlite3_stmt *s;
  bool row = false;
  *study_id = -1;
  js_status st = sw_db_prepare(db, "SELECT id FROM studies WHERE name = ?1", &s, err);
  if (st == JS_OK) sqlite3_bind_text(s, 1, name, -1, SQLITE_STATIC);
  if (st == JS_OK) st = sw_db_step(db, s, &row, err);
  if (st == JS_OK && row) *study_id = sqlite3_column_int64(s, 0);
  sqlite3_finalize(s);
  return st;
}

js_status sw_db_unknown_study(sqlite3 *db, const char *name, const char *path, js_error *err) {
  char names[600] = "";
  size_t used = 0;
  int n = 0;
  sqlite3_stmt *s;
  js_status st = sw_db_prepare(db, "SELECT name FROM studies ORDER BY name", &s, err);
  bool row = true;
  while (st == JS_OK && (st = sw_db_step(db, s, &row, err)) == JS_OK && row) {
    const char *study = (const char *)sqlite3_column_text(s, 0);
    size_t len = strlen(study ? study : "");
    if (used + len + 8 < sizeof names) /* the names that fit, then "..." */
      used += (size_t)snprintf(names + used, sizeof names - used, "%s%s", n ? ", " : "", study ? study : "");
    else if (used + 5 < sizeof names && !strstr(names, ", ..."))
      used += (size_t)snprintf(names + used, sizeof names - used, ", ...");
    n++;
  }
  sqlite3_finalize(s);
  if (st != JS_OK) return st;
  return js_error_set(err, JS_ERR_INPUT, "study '%s' is not in %s (%s%s)", name, path,
                      n ? "it has: " : "it has no studies yet", names);
}

js_status sw_db_run_exists(sqlite3 *db, const char *run_id, bool *exists, js_error *err) {
  sqlite3_stmt *s;
  *exists = false;
  js_status st = sw_db_prepare(db, "SELECT 1 FROM runs WHERE id = ?1", &s, err);
  if (st == JS_OK) sqlite3_bind_text(s, 1, run_id, -1, SQLITE_STATIC);
  if (st == JS_OK) st = sw_db_step(db, s, exists, err);
  sqlite3_finalize(s);
  return st;
}

js_status sw_db_each_run(sqlite3 *db, long long study_id,
                         void (*each)(void *user, const char *id, const char *point), void *user,
                         js_error *err) {
  sqlite3_stmt *s;
  bool row = true;
  js_status st = sw_db_prepare(db, "SELECT id, point FROM runs WHERE study_id = ?1 ORDER BY rowid", &s, err);
  if (st == JS_OK) sqlite3_bind_int64(s, 1, study_id);
  while (st == JS_OK && (st = sw_db_step(db, s, &row, err)) == JS_OK && row)
    each(user, (const char *)sqlite3_column_text(s, 0), (const char *)sqlite3_column_text(s, 1));
  sqlite3_finalize(s);
  return st;
}

js_status sw_db_each_status(sqlite3 *db, const char *study,
                            void (*each)(void *user, const sw_status_counts *c), void *user, js_error *err) {
  sqlite3_stmt *s;
  bool row = true;
  js_status st = sw_db_prepare(
      db,
      "SELECT s.name, sum(r.status = 'done'), sum(r.status = 'failed'), sum(r.status = 'running'), "
      "sum(r.status = 'pending'), sum(r.status = 'interrupted'), count(r.id) FROM studies s "
      "LEFT JOIN runs r ON r.study_id = s.id WHERE ?1 IS NULL OR s.name = ?1 GROUP BY s.id ORDER BY s.name",
      &s, err);
  if (st == JS_OK && study) sqlite3_bind_text(s, 1, study, -1, SQLITE_STATIC);
  while (st == JS_OK && (st = sw_db_step(db, s, &row, err)) == JS_OK && row) {
    sw_status_counts c = {(const char *)sqlite3_column_text(s, 0),
                          sqlite3_column_int(s, 1),
                          sqlite3_column_int(s, 2),
                          sqlite3_column_int(s, 3),
                          sqlite3_column_int(s, 4),
                          sqlite3_column_int(s, 5),
                          sqlite3_column_int(s, 6)};
    each(user, &c);
  }
  sqlite3_finalize(s);
  return st;
}

static double column_or_nan(sqlite3_stmt *s, int k) {
  return sqlite3_column_type(s, k) == SQLITE_NULL ? NAN : sqlite3_column_double(s, k);
}

js_status sw_db_each_result(sqlite3 *db, const char *study,
                            void (*each)(void *user, const sw_result_row *row), void *user, js_error *err) {
  sqlite3_stmt *s;
  bool row = true;
  js_status st = sw_db_prepare(
      db,
      "SELECT r.id, r.status, r.point, r.failure, x.v_jet_early, x.t_v_jet_early, "
      "x.omega_n, x.release_ball_load, x.jet_formed, coalesce(x.press_end, ''), "
      "coalesce(x.hold_end, ''), coalesce(x.fall_end, '') FROM runs r JOIN studies s ON s.id = "
      "r.study_id LEFT JOIN "
      "results x ON x.run_id = r.id WHERE s.name = ?1 ORDER BY r.point COLLATE point, r.replicate",
      &s, err);
  if (st == JS_OK) sqlite3_bind_text(s, 1, study, -1, SQLITE_STATIC);
  while (st == JS_OK && (st = sw_db_step(db, s, &row, err)) == JS_OK && row) {
    const char *failure = (const char *)sqlite3_column_text(s, 3);
    sw_result_row r = {.run = (const char *)sqlite3_column_text(s, 0),
                       .status = (const char *)sqlite3_column_text(s, 1),
                       .point = (const char *)sqlite3_column_text(s, 2),
                       .failure = failure ? failure : "",
                       .v_jet_early = column_or_nan(s, 4),
                       .t_v_jet_early = column_or_nan(s, 5),
                       .omega_n = column_or_nan(s, 6),
                       .release_ball_load = column_or_nan(s, 7),
                       .jet_formed = sqlite3_column_type(s, 8) == SQLITE_NULL ? -1 : sqlite3_column_int(s, 8),
                       .press_end = (const char *)sqlite3_column_text(s, 9),
                       .hold_end = (const char *)sqlite3_column_text(s, 10),
                       .fall_end = (const char *)sqlite3_column_text(s, 11)};
    each(user, &r);
  }
  sqlite3_finalize(s);
  return st;
}
