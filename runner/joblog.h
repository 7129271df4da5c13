#pragma once
/* `jetsweep log STUDY`: the study's runs as a job log, in the spirit of GNU Parallel's --joblog. */

#include <sqlite3.h>
#include <stdio.h>

#include "jetsim.h"

/* One tab-separated line per run that has started, in the order they started: run, host, start
 * and end (UTC, ISO 8601), wall and CPU seconds, the engine's exit status, status, attempts,
 * failure class, and the point's overrides on one line; a header line first. A field the run does
 * not have yet (no end while it runs) is "-". */
js_status sw_joblog(sqlite3 *db, const char *study, FILE *out, js_error *err);
