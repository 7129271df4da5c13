#pragma once
/* Cell grid and half Verlet list (each pair once, j > i in storage order) with a skin, the
 * per-pair contact history that survives rebuilds, and the transposed index (the pairs in which
 * a grain is the partner) with which the force kernel sums every grain's forces in one order
 * for any thread count (kernel.c). */

#include <stdbool.h>

#include "error.h"
#include "contact.h"
#include "particles.h"

typedef struct {
  int n_grains, n_pairs, cap_pairs;
  bool with_history; /* contacts keep a js_pair_history */
  /* contact.apart_springs = until_rebuild: a pair apart keeps its spring (kernel.c), and a rebuild
   * carries over only the springs of the pairs in touch (LIGGGHTS' neigh_gran.cpp) */
  bool apart_springs_until_rebuild;
  int *row_start;        /* n_grains + 1: pairs of grain i are row_start[i] .. row_start[i+1] */
  int *partner;          /* cap_pairs: j of each pair */
  int *col_start;        /* n_grains + 1: pairs in which grain j is the partner ... */
  int *col_pair;         /* cap_pairs: ... listed by pair index */
  js_pair_history *hist; /* cap_pairs (with_history) */
  /* slots of the pairs whose partner lies in a later thread's block (kernel.c): */
  unsigned char *touch; /* cap_pairs: 1 if force/torques of the pair hold this step's values */
  js_vec3 *force;       /* cap_pairs: force on i of each pair (on j: minus) */
  js_vec3 *torque_i;    /* cap_pairs, written only with tangential or rolling forces */
  js_vec3 *torque_j;    /* cap_pairs */
  /* the previous list, kept for the history transfer */
  int *old_row_start, *old_partner;
  js_pair_history *old_hist;
  /* grid */
  double cell_size, lo[3];
  int dims[3];
  int *cell_start; /* n_cells + 1 */
  int *cell_of;    /* n_grains */
  int *order;      /* n_grains scratch */
  long n_cells_cap;
  double *scratch; /* 3 * n_grains doubles */
  long rebuilds;
} js_neighbors;

js_status js_neighbors_alloc(js_neighbors *nb, int n_grains, bool with_history, js_error *err);
void js_neighbors_free(js_neighbors *nb);

/* How a rebuild may reorder the grains (sorting by cell keeps neighbours close in memory). */
typedef struct {
  bool sort;                /* reorder the grains by cell before building */
  int n_extra;              /* per-grain arrays moved along with the grains: */
  void **extra;             /* extra[e] holds n_grains records ... */
  const size_t *extra_size; /* ... of extra_size[e] bytes each */
  int *old_of_new;          /* n_grains: receives the permutation (the identity without sort) */
} js_reorder;

/* Rebuilds the list for the grains' current positions with cutoff R_i + R_j + skin (r_max:
 * the largest radius, which sets the cell size). Grains and extra arrays are reordered as
 * reorder says. Contact histories move to the new pairs. Sets x_ref = x. */
js_status js_neighbors_build(js_neighbors *nb, js_particles *p, double skin, double r_max,
                             const js_reorder *reorder, js_error *err);

/* Builds the list from x_ref without sorting, histories zeroed (used after a restart so that
 * the list is the one the interrupted run had). */
js_status js_neighbors_build_from_ref(js_neighbors *nb, js_particles *p, double skin, double r_max,
                                      js_error *err);

/* Finds the pair (i, j) in the current list: its index, or -1. *flipped is set when the list
 * holds it as (j, i). */
int js_neighbors_find(const js_neighbors *nb, int i, int j, bool *flipped);

/* Checks the list against an O(n^2) search from x_ref (the positions it was built from): every
 * pair within R_i + R_j + skin is listed once, as (lower, higher) storage index, and no other
 * pair is; the transposed index holds each pair once under its partner. For tests: the first
 * difference goes to err (JS_ERR_NUMERIC). */
js_status js_neighbors_validate(const js_neighbors *nb, const js_particles *p, double skin, js_error *err);
