#pragma once
/* `jetsweep report accuracy`: accuracy against cost from a study's [vary] axes (accuracy.c). */

#include <sqlite3.h>
#include <stdio.h>

#include "jetsim.h"
#include "study.h"

/* Writes the table and the 1 % / 2 % / 5 % choices to out, and, when dir is not NULL, the plot
 * dir/<study>-accuracy.png (|V_jet error| against relative CPU time, one series per axis). */
js_status sw_report_accuracy(sqlite3 *db, const sw_study *study, long long study_id, const char *dir,
                             FILE *out, js_error *err);
