#pragma once
/* The engine state of one run, in one struct passed explicitly, and one velocity-Verlet step
 * (half kick, drift, walls move, list check, forces, half kick), as LIGGGHTS' nve/sphere. */

#include <stdbool.h>

#include "config.h"
#include "derive.h"
#include "error.h"
#include "kernel.h"
#include "neighbor.h"
#include "particles.h"
#include "walls.h"

/* How the integrator steps: the time step and the velocity the contact forces see. The scene's
 * own rule is numerics.dt_fraction's step and numerics.damping_velocity (js_step_rule_scene); a
 * driver may step by another for a while (numerics.preparation_*, derive.h). */
typedef struct {
  double dt; /* s */
  js_damping_velocity damping;
} js_step_rule;

typedef struct {
  double kinetic, rotational, potential, elastic; /* J; potential m g z */
  double total;
} js_energy;

typedef struct {
  js_config cfg;
  js_derived d;
  js_effects eff;                      /* the grain-grain law's effects, chosen at set-up */
  js_effects wall_eff[JS_N_WALL_LAWS]; /* each grain-wall law's (js_wall_law) */
  js_pair_kernel pair_kernel;
  js_particles p;
  js_neighbors nb;
  js_walls walls;
  double dt;
  js_damping_velocity damping; /* the velocity the contact forces see in this step (js_sim_set_step) */
  double softness;             /* 1: the scene's contacts; > 1: that many times softer (js_sim_soften) */
  long step;
  /* the time at step_base, where dt last changed (js_sim_set_dt): t = t_base + (step - step_base) dt,
   * which is step dt exactly for a run whose step never changed (t_base = step_base = 0) */
  double t_base;
  long step_base;
  double gravity;         /* m/s^2 now: the falling frame has none */
  double skin;            /* m */
  int *old_of_new;        /* scratch for rebuilds */
  js_contact_stats stats; /* of the last force evaluation */
  /* the share of the listed grain pairs in touch at the last force evaluation: the next one batches
   * its contacts from numerics.batch_min_share on (either way the same bits) */
  double pair_touch_share;
  /* energy bookkeeping for the guard */
  double energy0;   /* total energy at the start */
  double available; /* energy the scene can release: kinetic, elastic, potential above the floor */
  double energy_floor;
} js_sim;

/* Derives the contact laws, creates walls and grains (init.*), builds the list and evaluates
 * the first forces. The caller frees with js_sim_free, also after a failure. */
js_status js_sim_create(js_sim *sim, const js_config *cfg, js_error *err);

/* The same, stepping by rule from the start (NULL: js_step_rule_scene). */
js_status js_sim_create_stepping(js_sim *sim, const js_config *cfg, const js_step_rule *rule, js_error *err);

/* The same set-up for grains the caller adds itself: n_grains empty slots; then add grains
 * with js_particles_add (set v, w) and call js_sim_start. */
js_status js_sim_create_empty(js_sim *sim, const js_config *cfg, int n_grains, js_error *err);
js_status js_sim_start(js_sim *sim, js_error *err);

/* The second half of js_sim_start, for grains whose lists are built (and histories restored):
 * the first forces and the energy reference. */
void js_sim_begin(js_sim *sim);

void js_sim_free(js_sim *sim);

static inline double js_sim_time(const js_sim *sim) {
  return sim->t_base + (double)(sim->step - sim->step_base) * sim->dt;
}

/* Steps taken since dt last changed (all of them when it never did): the count that sampling
 * intervals in steps are taken modulo. */
static inline long js_sim_steps_at_dt(const js_sim *sim) { return sim->step - sim->step_base; }

/* The scene's own rule: numerics.dt_fraction of the shortest contact time, numerics.damping_velocity. */
js_step_rule js_step_rule_scene(const js_sim *sim);

/* Takes the following steps by rule; the time so far is kept. The time base moves only when dt
 * changes, so that a run whose step is the same throughout keeps t = step dt bit for bit. */
void js_sim_set_step(js_sim *sim, js_step_rule rule);

/* Makes every contact softness times softer than the scene's (1: the scene's own; d is derived
 * again, js_derive_softened). The elastic energy changes with the springs: the energy guard's
 * reference follows it, as a change of gravity's does. The step is the caller's to set anew. */
js_status js_sim_soften(js_sim *sim, double softness, js_error *err);

/* JS_ERR_INPUT when the first forces found an overlap beyond numerics.max_overlap: grains given
 * at one place (a file), which the first step would turn into NaN forces. */
js_status js_sim_check_start(const js_sim *sim, js_error *err);

/* One time step. Fails with JS_ERR_NUMERIC when a guard trips (overlap beyond the bound). */
js_status js_sim_step(js_sim *sim, js_error *err);

/* Rebuilds the neighbour and wall lists (sorting when due). */
js_status js_sim_rebuild(js_sim *sim, js_error *err);

/* Evaluates forces and torques for the current positions and velocities. */
void js_sim_forces(js_sim *sim);

/* The forces of the state as it stands, seen as a first evaluation sees it (the velocities
 * themselves, the tangential springs not advanced: no time passes). For a run's start and after
 * the velocities were changed from outside the integrator (the release's -V0), so that the next
 * half kick uses forces of the velocities the grains have; LIGGGHTS' setup does the same. */
void js_sim_forces_now(js_sim *sim);

js_energy js_sim_energy(const js_sim *sim);

/* Guards run at every sample: finite state, and energy gain (e: js_sim_energy now). */
js_status js_sim_check(const js_sim *sim, const js_energy *e, js_error *err);

/* Index (storage order) of the grain with id, or -1. */
int js_sim_find_id(const js_sim *sim, int id);
