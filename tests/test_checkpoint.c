/* Checkpoints that verify themselves: each is sealed with the size and FNV-1a of its bytes (h5io.h),
 * checked before HDF5 reads it, and a resume takes the newest one that is intact. Two checkpoints of the
 * determinism scene (every effect on) are written in process at steps 1,000 and 1,500; the newer one is
 * damaged in one of four ways (cut to half its size, 4 KiB of garbage in its middle, a grain id out of range
 * with the seal made to match, one position moved by 1e-5 m); `jetsim run --resume` must then warn, set it
 * aside and continue from the older one to the final state of a run that was never interrupted,
 * bit for bit. With both damaged, the resume stops with exit 4 and says so. */

#include <criterion/criterion.h>
#include <omp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "checkpoint.h"
#include "h5io.h"
#include "helpers.h"
#include "scene.h"

static const char *SCENE = "studies/scenes/test-determinism.scene";

static char *fresh_dir(char *buf) {
  strcpy(buf, "/tmp/jetsim-ckpt-XXXXXX");
  cr_assert_not_null(mkdtemp(buf));
  return buf;
}

/* /final/position and velocity of DIR/run.h5, as one buffer of 6 n doubles. */
static double *final_state(const char *dir, long *n_out) {
  char path[1024];
  snprintf(path, sizeof path, "%s/run.h5", dir);
  js_error err = {0};
  hid_t f = js_h5_open(path, &err);
  cr_assert(f >= 0, "%s", err.msg);
  hid_t g = H5Gopen2(f, "final", H5P_DEFAULT);
  long n = js_h5_rows(g, "position");
  double *buf = calloc((size_t)(6 * n), sizeof(double));
  cr_assert_eq(js_h5_read_doubles(g, "position", buf, n, 3, &err), JS_OK);
  cr_assert_eq(js_h5_read_doubles(g, "velocity", buf + 3 * n, n, 3, &err), JS_OK);
  H5Gclose(g), H5Fclose(f);
  *n_out = n;
  return buf;
}

/* The scene's run up to step 1,500, checkpointed at 1,000 and 1,500 into dir as jetsim's runner
 * writes them (the main series sampled as it samples). */
static void write_two_checkpoints(const char *dir) {
  js_scene scene;
  js_error err = {0};
  cr_assert_eq(js_scene_open(&scene, SCENE, NULL, 0, &err), JS_OK, "%s", err.msg);
  omp_set_num_threads(1);
  js_sim sim;
  js_series series, jet;
  js_series_init_main(&series);
  js_series_init_jet(&jet);
  js_series *list[2] = {&series, &jet};
  js_run_progress *progress = calloc(1, sizeof *progress);
  cr_assert_eq(js_sim_create(&sim, &scene.cfg, &err), JS_OK, "%s", err.msg);
  const long every = lround(scene.cfg.output.series_interval / sim.dt);
  js_energy e = js_sim_energy(&sim);
  cr_assert_eq(js_series_sample(&series, &sim, &e, &err), JS_OK);
  for (long s = 1; s <= 1500; s++) {
    cr_assert_eq(js_sim_step(&sim, &err), JS_OK, "%s", err.msg);
    if (s % every == 0) {
      e = js_sim_energy(&sim);
      cr_assert_eq(js_series_sample(&series, &sim, &e, &err), JS_OK);
    }
    if (s == 1000 || s == 1500)
      cr_assert_eq(js_checkpoint_write(dir, &sim, list, 2, progress, 5, &err), JS_OK, "%s", err.msg);
  }
  js_sim_free(&sim);
  js_series_free(&series), js_series_free(&jet);
  free(progress);
  js_scene_free(&scene);
}

static void path_of(char *buf, size_t len, const char *dir, long step) {
  snprintf(buf, len, "%s/checkpoint_%012ld.h5", dir, step);
}

static void copy_file(const char *from, const char *to) {
  FILE *a = fopen(from, "rb"), *b = fopen(to, "wb");
  cr_assert(a && b, "%s -> %s", from, to);
  char buf[65536];
  size_t k;
  while ((k = fread(buf, 1, sizeof buf, a)) > 0) cr_assert_eq(fwrite(buf, 1, k, b), k);
  fclose(a), fclose(b);
}

/* Rewrites a dataset of doubles or ints in place with HDF5, element 0 changed. */
static void change_first(const char *path, const char *name, bool ints, double value, bool reseal) {
  hid_t f = H5Fopen(path, H5F_ACC_RDWR, H5P_DEFAULT);
  cr_assert(f >= 0, "%s", path);
  hid_t set = H5Dopen2(f, name, H5P_DEFAULT);
  cr_assert(set >= 0, "%s", name);
  hid_t space = H5Dget_space(set);
  hssize_t count = H5Sget_simple_extent_npoints(space);
  H5Sclose(space);
  if (ints) {
    int *v = malloc((size_t)count * sizeof(int));
    cr_assert_geq(H5Dread(set, H5T_NATIVE_INT, H5S_ALL, H5S_ALL, H5P_DEFAULT, v), 0);
    v[0] = (int)value;
    cr_assert_geq(H5Dwrite(set, H5T_NATIVE_INT, H5S_ALL, H5S_ALL, H5P_DEFAULT, v), 0);
    free(v);
  } else {
    double *v = malloc((size_t)count * sizeof(double));
    cr_assert_geq(H5Dread(set, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v), 0);
    v[0] += value;
    cr_assert_geq(H5Dwrite(set, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v), 0);
    free(v);
  }
  H5Dclose(set);
  cr_assert_geq(H5Fclose(f), 0);
  js_error err = {0};
  /* a writer that wrote a bad value and sealed it: the seal matches, the reader's checks must catch it */
  if (reseal) cr_assert_eq(js_h5_seal(path, &err), JS_OK, "%s", err.msg);
}

static void truncate_half(const char *path) {
  struct stat s;
  cr_assert_eq(stat(path, &s), 0);
  cr_assert_eq(truncate(path, s.st_size / 2), 0);
}

static void garbage_in_middle(const char *path) {
  struct stat s;
  cr_assert_eq(stat(path, &s), 0);
  FILE *f = fopen(path, "r+b");
  cr_assert_not_null(f);
  cr_assert_eq(fseek(f, s.st_size / 2, SEEK_SET), 0);
  unsigned x = 12345u;
  for (int i = 0; i < 4096; i++) fputc((int)((x = x * 1103515245u + 12345u) >> 24), f);
  fclose(f);
}

TestSuite(checkpoint, .timeout = 600);

Test(checkpoint, a_damaged_newest_checkpoint_is_set_aside_and_the_one_before_resumes) {
  js_h5_quiet();
  char ref[64], made[64], msg[8192];
  char *ref_argv[] = {(char *)th_jetsim(), "run", (char *)SCENE, "--out", fresh_dir(ref), "--quiet", NULL};
  cr_assert_eq(th_spawn(ref_argv, msg, sizeof msg), 0, "the reference run failed: %s", msg);
  long n;
  double *want = final_state(ref, &n);
  write_two_checkpoints(fresh_dir(made));
  char old[1100], newest[1100];
  path_of(old, sizeof old, made, 1000);
  path_of(newest, sizeof newest, made, 1500);
  const char *kinds[] = {"cut to half its size", "4 KiB of garbage", "a grain id out of range",
                         "a position moved by 1e-5 m"};
  for (int k = 0; k < 4; k++) {
    char dir[64], a[1100], b[1100], aside[1200];
    fresh_dir(dir);
    path_of(a, sizeof a, dir, 1000);
    path_of(b, sizeof b, dir, 1500);
    copy_file(old, a), copy_file(newest, b);
    if (k == 0) truncate_half(b);
    if (k == 1) garbage_in_middle(b);
    if (k == 2) change_first(b, "id", true, 1e6, true);
    if (k == 3) change_first(b, "x", false, 1e-5, false);
    char *argv[] = {(char *)th_jetsim(), "run", (char *)SCENE, "--resume", dir, "--quiet", NULL};
    int rc = th_spawn(argv, msg, sizeof msg);
    cr_expect_eq(rc, 0, "%s: exit %d: %s", kinds[k], rc, msg);
    cr_expect(strstr(msg, "damaged") && strstr(msg, "set aside"), "%s: no warning: %s", kinds[k], msg);
    cr_expect(strstr(msg, "resuming from") && strstr(msg, "checkpoint_000000001000.h5"),
              "%s: must resume from step 1,000: %s", kinds[k], msg);
    snprintf(aside, sizeof aside, "%s.damaged", b);
    cr_expect_eq(access(aside, F_OK), 0, "%s: %s was not set aside", kinds[k], b);
    if (rc != 0) continue;
    long m;
    double *got = final_state(dir, &m);
    cr_expect(m == n && memcmp(got, want, (size_t)(6 * n) * sizeof(double)) == 0,
              "%s: the resumed run does not end as the run that was never interrupted", kinds[k]);
    free(got);
  }
  /* both damaged: a clear stop, exit 4, never a guess */
  char dir[64], a[1100], b[1100];
  fresh_dir(dir);
  path_of(a, sizeof a, dir, 1000);
  path_of(b, sizeof b, dir, 1500);
  copy_file(old, a), copy_file(newest, b);
  garbage_in_middle(a), change_first(b, "v", false, 1e-3, false);
  char *argv[] = {(char *)th_jetsim(), "run", (char *)SCENE, "--resume", dir, "--quiet", NULL};
  int rc = th_spawn(argv, msg, sizeof msg);
  cr_expect_eq(rc, 4, "exit %d: %s", rc, msg);
  cr_expect(strstr(msg, "no intact checkpoint") != NULL, "%s", msg);
  free(want);
}
