/* The Verlet list (engine/neighbor.c) against an O(n^2) search after every rebuild of a
 * random, moving, polydisperse scene, sorted and unsorted, and after a rebuild from the
 * reference positions (the restart path). */

#include <criterion/criterion.h>
#include <signal.h>

#include "neighbor.h"
#include "scene.h"
#include "sim.h"

static const char *SCENE = "studies/scenes/test-determinism.scene";

static void check_every_rebuild(const char *sort_every) {
  js_scene scene;
  js_error err = {0};
  /* fast grains in every direction: lists are rebuilt every few steps */
  const char *sets[] = {"init.n_grains=800", "init.velocity_sigma=0.5", sort_every};
  cr_assert_eq(js_scene_open(&scene, SCENE, sets, 3, &err), JS_OK, "%s", err.msg);
  js_sim sim;
  cr_assert_eq(js_sim_create(&sim, &scene.cfg, &err), JS_OK, "%s", err.msg);
  cr_assert_eq(js_neighbors_validate(&sim.nb, &sim.p, sim.skin, &err), JS_OK, "at set-up: %s", err.msg);
  long seen = sim.nb.rebuilds, checked = 0;
  for (int s = 0; s < 3000; s++) {
    cr_assert_eq(js_sim_step(&sim, &err), JS_OK, "%s", err.msg);
    if (sim.nb.rebuilds == seen) continue;
    seen = sim.nb.rebuilds, checked++;
    cr_assert_eq(js_neighbors_validate(&sim.nb, &sim.p, sim.skin, &err), JS_OK, "step %d (%s): %s", s,
                 sort_every, err.msg);
  }
  cr_expect(checked >= 20, "only %ld rebuilds to check (%s)", checked, sort_every);
  /* the restart path: the list rebuilt from x_ref alone must be the same list */
  cr_assert_eq(js_neighbors_build_from_ref(&sim.nb, &sim.p, sim.skin, sim.d.r_max, &err), JS_OK, "%s",
               err.msg);
  cr_expect_eq(js_neighbors_validate(&sim.nb, &sim.p, sim.skin, &err), JS_OK, "from x_ref: %s", err.msg);
  js_sim_free(&sim);
  js_scene_free(&scene);
}

Test(neighbors, the_list_matches_a_full_search_after_every_rebuild) {
  check_every_rebuild("numerics.sort_every=1"); /* every rebuild reorders the grains */
  check_every_rebuild("numerics.sort_every=0"); /* never */
}

/* The validator itself finds a missing pair and a pair that should not be there. */
Test(neighbors, the_validator_finds_a_wrong_list) {
  js_scene scene;
  js_error err = {0};
  const char *sets[] = {"init.n_grains=800"};
  cr_assert_eq(js_scene_open(&scene, SCENE, sets, 1, &err), JS_OK, "%s", err.msg);
  js_sim sim;
  cr_assert_eq(js_sim_create(&sim, &scene.cfg, &err), JS_OK, "%s", err.msg);
  cr_assert(sim.nb.n_pairs > 0);
  int i = 0;
  while (sim.nb.row_start[i + 1] == sim.nb.row_start[i]) i++;
  int k = sim.nb.row_start[i], kept = sim.nb.partner[k];
  sim.nb.partner[k] = i; /* a grain paired with itself, and (i, kept) missing */
  cr_expect_neq(js_neighbors_validate(&sim.nb, &sim.p, sim.skin, &err), JS_OK);
  sim.nb.partner[k] = kept;
  cr_expect_eq(js_neighbors_validate(&sim.nb, &sim.p, sim.skin, &err), JS_OK, "%s", err.msg);
  js_sim_free(&sim);
  js_scene_free(&scene);
}

/* JS_ASSERT (engine/error.h) checks in the debug build, as make asan builds the tests, and is
 * compiled away in the release build: a condition that does not hold aborts there, naming
 * itself, and costs nothing here. */
#ifdef JS_DEBUG
Test(neighbors, an_invariant_that_fails_aborts_in_the_debug_build, .signal = SIGABRT) {
  volatile int pairs = -1;
  JS_ASSERT(pairs >= 0);
}
#else
Test(neighbors, an_invariant_check_is_compiled_away_in_the_release_build) {
  int evaluated = 0;
  JS_ASSERT(++evaluated > 0);
  cr_expect_eq(evaluated, 0, "the condition was evaluated");
}
#endif
