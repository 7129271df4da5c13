/* The paper's process (engine/process.c), run through `jetsim run` on a small scene:
 * - every stage's end condition, read back from run.h5;
 * - the release: ball gone, -V_0 = -sqrt(2 g H) along z given exactly once, gravity back;
 * - a run killed in each stage and resumed ends bit for bit as the uninterrupted run;
 * - a prepared state from process.cache_dir gives the same result as preparing again;
 * - the quick scene forms a jet (V_jet > 0, a cluster above the initial surface). */

#include <criterion/criterion.h>
#include <math.h>
#include <signal.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include "checkpoint.h"
#include "h5io.h"
#include "helpers.h"
#include "press.h"
#include "process.h"
#include "result_table.h"
#include "scene.h"
#include "stage_eta.h"

static const char *SCENE = "studies/scenes/test-process.scene";

/* A whole column of a run.h5 dataset (1-D or n x 3), malloc'd. */
static double *column(const char *dir, const char *name, long *n, int cols) {
  char path[1024];
  snprintf(path, sizeof path, "%s/run.h5", dir);
  js_error err = {0};
  hid_t f = js_h5_open(path, &err);
  cr_assert(f >= 0);
  *n = js_h5_rows(f, name);
  cr_assert(*n > 0, "%s: no %s", path, name);
  double *v = malloc((size_t)*n * cols * sizeof(double));
  cr_assert_eq(js_h5_read_doubles(f, name, v, *n, cols, &err), JS_OK, "%s", err.msg);
  H5Fclose(f);
  return v;
}

static void run(const char *dir, const char *set1, const char *set2, char *msg, int len) {
  char *argv[12] = {(char *)th_jetsim(), "run", (char *)SCENE, "--out", (char *)dir, "--quiet"};
  int k = 6;
  if (set1) argv[k++] = "--set", argv[k++] = (char *)set1;
  if (set2) argv[k++] = "--set", argv[k++] = (char *)set2;
  argv[k] = NULL;
  cr_assert_eq(th_spawn(argv, msg, len), 0, "jetsim failed: %s", msg);
}

static char *fresh_dir(char *buf) {
  strcpy(buf, "/tmp/jetsim-proc-XXXXXX");
  cr_assert_not_null(mkdtemp(buf));
  return buf;
}

TestSuite(process, .timeout = 600);

/* The progress lines' estimates: a quantity moving at a steady rate, or decaying or growing
 * exponentially, is extrapolated to its target exactly; one that moves away has no estimate; a
 * new stage forgets the last one's rate; an earlier run's stage steps are read from its run.h5. */
Test(process, the_stage_eta_extrapolates_each_kind_of_end_criterion) {
  js_stage_eta e;
  js_stage_eta_init(&e);
  cr_expect(isnan(js_stage_eta_linear(&e, 1, 0.0, 0.0, 1.0)), "no rate at the first line");
  cr_expect_float_eq(js_stage_eta_linear(&e, 1, 1.0, 0.25, 1.0), 3.0, 1e-12);
  cr_expect(isnan(js_stage_eta_linear(&e, 2, 2.0, 0.5, 1.0)), "another stage: no rate yet");
  js_stage_eta_init(&e);
  js_stage_eta_exponential(&e, 0, 0.0, 1.0, 1e-3); /* a decay by e every 0.5 s */
  cr_expect_float_eq(js_stage_eta_exponential(&e, 0, 0.5, exp(-1.0), 1e-3), 0.5 * (log(1e3) - 1.0), 1e-12);
  cr_expect(isnan(js_stage_eta_exponential(&e, 0, 1.0, 1.0, 1e-3)), "rising: no estimate");
  js_stage_eta_init(&e);
  js_stage_eta_exponential(&e, 1, 0.0, 1e-5, 3e-3); /* growth by e every 0.1 s */
  cr_expect_float_eq(js_stage_eta_exponential(&e, 1, 0.1, 1e-5 * exp(1.0), 3e-3), 0.1 * (log(300.0) - 1.0),
                     1e-12);
  char dir[64], path[1100], msg[8192];
  run(fresh_dir(dir), NULL, NULL, msg, sizeof msg);
  snprintf(path, sizeof path, "%s/run.h5", dir);
  const char *names[JS_STAGE_DONE];
  for (int k = 0; k < JS_STAGE_DONE; k++) names[k] = js_stage_name((js_stage)k);
  js_error err = {0};
  cr_assert_eq(js_stage_eta_read(&e, path, names, JS_STAGE_DONE, &err), JS_OK, "%s", err.msg);
  hid_t f = js_h5_open(path, &err);
  for (int k = 0; k < JS_STAGE_DONE; k++) {
    char name[64];
    double v = -1;
    snprintf(name, sizeof name, "cost_%s_steps", names[k]);
    cr_assert_eq(js_h5_get_attr_double(f, name, &v, &err), JS_OK, "%s", err.msg);
    cr_expect_eq(e.expect_steps[k], v, "%s", name);
  }
  H5Fclose(f);
  /* a file that is not a run.h5 is bad input, named */
  js_h5_quiet();
  snprintf(path, sizeof path, "%s/thermo.log", dir);
  cr_expect_eq(js_stage_eta_read(&e, path, names, JS_STAGE_DONE, &err), JS_ERR_INPUT);
  cr_expect(strstr(err.msg, "--eta-from") && strstr(err.msg, path), "%s", err.msg);
}

Test(process, stage_end_conditions) {
  char dir[64], msg[8192];
  run(fresh_dir(dir), "press.mode=contact", "fall.end=time", msg, sizeof msg);
  js_scene scene;
  js_error err = {0};
  const char *contact[] = {"press.mode=contact", "fall.end=time"};
  cr_assert_eq(js_scene_open(&scene, SCENE, contact, 2, &err), JS_OK, "%s", err.msg);
  const js_process_config *pc = &scene.cfg.process;
  /* the step of the stages before the release, and the jet's */
  double D = scene.cfg.grain.diameter, dt = th_run_attr(dir, "dt_preparation"),
         dt_jet = th_run_attr(dir, "dt");
  /* settle and hold: at rest (kinetic energy per grain below the threshold), not before min_time */
  cr_expect(th_run_attr(dir, "settle_end_ke") < pc->settle_ke &&
            th_run_attr(dir, "settle_end_t") >= pc->settle_min_time);
  cr_expect(th_run_attr(dir, "hold_end_ke") < pc->settle_ke);
  cr_expect(th_run_attr(dir, "hold_end_t") - th_run_attr(dir, "press_end_t") >= pc->settle_min_time - dt);
  /* press (contact mode): ended press.beyond D below the first full contact, within one step of travel */
  double travel = pc->press_speed * dt;
  double want = th_run_attr(dir, "press_full_contact_z") - pc->press_beyond * D;
  cr_expect(fabs(th_run_attr(dir, "press_end_z") - want) <= travel * 1.001,
            "press ended at %.9g, expected %.9g", th_run_attr(dir, "press_end_z"), want);
  cr_expect(th_run_attr(dir, "press_end_load") > 0, "the ball must carry a load at the end of the press");
  /* fall: fall.fraction of sqrt(2H/g), within a step */
  double fall = pc->fall_fraction * sqrt(2 * pc->height / scene.cfg.gravity);
  cr_expect(fabs(th_run_attr(dir, "release_time") - th_run_attr(dir, "hold_end_t") - fall) <= dt,
            "fall lasted %.6g s, expected %.6g s",
            th_run_attr(dir, "release_time") - th_run_attr(dir, "hold_end_t"), fall);
  cr_expect_eq(th_run_attr(dir, "fall_end_reason"), 3, "fall.end = time: its full duration");
  /* jet: jet.time after release */
  cr_expect(fabs(th_run_attr(dir, "t_end") - th_run_attr(dir, "release_time") - pc->jet_time) <= dt_jet);
  js_scene_free(&scene);
}

/* fall.end = rest (the default): the fall ends once the pile is at rest in the falling frame,
 * by the settle's measure, before its full duration; and run.h5 holds what each stage cost,
 * adding up to the run. */
Test(process, fall_ends_at_rest_and_every_stage_reports_its_cost) {
  char dir[64], msg[8192];
  run(fresh_dir(dir), NULL, NULL, msg, sizeof msg);
  js_scene scene;
  js_error err = {0};
  cr_assert_eq(js_scene_open(&scene, SCENE, NULL, 0, &err), JS_OK, "%s", err.msg);
  const js_process_config *pc = &scene.cfg.process;
  double dt = th_run_attr(dir, "dt_preparation"), /* the preparation's step, no shorter than the jet's */
      fall = th_run_attr(dir, "release_time") - th_run_attr(dir, "hold_end_t");
  double full = pc->fall_fraction * sqrt(2 * pc->height / scene.cfg.gravity);
  cr_expect(fall >= pc->settle_min_time - dt && fall < full - dt,
            "fall lasted %.6g s (at rest from %g s, full %g s)", fall, pc->settle_min_time, full);
  cr_expect(th_run_attr(dir, "fall_end_ke") < pc->settle_ke, "the fall ends at rest: %g",
            th_run_attr(dir, "fall_end_ke"));
  cr_expect_eq(th_run_attr(dir, "fall_end_reason"), 1, "ended at rest");
  /* each stage's simulated time and steps, as its end times say; together the whole run */
  const char *stage[] = {"settle", "press", "hold", "fall", "jet"};
  double ends[] = {th_run_attr(dir, "settle_end_t"), th_run_attr(dir, "press_end_t"),
                   th_run_attr(dir, "hold_end_t"), th_run_attr(dir, "release_time"),
                   th_run_attr(dir, "t_end")};
  double steps = 0, wall = th_run_attr(dir, "cost_fill_wall_s"), begin = 0;
  cr_expect(wall > 0, "the fill took %g s", wall);
  for (int k = 0; k < 5; k++) {
    char name[64];
    snprintf(name, sizeof name, "cost_%s_time", stage[k]);
    cr_expect(fabs(th_run_attr(dir, name) - (ends[k] - begin)) <= 0.5 * dt, "%s: %g s, ends say %g s", name,
              th_run_attr(dir, name), ends[k] - begin);
    snprintf(name, sizeof name, "cost_%s_steps", stage[k]);
    steps += th_run_attr(dir, name);
    snprintf(name, sizeof name, "cost_%s_wall_s", stage[k]);
    cr_expect(th_run_attr(dir, name) >= 0, "%s = %g", name, th_run_attr(dir, name));
    wall += th_run_attr(dir, name), begin = ends[k];
  }
  cr_expect_eq(steps, th_run_attr(dir, "steps"), "stage steps add up to %g, the run took %g", steps,
               th_run_attr(dir, "steps"));
  cr_expect(wall > 0 && wall <= th_run_attr(dir, "wall_seconds"), "stage wall %g s, run %g s", wall,
            th_run_attr(dir, "wall_seconds"));
  js_scene_free(&scene);
}

/* The overlap press stores a set compression, and the hold keeps it: with the ball fixed the pile
 * creeps away from it and the stored load can relax to a fraction of a pile weight (doc/process.md,
 * "The press"). Every process run reports its compression at press end and at release. */
Test(process, overlap_press_stores_and_keeps_the_set_compression) {
  char dir[64], msg[8192];
  /* seed 1. With the smooth ball every one of seeds 1-10 reaches the target; with the grain's
   * friction on the ball 7 of them catch a grain against the wall and end at press.overlap_limit,
   * a path with its own test below (doc/press-and-jet.md). */
  run(fresh_dir(dir), "init.seed=1", "press.overlap=0.003", msg, sizeof msg);
  cr_assert_eq(th_run_attr(dir, "press_end_reason"), 1, "this pile's press must reach its target");
  double at_press = th_run_attr(dir, "press_end_overlap_mean"),
         at_release = th_run_attr(dir, "release_overlap_mean");
  /* the press ends at the first check (every 10 steps) past the target */
  cr_expect(at_press >= 0.003 && at_press < 0.003 * 1.05, "press ended at a mean overlap of %.5g D",
            at_press);
  cr_expect(fabs(at_release / 0.003 - 1) <= 0.05 + 1e-9,
            "release at a mean overlap of %.5g D (0.003 +- 5 %%)", at_release);
  cr_expect(th_run_attr(dir, "release_overlap_max") >= at_release &&
            th_run_attr(dir, "release_elastic_per_grain") > 0);
  cr_expect(th_run_attr(dir, "release_ball_load") > 1, "the ball must hold more than the pile's weight: %g W",
            th_run_attr(dir, "release_ball_load"));
  cr_expect(th_run_attr(dir, "hold_end_ke") < 1e-3, "the hold ends at rest");
  cr_expect_eq(th_run_attr(dir, "hold_end_reason"), 1, "and says so");
}

/* A hold whose pile has not come to rest by press.hold_max_time ends there, the overlap kept, and
 * says so (hold_end_reason = 2): at e = 0.1 a pile under the smooth ball creeps for good. Here a
 * hold_max_time of 1 ms, the scene's settle.min_time, ends a hold that takes 4-14 ms to rest (seeds 1-10). */
Test(process, a_hold_still_creeping_ends_at_its_time_with_the_overlap_kept) {
  const char *sanitized = getenv("JETSIM_SANITIZED");
  if (sanitized && *sanitized) cr_skip_test("a whole run: the hold's logic is not what the sanitizers check");
  char dir[64], msg[8192];
  run(fresh_dir(dir), "init.seed=1", "press.hold_max_time=1e-3", msg, sizeof msg);
  double dt = th_run_attr(dir, "dt_preparation"), hold = th_run_attr(dir, "cost_hold_time");
  cr_expect_eq(th_run_attr(dir, "hold_end_reason"), 2);
  cr_expect(hold >= 1e-3 && hold <= 1e-3 + 11 * dt, "the hold lasted %.6g s", hold);
  cr_expect(th_run_attr(dir, "hold_end_ke") >= 1e-3, "the pile was still moving: %g m g D",
            th_run_attr(dir, "hold_end_ke"));
  cr_expect(fabs(th_run_attr(dir, "release_overlap_mean") / 0.003 - 1) <= 0.05 + 1e-9, "kept %.5g D",
            th_run_attr(dir, "release_overlap_mean"));
}

/* A fall still moving at fall.max_time ends there (a pile creeping under the servoed ball would
 * otherwise fall for the whole sqrt(2H/g)); the servo has kept the overlap up to then. Here the
 * time is below settle.min_time, so that the pile cannot be found at rest first. */
Test(process, a_fall_still_moving_ends_at_its_max_time_with_the_overlap_kept) {
  const char *sanitized = getenv("JETSIM_SANITIZED");
  if (sanitized && *sanitized) cr_skip_test("a whole run: the fall's logic is not what the sanitizers check");
  char dir[64], msg[8192];
  run(fresh_dir(dir), "fall.max_time=0.4e-3", NULL, msg, sizeof msg);
  double dt = th_run_attr(dir, "dt_preparation"), fall = th_run_attr(dir, "cost_fall_time");
  cr_expect_eq(th_run_attr(dir, "fall_end_reason"), 2);
  cr_expect(fabs(fall - 0.4e-3) <= dt, "the fall lasted %.6g s", fall);
  cr_expect(fabs(th_run_attr(dir, "release_overlap_mean") / 0.003 - 1) <= 0.05 + 1e-9, "kept %.5g D",
            th_run_attr(dir, "release_overlap_mean"));
}

Test(process, force_mode_ends_at_the_set_load) {
  char dir[64], msg[8192];
  run(fresh_dir(dir), "press.mode=force", "press.force=50", msg, sizeof msg);
  double load = th_run_attr(dir, "press_end_load"), w = th_run_attr(dir, "pile_weight");
  cr_expect(load >= 50 * w, "load %.4g N, 50 W = %.4g N", load, 50 * w);
}

/* A fill that cannot be made (more grains than the tube holds) stops the process before its
 * first step: exit 2, naming init, and no run.h5. */
Test(process, a_fill_that_does_not_fit_exits_2) {
  char dir[64], msg[8192], path[128];
  char *argv[] = {
      (char *)th_jetsim(), "run",   (char *)SCENE,      "--out", fresh_dir(dir), "--quiet", "--set",
      "init.mode=deposit", "--set", "tube.length=1e-3", NULL};
  cr_expect_eq(th_spawn(argv, msg, sizeof msg), 2, "exit status: %s", msg);
  cr_expect(strstr(msg, "do not fit") != NULL, "the error says why: %s", msg);
  snprintf(path, sizeof path, "%s/run.h5", dir);
  cr_expect(access(path, F_OK) != 0, "no run.h5 after a failed fill");
}

/* The ball starts clear of every grain under it, not only of the top on the axis: a grain near
 * the wall standing higher than the surface on the axis (as a narrow tube's rough surface has)
 * must not start inside the ball. */
Test(process, the_ball_starts_clear_of_every_grain_under_it) {
  js_particles p;
  js_error err = {0};
  cr_assert_eq(js_particles_alloc(&p, 3, &err), JS_OK);
  const double r = 1e-4, R = 0.75e-3, clear = 0.5 * 2 * r;
  js_particles_add(&p, (double[3]){0, 0, 1e-3}, r, 2500);         /* the top on the axis */
  js_particles_add(&p, (double[3]){0.65e-3, 0, 1.5e-3}, r, 2500); /* higher, near the wall */
  js_particles_add(&p, (double[3]){3e-3, 0, 5e-3}, r, 2500);      /* far outside the ball's reach */
  double z_axis = 1e-3 + r + clear + R; /* where a ball placed by the axis alone would start */
  double z = js_process_ball_start_z(&p, R, clear, z_axis);
  for (int i = 0; i < 2; i++) {
    double d = sqrt(p.x[i][0] * p.x[i][0] + p.x[i][1] * p.x[i][1] + (p.x[i][2] - z) * (p.x[i][2] - z));
    cr_expect(d - R - r >= clear * (1 - 1e-9), "grain %d: gap %.4g m, want %.4g m", i, d - R - r, clear);
  }
  double d_old = sqrt(0.65e-3 * 0.65e-3 + (1.5e-3 - z_axis) * (1.5e-3 - z_axis));
  cr_expect(d_old < R + r, "the case must be one the axis alone gets wrong (gap %.3g m)", d_old - R - r);
  cr_expect_eq(js_process_ball_start_z(&p, R, clear, 1.0), 1.0, "z_min is kept when it is higher");
  js_particles_free(&p);
}

Test(process, release_gives_minus_v0_once) {
  js_scene scene;
  js_error err = {0};
  cr_assert_eq(js_scene_open(&scene, SCENE, NULL, 0, &err), JS_OK);
  js_sim sim;
  cr_assert_eq(js_sim_create(&sim, &scene.cfg, &err), JS_OK, "%s", err.msg);
  for (int s = 0; s < 200; s++) cr_assert_eq(js_sim_step(&sim, &err), JS_OK);
  sim.gravity = 0.0; /* as in the falling frame */
  js_wall *ball = NULL;
  for (int k = 0; k < sim.walls.n; k++)
    if (!strcmp(sim.walls.w[k].name, "ball")) ball = &sim.walls.w[k];
  cr_assert_not_null(ball);
  ball->active = true;
  double *vz = malloc((size_t)sim.p.n * sizeof(double));
  for (int i = 0; i < sim.p.n; i++) vz[i] = sim.p.v[i][2];
  js_process_state ps;
  js_process_state_init(&ps);
  js_process_release(&sim, &ps);
  double v0 = sqrt(2 * scene.cfg.gravity * scene.cfg.process.height);
  cr_expect(!ball->active, "the ball must be gone");
  cr_expect_eq(sim.gravity, scene.cfg.gravity, "gravity must be back");
  cr_expect_eq(ps.stage, JS_STAGE_JET);
  cr_expect(fabs(ps.v0 - v0) < 1e-15);
  for (int i = 0; i < sim.p.n; i++) cr_expect_eq(sim.p.v[i][2], vz[i] - v0, "grain %d: not exactly -V_0", i);
  free(vz);
  js_sim_free(&sim);
  js_scene_free(&scene);
}

Test(process, release_kick_appears_once_in_a_run) {
  /* grains at rest before release: the jet's first E_k is (1/2) M V_0^2, within 1 % */
  char dir[64], msg[8192];
  run(fresh_dir(dir), NULL, NULL, msg, sizeof msg);
  long n;
  double *ek = column(dir, "jet/e_kin", &n, 1), *m_r = column(dir, "final/radius", &n, 1);
  double mass = 0;
  for (long i = 0; i < n; i++) mass += 4.0 / 3.0 * M_PI * pow(m_r[i], 3) * 2500;
  double v0 = th_run_attr(dir, "v0");
  cr_expect(fabs(ek[0] - 0.5 * mass * v0 * v0) <= 0.01 * 0.5 * mass * v0 * v0,
            "E_k at release %.4g J, M V0^2/2 = %.4g J", ek[0], 0.5 * mass * v0 * v0);
  free(ek), free(m_r);
}

/* output.release_state writes the pile at release in two forms, and process.start = release
 * starts the jet from the CSV: the same pile (compression, surface, first jet sample) as the run
 * that wrote it, up to the order of the sums. Without init.mode = file it is refused. */
Test(process, the_pile_at_release_is_written_and_a_jet_starts_from_it) {
  /* two whole runs: 48 s under the sanitizers, where the other process tests cover the same
   * stages; the files are written with plain stdio (engine/export.c) */
  const char *sanitized = getenv("JETSIM_SANITIZED");
  if (sanitized && *sanitized) cr_skip_test("two whole runs; the normal build runs it");
  char dir[64], jet[64], msg[8192], path[1100], file[1200];
  run(fresh_dir(dir), "output.release_state=on", NULL, msg, sizeof msg);
  snprintf(path, sizeof path, "%s/release.csv", dir);
  FILE *f = fopen(path, "r");
  cr_assert_not_null(f, "no %s", path);
  char line[1024];
  int grains = 0;
  while (fgets(line, sizeof line, f)) grains += line[0] != '#';
  fclose(f);
  long n;
  double *radius = column(dir, "final/radius", &n, 1);
  free(radius);
  cr_expect_eq(grains, (int)n, "release.csv: %d grains, the run has %ld", grains, n);
  snprintf(path, sizeof path, "%s/release.data", dir);
  f = fopen(path, "r");
  cr_assert_not_null(f, "no %s", path);
  int atoms = 0;
  while (fgets(line, sizeof line, f) && sscanf(line, "%d atoms", &atoms) != 1) continue;
  fclose(f);
  cr_expect_eq(atoms, (int)n, "release.data: %d atoms", atoms);

  snprintf(file, sizeof file, "init.file=%s/release.csv", dir);
  char *argv[] = {
      (char *)th_jetsim(),     "run",   (char *)SCENE,    "--out", fresh_dir(jet), "--quiet", "--set",
      "process.start=release", "--set", "init.mode=file", "--set", file,           NULL};
  cr_assert_eq(th_spawn(argv, msg, sizeof msg), 0, "jetsim failed: %s", msg);
  /* not release_elastic_per_grain: at the release the whole run still counts the ball's contacts */
  const char *same[] = {"release_overlap_mean", "release_overlap_max", "z_meniscus", "v0"};
  for (size_t k = 0; k < sizeof same / sizeof same[0]; k++) {
    double a = th_run_attr(dir, same[k]), b = th_run_attr(jet, same[k]);
    cr_expect(fabs(a - b) <= 1e-12 * fabs(a), "%s: %.17g after the whole run, %.17g from release.csv",
              same[k], a, b);
  }
  long na, nb;
  double *ea = column(dir, "jet/e_kin", &na, 1), *eb = column(jet, "jet/e_kin", &nb, 1);
  cr_expect(fabs(ea[0] - eb[0]) <= 1e-12 * ea[0], "E_k at release: %.17g and %.17g", ea[0], eb[0]);
  cr_expect_eq(na, nb, "the same jet samples");
  cr_expect_eq(th_run_attr(jet, "cost_settle_steps") + th_run_attr(jet, "cost_press_steps") +
                   th_run_attr(jet, "cost_hold_steps"),
               0.0, "no preparation");
  free(ea), free(eb);

  char *lattice[] = {(char *)th_jetsim(), "run",   (char *)SCENE,           "--out", fresh_dir(jet),
                     "--quiet",           "--set", "process.start=release", NULL};
  cr_expect_eq(th_spawn(lattice, msg, sizeof msg), 2, "process.start = release needs a pile: %s", msg);
  cr_expect(strstr(msg, "process.start") && strstr(msg, "init.mode = file"), "the message names the keys: %s",
            msg);
}

/* The stage recorded in the newest checkpoint of dir, or -1. */
static int newest_stage(const char *dir) {
  char path[2048];
  js_error err;
  if (js_checkpoint_newest(dir, false, path, sizeof path, &err) != JS_OK) return -1;
  hid_t f = js_h5_open(path, &err);
  if (f < 0) return -1;
  double state[JS_PROCESS_STATE_DOUBLES];
  js_status st = js_h5_read_doubles(f, "process_state", state, JS_PROCESS_STATE_DOUBLES, 1, &err);
  H5Fclose(f);
  return st == JS_OK ? (int)state[0] : -1;
}

Test(process, kill_in_each_stage_and_resume_is_bit_identical) {
  js_h5_quiet();
  char ref[64], msg[8192];
  run(fresh_dir(ref), "output.checkpoint_interval=2e-4", NULL, msg, sizeof msg);
  long n, n_jet;
  double *a = column(ref, "final/position", &n, 3), *aj = column(ref, "jet/tip_z", &n_jet, 1);
  /* under the sanitizers (10x slower) only the jet stage, whose checkpoint carries the most
   * state; the normal build kills the run in every stage */
  const char *sanitized = getenv("JETSIM_SANITIZED");
  int first = sanitized && *sanitized ? JS_STAGE_JET : JS_STAGE_SETTLE;
  for (int stage = first; stage <= JS_STAGE_JET; stage++) {
    char cut[64];
    fresh_dir(cut);
    const char *jetsim = th_jetsim();
    pid_t pid = fork();
    if (pid == 0) {
      execl(jetsim, jetsim, "run", SCENE, "--out", cut, "--quiet", "--set", "output.checkpoint_interval=2e-4",
            (char *)NULL);
      _exit(127);
    }
    int seen = -1;
    for (int i = 0; i < 120000 && seen < stage; i++) {
      usleep(500);
      seen = newest_stage(cut);
    }
    kill(pid, SIGKILL);
    waitpid(pid, NULL, 0);
    char run_h5[128];
    snprintf(run_h5, sizeof run_h5, "%s/run.h5", cut);
    if (access(run_h5, F_OK) == 0) continue; /* finished before the kill: nothing to resume */
    cr_assert(seen >= stage, "no checkpoint of stage %s appeared", js_stage_name((js_stage)stage));
    char *argv[] = {(char *)jetsim,
                    "run",
                    (char *)SCENE,
                    "--resume",
                    cut,
                    "--quiet",
                    "--set",
                    "output.checkpoint_interval=2e-4",
                    NULL};
    cr_assert_eq(th_spawn(argv, msg, sizeof msg), 0, "resume in %s failed: %s",
                 js_stage_name((js_stage)stage), msg);
    long n2, nj2;
    double *b = column(cut, "final/position", &n2, 3), *bj = column(cut, "jet/tip_z", &nj2, 1);
    cr_expect(n2 == n && memcmp(a, b, (size_t)n * 3 * sizeof(double)) == 0,
              "killed in %s: final states differ", js_stage_name((js_stage)seen));
    cr_expect(nj2 == n_jet && memcmp(aj, bj, (size_t)n_jet * sizeof(double)) == 0,
              "killed in %s: jet series differ", js_stage_name((js_stage)seen));
    free(b), free(bj);
  }
  free(a), free(aj);
}

/* A softened settle (settle.stiffness_scale): the pile first comes to rest with contacts ten times
 * softer, then settles again with the scene's own for at least settle.min_time; the stages' steps
 * still add up to the run's, and a run killed while its contacts are soft resumes bit for bit (the
 * checkpoint carries the softness). */
Test(process, a_softened_settle_rests_settles_again_and_resumes_bit_for_bit) {
  js_h5_quiet();
  const char *soft = "settle.stiffness_scale=10", *every = "output.checkpoint_interval=2e-4";
  char ref[64], cut[64], msg[8192];
  run(fresh_dir(ref), soft, every, msg, sizeof msg);
  js_scene scene;
  js_error err = {0};
  cr_assert_eq(js_scene_open(&scene, SCENE, &soft, 1, &err), JS_OK, "%s", err.msg);
  const double soft_end = th_run_attr(ref, "settle_soft_end_t"), end = th_run_attr(ref, "settle_end_t");
  const double dt = th_run_attr(ref, "dt_preparation");
  cr_expect(soft_end > scene.cfg.process.settle_min_time && soft_end < end,
            "soft until %g s, settled at %g s", soft_end, end);
  cr_expect(end - soft_end >= scene.cfg.process.settle_min_time - dt, "settled again for %g s",
            end - soft_end);
  cr_expect(th_run_attr(ref, "settle_end_ke") < scene.cfg.process.settle_ke,
            "at rest with the scene's contacts");
  double steps = 0;
  const char *stage[] = {"settle", "press", "hold", "fall", "jet"};
  for (int k = 0; k < 5; k++) {
    char name[64];
    snprintf(name, sizeof name, "cost_%s_steps", stage[k]);
    steps += th_run_attr(ref, name);
  }
  cr_expect_eq(steps, th_run_attr(ref, "steps"), "stage steps add up to %g, the run took %g", steps,
               th_run_attr(ref, "steps"));
  js_scene_free(&scene);
  /* killed at its first checkpoint, 0.2 ms into the softened settle, and resumed */
  fresh_dir(cut);
  const char *jetsim = th_jetsim();
  pid_t pid = fork();
  if (pid == 0) {
    execl(jetsim, jetsim, "run", SCENE, "--out", cut, "--quiet", "--set", soft, "--set", every, (char *)NULL);
    _exit(127);
  }
  for (int i = 0; i < 120000 && newest_stage(cut) < 0; i++) usleep(500);
  kill(pid, SIGKILL);
  waitpid(pid, NULL, 0);
  cr_assert_eq(newest_stage(cut), JS_STAGE_SETTLE, "killed in the settle");
  char *argv[] = {(char *)jetsim, "run",        (char *)SCENE, "--resume",    cut, "--quiet",
                  "--set",        (char *)soft, "--set",       (char *)every, NULL};
  cr_assert_eq(th_spawn(argv, msg, sizeof msg), 0, "resume: %s", msg);
  long n, n2;
  double *a = column(ref, "final/position", &n, 3), *b = column(cut, "final/position", &n2, 3);
  cr_expect(n == n2 && memcmp(a, b, (size_t)n * 3 * sizeof(double)) == 0, "the resumed run differs");
  cr_expect_eq(th_run_attr(cut, "settle_soft_end_t"), soft_end);
  free(a), free(b);
}

Test(process, prepared_state_from_the_cache_gives_the_same_jet) {
  char cache[64], one[64], two[64], msg[8192], set[160];
  fresh_dir(cache);
  /* a directory that does not exist yet: the first run creates it */
  snprintf(set, sizeof set, "process.cache_dir=%s/prepared/states", cache);
  run(fresh_dir(one), set, NULL, msg, sizeof msg);
  char *argv[] = {(char *)th_jetsim(), "run", (char *)SCENE, "--out", fresh_dir(two), "--set", set, NULL};
  cr_assert_eq(th_spawn(argv, msg, sizeof msg), 0, "%s", msg);
  cr_expect(strstr(msg, "starting from the prepared state") != NULL, "the second run must use the cache: %s",
            msg);
  long n1, n2;
  double *a = column(one, "final/position", &n1, 3), *b = column(two, "final/position", &n2, 3);
  cr_expect(n1 == n2 && memcmp(a, b, (size_t)n1 * 3 * sizeof(double)) == 0,
            "cached and prepared runs differ");
  /* another height shares the preparation; another modulus does not */
  char three[64];
  char *argv3[] = {(char *)th_jetsim(), "run",   (char *)SCENE, "--out",
                   fresh_dir(three),    "--set", set,           "--set",
                   "H=10e-3",           NULL};
  cr_assert_eq(th_spawn(argv3, msg, sizeof msg), 0, "%s", msg);
  cr_expect(strstr(msg, "starting from the prepared state") != NULL, "H does not change the preparation: %s",
            msg);
  free(a), free(b);
}

/* The quick scene run with one override (skipped under the sanitizers, where it takes
 * minutes); the run must succeed. */
/* The quick scene with the overrides of sets (NULL-terminated, at most 4). */
static void run_quick(char dir[64], const char *const *sets, const char *threads) {
  const char *sanitized = getenv("JETSIM_SANITIZED");
  if (sanitized && *sanitized) cr_skip_test("the quick scene takes minutes under the sanitizers");
  char msg[8192];
  char *argv[24] = {
      (char *)th_jetsim(), "run",          "studies/scenes/quick.scene", "--out", fresh_dir(dir), "--quiet",
      "--threads",         (char *)threads};
  int n = 8;
  for (int k = 0; k < 7 && sets[k]; k++) argv[n++] = "--set", argv[n++] = (char *)sets[k];
  argv[n] = NULL;
  cr_assert_eq(th_spawn(argv, msg, sizeof msg), 0, "%s", msg);
}

/* DIR/thermo.log, written under --quiet too: its header names the columns, a row every
 * output.log_steps steps, and the stages in the process's order, each one block of rows. */
Test(process, the_thermo_log_has_a_row_every_log_steps_through_the_stages) {
  char dir[64], msg[8192], path[1100];
  run(fresh_dir(dir), "output.log_steps=500", NULL, msg, sizeof msg);
  snprintf(path, sizeof path, "%s/thermo.log", dir);
  FILE *f = fopen(path, "r");
  cr_assert_not_null(f, "no %s", path);
  char line[512], seen[8][16] = {{0}};
  int n_seen = 0;
  long rows = 0, last = 0;
  cr_assert(fgets(line, sizeof line, f) && line[0] == '#', "%s", line);
  cr_assert(fgets(line, sizeof line, f) && strstr(line, "step") && strstr(line, "stage") &&
                strstr(line, "e_kin") && strstr(line, "contacts") && strstr(line, "max_overlap") &&
                strstr(line, "ball_load"),
            "%s", line);
  cr_assert(fgets(line, sizeof line, f) && strstr(line, "#") && strstr(line, " J "), "the units: %s", line);
  while (fgets(line, sizeof line, f)) {
    long step, contacts;
    double t, ek, overlap, load;
    char stage[16];
    cr_assert_eq(
        sscanf(line, "%ld %lf %15s %lf %ld %lf %lf", &step, &t, stage, &ek, &contacts, &overlap, &load), 7,
        "%s", line);
    cr_expect_eq(step, last + 500, "%s", line);
    cr_expect(isfinite(ek) && ek >= 0 && t > 0, "%s", line);
    last = step, rows++;
    if (n_seen == 0 || strcmp(seen[n_seen - 1], stage)) {
      for (int k = 0; k < n_seen; k++) cr_expect(strcmp(seen[k], stage), "%s comes back: %s", stage, line);
      cr_assert(n_seen < 8);
      snprintf(seen[n_seen++], sizeof seen[0], "%s", stage);
    }
  }
  fclose(f);
  long steps = 0;
  js_error err = {0};
  snprintf(path, sizeof path, "%s/run.h5", dir);
  hid_t h = js_h5_open(path, &err);
  cr_assert(h >= 0, "%s", err.msg);
  cr_assert_eq(js_h5_get_attr_long(h, "steps", &steps, &err), JS_OK, "%s", err.msg);
  H5Fclose(h);
  cr_expect_eq(rows, steps / 500, "%ld rows for %ld steps", rows, steps);
  cr_expect(n_seen >= 4 && !strcmp(seen[0], "settle") && !strcmp(seen[1], "press") &&
                !strcmp(seen[2], "hold") && !strcmp(seen[n_seen - 1], "jet"),
            "stages %s %s %s ... %s", seen[0], seen[1], seen[2], seen[n_seen - 1]);
}

/* run.xdmf: one frame per time, in order, timed after the release (the release's own frame at 0,
 * the preparation's frames before it negative); each frame draws the tube, and the ball while it
 * is there, from the snapshot's walls/<name> meshes. */
Test(process, the_xdmf_has_one_frame_per_time_after_the_release_with_tube_and_ball) {
  char dir[64], msg[8192], path[1100], xdmf[65536] = "";
  run(fresh_dir(dir), "jet.snapshot_interval=1e-3", "output.snapshot_interval=0.02", msg, sizeof msg);
  snprintf(path, sizeof path, "%s/run.xdmf", dir);
  th_read_text(path, xdmf, sizeof xdmf);
  cr_assert(strstr(xdmf, "s after the release"), "%s", xdmf);
  double last = -INFINITY;
  int frames = 0, with_ball = 0, at_zero = -1, last_ball = -1;
  for (const char *p = strstr(xdmf, "<Time Value=\""); p; p = strstr(p + 1, "<Time Value=\"")) {
    const double t = strtod(p + strlen("<Time Value=\""), NULL);
    cr_expect_gt(t, last, "frame %d at %g after one at %g", frames, t, last);
    last = t;
    const char *next = strstr(p + 1, "<Time Value=\""), *end = next ? next : xdmf + strlen(xdmf);
    const char *tube = strstr(p, "<Grid Name=\"tube\""), *ball = strstr(p, "<Grid Name=\"ball\"");
    cr_expect(tube && tube < end, "frame %d (t = %g) has no tube", frames, t);
    if (ball && ball < end) with_ball++, last_ball = frames;
    if (t == 0.0) at_zero = frames;
    frames++;
  }
  cr_expect_geq(frames, 5, "%d frames", frames);
  cr_expect_geq(at_zero, 1, "the release's frame at t = 0 after the preparation's");
  cr_expect(with_ball >= 1 && last_ball < at_zero, "the ball in %d frames, the last %d; the release %d",
            with_ball, last_ball, at_zero);
  /* the tube's mesh: a ring of points at its radius at each end */
  snprintf(path, sizeof path, "%s/snapshots/snap_%06d.h5", dir, at_zero);
  js_error err = {0};
  hid_t h = js_h5_open(path, &err);
  cr_assert(h >= 0, "%s", err.msg);
  long n = js_h5_rows(h, "walls/tube/points");
  cr_assert_gt(n, 0);
  double(*pts)[3] = malloc((size_t)n * sizeof *pts);
  cr_assert_eq(js_h5_read_doubles(h, "walls/tube/points", &pts[0][0], n, 3, &err), JS_OK, "%s", err.msg);
  cr_expect_lt(H5Lexists(h, "walls/ball", H5P_DEFAULT), 1, "no ball after the release");
  H5Fclose(h);
  js_scene scene;
  cr_assert_eq(js_scene_open(&scene, SCENE, NULL, 0, &err), JS_OK, "%s", err.msg);
  for (long k = 0; k < n; k++)
    cr_expect_float_eq(hypot(pts[k][0], pts[k][1]), 0.5 * scene.cfg.tube.diameter, 1e-12, "point %ld", k);
  js_scene_free(&scene);
  free(pts);
}

/* H5Aiterate2's callback: appends the name of a numeric root attribute that /units does not
 * name to the string op_data. */
static herr_t number_without_unit(hid_t loc, const char *name, const H5A_info_t *info, void *op_data) {
  (void)info;
  hid_t a = H5Aopen(loc, name, H5P_DEFAULT), t = a >= 0 ? H5Aget_type(a) : -1;
  const bool number = t >= 0 && (H5Tget_class(t) == H5T_INTEGER || H5Tget_class(t) == H5T_FLOAT);
  if (t >= 0) H5Tclose(t);
  if (a >= 0) H5Aclose(a);
  if (number && H5Aexists_by_name(loc, "units", name, H5P_DEFAULT) <= 0) {
    char *missing = op_data;
    size_t used = strlen(missing);
    snprintf(missing + used, 2048 - used, " %s", name);
  }
  return 0;
}

/* Each snapshot has a LAMMPS dump frame beside it (OVITO reads those; it has no XDMF reader): the
 * same grains, in id order from 1, at the snapshot's step and positions; and run.h5 names the
 * units of its values (/units) and the reasons a stage ended in words. */
Test(process, each_snapshot_has_a_lammps_dump_frame_and_run_h5_its_units) {
  char dir[64], msg[8192], path[1100];
  run(fresh_dir(dir), "jet.snapshot_interval=1e-3", NULL, msg, sizeof msg);
  snprintf(path, sizeof path, "%s/snapshots/snap_000002.h5", dir);
  js_error err = {0};
  hid_t h = js_h5_open(path, &err);
  cr_assert(h >= 0, "%s", err.msg);
  long n = js_h5_rows(h, "position"), step = -1;
  cr_assert(n > 0);
  double *x = malloc((size_t)n * 3 * sizeof *x);
  cr_assert_not_null(x);
  cr_assert_eq(js_h5_read_doubles(h, "position", x, n, 3, &err), JS_OK, "%s", err.msg);
  cr_assert_eq(js_h5_get_attr_long(h, "step", &step, &err), JS_OK, "%s", err.msg);
  H5Fclose(h);
  snprintf(path, sizeof path, "%s/snapshots/snap_000002.dump", dir);
  FILE *f = fopen(path, "r");
  cr_assert_not_null(f, "no %s", path);
  char line[1024];
  long dump_step = -2, atoms = -1, rows = 0;
  cr_assert(fgets(line, sizeof line, f) && !strcmp(line, "ITEM: TIMESTEP\n"), "%s", line);
  cr_assert(fgets(line, sizeof line, f) && sscanf(line, "%ld", &dump_step) == 1);
  cr_expect_eq(dump_step, step);
  while (fgets(line, sizeof line, f) && strcmp(line, "ITEM: NUMBER OF ATOMS\n")) continue;
  cr_assert(fgets(line, sizeof line, f) && sscanf(line, "%ld", &atoms) == 1);
  cr_expect_eq(atoms, n);
  while (fgets(line, sizeof line, f) && strncmp(line, "ITEM: ATOMS id type x y z ", 26)) continue;
  double worst = 0;
  for (int id, type; fgets(line, sizeof line, f); rows++) {
    double p[3];
    cr_assert_eq(sscanf(line, "%d %d %lf %lf %lf", &id, &type, &p[0], &p[1], &p[2]), 5, "%s", line);
    cr_assert(id == rows + 1 && type == 1, "%s", line);
    for (int d = 0; d < 3; d++)
      worst = fmax(worst, fabs(p[d] - x[3 * rows + d]) / fmax(fabs(x[3 * rows + d]), 1e-6));
  }
  fclose(f);
  free(x);
  cr_expect_eq(rows, n, "%ld atom lines for %ld grains", rows, n);
  cr_expect(worst < 1e-8, "positions differ from the snapshot's by %g (relative)", worst);
  /* run.h5 gives each summary value its unit, and the reasons as words */
  char run_path[1100];
  snprintf(run_path, sizeof run_path, "%s/run.h5", dir);
  hid_t run_h5 = js_h5_open(run_path, &err);
  cr_assert(run_h5 >= 0, "%s", err.msg);
  hid_t units = H5Gopen2(run_h5, "units", H5P_DEFAULT);
  cr_assert(units >= 0, "no /units in %s", run_path);
  static const char *const unit_of[][2] = {{"v_jet_early", "m/s"},
                                           {"release_ball_load", "W (pile weights)"},
                                           {"kn_pp", "N/m"},
                                           {"cost_jet_wall_s", "s (wall)"}};
  for (int k = 0; k < 4; k++) {
    char *unit = NULL;
    cr_expect_eq(js_h5_get_attr_string(units, unit_of[k][0], &unit, &err), JS_OK, "%s", err.msg);
    cr_expect(unit && !strcmp(unit, unit_of[k][1]), "%s: %s", unit_of[k][0], unit ? unit : "-");
    free(unit);
  }
  /* every row of the result table (what the database keeps) with the table's unit */
  size_t n_fields;
  const js_result_field *fields = js_result_fields(&n_fields);
  for (size_t k = 0; k < n_fields; k++) {
    char *unit = NULL;
    cr_expect(H5Aexists(run_h5, fields[k].attr) > 0, "run.h5 lacks the result %s", fields[k].attr);
    cr_expect_eq(js_h5_get_attr_string(units, fields[k].attr, &unit, &err), JS_OK, "%s", err.msg);
    cr_expect(unit && !strcmp(unit, fields[k].unit), "%s: %s", fields[k].attr, unit ? unit : "-");
    free(unit);
  }
  /* and every number at the root has a unit */
  char missing[2048] = "";
  H5Aiterate2(run_h5, H5_INDEX_NAME, H5_ITER_INC, NULL, number_without_unit, missing);
  cr_expect_str_eq(missing, "", "numbers without a unit in /units:%s", missing);
  H5Gclose(units);
  char *press_end = NULL;
  cr_expect_eq(js_h5_get_attr_string(run_h5, "press_end", &press_end, &err), JS_OK, "%s", err.msg);
  cr_expect(press_end && !strcmp(press_end, "target"), "%s", press_end ? press_end : "-");
  free(press_end);
  H5Fclose(run_h5);
  /* and LAMMPS reads it (read_dump into an empty box of the same kind) */
  char script[1200], text[2048], want[64];
  snprintf(text, sizeof text,
           "units si\natom_style sphere\nregion box block -1 1 -1 1 -1 1\ncreate_box 1 box\n"
           "read_dump %s %ld x y z vx vy vz box yes add yes\n",
           path, step);
  th_write_file(script, sizeof script, "read_dump.lmp", text);
  char *lmp[] = {"/usr/bin/lmp", "-in", script, "-log", "none", NULL}; /* Debian lammps (.ci/install-deps) */
  cr_expect_eq(th_spawn(lmp, msg, sizeof msg), 0, "%s", msg);
  snprintf(want, sizeof want, "%ld atoms after read", n);
  cr_expect(strstr(msg, want) != NULL, "%s", msg);
}

Test(process, quick_scene_forms_a_jet) {
  char dir[64], msg[8192];
  run_quick(dir, (const char *[]){"jet.snapshot_interval=1e-3", NULL}, "2");
  /* and its pictures: jetplot (next to jetsim) draws them with gnuplot */
  char jetplot[1024], png[1100];
  snprintf(jetplot, sizeof jetplot, "%s", th_jetsim());
  strcpy(strrchr(jetplot, '/') + 1, "jetplot");
  char *plot_argv[] = {jetplot, dir, NULL};
  cr_assert_eq(th_spawn(plot_argv, msg, sizeof msg), 0, "jetplot: %s", msg);
  static const char *pngs[] = {"v_jet.png", "e_kin.png", "frame_000.png", "frame_003.png"};
  for (int k = 0; k < 4; k++) {
    snprintf(png, sizeof png, "%s/plots/%s", dir, pngs[k]);
    cr_expect(access(png, R_OK) == 0, "jetplot did not write %s", png);
  }
  /* v_jet.png marks the early V_jet the database keeps; the frames say what the dashed line is */
  char gp_path[1100], gp[65536] = "";
  snprintf(gp_path, sizeof gp_path, "%s/plots/plots.gp", dir);
  th_read_text(gp_path, gp, sizeof gp);
  cr_expect(strstr(gp, "early V_{jet} = ") && strstr(gp, "L = 0: the surface at release"), "%s", gp);
  long n;
  double v = th_run_attr(dir, "v_jet_early"), *grains = column(dir, "jet/jet_grains", &n, 1);
  double most = 0;
  for (long i = 0; i < n; i++) most = fmax(most, grains[i]);
  cr_log_info("quick scene: early V_jet %.4g m/s at %.4g ms; up to %.0f grains in the jet", v,
              1e3 * th_run_attr(dir, "t_v_jet_early"), most);
  cr_expect(th_run_attr(dir, "jet_formed") == 1 && v > 0.0, "no jet: V_jet = %g", v);
  cr_expect(most >= 10, "no cluster above the initial surface (%.0f grains)", most);
  free(grains);
}

/* A press ended by press.overlap_limit (a grain caught between ball and tube) keeps the
 * compression it reached through the hold: the quick scene with mu_s = 0.9, seed 1, a ball with
 * the grain's friction (the default ball is smooth, and a caught grain rolls out) and 0.8.0's
 * preparation (t_c/50, the predicted velocity, the ball 0.5 D above the pile) stops at the limit
 * at 0.0026 D. With the ball fixed after the limit, the pile crept away from it and kept 1.1e-5 D
 * and 0.08 pile weights at release; the hold now follows the pile down. Which piles catch a grain
 * is chance: under the defaults since 0.9.0 this seed's pile does, early (0.0017 D), and its
 * caught grain keeps the ball from following (the hold never squeezes it further): it keeps 1 %
 * (doc/press-and-jet.md, "A grain caught under a frictional ball"). */
Test(process, a_press_stopped_by_the_overlap_limit_keeps_its_compression, .timeout = 600) {
  char dir[64];
  run_quick(dir,
            (const char *[]){"mu_s=0.9", "ball.friction=grain", "ball.rolling_friction=grain",
                             "numerics.preparation_dt_fraction=0.02",
                             "numerics.preparation_damping_velocity=predicted", "press.gap=0.5", NULL},
            "1"); /* seed 1, the scene's */
  cr_assert_eq(th_run_attr(dir, "press_end_reason"), 2, "this case must stop at the limit");
  double at_press = th_run_attr(dir, "press_end_overlap_mean"),
         at_release = th_run_attr(dir, "release_overlap_mean");
  cr_expect(at_release >= 0.9 * at_press, "kept %.3g of %.3g D", at_release, at_press);
  cr_expect(th_run_attr(dir, "release_ball_load") >= 0.9 * th_run_attr(dir, "press_end_ball_load"),
            "ball load %.3g -> %.3g pile weights", th_run_attr(dir, "press_end_ball_load"),
            th_run_attr(dir, "release_ball_load"));
}

/* A write that fails (a full disk, here a file size limit) ends the engine with exit 4 and one
 * error line. It used to end in a segfault (exit 139) inside HDF5's exit handler, which closed
 * again the file whose H5Fclose had failed; the runner then recorded a crash, not an I/O
 * failure. */
Test(process, a_write_that_fails_exits_4_not_a_crash, .timeout = 300) {
  char dir[] = "/tmp/jetsim-full-XXXXXX", out[1100], msg[8192];
  cr_assert_not_null(mkdtemp(dir));
  snprintf(out, sizeof out, "%s/run", dir);
  signal(SIGXFSZ, SIG_IGN); /* a write past the limit fails with EFBIG, as on a full disk */
  struct rlimit limit;
  cr_assert_eq(getrlimit(RLIMIT_FSIZE, &limit), 0);
  limit.rlim_cur = 150 * 1024; /* less than the first checkpoint */
  cr_assert_eq(setrlimit(RLIMIT_FSIZE, &limit), 0);
  char *argv[] = {(char *)th_jetsim(), "run", (char *)SCENE, "--out", out, "--quiet", NULL};
  int rc = th_spawn(argv, msg, sizeof msg);
  cr_expect_eq(rc, 4, "exit %d: %s", rc, msg);
  cr_expect(strstr(msg, "jetsim: error: ") && strstr(msg, ".h5"), "the failed file must be named: %s", msg);
}
