#pragma once
/* Analytic walls: plane, inner cylinder (the tube), outer sphere (the meniscus ball). Each
 * moves with a prescribed velocity and exists until its t_off. Grain-wall contact uses
 * R* = R_i, m* = m_i and the grain-wall law, the ball its own friction (js_wall_law; LIGGGHTS
 * fix wall/gran; doc/physics.md). */

#include <stdbool.h>

#include "config.h"
#include "derive.h"
#include "error.h"
#include "contact.h"
#include "particles.h"

enum { JS_MAX_WALLS = 16 };

typedef enum { JS_WALL_PLANE, JS_WALL_CYLINDER, JS_WALL_SPHERE } js_wall_kind;

/* Which grain-wall law a wall's contacts follow: the walls' material, or the ball's (its own
 * friction: js_derived.grain_ball). */
typedef enum { JS_LAW_WALL, JS_LAW_BALL, JS_N_WALL_LAWS } js_wall_law;

typedef struct {
  js_wall_kind kind;
  js_wall_law law;
  char name[24];
  double origin[3];   /* plane: a point; cylinder: axis point at its lower end; sphere: centre */
  double normal[3];   /* plane only, towards the grains */
  double radius;      /* cylinder, sphere */
  double length;      /* cylinder: extent along +z from origin */
  double velocity[3]; /* m/s */
  double t_off;       /* s */
  bool active;
  /* candidates: grains within skin of the wall at the last list build */
  int n_cand, cap_cand;
  int *cand;
  js_pair_history *hist; /* per grain (storage order), or NULL without contact history */
  /* per candidate, its part of the last evaluation's total (the force on the wall, then f . v for
   * the work) and whether it acted: filled by the grains' threads, summed in list order after
   * (js_walls_totals), so that the totals are the same bits for any thread count */
  double (*part)[4];
  unsigned char *acts;
  double moved[3]; /* displacement since the last list build */
  double force[3]; /* total force of the grains on the wall, this step */
  double work;     /* J, work done by the wall on the grains so far */
} js_wall;

typedef struct {
  int n;
  js_wall w[JS_MAX_WALLS];
} js_walls;

/* Creates the walls the scene enables (box, plane, tube + bottom, ball). */
void js_walls_from_config(js_walls *walls, const js_config *cfg);

/* The extent of init.region: the tube's square cross-section from its bottom to its top, or the
 * box. The fills (lattice, deposit, pour) place their grains inside it. */
void js_walls_region(const js_config *cfg, double lo[3], double hi[3]);

/* Whether a grain of radius r at x, shifted by up to `shift` along each axis, stays clear of
 * every wall active at t = 0 (e.g. a ball inside the tube). Along a plane's or the tube's
 * axis-aligned normal the shift moves a grain by at most shift; towards a sphere by up to
 * shift*sqrt(3). */
bool js_walls_sphere_is_clear(const js_walls *walls, const double x[3], double r, double shift);

/* Allocates candidate lists and (with_history) contact histories for n_grains. */
js_status js_walls_alloc(js_walls *walls, int n_grains, bool with_history, js_error *err);
void js_walls_free(js_walls *walls);

/* Gap between a grain surface and the wall (negative when overlapping) and the unit normal
 * from the wall to the grain centre. Returns false when the wall cannot touch the grain. */
bool js_wall_gap(const js_wall *wall, const double x[3], double radius, double *gap, double n[3]);

/* Lists, for every active wall, the grains at pos whose gap is below skin. With
 * restart = false the walls' displacement since the last build is reset first (a regular
 * rebuild); with restart = true the list is built for the walls where they stood at the last
 * build (origin - moved), as the run that wrote a checkpoint had it. */
void js_walls_build(js_walls *walls, const js_vec3 *pos, const double *radius, int n, double skin,
                    bool restart);

/* Moves the walls by dt and switches off those whose t_off has come (time t after the move). */
void js_walls_advance(js_walls *walls, double t, double dt);

/* Largest displacement of any active wall since the last build. */
double js_walls_max_moved(const js_walls *walls);

/* max_overlap_grain when the deepest contact is between two grains: the pair kernel does not
 * track which, and js_sim finds it on demand (only for an error message). */
enum { JS_GRAIN_OF_A_PAIR = -2 };

/* Contact statistics of one force evaluation. */
typedef struct {
  long n_contacts;
  double max_overlap;    /* delta / R */
  int max_overlap_grain; /* storage index, -1 if none, JS_GRAIN_OF_A_PAIR */
} js_contact_stats;

/* What one block of grains found at the walls: its contacts and its deepest wall contact (of R),
 * with the wall and candidate it is at (the first in wall and list order: -1 when none). */
typedef struct {
  long n_contacts;
  double max_overlap;
  int wall, cand, grain;
} js_wall_stats;

/* Adds the active walls' contact forces and torques on the grains lo .. hi-1 (a thread's block
 * of them) to p->f and p->t, wall after wall, and leaves each candidate's part of its wall's total
 * (js_walls_totals). e and ctx, indexed by js_wall_law: each law's effects, chosen once at set-up
 * (js_effects_of(&d->grain_wall, cfg), of &d->grain_ball), and its law and the step. */
void js_walls_force_block(js_walls *walls, js_particles *p, const js_effects e[JS_N_WALL_LAWS],
                          const js_contact_ctx ctx[JS_N_WALL_LAWS], int lo, int hi, js_wall_stats *stats);

/* Once every block is done: each wall's force and work from its candidates' parts, in list order. */
void js_walls_totals(js_walls *walls, const js_contact_ctx ctx[JS_N_WALL_LAWS]);

/* Merges a block's wall statistics into stats (the grain-grain contacts' so far): the walls' deepest
 * contact replaces the pairs' only when deeper, and among blocks the first in wall and list order
 * wins, as one pass over all grains would find it. */
void js_wall_stats_merge(js_contact_stats *stats, js_wall_stats *best, const js_wall_stats *block);

/* Whether contacts need a js_pair_history (tangential spring or impact correction). */
bool js_walls_need_history(const js_derived *d, const js_config *cfg);
