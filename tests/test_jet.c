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
