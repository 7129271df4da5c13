#pragma once
/* A pile's contact history as text, so that a pile keeps its tangential springs when it moves
 * between runs or from another code into jetsim (doc/validation.md, "A pile with its history").
 * One CSV row per contact in touch:
 *     a,b,sx,sy,sz
 * a: a grain, numbered by its line in the grain file from 1 (the order release.csv and
 * release.data are written in, and LIGGGHTS' atom ids for release.data); b: another grain so
 * numbered, or the name of a wall (tube, tube_bottom, plane, box_xlo ...); s: the tangential
 * spring of a against b, m, in the frame of the scene: the spring's force on a is -k_t s. This
 * is LIGGGHTS' shear history of the pair (a, b) (tangential_model_history.h), which its
 * `compute pair/gran/local ... history` lists for pairs and `f_history_<wall fix>` per grain for a
 * primitive wall. Lines starting with '#' are comments. */

#include "error.h"
#include "neighbor.h"
#include "particles.h"
#include "walls.h"

/* Writes every contact in touch (overlap > 0) of p with its spring: each grain pair of the
 * list nb, and each grain at an active wall except the one named except_wall (NULL: none).
 * Grains are numbered by storage index + 1: the file belongs to a grain file written in storage
 * order at the same step. Written as path.tmp and renamed. */
js_status js_history_write(const char *path, const js_particles *p, const js_neighbors *nb,
                           const js_walls *walls, const char *except_wall, const char *comment,
                           js_error *err);

/* Reads the file at path (the scene's init.history, resolved) into the histories of the
 * current lists: grain numbers are grain ids + 1 (a grain's line in init.file). Each contact's
 * spring is set, and its overlap as the last evaluation's, so that the impact correction sees
 * a contact that goes on, not one that begins. Every row must name a contact in touch, of
 * grains the run has, once. Errors (JS_ERR_INPUT) name the file and line. */
js_status js_history_apply(const char *path, const js_particles *p, js_neighbors *nb, js_walls *walls,
                           js_error *err);
