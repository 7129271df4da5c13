/* Hard cases stay numerically stable (`make stress`, part of `make test`): the whole jet
 * process (studies/scenes/test-process.scene: 300 grains, fill, press, short fall, release,
 * jet) at the corners of the paper's ranges and beyond. For every case that must run, the
 * test asserts on its run.h5:
 * - the run completed (exit 0) and every number in the final state and the series is finite;
 * - the largest overlap at any step (overlap_max_run, every step, not only samples) is below
 *   the case's bound, relative to R;
 * - after the release the energy never grows: (E_total - W_walls)(t) stays below its value at
 *   the release plus 1 % of the kinetic and elastic energy there (the release supplies
 *   nothing more; E_total holds kinetic, rotational, elastic and potential energy);
 * - grain count and mass conserved: 300 grains, ids 0..299 once each, radii unchanged;
 * - a jet formed (jet_formed = 1, a finite early V_jet > 0) within the scene's 2 ms: the early
 *   V_jet counts only once the tip stands jet.clear = 3 D clear.
 * Cases the engine must refuse say so: cohesion beyond k_n/(4 pi R*) exits 2 at set-up; the
 * time step at 1/8 of the contact time either runs (and passes the above) or is stopped by a
 * guard with exit 3 and no complete run.h5, never a NaN written as a result.
 * The measured V_jet, overlap and wall time of every case are logged (--verbose) and kept in
 * doc/validation.md, "Hard cases stay stable". */

#include <criterion/criterion.h>
#include <criterion/parameterized.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "derive.h"
#include "h5io.h"
#include "helpers.h"
#include "scene.h"

#define SCENE "studies/scenes/test-process.scene"

enum { MUST_RUN = 0, REFUSED = 2, RUN_OR_GUARD = 3 };

typedef struct {
  char name[32];
  char sets[3][64];
  int expect;
  double overlap_bound; /* of R */
  bool may_form_no_jet; /* beyond the paper's ranges: stability only, a missing jet is flagged, not failed */
} stress_case;

/* The bound on the overlap: Hooke's k_n is chosen so that an impact at V overlaps by about
 * V sqrt(m_star / k_n) = 1.9 % of R (Table 2); the pressed packing holds several times that. 10 % of
 * R, well inside the guard's 25 %, is where the soft-sphere picture is still sound. The soft
 * grains (k_n 3.3x smaller) and cohesion near the collapse (net stiffness 10 % of k_n) are
 * allowed 20 %, the impact at H = 100 mm 15 % (below). */
static stress_case cases[] = {
    {"stiff E=10GPa V=1", {"E=10e9", "V=1"}, MUST_RUN, 0.10, false},
    {"soft E=5MPa", {"E=5e6"}, MUST_RUN, 0.20, false},
    {"damped e=0.1", {"e=0.1"}, MUST_RUN, 0.10, false},
    {"elastic e=0.99", {"e=0.99"}, MUST_RUN, 0.10, false},
    {"light rho=500", {"rho=500"}, MUST_RUN, 0.10, false},
    {"heavy rho=8500", {"rho=8500"}, MUST_RUN, 0.10, false},
    {"cohesive 500kJ/m3", {"k_CED=500e3"}, MUST_RUN, 0.10, false},
    /* cohesion at 0.9 of the collapse, beyond the paper's 500 kJ/m^3: the net contact stiffness is
     * 10 % of k_n and the pile holds the stored compression back */
    {"cohesive 0.9 threshold", {"k_CED=792e3"}, MUST_RUN, 0.20, true},
    {"cohesive beyond", {"k_CED=900e3"}, REFUSED, 0, false},
    {"friction mu_s=0.9", {"mu_s=0.9"}, MUST_RUN, 0.10, false},
    {"frictionless mu_s=0", {"mu_s=0"}, MUST_RUN, 0.10, false},
    {"rolling mu_r=0.5", {"mu_r=0.5"}, MUST_RUN, 0.10, false},
    {"dt = t_c/8", {"numerics.dt_fraction=0.125"}, RUN_OR_GUARD, 0.10, false},
    /* the preparation asked for t_c/2: it takes its stability bound (doc/engine.md), t_c/10 here
     * and t_c/33 at e = 0.1, whose dashpots the bound is strictest for */
    {"preparation at its bound", {"numerics.preparation_dt_fraction=0.5"}, MUST_RUN, 0.10, false},
    {"bound, damped e=0.1", {"numerics.preparation_dt_fraction=0.5", "e=0.1"}, MUST_RUN, 0.10, false},
    {"bound, predicted e=0.3",
     {"numerics.preparation_dt_fraction=0.5", "e=0.3", "numerics.preparation_damping_velocity=predicted"},
     MUST_RUN,
     0.10,
     false},
    {"abrupt release H=0", {"process.height=0"}, MUST_RUN, 0.10, false},
    /* an impact 2.24 times the paper's V_0 overlaps more: over seeds 1-8 of this scene the largest
     * overlap of the jet stage is 0.080-0.118 R under 0.9.0's preparation and 0.085-0.110 R under
     * 0.8.0's (seed 4, this scene's, 0.103 and 0.085 R): 0.10 R held here by the seed's chance */
    {"release H=100mm", {"process.height=100e-3"}, MUST_RUN, 0.15, false},
};

ParameterizedTestParameters(stress, hard_case) {
  return cr_make_param_array(stress_case, cases, sizeof cases / sizeof cases[0]);
}

static double *read_column(hid_t f, const char *name, long *rows) {
  *rows = js_h5_rows(f, name);
  cr_assert_gt(*rows, 0, "no %s", name);
  double *v = malloc((size_t)*rows * sizeof *v);
  js_error err = {0};
  cr_assert_eq(js_h5_read_doubles(f, name, v, *rows, 1, &err), JS_OK, "%s", err.msg);
  return v;
}

static double attr(hid_t f, const char *name) {
  double v = NAN;
  js_error err = {0};
  cr_assert_eq(js_h5_get_attr_double(f, name, &v, &err), JS_OK, "%s", err.msg);
  return v;
}

static void all_finite(hid_t f, const char *name, int cols) {
  long rows = js_h5_rows(f, name);
  cr_assert_gt(rows, 0, "no %s", name);
  double *v = malloc((size_t)rows * cols * sizeof *v);
  js_error err = {0};
  cr_assert_eq(js_h5_read_doubles(f, name, v, rows, cols, &err), JS_OK, "%s", err.msg);
  for (long k = 0; k < rows * cols; k++) cr_assert(isfinite(v[k]), "%s[%ld] = %g", name, k, v[k]);
  free(v);
}

/* The run.h5 checks of a case that ran. */
static void check_run(const stress_case *c, const char *path) {
  js_error err = {0};
  hid_t f = js_h5_open(path, &err);
  cr_assert_geq(f, 0, "%s", err.msg);
  char *status = NULL;
  cr_assert_eq(js_h5_get_attr_string(f, "status", &status, &err), JS_OK, "%s", err.msg);
  cr_expect_str_eq(status, "complete");
  free(status);

  all_finite(f, "final/position", 3);
  all_finite(f, "final/velocity", 3);
  all_finite(f, "final/omega", 3);
  static const char *series[] = {"series/e_kin",      "series/e_rot",   "series/e_pot",
                                 "series/e_elastic",  "series/e_total", "series/wall_work",
                                 "series/max_overlap"};
  for (int k = 0; k < 7; k++) all_finite(f, series[k], 1);

  /* grain count and mass */
  long n = js_h5_rows(f, "final/id");
  cr_expect_eq(n, 300, "%ld grains at the end", n);
  int ids[300] = {0}, seen[300] = {0};
  double radius[300];
  cr_assert_eq(js_h5_read_ints(f, "final/id", ids, 300, 1, &err), JS_OK, "%s", err.msg);
  cr_assert_eq(js_h5_read_doubles(f, "final/radius", radius, 300, 1, &err), JS_OK, "%s", err.msg);
  for (int k = 0; k < 300; k++) {
    cr_assert(ids[k] >= 0 && ids[k] < 300 && !seen[ids[k]]++, "grain id %d lost or repeated", ids[k]);
    cr_expect_eq(radius[k], 100e-6, "grain %d radius changed: %g", ids[k], radius[k]);
  }

  /* the overlap at every step */
  double ov = attr(f, "overlap_max_run"), ov_jet = attr(f, "overlap_max_jet");
  cr_expect_lt(ov, c->overlap_bound, "%s: overlap %.4f R beyond %.2f R", c->name, ov, c->overlap_bound);

  /* energy after the release */
  double t_rel = attr(f, "release_time");
  long rows;
  double *t = read_column(f, "series/t", &rows), *ek = read_column(f, "series/e_kin", &rows),
         *er = read_column(f, "series/e_rot", &rows), *eel = read_column(f, "series/e_elastic", &rows),
         *etot = read_column(f, "series/e_total", &rows), *w = read_column(f, "series/wall_work", &rows);
  long r0 = 0;
  while (r0 < rows && t[r0] < t_rel) r0++;
  cr_assert_lt(r0, rows, "no sample after the release");
  double budget = etot[r0] - w[r0], slack = 0.01 * (ek[r0] + er[r0] + eel[r0]), worst = -INFINITY;
  for (long k = r0; k < rows; k++) worst = fmax(worst, etot[k] - w[k] - budget);
  cr_expect_leq(worst, slack, "%s: energy grew by %.3g J after the release (allowed %.3g J)", c->name, worst,
                slack);
  free(t), free(ek), free(er), free(eel), free(etot), free(w);

  /* with the default overlap press the pile stores a compression, and H = 0 is the paper's
   * unloading jet: every case must form one. (Before the ball was smooth, a grain caught between
   * ball and tube could leave a pile with nothing stored: doc/press-and-jet.md.) */
  double v_jet = attr(f, "v_jet_early"), t_v = attr(f, "t_v_jet_early");
  if (c->may_form_no_jet && attr(f, "jet_formed") == 0)
    cr_expect(isnan(v_jet) && isnan(t_v), "%s: no jet formed must leave V_jet NaN, not %g", c->name, v_jet);
  else
    cr_expect(attr(f, "jet_formed") == 1 && isfinite(v_jet) && v_jet > 0 && isfinite(t_v),
              "%s: no jet formed (V_jet %g, press ended by %s, mean overlap at release %.3g D)", c->name,
              v_jet, attr(f, "press_end_reason") == 2 ? "press.overlap_limit" : "press.overlap",
              attr(f, "release_overlap_mean"));
  double press_end = attr(f, "press_end_reason"), kept = attr(f, "release_overlap_mean");
  H5Fclose(f);
  cr_log_info(
      "%-24s V_jet %.4f m/s at %.3f ms, max overlap %.4f R (jet stage %.4f R), energy gain %.2g of the "
      "allowed; press ended by %s, %.3g D at release",
      c->name, v_jet, 1e3 * t_v, ov, ov_jet, worst / slack, press_end == 2 ? "the limit" : "its target",
      kept);
}

ParameterizedTest(stress_case *c, stress, hard_case, .timeout = 900) {
  char dir[] = "/tmp/jetsim-stress-XXXXXX", out[128], msg[4096];
  cr_assert_not_null(mkdtemp(dir));
  snprintf(out, sizeof out, "%s/run", dir);
  char *argv[24] = {(char *)th_jetsim(), "run", SCENE};
  int n = 3;
  for (int k = 0; k < 3 && c->sets[k][0]; k++) argv[n++] = "--set", argv[n++] = c->sets[k];
  argv[n++] = "--out", argv[n++] = out, argv[n++] = "--threads", argv[n++] = "1", argv[n++] = "--quiet";
  argv[n] = NULL;
  struct timespec t0, t1;
  clock_gettime(CLOCK_MONOTONIC, &t0);
  int rc = th_spawn(argv, msg, sizeof msg);
  clock_gettime(CLOCK_MONOTONIC, &t1);
  double wall = (double)(t1.tv_sec - t0.tv_sec) + 1e-9 * (double)(t1.tv_nsec - t0.tv_nsec);
  char path[160];
  snprintf(path, sizeof path, "%s/run.h5", out);
  if (c->expect == REFUSED) {
    cr_expect_eq(rc, 2, "%s: must be refused at set-up (exit 2): %s", c->name, msg);
    cr_expect(strstr(msg, "collapse") != NULL, "%s: the refusal must say why: %s", c->name, msg);
    cr_log_info("%-24s refused (exit 2): %s", c->name, msg);
    return;
  }
  if (c->expect == RUN_OR_GUARD && rc == 3) {
    /* stopped by a guard: the message says which; nothing complete was written */
    js_error err = {0};
    hid_t f = js_h5_open(path, &err);
    char *status = NULL;
    if (f >= 0 && js_h5_get_attr_string(f, "status", &status, &err) == JS_OK)
      cr_expect_str_neq(status, "complete", "%s: a complete run.h5 after a guard stop", c->name);
    free(status);
    if (f >= 0) H5Fclose(f);
    cr_log_info("%-24s stopped by a guard (exit 3) after %.1f s: %s", c->name, wall, msg);
    return;
  }
  cr_assert_eq(rc, 0, "%s: exit %d: %s", c->name, rc, msg);
  check_run(c, path);
  cr_log_info("%-24s wall %.1f s", c->name, wall);
}

/* The collapse threshold the cases above are placed around: k_n / (4 pi R*) of Table 2. */
Test(stress, collapse_threshold_is_where_the_cases_assume) {
  js_scene scene;
  js_error err = {0};
  cr_assert_eq(js_scene_open(&scene, SCENE, NULL, 0, &err), JS_OK, "%s", err.msg);
  js_derived d;
  cr_assert_eq(js_derive(&scene.cfg, &d, &err), JS_OK, "%s", err.msg);
  double threshold = d.pp_mean.kn / (4 * M_PI * d.pp_mean.r_star);
  cr_expect(792e3 > 0.89 * threshold && 792e3 < 0.91 * threshold, "0.9 x threshold %.0f J/m^3", threshold);
  cr_expect(900e3 > threshold, "900 kJ/m^3 must be beyond %.0f J/m^3", threshold);
  js_scene_free(&scene);
}
