#pragma once
/* What the paper's process measured and decided so far: its state beside the engine's (the sim
 * knows nothing of it), owned by the process, kept in each checkpoint as a section of doubles. */

#include "jet.h"
#include "stage.h"

/* The compression a pressed pile stores (process.c), all doubles. */
typedef struct {
  double overlap_mean, overlap_max; /* normal overlap of the grain-grain contacts, in grain diameters D */
  double elastic_per_grain;         /* J, the contacts' elastic (and cohesion) energy over the grain count */
  double ball_load;                 /* the ball's load along +z, in pile weights */
} js_compression;

/* Where the paper's process stands (process.c). Only doubles: a checkpoint stores it whole, as a
 * section the run driver carries (checkpoint.h). */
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
  double press_end_reason;           /* js_press_ended: its mode's criterion, or press.overlap_limit */
  double hold_overlap;               /* D, the mean overlap the hold keeps (overlap mode) */
  /* what each stage (js_stage order: settle, press, hold, fall, jet) cost: simulated seconds
   * (its steps follow from dt) and wall seconds of this run (0 wall for stages a cached
   * prepared state spared) */
  double stage_time[JS_STAGE_DONE], stage_wall[JS_STAGE_DONE];
  double stage_steps[JS_STAGE_DONE]; /* the steps each stage took (stages may step with different dt) */
  double stage_step0;                /* the step at which the current stage began */
  double settle_soft_end_t; /* s, when the settle's softened contacts (settle.stiffness_scale) gave way
                             * to the scene's; NaN without */
  double settle_packing;    /* packing fraction of the settled pile away from floor and surface (process.c) */
  double fall_end_ke;       /* kinetic energy per grain / (m g D) at the end of the fall */
  double fill_wall;         /* wall seconds of the fill: making the grains, their lists, first forces */
  /* js_hold_ended: the pile at rest, or press.hold_max_time with the overlap kept, the pile still
   * creeping (overlap mode) */
  double hold_end_reason;
  /* js_fall_ended: the pile at rest, fall.max_time with the pile still moving, its full duration
   * (fall.end = time, or not at rest by then), or no fall */
  double fall_end_reason;
  /* the jet's focus at the early V_jet's sample (jet.h): its width in grain diameters, the spread
   * of its grains' directions in degrees, the grains of its tip; NaN and 0 without a jet */
  double focus_width, focus_spread, focus_tip_grains;
  double release_ball_z; /* m, the ball's centre when the release took it out; NaN without a ball there */
} js_process_state;

enum { JS_PROCESS_STATE_DOUBLES = sizeof(js_process_state) / sizeof(double) };

/* What ended the press, the hold and the fall (the numbers run.h5's *_reason and the database
 * keep; js_end_reason_word gives the words). 0: not ended yet, or no such stage. */
typedef enum {
  JS_PRESS_ENDED_NONE = 0,
  JS_PRESS_ENDED_TARGET = 1,
  JS_PRESS_ENDED_OVERLAP_LIMIT = 2
} js_press_ended;
typedef enum { JS_HOLD_ENDED_NONE = 0, JS_HOLD_ENDED_AT_REST = 1, JS_HOLD_ENDED_MAX_TIME = 2 } js_hold_ended;
typedef enum {
  JS_FALL_ENDED_NO_FALL = 0,
  JS_FALL_ENDED_AT_REST = 1,
  JS_FALL_ENDED_MAX_TIME = 2,
  JS_FALL_ENDED_WHOLE = 3
} js_fall_ended; /* (fall.end, js_fall_end, is the key: when a fall may end) */

/* The word of a reason: of the press (stage 'p'), the hold ('h') or the fall ('f'); "?" for a
 * number that is none of them. */
const char *js_end_reason_word(char stage, double reason);

/* A state before the fill: zeros, and NaN for what the press has not measured yet. */
void js_process_state_init(js_process_state *ps);
