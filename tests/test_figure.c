/* runner/figure.c: the figure of several studies (jetsweep figure), from a database written
 * here, so that what each panel draws is known. */

#include <criterion/criterion.h>
#include <sqlite3.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "db.h"
#include "figure.h"
#include "helpers.h"

/* Two studies: "d" sweeps the density (three points, two seeds each, sqrt(k_n/m*) falling with
 * it, one run without a jet) and has a fit through the origin; "m" sweeps the friction (two
 * points, one sqrt(k_n/m*)); "x" sweeps two keys; "e" sweeps Young's modulus over 20x. The points are
 * inserted out of numeric order (the text order of "500" is after "2500"). */
static const char *const SQL =
    "INSERT INTO studies VALUES (1, 'd', 'd.study', 's', 0), (2, 'm', 'm.study', 's', 0), (3, 'x', "
    "'x.study', "
    "'s', 0), (4, 'e', 'e.study', 's', 0);"
    "INSERT INTO runs(id, study_id, point, replicate, status) VALUES "
    "('d1', 1, 'grain.density=2500\ninit.seed=1', 0, 'done'), ('d2', 1, 'grain.density=2500\ninit.seed=2', "
    "0, "
    "'done'), ('d3', 1, 'grain.density=500\ninit.seed=1', 0, 'done'), ('d4', 1, "
    "'grain.density=500\ninit.seed=2', 0, 'done'), ('d5', 1, 'grain.density=8500\ninit.seed=1', 0, 'done'), "
    "('d6', 1, 'grain.density=8500\ninit.seed=2', 0, 'done'),"
    "('m1', 2, 'grain.friction=0.1\ninit.seed=1', 0, 'done'), ('m2', 2, 'grain.friction=0.9\ninit.seed=1', "
    "0, "
    "'done'),"
    "('x1', 3, 'grain.density=500\ngrain.friction=0.1', 0, 'done'), ('x2', 3, "
    "'grain.density=900\ngrain.friction=0.5', 0, 'done'),"
    "('e1', 4, 'grain.youngs_modulus=5e6', 0, 'done'), ('e2', 4, 'grain.youngs_modulus=1e8', 0, 'done');"
    "INSERT INTO params(run_id, key, value_real, value_text) VALUES "
    "('d1', 'grain.density', 2500, '2500'), ('d1', 'init.seed', 1, '1'), ('d2', 'grain.density', 2500, "
    "'2500'), "
    "('d2', 'init.seed', 2, '2'), ('d3', 'grain.density', 500, '500'), ('d3', 'init.seed', 1, '1'), "
    "('d4', 'grain.density', 500, '500'), ('d4', 'init.seed', 2, '2'), ('d5', 'grain.density', 8500, "
    "'8500'), "
    "('d5', 'init.seed', 1, '1'), ('d6', 'grain.density', 8500, '8500'), ('d6', 'init.seed', 2, '2'), "
    "('m1', 'grain.friction', 0.1, '0.1'), ('m2', 'grain.friction', 0.9, '0.9'), "
    "('x1', 'grain.density', 500, '500'), ('x1', 'grain.friction', 0.1, '0.1'), "
    "('x2', 'grain.density', 900, '900'), ('x2', 'grain.friction', 0.5, '0.5'), "
    "('e1', 'grain.youngs_modulus', 5e6, '5e6'), ('e2', 'grain.youngs_modulus', 1e8, '1e8');"
    "INSERT INTO results(run_id, v_jet_early, omega_n, jet_formed) VALUES "
    "('d1', 1.0, 3e5, 1), ('d2', 1.2, 3e5, 1), ('d3', 2.0, 6e5, 1), ('d4', 2.4, 6e5, 1), ('d5', 0.8, 2e5, "
    "1), "
    "('d6', NULL, 2e5, 0), ('m1', 0.9, 3e5, 1), ('m2', 1.1, 3e5, 1), ('x1', 1.0, 3e5, 1), ('x2', 1.0, 3e5, "
    "1), "
    "('e1', 0.3, 1e5, 1), ('e2', 1.3, 4e5, 1);"
    "INSERT INTO fits(study_id, kind, beta, beta_se, r2, n, fitted, beta_ci95, no_jet) VALUES "
    "(1, 'origin', 3.5e-6, 1e-7, 0.93, 5, 0, 2.8e-7, 1), (2, 'origin', 3.3e-6, 1e-7, -1.0, 2, 0, 1e-6, 0);";

static sqlite3 *figure_db(char *dir, char db_path[1100]) {
  cr_assert_not_null(mkdtemp(dir));
  snprintf(db_path, 1100, "%s/r.db", dir);
  sqlite3 *db;
  js_error err = {0};
  cr_assert_eq(sw_db_open(&db, db_path, &err), JS_OK, "%s", err.msg);
  cr_assert_eq(sw_db_exec(db, SQL, &err), JS_OK, "%s", err.msg);
  return db;
}

Test(figure, a_panel_per_study_in_the_order_of_its_values_and_the_beta_line_where_it_means_something) {
  char dir[] = "/tmp/jetsweep-figure-XXXXXX", db_path[1100], png[1200], path[1300];
  sqlite3 *db = figure_db(dir, db_path);
  js_error err = {0};
  snprintf(png, sizeof png, "%s/fig3.png", dir);
  const char *studies[] = {"m", "d", "e"};
  cr_assert_eq(sw_figure_write(db, studies, 3, png, &err), JS_OK, "%s", err.msg);
  cr_expect(access(png, R_OK) == 0, "no %s", png);
  /* panel (b), the density: its points in numeric order, the mean and CI of the seeds with a
   * jet, sqrt(k_n/m*) last; 8500 has one run with a jet, so no interval */
  snprintf(path, sizeof path, "%s/fig3-b.dat", dir);
  double x[3], v[3], ci[3], w[3];
  FILE *f = fopen(path, "r");
  cr_assert_not_null(f, "no %s", path);
  int rows = 0;
  while (rows < 3 && fscanf(f, "%lf %lf %lf %lf", &x[rows], &v[rows], &ci[rows], &w[rows]) == 4) rows++;
  fclose(f);
  cr_assert_eq(rows, 3);
  cr_expect(x[0] == 500 && x[1] == 2500 && x[2] == 8500, "in the order of the density: %g %g %g", x[0], x[1],
            x[2]);
  cr_expect_float_eq(v[0], 2.2, 1e-12);
  cr_expect_float_eq(v[1], 1.1, 1e-12);
  cr_expect_float_eq(v[2], 0.8, 1e-12);
  cr_expect(ci[0] > 0.0 && ci[2] == 0.0, "two seeds: an interval; one: none (%g, %g)", ci[0], ci[2]);
  cr_expect_float_eq(w[0], 6e5, 1e-6);
  static char gp[16384];
  snprintf(path, sizeof path, "%s/fig3.gp", dir);
  th_read_text(path, gp, sizeof gp);
  cr_expect(strstr(gp, "set multiplot layout 2,3"), "three studies and the beta panel: %s", gp);
  cr_expect(strstr(gp, "(b) d\\n3 points, 6 runs done, 1 without a jet"), "%s", gp);
  cr_expect(strstr(gp, "set xlabel 'grain.friction'") && strstr(gp, "set xlabel 'grain.density (kg/m^3)'"),
            "%s", gp);
  /* a study's colour is its own in its panel and in the last */
  cr_expect(strstr(gp, "fig3-b.dat' using 1:2:3 with yerrorbars lc 2 ") &&
                strstr(gp, "fig3-b.dat' using 4:2:3 with yerrorbars lc 2 "),
            "%s", gp);
  /* the density spans 17x: a linear axis; Young's modulus 20x: a log axis, for its panel only */
  const char *c = strstr(gp, "(c) e"), *log = strstr(gp, "\nset logscale x");
  cr_expect(c && log > c && !strstr(log + 1, "\nset logscale x"), "%s", gp);
  /* the beta line of the density study only: the friction study has one sqrt(k_n/m*) */
  cr_expect(strstr(gp, "'d: beta = 3.50 ± 0.28 µm, R² = 0.930'"), "%s", gp);
  cr_expect(!strstr(gp, "'e: beta"), "a study without a stored fit has no line: %s", gp);
  cr_expect(!strstr(gp, "'m: beta"), "no line through points of one sqrt(k_n/m*): %s", gp);
  sw_db_close(db);
}

Test(figure, refuses_what_it_cannot_draw) {
  char dir[] = "/tmp/jetsweep-figure-XXXXXX", db_path[1100], png[1200], msg[4096], jetsweep[1024];
  sqlite3 *db = figure_db(dir, db_path);
  js_error err = {0};
  snprintf(png, sizeof png, "%s/f.png", dir);
  const char *two_keys[] = {"x"};
  cr_expect_eq(sw_figure_write(db, two_keys, 1, png, &err), JS_ERR_INPUT);
  cr_expect(strstr(err.msg, "'x' sweeps 2 keys"), "%s", err.msg);
  const char *unknown[] = {"d", "nope"};
  cr_expect_eq(sw_figure_write(db, unknown, 2, png, &err), JS_ERR_INPUT);
  cr_expect(strstr(err.msg, "'nope' is not in the database (it has: "), "%s", err.msg);
  const char *d[] = {"d"};
  char not_png[1200];
  snprintf(not_png, sizeof not_png, "%s/f.jpg", dir);
  cr_expect_eq(sw_figure_write(db, d, 1, not_png, &err), JS_ERR_INPUT);
  cr_expect(strstr(err.msg, "must end in .png"), "%s", err.msg);
  sw_db_close(db);
  /* the command line: a PNG and no study is a usage error, an unknown study exit 2 */
  th_bin("jetsweep", jetsweep, sizeof jetsweep);
  char *no_study[] = {jetsweep, "figure", png, "--db", db_path, NULL};
  cr_expect_eq(th_spawn(no_study, msg, sizeof msg), 2, "%s", msg);
  char *bad[] = {jetsweep, "figure", png, "nope", "--db", db_path, NULL};
  cr_expect_eq(th_spawn(bad, msg, sizeof msg), 2, "%s", msg);
  char *good[] = {jetsweep, "figure", png, "d", "--db", db_path, NULL};
  cr_expect_eq(th_spawn(good, msg, sizeof msg), 0, "%s", msg);
  cr_expect(access(png, R_OK) == 0, "no %s", png);
}
