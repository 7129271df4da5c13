#include "fit.h"

#include "db.h"

#include <gsl/gsl_cdf.h>
#include <gsl/gsl_fit.h>
#include <math.h>
#include <stdbool.h>
#include <stdlib.h>
#include <time.h>

static double r_squared(const double *y, int n, double ss_res) {
  double mean = 0, ss_tot = 0;
  for (int i = 0; i < n; i++) mean += y[i] / n;
  for (int i = 0; i < n; i++) ss_tot += (y[i] - mean) * (y[i] - mean);
  return ss_tot > 0 ? 1 - ss_res / ss_tot : NAN;
}

js_status sw_fit_compute(const double *x, const double *y, int n, sw_fit *fit, js_error *err) {
  fit->n = n;
  if (n < 2) return js_error_set(err, JS_ERR_INPUT, "a fit needs at least 2 done runs, have %d", n);
  bool spread = false;
  for (int i = 1; i < n; i++) spread |= x[i] != x[0];
  if (!spread)
    return js_error_set(
        err, JS_ERR_INPUT,
        "every run has the same sqrt(k_n/m*) = %g 1/s: nothing to fit (the study must sweep a "
        "key that changes k_n or m*, or set [fit] beta = off)",
        x[0]);
  double c1, cov11, sumsq;
  if (gsl_fit_mul(x, 1, y, 1, (size_t)n, &c1, &cov11, &sumsq) != 0)
    return js_error_set(err, JS_ERR_NUMERIC, "gsl_fit_mul failed");
  fit->beta = c1, fit->beta_se = sqrt(cov11), fit->r2_origin = r_squared(y, n, sumsq);
  fit->beta_ci95 = gsl_cdf_tdist_Pinv(0.975, n - 1) * fit->beta_se;
  double c0, cov00, cov01;
  if (gsl_fit_linear(x, 1, y, 1, (size_t)n, &c0, &c1, &cov00, &cov01, &cov11, &sumsq) != 0)
    return js_error_set(err, JS_ERR_NUMERIC, "gsl_fit_linear failed");
  fit->a = c0, fit->b = c1, fit->a_se = sqrt(cov00), fit->b_se = sqrt(cov11),
  fit->r2_linear = r_squared(y, n, sumsq);
  return JS_OK;
}

/* The runs of a fit: sqrt(k_n/m*) and V_jet of each done run with a jet. */
typedef struct {
  double *x, *y;
  int n, cap_x, cap_y;
  int no_jet; /* done runs that formed no jet */
} fit_runs;

/* Appends one study's done runs with a jet to r and counts those that formed none. */
static js_status collect_runs(sqlite3 *db, long long study_id, fit_runs *r, js_error *err) {
  sqlite3_stmt *s;
  if (sw_db_prepare(db,
                    "SELECT x.omega_n, x.v_jet_early FROM runs r JOIN results x ON x.run_id = r.id "
                    "WHERE r.study_id = ?1 AND r.status = 'done' AND x.v_jet_early IS NOT NULL ORDER BY r.id",
                    &s, err) != JS_OK)
    return sqlite3_finalize(s), JS_ERR_IO;
  sqlite3_bind_int64(s, 1, study_id);
  js_status st = JS_OK;
  bool row = true;
  while (st == JS_OK && (st = sw_db_step(db, s, &row, err)) == JS_OK && row) {
    if (!sw_grow_rows((void **)&r->x, r->n, &r->cap_x, sizeof *r->x) ||
        !sw_grow_rows((void **)&r->y, r->n, &r->cap_y, sizeof *r->y)) {
      st = js_error_set(err, JS_ERR_NOMEM, "out of memory");
      break;
    }
    r->x[r->n] = sqlite3_column_double(s, 0), r->y[r->n] = sqlite3_column_double(s, 1);
    r->n++;
  }
  sqlite3_finalize(s);
  /* runs that formed no jet have no V_jet: they are not in the fit, and the caller says so */
  s = NULL;
  if (st == JS_OK)
    st = sw_db_prepare(db,
                       "SELECT count(*) FROM runs r JOIN results x ON x.run_id = r.id WHERE r.study_id = ?1 "
                       "AND r.status = 'done' AND x.jet_formed = 0",
                       &s, err);
  if (st == JS_OK) {
    sqlite3_bind_int64(s, 1, study_id);
    st = sw_db_step(db, s, &row, err);
    if (st == JS_OK) r->no_jet += row ? sqlite3_column_int(s, 0) : 0;
  }
  sqlite3_finalize(s);
  return st;
}

js_status sw_fit_studies(sqlite3 *db, const long long *study_ids, int n_studies, sw_fit *fit, js_error *err) {
  fit_runs r = {0};
  js_status st = JS_OK;
  for (int k = 0; k < n_studies && st == JS_OK; k++) st = collect_runs(db, study_ids[k], &r, err);
  if (st == JS_OK) st = sw_fit_compute(r.x, r.y, r.n, fit, err);
  free(r.x), free(r.y);
  fit->no_jet = r.no_jet;
  return st;
}

js_status sw_fit_study(sqlite3 *db, long long study_id, sw_fit *fit, js_error *err) {
  js_status st = sw_fit_studies(db, &study_id, 1, fit, err);
  sqlite3_stmt *s;
  if (st != JS_OK) return st;
  st = sw_db_begin(db, err);
  if (st != JS_OK) return st;
  const char *sql =
      "INSERT OR REPLACE INTO fits(study_id, kind, beta, beta_se, intercept, intercept_se, r2, n, fitted, "
      "beta_ci95, no_jet) VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11)";
  for (int k = 0; k < 2 && st == JS_OK; k++) {
    if ((st = sw_db_prepare(db, sql, &s, err)) != JS_OK) break;
    sqlite3_bind_int64(s, 1, study_id);
    sqlite3_bind_text(s, 2, k ? "linear" : "origin", -1, SQLITE_STATIC);
    sqlite3_bind_double(s, 3, k ? fit->b : fit->beta);
    sqlite3_bind_double(s, 4, k ? fit->b_se : fit->beta_se);
    if (k) sqlite3_bind_double(s, 5, fit->a), sqlite3_bind_double(s, 6, fit->a_se);
    sqlite3_bind_double(s, 7, k ? fit->r2_linear : fit->r2_origin);
    sqlite3_bind_int(s, 8, fit->n);
    sqlite3_bind_double(s, 9, (double)time(NULL));
    if (!k) sqlite3_bind_double(s, 10, fit->beta_ci95);
    sqlite3_bind_int(s, 11, fit->no_jet);
    st = sw_db_write(db, s, err);
    sqlite3_finalize(s);
  }
  return sw_db_end(db, st, err);
}

js_status sw_fit_stored_origin(sqlite3 *db, const char *study, sw_stored_fit *f, js_error *err) {
  *f = (sw_stored_fit){false, NAN, NAN, NAN};
  sqlite3_stmt *s;
  js_status st = sw_db_prepare(
      db, "SELECT beta, beta_ci95, r2 FROM fit_view WHERE study = ?1 AND kind = 'origin'", &s, err);
  bool row = false;
  if (st == JS_OK) sqlite3_bind_text(s, 1, study, -1, SQLITE_STATIC);
  if (st == JS_OK) st = sw_db_step(db, s, &row, err);
  if (st == JS_OK && row && sqlite3_column_type(s, 0) != SQLITE_NULL)
    *f = (sw_stored_fit){true, sqlite3_column_double(s, 0),
                         sqlite3_column_type(s, 1) == SQLITE_NULL ? NAN : sqlite3_column_double(s, 1),
                         sqlite3_column_type(s, 2) == SQLITE_NULL ? NAN : sqlite3_column_double(s, 2)};
  sqlite3_finalize(s);
  return st;
}
