#include "artifact.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "db.h"

/* Whether the run ran the paper's process: its /keys say so. */
static bool ran_process(hid_t f) {
  hid_t g = H5Gopen2(f, "keys", H5P_DEFAULT);
  if (g < 0) return false;
  char *v = NULL;
  js_error err;
  bool on = js_h5_get_attr_string(g, "process.enabled", &v, &err) == JS_OK && !strcmp(v, "on");
  free(v);
  H5Gclose(g);
  return on;
}

static bool read_field(hid_t f, const js_result_field *rf, size_t k, sw_artifact *a) {
  js_error err;
  if (H5Aexists(f, rf->attr) <= 0) return false;
  if (rf->type == JS_RESULT_TEXT) return js_h5_get_attr_string(f, rf->attr, &a->text[k], &err) == JS_OK;
  return js_h5_get_attr_double(f, rf->attr, &a->num[k], &err) == JS_OK;
}

bool sw_artifact_read(const char *dir, sw_artifact *a, char *why, size_t len) {
  size_t n;
  const js_result_field *fields = js_result_fields(&n);
  memset(a, 0, sizeof *a);
  snprintf(a->version, sizeof a->version, "?");
  if (n > SW_ARTIFACT_MAX_FIELDS)
    return snprintf(why, len, "the result table has %zu rows, more than %d", n, SW_ARTIFACT_MAX_FIELDS),
           false;
  a->n = n;
  for (size_t k = 0; k < n; k++) a->num[k] = NAN;
  char path[2100];
  snprintf(path, sizeof path, "%s/run.h5", dir);
  js_error err;
  hid_t f = js_h5_open(path, &err);
  if (f < 0) return snprintf(why, len, "%s", err.msg), false;
  char *status = NULL, *version = NULL;
  bool ok = js_h5_get_attr_string(f, "status", &status, &err) == JS_OK && !strcmp(status, "complete");
  if (!ok) snprintf(why, len, "%s: not complete", path);
  const bool process = ok && ran_process(f);
  for (size_t k = 0; ok && k < n; k++)
    if (!read_field(f, &fields[k], k, a) && (process || !fields[k].process_only)) {
      snprintf(why, len, "%s lacks the result %s (%s run)", path, fields[k].attr,
               process ? "a process" : "a plain");
      ok = false;
    }
  if (js_h5_get_attr_string(f, "jetsim_version", &version, &err) == JS_OK)
    snprintf(a->version, sizeof a->version, "%s", version);
  free(status), free(version);
  H5Fclose(f);
  return ok;
}

void sw_artifact_free(sw_artifact *a) {
  for (size_t k = 0; k < a->n; k++) free(a->text[k]), a->text[k] = NULL;
}

js_status sw_artifact_record(sqlite3 *db, const char *run_id, const sw_artifact *a, js_error *err) {
  size_t n;
  const js_result_field *fields = js_result_fields(&n);
  char sql[4096] = "INSERT OR REPLACE INTO results(run_id", values[1024] = "?1";
  size_t used = strlen(sql), vused = strlen(values);
  for (size_t k = 0; k < n; k++) {
    used += (size_t)snprintf(sql + used, sizeof sql - used, ", %s", fields[k].column);
    vused += (size_t)snprintf(values + vused, sizeof values - vused, ", ?%zu", k + 2);
    if (used >= sizeof sql || vused >= sizeof values)
      return js_error_set(err, JS_ERR_IO, "the results INSERT is longer than %zu bytes", sizeof sql);
  }
  if ((size_t)snprintf(sql + used, sizeof sql - used, ") VALUES (%s)", values) >= sizeof sql - used)
    return js_error_set(err, JS_ERR_IO, "the results INSERT is longer than %zu bytes", sizeof sql);
  sqlite3_stmt *s;
  js_status st = sw_db_prepare(db, sql, &s, err);
  if (st != JS_OK) return sqlite3_finalize(s), st;
  sqlite3_bind_text(s, 1, run_id, -1, SQLITE_STATIC);
  for (size_t k = 0; k < n; k++) {
    const int i = (int)k + 2;
    if (fields[k].type == JS_RESULT_TEXT && a->text[k])
      sqlite3_bind_text(s, i, a->text[k], -1, SQLITE_STATIC);
    else if (fields[k].type == JS_RESULT_TEXT || isnan(a->num[k]))
      sqlite3_bind_null(s, i);
    else if (fields[k].type == JS_RESULT_INTEGER)
      sqlite3_bind_int64(s, i, llround(a->num[k]));
    else
      sqlite3_bind_double(s, i, a->num[k]);
  }
  st = sw_db_write(db, s, err);
  sqlite3_finalize(s);
  return st;
}
