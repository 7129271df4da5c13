#pragma once
/* The time series of a run: one row per sample, fixed columns, grown in memory and written
 * whole to run.h5 and to every checkpoint. */

#include "error.h"
#include "sim.h"

typedef enum {
  JS_COL_T,
  JS_COL_STEP,
  JS_COL_E_KIN,
  JS_COL_E_ROT,
  JS_COL_E_POT,
  JS_COL_E_ELASTIC,
  JS_COL_E_TOTAL,
  JS_COL_WALL_WORK,
  JS_COL_CONTACTS,
  JS_COL_MAX_OVERLAP,
  JS_COL_REBUILDS,
  JS_N_COLS
} js_series_col;

typedef struct {
  long n, cap;
  double *col[JS_N_COLS];
} js_series;

/* Column names as written to HDF5 (/series/<name>) with their units. */
const char *js_series_name(js_series_col c);
const char *js_series_unit(js_series_col c);

js_status js_series_reserve(js_series *s, long rows, js_error *err);
/* Appends a row for the sim's current state and its energy e (js_sim_energy). */
js_status js_series_sample(js_series *s, const js_sim *sim, const js_energy *e, js_error *err);
void js_series_free(js_series *s);
