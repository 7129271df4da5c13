/* The deposited fill (engine/deposit.c): a dense pile, free of overlaps, inside its walls, on
 * its supports, the same for the same seed; and the mistakes it refuses. */

#include <criterion/criterion.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "helpers.h"
#include "init.h"
#include "scene.h"

static const char *QUICK = "studies/scenes/quick.scene";

/* The grains init.* makes for the quick scene with the given overrides. */
static js_particles fill(const char *const *sets, int n_sets, js_config *cfg_out) {
  return th_fill(QUICK, sets, n_sets, cfg_out);
}

static void expect_a_resting_pile(const char *spread) {
  js_config cfg;
  const char *sets[] = {"init.mode=deposit", spread};
  js_particles p = fill(sets, 2, &cfg);
  const double rt = 0.5 * cfg.tube.diameter, r_mean = 0.5 * cfg.grain.diameter;
  cr_assert_eq(p.n, cfg.init.n_grains);
  double worst = 0, top = 0, volume = 0;
  int resting = 0;
  for (int i = 0; i < p.n; i++) {
    const double r = p.radius[i];
    cr_expect(hypot(p.x[i][0], p.x[i][1]) + r <= rt * (1 + 1e-12), "grain %d crosses the tube wall", i);
    cr_expect(p.x[i][2] - r >= cfg.tube.bottom_z - 1e-12 * r_mean, "grain %d below the floor", i);
    /* supports: grains below it that it touches (gap below 1e-4 R), the floor, the wall */
    int supports =
        (p.x[i][2] - r < cfg.tube.bottom_z + 1e-4 * r) + (hypot(p.x[i][0], p.x[i][1]) + r > rt - 1e-4 * r);
    for (int j = 0; j < p.n; j++) {
      if (j == i) continue;
      double gap = -js_pair_overlap(&p, i, j);
      worst = fmax(worst, -gap / fmin(r, p.radius[j]));
      if (gap < 1e-4 * r && p.x[j][2] < p.x[i][2]) supports++;
    }
    resting += supports >= 3;
    top = fmax(top, p.x[i][2] + r);
  }
  /* the packing fraction of the slab from 2 D above the floor to 2 D below the top */
  const double D = cfg.grain.diameter, lo = cfg.tube.bottom_z + 2 * D, hi = top - 2 * D;
  for (int i = 0; i < p.n; i++)
    if (p.x[i][2] >= lo && p.x[i][2] < hi) volume += 4.0 / 3.0 * M_PI * pow(p.radius[i], 3);
  double fraction = volume / (M_PI * rt * rt * (hi - lo));
  cr_expect(worst <= 1e-6, "largest overlap %.3g R (%s)", worst, spread);
  /* not a proof of stability (that is the settle's job), but most grains sit on three supports
   * below them (81 % measured; a descent that stops short leaves a quarter) */
  cr_expect(resting >= 0.75 * p.n, "%d of %d grains rest on three supports (%s)", resting, p.n, spread);
  /* well above the lattice a settle starts from (0.45 at the quick scene's 1.05 D spacing), below
   * random close packing (0.64); 0.53 measured here, where the tube is only 10 D wide and the
   * looser layer along the wall weighs more than in the half scene (0.56) */
  cr_expect(fraction > 0.5 && fraction < 0.64, "packing fraction %.3f (%s)", fraction, spread);
  js_particles_free(&p);
}

Test(deposit, a_pile_without_overlaps_inside_its_walls_on_its_supports) {
  expect_a_resting_pile("grain.radius_spread=0");
  expect_a_resting_pile("grain.radius_spread=0.2");
}

Test(deposit, the_same_seed_gives_the_same_pile_another_seed_another) {
  js_config cfg;
  const char *one[] = {"init.mode=deposit", "init.seed=7"}, *two[] = {"init.mode=deposit", "init.seed=8"};
  js_particles a = fill(one, 2, &cfg), b = fill(one, 2, &cfg), c = fill(two, 2, &cfg);
  cr_expect(memcmp(a.x, b.x, sizeof(js_vec3) * (size_t)a.n) == 0, "seed 7 twice: different piles");
  cr_expect(memcmp(a.x, c.x, sizeof(js_vec3) * (size_t)a.n) != 0, "seeds 7 and 8: the same pile");
  js_particles_free(&a), js_particles_free(&b), js_particles_free(&c);
}

Test(deposit, a_tube_without_a_floor_is_refused) {
  js_scene scene;
  js_error err = {0};
  const char *sets[] = {"init.mode=deposit", "tube.bottom=off", "process.enabled=off"};
  cr_expect_eq(js_scene_open(&scene, QUICK, sets, 3, &err), JS_ERR_INPUT);
  cr_expect(strstr(err.msg, "tube.bottom") != NULL && strstr(err.msg, QUICK) != NULL,
            "the error names the file and the key: %s", err.msg);
}

Test(deposit, more_grains_than_the_tube_holds_are_refused) {
  js_scene scene;
  js_error err = {0};
  const char *sets[] = {"init.mode=deposit", "tube.length=1e-3"};
  cr_assert_eq(js_scene_open(&scene, QUICK, sets, 2, &err), JS_OK, "%s", err.msg);
  js_particles p;
  cr_assert_eq(js_particles_alloc(&p, scene.cfg.init.n_grains, &err), JS_OK);
  cr_expect_eq(js_init_fill(&scene.cfg, &p, &err), JS_ERR_INPUT);
  cr_expect(strstr(err.msg, "do not fit") != NULL, "%s", err.msg);
  js_particles_free(&p);
  js_scene_free(&scene);
}
