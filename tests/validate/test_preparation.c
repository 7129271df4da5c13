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
#include "pile.h"
#include "scene.h"
#include "sim.h"

static const char *SCENE = "studies/scenes/quick.scene";
/* the ball's STL icosphere (liggghts_deck.h): level 4, its corners at the mean radius, lies within
 * +-0.3 um of the sphere; level 6 (+-0.02 um) stored the same in LIGGGHTS' press within 7 % (mean
 * overlap 0.00359 against 0.00337 D on seed 1) at 17 times the press's cost */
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
  fprintf(f, "compute springs all pair/gran/local id history\nthermo 20000\n");
  for (int s = 0; s < N_STAGES; s++) {
    if (s == 1)
      fprintf(f,
              "fix cad all mesh/surface file %s type 1\n"
              "fix ball all wall/gran " TH_LIGGGHTS_MODEL " mesh n_meshes 1 meshes cad " TH_LIGGGHTS_KEYWORDS
              "\n"
              "fix press all move/mesh mesh cad linear 0 0 %.17g\n",
              stl, -cfg->process.press_speed);
    if (s == 2) fprintf(f, "unfix press\n");
    fprintf(f, "run %.0f\n", steps[s]);
    fprintf(f,
            "dump pairs all local 1 %s/lg-%s-pairs.dump c_springs[1] c_springs[2] c_springs[4] c_springs[5] "
            "c_springs[6]\ndump_modify pairs format \"%%.17g %%.17g %%.17g %%.17g %%.17g\"\n"
            "dump pile all custom 1 %s/lg-%s.dump id x y z vx vy vz omegax omegay omegaz radius "
            "f_history_tube[1] f_history_tube[2] f_history_tube[3] f_history_bottom[1] f_history_bottom[2] "
            "f_history_bottom[3]\ndump_modify pile sort id format \"%%d %%.17g %%.17g %%.17g %%.17g %%.17g "
            "%%.17g %%.17g %%.17g %%.17g %%.17g %%.17g %%.17g %%.17g %%.17g %%.17g %%.17g\"\n"
            "run 0\nundump pairs\nundump pile\n",
            dir, STAGE[s], dir, STAGE[s]);
  }
  fprintf(f, "unfix ball\nunfix cad\nreset_timestep 0\n");
  if (v0 > 0) fprintf(f, "velocity all set NULL NULL %.17g sum yes units box\n", -v0);
  char jet[1100];
  snprintf(jet, sizeof jet, "%s/lg-jet.dump", dir);
  th_liggghts_dump_and_run(f, jet, lround(fmax(1.0, round(cfg->process.jet_interval / dt))),
                           lround(cfg->process.jet_time / dt));
  cr_assert_eq(fclose(f), 0);
}

/* Skips to the line after "ITEM: <item>"; false at the end of the file. */
static bool skip_to(FILE *f, const char *item) {
  char line[1024];
  while (fgets(line, sizeof line, f))
    if (strncmp(line, "ITEM: ", 6) == 0 && strncmp(line + 6, item, strlen(item)) == 0) return true;
  return false;
}

/* LIGGGHTS' pile at the end of stage as init.file CSV and init.history (dir/lg-STAGE.csv and
 * dir/lg-STAGE-history.csv). */
static void convert(const char *dir, const char *stage) {
  char path[1100], csv[1100], hist[1100];
  snprintf(path, sizeof path, "%s/lg-%s.dump", dir, stage);
  snprintf(csv, sizeof csv, "%s/lg-%s.csv", dir, stage);
  snprintf(hist, sizeof hist, "%s/lg-%s-history.csv", dir, stage);
  FILE *in = fopen(path, "r"), *g = fopen(csv, "w"), *h = fopen(hist, "w");
  cr_assert(in && g && h, "%s: no pile from LIGGGHTS", path);
  cr_assert(skip_to(in, "ATOMS"));
  static const char *wall[2] = {"tube", "tube_bottom"};
  for (int i = 0; i < N_GRAINS; i++) {
    int id;
    double v[16];
    cr_assert_eq(fscanf(in, "%d", &id), 1);
    for (int c = 0; c < 16; c++) cr_assert_eq(fscanf(in, "%lf", &v[c]), 1);
    cr_assert_eq(id, i + 1, "%s: not sorted by id", path);
    for (int c = 0; c < 10; c++) fprintf(g, c < 9 ? "%.17g," : "%.17g\n", v[c]);
    for (int w = 0; w < 2; w++) {
      const double *s = v + 10 + 3 * w;
      if (s[0] != 0 || s[1] != 0 || s[2] != 0)
        fprintf(h, "%d,%s,%.17g,%.17g,%.17g\n", id, wall[w], s[0], s[1], s[2]);
    }
  }
  fclose(in);
  cr_assert_eq(fclose(g), 0);
  snprintf(path, sizeof path, "%s/lg-%s-pairs.dump", dir, stage);
  in = fopen(path, "r");
  cr_assert_not_null(in, "%s: no springs from LIGGGHTS", path);
  while (skip_to(in, "NUMBER OF ENTRIES")) {
    long n;
    cr_assert_eq(fscanf(in, "%ld", &n), 1);
    cr_assert(skip_to(in, "ENTRIES"));
    for (long k = 0; k < n; k++) {
      double a, b, s[3];
      cr_assert_eq(fscanf(in, "%lf %lf %lf %lf %lf", &a, &b, &s[0], &s[1], &s[2]), 5);
      fprintf(h, "%ld,%ld,%.17g,%.17g,%.17g\n", lround(a), lround(b), s[0], s[1], s[2]);
    }
  }
  fclose(in);
  cr_assert_eq(fclose(h), 0);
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
  const char *seeds = getenv("PREPARATION_SEEDS") ? getenv("PREPARATION_SEEDS") : "1";
  js_scene scene;
  js_error err = {0};
  cr_assert_eq(js_scene_open(&scene, SCENE, NULL, 0, &err), JS_OK, "%s", err.msg);
  for (const char *s = seeds; *s;) {
    char *end;
    long seed = strtol(s, &end, 10);
    cr_assert(end != s && seed > 0, "PREPARATION_SEEDS: '%s' is not a list of seeds", seeds);
    one_fill(&scene, seed);
    s = *end == ',' ? end + 1 : end;
  }
  js_scene_free(&scene);
}
