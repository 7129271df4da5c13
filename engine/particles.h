#pragma once
/* Grains as a struct of arrays, each array 64-byte aligned. Storage order changes when the
 * grains are sorted by cell; `id` is the permanent name of a grain. */

#include <math.h>
#include <stddef.h>

#include "error.h"

typedef double js_vec3[3];

typedef struct {
  int n, cap;
  js_vec3 *x, *v, *w;  /* position m, velocity m/s, angular velocity rad/s */
  js_vec3 *f, *t;      /* force N, torque N m (of the last force evaluation) */
  js_vec3 *x_ref;      /* position at the last neighbour-list build */
  js_vec3 *vp, *wp;    /* velocities the contact forces see this step (integrate in sim.c) */
  double *radius;      /* m */
  double *mass;        /* kg */
  double *inv_mass;    /* 1/kg */
  double *inv_inertia; /* 1/(kg m^2), I = 2/5 m R^2 */
  int *id;
} js_particles;

/* Allocates room for cap grains (n = 0). */
js_status js_particles_alloc(js_particles *p, int cap, js_error *err);
void js_particles_free(js_particles *p);

/* Appends one grain at rest; sets mass and inertia from radius and density. */
void js_particles_add(js_particles *p, const double x[3], double radius, double density);

/* Recomputes mass, inverse mass and inverse inertia from radius and density. */
void js_particles_set_mass(js_particles *p, int i, double density);

/* Reorders every array so that new index k holds old index old_of_new[k]; scratch must hold
 * n * 3 doubles. */
void js_particles_permute(js_particles *p, const int *old_of_new, double *scratch);

/* Permutes any per-grain array of elem-byte records the same way (wall histories);
 * scratch must hold n * elem bytes. */
void js_permute(void *a, size_t elem, int n, const int *old_of_new, void *scratch);

/* The normal overlap of grains i and j (negative: the gap between them), m. */
static inline double js_pair_overlap(const js_particles *p, int i, int j) {
  double dx = p->x[i][0] - p->x[j][0], dy = p->x[i][1] - p->x[j][1], dz = p->x[i][2] - p->x[j][2];
  return p->radius[i] + p->radius[j] - sqrt(dx * dx + dy * dy + dz * dz);
}

/* Below this many grains (or rows), loops run on one thread: the cost of waking a thread
 * team exceeds the work. */
enum { JS_OMP_MIN = 2048 };
