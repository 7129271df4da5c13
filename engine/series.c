#include "series.h"

#include <stdlib.h>
#include <string.h>

static const char *NAMES[JS_N_COLS] = {"t",          "step",        "e_kin",   "e_rot",
                                       "e_pot",      "e_elastic",   "e_total", "wall_work",
                                       "n_contacts", "max_overlap", "rebuilds"};
static const char *UNITS[JS_N_COLS] = {"s", "1", "J", "J", "J", "J", "J", "J", "1", "1 (of R)", "1"};

const char *js_series_name(js_series_col c) { return NAMES[c]; }
const char *js_series_unit(js_series_col c) { return UNITS[c]; }

js_status js_series_reserve(js_series *s, long rows, js_error *err) {
  if (rows <= s->cap) return JS_OK;
  long cap = rows < 2 * s->cap ? 2 * s->cap : rows;
  for (int c = 0; c < JS_N_COLS; c++) {
    double *grown = realloc(s->col[c], (size_t)cap * sizeof(double));
    if (!grown) return js_error_set(err, JS_ERR_NOMEM, "out of memory for the time series");
    s->col[c] = grown;
  }
  s->cap = cap;
  return JS_OK;
}

js_status js_series_sample(js_series *s, const js_sim *sim, const js_energy *e, js_error *err) {
  js_status st = js_series_reserve(s, s->n + 1, err);
  if (st != JS_OK) return st;
  double work = 0.0;
  for (int k = 0; k < sim->walls.n; k++) work += sim->walls.w[k].work;
  double row[JS_N_COLS] = {
      [JS_COL_T] = js_sim_time(sim),
      [JS_COL_STEP] = (double)sim->step,
      [JS_COL_E_KIN] = e->kinetic,
      [JS_COL_E_ROT] = e->rotational,
      [JS_COL_E_POT] = e->potential,
      [JS_COL_E_ELASTIC] = e->elastic,
      [JS_COL_E_TOTAL] = e->total,
      [JS_COL_WALL_WORK] = work,
      [JS_COL_CONTACTS] = (double)sim->stats.n_contacts,
      [JS_COL_MAX_OVERLAP] = sim->stats.max_overlap,
      [JS_COL_REBUILDS] = (double)sim->nb.rebuilds,
  };
  for (int c = 0; c < JS_N_COLS; c++) s->col[c][s->n] = row[c];
  s->n++;
  return JS_OK;
}

void js_series_free(js_series *s) {
  for (int c = 0; c < JS_N_COLS; c++) free(s->col[c]);
  memset(s, 0, sizeof *s);
}
