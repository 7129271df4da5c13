#include "series.h"

#include <stdlib.h>
#include <string.h>

void js_series_init(js_series *s, const char *group, int n_cols, const char *const *names,
                    const char *const *units) {
  memset(s, 0, sizeof *s);
  s->group = group;
  s->n_cols = n_cols;
  s->names = names;
  s->units = units;
}

js_status js_series_reserve(js_series *s, long rows, js_error *err) {
  if (rows <= s->cap) return JS_OK;
  long cap = rows < 2 * s->cap ? 2 * s->cap : rows;
  for (int c = 0; c < s->n_cols; c++) {
    double *grown = realloc(s->col[c], (size_t)cap * sizeof(double));
    if (!grown) return js_error_set(err, JS_ERR_NOMEM, "out of memory for the time series");
    s->col[c] = grown;
  }
  s->cap = cap;
  return JS_OK;
}

js_status js_series_append(js_series *s, const double *row, js_error *err) {
  js_status st = js_series_reserve(s, s->n + 1, err);
  if (st != JS_OK) return st;
  for (int c = 0; c < s->n_cols; c++) s->col[c][s->n] = row[c];
  s->n++;
  return JS_OK;
}

void js_series_free(js_series *s) {
  for (int c = 0; c < s->n_cols; c++) free(s->col[c]);
  memset(s->col, 0, sizeof s->col);
  s->n = s->cap = 0;
}

enum { MAIN_COLS = 11 };
static const char *const MAIN_NAMES[MAIN_COLS] = {"t",          "step",        "e_kin",   "e_rot",
                                                  "e_pot",      "e_elastic",   "e_total", "wall_work",
                                                  "n_contacts", "max_overlap", "rebuilds"};
static const char *const MAIN_UNITS[MAIN_COLS] = {"s", "1", "J", "J",        "J", "J",
                                                  "J", "J", "1", "1 (of R)", "1"};

void js_series_init_main(js_series *s) { js_series_init(s, "series", MAIN_COLS, MAIN_NAMES, MAIN_UNITS); }

static const char *const JET_NAMES[JS_JET_COLS] = {
    "t", "tip_z", "L", "v_jet", "e_kin", "n_contacts", "jet_grains", "jet_width", "jet_spread", "tip_grains"};
static const char *const JET_UNITS[JS_JET_COLS] = {"s (after release)",
                                                   "m",
                                                   "m",
                                                   "m/s",
                                                   "J",
                                                   "1",
                                                   "1",
                                                   "m (80 % of the upper half within)",
                                                   "degrees (RMS from +z)",
                                                   "1 (within 2 D of the tip)"};

void js_series_init_jet(js_series *s) { js_series_init(s, "jet", JS_JET_COLS, JET_NAMES, JET_UNITS); }

js_status js_series_sample(js_series *s, const js_sim *sim, const js_energy *e, js_error *err) {
  double work = 0.0;
  for (int k = 0; k < sim->walls.n; k++) work += sim->walls.w[k].work;
  const double row[MAIN_COLS] = {js_sim_time(sim),
                                 (double)sim->step,
                                 e->kinetic,
                                 e->rotational,
                                 e->potential,
                                 e->elastic,
                                 e->total,
                                 work,
                                 (double)sim->stats.n_contacts,
                                 sim->stats.max_overlap,
                                 (double)sim->nb.rebuilds};
  return js_series_append(s, row, err);
}
