#pragma once
/* What a run leaves in its output directory:
 *   run.h5      written as run.h5.tmp and renamed when complete: root attributes (scene text,
 *               overrides, derived quantities, summary), /keys (every resolved key),
 *               /series (time series), /final (state at the end, by grain id)
 *   snapshots/snap_NNNNNN.h5 + run.xdmf   optional particle snapshots for ParaView */

#include <stdio.h>

#include "error.h"
#include "h5io.h"
#include "run_dir.h" /* js_make_dirs */
#include "scene.h"
#include "series.h"
#include "sim.h"

/* The grain state in id order: positions, velocities, angular velocities, radii, ids. */
js_status js_output_state(hid_t loc, const js_sim *sim, js_error *err);

/* The time axis of run.xdmf: a frame's time is its simulated time less origin, and meaning says
 * what that is ("s since the run's start"; the process: "s after the release"). */
typedef struct {
  double origin;
  const char *meaning;
} js_snapshot_clock;

/* Writes snapshot number index at the current time (the grains, and the active tube and ball as
 * meshes; walls[index]: which, bit k for the sim's wall k) and rewrites run.xdmf for snapshots
 * 0..index (times[k] on clock's axis, walls[k]) without opening their files. */
js_status js_output_snapshot(const char *dir, const js_sim *sim, int index, const double *times,
                             double *walls, const js_snapshot_clock *clock, js_error *err);

/* What run.h5 holds besides the keys and the final state. */
typedef js_status (*js_output_extra)(hid_t file, const void *ctx, js_error *err);

/* A root attribute of run.h5 with its unit: the value as the attribute, the unit as the string
 * attribute of the same name in the group /units (made at the first call). */
js_status js_output_attr_with_unit(hid_t file, const char *name, double value, const char *unit,
                                   js_error *err);
/* A result the database keeps (engine/result_table.h): written with the table's type and unit;
 * a name the table lacks is an error. */
js_status js_output_result(hid_t file, const char *attr, double value, js_error *err);
js_status js_output_result_text(hid_t file, const char *attr, const char *value, js_error *err);

typedef struct {
  js_series *const *series; /* the run's series ... */
  int n_series;             /* ... and their number */
  int n_snapshots;          /* snapshots written (run.xdmf lists them) */
  double wall_s;            /* wall-clock time of the run */
  js_output_extra extra;    /* adds attributes to the root (the jet's summary), or NULL */
  const void *extra_ctx;    /* what extra is called with */
} js_output_contents;

/* Writes dir/run.h5 atomically (as run.h5.tmp, renamed when complete). */
js_status js_output_run(const char *dir, const js_scene *scene, const js_sim *sim,
                        const js_output_contents *contents, js_error *err);

/* Writes the resolved keys as attributes of a /keys group (and the derived quantities as
 * root attributes). */
js_status js_output_keys(hid_t file, const js_scene *scene, const js_sim *sim, js_error *err);

/* Writes the series' columns into group /<series->group>. */
js_status js_output_series(hid_t file, const js_series *series, js_error *err);

/* The derived quantities as `key = value` lines (jetsim info). */
void js_output_info(FILE *out, const js_sim *sim);
