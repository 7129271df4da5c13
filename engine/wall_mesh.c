#include "wall_mesh.h"

#include <math.h>

/* Rings of JS_MESH_SEGMENTS points from ring 0 to ring n_rings, and the quads between two rings. */
static void quads_between_rings(int n_rings, int (*quads)[4], int *n_quads) {
  const int S = JS_MESH_SEGMENTS;
  *n_quads = 0;
  for (int j = 0; j < n_rings; j++)
    for (int k = 0; k < S; k++) {
      int *q = quads[(*n_quads)++];
      q[0] = j * S + k, q[1] = j * S + (k + 1) % S, q[2] = (j + 1) * S + (k + 1) % S, q[3] = (j + 1) * S + k;
    }
}

bool js_wall_mesh_size(const js_wall *w, int *n_points, int *n_quads) {
  const int rings = w->kind == JS_WALL_CYLINDER ? 1 : w->kind == JS_WALL_SPHERE ? JS_MESH_RINGS : 0;
  *n_points = (rings + 1) * JS_MESH_SEGMENTS, *n_quads = rings * JS_MESH_SEGMENTS;
  return rings > 0;
}

bool js_wall_mesh(const js_wall *w, double (*points)[3], int *n_points, int (*quads)[4], int *n_quads) {
  const int S = JS_MESH_SEGMENTS;
  const double two_pi = 2.0 * acos(-1.0);
  if (w->kind == JS_WALL_CYLINDER) { /* two rings: the tube's bottom and top */
    for (int j = 0; j < 2; j++)
      for (int k = 0; k < S; k++) {
        const double a = two_pi * k / S;
        double *p = points[j * S + k];
        p[0] = w->origin[0] + w->radius * cos(a), p[1] = w->origin[1] + w->radius * sin(a);
        p[2] = w->origin[2] + j * w->length;
      }
    *n_points = 2 * S;
    quads_between_rings(1, quads, n_quads);
    return true;
  }
  if (w->kind == JS_WALL_SPHERE) { /* JS_MESH_RINGS + 1 rings from the south pole to the north */
    for (int j = 0; j <= JS_MESH_RINGS; j++) {
      const double polar = acos(-1.0) * (1.0 - (double)j / JS_MESH_RINGS);
      for (int k = 0; k < S; k++) {
        const double a = two_pi * k / S;
        double *p = points[j * S + k];
        p[0] = w->origin[0] + w->radius * sin(polar) * cos(a);
        p[1] = w->origin[1] + w->radius * sin(polar) * sin(a);
        p[2] = w->origin[2] + w->radius * cos(polar);
      }
    }
    *n_points = (JS_MESH_RINGS + 1) * S;
    quads_between_rings(JS_MESH_RINGS, quads, n_quads);
    return true;
  }
  return false;
}
