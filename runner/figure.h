#pragma once
/* One figure of several studies, laid out like the paper's Fig. 3: a panel per study with the
 * early V_jet against the key it sweeps, and a last panel with V_jet against sqrt(k_n/m*) for
 * every study's points and the beta line of each study whose points span more than one
 * sqrt(k_n/m*). Each point is the mean of its seeds with its 95 % CI as the error bar
 * (replicates.h); the runs that formed no jet are counted in the panel's title. */

#include <sqlite3.h>

#include "jetsim.h"

/* Writes png (gnuplot, pngcairo), its script png.gp and one data file per panel beside it,
 * png-<letter>.dat. Every study must be in db and its done runs must sweep exactly one key
 * besides init.seed (else JS_ERR_INPUT naming the study). */
js_status sw_figure_write(sqlite3 *db, const char *const *studies, int n_studies, const char *png,
                          js_error *err);
