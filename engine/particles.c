#include "particles.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

js_status js_particles_alloc(js_particles *p, int cap, js_error *err) {
  memset(p, 0, sizeof *p);
  size_t v3 = (size_t)cap * sizeof(js_vec3), d = (size_t)cap * sizeof(double);
  p->x = js_alloc(v3);
  p->v = js_alloc(v3);
  p->w = js_alloc(v3);
  p->f = js_alloc(v3);
  p->t = js_alloc(v3);
  p->x_ref = js_alloc(v3);
  p->vp = js_alloc(v3);
  p->wp = js_alloc(v3);
  p->radius = js_alloc(d);
  p->mass = js_alloc(d);
  p->inv_mass = js_alloc(d);
  p->inv_inertia = js_alloc(d);
  p->id = js_alloc((size_t)cap * sizeof(int));
  p->cap = cap;
  if (!p->x || !p->v || !p->w || !p->f || !p->t || !p->x_ref || !p->vp || !p->wp || !p->radius || !p->mass ||
      !p->inv_mass || !p->inv_inertia || !p->id) {
    js_particles_free(p);
    return js_error_set(err, JS_ERR_NOMEM, "out of memory for %d grains", cap);
  }
  return JS_OK;
}

void js_particles_free(js_particles *p) {
  free(p->x);
  free(p->v);
  free(p->w);
  free(p->f);
  free(p->t);
  free(p->x_ref);
  free(p->vp);
  free(p->wp);
  free(p->radius);
  free(p->mass);
  free(p->inv_mass);
  free(p->inv_inertia);
  free(p->id);
  memset(p, 0, sizeof *p);
}

void js_particles_set_mass(js_particles *p, int i, double density) {
  double r = p->radius[i];
  double m = 4.0 / 3.0 * M_PI * r * r * r * density;
  p->mass[i] = m;
  p->inv_mass[i] = 1.0 / m;
  p->inv_inertia[i] = 1.0 / (0.4 * m * r * r);
}

void js_particles_add(js_particles *p, const double x[3], double radius, double density) {
  int i = p->n++;
  memcpy(p->x[i], x, sizeof(js_vec3));
  memcpy(p->x_ref[i], x, sizeof(js_vec3));
  p->radius[i] = radius;
  p->id[i] = i;
  js_particles_set_mass(p, i, density);
}

void js_permute(void *a, size_t elem, int n, const int *old_of_new, void *scratch) {
  char *src = a, *dst = scratch;
  for (int k = 0; k < n; k++) memcpy(dst + (size_t)k * elem, src + (size_t)old_of_new[k] * elem, elem);
  memcpy(a, scratch, (size_t)n * elem);
}

void js_particles_permute(js_particles *p, const int *old_of_new, double *scratch) {
  int n = p->n;
  js_permute(p->x, sizeof(js_vec3), n, old_of_new, scratch);
  js_permute(p->v, sizeof(js_vec3), n, old_of_new, scratch);
  js_permute(p->w, sizeof(js_vec3), n, old_of_new, scratch);
  js_permute(p->f, sizeof(js_vec3), n, old_of_new, scratch);
  js_permute(p->t, sizeof(js_vec3), n, old_of_new, scratch);
  js_permute(p->x_ref, sizeof(js_vec3), n, old_of_new, scratch);
  js_permute(p->vp, sizeof(js_vec3), n, old_of_new, scratch);
  js_permute(p->wp, sizeof(js_vec3), n, old_of_new, scratch);
  js_permute(p->radius, sizeof(double), n, old_of_new, scratch);
  js_permute(p->mass, sizeof(double), n, old_of_new, scratch);
  js_permute(p->inv_mass, sizeof(double), n, old_of_new, scratch);
  js_permute(p->inv_inertia, sizeof(double), n, old_of_new, scratch);
  int *ids = (int *)scratch;
  for (int k = 0; k < n; k++) ids[k] = p->id[old_of_new[k]];
  memcpy(p->id, ids, (size_t)n * sizeof(int));
}
