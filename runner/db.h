#pragma once
/* The results database (SQLite): schema results/schema.sql, versioned with PRAGMA
 * user_version, WAL and a busy timeout so that readers never block the one writer. */

#include <sqlite3.h>
#include <stdbool.h>

#include "jetsim.h"
#include "study.h"

/* A lease whose runner is on another host counts as dead when its heartbeat is this old
 * (ledger.c); a run whose heartbeat is younger is in progress. */
enum { SW_LEASE_TIMEOUT_S = 300 };

/* Opens (creating and migrating) the database at path. An older schema is not migrated while
 * runs in it are in progress (their runner's heartbeat younger than SW_LEASE_TIMEOUT_S): that
 * runner, an older jetsweep, could not record them in the new schema. Then it fails, saying so. */
js_status sw_db_open(sqlite3 **db, const char *path, js_error *err);

/* Opens an existing database for queries alone (status, results, export, plot, figure, report,
 * plan): read-only, never upgraded (an older schema is an error saying that the next `jetsweep run`
 * upgrades it, since a runner of that older version may still be at work on it), and in a directory
 * this user cannot write (where a WAL database's -shm file cannot be made) read as immutable. */
js_status sw_db_open_query(sqlite3 **db, const char *path, js_error *err);
void sw_db_close(sqlite3 *db);

/* Runs SQL without results; err names the statement's failure. */
js_status sw_db_exec(sqlite3 *db, const char *sql, js_error *err);

/* An I/O error naming the database file and SQLite's last message. */
js_status sw_db_fail(sqlite3 *db, js_error *err);

/* Prepares one statement into *s (the caller finalizes it, also after a failure: *s is then
 * NULL); a failure is an I/O error naming SQLite's message. */
js_status sw_db_prepare(sqlite3 *db, const char *sql, sqlite3_stmt **s, js_error *err);

/* Every write is one of these transactions: BEGIN IMMEDIATE takes the write lock first, so
 * that a second runner waits in the busy handler (an autocommit read-then-write in WAL mode
 * can fail at once with SQLITE_BUSY when another connection committed in between).
 * sw_db_end commits when st is JS_OK, else rolls back; returns st or the commit's failure. */
js_status sw_db_begin(sqlite3 *db, js_error *err);
js_status sw_db_end(sqlite3 *db, js_status st, js_error *err);

/* The study's row id, inserting it if new. */
js_status sw_db_study(sqlite3 *db, const sw_study *study, long long *study_id, js_error *err);

/* Inserts the points that are not in the database yet (pending); existing runs are kept as
 * they are. *added counts the new ones. */
js_status sw_db_add_points(sqlite3 *db, long long study_id, const sw_point *points, int n, int *added,
                           js_error *err);

/* Steps s: JS_OK with *row true for a row, false at the end; any other outcome (a damaged
 * file, a lock held too long) is an I/O error naming SQLite's message. */
js_status sw_db_step(sqlite3 *db, sqlite3_stmt *s, bool *row, js_error *err);

/* Steps s, a statement that returns no rows (INSERT, UPDATE): JS_OK when it has run, else an
 * I/O error as sw_db_step's. */
js_status sw_db_write(sqlite3 *db, sqlite3_stmt *s, js_error *err);

/* For the loops that collect a query's rows: makes room in *rows (elements of elem bytes) for
 * row n, doubling *cap. False when out of memory (*rows is then unchanged). */
bool sw_grow_rows(void **rows, int n, int *cap, size_t elem);

/* The row id of the study called name, or -1 when it is not in the database. */
js_status sw_db_study_id(sqlite3 *db, const char *name, long long *study_id, js_error *err);

/* The input error for a study that is not in the database at path: "study 'NAME' is not in PATH
 * (it has: A, B, ...)" or "(it has no studies yet)". Returns JS_ERR_INPUT, or the database's
 * error when the names cannot be read. */
js_status sw_db_unknown_study(sqlite3 *db, const char *name, const char *path, js_error *err);

/* Whether a run with this id is in the database (of any study). */
js_status sw_db_run_exists(sqlite3 *db, const char *run_id, bool *exists, js_error *err);

/* Calls each(user, id, point) for every run of the study, in the order they were added. */
js_status sw_db_each_run(sqlite3 *db, long long study_id,
                         void (*each)(void *user, const char *id, const char *point), void *user,
                         js_error *err);

/* How many runs of a study are in each state. */
typedef struct {
  const char *study;
  int done, failed, running, pending, interrupted, total;
} sw_status_counts;

/* Calls each(user, counts) per study (only the one called study when it is not NULL), by name. */
js_status sw_db_each_status(sqlite3 *db, const char *study,
                            void (*each)(void *user, const sw_status_counts *c), void *user, js_error *err);

/* One run of a study with its results; a number that is NULL in the database is NaN. */
typedef struct {
  const char *run, *status, *point, *failure; /* failure: "" when none */
  double v_jet_early, t_v_jet_early, omega_n, release_ball_load;
  int jet_formed; /* 1, 0, or -1 when not recorded */
  /* what ended the press, the hold and the fall, as the database's words (results/schema.sql:
   * press_end, hold_end, fall_end), "" when not recorded */
  const char *press_end, *hold_end, *fall_end;
} sw_result_row;

/* Calls each(user, row) for every run of the study, by point and replicate. */
js_status sw_db_each_result(sqlite3 *db, const char *study,
                            void (*each)(void *user, const sw_result_row *row), void *user, js_error *err);
