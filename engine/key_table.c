#include "keys.h"

#include <math.h>
#include <stddef.h>
#include <string.h>

/* The one table of scene keys (keys.h); keys.c parses, formats and fingerprints by it. */

#define OFF(field) offsetof(js_config, field)
#define INF        HUGE_VAL

/* Numbers: {name, alias, type, unit, default, lo, hi, lo_open, hi_open, choices, offset, help} */
static const js_key KEYS[] = {
    /* grain */
    {"grain.diameter", "D", JS_KEY_DOUBLE, "m", "200e-6", 0, INF, 1, 1, NULL, OFF(grain.diameter),
     "mean grain diameter D_g", 0},
    {"grain.radius_spread", NULL, JS_KEY_DOUBLE, "1", "0", 0, 0.9, 0, 0, NULL, OFF(grain.radius_spread),
     "polydispersity: radii uniform in R*(1-s .. 1+s); 0 = monodisperse", 0},
    {"grain.density", "rho", JS_KEY_DOUBLE, "kg/m^3", "2500", 0, INF, 1, 1, NULL, OFF(grain.density),
     "grain density rho", JS_KEY_PER_POINT},
    {"grain.youngs_modulus", "E", JS_KEY_DOUBLE, "Pa", "100e6", 0, INF, 1, 1, NULL,
     OFF(grain.mat.youngs_modulus), "Young's modulus E", JS_KEY_PER_POINT},
    {"grain.poisson_ratio", "nu", JS_KEY_DOUBLE, "1", "0.24", -1, 0.5, 1, 1, NULL,
     OFF(grain.mat.poisson_ratio), "Poisson's ratio nu", JS_KEY_PER_POINT},
    {"grain.restitution", "e", JS_KEY_DOUBLE, "1", "0.7", 0, 1, 1, 0, NULL, OFF(grain.mat.restitution),
     "coefficient of restitution e (grain-grain)", JS_KEY_PER_POINT},
    {"grain.friction", "mu_s", JS_KEY_DOUBLE, "1", "0.5", 0, INF, 0, 1, NULL, OFF(grain.mat.friction),
     "sliding friction mu_s; 0 switches tangential forces off", JS_KEY_PER_POINT},
    {"grain.rolling_friction", "mu_r", JS_KEY_DOUBLE, "1", "0.01", 0, INF, 0, 1, NULL,
     OFF(grain.mat.rolling_friction), "CDT rolling friction mu_r; 0 switches rolling friction off",
     JS_KEY_PER_POINT},
    {"grain.cohesion", "k_CED", JS_KEY_DOUBLE, "J/m^3", "0", 0, INF, 0, 1, NULL, OFF(grain.mat.cohesion),
     "SJKR cohesion energy density k_CED; 0 switches cohesion off", JS_KEY_PER_POINT},
    {"grain.char_velocity", "V", JS_KEY_DOUBLE, "m/s", "0.62", 0, INF, 1, 1, NULL, OFF(grain.char_velocity),
     "characteristic velocity V of the Hooke stiffness k_n", JS_KEY_PER_POINT},
    /* wall material */
    {"wall.youngs_modulus", NULL, JS_KEY_MATERIAL, "Pa", "grain", 0, INF, 1, 1, NULL,
     OFF(wall.youngs_modulus), "wall Young's modulus; 'grain' = same as the grain", JS_KEY_PER_POINT},
    {"wall.poisson_ratio", NULL, JS_KEY_MATERIAL, "1", "grain", -1, 0.5, 1, 1, NULL, OFF(wall.poisson_ratio),
     "wall Poisson's ratio; 'grain' = same as the grain", JS_KEY_PER_POINT},
    {"wall.restitution", NULL, JS_KEY_MATERIAL, "1", "grain", 0, 1, 1, 0, NULL, OFF(wall.restitution),
     "grain-wall restitution; 'grain' = the grain's", JS_KEY_PER_POINT},
    {"wall.friction", NULL, JS_KEY_MATERIAL, "1", "grain", 0, INF, 0, 1, NULL, OFF(wall.friction),
     "grain-wall sliding friction; 'grain' = the grain's", JS_KEY_PER_POINT},
    {"wall.rolling_friction", NULL, JS_KEY_MATERIAL, "1", "grain", 0, INF, 0, 1, NULL,
     OFF(wall.rolling_friction), "grain-wall rolling friction; 'grain' = the grain's", JS_KEY_PER_POINT},
    {"wall.cohesion", NULL, JS_KEY_MATERIAL, "J/m^3", "grain", 0, INF, 0, 1, NULL, OFF(wall.cohesion),
     "grain-wall cohesion energy density; 'grain' = the grain's", JS_KEY_PER_POINT},
    /* contact model */
    {"contact.kt_to_kn", NULL, JS_KEY_DOUBLE, "1", "0.2857142857142857", 0, 10, 1, 0, NULL,
     OFF(contact.kt_to_kn), "tangential stiffness k_t/k_n (paper 2/7; LIGGGHTS default 1)", JS_KEY_PER_POINT},
    {"contact.tangential_damping", NULL, JS_KEY_BOOL, "-", "on", 0, 0, 0, 0, NULL,
     OFF(contact.tangential_damping), "gamma_t = gamma_n (on) or 0 (off)", JS_KEY_PER_POINT},
    {"contact.limit_force", NULL, JS_KEY_BOOL, "-", "off", 0, 0, 0, 0, NULL, OFF(contact.limit_force),
     "clip an attractive total normal force to 0 (LIGGGHTS limitForce)", JS_KEY_PER_POINT},
    {"contact.cohesion_model", NULL, JS_KEY_ENUM, "-", "sjkr2", 0, 0, 0, 0, "sjkr2|sjkr",
     OFF(contact.cohesion_model), "SJKR2 (A = 4 pi R* delta) or SJKR (lens area)", JS_KEY_PER_POINT},
    {"contact.apart_springs", NULL, JS_KEY_ENUM, "-", "reset", 0, 0, 0, 0, "reset|until_rebuild",
     OFF(contact.apart_springs),
     "a grain pair that comes apart loses its tangential spring (reset), or keeps it until the next "
     "neighbour-list rebuild and takes it up again if it touches before (until_rebuild: LIGGGHTS 3.8, whose "
     "pair style never clears a spring while the pair is listed; for comparisons with it)",
     JS_KEY_PER_POINT},
    /* forces and run */
    {"gravity.g", NULL, JS_KEY_DOUBLE, "m/s^2", "9.8", 0, INF, 0, 1, NULL, OFF(gravity),
     "gravity along -z; 0 switches gravity off", 0},
    {"air.enabled", NULL, JS_KEY_BOOL, "-", "off", 0, 0, 0, 0, NULL, OFF(air.enabled),
     "drag of still air on every grain (Schiller-Naumann: Stokes' law with its finite-Reynolds correction, "
     "Newton's C_d = 0.44 above Re = 1000; doc/physics.md); off: no air, no cost",
     0},
    {"air.density", NULL, JS_KEY_DOUBLE, "kg/m^3", "1.204", 0, INF, 0, 1, NULL, OFF(air.density),
     "air's density (20 C, 1 atm)", 0},
    {"air.viscosity", NULL, JS_KEY_DOUBLE, "Pa s", "1.825e-5", 0, INF, 1, 1, NULL, OFF(air.viscosity),
     "air's dynamic viscosity (20 C)", 0},
    {"run.time", NULL, JS_KEY_DOUBLE, "s", "1e-3", 0, INF, 1, 1, NULL, OFF(run_time),
     "simulated time of the run", JS_KEY_NO_RESULT | JS_KEY_PER_POINT},
    /* walls */
    {"box.enabled", NULL, JS_KEY_BOOL, "-", "off", 0, 0, 0, 0, NULL, OFF(box.enabled),
     "a closed box of six fixed planes", 0},
    {"box.xlo", NULL, JS_KEY_DOUBLE, "m", "-1e-3", -INF, INF, 1, 1, NULL, OFF(box.lo[0]), "box", 0},
    {"box.xhi", NULL, JS_KEY_DOUBLE, "m", "1e-3", -INF, INF, 1, 1, NULL, OFF(box.hi[0]), "box", 0},
    {"box.ylo", NULL, JS_KEY_DOUBLE, "m", "-1e-3", -INF, INF, 1, 1, NULL, OFF(box.lo[1]), "box", 0},
    {"box.yhi", NULL, JS_KEY_DOUBLE, "m", "1e-3", -INF, INF, 1, 1, NULL, OFF(box.hi[1]), "box", 0},
    {"box.zlo", NULL, JS_KEY_DOUBLE, "m", "0", -INF, INF, 1, 1, NULL, OFF(box.lo[2]), "box", 0},
    {"box.zhi", NULL, JS_KEY_DOUBLE, "m", "2e-3", -INF, INF, 1, 1, NULL, OFF(box.hi[2]), "box", 0},
    {"plane.enabled", NULL, JS_KEY_BOOL, "-", "off", 0, 0, 0, 0, NULL, OFF(plane.enabled),
     "one plane wall (e.g. a floor), may move", 0},
    {"plane.px", NULL, JS_KEY_DOUBLE, "m", "0", -INF, INF, 1, 1, NULL, OFF(plane.point[0]),
     "a point of the plane at t = 0, x", 0},
    {"plane.py", NULL, JS_KEY_DOUBLE, "m", "0", -INF, INF, 1, 1, NULL, OFF(plane.point[1]), "y", 0},
    {"plane.pz", NULL, JS_KEY_DOUBLE, "m", "0", -INF, INF, 1, 1, NULL, OFF(plane.point[2]), "z", 0},
    {"plane.nx", NULL, JS_KEY_DOUBLE, "1", "0", -INF, INF, 1, 1, NULL, OFF(plane.normal[0]),
     "normal towards the grains (normalised), x", 0},
    {"plane.ny", NULL, JS_KEY_DOUBLE, "1", "0", -INF, INF, 1, 1, NULL, OFF(plane.normal[1]), "y", 0},
    {"plane.nz", NULL, JS_KEY_DOUBLE, "1", "1", -INF, INF, 1, 1, NULL, OFF(plane.normal[2]), "z", 0},
    {"plane.vx", NULL, JS_KEY_DOUBLE, "m/s", "0", -INF, INF, 1, 1, NULL, OFF(plane.velocity[0]),
     "plane velocity, x", 0},
    {"plane.vy", NULL, JS_KEY_DOUBLE, "m/s", "0", -INF, INF, 1, 1, NULL, OFF(plane.velocity[1]), "y", 0},
    {"plane.vz", NULL, JS_KEY_DOUBLE, "m/s", "0", -INF, INF, 1, 1, NULL, OFF(plane.velocity[2]), "z", 0},
    {"plane.t_off", NULL, JS_KEY_DOUBLE, "s", "inf", 0, INF, 0, 0, NULL, OFF(plane.t_off),
     "the plane is removed at this time", 0},
    {"tube.enabled", NULL, JS_KEY_BOOL, "-", "off", 0, 0, 0, 0, NULL, OFF(tube.enabled),
     "the tube: inner cylinder on the z axis", 0},
    {"tube.diameter", NULL, JS_KEY_DOUBLE, "m", "8e-3", 0, INF, 1, 1, NULL, OFF(tube.diameter),
     "inner diameter D_t", 0},
    {"tube.bottom_z", NULL, JS_KEY_DOUBLE, "m", "0", -INF, INF, 1, 1, NULL, OFF(tube.bottom_z),
     "height of the tube's lower end at t = 0", 0},
    {"tube.length", NULL, JS_KEY_DOUBLE, "m", "60e-3", 0, INF, 1, 1, NULL, OFF(tube.length),
     "tube length L_t", 0},
    {"tube.bottom", NULL, JS_KEY_BOOL, "-", "on", 0, 0, 0, 0, NULL, OFF(tube.bottom),
     "closed at the lower end by a plane", 0},
    {"tube.velocity_z", NULL, JS_KEY_DOUBLE, "m/s", "0", -INF, INF, 1, 1, NULL, OFF(tube.velocity_z),
     "tube velocity along z", 0},
    {"tube.t_off", NULL, JS_KEY_DOUBLE, "s", "inf", 0, INF, 0, 0, NULL, OFF(tube.t_off),
     "the tube is removed at this time", 0},
    {"ball.enabled", NULL, JS_KEY_BOOL, "-", "off", 0, 0, 0, 0, NULL, OFF(ball.enabled),
     "the meniscus ball: outer sphere surface on the axis", 0},
    {"ball.radius", NULL, JS_KEY_DOUBLE, "m", "3.9e-3", 0, INF, 1, 1, NULL, OFF(ball.radius),
     "ball radius R_m", 0},
    {"ball.center_z", NULL, JS_KEY_DOUBLE, "m", "20e-3", -INF, INF, 1, 1, NULL, OFF(ball.center_z),
     "height of the ball's centre at t = 0", 0},
    {"ball.velocity_z", NULL, JS_KEY_DOUBLE, "m/s", "0", -INF, INF, 1, 1, NULL, OFF(ball.velocity_z),
     "ball velocity along z", 0},
    {"ball.t_off", NULL, JS_KEY_DOUBLE, "s", "inf", 0, INF, 0, 0, NULL, OFF(ball.t_off),
     "the ball is removed at this time", 0},
    {"ball.friction", NULL, JS_KEY_MATERIAL, "1", "0", 0, INF, 0, 1, NULL, OFF(ball.friction),
     "grain-ball sliding friction; 0: a smooth ball, out of whose wedge with the tube a caught grain "
     "rolls; 'grain' = the grain's",
     JS_KEY_PER_POINT},
    {"ball.rolling_friction", NULL, JS_KEY_MATERIAL, "1", "0", 0, INF, 0, 1, NULL, OFF(ball.rolling_friction),
     "grain-ball rolling friction; 'grain' = the grain's", JS_KEY_PER_POINT},
    /* initial state */
    {"init.mode", NULL, JS_KEY_ENUM, "-", "lattice", 0, 0, 0, 0, "lattice|file|deposit|pour", OFF(init.mode),
     "lattice: n_grains on a jittered cubic lattice; file: CSV of grains; deposit: n_grains dropped one by "
     "one at random, each resting on those below (at rest from the start: a 2 ms settle; its jets differ, "
     "doc/time-to-result.md); pour: n_grains poured in from above at a steady rate (init.pour_*), as the "
     "paper fills its tube",
     0},
    {"init.n_grains", NULL, JS_KEY_INT, "1", "1000", 1, 1e8, 0, 0, NULL, OFF(init.n_grains),
     "grain count (lattice, deposit and pour modes)", 0},
    {"init.region", NULL, JS_KEY_ENUM, "-", "tube", 0, 0, 0, 0, "tube|box", OFF(init.region),
     "where the lattice is built, the grains deposited or poured, from the region's bottom up", 0},
    {"init.pour_rate", NULL, JS_KEY_DOUBLE, "1/s", "3e5", 0, INF, 1, 1, NULL, OFF(init.pour_rate),
     "pour: grains per second entering through the plane init.pour_height, at random points of the "
     "region's cross-section",
     0},
    {"init.pour_height", NULL, JS_KEY_DOUBLE, "m", "0", 0, INF, 0, 1, NULL, OFF(init.pour_height),
     "pour: height of the entry plane above the region's floor; 0 = the region's top", 0},
    {"init.pour_speed", NULL, JS_KEY_DOUBLE, "m/s", "1", 0, INF, 1, 1, NULL, OFF(init.pour_speed),
     "pour: downward speed of every grain as it crosses the entry plane", 0},
    {"init.spacing", NULL, JS_KEY_DOUBLE, "1", "1.1", 1, 100, 0, 0, NULL, OFF(init.spacing),
     "lattice spacing in largest grain diameters", 0},
    {"init.jitter", NULL, JS_KEY_DOUBLE, "1", "0.5", 0, 1, 0, 0, NULL, OFF(init.jitter),
     "random shift of each grain as a fraction of the lattice gap", 0},
    {"init.velocity_sigma", NULL, JS_KEY_DOUBLE, "m/s", "0", 0, INF, 0, 1, NULL, OFF(init.velocity_sigma),
     "standard deviation of random initial velocity components", 0},
    {"init.velocity_z", NULL, JS_KEY_DOUBLE, "m/s", "0", -INF, INF, 1, 1, NULL, OFF(init.velocity_z),
     "initial velocity along z added to every grain", 0},
    {"init.file", NULL, JS_KEY_STRING, "-", "", 0, 0, 0, 0, NULL, OFF(init.file),
     "CSV (file mode): x,y,z,vx,vy,vz[,wx,wy,wz[,radius]] per line, SI; relative to the scene", 0},
    {"init.history", NULL, JS_KEY_STRING, "-", "", 0, 0, 0, 0, NULL, OFF(init.history),
     "CSV (file mode): the pile's contact history, a,b,sx,sy,sz per contact (a, b: grains by their line in "
     "init.file, or b a wall's name; s: the tangential spring of a against b, m), as output.release_state "
     "writes release-history.csv; relative to the scene; \"\" = none",
     0},
    {"init.seed", NULL, JS_KEY_LONG, "1", "1", 0, 4294967295.0, 0, 0, NULL, OFF(init.seed),
     "seed of the random generator (GSL mt19937)", 0},
    /* numerics */
    {"numerics.dt_fraction", NULL, JS_KEY_DOUBLE, "1", "0.02", 0, 0.5, 1, 0, NULL, OFF(numerics.dt_fraction),
     "time step as a fraction of the shortest contact time t_c (a plain run, and the process's jet)",
     JS_KEY_JET_ONLY},
    {"numerics.preparation_dt_fraction", NULL, JS_KEY_DOUBLE, "1", "0.1", 0, 0.5, 1, 0, NULL,
     OFF(numerics.preparation_dt_fraction),
     "the process's time step in settle, press, hold and fall as a fraction of t_c, at most 2/3 of the step "
     "at "
     "which a dense pile's stiffest damped mode turns unstable (jetsim info: dt_preparation; doc/engine.md); "
     "0.02 with numerics.preparation_damping_velocity = predicted is 0.8.0's preparation",
     0},
    {"numerics.skin", NULL, JS_KEY_DOUBLE, "1", "0.15", 0.001, 5, 0, 0, NULL, OFF(numerics.skin),
     "neighbour-list skin in largest grain diameters", 0},
    {"numerics.sort_every", NULL, JS_KEY_INT, "1", "4", 0, 1e6, 0, 0, NULL, OFF(numerics.sort_every),
     "spatial re-sort of grains every this many list rebuilds (0 never)", 0},
    {"numerics.max_overlap", NULL, JS_KEY_DOUBLE, "1", "0.25", 0, 1, 1, 0, NULL, OFF(numerics.max_overlap),
     "guard: stop (exit 3) when an overlap exceeds this fraction of R", 0},
    {"numerics.energy_guard", NULL, JS_KEY_DOUBLE, "1", "0.5", 0, INF, 1, 1, NULL, OFF(numerics.energy_guard),
     "guard: stop (exit 3) when energy grows by more than this fraction of what is available", 0},
    {"numerics.damping_velocity", NULL, JS_KEY_ENUM, "-", "predicted", 0, 0, 0, 0, "predicted|half",
     OFF(numerics.damping_velocity),
     "velocity in damping and tangential slip: predicted full step v+dt*a, or half step (LIGGGHTS)",
     JS_KEY_JET_ONLY},
    {"numerics.preparation_damping_velocity", NULL, JS_KEY_ENUM, "-", "half", 0, 0, 0, 0, "predicted|half",
     OFF(numerics.preparation_damping_velocity),
     "numerics.damping_velocity in the process's settle, press, hold and fall: half (LIGGGHTS) stays stable "
     "at twice the step of predicted in a dense damped pile (doc/engine.md)",
     0},
    {"numerics.batch", NULL, JS_KEY_BOOL, "-", "on", 0, 0, 0, 0, NULL, OFF(numerics.batch),
     "evaluate the grain-grain contacts in batches with vector instructions where the law allows (equal "
     "grains, impact correction on, no force limit): the same results bit for bit, faster where most listed "
     "pairs touch; off: one at a time",
     JS_KEY_NO_RESULT},
    {"numerics.batch_min_share", NULL, JS_KEY_DOUBLE, "1", "0", 0, 1, 0, 0, NULL,
     OFF(numerics.batch_min_share),
     "with numerics.batch on, a step evaluates its contacts in batches only when the step before had at "
     "least this share of its listed pairs in touch, one at a time otherwise; 0: batches in every step "
     "(measured fastest on the half scene, doc/time-to-result.md). The same results bit for bit",
     JS_KEY_NO_RESULT},
    {"numerics.impact_correction", NULL, JS_KEY_BOOL, "-", "on", 0, 0, 0, 0, NULL,
     OFF(numerics.impact_correction),
     "give the dashpot its sub-step impulse when a contact begins or ends within a step (off: LIGGGHTS)", 0},
    {"numerics.preset", NULL, JS_KEY_ENUM, "-", "none", 0, 0, 0, 0, "none|fast|default|converged",
     OFF(numerics.preset),
     "accuracy against cost, from studies/accuracy.study (doc/accuracy.md): sets the time step, skin and "
     "preparation keys; keys given explicitly win",
     0},
    /* the paper's process */
    {"process.enabled", NULL, JS_KEY_BOOL, "-", "off", 0, 0, 0, 0, NULL, OFF(process.enabled),
     "run fill -> settle -> press -> hold -> fall -> release -> jet (run.time is then unused)", 0},
    {"process.start", NULL, JS_KEY_ENUM, "-", "fill", 0, 0, 0, 0, "fill|release", OFF(process.start),
     "fill: the whole process; release: the grains init.file gives (a pile another run wrote with "
     "output.release_state) are the pile at release, and the run is its jet alone (no ball; the contact "
     "history init.history gives, or none; -V0 as process.height says)",
     0},
    {"process.height", "H", JS_KEY_DOUBLE, "m", "20e-3", 0, INF, 0, 1, NULL, OFF(process.height),
     "free-fall height H; at release every grain gets -sqrt(2 g H) along z (0: pure unloading)",
     JS_KEY_JET_ONLY | JS_KEY_PER_POINT},
    {"process.cache_dir", NULL, JS_KEY_STRING, "-", "", 0, 0, 0, 0, NULL, OFF(process.cache_dir),
     "directory of prepared states (after hold) reused by runs with the same preparation keys",
     JS_KEY_JET_ONLY | JS_KEY_PER_POINT},
    {"settle.ke_per_grain", NULL, JS_KEY_DOUBLE, "m g D", "1e-3", 0, INF, 1, 1, NULL, OFF(process.settle_ke),
     "a settle ends when the kinetic energy per grain is below this x m g D", 0},
    {"settle.min_time", NULL, JS_KEY_DOUBLE, "s", "2e-3", 0, INF, 0, 1, NULL, OFF(process.settle_min_time),
     "shortest settle", 0},
    {"settle.stiffness_scale", NULL, JS_KEY_DOUBLE, "1", "1", 1, 1000, 0, 0, NULL,
     OFF(process.settle_stiffness_scale),
     "a pile the run fills itself settles with contacts this many times softer (k_n, k_t and cohesion; the "
     "same restitution, a step sqrt of it longer) until it first comes to rest, then with the scene's own "
     "until at rest again (doc/time-to-result.md prices it); 1: the scene's contacts throughout",
     0},
    {"settle.max_time", NULL, JS_KEY_DOUBLE, "s", "0.2", 0, INF, 1, 1, NULL, OFF(process.settle_max_time),
     "a settle still moving after this is an error (exit 3)", 0},
    {"settle.share_dir", NULL, JS_KEY_STRING, "-", "", 0, 0, 0, 0, NULL, OFF(process.share_dir),
     "directory of settled piles shared by runs that differ only in material, press, fall or jet keys: "
     "the pile is settled once with the scene file's material, and each run settles it again with its "
     "own (doc/time-to-result.md)",
     JS_KEY_PER_POINT},
    {"press.mode", NULL, JS_KEY_ENUM, "-", "overlap", 0, 0, 0, 0, "contact|depth|force|overlap",
     OFF(process.press_mode),
     "contact: press.beyond D past the first full contact (the ball touching grains at the wall); "
     "depth: ball bottom press.depth R_m + press.beyond D below the settled surface; "
     "force: ball load press.force pile weights; "
     "overlap: until the grain contacts' mean overlap is press.overlap D, which the hold then keeps",
     JS_KEY_PER_POINT},
    {"press.speed", NULL, JS_KEY_DOUBLE, "m/s", "0.05", 0, INF, 1, 1, NULL, OFF(process.press_speed),
     "speed of the ball coming down", JS_KEY_PER_POINT},
    {"press.speed_max", NULL, JS_KEY_DOUBLE, "m/s", "0.05", 0, INF, 1, 1, NULL, OFF(process.press_speed_max),
     "once the ball bears more than the pile's weight it comes down at press.speed x sqrt(load / pile "
     "weight), which keeps the inertial number of the grains it drives at that of the first full load, "
     "up to this speed (at most press.speed: a constant speed)",
     JS_KEY_PER_POINT},
    {"press.gap", NULL, JS_KEY_DOUBLE, "D", "0.05", 0, INF, 0, 1, NULL, OFF(process.press_gap),
     "ball bottom above the settled surface (and above every grain under it) when the press starts, in grain "
     "diameters: the ball comes down through free space until it touches",
     JS_KEY_PER_POINT},
    {"press.depth", NULL, JS_KEY_DOUBLE, "R_m", "1", 0, INF, 0, 1, NULL, OFF(process.press_depth),
     "depth mode: ball bottom below the settled surface in ball radii (1: the lower hemisphere)",
     JS_KEY_PER_POINT},
    {"press.beyond", NULL, JS_KEY_DOUBLE, "D", "0.25", -INF, INF, 1, 1, NULL, OFF(process.press_beyond),
     "contact and depth modes: grain diameters pressed further (stores a residual load)", JS_KEY_PER_POINT},
    {"press.force", NULL, JS_KEY_DOUBLE, "W", "2", 0, INF, 1, 1, NULL, OFF(process.press_force),
     "force mode: the ball load that ends the press, in pile weights", JS_KEY_PER_POINT},
    {"press.overlap", NULL, JS_KEY_DOUBLE, "D", "0.003", 0, 0.1, 1, 0, NULL, OFF(process.press_overlap),
     "overlap mode: the mean normal overlap of the grain-grain contacts the press stores, in grain "
     "diameters",
     JS_KEY_PER_POINT},
    {"press.tolerance", NULL, JS_KEY_DOUBLE, "1", "0.05", 0, 1, 1, 1, NULL, OFF(process.press_tolerance),
     "overlap mode: the hold moves the ball (at most press.speed) to keep the mean overlap within this "
     "fraction of press.overlap, and ends only there; the fall keeps it as well",
     JS_KEY_PER_POINT},
    {"press.overlap_limit", NULL, JS_KEY_DOUBLE, "D", "0.045", 0, 0.5, 1, 0, NULL,
     OFF(process.press_overlap_limit),
     "overlap mode: the press also ends when any contact (walls too) overlaps by this many of its grain's "
     "diameters: a grain caught in the ball-tube wedge; the hold then only follows the pile down to the "
     "overlap reached, never pushing while a contact is at the limit (press_end_reason = 2 in run.h5)",
     JS_KEY_PER_POINT},
    {"press.max_time", NULL, JS_KEY_DOUBLE, "s", "0.2", 0, INF, 1, 1, NULL, OFF(process.press_max_time),
     "a press not ended after this is an error (exit 3)", JS_KEY_PER_POINT},
    {"press.hold_max_time", NULL, JS_KEY_DOUBLE, "s", "0.05", 0, INF, 1, 0, NULL, OFF(process.hold_max_time),
     "overlap mode: a hold that has kept the overlap this long ends even if the pile still creeps under the "
     "ball (hold_end_reason = 2 in run.h5, with a warning); inf: only at rest",
     JS_KEY_PER_POINT},
    {"fall.mode", NULL, JS_KEY_ENUM, "-", "full", 0, 0, 0, 0, "full|short|skip", OFF(process.fall_mode),
     "free fall in the falling frame (no gravity) for sqrt(2H/g), a fraction of it, or not at all",
     JS_KEY_JET_ONLY | JS_KEY_PER_POINT},
    {"fall.fraction", NULL, JS_KEY_DOUBLE, "1", "0.1", 0, 1, 1, 0, NULL, OFF(process.fall_fraction),
     "short: this fraction of sqrt(2H/g)", JS_KEY_JET_ONLY | JS_KEY_PER_POINT},
    {"fall.end", NULL, JS_KEY_ENUM, "-", "rest", 0, 0, 0, 0, "rest|time", OFF(process.fall_end),
     "rest: the fall ends once the pile is at rest in the falling frame (kinetic energy per grain below "
     "settle.ke_per_grain, after settle.min_time); the rest of it would only let the stored compression "
     "creep; time: it lasts the whole of fall.mode's duration",
     JS_KEY_JET_ONLY | JS_KEY_PER_POINT},
    {"fall.max_time", NULL, JS_KEY_DOUBLE, "s", "10e-3", 0, INF, 1, 0, NULL, OFF(process.fall_max_time),
     "fall.end = rest: a fall still moving after this ends all the same (a pile that creeps under the "
     "servoed ball; fall_end_reason = 2 in run.h5, with a warning); inf: at rest or at its full duration",
     JS_KEY_JET_ONLY | JS_KEY_PER_POINT},
    {"jet.time", NULL, JS_KEY_DOUBLE, "s", "10e-3", 0, INF, 1, 1, NULL, OFF(process.jet_time),
     "how long the jet is followed after release", JS_KEY_JET_ONLY | JS_KEY_PER_POINT},
    {"jet.interval", NULL, JS_KEY_DOUBLE, "s", "2e-5", 0, INF, 1, 1, NULL, OFF(process.jet_interval),
     "time between jet samples (tip, L, V_jet, E_k)", JS_KEY_JET_ONLY | JS_KEY_PER_POINT},
    {"jet.window", NULL, JS_KEY_DOUBLE, "s", "10e-3", 0, INF, 1, 1, NULL, OFF(process.jet_window),
     "early stage: the early jet velocity is the maximum of V_jet for t <= window",
     JS_KEY_JET_ONLY | JS_KEY_PER_POINT},
    {"jet.snapshot_interval", NULL, JS_KEY_DOUBLE, "s", "0", 0, INF, 0, 1, NULL, OFF(process.jet_snapshots),
     "particle snapshots (snapshots/, run.xdmf) every this long after release, for pictures; 0 = none",
     JS_KEY_JET_ONLY | JS_KEY_PER_POINT},
    {"jet.eps", NULL, JS_KEY_DOUBLE, "D", "1.5", 0, INF, 1, 1, NULL, OFF(process.dbscan_eps),
     "DBSCAN neighbourhood radius, in grain diameters", JS_KEY_JET_ONLY | JS_KEY_PER_POINT},
    {"jet.min_pts", NULL, JS_KEY_INT, "1", "5", 1, 1000, 0, 0, NULL, OFF(process.dbscan_min_pts),
     "DBSCAN core-point threshold (neighbours within eps, the grain included)",
     JS_KEY_JET_ONLY | JS_KEY_PER_POINT},
    {"jet.clear", NULL, JS_KEY_DOUBLE, "D", "3", 0, INF, 0, 1, NULL, OFF(process.jet_clear),
     "the early maximum counts a sample only when its tip stands this far above the surface at release "
     "(a tip that has hardly moved gives L/t of noise); never reached in jet.window: no jet formed",
     JS_KEY_JET_ONLY | JS_KEY_PER_POINT},
    {"jet.min_grains", NULL, JS_KEY_INT, "1", "10", 1, 1e6, 0, 0, NULL, OFF(process.jet_min_grains),
     "... and only when the jet cluster holds at least this many grains above that surface (not one grain's "
     "jump)",
     JS_KEY_JET_ONLY | JS_KEY_PER_POINT},
    {"jet.axis_radius", NULL, JS_KEY_DOUBLE, "R_t", "0.3", 0, 1, 1, 0, NULL, OFF(process.axis_radius),
     "the tip is searched within this fraction of the tube radius of the axis",
     JS_KEY_JET_ONLY | JS_KEY_PER_POINT},
    /* output */
    {"output.series_interval", NULL, JS_KEY_DOUBLE, "s", "1e-5", 0, INF, 1, 1, NULL,
     OFF(output.series_interval), "time between time-series samples", JS_KEY_NO_RESULT | JS_KEY_PER_POINT},
    {"output.snapshot_interval", NULL, JS_KEY_DOUBLE, "s", "0", 0, INF, 0, 1, NULL,
     OFF(output.snapshot_interval), "time between particle snapshots; 0 = none",
     JS_KEY_NO_RESULT | JS_KEY_PER_POINT},
    {"output.checkpoint_interval", NULL, JS_KEY_DOUBLE, "s", "0", 0, INF, 0, 1, NULL,
     OFF(output.checkpoint_interval), "simulated time between checkpoints; 0 = off",
     JS_KEY_NO_RESULT | JS_KEY_PER_POINT},
    {"output.checkpoint_wall", NULL, JS_KEY_DOUBLE, "s", "300", 0, INF, 0, 1, NULL,
     OFF(output.checkpoint_wall), "wall-clock time between checkpoints; 0 = off",
     JS_KEY_NO_RESULT | JS_KEY_PER_POINT},
    {"output.release_state", NULL, JS_KEY_BOOL, "-", "off", 0, 0, 0, 0, NULL, OFF(output.release_state),
     "write the pile at release (before -V0, the ball taken out) as release.csv (init.file format) and "
     "release.data (LAMMPS/LIGGGHTS read_data), and its contact history as release-history.csv (init.history "
     "format), in the output directory",
     JS_KEY_NO_RESULT | JS_KEY_PER_POINT},
    {"output.stage_piles", NULL, JS_KEY_BOOL, "-", "off", 0, 0, 0, 0, NULL, OFF(output.stage_piles),
     "write the pile at the end of each stage of the preparation as output.release_state does at the "
     "release: settle.csv, settle.data, settle-history.csv, and so for press, hold and fall",
     JS_KEY_NO_RESULT | JS_KEY_PER_POINT},
    {"output.keep_checkpoints", NULL, JS_KEY_INT, "1", "2", 1, 1000, 0, 0, NULL, OFF(output.keep_checkpoints),
     "how many of the newest checkpoints are kept", JS_KEY_NO_RESULT | JS_KEY_PER_POINT},
    {"output.log_steps", NULL, JS_KEY_INT, "steps", "1000", 0, 1e9, 0, 0, NULL, OFF(output.log_steps),
     "steps between two rows of DIR/thermo.log (step, time, stage, kinetic energy, contacts, largest "
     "overlap, "
     "ball load); 0 = no such log",
     JS_KEY_NO_RESULT | JS_KEY_PER_POINT},
};

const js_key *js_keys(size_t *n_keys) {
  *n_keys = sizeof KEYS / sizeof KEYS[0];
  return KEYS;
}

const js_key *js_key_find(const char *name) {
  for (size_t i = 0; i < sizeof KEYS / sizeof KEYS[0]; i++) {
    if (strcmp(KEYS[i].name, name) == 0) return &KEYS[i];
    if (KEYS[i].alias && strcmp(KEYS[i].alias, name) == 0) return &KEYS[i];
  }
  return NULL;
}
