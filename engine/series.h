#pragma once
/* Time series: tables of named columns with units, grown in memory and written whole to
 * run.h5 (group /<name>) and to every checkpoint. The main series samples the sim's state;
 * the jet stage keeps a second one (process.c). */

#include "error.h"
#include "sim.h"

enum { JS_SERIES_MAX_COLS = 16 };

typedef struct {
  const char *group; /* HDF5 group name */
  int n_cols;
  const char *const *names, *const *units;
  long n, cap;
  double *col[JS_SERIES_MAX_COLS];
} js_series;

/* An empty table (no allocation yet); names and units must outlive it. */
void js_series_init(js_series *s, const char *group, int n_cols, const char *const *names,
                    const char *const *units);
js_status js_series_reserve(js_series *s, long rows, js_error *err);
/* Appends one row of n_cols values. */
js_status js_series_append(js_series *s, const double *row, js_error *err);
void js_series_free(js_series *s);

/* The main series: t, step, energies, wall work, contacts, max overlap, rebuilds. */
void js_series_init_main(js_series *s);

/* The process' jet table (filled by jet_sample.c): t after release, tip height, L, V_jet, E_k,
 * contacts, grains in the jet, and its focus (width, spread of directions, grains in the tip:
 * jet.h). Every run has it, empty outside the process, so that a checkpoint always holds the
 * same two series. */
enum { JS_JET_COLS = 10 };
void js_series_init_jet(js_series *s);
/* Appends the main row for the sim's current state and its energy e (js_sim_energy). */
js_status js_series_sample(js_series *s, const js_sim *sim, const js_energy *e, js_error *err);
