#pragma once
/* Study files (INI, libinih): a scene, fixed overrides, and the keys to sweep.
 *   [study]  name, scene (relative to the study file), replicates (default 1)
 *   [fixed]  key = value      every point gets it (any scene key or alias)
 *   [sweep]  key = values     a grid axis: every combination with the other axes
 *   [zip.G]  key = values     a zipped group G: its keys advance together (equal lengths),
 *                             the group is one grid axis
 *   [vary]   key = values     one at a time: the base point has every [vary] key at its first
 *                             value; each other value makes one point with only that key
 *                             changed (times the grid). For sensitivity and accuracy studies.
 *   [reference] key = value   which value of a [vary] key is its converged reference
 *                             (default: the first); used by `jetsweep report accuracy`
 *   [fit]    beta = on|off    fit V_jet = beta sqrt(k_n/m*) (default on)
 * values: `a, b, c` (a list), `linspace(a, b, n)`, `logspace(a, b, n)` (n values from a to b
 * evenly spaced on a log scale; a, b > 0). Errors name the file, line and key. */

#include <stdbool.h>

#include "jetsim.h"

enum { SW_MAX_AXES = 32, SW_MAX_VALUES = 1024, SW_TEXT = 1024 };

typedef struct {
  char key[128];  /* the scene key's full name (aliases resolved) */
  char group[64]; /* "" for a grid axis, else the zip group */
  bool vary;      /* a [vary] key (group "") */
  int reference;  /* [vary]: index of the reference value */
  int n;
  char (*values)[64]; /* n values as text */
} sw_axis;

typedef struct {
  char path[SW_TEXT];
  char name[128];
  char scene[SW_TEXT]; /* resolved path of the scene file */
  int scene_line;      /* the study file's line that names it */
  int replicates;
  bool fit_beta;
  int n_fixed;
  char fixed[SW_MAX_AXES][2][128]; /* key, value */
  int n_axes;
  sw_axis axes[SW_MAX_AXES];
} sw_study;

/* Parses path into study (caller frees with sw_study_free). */
js_status sw_study_load(sw_study *study, const char *path, js_error *err);
void sw_study_free(sw_study *study);

/* One expanded run point: its overrides as canonical "key=value" lines (keys sorted, numbers
 * in round-trip form) and the replicate index. */
typedef struct {
  char *canonical; /* owned; e.g. "grain.density=1000\ngrain.youngs_modulus=1e8\n" */
  int replicate;
  char id[17]; /* sw_run_id of the point's hash (canonical + replicate + scene bytes) and the study */
} sw_point;

/* A run's id: the hash of its point's hash (16 hex digits) and the study's name, so that two
 * studies that share a point on one scene each have their own run of it. The database
 * migration from schema 4 rewrites older ids (the point's hash alone) with it. */
void sw_run_id(const char *point_hash, const char *study, char id[17]);

/* Opens the study's scene with each point's overrides as the engine will (js_scene_open: every
 * key, then the checks across keys), so that a point `jetsim run` would refuse is refused before
 * any runs. The error names the point. */
js_status sw_study_check_points(const sw_study *s, const sw_point *points, int n, js_error *err);

/* Expands the study into points (grid of axes and zip groups, times replicates), in a
 * deterministic order. *points is malloc'd; free with sw_points_free. */
js_status sw_study_expand(const sw_study *study, sw_point **points, int *n_points, js_error *err);
void sw_points_free(sw_point *points, int n_points);
