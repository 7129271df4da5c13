/* libFuzzer target for the files jetsim and jetsweep read: the scene parser (js_scene_open:
 * keys, values, sections, overrides' presets, cross-key checks), the study parser (sw_study_load
 * and sw_study_expand: sections, axes, lists, ranges, zips), a grain file (init.file: the CSV
 * reader, the checks against the walls, the first forces of the grains it gives) and a checkpoint
 * (js_checkpoint_read and js_checkpoint_read_grains: the seal, the fingerprints, counts, ids,
 * shapes). The first byte picks the reader (its value mod 4: scene, study, grains, checkpoint);
 * the rest is the file. A finding is a crash, a sanitizer report or a leak, never a refusal: bad
 * input must end in a js_error. HDF5 itself parses only a checkpoint whose seal matches its
 * bytes, which a mutated file does not (h5io.h): what is fuzzed there is jetsim's own gate.
 *
 * Built by `make fuzz-build` (clang, -fsanitize=fuzzer,address,undefined); run briefly in
 * `make test` (make fuzz-smoke) and for as long as wanted with `make fuzz FUZZ_SECONDS=N`.
 * The seed corpus is studies/ (every .scene and .study file) and tests/fuzz/seeds (a grain file,
 * a sealed checkpoint of 20 grains, the bad inputs found by hand). */

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <limits.h>
#include <stdlib.h>
#include <unistd.h>

#include "checkpoint.h"
#include "h5io.h"
#include "scene.h"
#include "sim.h"
#include "study.h"

/* Inputs are written to DIR/input, in a directory (in memory, /dev/shm) that also holds
 * scenes -> studies/scenes, so that a study's "scene = scenes/quick.scene" is found and its
 * expansion is fuzzed too. Run from the repository's root. */
static char input_path[512];

int LLVMFuzzerInitialize(int *argc, char ***argv) {
  (void)argc, (void)argv;
  js_h5_quiet(); /* a refused file's HDF5 error stack is expected */
  char dir[] = "/dev/shm/jetsim-fuzz-XXXXXX", scenes[PATH_MAX], link[600];
  if (!mkdtemp(dir) || !realpath("studies/scenes", scenes)) {
    perror("fuzz: set-up (run from the repository's root)");
    exit(1);
  }
  snprintf(link, sizeof link, "%s/scenes", dir);
  if (symlink(scenes, link) != 0) {
    perror("fuzz: symlink");
    exit(1);
  }
  snprintf(input_path, sizeof input_path, "%s/input", dir);
  return 0;
}

static int write_input(const uint8_t *data, size_t size) {
  FILE *f = fopen(input_path, "wb");
  if (!f) return -1;
  int ok = fwrite(data, 1, size, f) == size;
  return fclose(f) == 0 && ok ? 0 : -1;
}

/* The configuration the grain and checkpoint readers get: the determinism scene (every effect on)
 * with 20 grains in a small tube, as tests/fuzz/seeds/checkpoint-20-grains was written. */
static js_status seed_scene(js_scene *scene, const char *grains, js_error *err) {
  char file[600];
  snprintf(file, sizeof file, "init.file=%s", grains ? grains : "");
  const char *sets[] = {"init.n_grains=20",   "tube.enabled=on", "tube.diameter=2e-3", "tube.length=5e-3",
                        "grain.friction=0.5", "run.time=1e-4",   "init.mode=file",     file};
  return js_scene_open(scene, "studies/scenes/test-determinism.scene", sets, grains ? 8 : 6, err);
}

static void read_grains(const char *path) {
  js_scene scene;
  js_error err = {0};
  if (seed_scene(&scene, path, &err) != JS_OK) return;
  js_sim sim;
  if (js_sim_create(&sim, &scene.cfg, &err) == JS_OK) (void)js_sim_check_start(&sim, &err);
  js_sim_free(&sim);
  js_scene_free(&scene);
}

static void read_checkpoint(const char *path) {
  js_scene scene;
  js_error err = {0};
  if (seed_scene(&scene, NULL, &err) != JS_OK) return;
  js_sim sim;
  js_series main_series, jet;
  js_series_init_main(&main_series);
  js_series_init_jet(&jet);
  js_series *all[2] = {&main_series, &jet};
  js_run_progress *progress = calloc(1, sizeof *progress);
  if (progress) {
    (void)js_checkpoint_read(path, &scene.cfg, JS_KEYS_PHYSICS, &sim, all, 2, progress, &err);
    js_sim_free(&sim);
    if (js_checkpoint_read_grains(path, &scene.cfg, NULL, &sim, &err) == JS_OK) js_sim_begin(&sim);
    js_sim_free(&sim);
  }
  free(progress);
  js_series_free(&main_series), js_series_free(&jet);
  js_scene_free(&scene);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  if (size < 1) return 0;
  if (write_input(data + 1, size - 1) != 0) return 0;
  const char *path = input_path;
  js_error err = {0};
  switch (data[0] & 3) {
  case 1: {
    sw_study study;
    if (sw_study_load(&study, path, &err) == JS_OK) {
      sw_point *points;
      int n;
      if (sw_study_expand(&study, &points, &n, &err) == JS_OK) sw_points_free(points, n);
      sw_study_free(&study);
    }
    break;
  }
  case 2:
    read_grains(path);
    break;
  case 3:
    read_checkpoint(path);
    break;
  default: {
    js_scene scene;
    if (js_scene_open(&scene, path, NULL, 0, &err) == JS_OK) js_scene_free(&scene);
  }
  }
  return 0;
}
