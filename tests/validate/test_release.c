/* The jet from one pressed pile, in jetsim and in Debian's liggghts (LIGGGHTS 3.8): preparation
 * and jet dynamics told apart (doc/validation.md, "The jet from one pile").
 * 1. jetsim prepares the quick scene (fill, settle, press, hold) and writes the pile at release
 *    (output.release_state: release.csv and release.data, the ball taken out, before -V0).
 * 2. Both codes release that pile: the same positions and velocities, no contact history in
 *    either, the tube and its bottom as primitive walls, the paper's laws (Hooke with tangential
 *    history, k_t = 0.285714286 k_n as LIGGGHTS writes 2/7, CDT rolling friction), jetsim in
 *    LIGGGHTS' integration scheme with its springs of pairs come apart (kept until the next list
 *    rebuild, contact.apart_springs), the same time step; once with -V0 (H = 20 mm) and once with
 *    H = 0.
 * 3. The same measures on both: the tip by jetsim's DBSCAN search (engine/jet.c) on LIGGGHTS'
 *    positions, L(t), the early V_jet by the jet rule, and E_k(t) = sum m v^2 / 2.
 * Printed beside them, not compared: the whole run's V_jet (contact history kept, jetsim's
 * scheme) and the jet from the pile in jetsim's scheme, which price what the release from a file
 * leaves out. RELEASE_SEEDS=1,2,3 (default 1) repeats it for other piles.
 * Bounds:
 * - the first sample (20 us, about 100 steps): E_k within 1e-12, and at 0.4 ms within 1e-9. The
 *   codes agree to round-off, which the chaos then grows (measured over seeds 1-5: at most 2e-15
 *   at the first sample, 2e-12 at 0.4 ms; the 1 pm nudge: 1e-9 to 1e-6 and 2e-5 to 1e-3); a law or a step
 * that differs shows at once (restitution 0.75 in place of 0.7 alone: 3.4e-2; jetsim's forces at the release
 * not re-evaluated after -V0: 2.6e-3; the springs of pairs come apart dropped at once, jetsim's default: 7e-5
 * on seed 1).
 * - the whole 3 ms: E_k within 0.5 % of its largest value after 0.1 ms, the early V_jet within
 *   1 %, a jet in both or in neither. A pile is chaotic, so the round-off grows; two jetsim runs of
 *   one pile with every grain moved by 1 pm differ by 0.1-1 % over the jet. That run is made and
 *   printed, so that the size of the chaos is measured, not assumed. */

#include <criterion/criterion.h>
#include <math.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "helpers.h"
#include "jet_curve.h"
#include "liggghts_deck.h"
#include "scene.h"

static const char *SCENE = "studies/scenes/quick.scene";

static void run_jetsim(char *const *argv) {
  char msg[8192];
  cr_assert_eq(th_spawn(argv, msg, sizeof msg), 0, "jetsim failed: %s", msg);
}

/* The jet alone, from a pile in init.file form: in LIGGGHTS' scheme (liggghts_scheme), or in
 * jetsim's defaults. */
static void jetsim_jet(const char *csv, const char *out, double height, bool liggghts_scheme) {
  char file[1100], h[64];
  snprintf(file, sizeof file, "init.file=%s", csv);
  snprintf(h, sizeof h, "process.height=%.17g", height);
  char *argv[24] = {
      (char *)th_jetsim(),     "run",   (char *)SCENE,    "--out", (char *)out, "--quiet", "--set",
      "process.start=release", "--set", "init.mode=file", "--set", file,        "--set",   h};
  int n = 14;
  if (liggghts_scheme) {
    char *scheme[] = {TH_LIGGGHTS_SCHEME};
    for (int k = 0; k < TH_LIGGGHTS_SCHEME_N; k++) argv[n++] = "--set", argv[n++] = scheme[k];
  }
  argv[n] = NULL;
  run_jetsim(argv);
}

/* The same pile with every grain moved by 1 pm (5e-9 D, a few hundred thousandths of the stored
 * overlap) along x, the sign alternating: physically the same pile, numerically another. */
static void nudge_csv(const char *in, const char *out) {
  FILE *f = fopen(in, "r"), *g = fopen(out, "w");
  cr_assert(f && g);
  char buf[1024];
  int k = 0;
  while (fgets(buf, sizeof buf, f)) {
    if (buf[0] == '#') continue;
    double v[10];
    cr_assert_eq(sscanf(buf, "%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf", &v[0], &v[1], &v[2], &v[3], &v[4],
                        &v[5], &v[6], &v[7], &v[8], &v[9]),
                 10);
    v[0] += (k++ % 2 ? 1e-12 : -1e-12);
    for (int c = 0; c < 10; c++) fprintf(g, c < 9 ? "%.17g," : "%.17g\n", v[c]);
  }
  fclose(f);
  cr_assert_eq(fclose(g), 0);
}

/* The LIGGGHTS deck: the data file, the scene's materials and walls, gravity, -V0, the jet. */
static void write_deck(const char *path, const char *data, const char *dump, const js_config *cfg, double dt,
                       double skin, double v0) {
  FILE *f = fopen(path, "w");
  cr_assert_not_null(f);
  th_liggghts_preamble(f, data, cfg, dt, skin);
  th_liggghts_release_and_jet(f, cfg, dt, v0, dump);
  cr_assert_eq(fclose(f), 0);
}

TestSuite(release, .timeout = 900);

/* One height of release: jetsim (twice, the grains in two orders) against LIGGGHTS. */
static void compare_at(const char *dir, const char *csv, const char *data, const js_config *cfg,
                       double height, double v_whole) {
  char js_a[1100], js_b[1100], rev[1100], deck[1100], dump[1100], lg_log[1100];
  snprintf(js_a, sizeof js_a, "%s/jetsim-h%g", dir, 1e3 * height);
  snprintf(js_b, sizeof js_b, "%s/jetsim-nudged-h%g", dir, 1e3 * height);
  snprintf(rev, sizeof rev, "%s/release-nudged.csv", dir);
  snprintf(deck, sizeof deck, "%s/in.release-h%g", dir, 1e3 * height);
  snprintf(dump, sizeof dump, "%s/liggghts-h%g.dump", dir, 1e3 * height);
  snprintf(lg_log, sizeof lg_log, "%s/liggghts-h%g.log", dir, 1e3 * height);
  jetsim_jet(csv, js_a, height, true);
  nudge_csv(csv, rev);
  jetsim_jet(rev, js_b, height, true);
  char js_d[1100];
  snprintf(js_d, sizeof js_d, "%s/jetsim-defaults-h%g", dir, 1e3 * height);
  jetsim_jet(csv, js_d, height, false);
  double dt = th_run_attr(js_a, "dt"), v0 = sqrt(2.0 * cfg->gravity * height), D = cfg->grain.diameter;
  write_deck(deck, data, dump, cfg, dt, th_run_attr(js_a, "skin"), v0);
  char msg[8192];
  char *argv[] = {"/usr/bin/liggghts", "-in", deck, "-log", lg_log, "-screen", "none", NULL};
  cr_assert_eq(th_spawn(argv, msg, sizeof msg), 0, "liggghts failed (%s): %s", lg_log, msg);
  jet_curve a = jc_jetsim(js_a), b = jc_jetsim(js_b), l = jc_liggghts(dump, cfg, dt, 1200);
  printf("release from one pile, H = %g mm, dt = %.4g s (%s):\n", 1e3 * height, dt, dir);
  jc_print("jetsim", &a, D), jc_print("jetsim, nudged 1 pm", &b, D), jc_print("LIGGGHTS 3.8", &l, D);
  jc_difference chaos = jc_compare(&a, &b, D), codes = jc_compare(&a, &l, D);
  printf("  jetsim against jetsim nudged:   V_jet %.2f %%, E_k %.2f %%, L %.2f D\n", 100 * chaos.dv,
         100 * chaos.dek, chaos.dL);
  printf("  jetsim against LIGGGHTS:        V_jet %.2f %%, E_k %.2f %%, L %.2f D\n", 100 * codes.dv,
         100 * codes.dek, codes.dL);
  /* what the release from a file leaves out: the contact history, and jetsim's own scheme */
  printf("  V_jet of the whole run (its contact history kept, jetsim's scheme): ");
  printf(isnan(v_whole) ? "-" : "%.4f m/s", v_whole);
  printf("; from the pile in jetsim's scheme: %.4f m/s\n", th_run_attr(js_d, "v_jet_early"));
  static const long at[] = {1, 2, 5, 10, 20}; /* samples every 20 us */
  printf("  E_k relative differences at 20/40/100/200/400 us: nudged");
  for (int q = 0; q < 5; q++) printf(" %.1e", fabs(a.ek[at[q]] - b.ek[at[q]]) / a.ek[at[q]]);
  printf("; LIGGGHTS");
  for (int q = 0; q < 5; q++) printf(" %.1e", fabs(a.ek[at[q]] - l.ek[at[q]]) / a.ek[at[q]]);
  printf("\n");
  cr_expect(isnan(a.v_early) == isnan(l.v_early), "H = %g mm: a jet in both codes or in neither",
            1e3 * height);
  const double first = fabs(a.ek[1] - l.ek[1]) / a.ek[1], at_04 = fabs(a.ek[20] - l.ek[20]) / a.ek[20];
  cr_expect(
      first <= 1e-12 && at_04 <= 1e-9,
      "H = %g mm: E_k differs by %.2e at the first sample (bound 1e-12) and %.2e at 0.4 ms (bound 1e-9)",
      1e3 * height, first, at_04);
  cr_expect(codes.dek <= 0.005, "H = %g mm: E_k differs by %.3f %% (bound 0.5 %%)", 1e3 * height,
            100 * codes.dek);
  cr_expect(!(codes.dv > 0.01), "H = %g mm: V_jet differs by %.2f %% (bound 1 %%)", 1e3 * height,
            100 * codes.dv);
  jc_free(&a), jc_free(&b), jc_free(&l);
}

/* RELEASE_SEEDS (a comma-separated list, default 1) picks the piles: init.seed of the quick scene. */
Test(release, the_jet_from_one_pile_in_jetsim_and_liggghts) {
  long seeds[64];
  const int n_seeds = th_seeds("RELEASE_SEEDS", seeds, 64);
  js_scene scene;
  js_error err = {0};
  cr_assert_eq(js_scene_open(&scene, SCENE, NULL, 0, &err), JS_OK, "%s", err.msg);
  for (int k = 0; k < n_seeds; k++) {
    const long seed = seeds[k];
    char dir[] = "/tmp/jetsim-release-XXXXXX";
    cr_assert_not_null(mkdtemp(dir));
    char prep[256], csv[300], data[300], seed_set[64];
    snprintf(prep, sizeof prep, "%s/prepare", dir);
    snprintf(seed_set, sizeof seed_set, "init.seed=%ld", seed);
    char *argv[] = {(char *)th_jetsim(),       "run",   (char *)SCENE, "--out", prep, "--quiet", "--set",
                    "output.release_state=on", "--set", seed_set,      NULL};
    run_jetsim(argv);
    snprintf(csv, sizeof csv, "%s/release.csv", prep);
    snprintf(data, sizeof data, "%s/release.data", prep);
    printf("seed %ld\n", seed);
    compare_at(dir, csv, data, &scene.cfg, scene.cfg.process.height, th_run_attr(prep, "v_jet_early"));
    compare_at(dir, csv, data, &scene.cfg, 0.0, NAN);
  }
  js_scene_free(&scene);
}
