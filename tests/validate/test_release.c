/* The jet from one pressed pile, in jetsim and in Debian's liggghts (LIGGGHTS 3.8): preparation
 * and jet dynamics told apart (doc/validation.md, "The jet from one pile").
 * 1. jetsim prepares the quick scene (fill, settle, press, hold) and writes the pile at release
 *    (output.release_state: release.csv and release.data, the ball taken out, before -V0).
 * 2. Both codes release that pile: the same positions and velocities, no contact history in
 *    either, the tube and its bottom as primitive walls, the paper's laws (Hooke with tangential
 *    history, k_t = 0.285714286 k_n as LIGGGHTS writes 2/7, CDT rolling friction), jetsim in
 *    LIGGGHTS' integration scheme, the same time step; once with -V0 (H = 20 mm) and once with
 *    H = 0.
 * 3. The same measures on both: the tip by jetsim's DBSCAN search (engine/jet.c) on LIGGGHTS'
 *    positions, L(t), the early V_jet by the jet rule, and E_k(t) = sum m v^2 / 2.
 * Printed beside them, not compared: the whole run's V_jet (contact history kept, jetsim's
 * scheme) and the jet from the pile in jetsim's scheme, which price what the release from a file
 * leaves out. RELEASE_SEEDS=1,2,3 (default 1) repeats it for other piles.
 * Bounds:
 * - the first sample (20 us, about 100 steps): E_k within 3e-4. A law or a step that differs
 *   shows there at once (restitution 0.75 in place of 0.7 alone: 3.4e-2; jetsim's forces at the
 *   release not re-evaluated after -V0: 2.6e-3). What remains between the codes, in the
 *   tangential spring and not found (doc/validation.md), reached 9.5e-5 over seeds 1-5.
 * - the whole 3 ms: E_k within 2 % of its largest value after 0.1 ms, the early V_jet within 10 %
 *   (the seed scatter the studies allow). A pile is chaotic, so later samples differ as much as
 *   two jetsim runs of one pile with every grain moved by 1 pm do; that run is made and printed,
 *   so that the size of the chaos is measured, not assumed. */

#include <criterion/criterion.h>
#include <math.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "h5io.h"
#include "helpers.h"
#include "jet.h"
#include "liggghts_deck.h"
#include "scene.h"

static const char *SCENE = "studies/scenes/quick.scene";

typedef struct {
  long n;
  double *t, *L, *ek;  /* per sample: s after release, m, J */
  double v_early;      /* m/s, NaN if no jet formed */
  double t_early, ek0; /* s; J at release (after the kick) */
} jet_curve;

static void curve_free(jet_curve *c) { free(c->t), free(c->L), free(c->ek); }

static double *read_column(hid_t f, const char *name, long n) {
  double *v = malloc((size_t)n * sizeof(double));
  js_error err = {0};
  cr_assert_not_null(v);
  cr_assert_eq(js_h5_read_doubles(f, name, v, n, 1, &err), JS_OK, "%s", err.msg);
  return v;
}

/* jetsim's own jet series and early V_jet from run.h5. */
static jet_curve jetsim_curve(const char *dir) {
  char path[1024];
  snprintf(path, sizeof path, "%s/run.h5", dir);
  js_error err = {0};
  hid_t f = js_h5_open(path, &err);
  cr_assert(f >= 0, "%s", err.msg);
  jet_curve c = {.n = js_h5_rows(f, "jet/t")};
  cr_assert(c.n > 10, "%s: no jet series", path);
  c.t = read_column(f, "jet/t", c.n), c.L = read_column(f, "jet/L", c.n),
  c.ek = read_column(f, "jet/e_kin", c.n);
  cr_assert_eq(js_h5_get_attr_double(f, "v_jet_early", &c.v_early, &err), JS_OK, "%s", err.msg);
  cr_assert_eq(js_h5_get_attr_double(f, "t_v_jet_early", &c.t_early, &err), JS_OK, "%s", err.msg);
  c.ek0 = c.ek[0];
  H5Fclose(f);
  return c;
}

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
    for (int k = 0; k < 3; k++) argv[n++] = "--set", argv[n++] = scheme[k];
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

/* The LIGGGHTS deck: the data file, the scene's materials and walls, gravity, -V0, a dump every
 * `every` steps. */
static void write_deck(const char *path, const char *data, const char *dump, const js_config *cfg, double dt,
                       double skin, double v0, long every, long steps) {
  FILE *f = fopen(path, "w");
  cr_assert_not_null(f);
  th_liggghts_preamble(f, data, cfg, dt, skin);
  if (v0 > 0) fprintf(f, "velocity all set NULL NULL %.17g sum yes units box\n", -v0);
  th_liggghts_dump_and_run(f, dump, every, steps);
  cr_assert_eq(fclose(f), 0);
}

/* Reads LIGGGHTS' frames and measures them as jetsim measures itself (process.c: the surface
 * reference from the tip at release, then L, the early rule, E_k). */
static jet_curve liggghts_curve(const char *dump, const js_config *cfg, double dt, int n_grains) {
  FILE *f = fopen(dump, "r");
  cr_assert_not_null(f, "%s: no LIGGGHTS output", dump);
  js_particles p = {0};
  js_error err = {0};
  cr_assert_eq(js_particles_alloc(&p, n_grains, &err), JS_OK);
  const js_process_config *pc = &cfg->process;
  const double D = cfg->grain.diameter, eps = pc->dbscan_eps * D,
               axis = pc->axis_radius * 0.5 * cfg->tube.diameter;
  const js_jet_rule rule = {pc->jet_window, pc->jet_clear * D, pc->jet_min_grains};
  js_jet_early early;
  js_jet_early_init(&early);
  jet_curve c = {0};
  long cap = 0, step;
  double z_meniscus = 0;
  char line[1024];
  while (fgets(line, sizeof line, f)) {
    if (strncmp(line, "ITEM: TIMESTEP", 14)) continue;
    cr_assert_eq(fscanf(f, "%ld", &step), 1);
    int n = 0;
    while (fgets(line, sizeof line, f) && strncmp(line, "ITEM: NUMBER", 12)) continue;
    cr_assert_eq(fscanf(f, "%d", &n), 1);
    cr_assert_eq(n, n_grains, "LIGGGHTS lost grains: %d of %d", n, n_grains);
    while (fgets(line, sizeof line, f) && strncmp(line, "ITEM: ATOMS", 11)) continue;
    double ek = 0;
    for (int i = 0; i < n; i++) {
      int id;
      double v[3], r;
      cr_assert_eq(fscanf(f, "%d %lf %lf %lf %lf %lf %lf %lf", &id, &p.x[i][0], &p.x[i][1], &p.x[i][2], &v[0],
                          &v[1], &v[2], &r),
                   8);
      ek +=
          0.5 * cfg->grain.density * 4.0 / 3.0 * M_PI * r * r * r * (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    }
    p.n = n;
    js_jet_tip tip;
    if (c.n == 0) /* the release */
      cr_assert_eq(js_jet_reference(&p, D, eps, pc->dbscan_min_pts, axis, &z_meniscus, &err), JS_OK);
    cr_assert_eq(js_jet_find_tip(&p, z_meniscus, eps, pc->dbscan_min_pts, axis, &tip, &err), JS_OK);
    if (c.n == cap) {
      cap = cap ? 2 * cap : 256;
      c.t = realloc(c.t, (size_t)cap * sizeof(double)), c.L = realloc(c.L, (size_t)cap * sizeof(double));
      c.ek = realloc(c.ek, (size_t)cap * sizeof(double));
      cr_assert(c.t && c.L && c.ek);
    }
    c.t[c.n] = (double)step * dt, c.L[c.n] = tip.tip_z - z_meniscus, c.ek[c.n] = ek;
    js_jet_early_add(&early, &rule, c.t[c.n], c.L[c.n], tip.jet_grains);
    c.n++;
  }
  fclose(f);
  js_particles_free(&p);
  cr_assert(c.n > 10, "%s: too few frames", dump);
  c.v_early = early.v_max, c.t_early = early.t_max, c.ek0 = c.ek[0];
  return c;
}

typedef struct {
  double dv;  /* relative difference of the early V_jet */
  double dek; /* largest |E_k difference| over the samples, relative to E_k's largest value after 0.1 ms */
  double dL;  /* largest |L difference| over the samples, in grain diameters */
} difference;

static difference compare(const jet_curve *a, const jet_curve *b, double D) {
  difference d = {fabs(a->v_early - b->v_early) / a->v_early, 0, 0};
  long n = a->n < b->n ? a->n : b->n;
  double scale = 0;
  for (long k = 0; k < n; k++) {
    cr_assert(fabs(a->t[k] - b->t[k]) < 1e-9, "sample %ld: t %.9g against %.9g", k, a->t[k], b->t[k]);
    if (a->t[k] >= 1e-4) scale = fmax(scale, a->ek[k]);
  }
  for (long k = 0; k < n; k++) {
    if (a->t[k] >= 1e-4) d.dek = fmax(d.dek, fabs(a->ek[k] - b->ek[k]) / scale);
    d.dL = fmax(d.dL, fabs(a->L[k] - b->L[k]) / D);
  }
  return d;
}

static void print_curve(const char *name, const jet_curve *c, double D) {
  printf("  %-22s V_jet %.4f m/s at %.3f ms; L at 1/2/3 ms:", name, c->v_early, 1e3 * c->t_early);
  for (long k = 0; k < c->n; k++)
    if (k == c->n / 3 || k == 2 * c->n / 3 || k == c->n - 1) printf(" %.2f", c->L[k] / D);
  printf(" D; E_k at 0/0.5/1/2 ms:");
  for (long k = 0; k < c->n; k++)
    if (k == 0 || fabs(c->t[k] - 5e-4) < 1e-5 || fabs(c->t[k] - 1e-3) < 1e-5 || fabs(c->t[k] - 2e-3) < 1e-5)
      printf(" %.3e", c->ek[k]);
  printf(" J\n");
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
  long every = lround(fmax(1.0, round(cfg->process.jet_interval / dt))),
       steps = lround(cfg->process.jet_time / dt);
  write_deck(deck, data, dump, cfg, dt, th_run_attr(js_a, "skin"), v0, every, steps);
  char msg[8192];
  char *argv[] = {"/usr/bin/liggghts", "-in", deck, "-log", lg_log, "-screen", "none", NULL};
  cr_assert_eq(th_spawn(argv, msg, sizeof msg), 0, "liggghts failed (%s): %s", lg_log, msg);
  jet_curve a = jetsim_curve(js_a), b = jetsim_curve(js_b), l = liggghts_curve(dump, cfg, dt, 1200);
  printf("release from one pile, H = %g mm, dt = %.4g s (%s):\n", 1e3 * height, dt, dir);
  print_curve("jetsim", &a, D), print_curve("jetsim, nudged 1 pm", &b, D), print_curve("LIGGGHTS 3.8", &l, D);
  difference chaos = compare(&a, &b, D), codes = compare(&a, &l, D);
  printf("  jetsim against jetsim nudged:   V_jet %.2f %%, E_k %.2f %%, L %.2f D\n", 100 * chaos.dv,
         100 * chaos.dek, chaos.dL);
  printf("  jetsim against LIGGGHTS:        V_jet %.2f %%, E_k %.2f %%, L %.2f D\n", 100 * codes.dv,
         100 * codes.dek, codes.dL);
  /* what the release from a file leaves out: the contact history, and jetsim's own scheme */
  printf("  V_jet of the whole run (its contact history kept, jetsim's scheme): ");
  printf(isnan(v_whole) ? "-" : "%.4f m/s", v_whole);
  printf("; from the pile in jetsim's scheme: %.4f m/s\n", th_run_attr(js_d, "v_jet_early"));
  printf("  E_k relative differences at 20/40/100/200/400 us: nudged");
  for (long k = 1; k <= 20; k *= 2) printf(" %.1e", fabs(a.ek[k] - b.ek[k]) / a.ek[k]);
  printf("; LIGGGHTS");
  for (long k = 1; k <= 20; k *= 2) printf(" %.1e", fabs(a.ek[k] - l.ek[k]) / a.ek[k]);
  printf("\n");
  cr_expect(a.v_early > 0 && l.v_early > 0, "a jet in both codes");
  double first = fabs(a.ek[1] - l.ek[1]) / a.ek[1];
  cr_expect(first <= 3e-4, "H = %g mm: E_k at the first sample differs by %.2e (bound 3e-4)", 1e3 * height,
            first);
  cr_expect(codes.dek <= 0.02, "H = %g mm: E_k differs by %.2f %% (bound 2 %%)", 1e3 * height,
            100 * codes.dek);
  cr_expect(codes.dv <= 0.10, "H = %g mm: V_jet differs by %.2f %% (bound 10 %%)", 1e3 * height,
            100 * codes.dv);
  curve_free(&a), curve_free(&b), curve_free(&l);
}

/* RELEASE_SEEDS (a comma-separated list, default 1) picks the piles: init.seed of the quick scene. */
Test(release, the_jet_from_one_pile_in_jetsim_and_liggghts) {
  const char *seeds = getenv("RELEASE_SEEDS") ? getenv("RELEASE_SEEDS") : "1";
  js_scene scene;
  js_error err = {0};
  cr_assert_eq(js_scene_open(&scene, SCENE, NULL, 0, &err), JS_OK, "%s", err.msg);
  for (const char *s = seeds; *s;) {
    char *end;
    long seed = strtol(s, &end, 10);
    cr_assert(end != s && seed > 0, "RELEASE_SEEDS: '%s' is not a list of seeds", seeds);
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
    s = *end == ',' ? end + 1 : end;
  }
  js_scene_free(&scene);
}
