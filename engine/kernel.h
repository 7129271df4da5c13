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

/* Work on a thread's own block of grains, lo .. hi-1, once the block's grain-grain forces are
 * complete (the walls' contacts of those grains, the second half kick): done in the kernel's
 * parallel region, so that a step needs no other. thread: the block's number, 0 .. threads-1. */
typedef struct {
  void (*fn)(void *ctx, int lo, int hi, int thread);
  void *ctx;
} js_block_tail;

/* Sets p->f = m g + the grain-grain forces and p->t = their torques, summed in one fixed
 * order for any thread count (kernel.c), then runs tail (NULL: none) on every block. */
typedef void (*js_pair_kernel)(js_neighbors *nb, js_particles *p, const js_contact_ctx *ctx, double gravity,
                               js_contact_stats *stats, const js_block_tail *tail);

/* The threads the kernel's blocks are cut for: one below JS_OMP_MIN grains. */
int js_pair_kernel_threads(int n_grains);

/* The kernel compiled for exactly these effects. */
js_pair_kernel js_pair_kernel_select(js_effects e);
