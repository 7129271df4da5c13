#pragma once
/* The results database (SQLite): schema results/schema.sql, versioned with PRAGMA
 * user_version, WAL and a busy timeout so that readers never block the one writer. */

#include <sqlite3.h>
#include <stdbool.h>

#include "error.h"
#include "study.h"

/* Opens (creating and migrating) the database at path. */
js_status sw_db_open(sqlite3 **db, const char *path, js_error *err);
void sw_db_close(sqlite3 *db);

/* Runs SQL without results; err names the statement's failure. */
js_status sw_db_exec(sqlite3 *db, const char *sql, js_error *err);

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
