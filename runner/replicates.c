#include "replicates.h"

#include "db.h"
#include "order.h"

#include <gsl/gsl_cdf.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

double sw_ci95(double sd, int n) { return n >= 2 ? gsl_cdf_tdist_Pinv(0.975, n - 1) * sd / sqrt(n) : NAN; }

const char *sw_point_value(const char *point, const char *key, size_t *len) {
  size_t kl = strlen(key);
  for (const char *line = point; line && *line; line = strchr(line, '\n') ? strchr(line, '\n') + 1 : NULL)
    if (!strncmp(line, key, kl) && line[kl] == '=') {
      const char *v = line + kl + 1, *end = strchr(v, '\n');
      *len = end ? (size_t)(end - v) : strlen(v);
      return v;
    }
  return NULL;
}

void sw_swept_keys_free(char **keys, int n) {
  for (int i = 0; i < n; i++) free(keys[i]);
  free(keys);
}

js_status sw_swept_keys(sqlite3 *db, const char *study, char ***keys, int *n, js_error *err) {
  *keys = NULL, *n = 0;
  sqlite3_stmt *s;
  js_status st = sw_db_prepare(
      db,
      "SELECT p.key FROM params p JOIN runs r ON r.id = p.run_id JOIN studies s ON s.id = "
      "r.study_id WHERE s.name = ?1 AND r.status = 'done' AND p.value_real IS NOT NULL AND p.key <> "
      "'init.seed' GROUP BY p.key HAVING count(DISTINCT p.value_real) > 1 ORDER BY p.key",
      &s, err);
  if (st == JS_OK) sqlite3_bind_text(s, 1, study, -1, SQLITE_STATIC);
  int cap = 0;
  bool row = true;
  while (st == JS_OK && (st = sw_db_step(db, s, &row, err)) == JS_OK && row) {
    char *key = strdup((const char *)sqlite3_column_text(s, 0));
    if (!key || !sw_grow_rows((void **)keys, *n, &cap, sizeof **keys)) {
      free(key);
      st = js_error_set(err, JS_ERR_NOMEM, "out of memory");
      break;
    }
    (*keys)[(*n)++] = key;
  }
  sqlite3_finalize(s);
  if (st != JS_OK) sw_swept_keys_free(*keys, *n), *keys = NULL, *n = 0;
  return st;
}

/* The point without its init.seed line (malloc'd). */
static char *without_seed(const char *point) {
  char *out = malloc(strlen(point) + 1);
  if (!out) return NULL;
  char *o = out;
  for (const char *line = point; *line;) {
    const char *end = strchr(line, '\n');
    size_t n = end ? (size_t)(end - line + 1) : strlen(line);
    if (strncmp(line, "init.seed=", 10) != 0) memcpy(o, line, n), o += n;
    line += n;
  }
  *o = '\0';
  return out;
}

void sw_replicates_free(sw_point_group *groups, int n) {
  for (int i = 0; i < n; i++) free(groups[i].point);
  free(groups);
}

static int cmp_group(const void *a, const void *b) {
  const char *pa = ((const sw_point_group *)a)->point, *pb = ((const sw_point_group *)b)->point;
  return sw_point_order(pa, strlen(pa), pb, strlen(pb));
}

js_status sw_replicates_collect(sqlite3 *db, const char *study, sw_point_group **groups, int *n,
                                js_error *err) {
  *groups = NULL, *n = 0;
  sqlite3_stmt *s;
  js_status st =
      sw_db_prepare(db,
                    "SELECT point, status, v_jet_early, jet_formed, omega_n FROM run_view WHERE "
                    "study = ?1 ORDER BY point, replicate", /* the groups are sorted after (cmp_group) */
                    &s, err);
  if (st != JS_OK) return sqlite3_finalize(s), st;
  sqlite3_bind_text(s, 1, study, -1, SQLITE_STATIC);
  /* first pass: sums per group (v), second: the sd; the groups are few, a linear search does */
  int cap = 0;
  bool row = true;
  double *sum2 = NULL;
  typedef struct {
    int g;
    double v;
  } sample;
  sample *samples = NULL;
  int n_samples = 0, cap_samples = 0;
  while (st == JS_OK && (st = sw_db_step(db, s, &row, err)) == JS_OK && row) {
    char *key = without_seed((const char *)sqlite3_column_text(s, 0));
    if (!key) {
      st = js_error_set(err, JS_ERR_NOMEM, "out of memory");
      break;
    }
    int g = 0;
    while (g < *n && strcmp((*groups)[g].point, key) != 0) g++;
    if (g == *n) {
      if (!sw_grow_rows((void **)groups, *n, &cap, sizeof **groups)) {
        free(key);
        st = js_error_set(err, JS_ERR_NOMEM, "out of memory");
        break;
      }
      (*groups)[(*n)++] =
          (sw_point_group){.point = key, .v_mean = 0, .v_sd = NAN, .v_ci95 = NAN, .omega_n = NAN};
    } else {
      free(key);
    }
    sw_point_group *pg = &(*groups)[g];
    if (strcmp((const char *)sqlite3_column_text(s, 1), "done") != 0) {
      pg->n_pending++;
      continue;
    }
    pg->n_done++;
    if (sqlite3_column_type(s, 4) != SQLITE_NULL) pg->omega_n = sqlite3_column_double(s, 4);
    if (sqlite3_column_type(s, 3) != SQLITE_NULL && sqlite3_column_int(s, 3) == 0) pg->n_no_jet++;
    if (sqlite3_column_type(s, 2) == SQLITE_NULL) continue; /* no jet formed, or not a process run */
    if (!sw_grow_rows((void **)&samples, n_samples, &cap_samples, sizeof *samples)) {
      st = js_error_set(err, JS_ERR_NOMEM, "out of memory");
      break;
    }
    samples[n_samples++] = (sample){g, sqlite3_column_double(s, 2)};
    pg->n_jet++;
    pg->v_mean += sqlite3_column_double(s, 2);
  }
  sqlite3_finalize(s);
  if (st == JS_OK && *n > 0 && !(sum2 = calloc((size_t)*n, sizeof *sum2)))
    st = js_error_set(err, JS_ERR_NOMEM, "out of memory");
  if (st == JS_OK) {
    for (int g = 0; g < *n; g++)
      (*groups)[g].v_mean = (*groups)[g].n_jet ? (*groups)[g].v_mean / (*groups)[g].n_jet : NAN;
    for (int k = 0; k < n_samples; k++) {
      double d = samples[k].v - (*groups)[samples[k].g].v_mean;
      sum2[samples[k].g] += d * d;
    }
    for (int g = 0; g < *n; g++) {
      sw_point_group *pg = &(*groups)[g];
      if (pg->n_jet >= 2)
        pg->v_sd = sqrt(sum2[g] / (pg->n_jet - 1)), pg->v_ci95 = sw_ci95(pg->v_sd, pg->n_jet);
    }
    if (*n > 1) qsort(*groups, (size_t)*n, sizeof **groups, cmp_group);
  }
  free(samples), free(sum2);
  if (st != JS_OK) sw_replicates_free(*groups, *n), *groups = NULL, *n = 0;
  return st;
}
