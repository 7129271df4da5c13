#pragma once
/* Grain-grain contact forces over the neighbour list, one specialised kernel per set of
 * active effects (tangential history, rolling friction, cohesion model, polydispersity),
 * chosen once at set-up, each summing the forces per grain in a fixed order. */

#include "config.h"
#include "contact.h" /* js_effects */
#include "derive.h"
#include "neighbor.h"
#include "particles.h"
#include "walls.h"

/* Sets p->f = m g + the grain-grain forces and p->t = their torques, summed in one fixed
 * order for any thread count (kernel.c). */
typedef void (*js_pair_kernel)(js_neighbors *nb, js_particles *p, const js_contact_ctx *ctx, double gravity,
                               js_contact_stats *stats);

/* The kernel compiled for exactly these effects. */
js_pair_kernel js_pair_kernel_select(js_effects e);
