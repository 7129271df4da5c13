#include "runs_csv.h"

#include "csv.h"
#include "db.h"
#include "jetsim.h"
#include "label.h"

#include <stdbool.h>
#include <stdlib.h>
#include <string.h>

/* The columns after the swept keys: the query's columns from EXTRA_FIRST on, with the header
 * text of each (its unit in parentheses, as the schema's comments give it). */
static const char QUERY[] =
    "SELECT r.id, r.point, r.replicate, r.status, r.attempts, x.jet_formed, x.v_jet_early, x.t_v_jet_early, "
    "x.release_ball_load, x.release_overlap_mean, x.release_elastic_per_grain, x.kn, x.m_star, x.omega_n, "
    "x.n_grains, x.steps, x.jet_width, x.jet_spread, x.jet_tip_grains, x.press_end, x.hold_end, x.fall_end, "
    "r.wall_s, r.cpu_s, r.failure, r.artifact "
    "FROM runs r JOIN studies s ON s.id = r.study_id LEFT JOIN results x ON x.run_id = r.id "
    "WHERE s.name = ?1 ORDER BY r.point COLLATE point, r.replicate";
enum { COL_ID, COL_POINT, COL_REPLICATE, COL_STATUS, COL_ATTEMPTS, EXTRA_FIRST = 5 };
static const char *const EXTRA_HEADER[] = {"jet_formed",
                                           "v_jet_early (m/s)",
                                           "t_v_jet_early (s after release)",
                                           "ball_load (pile weights)",
                                           "overlap_mean (D)",
                                           "elastic_per_grain (J)",
                                           "kn (N/m)",
                                           "m_star (kg)",
                                           "sqrt_kn_over_m_star (1/s)",
                                           "n_grains",
                                           "steps",
                                           "jet_width (D)",
                                           "jet_spread (degrees)",
                                           "jet_tip_grains",
                                           "press_end",
                                           "hold_end",
                                           "fall_end",
                                           "wall (s)",
                                           "cpu (s)",
                                           "failure",
                                           "run_h5"};
enum { N_EXTRA = sizeof EXTRA_HEADER / sizeof EXTRA_HEADER[0] };

typedef struct {
  char **keys;
  int n, cap;
} key_set;

static void key_set_free(key_set *k) {
  for (int i = 0; i < k->n; i++) free(k->keys[i]);
  free(k->keys);
}

static int key_index(const key_set *k, const char *key, size_t len) {
  for (int i = 0; i < k->n; i++)
    if (strlen(k->keys[i]) == len && !strncmp(k->keys[i], key, len)) return i;
  return -1;
}

/* Adds the keys of one point ("key=value" lines) that are not in k yet. */
static bool add_keys(key_set *k, const char *point) {
  for (const char *line = point; line && *line;) {
    const char *end = strchr(line, '\n'), *eq = strchr(line, '=');
    size_t len = end ? (size_t)(end - line) : strlen(line);
    if (eq && (size_t)(eq - line) < len && key_index(k, line, (size_t)(eq - line)) < 0) {
      if (k->n == k->cap && !sw_grow_rows((void **)&k->keys, k->n, &k->cap, sizeof *k->keys)) return false;
      k->keys[k->n] = strndup(line, (size_t)(eq - line));
      if (!k->keys[k->n]) return false;
      k->n++;
    }
    line = end ? end + 1 : NULL;
  }
  return true;
}

static int by_name(const void *a, const void *b) { return strcmp(*(char *const *)a, *(char *const *)b); }

/* The value of key in point, written as a CSV field (empty when the point does not set it). */
static void write_value(FILE *out, const char *point, const char *key) {
  size_t klen = strlen(key);
  for (const char *line = point; line && *line;) {
    const char *end = strchr(line, '\n');
    size_t len = end ? (size_t)(end - line) : strlen(line);
    if (len > klen && !strncmp(line, key, klen) && line[klen] == '=') {
      char value[1024];
      snprintf(value, sizeof value, "%.*s", (int)(len - klen - 1), line + klen + 1);
      sw_csv_text(out, value);
      return;
    }
    line = end ? end + 1 : NULL;
  }
}

static void write_column(FILE *out, sqlite3_stmt *s, int col) {
  switch (sqlite3_column_type(s, col)) {
  case SQLITE_NULL:
    break;
  case SQLITE_INTEGER:
    fprintf(out, "%lld", (long long)sqlite3_column_int64(s, col));
    break;
  case SQLITE_FLOAT:
    sw_csv_number(out, sqlite3_column_double(s, col));
    break;
  default:
    sw_csv_text(out, (const char *)sqlite3_column_text(s, col));
  }
}

/* The header: the fixed columns, a column per swept key (with its unit from the engine's key
 * table), then the results. */
static void write_header(FILE *out, const key_set *k) {
  fputs("run,replicate,status,attempts", out);
  for (int i = 0; i < k->n; i++) {
    char head[256];
    sw_key_label(k->keys[i], head, sizeof head);
    fputc(',', out);
    sw_csv_text(out, head);
  }
  for (int i = 0; i < N_EXTRA; i++) fprintf(out, ",%s", EXTRA_HEADER[i]);
  fputc('\n', out);
}

js_status sw_runs_csv(sqlite3 *db, const char *study, FILE *out, js_error *err) {
  key_set keys = {0};
  sqlite3_stmt *s;
  bool row = true;
  /* first pass: the keys the study's points set */
  js_status st = sw_db_prepare(db, QUERY, &s, err);
  if (st == JS_OK) sqlite3_bind_text(s, 1, study, -1, SQLITE_STATIC);
  while (st == JS_OK && (st = sw_db_step(db, s, &row, err)) == JS_OK && row)
    if (!add_keys(&keys, (const char *)sqlite3_column_text(s, COL_POINT)))
      st = js_error_set(err, JS_ERR_NOMEM, "out of memory listing the keys of study '%s'", study);
  if (keys.n > 1) qsort(keys.keys, (size_t)keys.n, sizeof *keys.keys, by_name);
  if (st == JS_OK) write_header(out, &keys);
  /* second pass: a row per run */
  if (st == JS_OK) sqlite3_reset(s);
  row = true;
  while (st == JS_OK && (st = sw_db_step(db, s, &row, err)) == JS_OK && row) {
    const char *point = (const char *)sqlite3_column_text(s, COL_POINT);
    write_column(out, s, COL_ID);
    fputc(',', out);
    write_column(out, s, COL_REPLICATE);
    fputc(',', out);
    write_column(out, s, COL_STATUS);
    fputc(',', out);
    write_column(out, s, COL_ATTEMPTS);
    for (int i = 0; i < keys.n; i++) {
      fputc(',', out);
      write_value(out, point, keys.keys[i]);
    }
    for (int c = EXTRA_FIRST; c < EXTRA_FIRST + N_EXTRA; c++) {
      fputc(',', out);
      write_column(out, s, c);
    }
    fputc('\n', out);
  }
  sqlite3_finalize(s);
  key_set_free(&keys);
  return st;
}
