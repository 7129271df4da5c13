#pragma once
/* Test helpers: configurations built in code, two-body impacts measured with sub-step
 * interpolation, running the jetsim binary as a child process. */

#include <stdbool.h>
#include <stddef.h>

#include "config.h"
#include "sim.h"

/* Defaults with no gravity, no walls, no friction or rolling: a clean two-body setting. */
void th_config_bare(js_config *cfg);

/* The grains init.* makes for the scene with the given --set overrides (the test fails if the
 * scene or the fill does); cfg_out gets the scene's configuration. */
js_particles th_fill(const char *scene, const char *const *sets, int n_sets, js_config *cfg_out);

/* Creates a sim with the given grains (pos, vel, omega per grain; omega may be NULL). */
void th_sim_with(js_sim *sim, const js_config *cfg, int n, const double (*x)[3], const double (*v)[3],
                 const double (*w)[3]);

/* Overlap and normal relative velocity of the contact an impact test watches. */
typedef void (*th_probe)(const js_sim *sim, double *overlap, double *v_normal);

typedef struct {
  double v_in, v_out; /* normal relative speed before and after the contact */
  double duration;    /* s, between the interpolated zero crossings of the overlap */
  long steps;
} th_impact;

/* Steps until the contact has begun and ended (fails the test after max_steps). */
th_impact th_run_impact(js_sim *sim, th_probe probe, long max_steps);

/* Runs argv (argv[0] a path) and returns its exit status; its stdout and stderr go to
 * err_out (may be NULL) up to len bytes. */
int th_spawn(char *const argv[], char *err_out, int len);

/* A root attribute of DIR/run.h5 (fails the test when it is missing). */
double th_run_attr(const char *dir, const char *name);

/* Path of the jetsim binary under test (env JETSIM, default bin/jetsim). */
const char *th_jetsim(void);

/* Path of another binary beside it (jetsweep, jetplot), written into buf. */
const char *th_bin(const char *name, char *buf, size_t len);

/* Writes text to a fresh file in a temporary directory; returns its path (static buffer
 * per call site is not needed: the caller gives buf). */
const char *th_write_file(char *buf, int len, const char *name, const char *text);

/* Reads the text file path into buf (at most len - 1 bytes, then a NUL); fails the test when the
 * file cannot be opened. Returns buf. */
char *th_read_text(const char *path, char *buf, size_t len);

/* The seeds a test repeats itself for: the comma-separated list in the environment variable var
 * (each a positive integer; "1" when var is unset), into seeds (at most max; fails the test on a
 * bad list). Returns how many. */
int th_seeds(const char *var, long *seeds, int max);

/* Enables floating-point traps for invalid operations, division by zero and overflow. */
void th_fp_traps(void);
