#pragma once
/* Initial grains: a jittered cubic lattice in the tube or the box, filled from the bottom,
 * with radii and velocities from GSL's mt19937 seeded by init.seed; a deposited pile
 * (deposit.h); a poured stream (pour.h); or a CSV file. */

#include "config.h"
#include "error.h"
#include "particles.h"

/* Number of grains the configuration creates (reads the file in file mode). */
js_status js_init_count(const js_config *cfg, int *n, js_error *err);

/* Appends the grains to p (which has room for js_init_count of them). */
js_status js_init_fill(const js_config *cfg, js_particles *p, js_error *err);
