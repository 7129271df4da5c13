#pragma once
/* `jetsweep export`: a study's runs as a wide CSV for Python, R and the shell. */

#include <sqlite3.h>
#include <stdio.h>

#include "jetsim.h"

/* One row per run, by point and replicate: run, replicate, status, attempts, then a column per
 * key the study's points set (its value as the study gave it; the unit from the engine's key
 * table in the header, "grain.density (kg/m^3)"), then whether a jet formed, the early V_jet and
 * its time, the ball's load and the mean overlap and elastic energy per grain at release, k_n,
 * m*, sqrt(k_n/m*), grains, steps, wall and CPU seconds, the failure class and the run's run.h5.
 * An empty field is a value the run does not have (no jet, not done). RFC 4180 (csv.h). */
js_status sw_runs_csv(sqlite3 *db, const char *study, FILE *out, js_error *err);
