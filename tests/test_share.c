/* The shared settle (settle.share_dir, engine/share.c and process.c), on the small process
 * scene:
 * - which keys a point may change and still share a pile;
 * - the pile is the same bytes whichever point made it, and a later point reuses it;
 * - a run from the pile settles it again briefly, and its fill's cost holds the pile's;
 * - another seed makes its own pile; a run filled from a file is refused. */

#include <criterion/criterion.h>
#include <dirent.h>
#include <omp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "helpers.h"
#include "checkpoint.h"
#include "scene.h"
#include "share.h"

static const char *SCENE = "studies/scenes/test-process.scene";

static char *fresh_dir(char *buf) {
  strcpy(buf, "/tmp/jetsim-share-XXXXXX");
  cr_assert_not_null(mkdtemp(buf));
  return buf;
}

/* jetsim run SCENE --out out --set settle.share_dir=share [--set extra...]; its exit status,
 * with what it printed in msg. */
static int run_shared(const char *out, const char *share, const char *const *extra, char *msg, int len) {
  char set[200];
  snprintf(set, sizeof set, "settle.share_dir=%s", share);
  char *argv[16] = {(char *)th_jetsim(), "run", (char *)SCENE, "--out", (char *)out, "--set", set};
  int k = 7;
  for (int i = 0; extra && extra[i]; i++) argv[k++] = "--set", argv[k++] = (char *)extra[i];
  argv[k] = NULL;
  return th_spawn(argv, msg, len);
}

/* The names in dir (the piles and anything a run left beside them), counted; the first pile's
 * path into first. */
static int entries(const char *dir, char *first, size_t len) {
  DIR *d = opendir(dir);
  cr_assert_not_null(d, "%s", dir);
  int n = 0;
  for (struct dirent *e; (e = readdir(d));) {
    if (e->d_name[0] == '.') continue;
    if (n++ == 0 && first) snprintf(first, len, "%s/%s", dir, e->d_name);
  }
  closedir(d);
  return n;
}

static char *slurp(const char *path, long *size) {
  FILE *f = fopen(path, "rb");
  cr_assert_not_null(f, "%s", path);
  fseek(f, 0, SEEK_END);
  *size = ftell(f);
  rewind(f);
  char *b = malloc((size_t)*size + 1);
  cr_assert_eq(fread(b, 1, (size_t)*size, f), (size_t)*size);
  fclose(f);
  return b;
}

TestSuite(share, .timeout = 600);

Test(share, material_press_fall_and_jet_keys_are_a_points_own) {
  const char *own[] = {
      "grain.density", "grain.youngs_modulus", "grain.restitution",     "grain.friction", "grain.cohesion",
      "wall.friction", "contact.kt_to_kn",     "ball.friction",         "press.overlap",  "fall.end",
      "jet.time",      "process.height",       "output.series_interval"};
  const char *shared[] = {"grain.diameter",  "grain.radius_spread", "init.seed",   "init.n_grains",
                          "init.mode",       "tube.diameter",       "ball.radius", "numerics.dt_fraction",
                          "settle.min_time", "settle.ke_per_grain", "gravity.g"};
  for (size_t i = 0; i < sizeof own / sizeof own[0]; i++) cr_expect(js_share_point_key(own[i]), "%s", own[i]);
  for (size_t i = 0; i < sizeof shared / sizeof shared[0]; i++)
    cr_expect(!js_share_point_key(shared[i]), "%s", shared[i]);
}

/* Five runs of the small scene (three under the sanitizers): a and b make the same pile in two
 * directories from different materials, c reuses a's, d prepares from scratch, e (another
 * seed) makes its own. */
Test(share, one_pile_per_seed_whichever_point_made_it_settled_again_briefly) {
  char s1[64], s2[64], a[64], b[64], c[64], d[64], e[64], msg[16384];
  fresh_dir(s1), fresh_dir(s2);
  char share1[128], share2[128];
  snprintf(share1, sizeof share1, "%s/piles", s1); /* created by the first run */
  snprintf(share2, sizeof share2, "%s/piles", s2);
  const char *light[] = {"grain.density=1000", NULL}, *stiff[] = {"grain.youngs_modulus=2e8", NULL};
  cr_assert_eq(run_shared(fresh_dir(a), share1, light, msg, sizeof msg), 0, "%s", msg);
  cr_expect(strstr(msg, "settling the shared pile") != NULL, "the first run makes the pile: %s", msg);
  cr_assert_eq(run_shared(fresh_dir(b), share2, stiff, msg, sizeof msg), 0, "%s", msg);
  char p1[512], p2[512];
  cr_assert_eq(entries(share1, p1, sizeof p1), 1, "one pile and nothing else in %s", share1);
  cr_assert_eq(entries(share2, p2, sizeof p2), 1, "one pile and nothing else in %s", share2);
  cr_expect_str_eq(strrchr(p1, '/'), strrchr(p2, '/'), "the pile's name depends on a point's material");
  long n1, n2;
  char *t1 = slurp(p1, &n1), *t2 = slurp(p2, &n2);
  cr_expect(n1 == n2 && memcmp(t1, t2, (size_t)n1) == 0, "the pile depends on the point that made it");

  /* a later point of the same seed reuses it, leaves it as it was, and runs as the point that
   * made it ran */
  cr_assert_eq(run_shared(fresh_dir(c), share1, stiff, msg, sizeof msg), 0, "%s", msg);
  cr_expect(strstr(msg, "settling the shared pile") == NULL, "the pile must be reused: %s", msg);
  long n3;
  char *t3 = slurp(p1, &n3);
  cr_expect(n3 == n1 && memcmp(t1, t3, (size_t)n1) == 0);
  double v2 = th_run_attr(b, "v_jet_early"), v3 = th_run_attr(c, "v_jet_early");
  long k2 = (long)th_run_attr(b, "steps"), k3 = (long)th_run_attr(c, "steps");
  cr_expect(k2 == k3 && (v2 == v3 || (v2 != v2 && v3 != v3)), "steps %ld/%ld, V_jet %g/%g", k2, k3, v2, v3);

  /* the sanitizers have seen every path by now: the two runs below only measure (CI time) */
  const char *sanitized = getenv("JETSIM_SANITIZED");
  if (sanitized && *sanitized) {
    free(t1), free(t2), free(t3);
    return;
  }

  /* from the pile the settle is short; the run that made the pile counts that settle in its fill */
  char *argv[] = {(char *)th_jetsim(), "run",   (char *)SCENE,    "--out", fresh_dir(d),
                  "--quiet",           "--set", (char *)stiff[0], NULL};
  cr_assert_eq(th_spawn(argv, msg, sizeof msg), 0, "%s", msg);
  double scratch = th_run_attr(d, "cost_settle_time"), again = th_run_attr(c, "cost_settle_time");
  double min_time = 1e-3; /* the scene's settle.min_time */
  cr_expect(again >= min_time && again < 0.5 * scratch,
            "the settle from the shared pile took %g s, from the lattice %g s", again, scratch);
  double made = th_run_attr(b, "cost_fill_wall_s"), reused = th_run_attr(c, "cost_fill_wall_s");
  cr_expect(made > 10 * reused && made > 0.05, "fill %g s (made the pile) against %g s", made, reused);
  cr_expect(th_run_attr(b, "wall_seconds") >= made);

  /* another seed, another pile */
  const char *seed5[] = {"init.seed=5", NULL};
  cr_assert_eq(run_shared(fresh_dir(e), share1, seed5, msg, sizeof msg), 0, "%s", msg);
  cr_expect(strstr(msg, "settling the shared pile") != NULL, "another seed, another pile: %s", msg);
  cr_expect_eq(entries(share1, NULL, 0), 2);
  free(t1), free(t2), free(t3);
}

Test(share, a_run_filled_from_a_file_is_refused) {
  char s[64], d[64], msg[4096], share[128], file[256], csv[300];
  snprintf(share, sizeof share, "%s/piles", fresh_dir(s));
  snprintf(csv, sizeof csv, "init.file=%s", th_write_file(file, sizeof file, "one.csv", "0,0,1e-3,0,0,0\n"));
  const char *from_file[] = {"init.mode=file", csv, NULL};
  cr_expect_eq(run_shared(fresh_dir(d), share, from_file, msg, sizeof msg), 2, "%s", msg);
  cr_expect(strstr(msg, "settle.share_dir needs a pile the run makes itself") != NULL, "%s", msg);
}

/* A shared pile carries its contact histories: the tangential springs of a settled pile hold part
 * of what it stores. Written after 3,000 steps of the determinism scene (every effect on) and read
 * back as a new run, every grain and every pair's record are the writer's, by grain id. */
Test(share, a_pile_keeps_its_grains_and_contact_histories) {
  js_scene scene;
  js_error err = {0};
  cr_assert_eq(js_scene_open(&scene, "studies/scenes/test-determinism.scene", NULL, 0, &err), JS_OK, "%s",
               err.msg);
  js_sim a, b;
  cr_assert_eq(js_sim_create(&a, &scene.cfg, &err), JS_OK, "%s", err.msg);
  omp_set_num_threads(1);
  for (int s = 0; s < 3000; s++) cr_assert_eq(js_sim_step(&a, &err), JS_OK, "%s", err.msg);
  char dir[64], path[128];
  snprintf(path, sizeof path, "%s/pile.h5", fresh_dir(dir));
  cr_assert_eq(js_checkpoint_write_grains(path, &a, &err), JS_OK, "%s", err.msg);
  cr_assert_eq(js_checkpoint_read_grains(path, &scene.cfg, NULL, &b, &err), JS_OK, "%s", err.msg);
  cr_assert_eq(a.p.n, b.p.n);
  int *at = malloc((size_t)a.p.n * sizeof(int));
  for (int i = 0; i < b.p.n; i++) at[b.p.id[i]] = i;
  long springs = 0, checked = 0;
  for (int i = 0; i < a.p.n; i++) {
    const int k = at[a.p.id[i]];
    cr_expect(memcmp(a.p.x[i], b.p.x[k], sizeof(js_vec3)) == 0 &&
                  memcmp(a.p.v[i], b.p.v[k], sizeof(js_vec3)) == 0 &&
                  memcmp(a.p.w[i], b.p.w[k], sizeof(js_vec3)) == 0 && a.p.radius[i] == b.p.radius[k],
              "grain %d", a.p.id[i]);
    for (int q = a.nb.row_start[i]; q < a.nb.row_start[i + 1]; q++) {
      const js_pair_history *h = &a.nb.hist[q];
      if (h->delta_prev <= 0) continue; /* in touch at the last step: kept */
      bool flipped;
      const int m = js_neighbors_find(&b.nb, k, at[a.p.id[a.nb.partner[q]]], &flipped);
      cr_assert(m >= 0, "pair %d-%d lost", a.p.id[i], a.p.id[a.nb.partner[q]]);
      const double sign = flipped ? -1.0 : 1.0;
      for (int d = 0; d < 3; d++) cr_expect_eq(b.nb.hist[m].shear[d], sign * h->shear[d]);
      cr_expect_eq(b.nb.hist[m].delta_prev, h->delta_prev);
      springs += h->shear[0] != 0.0, checked++;
    }
  }
  cr_expect(checked >= 50 && springs > checked / 2, "%ld contacts, %ld with a spring", checked, springs);
  cr_expect_eq(b.step, 0, "a new run: its time starts at 0");
  free(at);
  js_sim_free(&a), js_sim_free(&b);
  js_scene_free(&scene);
}
