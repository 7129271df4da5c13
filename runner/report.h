#pragma once
/* Reports of a study from the database: CSV export and plots (gnuplot, PNG). */

#include <sqlite3.h>
#include <stdio.h>

#include "jetsim.h"

/* A point's "key=value" lines joined by spaces into out. */
void sw_report_one_line(const char *point, char *out, size_t len);

/* One row per run: id, status, overrides, V_jet, its time, sqrt(k_n/m*), failure; RFC 4180
 * quoting, numbers as the database holds them (csv.h). The one CSV writer of jetsweep. */
js_status sw_report_csv(sqlite3 *db, const char *study, FILE *out, js_error *err);

/* The wide CSV of runs_csv.h into path, atomically (path.tmp, then rename). */
js_status sw_report_export(sqlite3 *db, const char *study, const char *path, js_error *err);

/* dir/<study>-vjet-<key>.png (V_jet against each swept key) and dir/<study>-beta.png (V_jet
 * against sqrt(k_n/m*) with the fitted beta line), like the paper's Fig. 3. */
js_status sw_report_plot(sqlite3 *db, const char *study, const char *dir, js_error *err);
