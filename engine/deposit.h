#pragma once
/* The deposited fill (init.mode = deposit): grains dropped one by one at random positions of
 * the region's cross-section, each coming to rest on the grains below, the floor or the side
 * walls before the next falls: a dense, mechanically stable pile with no overlaps, so that
 * the settle under gravity is short (doc/time-to-result.md). */

#include <gsl/gsl_rng.h>

#include "config.h"
#include "error.h"
#include "particles.h"

/* Appends cfg->init.n_grains deposited grains to p (radii as init.* says, at rest), drawing
 * positions and radii from rng. */
js_status js_deposit_fill(const js_config *cfg, js_particles *p, gsl_rng *rng, js_error *err);
