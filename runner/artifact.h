#pragma once
/* A finished run's results as its run.h5 gives them, read and recorded by the engine's result
 * table (engine/result_table.h): one value per row of the table, in its order. */

#include <sqlite3.h>
#include <stdbool.h>

#include "jetsim.h"

enum { SW_ARTIFACT_MAX_FIELDS = 64 };

typedef struct {
  size_t n;                           /* the table's rows */
  double num[SW_ARTIFACT_MAX_FIELDS]; /* numeric rows; NaN: none in this run (NULL) */
  char *text[SW_ARTIFACT_MAX_FIELDS]; /* text rows (allocated), NULL: none */
  char version[64];                   /* the engine's version that wrote it */
} sw_artifact;

/* Reads dir/run.h5: false with why filled when it is missing, incomplete, unreadable, or lacks
 * a result its kind of run writes (the process's results, when the scene ran the process).
 * Free with sw_artifact_free either way. */
bool sw_artifact_read(const char *dir, sw_artifact *a, char *why, size_t len);

void sw_artifact_free(sw_artifact *a);

/* INSERT OR REPLACE of the run's results row (inside the caller's transaction). */
js_status sw_artifact_record(sqlite3 *db, const char *run_id, const sw_artifact *a, js_error *err);
