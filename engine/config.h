#pragma once
/* The resolved configuration of one run: every scene key, in SI units. Filled from the key
 * table's defaults, then the scene file, then --set overrides (keys.c, scene.c). */

#include <stdbool.h>

enum { JS_PATH_MAX = 1024, JS_SCENE_TEXT_MAX = 1 << 20 };

typedef enum { JS_COHESION_SJKR2 = 0, JS_COHESION_SJKR = 1 } js_cohesion_model;
typedef enum { JS_INIT_LATTICE = 0, JS_INIT_FILE = 1, JS_INIT_DEPOSIT = 2, JS_INIT_POUR = 3 } js_init_mode;
typedef enum { JS_DAMPING_PREDICTED = 0, JS_DAMPING_HALF = 1 } js_damping_velocity;
typedef enum {
  JS_PRESS_CONTACT = 0,
  JS_PRESS_DEPTH = 1,
  JS_PRESS_FORCE = 2,
  JS_PRESS_OVERLAP = 3
} js_press_mode;
typedef enum { JS_FALL_FULL = 0, JS_FALL_SHORT = 1, JS_FALL_SKIP = 2 } js_fall_mode;
typedef enum { JS_FALL_END_REST = 0, JS_FALL_END_TIME = 1 } js_fall_end;
/* fill: the whole process; release: the grains given are the pile at release (the jet only) */
typedef enum { JS_START_FILL = 0, JS_START_RELEASE = 1 } js_process_start;
typedef enum { JS_REGION_TUBE = 0, JS_REGION_BOX = 1 } js_init_region;
/* What a grain pair that comes apart does with its tangential spring: loses it (reset), or keeps it
 * until the next neighbour-list rebuild, as LIGGGHTS 3.8 does (doc/validation.md) */
typedef enum { JS_APART_RESET = 0, JS_APART_UNTIL_REBUILD = 1 } js_apart_springs;

/* Material of one body; for walls a NaN field means "same as the grain" (resolved by
 * js_config_wall_material, below). */
typedef struct {
  double youngs_modulus;   /* Pa */
  double poisson_ratio;    /* 1 */
  double restitution;      /* 1, pair value e for contacts with this body */
  double friction;         /* 1, sliding friction mu_s */
  double rolling_friction; /* 1, CDT mu_r */
  double cohesion;         /* J/m^3, k_CED */
} js_material;

typedef struct {
  double diameter;      /* m, mean grain diameter */
  double radius_spread; /* 1, radii uniform in R*(1 +- spread) */
  double density;       /* kg/m^3 */
  double char_velocity; /* m/s, V in the Hooke stiffness */
  js_material mat;
} js_grain_config;

typedef struct {
  double kt_to_kn;         /* k_t / k_n */
  bool tangential_damping; /* gamma_t = gamma_n (true) or 0 */
  bool limit_force;        /* clip attractive normal force to 0 */
  js_cohesion_model cohesion_model;
  js_apart_springs apart_springs; /* grain pairs only: LIGGGHTS' walls reset theirs too */
} js_contact_config;

typedef struct {
  bool enabled;
  double point[3];    /* m, a point of the plane at t = 0 */
  double normal[3];   /* unit after resolve, points to the grains' side */
  double velocity[3]; /* m/s */
  double t_off;       /* s, the wall no longer exists from this time on */
} js_plane_config;

typedef struct {
  bool enabled;
  double lo[3], hi[3]; /* m */
} js_box_config;

typedef struct {
  bool enabled;
  double diameter;   /* m, inner diameter */
  double bottom_z;   /* m, at t = 0 */
  double length;     /* m */
  bool bottom;       /* closed by a plane at bottom_z */
  double velocity_z; /* m/s */
  double t_off;      /* s */
} js_tube_config;

typedef struct {
  bool enabled;
  double radius;     /* m */
  double center_z;   /* m, at t = 0; the centre is on the axis x = y = 0 */
  double velocity_z; /* m/s */
  double t_off;      /* s */
  /* the ball's surface against a grain; NaN ('grain') takes the grain's. The rest of the ball's
   * material is the walls' (js_config_wall_material). */
  double friction, rolling_friction;
} js_ball_config;

typedef struct {
  js_init_mode mode;
  int n_grains;
  js_init_region region;
  double spacing;        /* lattice spacing in largest diameters */
  double jitter;         /* random shift, fraction of the lattice gap */
  double velocity_sigma; /* m/s, std. dev. of random velocity components */
  double velocity_z;     /* m/s, added to every grain */
  double pour_rate;      /* pour: grains per second through the entry plane */
  double pour_height;    /* pour: m, the entry plane above the region's floor; 0 = the region's top */
  double pour_speed;     /* pour: m/s, downward speed at the entry plane */
  char file[JS_PATH_MAX];
  char history[JS_PATH_MAX]; /* file mode: the pile's contact history (history_file.h); "" = none */
  long seed;
} js_init_config;

typedef struct {
  double dt_fraction;                   /* dt = dt_fraction * shortest contact time (plain runs, the jet) */
  double preparation_dt_fraction;       /* the same for the process's settle, press, hold and fall */
  double skin;                          /* neighbour skin in largest diameters */
  int sort_every;                       /* spatial re-sort every this many rebuilds */
  double max_overlap;                   /* guard: delta / R above this stops the run */
  double energy_guard;                  /* guard: energy gain beyond this fraction of what is available */
  js_damping_velocity damping_velocity; /* velocity the contact forces see (doc/engine.md, "Integration") */
  js_damping_velocity preparation_damping_velocity; /* the same in the process's preparation */
  bool impact_correction; /* sub-step impulse of the dashpot at contact onset/separation */
  bool batch;             /* grain-grain contacts evaluated in vector batches (same bits) */
  double batch_min_share; /* ... in a step whose previous one had at least this share of pairs in touch */
  int preset;             /* js_preset (preset.h): named accuracy/cost settings */
} js_numerics_config;

typedef struct {
  double series_interval;     /* s */
  double snapshot_interval;   /* s, 0 = none */
  double checkpoint_interval; /* s of simulated time, 0 = off */
  double checkpoint_wall;     /* s of wall time, 0 = off */
  int keep_checkpoints;
  int log_steps;      /* steps between two rows of DIR/thermo.log, 0 = none */
  bool release_state; /* write the pile at the release (export.h) */
  bool stage_piles;   /* ... and at the end of each stage of the preparation */
} js_output_config;

/* Drag of still air on every grain (air.h), off unless a scene asks. */
typedef struct {
  bool enabled;
  double density;   /* kg/m^3 */
  double viscosity; /* Pa s, dynamic */
} js_air_config;

/* The paper's process (fill, settle, press, hold, fall, release, jet); see process.c. */
typedef struct {
  bool enabled;
  js_process_start start;
  double height;                 /* m, free-fall height H; V_0 = sqrt(2 g H) */
  double settle_ke;              /* a settle ends when kinetic energy per grain < this * m g D */
  double settle_min_time;        /* s */
  double settle_stiffness_scale; /* the settle's contacts this many times softer until the pile first rests */
  double settle_max_time;        /* s, reaching it is an error */
  js_press_mode press_mode;
  double press_speed;     /* m/s */
  double press_speed_max; /* m/s, the ball's speed under load: press_speed sqrt(load / pile weight), at most
                             this */
  double press_gap;       /* ball bottom above the surface at the start, in grain diameters */
  double press_depth;     /* depth mode: ball bottom below the settled surface, in ball radii, */
  double press_beyond;    /* plus this many grain diameters */
  double press_force;     /* force mode: ball load, in pile weights */
  double press_overlap;   /* overlap mode: mean overlap of the grain contacts, in grain diameters */
  double press_tolerance; /* overlap mode: the hold keeps the mean overlap within this fraction of it */
  double press_overlap_limit; /* overlap mode: the press ends early when any overlap reaches this, in D */
  double press_max_time;      /* s, reaching it is an error */
  double hold_max_time; /* overlap mode: s after which a hold that keeps the overlap ends, at rest or not */
  js_fall_mode fall_mode;
  js_fall_end fall_end;
  double fall_max_time; /* fall.end = rest: s after which a fall not at rest ends (a creeping pile) */
  double fall_fraction; /* short: this fraction of sqrt(2H/g) */
  double jet_time;      /* s after release */
  double jet_interval;  /* s between jet samples */
  double jet_window;    /* s, the early stage for the maximum of V_jet */
  double jet_snapshots; /* s between particle snapshots after release; 0 = none */
  double dbscan_eps;    /* in grain diameters */
  int dbscan_min_pts;
  double jet_clear;            /* a sample counts for the early maximum once L >= this many grain diameters */
  int jet_min_grains;          /* ... and the jet cluster holds at least this many grains above the surface */
  double axis_radius;          /* tip search: within this fraction of the tube radius of the axis */
  char cache_dir[JS_PATH_MAX]; /* prepared states by preparation fingerprint; "" = off */
  char share_dir[JS_PATH_MAX]; /* settled piles shared by the points of a study; "" = off (share.h) */
} js_process_config;

typedef struct {
  js_grain_config grain;
  js_material wall;
  js_contact_config contact;
  double gravity; /* m/s^2 along -z */
  js_air_config air;
  double run_time; /* s */
  js_box_config box;
  js_plane_config plane;
  js_tube_config tube;
  js_ball_config ball;
  js_init_config init;
  js_numerics_config numerics;
  js_output_config output;
  js_process_config process;
  char scene_dir[JS_PATH_MAX]; /* directory of the scene file (relative paths) */
} js_config;

/* Copies of the wall material with every "same as grain" (NaN) field filled in. */
js_material js_config_wall_material(const js_config *cfg);
/* The ball's material: the walls', with the ball's own sliding and rolling friction. */
js_material js_config_ball_material(const js_config *cfg);
