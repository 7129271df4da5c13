#pragma once
/* The beta fit of the paper's Fig. 3(d): V_jet = beta * sqrt(k_n/m*) through the origin
 * (gsl_fit_mul), and the free-intercept line V_jet = a + b sqrt(k_n/m*) (gsl_fit_linear).
 * R^2 = 1 - SS_res / SS_tot with SS_tot about the mean of V_jet, for both. */

#include <sqlite3.h>
#include <stdbool.h>

#include "jetsim.h"

typedef struct {
  int n;                /* runs fitted: every done run with a jet (each seed its own point) */
  int no_jet;           /* done runs that formed no jet, left out */
  double beta, beta_se; /* through the origin */
  double beta_ci95;     /* half-width of beta's 95 % confidence interval (Student's t, n - 1) */
  double r2_origin;
  double a, a_se, b, b_se, r2_linear;
} sw_fit;

/* Fits y = beta x and y = a + b x to n points (n >= 2; the linear fit needs n >= 3 for its errors). */
js_status sw_fit_compute(const double *x, const double *y, int n, sw_fit *fit, js_error *err);

/* The fit through the origin stored for a study (fit_view), as the reports read it. */
typedef struct {
  bool have;             /* false: no stored fit (then the rest is NaN) */
  double beta, ci95, r2; /* m, m (half-width of the 95 % interval), 1 */
} sw_stored_fit;

js_status sw_fit_stored_origin(sqlite3 *db, const char *study, sw_stored_fit *f, js_error *err);

/* Fits the done runs of several studies together (each run with a jet one point); stores
 * nothing: a stored fit belongs to one study. */
js_status sw_fit_studies(sqlite3 *db, const long long *study_ids, int n_studies, sw_fit *fit, js_error *err);

/* Fits the study's done runs and stores both fits in `fits`. */
js_status sw_fit_study(sqlite3 *db, long long study_id, sw_fit *fit, js_error *err);
