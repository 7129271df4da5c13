/* A pile pressed by LIGGGHTS, moved into jetsim with its contact history, jets alike in both
 * codes (doc/validation.md, "A pile with its history"):
 * 1. jetsim prepares the quick scene, its ball of the grains' material pressed to first full contact
 *    + press.beyond (press.mode = contact), and writes the settled pile (output.stage_piles:
 *    settle.data).
 * 2. LIGGGHTS 3.8 reads that pile, brings its ball (an STL icosphere of the grains' material) down
 *    at press.speed from where jetsim's press started, for as long as jetsim's press took, and holds
 *    it still for HOLD_TIME: a pressed pile whose every tangential spring is LIGGGHTS'. It writes the
 *    pile (positions, velocities, spins, the springs of the tube's and the bottom's contacts
 *    from f_history_<wall>) and the grain pairs' springs (compute pair/gran/local id history),
 *    takes the ball out and goes on into the jet: the release with its history.
 * 3. jetsim starts from that pile with its history (init.file, init.history) and without it, in
 *    LIGGGHTS' scheme; LIGGGHTS starts a second time from the same pile without history
 *    (read_data). Once with -V0 (H = 20 mm) and once with H = 0.
 * Bounds, as for the history-free release (test_release.c): with the history, jetsim against
 * LIGGGHTS' own release: E_k within 1e-12 at the first sample (20 us) and, where a jet forms,
 * within 0.5 % over 3 ms, a jet in both or in neither, the early V_jet within 1 %; without it, jetsim against
 * LIGGGHTS without it likewise (jetsim in LIGGGHTS' scheme, contact.apart_springs = until_rebuild: the codes
 * then agree to round-off, doc/validation.md). And the history must be what makes the first pair agree:
 * jetsim without it must lie at least 1e6 times further from LIGGGHTS' own release at the first sample than
 * jetsim with it. HISTORY_SEEDS=1,2,3 (default 1) repeats it for other piles. */

#include <criterion/criterion.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "export.h"
#include "helpers.h"
#include "init.h"
#include "jet_curve.h"
#include "liggghts_deck.h"
#include "liggghts_pile.h"
#include "scene.h"

static const char *SCENE = "studies/scenes/quick.scene";
/* the ball's STL icosphere (liggghts_deck.h): what is compared is the release of whatever pile LIGGGHTS makes
 */
enum { BALL_MESH_LEVEL = 4 };
enum { N_GRAINS = 1200 };
static const double HOLD_TIME = 1e-3; /* s, LIGGGHTS' hold after its press */

static void run_or_fail(char *const *argv, const char *what) {
  char msg[16384];
  cr_assert_eq(th_spawn(argv, msg, sizeof msg), 0, "%s failed: %s", what, msg);
}

/* LIGGGHTS' deck: jetsim's settled pile, LIGGGHTS' press (press_time) and hold, its pile and
 * springs written to dir/pile.dump and dir/pairs.dump, then the release (-v0) and its jet dumped
 * to jet_dump. */
static void write_press_deck(const char *path, const char *dir, const char *data, const char *stl,
                             const js_config *cfg, double dt, double skin, double press_time, double v0,
                             const char *jet_dump) {
  FILE *f = fopen(path, "w");
  cr_assert_not_null(f);
  th_liggghts_preamble(f, data, cfg, dt, skin);
  fputs(TH_LIGGGHTS_SPRINGS_COMPUTE, f);
  th_liggghts_ball_press(f, stl, cfg->process.press_speed);
  fprintf(f, "run %ld\nunfix press\nrun %ld\nunfix ball\nunfix cad\n", lround(press_time / dt),
          lround(HOLD_TIME / dt));
  char pile[1100], pairs[1100];
  snprintf(pile, sizeof pile, "%s/pile.dump", dir);
  snprintf(pairs, sizeof pairs, "%s/pairs.dump", dir);
  th_liggghts_dump_springs(f, pile, pairs);
  fprintf(f, "reset_timestep 0\n");
  th_liggghts_release_and_jet(f, cfg, dt, v0, jet_dump);
  cr_assert_eq(fclose(f), 0);
}

/* The jet alone from a data file, no history: LIGGGHTS' second start from its own pile. */
static void write_jet_deck(const char *path, const char *data, const js_config *cfg, double dt, double skin,
                           double v0, const char *jet_dump) {
  FILE *f = fopen(path, "w");
  cr_assert_not_null(f);
  th_liggghts_preamble(f, data, cfg, dt, skin);
  th_liggghts_release_and_jet(f, cfg, dt, v0, jet_dump);
  cr_assert_eq(fclose(f), 0);
}

/* LIGGGHTS' pile (dir/pile.dump, dir/pairs.dump) as init.file CSV and init.history (dir/pile.csv,
 * dir/pile-history.csv) and as a data file (dir/pile.data); returns the springs' rows. */
static int convert_pile(const char *dir, const js_config *cfg, int *pair_rows) {
  char pile[1100], pairs[1100], csv[1100], hist[1100], data[1100];
  snprintf(pile, sizeof pile, "%s/pile.dump", dir);
  snprintf(pairs, sizeof pairs, "%s/pairs.dump", dir);
  snprintf(csv, sizeof csv, "%s/pile.csv", dir);
  snprintf(hist, sizeof hist, "%s/pile-history.csv", dir);
  const int rows = lp_convert(pile, pairs, csv, hist, N_GRAINS, pair_rows);
  /* the same pile as a data file, for LIGGGHTS' start without history */
  js_particles p = {0};
  js_error err = {0};
  int n = 0;
  cr_assert_eq(js_particles_alloc(&p, N_GRAINS, &err), JS_OK);
  cr_assert_eq(js_init_read_csv(cfg, csv, &p, &n, &err), JS_OK, "%s", err.msg);
  double lo[3], hi[3];
  js_export_tube_box(&p, cfg, lo, hi);
  snprintf(data, sizeof data, "%s/pile.data", dir);
  cr_assert_eq(js_export_lammps_data(data, &p, cfg->grain.density, lo, hi, "LIGGGHTS' pile", &err), JS_OK,
               "%s", err.msg);
  js_particles_free(&p);
  return rows;
}

/* jetsim's jet from LIGGGHTS' pile, in LIGGGHTS' scheme, with its history or without. */
static void jetsim_jet(const char *dir, const char *out, double height, bool with_history) {
  char file[1200], hist[1200], h[64];
  snprintf(file, sizeof file, "init.file=%s/pile.csv", dir);
  snprintf(hist, sizeof hist, "init.history=%s/pile-history.csv", dir);
  snprintf(h, sizeof h, "process.height=%.17g", height);
  char *argv[32] = {
      (char *)th_jetsim(),     "run",   (char *)SCENE,    "--out", (char *)out, "--quiet", "--set",
      "process.start=release", "--set", "init.mode=file", "--set", file,        "--set",   h};
  int n = 14;
  char *scheme[] = {TH_LIGGGHTS_SCHEME};
  for (int k = 0; k < TH_LIGGGHTS_SCHEME_N; k++) argv[n++] = "--set", argv[n++] = scheme[k];
  if (with_history) argv[n++] = "--set", argv[n++] = hist;
  argv[n] = NULL;
  run_or_fail(argv, "jetsim");
}

static double first_sample(const jet_curve *a, const jet_curve *b) {
  return fabs(a->ek[1] - b->ek[1]) / a->ek[1];
}

/* One height: LIGGGHTS' own release against jetsim with the history, and both without it. */
static void release_at(const char *dir, const char *prep, const js_config *cfg, double height, bool first) {
  const double dt = th_run_attr(prep, "dt"), skin = th_run_attr(prep, "skin"), D = cfg->grain.diameter,
               v0 = sqrt(2.0 * cfg->gravity * height);
  char deck[1100], stl[1100], data[1100], own[1100], again[1100], with[1100], without[1100], lg_log[1100];
  snprintf(stl, sizeof stl, "%s/ball.stl", dir);
  snprintf(data, sizeof data, "%s/settle.data", prep);
  snprintf(own, sizeof own, "%s/liggghts-own-h%g.dump", dir, 1e3 * height);
  snprintf(again, sizeof again, "%s/liggghts-again-h%g.dump", dir, 1e3 * height);
  snprintf(with, sizeof with, "%s/jetsim-with-h%g", dir, 1e3 * height);
  snprintf(without, sizeof without, "%s/jetsim-without-h%g", dir, 1e3 * height);
  const double press_time = th_run_attr(prep, "cost_press_time"),
               start_z = th_run_attr(prep, "press_end_z") + cfg->process.press_speed * press_time;
  cr_assert(th_liggghts_ball_stl(stl, cfg->ball.radius, start_z, BALL_MESH_LEVEL));
  snprintf(deck, sizeof deck, "%s/in.press-h%g", dir, 1e3 * height);
  snprintf(lg_log, sizeof lg_log, "%s/liggghts-press-h%g.log", dir, 1e3 * height);
  write_press_deck(deck, dir, data, stl, cfg, dt, skin, press_time, v0, own);
  /* not -screen none: LIGGGHTS' STL reader writes to the screen unchecked (th_spawn reads it) */
  char *press[] = {"/usr/bin/liggghts", "-in", deck, "-log", lg_log, NULL};
  run_or_fail(press, "liggghts (press and own release)");
  int pair_rows = 0, rows = convert_pile(dir, cfg, &pair_rows);
  if (first) printf("  LIGGGHTS' pile: %d contact springs (%d of grain pairs)\n", rows, pair_rows);
  cr_assert(pair_rows > 0, "LIGGGHTS' pile has no springs");
  char pile_data[1100];
  snprintf(pile_data, sizeof pile_data, "%s/pile.data", dir);
  snprintf(deck, sizeof deck, "%s/in.again-h%g", dir, 1e3 * height);
  snprintf(lg_log, sizeof lg_log, "%s/liggghts-again-h%g.log", dir, 1e3 * height);
  write_jet_deck(deck, pile_data, cfg, dt, skin, v0, again);
  char *argv[] = {"/usr/bin/liggghts", "-in", deck, "-log", lg_log, "-screen", "none", NULL};
  run_or_fail(argv, "liggghts (release without history)");
  jetsim_jet(dir, with, height, true);
  jetsim_jet(dir, without, height, false);
  jet_curve l_own = jc_liggghts(own, cfg, dt, N_GRAINS), l_again = jc_liggghts(again, cfg, dt, N_GRAINS),
            j_with = jc_jetsim(with), j_without = jc_jetsim(without);
  printf("release of LIGGGHTS' pile, H = %g mm (%s):\n", 1e3 * height, dir);
  jc_print("LIGGGHTS, its history", &l_own, D), jc_print("jetsim, that history", &j_with, D);
  jc_print("LIGGGHTS, no history", &l_again, D), jc_print("jetsim, no history", &j_without, D);
  jc_difference with_d = jc_compare(&l_own, &j_with, D), without_d = jc_compare(&l_again, &j_without, D);
  const double f_with = first_sample(&l_own, &j_with), f_without = first_sample(&l_again, &j_without),
               f_lost = first_sample(&l_own, &j_without);
  printf("  with the history:    jetsim against LIGGGHTS: V_jet %.2f %%, E_k %.2f %% (first sample %.1e)\n",
         100 * with_d.dv, 100 * with_d.dek, f_with);
  printf("  without it:          jetsim against LIGGGHTS: V_jet %.2f %%, E_k %.2f %% (first sample %.1e)\n",
         100 * without_d.dv, 100 * without_d.dek, f_without);
  printf("  what the history is worth, LIGGGHTS: V_jet %+.2f %% without it, E_k at the first sample %.1e\n",
         100 * (l_again.v_early / l_own.v_early - 1), first_sample(&l_own, &l_again));
  printf("                           jetsim:   V_jet %+.2f %% without it\n",
         100 * (j_without.v_early / j_with.v_early - 1));
  cr_expect(isnan(l_own.v_early) == isnan(j_with.v_early) &&
                isnan(l_again.v_early) == isnan(j_without.v_early),
            "H = %g mm: a jet in both codes or in neither", 1e3 * height);
  cr_expect(f_with <= 1e-12,
            "H = %g mm, with the history: E_k at the first sample differs by %.2e (bound 1e-12)",
            1e3 * height, f_with);
  cr_expect(f_without <= 1e-12, "H = %g mm, without: E_k at the first sample differs by %.2e (bound 1e-12)",
            1e3 * height, f_without);
  /* a pile that forms no jet only creeps: its E_k, a thousandth of a jet's, is no jet to compare */
  if (!isnan(l_own.v_early))
    cr_expect(with_d.dek <= 0.005, "H = %g mm, with the history: E_k differs by %.3f %% (bound 0.5 %%)",
              1e3 * height, 100 * with_d.dek);
  if (!isnan(l_again.v_early))
    cr_expect(without_d.dek <= 0.005, "H = %g mm, without: E_k differs by %.3f %% (bound 0.5 %%)",
              1e3 * height, 100 * without_d.dek);
  cr_expect(!(with_d.dv > 0.01) && !(without_d.dv > 0.01),
            "H = %g mm: V_jet differs by %.2f / %.2f %% (bound 1 %%)", 1e3 * height, 100 * with_d.dv,
            100 * without_d.dv);
  cr_expect(
      f_lost >= 1e6 * fmax(f_with, 1e-17),
      "H = %g mm: the history must carry over: jetsim without it %.1e from LIGGGHTS' release, with it %.1e",
      1e3 * height, f_lost, f_with);
  jc_free(&l_own), jc_free(&l_again), jc_free(&j_with), jc_free(&j_without);
}

TestSuite(history, .timeout = 900);

Test(history, a_pile_pressed_by_liggghts_jets_alike_in_jetsim_with_its_history) {
  long seeds[64];
  const int n_seeds = th_seeds("HISTORY_SEEDS", seeds, 64);
  js_scene scene;
  js_error err = {0};
  cr_assert_eq(js_scene_open(&scene, SCENE, NULL, 0, &err), JS_OK, "%s", err.msg);
  for (int k = 0; k < n_seeds; k++) {
    const long seed = seeds[k];
    char dir[] = "/tmp/jetsim-history-XXXXXX", prep[300], seed_set[64];
    cr_assert_not_null(mkdtemp(dir));
    snprintf(prep, sizeof prep, "%s/prepare", dir);
    snprintf(seed_set, sizeof seed_set, "init.seed=%ld", seed);
    char *argv[] = {(char *)th_jetsim(),
                    "run",
                    (char *)SCENE,
                    "--out",
                    prep,
                    "--quiet",
                    "--set",
                    "output.stage_piles=on",
                    "--set",
                    seed_set,
                    "--set",
                    "press.mode=contact",
                    "--set",
                    "ball.friction=grain",
                    "--set",
                    "ball.rolling_friction=grain",
                    "--set",
                    "jet.time=1e-4",
                    NULL};
    run_or_fail(argv, "jetsim (the preparation)");
    printf("seed %ld\n", seed);
    release_at(dir, prep, &scene.cfg, scene.cfg.process.height, true);
    release_at(dir, prep, &scene.cfg, 0.0, false);
  }
  js_scene_free(&scene);
}
