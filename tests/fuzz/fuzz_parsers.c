/* libFuzzer target for the two input parsers a user writes to: the scene parser
 * (js_scene_open: keys, values, sections, overrides' presets, cross-key checks) and the
 * study parser (sw_study_load and sw_study_expand: sections, axes, lists, ranges, zips).
 * The first byte picks the parser; the rest is the file. A finding is a crash, a sanitizer
 * report or a leak, never a refusal: bad input must end in a js_error.
 *
 * Built by `make fuzz-build` (clang, -fsanitize=fuzzer,address,undefined); run briefly in
 * `make test` (make fuzz-smoke) and for as long as wanted with `make fuzz FUZZ_SECONDS=N`.
 * The seed corpus is studies/ (every .scene and .study file). */

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <limits.h>
#include <stdlib.h>
#include <unistd.h>

#include "scene.h"
#include "study.h"

/* Inputs are written to DIR/input, in a directory (in memory, /dev/shm) that also holds
 * scenes -> studies/scenes, so that a study's "scene = scenes/quick.scene" is found and its
 * expansion is fuzzed too. Run from the repository's root. */
static char input_path[512];

int LLVMFuzzerInitialize(int *argc, char ***argv) {
  (void)argc, (void)argv;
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

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  if (size < 1) return 0;
  if (write_input(data + 1, size - 1) != 0) return 0;
  const char *path = input_path;
  js_error err = {0};
  if (data[0] & 1) {
    sw_study study;
    if (sw_study_load(&study, path, &err) == JS_OK) {
      sw_point *points;
      int n;
      if (sw_study_expand(&study, &points, &n, &err) == JS_OK) sw_points_free(points, n);
      sw_study_free(&study);
    }
  } else {
    js_scene scene;
    if (js_scene_open(&scene, path, NULL, 0, &err) == JS_OK) js_scene_free(&scene);
  }
  return 0;
}
