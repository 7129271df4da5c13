#include "joblog.h"

#include <stdbool.h>
#include <time.h>

#include "db.h"
#include "report.h"

/* A unix time as "2026-12-22T06:34:55Z", or "-" for NULL. */
static void utc_text(sqlite3_stmt *s, int col, char out[32]) {
  if (sqlite3_column_type(s, col) == SQLITE_NULL) {
    snprintf(out, 32, "-");
    return;
  }
  time_t t = (time_t)sqlite3_column_double(s, col);
  struct tm tm;
  if (!gmtime_r(&t, &tm) || strftime(out, 32, "%Y-%m-%dT%H:%M:%SZ", &tm) == 0) snprintf(out, 32, "-");
}

/* A column as text for the log: "-" for NULL, reals with 1 decimal (seconds). */
static void field(sqlite3_stmt *s, int col, char out[64]) {
  switch (sqlite3_column_type(s, col)) {
  case SQLITE_NULL:
    snprintf(out, 64, "-");
    break;
  case SQLITE_FLOAT:
    snprintf(out, 64, "%.1f", sqlite3_column_double(s, col));
    break;
  default:
    snprintf(out, 64, "%s", (const char *)sqlite3_column_text(s, col));
  }
}

js_status sw_joblog(sqlite3 *db, const char *study, FILE *out, js_error *err) {
  sqlite3_stmt *s;
  bool row = true;
  js_status st = sw_db_prepare(db,
                               "SELECT r.id, r.host, r.started, r.finished, r.wall_s, r.cpu_s, r.exit_code, "
                               "r.status, r.attempts, r.failure, r.point FROM runs r JOIN studies s ON "
                               "s.id = r.study_id WHERE s.name = ?1 AND r.started IS NOT NULL "
                               "ORDER BY r.started, r.id",
                               &s, err);
  if (st == JS_OK) {
    sqlite3_bind_text(s, 1, study, -1, SQLITE_STATIC);
    fputs("run\thost\tstart\tend\twall_s\tcpu_s\texit\tstatus\tattempts\tfailure\toverrides\n", out);
  }
  while (st == JS_OK && (st = sw_db_step(db, s, &row, err)) == JS_OK && row) {
    char start[32], end[32], f[8][64], point[2048];
    utc_text(s, 2, start);
    utc_text(s, 3, end);
    const int cols[] = {0, 1, 4, 5, 6, 7, 8, 9};
    for (int k = 0; k < 8; k++) field(s, cols[k], f[k]);
    const char *text = (const char *)sqlite3_column_text(s, 10);
    sw_report_one_line(text ? text : "", point, sizeof point);
    fprintf(out, "%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\n", f[0], f[1], start, end, f[2], f[3], f[4],
            f[5], f[6], f[7], point);
  }
  sqlite3_finalize(s);
  return st;
}
