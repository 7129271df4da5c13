#include "result_table.h"

#include <string.h>

/* D: grain diameters; W: the pile's weight (its grains' total m g); m g D: the rest criterion's
 * unit. The rows are in the columns' order of results/schema.sql. The column names are the database's since
 * schema version 3 (a press's values are `press_end_*` in run.h5 and `press_*` in the database). */
static const js_result_field FIELDS[] = {
    {"v_jet_early", "v_jet_early", "m/s", JS_RESULT_REAL, true},
    {"t_v_jet_early", "t_v_jet_early", "s after release", JS_RESULT_REAL, true},
    {"kn_pp", "kn", "N/m", JS_RESULT_REAL, false},
    {"m_star_pp", "m_star", "kg", JS_RESULT_REAL, false},
    {"omega_n", "omega_n", "1/s", JS_RESULT_REAL, false},
    {"n_grains", "n_grains", "1", JS_RESULT_INTEGER, false},
    {"steps", "steps", "steps", JS_RESULT_INTEGER, false},
    {"e_kin_peak", "e_kin_peak", "J", JS_RESULT_REAL, true},
    {"t_e_kin_peak", "t_e_kin_peak", "s after release", JS_RESULT_REAL, true},
    {"jet_formed", "jet_formed",
     "1: a jet stood clear (jet.clear, jet.min_grains) within jet.window, 0: none", JS_RESULT_INTEGER, true},
    {"press_end_overlap_mean", "press_overlap_mean", "D", JS_RESULT_REAL, true},
    {"press_end_overlap_max", "press_overlap_max", "D", JS_RESULT_REAL, true},
    {"press_end_elastic_per_grain", "press_elastic_per_grain", "J", JS_RESULT_REAL, true},
    {"press_end_ball_load", "press_ball_load", "W (pile weights)", JS_RESULT_REAL, true},
    {"release_overlap_mean", "release_overlap_mean", "D", JS_RESULT_REAL, true},
    {"release_overlap_max", "release_overlap_max", "D", JS_RESULT_REAL, true},
    {"release_elastic_per_grain", "release_elastic_per_grain", "J", JS_RESULT_REAL, true},
    {"release_ball_load", "release_ball_load", "W (pile weights)", JS_RESULT_REAL, true},
    {"press_end_reason", "press_end_reason", "1: its target, 2: press.overlap_limit", JS_RESULT_INTEGER,
     true},
    {"hold_end_reason", "hold_end_reason", "1: the pile at rest, 2: press.hold_max_time", JS_RESULT_INTEGER,
     true},
    {"fall_end_reason", "fall_end_reason",
     "0: no fall, 1: the pile at rest, 2: fall.max_time, 3: the whole fall", JS_RESULT_INTEGER, true},
    {"settle_packing_fraction", "settle_packing_fraction", "1", JS_RESULT_REAL, true},
    {"press_end", "press_end", "target or overlap_limit", JS_RESULT_TEXT, true},
    {"hold_end", "hold_end", "at_rest or hold_max_time", JS_RESULT_TEXT, true},
    {"fall_end", "fall_end", "no_fall, at_rest, fall_max_time or whole_fall", JS_RESULT_TEXT, true},
    {"jet_width", "jet_width", "D: the radius holding 80 % of the upper half of the jet, at the early V_jet",
     JS_RESULT_REAL, true},
    {"jet_spread", "jet_spread",
     "degrees: the RMS angle of the jet grains' velocities from +z, at the early V_jet", JS_RESULT_REAL,
     true},
    {"jet_tip_grains", "jet_tip_grains", "grains within 2 D below the tip, at the early V_jet",
     JS_RESULT_INTEGER, true},
};

const js_result_field *js_result_fields(size_t *n) {
  *n = sizeof FIELDS / sizeof FIELDS[0];
  return FIELDS;
}

const char *js_result_sql_type(js_result_type type) {
  return type == JS_RESULT_REAL ? "REAL" : type == JS_RESULT_INTEGER ? "INTEGER" : "TEXT";
}

const js_result_field *js_result_field_find(const char *attr) {
  for (size_t k = 0; k < sizeof FIELDS / sizeof FIELDS[0]; k++)
    if (!strcmp(FIELDS[k].attr, attr)) return &FIELDS[k];
  return NULL;
}
