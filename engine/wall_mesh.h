#pragma once
/* The tube and the ball as quadrilateral surface meshes, for pictures of a snapshot (run.xdmf
 * draws them beside the grains): a cylinder as JS_MESH_SEGMENTS faces around its axis, a sphere
 * as JS_MESH_SEGMENTS x JS_MESH_RINGS faces. Planes (the tube's bottom, a box) are infinite and
 * not drawn. */

#include "walls.h"

enum { JS_MESH_SEGMENTS = 32, JS_MESH_RINGS = 16 };
enum {
  JS_MESH_MAX_POINTS = JS_MESH_SEGMENTS * (JS_MESH_RINGS + 1),
  JS_MESH_MAX_QUADS = JS_MESH_SEGMENTS * JS_MESH_RINGS
};

/* The size of w's mesh: false for a wall that is not drawn (a plane). */
bool js_wall_mesh_size(const js_wall *w, int *n_points, int *n_quads);

/* The mesh of w into points and quads (four point indices each): false for a wall that is not
 * drawn (a plane). */
bool js_wall_mesh(const js_wall *w, double (*points)[3], int *n_points, int (*quads)[4], int *n_quads);
