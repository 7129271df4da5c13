/* The poured fill in jetsim and in Debian's liggghts (LIGGGHTS 3.8): the same stream settles
 * into the same pile (doc/validation.md, "The poured pile").
 * 1. jetsim makes the quick scene's stream (init.mode = pour, engine/pour.c) and writes it as
 *    init.file CSV and as a LIGGGHTS data file: the same positions and velocities, no contact yet.
 * 2. Both codes let it fall into the tube for 50 ms: the paper's laws, jetsim in LIGGGHTS'
 *    integration scheme, the tube and its bottom as primitive walls, the same time step.
 * 3. Both piles are measured the same way: the surface on the axis (the top of the highest grain
 *    within jet.axis_radius of it) and the packing fraction of the slab from 2 D above the floor
 *    to 2 D below that surface (engine/process.c's definitions).
 * Bounds: the packing fractions within 0.01 and the surfaces within one grain diameter. A pile is
 *    chaotic: one stream settled by two jetsim runs that differ only in the grains' storage order
 *    (a process run and a run from its file) ended at 0.5822 and 0.5778; a settled lattice of the
 *    same grains stands at 0.549 against the stream's 0.58, so the bound tells a pour from a
 *    lattice. */

#include <criterion/criterion.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "derive.h"
#include "export.h"
#include "h5io.h"
#include "helpers.h"
#include "init.h"
#include "liggghts_deck.h"
#include "scene.h"

static const char *SCENE = "studies/scenes/quick.scene";
static const double POUR_TIME = 50e-3; /* s: the last grain lands after about 21 ms */

typedef struct {
  double surface, packing, ke_per_grain; /* m; 1; in m g D */
} pile;

/* engine/process.c's measures of a pile of n grains at x with radii r. */
static pile measure(const js_config *cfg, const double (*x)[3], const double *r, const double (*v)[3],
                    int n) {
  const double D = cfg->grain.diameter, rt = 0.5 * cfg->tube.diameter, axis = cfg->process.axis_radius * rt;
  double top = -HUGE_VAL, ke = 0, mass = 0;
  for (int i = 0; i < n; i++) {
    if (x[i][0] * x[i][0] + x[i][1] * x[i][1] <= axis * axis) top = fmax(top, x[i][2]);
    const double m = cfg->grain.density * 4.0 / 3.0 * M_PI * r[i] * r[i] * r[i];
    ke += 0.5 * m * (v[i][0] * v[i][0] + v[i][1] * v[i][1] + v[i][2] * v[i][2]), mass += m;
  }
  pile p = {.surface = top + 0.5 * D};
  const double lo = cfg->tube.bottom_z + 2 * D, hi = p.surface - 2 * D;
  double volume = 0;
  for (int i = 0; i < n; i++)
    if (x[i][2] >= lo && x[i][2] < hi) volume += 4.0 / 3.0 * M_PI * r[i] * r[i] * r[i];
  p.packing = volume / (M_PI * rt * rt * (hi - lo));
  p.ke_per_grain = ke / n / (mass / n * cfg->gravity * D);
  return p;
}

static double *read_rows(hid_t f, const char *name, int n, int cols) {
  double *v = malloc(sizeof(double) * (size_t)n * (size_t)cols);
  js_error err = {0};
  cr_assert_not_null(v);
  cr_assert_eq(js_h5_read_doubles(f, name, v, n, cols, &err), JS_OK, "%s", err.msg);
  return v;
}

static pile jetsim_pile(const char *dir, const js_config *cfg, int n) {
  char path[1200];
  snprintf(path, sizeof path, "%s/run.h5", dir);
  js_error err = {0};
  hid_t f = js_h5_open(path, &err);
  cr_assert(f >= 0, "%s", err.msg);
  double *x = read_rows(f, "final/position", n, 3), *v = read_rows(f, "final/velocity", n, 3),
         *r = read_rows(f, "final/radius", n, 1);
  H5Fclose(f);
  pile p = measure(cfg, (const double(*)[3])x, r, (const double(*)[3])v, n);
  free(x), free(v), free(r);
  return p;
}

/* The last frame of a LIGGGHTS dump of "id x y z vx vy vz radius". */
static pile liggghts_pile(const char *dump, const js_config *cfg, int n) {
  FILE *f = fopen(dump, "r");
  cr_assert_not_null(f, "%s: no LIGGGHTS output", dump);
  double(*x)[3] = malloc(sizeof *x * (size_t)n), (*v)[3] = malloc(sizeof *v * (size_t)n);
  double *r = malloc(sizeof *r * (size_t)n);
  cr_assert(x && v && r);
  char line[1024];
  int frames = 0;
  while (fgets(line, sizeof line, f)) {
    if (strncmp(line, "ITEM: ATOMS", 11)) continue;
    for (int i = 0; i < n; i++) {
      int id;
      cr_assert_eq(fscanf(f, "%d %lf %lf %lf %lf %lf %lf %lf", &id, &x[i][0], &x[i][1], &x[i][2], &v[i][0],
                          &v[i][1], &v[i][2], &r[i]),
                   8, "%s: a short frame", dump);
    }
    frames++;
  }
  fclose(f);
  cr_assert_eq(frames, 2, "%s: %d frames, not the start and the end", dump, frames);
  pile p = measure(cfg, (const double(*)[3])x, r, (const double(*)[3])v, n);
  free(x), free(v), free(r);
  return p;
}

Test(pour, the_same_stream_settles_into_the_same_pile_in_jetsim_and_liggghts, .timeout = 1200) {
  char dir[] = "/tmp/jetsim-pour-XXXXXX";
  cr_assert_not_null(mkdtemp(dir));
  char csv[1100], data[1100], deck[1100], dump[1100], log[1100], out[1100], file[1200], run_time[64];
  snprintf(csv, sizeof csv, "%s/stream.csv", dir), snprintf(data, sizeof data, "%s/stream.data", dir);
  snprintf(deck, sizeof deck, "%s/pour.liggghts", dir), snprintf(dump, sizeof dump, "%s/pour.dump", dir);
  snprintf(log, sizeof log, "%s/liggghts.log", dir), snprintf(out, sizeof out, "%s/jetsim", dir);
  /* 1. the stream */
  static const char *const POUR[] = {"init.mode=pour", "init.pour_rate=7.5e4", "init.pour_height=6e-3"};
  js_scene scene;
  js_error err = {0};
  cr_assert_eq(js_scene_open(&scene, SCENE, POUR, 3, &err), JS_OK, "%s", err.msg);
  const js_config *cfg = &scene.cfg;
  js_particles p;
  cr_assert_eq(js_particles_alloc(&p, cfg->init.n_grains, &err), JS_OK);
  cr_assert_eq(js_init_fill(cfg, &p, &err), JS_OK, "%s", err.msg);
  double lo[3], hi[3];
  js_export_tube_box(&p, cfg, lo, hi);
  cr_assert_eq(js_export_csv(csv, &p, "the quick scene's stream", &err), JS_OK, "%s", err.msg);
  cr_assert_eq(js_export_lammps_data(data, &p, cfg->grain.density, lo, hi, "stream", &err), JS_OK, "%s",
               err.msg);
  const int n = p.n;
  js_particles_free(&p);
  js_derived d;
  cr_assert_eq(js_derive(cfg, &d, &err), JS_OK, "%s", err.msg);
  const long steps = (long)ceil(POUR_TIME / d.dt - 1e-9);
  /* 2. jetsim: the stream from the file, no process, no ball, LIGGGHTS' scheme */
  snprintf(file, sizeof file, "init.file=%s", csv);
  snprintf(run_time, sizeof run_time, "run.time=%.17g", POUR_TIME);
  char *argv[32] = {(char *)th_jetsim(),
                    "run",
                    (char *)SCENE,
                    "--out",
                    out,
                    "--quiet",
                    "--set",
                    "process.enabled=off",
                    "--set",
                    "ball.enabled=off",
                    "--set",
                    "init.mode=file",
                    "--set",
                    file,
                    "--set",
                    run_time};
  char *scheme[] = {TH_LIGGGHTS_SCHEME};
  int n_args = 16;
  for (int k = 0; k < TH_LIGGGHTS_SCHEME_N; k++) argv[n_args++] = "--set", argv[n_args++] = scheme[k];
  argv[n_args] = NULL;
  char msg[8192];
  cr_assert_eq(th_spawn(argv, msg, sizeof msg), 0, "jetsim failed: %s", msg);
  /* 2. LIGGGHTS: the same grains, time step and laws; a frame at the start and at the end */
  FILE *f = fopen(deck, "w");
  cr_assert_not_null(f);
  th_liggghts_preamble(f, data, cfg, d.dt, cfg->numerics.skin * 2 * d.r_max);
  th_liggghts_dump_and_run(f, dump, steps, steps);
  cr_assert_eq(fclose(f), 0);
  char *largv[] = {"/usr/bin/liggghts", "-in", deck, "-log", log, "-screen", "none", NULL};
  cr_assert_eq(th_spawn(largv, msg, sizeof msg), 0, "liggghts failed (%s): %s", log, msg);
  /* 3. the two piles */
  pile a = jetsim_pile(out, cfg, n), b = liggghts_pile(dump, cfg, n);
  const double D = cfg->grain.diameter;
  printf("pour: after %.0f ms, jetsim / LIGGGHTS: surface %.3f / %.3f mm, packing fraction %.4f / %.4f, "
         "kinetic energy %.2g / %.2g m g D per grain\n",
         1e3 * POUR_TIME, 1e3 * a.surface, 1e3 * b.surface, a.packing, b.packing, a.ke_per_grain,
         b.ke_per_grain);
  cr_expect(fabs(a.packing - b.packing) < 0.01, "packing fraction: jetsim %.4f, LIGGGHTS %.4f", a.packing,
            b.packing);
  cr_expect(fabs(a.surface - b.surface) < D, "surface: jetsim %.3f mm, LIGGGHTS %.3f mm", 1e3 * a.surface,
            1e3 * b.surface);
  js_scene_free(&scene);
}
