#pragma once
/* The engine state of one run, in one struct passed explicitly, and one velocity-Verlet step
 * (half kick, drift, walls move, list check, forces, half kick), as LIGGGHTS' nve/sphere. */

#include <stdbool.h>

#include "config.h"
#include "derive.h"
#include "error.h"
#include "jet.h"
#include "kernel.h"
#include "neighbor.h"
#include "particles.h"
#include "walls.h"

/* How the integrator steps: the time step and the velocity the contact forces see. A plain run
 * takes numerics.dt_fraction's and numerics.damping_velocity throughout; the process prepares its
 * pile with numerics.preparation_* (derive.h). */
typedef struct {
  double dt; /* s */
  js_damping_velocity damping;
} js_step_rule;

typedef struct {
  double kinetic, rotational, potential, elastic; /* J; potential m g z */
  double total;
} js_energy;

/* The compression a pressed pile stores (process.c), all doubles. */
typedef struct {
  double overlap_mean, overlap_max; /* normal overlap of the grain-grain contacts, in grain diameters D */
  double elastic_per_grain;         /* J, the contacts' elastic (and cohesion) energy over the grain count */
  double ball_load;                 /* the ball's load along +z, in pile weights */
} js_compression;

/* Where the paper's process stands (process.c). Only doubles: a checkpoint stores it whole. */
typedef struct {
  double stage;             /* js_stage (process.h) */
  double stage_start;       /* s, when the stage began */
  double z_surface;         /* m, settled free surface on the axis (top of the grains) */
  double pile_weight;       /* N */
  double full_load_z;       /* m, ball centre when its load first reached the pile weight; NaN before */
  double full_contact_z;    /* m, ball centre at the first full contact (press.mode contact); NaN before */
  double release_time;      /* s */
  double z_meniscus;        /* m, the jet tip at release (grain centre): the reference of L */
  double ball_load_release; /* N, load on the ball just before release */
  double v0;                /* m/s, speed given at release */
  js_jet_early early;       /* the early V_jet so far (jet.c: which samples count) */
  double settle_end_t, settle_end_ke;              /* s; kinetic energy per grain / (m g D) at the end */
  double press_end_t, press_end_z, press_end_load; /* s, m (ball centre), N */
  double hold_end_t, hold_end_ke;
  /* delta / R, the largest overlap at any step (not only at samples): whole run, jet stage;
   * process.c keeps them from each step's contact statistics */
  double overlap_max_run, overlap_max_jet;
  double e_kin_peak, t_e_kin_peak;   /* J, s after release: the largest kinetic energy in the jet stage */
  js_compression press_end, release; /* the compression the pile stores at those two moments */
  double press_end_reason;           /* what ended the press: 1 its mode's criterion, 2 press.overlap_limit */
  double hold_overlap;               /* D, the mean overlap the hold keeps (overlap mode) */
  /* what each stage (js_stage order: settle, press, hold, fall, jet) cost: simulated seconds
   * (its steps follow from dt) and wall seconds of this run (0 wall for stages a cached
   * prepared state spared) */
  double stage_time[5], stage_wall[5];
  double stage_steps[5];    /* the steps each stage took (stages may step with different dt) */
  double stage_step0;       /* the step at which the current stage began */
  double settle_soft_end_t; /* s, when the settle's softened contacts (settle.stiffness_scale) gave way
                             * to the scene's; NaN without */
  double settle_packing;    /* packing fraction of the settled pile away from floor and surface (process.c) */
  double fall_end_ke;       /* kinetic energy per grain / (m g D) at the end of the fall */
  double fill_wall;         /* wall seconds of the fill: making the grains, their lists, first forces */
  /* what ended the hold: 1 the pile at rest, 2 press.hold_max_time with the overlap kept, the
   * pile still creeping (overlap mode) */
  double hold_end_reason;
  /* what ended the fall: 1 the pile at rest, 2 fall.max_time with the pile still moving, 3 its
   * full duration (fall.end = time, or not at rest by then); 0 no fall */
  double fall_end_reason;
} js_process_state;

enum { JS_PROCESS_STATE_DOUBLES = sizeof(js_process_state) / sizeof(double) };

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
  double gravity; /* m/s^2 now: the falling frame has none */
  js_process_state proc;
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

/* The same, stepping by rule from the start (NULL: js_step_rule_jet; the process prepares its
 * pile by another). */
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

/* The rule of a plain run and of the process's jet. */
js_step_rule js_step_rule_jet(const js_sim *sim);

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
