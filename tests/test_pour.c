/* The poured fill (engine/pour.c): a stream that crosses its entry plane at the set rate and
 * speed, inside its walls and free of overlaps; whose grains do not meet in flight; the same
 * for the same seed; and the mistakes it refuses. */

#include <criterion/criterion.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "helpers.h"
#include "init.h"
#include "scene.h"
#include "sim.h"

static const char *QUICK = "studies/scenes/quick.scene";

/* The quick scene (a 2 mm tube 12 mm long) poured at 7.5e4 grains/s through a plane 6 mm above
 * the floor at 1 m/s, with up to two further overrides (NULL: none). */
#define POUR "init.mode=pour", "init.pour_rate=7.5e4", "init.pour_height=6e-3"

static js_status open_pour2(const char *extra, const char *extra2, js_scene *scene, js_error *err) {
  const char *sets[] = {POUR, extra, extra2};
  return js_scene_open(scene, QUICK, sets, extra2 ? 5 : (extra ? 4 : 3), err);
}

static js_status open_pour(const char *extra, js_scene *scene, js_error *err) {
  return open_pour2(extra, NULL, scene, err);
}

static js_particles pour(const char *extra, js_config *cfg_out) {
  const char *sets[] = {POUR, extra};
  return th_fill(QUICK, sets, 4, cfg_out);
}

static void expect_the_stream(const char *spread) {
  js_config cfg;
  js_particles p = pour(spread, &cfg);
  cr_assert_eq(p.n, cfg.init.n_grains);
  const double rt = 0.5 * cfg.tube.diameter, g = cfg.gravity, h = cfg.tube.bottom_z + cfg.init.pour_height;
  const double v0 = cfg.init.pour_speed, rate = cfg.init.pour_rate;
  double worst_overlap = 0, worst_time = 0, worst_speed = 0;
  for (int i = 0; i < p.n; i++) {
    cr_expect(hypot(p.x[i][0], p.x[i][1]) + p.radius[i] <= rt * (1 + 1e-12), "grain %d crosses the tube wall",
              i);
    cr_expect(p.v[i][0] == 0 && p.v[i][1] == 0, "grain %d moves sideways", i);
    /* when and how fast its free fall crosses the entry plane: z + vz t - g t^2 / 2 = h */
    const double z = p.x[i][2], vz = p.v[i][2];
    const double t = (vz + sqrt(vz * vz + 2 * g * (z - h))) / g;
    worst_time = fmax(worst_time, fabs(t - i / rate) * rate);
    worst_speed = fmax(worst_speed, fabs((vz - g * t) + v0) / v0);
    /* a later grain stands higher and falls slower: their distance only grows (engine/pour.c) */
    if (i > 0) {
      cr_expect(z > p.x[i - 1][2], "grain %d is not above grain %d", i, i - 1);
      cr_expect(vz > p.v[i - 1][2], "grain %d does not fall slower than grain %d", i, i - 1);
    }
    for (int j = 0; j < i; j++) worst_overlap = fmax(worst_overlap, js_pair_overlap(&p, i, j));
  }
  cr_expect(worst_overlap <= 0, "largest overlap %.3g m (%s)", worst_overlap, spread);
  cr_expect(worst_time < 1e-9, "a grain crosses the plane %.3g intervals off its turn (%s)", worst_time,
            spread);
  cr_expect(worst_speed < 1e-9, "a grain crosses the plane %.3g off the set speed (%s)", worst_speed, spread);
  js_particles_free(&p);
}

Test(pour, a_stream_at_the_set_rate_and_speed_inside_its_walls_without_overlaps) {
  expect_the_stream("grain.radius_spread=0");
  expect_the_stream("grain.radius_spread=0.2");
}

/* The engine itself: until the first grain reaches the floor no contact forms, and every grain
 * is where its free fall puts it. */
Test(pour, no_grain_meets_another_in_flight) {
  js_scene scene;
  js_error err = {0};
  /* without the process the ball would stand in the stream's way, 20 mm up */
  cr_assert_eq(open_pour2("process.enabled=off", "ball.enabled=off", &scene, &err), JS_OK, "%s", err.msg);
  js_sim sim;
  cr_assert_eq(js_sim_create(&sim, &scene.cfg, &err), JS_OK, "%s", err.msg);
  const int n = sim.p.n;
  js_vec3 *x0 = malloc(sizeof(js_vec3) * (size_t)n), *v0 = malloc(sizeof(js_vec3) * (size_t)n);
  cr_assert(x0 && v0);
  for (int i = 0; i < n; i++) /* by grain id: the list builds sort the grains */
    memcpy(x0[sim.p.id[i]], sim.p.x[i], sizeof(js_vec3)),
        memcpy(v0[sim.p.id[i]], sim.p.v[i], sizeof(js_vec3));
  /* the first grain starts 6 mm up at 1 m/s: it reaches the floor after 5.4 ms */
  const double g = scene.cfg.gravity, t_end = 5e-3;
  while (js_sim_time(&sim) < t_end) cr_assert_eq(js_sim_step(&sim, &err), JS_OK, "%s", err.msg);
  const double t = js_sim_time(&sim);
  double worst = 0;
  for (int i = 0; i < n; i++) {
    const int k = sim.p.id[i];
    const double z = x0[k][2] + v0[k][2] * t - 0.5 * g * t * t;
    worst = fmax(worst, hypot(hypot(sim.p.x[i][0] - x0[k][0], sim.p.x[i][1] - x0[k][1]), sim.p.x[i][2] - z));
  }
  cr_expect(worst < 1e-6 * scene.cfg.grain.diameter, "a grain is %.3g D off its free fall at t = %g s",
            worst / scene.cfg.grain.diameter, t);
  free(x0), free(v0);
  js_sim_free(&sim);
  js_scene_free(&scene);
}

Test(pour, the_same_seed_gives_the_same_stream_another_seed_another) {
  js_config cfg;
  js_particles a = pour("init.seed=7", &cfg), b = pour("init.seed=7", &cfg), c = pour("init.seed=8", &cfg);
  cr_expect(memcmp(a.x, b.x, sizeof(js_vec3) * (size_t)a.n) == 0, "seed 7 twice: different streams");
  cr_expect(memcmp(a.x, c.x, sizeof(js_vec3) * (size_t)a.n) != 0, "seeds 7 and 8: the same stream");
  js_particles_free(&a), js_particles_free(&b), js_particles_free(&c);
}

/* What the fill refuses, and the key each message names. */
static void expect_refused(const char *extra, const char *needle) {
  js_scene scene;
  js_error err = {0};
  js_status st = open_pour(extra, &scene, &err);
  if (st == JS_OK) {
    js_particles p;
    cr_assert_eq(js_particles_alloc(&p, scene.cfg.init.n_grains, &err), JS_OK);
    st = js_init_fill(&scene.cfg, &p, &err);
    js_particles_free(&p);
    js_scene_free(&scene);
  }
  cr_expect_neq(st, JS_OK, "%s was accepted", extra);
  cr_expect(strstr(err.msg, needle) != NULL, "%s: '%s' does not name %s", extra, err.msg, needle);
}

Test(pour, refuses_a_stream_it_cannot_make) {
  /* at 0.2 m/s the last grains start at 0.04 m/s: the stream's top would be 3 times solid */
  expect_refused("init.pour_speed=0.2", "no room");
  /* 16 ms of pouring at 0.1 m/s: the last grains would start below the first */
  expect_refused("init.pour_speed=0.1", "would cross");
  expect_refused("init.pour_height=20e-3", "init.pour_height");
  expect_refused("init.velocity_z=-0.5", "init.velocity_z");
  expect_refused("init.velocity_sigma=0.1", "init.velocity_sigma");
  expect_refused("tube.bottom=off", "tube.bottom");
}
