/* The preparation in both codes on one protocol, stage by stage (doc/validation.md, "The
 * preparation in both codes"):
 * 1. jetsim runs the quick scene's whole process in LIGGGHTS' scheme (TH_LIGGGHTS_SCHEME, and the
 *    preparation at the jet's step, t_c/50), its ball of the grains' material pressed to first full
 *    contact + press.beyond and then held still (press.mode = contact), and writes the pile at the
 *    end of each stage (output.stage_piles) and at the release.
 * 2. LIGGGHTS 3.8 starts from the same fill (jetsim's lattice at t = 0, engine/export.c) with the
 *    same laws and step, and runs the same protocol stage by stage, each as many steps as jetsim's
 *    took: the settle; the press, its ball an STL icosphere (the grains' material) coming down at
 *    press.speed from where jetsim's started; the hold, the ball still; the release (the ball out,
 *    -V0) and the jet. It writes the pile and its contact springs at each stage's end.
 * 3. Both codes' piles are measured alike (jetsim's own measures, engine/pile.c, on each pile read
 *    back with its springs): packing fraction, contacts per grain, mean and largest overlap, the
 *    normal and tangential elastic energy, the ball's load; then the jet of each.
 * The two codes follow each other to round-off for a while; a pile is chaotic, so by the end of a
 * settle they are two piles of one protocol, and one pile is no measurement of what a protocol
 * stores: over seeds 1-10 the mean overlap after the press was 0.0019-0.0057 D in jetsim, 0.0007-0.0048 D
 * in LIGGGHTS (doc/validation.md, "The preparation in both codes", compares the means). What
 * one pile can show is asserted, with bounds from seeds 1-10: at the end of every stage the
 * packing fraction within 0.01 (measured: at most 0.0096 apart); after the settle, before any
 * ball, the contacts per grain within 20 % (15.5 %) and the mean overlap and the normal elastic
 * energy within 50 % (40 %); after the press the contacts follow what a pile kept, as the
 * overlaps do, and are compared over seeds only;
 * and a jet in both whole runs. PREPARATION_SEEDS=1,2,3 (default 1) repeats it for other fills. */

#include <criterion/criterion.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "export.h"
#include "helpers.h"
#include "jet_curve.h"
#include "liggghts_deck.h"
#include "liggghts_pile.h"
#include "pile.h"
#include "scene.h"
#include "sim.h"

static const char *SCENE = "studies/scenes/quick.scene";
/* the ball's STL icosphere (liggghts_deck.h): level 4, its corners at the mean radius, lies within
 * +-0.3 um of the sphere; level 6 (+-0.02 um) stored the same in LIGGGHTS' press within 1.4 % (mean
 * overlap 0.00359 against 0.00364 D on seed 1) at 17 times the press's cost */
enum { BALL_MESH_LEVEL = 4 };
enum { N_GRAINS = 1200, N_STAGES = 3 };
static const char *const STAGE[N_STAGES] = {"settle", "press", "hold"};

static void run_or_fail(char *const *argv, const char *what) {
  char msg[16384];
  cr_assert_eq(th_spawn(argv, msg, sizeof msg), 0, "%s failed: %s", what, msg);
}

/* What both codes' piles are measured by. */
typedef struct {
  double packing, contacts_per_grain, overlap_mean, overlap_max; /* -, -, D, D */
  double normal_energy, tangential_energy;                       /* per grain, in m g D */
  double ball_load;                                              /* pile weights (0: no ball) */
} pile_measure;

/* Reads csv with its springs (hist) into a sim of the scene, the ball at ball_z (NaN: none), and
 * measures it. */
static pile_measure measure(const js_config *scene_cfg, const char *csv, const char *hist, double ball_z) {
  js_config cfg = *scene_cfg;
  cfg.process.enabled = false; /* the walls as they stand: the ball at ball_z, still */
  cfg.init.mode = JS_INIT_FILE;
  snprintf(cfg.init.file, sizeof cfg.init.file, "%s", csv);
  snprintf(cfg.init.history, sizeof cfg.init.history, "%s", hist);
  cfg.ball.enabled = !isnan(ball_z);
  cfg.ball.center_z = ball_z;
  /* a measure, not a run: a grain a press drove deep into the wedge between ball and tube (LIGGGHTS
   * let one reach 0.25 R on seed 9) is measured, not refused as a start */
  cfg.numerics.max_overlap = 1.0;
  js_sim sim;
  js_error err = {0};
  cr_assert_eq(js_sim_create(&sim, &cfg, &err), JS_OK, "%s: %s", csv, err.msg);
  pile_measure m = {.packing = js_pile_packing_fraction(&sim)};
  js_pile_overlaps(&sim, &m.overlap_mean, &m.overlap_max);
  const double unit = js_pile_rest_energy_unit(&cfg), kn = sim.d.pp_mean.kn, kt = sim.d.pp_mean.kt;
  long contacts = 0;
  double en = 0, et = 0, weight = 0;
  for (int i = 0; i < sim.p.n; i++) {
    weight += sim.p.mass[i] * cfg.gravity;
    for (int k = sim.nb.row_start[i]; k < sim.nb.row_start[i + 1]; k++) {
      const double delta = js_pair_overlap(&sim.p, i, sim.nb.partner[k]);
      if (delta <= 0) continue;
      const double *s = sim.nb.hist[k].shear;
      contacts++, en += 0.5 * kn * delta * delta, et += 0.5 * kt * (s[0] * s[0] + s[1] * s[1] + s[2] * s[2]);
    }
  }
  m.contacts_per_grain = 2.0 * contacts / sim.p.n;
  m.normal_energy = en / sim.p.n / unit, m.tangential_energy = et / sim.p.n / unit;
  js_wall *ball = cfg.ball.enabled ? js_pile_wall(&sim, "ball") : NULL;
  m.ball_load = ball ? ball->force[2] / weight : 0.0;
  js_sim_free(&sim);
  return m;
}

/* The LIGGGHTS deck: the fill, then each stage as many steps as jetsim's took, the pile and its
 * springs dumped at each stage's end (run 0's set-up updates no spring), then the release and jet. */
static void write_deck(const char *path, const char *dir, const char *data, const char *stl,
                       const js_config *cfg, double dt, double skin, const double steps[N_STAGES],
                       double v0) {
  FILE *f = fopen(path, "w");
  cr_assert_not_null(f);
  th_liggghts_preamble(f, data, cfg, dt, skin);
  fputs(TH_LIGGGHTS_SPRINGS_COMPUTE "thermo 20000\n", f);
  for (int s = 0; s < N_STAGES; s++) {
    if (s == 1) th_liggghts_ball_press(f, stl, cfg->process.press_speed);
    if (s == 2) fprintf(f, "unfix press\n");
    fprintf(f, "run %.0f\n", steps[s]);
    char pile[1100], pairs[1100];
    snprintf(pile, sizeof pile, "%s/lg-%s.dump", dir, STAGE[s]);
    snprintf(pairs, sizeof pairs, "%s/lg-%s-pairs.dump", dir, STAGE[s]);
    th_liggghts_dump_springs(f, pile, pairs);
  }
  fprintf(f, "unfix ball\nunfix cad\nreset_timestep 0\n");
  char jet[1100];
  snprintf(jet, sizeof jet, "%s/lg-jet.dump", dir);
  th_liggghts_release_and_jet(f, cfg, dt, v0, jet);
  cr_assert_eq(fclose(f), 0);
}

/* LIGGGHTS' pile at the end of stage as init.file CSV and init.history (dir/lg-STAGE.csv and
 * dir/lg-STAGE-history.csv). */
static void convert(const char *dir, const char *stage) {
  char pile[1100], pairs[1100], csv[1100], hist[1100];
  snprintf(pile, sizeof pile, "%s/lg-%s.dump", dir, stage);
  snprintf(pairs, sizeof pairs, "%s/lg-%s-pairs.dump", dir, stage);
  snprintf(csv, sizeof csv, "%s/lg-%s.csv", dir, stage);
  snprintf(hist, sizeof hist, "%s/lg-%s-history.csv", dir, stage);
  int pair_rows;
  lp_convert(pile, pairs, csv, hist, N_GRAINS, &pair_rows);
}

static void print_row(const char *code, const char *stage, const pile_measure *m) {
  printf("  %-8s %-6s  packing %.4f  contacts/grain %.3f  overlap mean %.5f max %.4f D  elastic n %.3e t "
         "%.3e m g D"
         "  ball load %.2f W\n",
         code, stage, m->packing, m->contacts_per_grain, m->overlap_mean, m->overlap_max, m->normal_energy,
         m->tangential_energy, m->ball_load);
}

static double rel(double a, double b) { return fabs(a - b) / fmax(fabs(a), fabs(b)); }

/* The jetsim keys of this protocol: LIGGGHTS' scheme throughout, its step in every stage, a ball
 * of the grains' material held still after the press, the piles written at each stage's end. */
static const char *const PROTOCOL[] = {TH_LIGGGHTS_SCHEME,
                                       "numerics.preparation_damping_velocity=half",
                                       "numerics.preparation_dt_fraction=0.02",
                                       "press.mode=contact",
                                       "ball.friction=grain",
                                       "ball.rolling_friction=grain",
                                       "output.stage_piles=on",
                                       "output.release_state=on",
                                       NULL};

static void one_fill(const js_scene *scene, long seed) {
  const js_config *cfg = &scene->cfg;
  char dir[] = "/tmp/jetsim-preparation-XXXXXX", js[300], seed_set[64];
  cr_assert_not_null(mkdtemp(dir));
  snprintf(js, sizeof js, "%s/jetsim", dir);
  snprintf(seed_set, sizeof seed_set, "init.seed=%ld", seed);
  char *argv[48] = {(char *)th_jetsim(), "run", (char *)SCENE, "--out", js, "--quiet", "--set", seed_set};
  int n = 8;
  for (int k = 0; PROTOCOL[k]; k++) argv[n++] = "--set", argv[n++] = (char *)PROTOCOL[k];
  argv[n] = NULL;
  run_or_fail(argv, "jetsim (the whole protocol)");
  /* the fill, as jetsim made it */
  js_config fill_cfg = *cfg;
  fill_cfg.init.seed = seed;
  js_sim sim;
  js_error err = {0};
  cr_assert_eq(js_sim_create(&sim, &fill_cfg, &err), JS_OK, "%s", err.msg);
  double lo[3], hi[3];
  char data[1100], stl[1100], deck[1100], log[1100];
  js_export_tube_box(&sim.p, cfg, lo, hi);
  snprintf(data, sizeof data, "%s/fill.data", dir);
  cr_assert_eq(js_export_lammps_data(data, &sim.p, cfg->grain.density, lo, hi, "jetsim's fill", &err), JS_OK);
  js_sim_free(&sim);
  const double dt = th_run_attr(js, "dt"), v0 = th_run_attr(js, "v0");
  cr_assert(fabs(th_run_attr(js, "dt_preparation") / dt - 1) < 1e-12, "one step in every stage");
  const double steps[N_STAGES] = {th_run_attr(js, "cost_settle_steps"), th_run_attr(js, "cost_press_steps"),
                                  th_run_attr(js, "cost_hold_steps")};
  const double end_z = th_run_attr(js, "press_end_z"),
               start_z = end_z + cfg->process.press_speed * th_run_attr(js, "cost_press_time"),
               lg_end_z = start_z - cfg->process.press_speed * steps[1] * dt;
  snprintf(stl, sizeof stl, "%s/ball.stl", dir);
  cr_assert(th_liggghts_ball_stl(stl, cfg->ball.radius, start_z, BALL_MESH_LEVEL));
  snprintf(deck, sizeof deck, "%s/in.preparation", dir);
  snprintf(log, sizeof log, "%s/liggghts.log", dir);
  write_deck(deck, dir, data, stl, cfg, dt, th_run_attr(js, "skin"), steps, v0);
  char *largv[] = {"/usr/bin/liggghts", "-in", deck, "-log", log, NULL};
  run_or_fail(largv, "liggghts (the whole protocol)");
  printf("seed %ld: %.0f / %.0f / %.0f steps (settle / press / hold), the ball from %.4f to %.4f mm (%s)\n",
         seed, steps[0], steps[1], steps[2], 1e3 * start_z, 1e3 * end_z, dir);
  for (int s = 0; s < N_STAGES; s++) {
    char csv[1100], hist[1100];
    convert(dir, STAGE[s]);
    const double ball_z = s == 0 ? NAN : end_z;
    snprintf(csv, sizeof csv, "%s/%s.csv", js, STAGE[s]);
    snprintf(hist, sizeof hist, "%s/%s-history.csv", js, STAGE[s]);
    const pile_measure a = measure(cfg, csv, hist, ball_z);
    snprintf(csv, sizeof csv, "%s/lg-%s.csv", dir, STAGE[s]);
    snprintf(hist, sizeof hist, "%s/lg-%s-history.csv", dir, STAGE[s]);
    const pile_measure b = measure(cfg, csv, hist, s == 0 ? NAN : lg_end_z);
    print_row("jetsim", STAGE[s], &a), print_row("LIGGGHTS", STAGE[s], &b);
    cr_expect(fabs(a.packing - b.packing) <= 0.01, "%s: packing fraction %.4f against %.4f", STAGE[s],
              a.packing, b.packing);
    if (s == 0) {
      cr_expect(rel(a.contacts_per_grain, b.contacts_per_grain) <= 0.20,
                "settle: contacts per grain %.3f against %.3f", a.contacts_per_grain, b.contacts_per_grain);
      cr_expect(rel(a.overlap_mean, b.overlap_mean) <= 0.5, "settle: mean overlap %.3g against %.3g D",
                a.overlap_mean, b.overlap_mean);
      cr_expect(rel(a.normal_energy, b.normal_energy) <= 0.5,
                "settle: normal elastic energy %.3g against %.3g", a.normal_energy, b.normal_energy);
    }
  }
  char jet[1100];
  snprintf(jet, sizeof jet, "%s/lg-jet.dump", dir);
  jet_curve lj = jc_liggghts(jet, cfg, dt, N_GRAINS), jj = jc_jetsim(js);
  jc_print("jetsim, whole run", &jj, cfg->grain.diameter),
      jc_print("LIGGGHTS, whole run", &lj, cfg->grain.diameter);
  cr_expect(jj.v_early > 0 && lj.v_early > 0, "a jet in both codes");
  jc_free(&lj), jc_free(&jj);
}

TestSuite(preparation, .timeout = 1200);

Test(preparation, one_protocol_stage_by_stage_in_jetsim_and_liggghts) {
  long seeds[64];
  const int n_seeds = th_seeds("PREPARATION_SEEDS", seeds, 64);
  js_scene scene;
  js_error err = {0};
  cr_assert_eq(js_scene_open(&scene, SCENE, NULL, 0, &err), JS_OK, "%s", err.msg);
  for (int k = 0; k < n_seeds; k++) {
    const long seed = seeds[k];
    one_fill(&scene, seed);
  }
  js_scene_free(&scene);
}
