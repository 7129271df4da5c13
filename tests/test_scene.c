/* Bad input through the command line: each kind of malformed scene or override ends with
 * exit status 2 and one message naming the file, the line and the key. */

#include <criterion/criterion.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "h5io.h"
#include "helpers.h"
#include "keys.h"
#include "preset.h"
#include "scene.h"

typedef struct {
  const char *what, *text, *expect1, *expect2;
} bad_case;

static const bad_case CASES[] = {
    {"unknown key", "[grain]\ndensity = 2500\nyoung = 1e8\n", "scene.scene:3", "grain.young"},
    {"misspelt key", "[grain]\nfricton = 0.3\n", "scene.scene:2", "did you mean grain.friction?"},
    /* what the process needs, refused by info (and so by jetsweep plan) as by run */
    {"process without a ball", "[process]\nenabled = on\n", "scene.scene", "ball.enabled"},
    {"release without a pile", "[process]\nenabled = on\nstart = release\n[ball]\nenabled = on\n",
     "scene.scene", "init.mode = file"},
    {"shared settle of a file",
     "[process]\nenabled = on\n[settle]\nshare_dir = p\n[ball]\nenabled = on\n[init]\nmode = file\nfile = "
     "g.csv\n",
     "scene.scene", "settle.share_dir needs a pile the run makes itself"},
    {"unknown section", "[grains]\ndensity = 2500\n", "scene.scene:2", "grains.density"},
    {"not a number", "[grain]\n\ndensity = heavy\n", "scene.scene:3", "grain.density"},
    {"trailing garbage", "[grain]\ndensity = 2500kg\n", "scene.scene:2", "grain.density"},
    {"negative modulus", "[grain]\nyoungs_modulus = -1e8\n", "scene.scene:2", "grain.youngs_modulus"},
    {"restitution 0", "[grain]\nrestitution = 0\n", "scene.scene:2", "(0, 1]"},
    {"restitution above 1", "[grain]\nrestitution = 1.2\n", "scene.scene:2", "grain.restitution"},
    {"Poisson 0.5", "[grain]\npoisson_ratio = 0.5\n", "scene.scene:2", "(-1, 0.5)"},
    {"Poisson -1", "[grain]\npoisson_ratio = -1\n", "scene.scene:2", "grain.poisson_ratio"},
    {"alias in its section", "[grain]\nE = -5\n", "scene.scene:2", "grain.youngs_modulus"},
    {"alias in a wrong section", "[tube]\nenabled = on\nE = 1e8\n", "scene.scene:3", "tube.E"},
    {"bad bool", "[tube]\nenabled = maybe\n", "scene.scene:2", "tube.enabled"},
    {"bad choice", "[contact]\ncohesion_model = jkr\n", "scene.scene:2", "sjkr2|sjkr"},
    {"whole number", "[init]\nn_grains = 10.5\n", "scene.scene:2", "init.n_grains"},
    {"duplicate key", "[grain]\ndensity = 1\ndensity = 2\n", "scene.scene:3", "given twice"},
    {"malformed line", "[grain]\ndensity 2500\n", "scene.scene:2", "malformed"},
    {"cohesion collapse", "[grain]\ncohesion = 1e6\n", "grain.cohesion", "collapse"},
    {"region without its wall", "[init]\nregion = box\n", "scene.scene", "box.enabled"},
    {"tube narrower than a grain", "[tube]\nenabled = on\ndiameter = 1e-4\n", "scene.scene", "tube.diameter"},
    {"hexadecimal", "[grain]\ndensity = 0x10\n", "scene.scene:2", "grain.density"},
    /* each in its range, together beyond a double: refused at set-up, not at the first step */
    {"overflow at set-up", "[grain]\ndensity = 1e308\n", "grain.density = 1e+308", "not a finite"},
    {"underflow at set-up", "[grain]\ndensity = 1e-300\n", "grain.density = 1e-300", "not a finite"},
    /* a comment past the parser's 199 characters used to end in a key of its own */
    {"line too long",
     "[grain]\n# "
     "xxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxx"
     "xxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxx "
     "density = 9000\n",
     "scene.scene:2", "longer than 199"},
};

/* A valid scene is "[tube]\nenabled = on\n" plus the case's lines (tube cases bring their own). */
static const char *with_tube(char *buf, size_t len, const char *text) {
  if (strstr(text, "[tube]") || strstr(text, "region"))
    snprintf(buf, len, "%s", text);
  else
    snprintf(buf, len, "%s[tube]\nenabled = on\n", text);
  return buf;
}

static int run_info(const char *scene, const char *set, char *msg, int len) {
  char *argv[6] = {(char *)th_jetsim(), "info", (char *)scene, NULL, NULL, NULL};
  if (set) argv[3] = "--set", argv[4] = (char *)set;
  return th_spawn(argv, msg, len);
}

/* Each enum key's words are matched to config.h's values by their order in the key's choices:
 * every word, set by --set, gives the enum value of its name (a word added in the wrong place
 * fails here). */
Test(scene, each_enum_word_sets_the_value_of_its_name) {
  static const struct {
    const char *set;
    int value;
  } words[] = {{"contact.cohesion_model=sjkr2", JS_COHESION_SJKR2},
               {"contact.cohesion_model=sjkr", JS_COHESION_SJKR},
               {"contact.apart_springs=reset", JS_APART_RESET},
               {"contact.apart_springs=until_rebuild", JS_APART_UNTIL_REBUILD},
               {"init.mode=lattice", JS_INIT_LATTICE},
               {"init.mode=file", JS_INIT_FILE},
               {"init.mode=deposit", JS_INIT_DEPOSIT},
               {"init.mode=pour", JS_INIT_POUR},
               {"init.region=tube", JS_REGION_TUBE},
               {"init.region=box", JS_REGION_BOX},
               {"numerics.damping_velocity=predicted", JS_DAMPING_PREDICTED},
               {"numerics.damping_velocity=half", JS_DAMPING_HALF},
               {"numerics.preparation_damping_velocity=predicted", JS_DAMPING_PREDICTED},
               {"numerics.preparation_damping_velocity=half", JS_DAMPING_HALF},
               {"numerics.preset=none", JS_PRESET_NONE},
               {"numerics.preset=fast", JS_PRESET_FAST},
               {"numerics.preset=default", JS_PRESET_DEFAULT},
               {"numerics.preset=converged", JS_PRESET_CONVERGED},
               {"process.start=fill", JS_START_FILL},
               {"process.start=release", JS_START_RELEASE},
               {"press.mode=contact", JS_PRESS_CONTACT},
               {"press.mode=depth", JS_PRESS_DEPTH},
               {"press.mode=force", JS_PRESS_FORCE},
               {"press.mode=overlap", JS_PRESS_OVERLAP},
               {"fall.mode=full", JS_FALL_FULL},
               {"fall.mode=short", JS_FALL_SHORT},
               {"fall.mode=skip", JS_FALL_SKIP},
               {"fall.end=rest", JS_FALL_END_REST},
               {"fall.end=time", JS_FALL_END_TIME}};
  size_t n_enum = 0, n_keys;
  const js_key *keys = js_keys(&n_keys);
  for (size_t i = 0; i < n_keys; i++)
    if (keys[i].type == JS_KEY_ENUM)
      for (const char *c = keys[i].choices; c; c = strchr(c + 1, '|')) n_enum++;
  cr_expect_eq(n_enum, sizeof words / sizeof words[0], "every word of every enum key is listed here");
  for (size_t k = 0; k < sizeof words / sizeof words[0]; k++) {
    js_config cfg;
    js_config_defaults(&cfg);
    char name[64];
    snprintf(name, sizeof name, "%.*s", (int)strcspn(words[k].set, "="), words[k].set);
    const js_key *key = js_key_find(name);
    cr_assert_not_null(key, "%s", name);
    js_error err = {0};
    cr_assert_eq(js_key_set(&cfg, key, strchr(words[k].set, '=') + 1, &err), JS_OK, "%s", err.msg);
    cr_expect_eq(*(const int *)((const char *)&cfg + key->offset), words[k].value, "%s", words[k].set);
  }
}

/* The key table's flags say what the fingerprints and the shared pile do with each key: every
 * output key and run.time change no result, every fall and jet key is read after the preparation
 * only, and both kinds, the press and the grains' material, may differ between points sharing a
 * pile, while the fill, the grains' size, the settle and the ball's size may not. A key added without its
 * flags fails. */
Test(scene, each_keys_flags_match_what_its_section_is) {
  size_t n;
  const js_key *keys = js_keys(&n);
  for (size_t i = 0; i < n; i++) {
    const char *name = keys[i].name;
    const unsigned f = keys[i].flags;
    const bool output = !strncmp(name, "output.", 7) || !strcmp(name, "run.time");
    const bool after =
        !strncmp(name, "fall.", 5) || !strncmp(name, "jet.", 4) || !strcmp(name, "process.height");
    const bool size = !strcmp(name, "grain.diameter") || !strcmp(name, "grain.radius_spread");
    const bool fill = size || !strncmp(name, "init.", 5) || !strncmp(name, "settle.min", 10) ||
                      !strncmp(name, "settle.ke", 9) || !strncmp(name, "tube.", 5) ||
                      !strcmp(name, "ball.radius");
    if (output) cr_expect(f & JS_KEY_NO_RESULT, "%s changes no result", name);
    if (after)
      cr_expect((f & JS_KEY_JET_ONLY) && !(f & JS_KEY_NO_RESULT), "%s is read after the preparation", name);
    if (output || after || !strncmp(name, "press.", 6) || (!strncmp(name, "grain.", 6) && !size))
      cr_expect(f & JS_KEY_PER_POINT, "%s may differ between points sharing a pile", name);
    if (fill)
      cr_expect(!(f & (JS_KEY_PER_POINT | JS_KEY_JET_ONLY | JS_KEY_NO_RESULT)), "%s shapes the pile", name);
  }
}

Test(scene, each_bad_scene_exits_2_naming_file_line_key) {
  for (size_t i = 0; i < sizeof CASES / sizeof CASES[0]; i++) {
    char path[1024], msg[4096], text[1024];
    th_write_file(path, sizeof path, "scene.scene", with_tube(text, sizeof text, CASES[i].text));
    int rc = run_info(path, NULL, msg, sizeof msg);
    cr_expect_eq(rc, 2, "%s: exit %d (%s)", CASES[i].what, rc, msg);
    cr_expect(strstr(msg, CASES[i].expect1) && strstr(msg, CASES[i].expect2),
              "%s: message lacks '%s' / '%s': %s", CASES[i].what, CASES[i].expect1, CASES[i].expect2, msg);
    cr_expect(strncmp(msg, "jetsim: error: ", 15) == 0 && strchr(msg, '\n') == msg + strlen(msg) - 1,
              "%s: not one error line: %s", CASES[i].what, msg);
  }
}

/* 199 characters are read whole; a study's line beyond that is refused at its line, never
 * split into a second line (a sweep list of 300 values was refused as "swept twice" at a line
 * that did not exist). */
Test(scene, long_lines_are_read_whole_or_refused) {
  char path[1024], msg[4096], text[1024];
  char line[200];
  memset(line, 'x', 199), line[0] = '#', line[199] = '\0';
  snprintf(text, sizeof text, "[grain]\n%s\ndensity = 3000\n[tube]\nenabled = on\n", line);
  th_write_file(path, sizeof path, "ok.scene", text);
  cr_expect_eq(run_info(path, NULL, msg, sizeof msg), 0, "a 199-character line: %s", msg);
  char *study = malloc(8192);
  int k = snprintf(study, 8192, "[study]\nname = long\nscene = ok.scene\n[sweep]\nrho = 1");
  for (int v = 2; v <= 300; v++) k += snprintf(study + k, (size_t)(8192 - k), ", %d", v);
  snprintf(study + k, (size_t)(8192 - k), "\n");
  char spath[1024];
  th_write_file(spath, sizeof spath, "long.study", study);
  free(study);
  char jetsweep[1024];
  char *argv[] = {(char *)th_bin("jetsweep", jetsweep, sizeof jetsweep), "plan", spath, NULL};
  cr_expect_eq(th_spawn(argv, msg, sizeof msg), 2, "%s", msg);
  cr_expect(strstr(msg, "long.study:5") && strstr(msg, "longer than 199"), "%s", msg);
}

/* A UTF-8 byte order mark before the first line (some editors write one) is no malformed line. */
Test(scene, a_byte_order_mark_is_accepted) {
  char path[1024], msg[4096];
  th_write_file(path, sizeof path, "bom.scene",
                "\xEF\xBB\xBF[grain]\ndensity = 3000\n[tube]\nenabled = on\n");
  cr_expect_eq(run_info(path, NULL, msg, sizeof msg), 0, "%s", msg);
}

/* A NUL byte inside a value cut it short ("rho = 15\0 00" ran with rho = 15): refused. */
Test(scene, a_nul_byte_is_refused) {
  char path[1024], msg[4096];
  static const char text[] = "[grain]\ndensity = 15\0 00\n[tube]\nenabled = on\n";
  th_write_file(path, sizeof path, "nul.scene", "");
  FILE *f = fopen(path, "wb");
  cr_assert_not_null(f);
  fwrite(text, 1, sizeof text - 1, f);
  fclose(f);
  cr_expect_eq(run_info(path, NULL, msg, sizeof msg), 2, "%s", msg);
  cr_expect(strstr(msg, "nul.scene:2") && strstr(msg, "NUL"), "%s", msg);
}

/* Every path the user gives that names nothing to read is bad input, exit 2, with the path as the
 * program resolved it: a missing scene (run and info), a directory given as the scene, a missing
 * init.file (resolved from the scene's directory), a --resume directory that is not there. */
Test(scene, a_bad_path_exits_2_naming_what_was_looked_for) {
  char msg[4096], cwd[1024], want[1200];
  cr_assert_not_null(getcwd(cwd, sizeof cwd));
  char *run_missing[] = {(char *)th_jetsim(), "run", "no/such.scene", "--out", "/tmp/jetsim-bad-path", NULL};
  cr_expect_eq(th_spawn(run_missing, msg, sizeof msg), 2, "%s", msg);
  snprintf(want, sizeof want, "looked for %s/no/such.scene", cwd);
  cr_expect(strstr(msg, want) && strstr(msg, "No such file"), "%s", msg);
  char *info_dir[] = {(char *)th_jetsim(), "info", "studies/scenes", NULL};
  cr_expect_eq(th_spawn(info_dir, msg, sizeof msg), 2, "%s", msg);
  cr_expect(strstr(msg, "a directory, not a file"), "%s", msg);
  char *no_file[] = {(char *)th_jetsim(),
                     "run",
                     "studies/scenes/test-process.scene",
                     "--set",
                     "init.mode=file",
                     "--set",
                     "init.file=gone.csv",
                     "--out",
                     "/tmp/jetsim-bad-path",
                     "--quiet",
                     NULL};
  cr_expect_eq(th_spawn(no_file, msg, sizeof msg), 2, "%s", msg);
  snprintf(want, sizeof want, "looked for %s/studies/scenes/gone.csv", cwd);
  cr_expect(strstr(msg, want), "%s", msg);
  char *no_dir[] = {(char *)th_jetsim(),  "run", "studies/scenes/test-process.scene", "--resume",
                    "/tmp/jetsim-no/dir", NULL};
  cr_expect_eq(th_spawn(no_dir, msg, sizeof msg), 2, "%s", msg);
  cr_expect(strstr(msg, "--resume names no directory"), "%s", msg);
}

Test(scene, bad_overrides_exit_2) {
  char path[1024], msg[4096];
  th_write_file(path, sizeof path, "ok.scene", "[grain]\ndensity = 2500\n[tube]\nenabled = on\n");
  static const char *sets[][2] = {{"grain.nope=1", "unknown key"},
                                  {"e=2", "grain.restitution"},
                                  {"rho", "expected key=value"},
                                  {"mu_s=-0.1", "grain.friction"}};
  for (int i = 0; i < 4; i++) {
    int rc = run_info(path, sets[i][0], msg, sizeof msg);
    cr_expect_eq(rc, 2, "--set %s: exit %d", sets[i][0], rc);
    cr_expect(strstr(msg, sets[i][1]) != NULL, "--set %s: %s", sets[i][0], msg);
  }
  /* the same key twice (here by alias and by name) keeps neither silently */
  char *argv[] = {(char *)th_jetsim(),  "info", path, "--set", "rho=1000", "--set",
                  "grain.density=2000", NULL};
  cr_expect_eq(th_spawn(argv, msg, sizeof msg), 2, "%s", msg);
  cr_expect(strstr(msg, "grain.density is set twice") != NULL, "%s", msg);
}

/* A misspelt key gets the key it most likely meant, and a name close to none gets no guess. */
Test(scene, a_misspelt_key_names_the_key_it_likely_meant) {
  static const char *const cases[][2] = {
      {"grain.frction", "grain.friction"},  {"friction", "grain.friction"},
      {"process.heigth", "process.height"}, {"numerics.dt_fractoin", "numerics.dt_fraction"},
      {"Grain.Density", "grain.density"},   {"rho2", "grain.density"}};
  char hint[300], want[300];
  for (int i = 0; i < 6; i++) {
    js_key_suggest(cases[i][0], hint, sizeof hint);
    snprintf(want, sizeof want, "; did you mean %s?", cases[i][1]);
    cr_expect_str_eq(hint, want, "%s", cases[i][0]);
  }
  static const char *const far[] = {"zzz", "grain.nope", "output.everything_at_once"};
  for (int i = 0; i < 3; i++) {
    js_key_suggest(far[i], hint, sizeof hint);
    cr_expect_str_eq(hint, "", "%s: %s", far[i], hint);
  }
}

/* jetsim's options in either form, before or after SCENE; numbers out of range are refused. */
Test(scene, options_in_either_form_before_or_after_the_scene) {
  char path[1024], msg[4096];
  th_write_file(path, sizeof path, "ok.scene", "[grain]\ndensity = 2500\n[tube]\nenabled = on\n");
  char *jetsim = (char *)th_jetsim();
  char joined_out[4096], plain_out[4096];
  char *joined[] = {jetsim, "info", "--set=rho=1000", path, NULL};
  cr_expect_eq(th_spawn(joined, joined_out, sizeof joined_out), 0, "%s", joined_out);
  char *apart[] = {jetsim, "info", path, "--set", "rho=1000", NULL};
  cr_expect_eq(th_spawn(apart, msg, sizeof msg), 0, "%s", msg);
  char *plain[] = {jetsim, "info", path, NULL};
  cr_expect_eq(th_spawn(plain, plain_out, sizeof plain_out), 0, "%s", plain_out);
  cr_expect_str_eq(joined_out, msg, "--set=rho=1000 before SCENE is --set rho=1000 after it");
  cr_expect_str_neq(joined_out, plain_out, "the override took effect");
  char *threads[] = {jetsim, "run", path, "--out", "/nonexistent/never", "--threads=4294967297", NULL};
  cr_expect_eq(th_spawn(threads, msg, sizeof msg), 2, "%s", msg);
  cr_expect(strstr(msg, "--threads must be 1..1024: 4294967297") != NULL, "%s", msg);
  char *missing[] = {jetsim, "info", path, "--set", NULL};
  cr_expect_eq(th_spawn(missing, msg, sizeof msg), 2, "%s", msg);
  cr_expect(strstr(msg, "missing value: --set") != NULL, "%s", msg);
  char *run_only[] = {jetsim, "info", path, "--out", "x", NULL};
  cr_expect_eq(th_spawn(run_only, msg, sizeof msg), 2, "%s", msg);
  cr_expect(strstr(msg, "unknown option: --out") != NULL, "%s", msg);
}

Test(scene, aliases_and_overrides_apply) {
  char path[1024];
  th_write_file(path, sizeof path, "a.scene", "E = 630e6\n[grain]\nV = 1\n[tube]\nenabled = on\n");
  js_scene scene;
  js_error err = {0};
  const char *sets[] = {"rho=3000",  "grain.friction=0.3", "D=100e-6", "nu=0.3",
                        "mu_r=0.02", "k_CED=1000",         "e=0.5"};
  cr_assert_eq(js_scene_open(&scene, path, sets, 7, &err), JS_OK, "%s", err.msg);
  const js_grain_config *g = &scene.cfg.grain;
  cr_expect(g->mat.youngs_modulus == 630e6 && g->char_velocity == 1.0 && g->density == 3000);
  cr_expect(g->mat.friction == 0.3 && g->diameter == 100e-6 && g->mat.poisson_ratio == 0.3);
  cr_expect(g->mat.rolling_friction == 0.02 && g->mat.cohesion == 1000 && g->mat.restitution == 0.5);
  cr_expect(strstr(scene.overrides, "grain.density=3000") != NULL, "%s", scene.overrides);
  js_scene_free(&scene);
}

Test(scene, info_prints_the_paper_check_values) {
  /* `jetsim info` on Table 2 grains: k_n = 2917.90 N/m for E = 630 MPa, V = 1 m/s */
  char path[1024], out[8192];
  th_write_file(path, sizeof path, "t2.scene",
                "[grain]\nyoungs_modulus = 100e6\nchar_velocity = 0.62\n[tube]\nenabled = on\n");
  char *argv[] = {(char *)th_jetsim(), "info", path, "--set", "E=630e6", "--set", "V=1", NULL};
  cr_assert_eq(th_spawn(argv, out, sizeof out), 0, "%s", out);
  double kn = 0;
  const char *line = strstr(out, "kn_pp");
  cr_assert_not_null(line, "%s", out);
  cr_assert_eq(sscanf(line, "kn_pp = %lf", &kn), 1);
  cr_expect(kn > 2917.895 && kn < 2917.905, "kn_pp = %.6f", kn);
  static const char *keys[] = {"kn_pw",     "kt_pp", "gamma_n_pp", "m_star_pp",
                               "t_contact", "dt",    "omega_n",    "n_grains"};
  for (size_t k = 0; k < sizeof keys / sizeof keys[0]; k++)
    cr_expect(strstr(out, keys[k]) != NULL, "info lacks %s", keys[k]);
}

Test(scene, a_preset_sets_its_keys_and_explicit_keys_win) {
  char path[1024];
  th_write_file(path, sizeof path, "p.scene", "[numerics]\nskin = 0.3\n[tube]\nenabled = on\n");
  for (int p = 1; p <= 3; p++) {
    const char *const *set = js_preset_assignments((js_preset)p);
    cr_assert_not_null(set);
    const char *names[] = {"", "fast", "default", "converged"};
    char preset[64];
    snprintf(preset, sizeof preset, "numerics.preset=%s", names[p]);
    const char *sets[] = {preset, "numerics.dt_fraction=0.0125"};
    js_scene scene;
    js_error err = {0};
    cr_assert_eq(js_scene_open(&scene, path, sets, 2, &err), JS_OK, "%s", err.msg);
    cr_expect_eq(scene.cfg.numerics.dt_fraction, 0.0125, "an override wins over the preset");
    cr_expect_eq(scene.cfg.numerics.skin, 0.3, "a key of the scene file wins over the preset");
    js_scene_free(&scene);
    /* without them, exactly the preset's values: the same configuration as its assignments */
    cr_assert_eq(js_scene_open(&scene, "studies/scenes/quick.scene", sets, 1, &err), JS_OK, "%s", err.msg);
    const char *spelled[16];
    int n = 0;
    for (; *set && n < 15; set++) spelled[n++] = *set;
    js_scene manual;
    cr_assert_eq(js_scene_open(&manual, "studies/scenes/quick.scene", spelled, n, &err), JS_OK, "%s",
                 err.msg);
    manual.cfg.numerics.preset = scene.cfg.numerics.preset;
    char *a = js_config_text(&scene.cfg, JS_KEYS_ALL), *b = js_config_text(&manual.cfg, JS_KEYS_ALL);
    cr_expect_str_eq(a, b, "%s", names[p]);
    free(a), free(b);
    js_scene_free(&manual);
    js_scene_free(&scene);
  }
}

/* Grains read from a file are checked against the radii that size the cell grid, the skin and
 * dt (grain.diameter, grain.radius_spread): a grain three times too big was read and missed
 * by the neighbour search. */
Test(scene, a_grain_file_radius_outside_the_grain_keys_is_refused) {
  char scene[1024], dir[1024], csv[1100], msg[4096];
  th_write_file(scene, sizeof scene, "file.scene",
                "[grain]\ndiameter = 1e-3\n[init]\nmode = file\nfile = grains.csv\nregion = box\n"
                "[box]\nenabled = on\nzhi = 10e-3\n");
  snprintf(dir, sizeof dir, "%s", scene);
  *strrchr(dir, '/') = '\0';
  snprintf(csv, sizeof csv, "%s/grains.csv", dir);
  FILE *f = fopen(csv, "w");
  cr_assert_not_null(f);
  fputs("0,0,0.001,0,0,0,0,0,0,0.0005\n0,0,0.004,0,0,0,0,0,0,0.0015\n", f);
  fclose(f);
  cr_expect_eq(run_info(scene, NULL, msg, sizeof msg), 2, "%s", msg);
  cr_expect(strstr(msg, "grains.csv:2") && strstr(msg, "grain.radius_spread"), "%s", msg);
  /* the same grain is accepted once the spread allows it */
  cr_expect_eq(run_info(scene, "grain.radius_spread=0.5", msg, sizeof msg), 2, "%s", msg);
  f = fopen(csv, "w");
  cr_assert_not_null(f);
  fputs("0,0,0.001,0,0,0,0,0,0,0.0005\n0,0,0.004,0,0,0,0,0,0,0.00074\n", f);
  fclose(f);
  cr_expect_eq(run_info(scene, "grain.radius_spread=0.5", msg, sizeof msg), 0, "%s", msg);
}

/* Grains a file places beyond a wall, or two at one place, are refused before the first step with
 * exit 2 and the grain named: a grain at z = 1e308 or below the floor once ran to exit 0 with a
 * run.h5, a grain outside the tube stopped at a guard (exit 3), two at one place ended as "position
 * is -nan" at step 51. A scene too large for the machine stops with exit 5 and the estimate instead
 * of being killed by the kernel's out-of-memory killer. */
Test(scene, file_grains_beyond_a_wall_or_at_one_place_and_a_scene_too_large_are_refused) {
  char scene[1024], dir[1024], csv[1100], msg[4096];
  th_write_file(scene, sizeof scene, "tube.scene",
                "[tube]\nenabled = on\ndiameter = 4e-3\nlength = 10e-3\n[init]\nmode = file\nfile = g.csv\n"
                "[run]\ntime = 1e-5\n");
  snprintf(dir, sizeof dir, "%s", scene);
  *strrchr(dir, '/') = '\0';
  snprintf(csv, sizeof csv, "%s/g.csv", dir);
  const struct {
    const char *grains, *says;
  } cases[] = {
      {"0,0,1e-3,0,0,0\n0,0,1e308,0,0,0\n", "outside the length of the wall 'tube'"},
      {"0,0,1e-3,0,0,0\n0,0,-1e-3,0,0,0\n", "grain 2 (x = 0, 0, -0.001 m) lies"},
      {"0,0,1e-3,0,0,0\n3e-3,0,2e-3,0,0,0\n", "through the wall 'tube'"},
      {"0,0,1e-3,0,0,0\n1.99e-3,0,15e-3,0,0,0\n", "above the top, outside the radius of the wall 'tube'"},
      {"0,0,1e-3,0,0,0\n0,0,1e-3,0,0,0\n", "at the start, grain"}};
  for (size_t k = 0; k < sizeof cases / sizeof cases[0]; k++) {
    FILE *f = fopen(csv, "w");
    cr_assert_not_null(f);
    fputs(cases[k].grains, f);
    fclose(f);
    char out[1200];
    snprintf(out, sizeof out, "%s/out%zu", dir, k);
    char *argv[] = {(char *)th_jetsim(), "run", scene, "--out", out, "--quiet", NULL};
    cr_expect_eq(th_spawn(argv, msg, sizeof msg), 2, "%s: %s", cases[k].says, msg);
    cr_expect(strstr(msg, cases[k].says) != NULL, "expected '%s': %s", cases[k].says, msg);
  }
  /* a stream above the open top, within the radius, falls in: accepted */
  FILE *f = fopen(csv, "w");
  cr_assert_not_null(f);
  fputs("0,0,1e-3,0,0,0\n1e-3,0,15e-3,0,0,-0.5\n", f);
  fclose(f);
  char *info[] = {(char *)th_jetsim(), "info", scene, NULL};
  cr_expect_eq(th_spawn(info, msg, sizeof msg), 0, "a grain falling into the tube: %s", msg);
  char *argv[] = {(char *)th_jetsim(), "info", "studies/scenes/quick.scene", "--set",
                  "init.n_grains=1e8", NULL};
  cr_expect_eq(th_spawn(argv, msg, sizeof msg), 5, "%s", msg);
  cr_expect(strstr(msg, "100000000 grains need about") && strstr(msg, "GiB"), "%s", msg);
}

/* Values each within their key's range can still give no contact law together (E = 1e300 Pa and
 * rho = 1e-300 kg/m^3 make k_n 0): the message names the keys and the values the user wrote, not
 * only the derived quantity. */
Test(scene, keys_that_give_no_contact_law_are_named) {
  char msg[4096];
  char *argv[] = {(char *)th_jetsim(), "info", "studies/scenes/quick.scene", "--set", "E=1e300", "--set",
                  "rho=1e-300",        NULL};
  cr_expect_eq(th_spawn(argv, msg, sizeof msg), 2, "%s", msg);
  cr_expect(strstr(msg, "grain.youngs_modulus = 1e+300 Pa") && strstr(msg, "grain.density = 1e-300"), "%s",
            msg);
}

/* output.series_interval is checked against run.time in a plain run; the process, which
 * leaves run.time unused, takes a series interval longer than it. */
Test(scene, series_interval_is_checked_against_run_time_only_in_plain_runs) {
  char path[1024], msg[4096];
  th_write_file(
      path, sizeof path, "s.scene",
      "[run]\ntime = 1e-4\n[output]\nseries_interval = 1e-3\n[tube]\nenabled = on\n[ball]\nenabled = on\n");
  cr_expect_eq(run_info(path, NULL, msg, sizeof msg), 2, "%s", msg);
  cr_expect(strstr(msg, "output.series_interval") != NULL, "%s", msg);
  cr_expect_eq(run_info(path, "process.enabled=on", msg, sizeof msg), 0, "%s", msg);
}

/* A run's threads wait passively unless the environment chose a policy (doc/benchmarks.md,
 * "Sharing the machine"): jetsim sets OMP_WAIT_POLICY and executes itself again, and run.h5
 * records the policy and the thread count the run had. */
static void run_with_policy(const char *policy, const char *expect) {
  char scene[1024], dir[1100], h5[1200], msg[4096];
  th_write_file(scene, sizeof scene, "p.scene",
                "[tube]\nenabled = on\n[init]\nn_grains = 8\n[run]\ntime = 1e-5\n");
  snprintf(dir, sizeof dir, "%s.out-%s", scene, policy ? policy : "none");
  char *const argv[] = {(char *)th_jetsim(), "run", scene, "--out", dir, "--threads", "2", "--quiet", NULL};
  if (policy) /* this test's own process (Criterion forks one per test): the child inherits it */
    setenv("OMP_WAIT_POLICY", policy, 1);
  else
    unsetenv("OMP_WAIT_POLICY");
  cr_assert_eq(th_spawn(argv, msg, sizeof msg), 0, "%s", msg);
  snprintf(h5, sizeof h5, "%s/run.h5", dir);
  js_error err = {0};
  hid_t f = js_h5_open(h5, &err);
  cr_assert(f >= 0, "%s", err.msg);
  char *got = NULL;
  long threads = 0;
  cr_assert_eq(js_h5_get_attr_string(f, "omp_wait_policy", &got, &err), JS_OK, "%s", err.msg);
  cr_assert_eq(js_h5_get_attr_long(f, "threads", &threads, &err), JS_OK, "%s", err.msg);
  H5Fclose(f);
  cr_expect_str_eq(got, expect);
  cr_expect_eq(threads, 2);
  free(got);
}

Test(scene, threads_wait_passively_unless_the_user_chose_a_policy) {
  run_with_policy(NULL, "passive");
  run_with_policy("active", "active");
}
