#pragma once
/* The part of a LIGGGHTS 3.8 input deck that every comparison with jetsim shares: the grains
 * from a data file (engine/export.c), the scene's grain laws as LIGGGHTS writes them (Hooke,
 * tangential history with tangential damping and k_t = 0.285714286 k_n, CDT rolling friction),
 * the tube and its bottom as primitive walls, gravity and velocity Verlet. Used by make validate
 * (tests/validate/test_release.c) and make bench (tests/bench/whole_run.c). */

#include <stdbool.h>
#include <stdio.h>

#include "config.h"

/* LIGGGHTS' ktToKnUser factor (normal_model_hooke.h): jetsim is given the same k_t / k_n. */
#define TH_LIGGGHTS_KT_TO_KN "0.285714286"

/* The models of every granular interaction, and the model keywords: pair_style takes them in
 * this order, fix wall/gran takes the keywords after the wall's own arguments. */
#define TH_LIGGGHTS_MODEL    "model hooke tangential history rolling_friction cdt"
#define TH_LIGGGHTS_KEYWORDS "tangential_damping on ktToKnUser on"

/* The --set overrides that put jetsim in LIGGGHTS' integration scheme (half-step damping
 * velocity, no impact correction) with its k_t / k_n and its springs of pairs come apart (kept
 * until the next rebuild), as an initializer list of TH_LIGGGHTS_SCHEME_N strings. */
#define TH_LIGGGHTS_SCHEME                                                                                   \
  "numerics.damping_velocity=half", "numerics.impact_correction=off",                                        \
      "contact.kt_to_kn=" TH_LIGGGHTS_KT_TO_KN, "contact.apart_springs=until_rebuild"
enum { TH_LIGGGHTS_SCHEME_N = 4 };

/* Writes the shared part (to the gravity and the integrator) for time step dt and skin. */
void th_liggghts_preamble(FILE *f, const char *data, const js_config *cfg, double dt, double skin);

/* Writes a dump of "id x y z vx vy vz radius" every `every` steps to dump (full precision), then
 * "run steps". */
void th_liggghts_dump_and_run(FILE *f, const char *dump, long every, long steps);

/* The compute the springs' dump reads: LIGGGHTS wants it defined before the deck's first run, and
 * evaluates it only where th_liggghts_dump_springs' dump asks. */
#define TH_LIGGGHTS_SPRINGS_COMPUTE "compute springs all pair/gran/local id history\n"

/* The ball from an STL file of the grains' material (fix cad, fix ball), coming down at speed
 * (fix press: unfix press holds it still, unfix ball and cad take it out). */
void th_liggghts_ball_press(FILE *f, const char *stl, double speed);

/* The pile as it stands to pile_dump (id x y z vx vy vz omegax omegay omegaz radius and the springs
 * of the tube's and the bottom's contacts, f_history_tube[1-3] f_history_bottom[1-3], sorted by id),
 * the grain pairs' springs to pairs_dump (id1 id2 s1 s2 s3), by a run 0, whose set-up evaluates the
 * forces without updating any spring. Needs TH_LIGGGHTS_SPRINGS_COMPUTE. */
void th_liggghts_dump_springs(FILE *f, const char *pile_dump, const char *pairs_dump);

/* The release and the jet: -v0 along z (none for v0 = 0), then cfg's jet.time at step dt, a dump of
 * th_liggghts_dump_and_run's columns every jet.interval to dump. */
void th_liggghts_release_and_jet(FILE *f, const js_config *cfg, double dt, double v0, const char *dump);

/* The ball as an ASCII STL icosphere centred on (0, 0, z0): the icosahedron's 20 faces each
 * subdivided `level` times (20 * 4^level facets, wound outwards), its corners at the radius that
 * puts the facets' planes at the given radius on average (area-weighted), so that the mesh is as
 * far outside the sphere at its corners as inside it at its facets' middles: flat to 6e-4 R at
 * level 4 (5,120 facets), 3.7e-5 R at level 6 (81,920). With the corners on the sphere the mesh lies
 * inside it, and at level 4 a grain under a facet's middle overlaps it by up to 0.6 um less, as
 * much as a pressed pile's overlaps (doc/validation.md). For `fix mesh/surface`. False if the
 * file cannot be written. */
bool th_liggghts_ball_stl(const char *path, double radius, double z0, int level);
