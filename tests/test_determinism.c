/* Reproducibility, bit for bit:
 * - the same scene with 1, 2 and 3 OpenMP threads gives identical final states (every grain
 *   sums its pair forces in one order for any thread count; with 3 threads a block has
 *   neighbours on both sides, kernel.c);
 * - a run checkpointed in memory at a step, restored, and continued ends exactly as the run
 *   that was not interrupted;
 * - `jetsim run` killed with SIGKILL after its first checkpoint and resumed with --resume
 *   writes the same /final state and /series as an uninterrupted run;
 * - a short run ends in a pinned state (its hash), so that a change of the arithmetic shows. */

#include <criterion/criterion.h>
#include <math.h>
#include <omp.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "checkpoint.h"
#include "h5io.h"
#include "hash.h"
#include "helpers.h"
#include "scene.h"

static const char *SCENE = "studies/scenes/test-determinism.scene";

static void load(js_scene *scene, const char *const *sets, int n) {
  js_error err = {0};
  cr_assert_eq(js_scene_open(scene, SCENE, sets, n, &err), JS_OK, "%s", err.msg);
}

/* Final state in id order, as one buffer: x, v, w per grain. */
static double *state_by_id(const js_sim *sim) {
  int n = sim->p.n;
  double *s = calloc((size_t)n * 9, sizeof(double));
  for (int i = 0; i < n; i++) {
    int k = sim->p.id[i];
    memcpy(s + 9 * k, sim->p.x[i], 24);
    memcpy(s + 9 * k + 3, sim->p.v[i], 24);
    memcpy(s + 9 * k + 6, sim->p.w[i], 24);
  }
  return s;
}

/* batched_steps (or NULL): how many of the steps evaluated their contacts in batches */
static double *run_steps_counting(const js_config *cfg, long steps, int threads, long *batched_steps) {
  omp_set_num_threads(threads);
  js_sim sim;
  js_error err = {0};
  cr_assert_eq(js_sim_create(&sim, cfg, &err), JS_OK, "%s", err.msg);
  for (long s = 0; s < steps; s++) {
    /* the rule of forces() in engine/sim.c */
    if (batched_steps && cfg->numerics.batch && sim.pair_touch_share >= cfg->numerics.batch_min_share)
      (*batched_steps)++;
    cr_assert_eq(js_sim_step(&sim, &err), JS_OK, "%s", err.msg);
  }
  double *state = state_by_id(&sim);
  js_sim_free(&sim);
  return state;
}

static double *run_steps(const js_config *cfg, long steps, int threads) {
  return run_steps_counting(cfg, steps, threads, NULL);
}

TestSuite(determinism, .timeout = 300);

Test(determinism, one_two_and_three_threads_are_bit_identical) {
  js_scene scene;
  load(&scene, NULL, 0);
  cr_assert(scene.cfg.init.n_grains > JS_OMP_MIN, "the scene must be large enough to use threads");
  double *a = run_steps(&scene.cfg, 3000, 1);
  double *b = run_steps(&scene.cfg, 3000, 2);
  double *c = run_steps(&scene.cfg, 3000, 3);
  size_t bytes = (size_t)scene.cfg.init.n_grains * 9 * sizeof(double);
  cr_expect(memcmp(a, b, bytes) == 0, "1 and 2 threads differ");
  cr_expect(memcmp(a, c, bytes) == 0, "1 and 3 threads differ");
  free(a), free(b), free(c);
  js_scene_free(&scene);
}

/* The median over the steps of the share of listed pairs in touch before each step. */
static int compare_doubles(const void *a, const void *b) {
  const double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

static double touch_share_median(const js_config *cfg, long steps) {
  js_sim sim;
  js_error err = {0};
  cr_assert_eq(js_sim_create(&sim, cfg, &err), JS_OK, "%s", err.msg);
  double *share = malloc((size_t)steps * sizeof *share);
  cr_assert(share);
  for (long s = 0; s < steps; s++) {
    share[s] = sim.pair_touch_share;
    cr_assert_eq(js_sim_step(&sim, &err), JS_OK, "%s", err.msg);
  }
  js_sim_free(&sim);
  qsort(share, (size_t)steps, sizeof *share, compare_doubles);
  const double median = share[steps / 2];
  free(share);
  return median;
}

/* The batched contacts (numerics.batch, engine/batch.h) give the bits of the contacts one at a
 * time, on 1, 2 and 3 threads: equal grains (the batch's case), with the scene's tangential
 * springs, rolling friction, cohesion, ball and tube, and without rolling and cohesion; batched in
 * every step (numerics.batch_min_share = 0) and in the steps whose share of pairs in touch reaches
 * the median share of the run (the path changing as the lattice collapses). */
Test(determinism, batched_contacts_are_bit_identical_to_one_at_a_time) {
  static const char *const with_all[] = {"grain.radius_spread=0"};
  static const char *const plain[] = {"grain.radius_spread=0", "grain.rolling_friction=0",
                                      "grain.cohesion=0"};
  const struct {
    const char *const *sets;
    int n;
  } cases[] = {{with_all, 1}, {plain, 3}};
  for (int c = 0; c < 2; c++) {
    js_scene scene;
    load(&scene, cases[c].sets, cases[c].n);
    scene.cfg.numerics.batch = false;
    double *one = run_steps(&scene.cfg, 1500, 1);
    scene.cfg.numerics.batch = true;
    scene.cfg.numerics.batch_min_share = 0.0;
    size_t bytes = (size_t)scene.cfg.init.n_grains * 9 * sizeof(double);
    for (int threads = 1; threads <= 3; threads++) {
      long batched_steps = 0;
      double *batched = run_steps_counting(&scene.cfg, 1500, threads, &batched_steps);
      cr_expect_eq(batched_steps, 1500);
      cr_expect(memcmp(one, batched, bytes) == 0, "case %d: batched on %d threads differs from one at a time",
                c, threads);
      free(batched);
    }
    scene.cfg.numerics.batch_min_share = touch_share_median(&scene.cfg, 1500);
    long batched_steps = 0;
    double *mixed = run_steps_counting(&scene.cfg, 1500, 2, &batched_steps);
    cr_expect(batched_steps > 0 && batched_steps < 1500,
              "case %d: %ld of 1500 steps batched at a share of %g", c, batched_steps,
              scene.cfg.numerics.batch_min_share);
    cr_expect(memcmp(one, mixed, bytes) == 0,
              "case %d: batched from a share of %g differs from one at a time", c,
              scene.cfg.numerics.batch_min_share);
    free(mixed);
    free(one);
    js_scene_free(&scene);
  }
}

/* The arithmetic itself, pinned: the FNV-1a of the final state (x, v, w in id order) after
 * 500 steps of the determinism scene on one thread. Any change to the order or the form of a
 * floating-point operation changes it. When a change is meant to (a new force term, another
 * integration order), update GOLDEN in the same commit and say why in its message; when it is
 * not, this test has found it. */
Test(determinism, a_short_run_ends_in_the_pinned_state) {
  static const unsigned long long GOLDEN = 0x99460ca4221cde8bULL;
  js_scene scene;
  load(&scene, NULL, 0);
  double *a = run_steps(&scene.cfg, 500, 1);
  size_t bytes = (size_t)scene.cfg.init.n_grains * 9 * sizeof(double);
  unsigned long long h = js_fnv1a(JS_FNV_START, a, (unsigned long)bytes);
  cr_expect_eq(h, GOLDEN, "final state hash 0x%016llx, pinned 0x%016llx", h, GOLDEN);
  free(a);
  js_scene_free(&scene);
}

Test(determinism, in_memory_checkpoint_restore_is_bit_identical) {
  js_scene scene;
  load(&scene, NULL, 0);
  char dir[] = "/tmp/jetsim-ckpt-XXXXXX";
  cr_assert_not_null(mkdtemp(dir));
  omp_set_num_threads(1);
  js_sim sim;
  js_error err = {0};
  js_series series, series2;
  js_series_init_main(&series);
  js_series_init_main(&series2);
  js_series *list[1] = {&series}, *list2[1] = {&series2};
  js_run_progress *progress = calloc(1, sizeof *progress);
  cr_assert_eq(js_sim_create(&sim, &scene.cfg, &err), JS_OK, "%s", err.msg);
  for (long s = 0; s < 1700; s++) cr_assert_eq(js_sim_step(&sim, &err), JS_OK);
  js_energy e = js_sim_energy(&sim);
  cr_assert_eq(js_series_sample(&series, &sim, &e, &err), JS_OK);
  cr_assert_eq(js_checkpoint_write(dir, &sim, list, 1, progress, 2, &err), JS_OK, "%s", err.msg);
  for (long s = 0; s < 1300; s++) cr_assert_eq(js_sim_step(&sim, &err), JS_OK);
  double *a = state_by_id(&sim);
  long n_pairs = sim.nb.n_pairs;
  js_sim_free(&sim);

  char path[2 * JS_PATH_MAX];
  js_sim restored;
  cr_assert_eq(js_checkpoint_newest(dir, false, path, sizeof path, &err), JS_OK, "%s", err.msg);
  cr_assert_eq(js_checkpoint_read(path, &scene.cfg, JS_KEYS_PHYSICS, &restored, list2, 1, progress, &err),
               JS_OK, "%s", err.msg);
  cr_expect_eq(restored.step, 1700);
  for (long s = 0; s < 1300; s++) cr_assert_eq(js_sim_step(&restored, &err), JS_OK);
  double *b = state_by_id(&restored);
  cr_expect_eq(restored.nb.n_pairs, n_pairs);
  cr_expect(memcmp(a, b, (size_t)restored.p.n * 9 * sizeof(double)) == 0, "restored run differs");
  free(a), free(b), free(progress);
  js_sim_free(&restored);
  js_series_free(&series), js_series_free(&series2);
  js_scene_free(&scene);
}

/* Reads /final/position, velocity, omega and /series/e_total of a run.h5. */
static double *read_run(const char *dir, long *n_out, long *rows_out) {
  char path[1024];
  snprintf(path, sizeof path, "%s/run.h5", dir);
  js_error err = {0};
  hid_t f = js_h5_open(path, &err);
  cr_assert(f >= 0, "%s", err.msg);
  hid_t g = H5Gopen2(f, "final", H5P_DEFAULT);
  long n = js_h5_rows(g, "position");
  hid_t s = H5Gopen2(f, "series", H5P_DEFAULT);
  long rows = js_h5_rows(s, "e_total");
  double *buf = calloc((size_t)(9 * n + rows), sizeof(double));
  cr_assert_eq(js_h5_read_doubles(g, "position", buf, n, 3, &err), JS_OK);
  cr_assert_eq(js_h5_read_doubles(g, "velocity", buf + 3 * n, n, 3, &err), JS_OK);
  cr_assert_eq(js_h5_read_doubles(g, "omega", buf + 6 * n, n, 3, &err), JS_OK);
  cr_assert_eq(js_h5_read_doubles(s, "e_total", buf + 9 * n, rows, 1, &err), JS_OK);
  H5Gclose(s), H5Gclose(g), H5Fclose(f);
  *n_out = n, *rows_out = rows;
  return buf;
}

static int has_checkpoint(const char *dir) {
  char path[2048];
  js_error err;
  return js_checkpoint_newest(dir, false, path, sizeof path, &err) == JS_OK;
}

/* Starts `jetsim run SCENE --out dir` checkpointing every `interval` (text, s), waits until a
 * checkpoint exists (and linger_us more), kills it with SIGKILL. Returns its wait status. */
static int run_and_kill(const char *dir, const char *interval, useconds_t linger_us) {
  const char *jetsim = th_jetsim();
  char set[64];
  snprintf(set, sizeof set, "output.checkpoint_interval=%s", interval);
  pid_t pid = fork();
  if (pid == 0) {
    execl(jetsim, jetsim, "run", SCENE, "--out", dir, "--quiet", "--set", set, (char *)NULL);
    _exit(127);
  }
  for (int i = 0; i < 20000 && !has_checkpoint(dir); i++) usleep(1000);
  cr_assert(has_checkpoint(dir), "no checkpoint appeared in %s", dir);
  usleep(linger_us);
  kill(pid, SIGKILL);
  int status;
  waitpid(pid, &status, 0);
  return status;
}

Test(determinism, kill_and_resume_is_bit_identical) {
  js_h5_quiet();
  char ref[] = "/tmp/jetsim-ref-XXXXXX", cut[] = "/tmp/jetsim-cut-XXXXXX";
  cr_assert_not_null(mkdtemp(ref));
  cr_assert_not_null(mkdtemp(cut));
  const char *jetsim = th_jetsim();
  char *ref_argv[] = {(char *)jetsim, "run", (char *)SCENE, "--out", ref, "--quiet", NULL};
  char msg[4096];
  cr_assert_eq(th_spawn(ref_argv, msg, sizeof msg), 0, "reference run failed: %s", msg);

  /* the same run, checkpointing every 1e-4 s, killed once a checkpoint exists */
  pid_t pid = fork();
  if (pid == 0) {
    execl(jetsim, jetsim, "run", SCENE, "--out", cut, "--quiet", "--set", "output.checkpoint_interval=1e-4",
          (char *)NULL);
    _exit(127);
  }
  for (int i = 0; i < 20000 && !has_checkpoint(cut); i++) usleep(1000);
  cr_assert(has_checkpoint(cut), "no checkpoint appeared");
  usleep(20000);
  kill(pid, SIGKILL);
  int status;
  waitpid(pid, &status, 0);
  char run_h5[1024];
  snprintf(run_h5, sizeof run_h5, "%s/run.h5", cut);
  cr_assert(WIFSIGNALED(status) && access(run_h5, F_OK) != 0, "the run finished before it was killed");

  char *resume_argv[] = {(char *)jetsim,
                         "run",
                         (char *)SCENE,
                         "--resume",
                         cut,
                         "--quiet",
                         "--set",
                         "output.checkpoint_interval=1e-4",
                         NULL};
  cr_assert_eq(th_spawn(resume_argv, msg, sizeof msg), 0, "resume failed: %s", msg);
  long n1, r1, n2, r2;
  double *a = read_run(ref, &n1, &r1), *b = read_run(cut, &n2, &r2);
  cr_assert_eq(n1, n2);
  cr_assert_eq(r1, r2, "series lengths %ld and %ld", r1, r2);
  cr_expect(memcmp(a, b, (size_t)(9 * n1) * sizeof(double)) == 0, "final states differ");
  cr_expect(memcmp(a + 9 * n1, b + 9 * n1, (size_t)r1 * sizeof(double)) == 0, "time series differ");
  free(a), free(b);
  /* the run's own log, written under --quiet too: its start, the resume where the kill left it,
   * its end, in that order */
  char log_path[1100], log[8192] = "";
  snprintf(log_path, sizeof log_path, "%s/progress.log", cut);
  th_read_text(log_path, log, sizeof log);
  const char *started = strstr(log, "started at step 0"), *resumed = strstr(log, "resumed at step "),
             *done = strstr(log, "done at step ");
  cr_expect(started && resumed && done && started < resumed && resumed < done, "%s", log);
}

Test(determinism, resume_refuses_other_keys) {
  char dir[] = "/tmp/jetsim-other-XXXXXX";
  cr_assert_not_null(mkdtemp(dir));
  run_and_kill(dir, "5e-5", 0);
  char msg[4096];
  char *argv[] = {(char *)th_jetsim(), "run", (char *)SCENE, "--resume", dir, "--set", "E=200e6", NULL};
  cr_expect_eq(th_spawn(argv, msg, sizeof msg), 2, "%s", msg);
  cr_expect(strstr(msg, "other scene keys") != NULL, "message: %s", msg);
}

/* numerics.batch changes no bit of a result (batched_contacts_are_bit_identical_to_one_at_a_time),
 * so it is no part of a checkpoint's fingerprint and a resume may change it. */
Test(determinism, resume_accepts_another_numerics_batch) {
  char dir[] = "/tmp/jetsim-batch-XXXXXX";
  cr_assert_not_null(mkdtemp(dir));
  run_and_kill(dir, "5e-5", 0);
  char msg[4096];
  char *argv[] = {(char *)th_jetsim(), "run",   (char *)SCENE,        "--resume", dir,
                  "--quiet",           "--set", "numerics.batch=off", NULL};
  cr_expect_eq(th_spawn(argv, msg, sizeof msg), 0, "%s", msg);
}
