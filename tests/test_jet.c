/* The jet tip detector: DBSCAN against scikit-learn's on the same points (same labels up to
 * renumbering), and the tip of a synthetic jet with dispersed grains above it. */

#include <criterion/criterion.h>
#include <gsl/gsl_rng.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "helpers.h"
#include "jet.h"

enum { N_COLUMN = 3000, N_SPRAY = 300 };

/* A granular column (radius 1 mm, 0..3 mm), a thin jet on its axis up to 5 mm, and spray:
 * isolated grains and small clumps above and around it. Units: m, grain spacing ~200 um. */
static int synthetic(js_vec3 *x, gsl_rng *rng, double jet_top) {
  int n = 0;
  for (int i = 0; i < N_COLUMN; i++) {
    double r = 1e-3 * sqrt(gsl_rng_uniform(rng)), a = 2 * M_PI * gsl_rng_uniform(rng);
    x[n][0] = r * cos(a), x[n][1] = r * sin(a), x[n][2] = 3e-3 * gsl_rng_uniform(rng);
    n++;
  }
  for (double z = 3e-3; z <= jet_top; z += 150e-6) /* the jet: a chain of 3 grains a layer */
    for (int k = 0; k < 3; k++) {
      x[n][0] = 1e-4 * cos(2 * M_PI * k / 3), x[n][1] = 1e-4 * sin(2 * M_PI * k / 3), x[n][2] = z;
      n++;
    }
  for (int i = 0; i < N_SPRAY; i++) { /* dispersed grains well apart (mean spacing >> eps) */
    x[n][0] = 4e-3 * (gsl_rng_uniform(rng) - 0.5), x[n][1] = 4e-3 * (gsl_rng_uniform(rng) - 0.5);
    x[n][2] = jet_top + 0.5e-3 + 8e-3 * gsl_rng_uniform(rng);
    n++;
  }
  for (int c = 0; c < 3; c++) /* 3x3 plates of 9 grains on the axis above the tip: small clusters */
    for (int k = 0; k < 9; k++) {
      x[n][0] = 1e-4 * (k % 3), x[n][1] = 1e-4 * (k / 3), x[n][2] = jet_top + (1 + c) * 1.5e-3;
      n++;
    }
  return n;
}

Test(jet, dbscan_matches_scikit_learn) {
  gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
  gsl_rng_set(rng, 5);
  js_vec3 *x = malloc(20000 * sizeof(js_vec3));
  int n = synthetic(x, rng, 5e-3);
  char path[1024];
  th_write_file(path, sizeof path, "points.csv", "");
  FILE *f = fopen(path, "w");
  for (int i = 0; i < n; i++) fprintf(f, "%.17g,%.17g,%.17g\n", x[i][0], x[i][1], x[i][2]);
  fclose(f);
  static const double eps[] = {150e-6, 250e-6, 400e-6};
  static const int min_pts[] = {3, 5, 10};
  for (int c = 0; c < 3; c++) {
    int *ours = malloc((size_t)n * sizeof(int));
    js_error err = {0};
    int k = js_dbscan(x, n, eps[c], min_pts[c], ours, &err);
    cr_assert(k > 0, "%s", err.msg);
    char e_text[32], m_text[16];
    snprintf(e_text, sizeof e_text, "%.17g", eps[c]);
    snprintf(m_text, sizeof m_text, "%d", min_pts[c]);
    char *argv[] = {"/usr/bin/python3", "tests/dbscan_sklearn.py", path, e_text, m_text, NULL};
    char *out = malloc(1 << 20);
    cr_assert_eq(th_spawn(argv, out, 1 << 20), 0, "sklearn: %.500s", out);
    /* same partition: a one-to-one map between their labels and ours, noise to noise */
    int *map = malloc((size_t)(n + 1) * sizeof(int)), *back = malloc((size_t)(k + 1) * sizeof(int));
    for (int i = 0; i <= n; i++) map[i] = -2;
    for (int i = 0; i <= k; i++) back[i] = -2;
    char *s = out;
    int mismatches = 0, noise = 0;
    for (int i = 0; i < n; i++) {
      int theirs = (int)strtol(s, &s, 10);
      cr_assert(theirs >= -1 && theirs < n);
      if (theirs < 0 || ours[i] < 0) {
        mismatches += (theirs < 0) != (ours[i] < 0);
        noise += ours[i] < 0;
        continue;
      }
      if (map[theirs] == -2) map[theirs] = ours[i];
      if (back[ours[i]] == -2) back[ours[i]] = theirs;
      mismatches += map[theirs] != ours[i] || back[ours[i]] != theirs;
    }
    cr_expect_eq(mismatches, 0, "eps %g min_pts %d: %d labels differ (%d clusters, %d noise)", eps[c],
                 min_pts[c], mismatches, k, noise);
    /* the plates are clusters for min_pts 3 and 5, noise for 10 */
    cr_expect((c == 2 || k >= 4) && noise > 0, "the case should have clusters and noise: %d, %d", k, noise);
    free(ours), free(out), free(map), free(back);
  }
  free(x);
  gsl_rng_free(rng);
}

Test(jet, tip_of_a_synthetic_jet) {
  gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
  gsl_rng_set(rng, 9);
  for (int c = 0; c < 3; c++) {
    double top = 4e-3 + 1.5e-3 * c; /* known tip: the last layer of the chain */
    js_particles p;
    js_error err = {0};
    cr_assert_eq(js_particles_alloc(&p, 20000, &err), JS_OK);
    js_vec3 *x = malloc(20000 * sizeof(js_vec3));
    int n = synthetic(x, rng, top);
    for (int i = 0; i < n; i++) js_particles_add(&p, x[i], 100e-6, 2500);
    js_jet_tip tip;
    /* eps = 1.5 D, min_pts 3; the surface at 3 mm; tip searched within 0.5 mm of the axis */
    cr_assert_eq(js_jet_find_tip(&p, 3e-3, 300e-6, 3, 0.5e-3, &tip, &err), JS_OK, "%s", err.msg);
    double expected = 3e-3 + floor((top - 3e-3) / 150e-6 + 1e-9) * 150e-6;
    cr_expect(fabs(tip.tip_z - expected) < 1e-9, "tip %.6g m, expected %.6g m", tip.tip_z, expected);
    cr_expect(tip.noise > 0 && tip.clusters >= 2, "spray must be excluded: %d noise, %d clusters", tip.noise,
              tip.clusters);
    free(x);
    js_particles_free(&p);
  }
  gsl_rng_free(rng);
}

/* The jet's focus on a synthetic jet: 20 layers 150 um apart above the surface, each a grain on
 * the axis and four on a ring of 0.2 mm, every grain moving 10 degrees off +z. Its width is the
 * ring's radius (80 % of the upper half's grains are within it), the spread 10 degrees, the tip
 * the three layers within two diameters (0.4 mm) below the top: 15 grains. A ring of 0.1 mm gives
 * half the width; grains moving straight up, no spread. */
Test(jet, focus_of_a_synthetic_jet) {
  for (int c = 0; c < 2; c++) {
    const double ring = c == 0 ? 0.2e-3 : 0.1e-3, theta = c == 0 ? 10.0 : 0.0, z_ref = 3e-3;
    js_particles p;
    js_error err = {0};
    cr_assert_eq(js_particles_alloc(&p, 200, &err), JS_OK);
    for (int layer = 0; layer < 20; layer++)
      for (int g = 0; g < 5; g++) {
        const double a = acos(-1.0) / 2 * g, r = g == 0 ? 0.0 : ring, th = theta * acos(-1.0) / 180;
        const js_vec3 x = {r * cos(a), r * sin(a), z_ref + (layer + 1) * 150e-6};
        js_particles_add(&p, x, 100e-6, 2500);
        const int i = p.n - 1;
        p.v[i][0] = sin(th) * cos(a + 0.3), p.v[i][1] = sin(th) * sin(a + 0.3), p.v[i][2] = cos(th);
      }
    js_jet_tip tip;
    cr_assert_eq(js_jet_find_tip(&p, z_ref, 300e-6, 3, 0.5e-3, &tip, &err), JS_OK, "%s", err.msg);
    cr_expect_eq(tip.jet_grains, 100);
    cr_expect(fabs(tip.focus.width - ring) < 1e-12, "width %.6g m, the ring %.6g m", tip.focus.width, ring);
    cr_expect(fabs(tip.focus.spread - theta) < 1e-9, "spread %.6g degrees, set %.6g", tip.focus.spread,
              theta);
    cr_expect_eq(tip.focus.tip_grains, 15);
    js_particles_free(&p);
  }
  /* no jet: no width, no spread, no tip */
  js_particles p;
  js_error err = {0};
  cr_assert_eq(js_particles_alloc(&p, 4, &err), JS_OK);
  js_jet_tip tip;
  cr_assert_eq(js_jet_find_tip(&p, 3e-3, 300e-6, 3, 0.5e-3, &tip, &err), JS_OK, "%s", err.msg);
  cr_expect(isnan(tip.focus.width) && isnan(tip.focus.spread) && tip.focus.tip_grains == 0);
  js_particles_free(&p);
}

/* The early V_jet rule (js_jet_early_add) on synthetic tip series sampled every 20 us: a tip
 * that rises at a set speed after a delay, with the artefacts that made the plain max(L/t)
 * meaningless: a tip jitter of a fraction of a grain in the first samples, one grain thrown
 * far up, and a jet that never stands clear. */
static bool close_rel(double a, double b, double rel) { return fabs(a - b) <= rel * fabs(b); }

static const js_jet_rule RULE = {.window = 10e-3, .clear_height = 3 * 200e-6, .min_grains = 10};

static js_jet_early feed(double (*L_of)(double), int (*grains_of)(double)) {
  js_jet_early e;
  js_jet_early_init(&e);
  for (int k = 1; k <= 600; k++) { /* 12 ms: past the window, which must not count */
    double t = 20e-6 * k;
    js_jet_early_add(&e, &RULE, t, L_of(t), grains_of(t));
  }
  return e;
}

static int many_grains(double t) { return t > 0.3e-3 ? 40 : 3; }
/* a jet at 1 m/s after 0.2 ms, decelerating after 2 ms; jitter of 0.2 D at the first sample */
static double steady_jet(double t) {
  double L = t < 0.2e-3 ? 0.0 : 1.0 * (t - 0.2e-3) - (t > 2e-3 ? 100.0 * (t - 2e-3) * (t - 2e-3) : 0.0);
  return L + (t <= 20e-6 ? 40e-6 : 0.0);
}
/* the same jet with one grain 1.4 mm up at 0.1 ms and 0.12 ms (a border grain of the cluster) */
static double jet_with_a_jump(double t) {
  return steady_jet(t) + (t > 0.09e-3 && t < 0.13e-3 ? 1.4e-3 : 0.0);
}
static double no_jet(double t) { return 0.4e-3 * (1 - exp(-t / 1e-3)); }          /* creeps up 2 D at most */
static double late_fast(double t) { return t < 11e-3 ? 0.0 : 5.0 * (t - 11e-3); } /* after the window */

Test(jet, early_velocity_ignores_the_first_samples_jitter) {
  js_jet_early e = feed(steady_jet, many_grains);
  cr_assert(js_jet_formed(&e));
  /* plain max(L/t) would be 40e-6 / 20e-6 = 2 m/s at the first sample */
  double plain = 40e-6 / 20e-6;
  cr_assert_lt(e.v_max, 1.0, "V_jet %g m/s must be below the jet's 1 m/s (plain max %g)", e.v_max, plain);
  /* the true maximum of L/t: d(L/t)/dt = 0 at t^2 = (2 ms)^2 + 0.2 ms / (100 1/s), t = 2.449 ms,
   * L/t = 1 - 0.2/2.449 - 100 (0.449 ms)^2 / 2.449 ms = 0.910 m/s */
  cr_assert(close_rel(e.v_max, 0.910, 0.005), "V_jet %g m/s, expected 0.910", e.v_max);
  cr_assert(close_rel(e.t_max, 2.449e-3, 0.02), "at %g s, expected 2.449 ms", e.t_max);
  cr_assert(close_rel(e.t_clear, 0.8e-3, 0.03), "clear at %g s, expected 0.8 ms (L = 3 D)", e.t_clear);
}

Test(jet, early_velocity_ignores_a_single_grains_jump) {
  js_jet_early e = feed(jet_with_a_jump, many_grains);
  /* the jump is above 3 D but the cluster then has 3 grains above the surface: not counted */
  cr_assert(close_rel(e.v_max, 0.910, 0.005), "V_jet %g m/s, expected 0.910 (jump of 1.4 mm at 0.1 ms)",
            e.v_max);
}

Test(jet, no_jet_is_reported_as_such) {
  js_jet_early e = feed(no_jet, many_grains);
  cr_assert(!js_jet_formed(&e), "a tip that never rises 3 D is no jet");
  cr_assert(isnan(e.v_max) && isnan(e.t_max), "no jet: V_jet NaN, not 0 (got %g)", e.v_max);
  e = feed(late_fast, many_grains);
  cr_assert(!js_jet_formed(&e), "a jet after the window is not an early jet");
}
