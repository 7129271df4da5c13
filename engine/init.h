#pragma once
/* Initial grains: a jittered cubic lattice in the tube or the box, filled from the bottom,
 * with radii and velocities from GSL's mt19937 seeded by init.seed; a deposited pile
 * (deposit.h); a poured stream (pour.h); or a CSV file. */

#include <stddef.h>

#include "config.h"
#include "error.h"
#include "particles.h"

/* Number of grains the configuration creates (reads the file in file mode). */
js_status js_init_count(const js_config *cfg, int *n, js_error *err);

/* A file the scene names (init.file, init.history): as given if absolute, else relative to the
 * scene's directory. */
void js_init_path(const js_config *cfg, const char *file, char *out, size_t len);

/* Appends the grains to p (which has room for js_init_count of them). */
js_status js_init_fill(const js_config *cfg, js_particles *p, js_error *err);

/* Reads the grains of an init.file CSV at path (no scene directory prepended), checking each
 * radius against grain.diameter and grain.radius_spread; appends them to p, or with p NULL only
 * counts them into *count. Errors name the file and line. */
js_status js_init_read_csv(const js_config *cfg, const char *path, js_particles *p, int *count,
                           js_error *err);
