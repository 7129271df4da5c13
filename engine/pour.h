#pragma once
/* The poured fill (init.mode = pour): a steady stream of grains entering the region from
 * above, as the paper fills its tube. Grain k crosses the plane init.pour_height above the
 * region's floor at t_k = k / init.pour_rate, moving down at init.pour_speed, at a random
 * point of the cross-section. All grains exist from t = 0 on the free-fall paths that bring
 * them there, so the run needs no insertion (doc/process.md, "The poured fill"). */

#include <gsl/gsl_rng.h>

#include "config.h"
#include "error.h"
#include "particles.h"

/* Appends cfg->init.n_grains grains of the stream to p with their positions and velocities at
 * t = 0, drawing positions and radii from rng. */
js_status js_pour_fill(const js_config *cfg, js_particles *p, gsl_rng *rng, js_error *err);
