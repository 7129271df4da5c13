/* jetsweep: study expansion and ids, bad study files, the beta fit, and whole sweeps through
 * the command line (results recorded once, nothing run twice, a killed runner resumed, a
 * failing point recorded with its class while the others finish). */

#include <criterion/criterion.h>
#include <dirent.h>
#include <fcntl.h>
#include <math.h>
#include <signal.h>
#include <sqlite3.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "artifact.h"
#include "db.h"
#include "fit.h"
#include "launch.h"
#include "ledger.h"
#include "order.h"
#include "replicates.h"
#include "h5io.h"
#include "helpers.h"
#include "study.h"

static void expand(const char *text, sw_point **pts, int *n) {
  char path[1024];
  th_write_file(path, sizeof path, "s.study", text);
  /* the scene must exist: point to a real one */
  sw_study study;
  js_error err = {0};
  cr_assert_eq(sw_study_load(&study, path, &err), JS_OK, "%s", err.msg);
  cr_assert_eq(sw_study_expand(&study, pts, n, &err), JS_OK, "%s", err.msg);
  sw_study_free(&study);
}

static char *study_text(const char *body, char *buf, size_t len) {
  char cwd[1024];
  cr_assert_not_null(getcwd(cwd, sizeof cwd));
  snprintf(buf, len, "[study]\nname = t\nscene = %s/studies/scenes/quick.scene\n%s", cwd, body);
  return buf;
}

Test(runner, grid_zip_lists_ranges_replicates) {
  char text[2048];
  sw_point *p;
  int n;
  expand(study_text("replicates = 2\n[sweep]\nrho = 1000, 2000, 3000\nmu_s = linspace(0.1, 0.5, 3)\n"
                    "[zip.case]\nE = 100e6, 630e6\nV = 0.62, 1\n[fixed]\ne = 0.5\n",
                    text, sizeof text),
         &p, &n);
  cr_expect_eq(n, 3 * 3 * 2 * 2, "grid 3 x 3, zip of 2, 2 replicates: %d points", n);
  /* zipped keys advance together: E = 630e6 always with V = 1 */
  for (int i = 0; i < n; i++) {
    int e630 = strstr(p[i].canonical, "grain.youngs_modulus=630000000") != NULL;
    int v1 = strstr(p[i].canonical, "grain.char_velocity=1\n") != NULL;
    cr_expect_eq(e630, v1, "zip broken: %s", p[i].canonical);
    cr_expect(strstr(p[i].canonical, "grain.restitution=0.5\n") != NULL, "fixed key missing");
    cr_expect(strstr(p[i].canonical, "init.seed=") != NULL, "replicates need derived seeds");
  }
  for (int i = 0; i < n; i++) /* every id distinct */
    for (int j = i + 1; j < n; j++) cr_expect(strcmp(p[i].id, p[j].id) != 0, "duplicate id %s", p[i].id);
  sw_points_free(p, n);
  expand(study_text("[sweep]\nE = logspace(1e7, 1e9, 3)\n", text, sizeof text), &p, &n);
  cr_expect(n == 3 && strstr(p[1].canonical, "=100000000") && strstr(p[0].canonical, "=10000000\n") &&
                strstr(p[2].canonical, "=1000000000\n"),
            "logspace(1e7, 1e9, 3): %s / %s / %s", p[0].canonical, p[1].canonical, p[2].canonical);
  sw_points_free(p, n);
}

Test(runner, vary_changes_one_key_at_a_time_from_the_base) {
  char text[2048];
  sw_point *p;
  int n;
  expand(study_text("[sweep]\ninit.seed = 1, 2\n[vary]\nnumerics.dt_fraction = 0.005, 0.01, 0.02\n"
                    "fall.mode = full, short\n",
                    text, sizeof text),
         &p, &n);
  cr_expect_eq(n, 2 * (1 + 2 + 1), "two seeds x (base + 2 + 1 variations): %d points", n);
  int base = 0, dt = 0, fall = 0;
  for (int i = 0; i < n; i++) {
    bool fine = strstr(p[i].canonical, "numerics.dt_fraction=0.005\n") != NULL;
    bool full = strstr(p[i].canonical, "fall.mode=full\n") != NULL;
    base += fine && full, dt += !fine && full, fall += fine && !full;
    cr_expect(fine || full, "two keys changed at once: %s", p[i].canonical);
  }
  cr_expect(base == 2 && dt == 4 && fall == 2, "base %d, dt %d, fall %d", base, dt, fall);
  sw_points_free(p, n);
}

Test(runner, ids_are_stable_across_reordering_and_spelling) {
  char a[2048], b[2048];
  sw_point *p, *q;
  int n, m;
  expand(study_text("[sweep]\nrho = 1000, 2000\nmu_s = 0.1, 0.5\n", a, sizeof a), &p, &n);
  /* the same points: keys in another order, aliases for full names, numbers spelt otherwise */
  expand(study_text("[sweep]\ngrain.friction = 5e-1, 0.1\ngrain.density = 2e3, 1000.0\n", b, sizeof b), &q,
         &m);
  cr_assert_eq(n, m);
  for (int i = 0; i < n; i++) {
    int found = 0;
    for (int j = 0; j < m; j++) found |= !strcmp(p[i].id, q[j].id);
    cr_expect(found, "point %s has no twin", p[i].canonical);
  }
  sw_points_free(p, n);
  sw_points_free(q, m);
}

/* A study whose scene is missing names its own line as well as the scene. */
Test(runner, a_missing_scene_names_the_study_line) {
  char path[1024], msg[4096], jetsweep[1024];
  th_write_file(path, sizeof path, "lost.study",
                "[study]\nname = lost\n\nscene = nowhere.scene\n[sweep]\nrho = 1, 2\n");
  char *argv[] = {(char *)th_bin("jetsweep", jetsweep, sizeof jetsweep), "plan", path, NULL};
  cr_expect_eq(th_spawn(argv, msg, sizeof msg), 2, "bad input: %s", msg);
  cr_expect(strstr(msg, "lost.study:4: study.scene") && strstr(msg, "nowhere.scene"), "%s", msg);
}

/* A scene that is a directory (found by the fuzz target: "scene = scenes/") is refused at the
 * study's line; it used to ask malloc for the directory's bogus size and abort. */
Test(runner, a_scene_that_is_a_directory_is_refused) {
  char path[1024], msg[4096], jetsweep[1024];
  th_write_file(path, sizeof path, "dir.study", "[study]\nname = dir\nscene = .\n[sweep]\nrho = 1, 2\n");
  char *argv[] = {(char *)th_bin("jetsweep", jetsweep, sizeof jetsweep), "plan", path, NULL};
  cr_expect_eq(th_spawn(argv, msg, sizeof msg), 2, "bad input: %s", msg);
  cr_expect(strstr(msg, "dir.study:3: study.scene") && strstr(msg, "not a regular file"), "%s", msg);
}

/* Study files the user gets wrong are bad input (exit 2) with a message that names the problem:
 * a path that is missing or a directory, a key fixed twice, one value listed twice under two
 * spellings, more points than the bound (7 axes of 1,024 values once overflowed to "0 points"). */
Test(runner, study_files_that_cannot_be_right_exit_2) {
  char jetsweep[1024], msg[4096], path[1024], dir[64], cwd[1024];
  strcpy(dir, "/tmp/jetsweep-bad-XXXXXX");
  cr_assert_not_null(mkdtemp(dir));
  char *argv[] = {(char *)th_bin("jetsweep", jetsweep, sizeof jetsweep), "plan", path, NULL};
  snprintf(path, sizeof path, "%s/missing.study", dir);
  cr_expect_eq(th_spawn(argv, msg, sizeof msg), 2, "%s", msg);
  cr_expect(strstr(msg, "missing.study") && strstr(msg, "No such file"), "%s", msg);
  snprintf(path, sizeof path, "%s", dir);
  cr_expect_eq(th_spawn(argv, msg, sizeof msg), 2, "%s", msg);
  cr_expect(strstr(msg, "not a study file") != NULL, "%s", msg);
  char scene[1100];
  cr_assert_not_null(getcwd(cwd, sizeof cwd));
  snprintf(scene, sizeof scene, "%s/studies/scenes/test-process.scene", cwd);
  char big[8192] = "[sweep]\n";
  const char *keys[] = {"rho", "mu_s", "e", "E", "mu_r", "k_CED", "init.seed"};
  const char *ranges[] = {"1000, 2000", "0.1, 0.9", "0.1, 0.9", "1e7, 1e8", "0, 0.1", "0, 1e4", "1, 1024"};
  for (int k = 0; k < 7; k++)
    snprintf(big + strlen(big), sizeof big - strlen(big), "%s = linspace(%s, 1024)\n", keys[k], ranges[k]);
  const char *bodies[] = {"[fixed]\nmu_s = 0.3\ngrain.friction = 0.4\n[sweep]\nrho = 1000, 2000\n",
                          "[sweep]\nrho = 1000, 1e3\n", big,
                          "[zip.case]\nrho = 1000, 1e3, 1000\ninit.seed = 1, 2, 1\n",
                          /* each key fine, the point not: the engine's checks across keys */
                          "[fixed]\nball.enabled = off\n[sweep]\nrho = 1000, 2000\n"};
  const char *says[] = {"fixed twice", "listed twice", "more than 100,000 points",
                        "listed twice in [zip.case]", "(ball.enabled=off grain.density=1000): "};
  for (int b = 0; b < 5; b++) {
    char text[9000];
    snprintf(text, sizeof text, "[study]\nname = bad%d\nscene = %s\n%s", b, scene, bodies[b]);
    th_write_file(path, sizeof path, "bad.study", text);
    cr_expect_eq(th_spawn(argv, msg, sizeof msg), 2, "%s: %s", says[b], msg);
    cr_expect(strstr(msg, says[b]) != NULL, "%s: %s", says[b], msg);
  }
  /* a zip group may repeat a value with other values of its other keys: distinct points */
  char text[9000];
  snprintf(text, sizeof text,
           "[study]\nname = zipped\nscene = %s\n[zip.case]\nrho = 1000, 1e3\ninit.seed = 1, 2\n", scene);
  th_write_file(path, sizeof path, "bad.study", text);
  cr_expect_eq(th_spawn(argv, msg, sizeof msg), 0, "%s", msg);
}

/* Options in either form (`--db FILE`, `--db=FILE`, `-j 2`, `-j2`) and numbers out of range,
 * which a cast before the range check used to read as something else (4294967297 as 1). */
Test(runner, options_in_either_form_and_numbers_out_of_range) {
  char jetsweep[1024], msg[4096], db[1100], dbopt[1200], dir[64];
  strcpy(dir, "/tmp/jetsweep-opts-XXXXXX");
  cr_assert_not_null(mkdtemp(dir));
  snprintf(db, sizeof db, "%s/r.db", dir);
  snprintf(dbopt, sizeof dbopt, "--db=%s", db);
  char *bin = (char *)th_bin("jetsweep", jetsweep, sizeof jetsweep);
  char *joined[] = {bin, "plan", dbopt, "studies/test-sweep.study", NULL};
  cr_expect_eq(th_spawn(joined, msg, sizeof msg), 0, "%s", msg);
  char *apart[] = {bin, "plan", "studies/test-sweep.study", "--db", db, NULL};
  cr_expect_eq(th_spawn(apart, msg, sizeof msg), 0, "%s", msg);
  const char *bad[][2] = {{"-j4294967297", "-j must be 1..64"},
                          {"--threads=4294967297", "--threads must be"},
                          {"--retries=-4294967296", "--retries must be"},
                          {"-j0", "-j must be 1..64"},
                          {"--timeout=1x", "--timeout must be"},
                          {"--bogus", "unknown option: --bogus"},
                          {"--db", "missing value: --db"}};
  for (int k = 0; k < 7; k++) {
    char *argv[] = {bin, "run", "studies/test-sweep.study", (char *)bad[k][0], NULL};
    cr_expect_eq(th_spawn(argv, msg, sizeof msg), 2, "%s: %s", bad[k][0], msg);
    cr_expect(strstr(msg, bad[k][1]) != NULL, "%s: %s", bad[k][0], msg);
  }
  char *two[] = {bin, "plan", "studies/test-sweep.study", "studies/quick.study", NULL};
  cr_expect_eq(th_spawn(two, msg, sizeof msg), 2, "%s", msg);
  cr_expect(strstr(msg, "unexpected argument: studies/quick.study") != NULL, "%s", msg);
  remove(db);
  rmdir(dir);
}

/* Every study this repository ships plans: its keys are the engine's, its values in range, its
 * scene found and every point a scene the engine accepts (a study a user is told to run must not
 * fail at its first line). */
Test(runner, every_shipped_study_plans) {
  DIR *d = opendir("studies");
  cr_assert(d, "studies/ not found from the working directory");
  int n = 0;
  for (struct dirent *e; (e = readdir(d));) {
    size_t len = strlen(e->d_name);
    if (len < 7 || strcmp(e->d_name + len - 6, ".study") != 0) continue;
    char path[1024], msg[4096], jetsweep[1024];
    snprintf(path, sizeof path, "studies/%s", e->d_name);
    char *argv[] = {(char *)th_bin("jetsweep", jetsweep, sizeof jetsweep), "plan", path, NULL};
    cr_expect_eq(th_spawn(argv, msg, sizeof msg), 0, "%s: %s", path, msg);
    n++;
  }
  closedir(d);
  cr_expect_geq(n, 10, "only %d studies found", n);
}

/* linspace over a whole-number key gives whole numbers (15, not 15.000000000000002) */
Test(runner, linspace_over_a_whole_number_key) {
  char text[2048];
  sw_point *p;
  int n;
  expand(study_text("[sweep]\ninit.seed = linspace(1, 101, 101)\n", text, sizeof text), &p, &n);
  cr_assert_eq(n, 101);
  for (int i = 0; i < n; i++) {
    char want[32];
    snprintf(want, sizeof want, "init.seed=%d\n", i + 1);
    cr_expect(strstr(p[i].canonical, want) != NULL, "point %d: %s", i, p[i].canonical);
  }
  sw_points_free(p, n);
}

Test(runner, bad_study_files_name_file_line_key) {
  static const char *cases[][2] = {
      {"[sweep]\nrho = 1000, heavy\n", "grain.density"},
      {"[sweep]\nnope = 1, 2\n", "unknown scene key 'nope'"},
      {"[sweep]\ne = 0.5, 1.5\n", "grain.restitution"},
      {"[zip.a]\nE = 1e8, 2e8\nV = 1\n", "[zip.a]"},
      {"[sweep]\nE = linspace(1, 2)\n", "linspace(a, b, n)"},
      {"[fixed]\nrho = 1000\n[sweep]\nrho = 2000, 3000\n", "both fixed and swept"},
      {"[sweeps]\nrho = 1\n", "unknown section [sweeps]"},
      {"[study]\nname = u\n", "study.name' given twice"},
      /* an unterminated header is the error, not the key after it */
      {"[sweep\nrho = 1, 2\n", "bad.study:4: malformed line"},
  };
  for (size_t k = 0; k < sizeof cases / sizeof cases[0]; k++) {
    char text[2048], path[1024], msg[4096], jetsweep[1024];
    th_write_file(path, sizeof path, "bad.study", study_text(cases[k][0], text, sizeof text));
    char *argv[] = {(char *)th_bin("jetsweep", jetsweep, sizeof jetsweep), "plan", path, NULL};
    cr_expect_eq(th_spawn(argv, msg, sizeof msg), 2, "case %zu: %s", k, msg);
    cr_expect(strstr(msg, "bad.study") && strstr(msg, cases[k][1]), "case %zu: message lacks '%s': %s", k,
              cases[k][1], msg);
  }
}

Test(runner, beta_fit_recovers_a_known_slope) {
  /* y = 2e-6 x with small deterministic noise: beta from gsl_fit_mul equals sum(xy)/sum(x^2) */
  double x[8], y[8], sxy = 0, sxx = 0;
  for (int i = 0; i < 8; i++) {
    x[i] = 1e5 * (1 + i);
    y[i] = 2e-6 * x[i] * (1 + 0.01 * ((i % 3) - 1));
    sxy += x[i] * y[i], sxx += x[i] * x[i];
  }
  sw_fit f;
  js_error err;
  cr_assert_eq(sw_fit_compute(x, y, 8, &f, &err), JS_OK);
  cr_expect(fabs(f.beta - sxy / sxx) <= 1e-12 * fabs(f.beta), "beta %.12g, sum(xy)/sum(x^2) %.12g", f.beta,
            sxy / sxx);
  cr_expect(fabs(f.beta - 2e-6) < 3 * f.beta_se + 1e-9, "beta %.6g +- %.3g, true 2e-6", f.beta, f.beta_se);
  cr_expect(f.r2_origin > 0.99 && fabs(f.b - 2e-6) < 0.05 * 2e-6 && fabs(f.a) < 0.05 * y[7]);
}

/* One integer from the database, opened read-only (never created here); -1 when there is no
 * answer yet (no database, no table). */
static long long db_int(const char *db_path, const char *sql) {
  sqlite3 *db;
  long long v = -1;
  if (sqlite3_open_v2(db_path, &db, SQLITE_OPEN_READONLY, NULL) == SQLITE_OK) {
    sqlite3_busy_timeout(db, 5000);
    sqlite3_stmt *s;
    if (sqlite3_prepare_v2(db, sql, -1, &s, NULL) == SQLITE_OK && sqlite3_step(s) == SQLITE_ROW)
      v = sqlite3_column_int64(s, 0);
    sqlite3_finalize(s);
  }
  sqlite3_close(db);
  return v;
}

/* A fresh directory from the mkdtemp template dir, with the database and output paths of a
 * sweep in it, and the jetsweep under test. */
static void sweep_dirs(char *dir, char db[1100], char out[1100], char jetsweep[1024]) {
  cr_assert_not_null(mkdtemp(dir));
  snprintf(db, 1100, "%s/r.db", dir);
  snprintf(out, 1100, "%s/out", dir);
  th_bin("jetsweep", jetsweep, 1024);
}

/* A fresh directory from the mkdtemp template dir with a database opened in it (path: its
 * file). */
static sqlite3 *fresh_db(char *dir, char path[1100]) {
  cr_assert_not_null(mkdtemp(dir));
  snprintf(path, 1100, "%s/r.db", dir);
  sqlite3 *db;
  js_error err = {0};
  cr_assert_eq(sw_db_open(&db, path, &err), JS_OK, "%s", err.msg);
  return db;
}

/* Opens the database at path as a runner does (upgrading it) and closes it: its schema version then. */
static long long opened_by_a_runner(const char *path) {
  sqlite3 *db;
  js_error err = {0};
  cr_assert_eq(sw_db_open(&db, path, &err), JS_OK, "%s", err.msg);
  sw_db_close(db);
  return db_int(path, "PRAGMA user_version");
}

/* The results table's columns are the engine's result table's (engine/result_table.c) and run_id,
 * no more, no fewer (in any order: a column added to an older file comes last): what the runner
 * records is what the schema holds. */
static void expect_results_columns_are_the_result_table(const char *db_path) {
  size_t n;
  const js_result_field *fields = js_result_fields(&n);
  cr_expect_eq(db_int(db_path, "SELECT count(*) FROM pragma_table_info('results')"), (long long)n + 1,
               "%s: the results table's columns are run_id and the result table's", db_path);
  for (size_t k = 0; k < n; k++) {
    char sql[256];
    snprintf(sql, sizeof sql, "SELECT count(*) FROM pragma_table_info('results') WHERE name = '%s'",
             fields[k].column);
    cr_expect_eq(db_int(db_path, sql), 1, "%s: no results column %s", db_path, fields[k].column);
  }
}

/* Ctrl-C (SIGINT) stops a sweep as the README says: the engines checkpoint, their runs are marked
 * interrupted, the runner says how many are left (not "ETA 0 s") and exits 130; the same command
 * counts them as interrupted runs to resume and finishes them. */
Test(runner, ctrl_c_stops_a_sweep_that_the_same_command_resumes, .timeout = 600) {
  char dir[] = "/tmp/jetsweep-ctrlc-XXXXXX", db[1100], out[1100], msg[8192], jetsweep[1024], log[1200];
  sweep_dirs(dir, db, out, jetsweep);
  snprintf(log, sizeof log, "%s/runner.log", dir);
  pid_t pid = fork();
  if (pid == 0) {
    FILE *f = freopen(log, "w", stderr);
    if (!f) _exit(127);
    execl(jetsweep, jetsweep, "run", "studies/test-sweep.study", "-j", "2", "--db", db, "--out", out,
          (char *)NULL);
    _exit(127);
  }
  for (int i = 0; i < 400 && db_int(db, "SELECT count(*) FROM runs WHERE status = 'running'") < 2; i++)
    usleep(25000);
  usleep(200000); /* the engines started; a run takes about 1.5 s alone */
  kill(pid, SIGINT);
  int status;
  cr_assert_eq(waitpid(pid, &status, 0), pid);
  char said[8192];
  th_read_text(log, said, sizeof said);
  cr_expect(WIFEXITED(status) && WEXITSTATUS(status) == 130, "Ctrl-C exits 130: %s", said);
  cr_expect(strstr(said, "stopped: 0/2 done, 0 failed, 2 to resume") != NULL, "%s", said);
  cr_expect(strstr(said, "ETA 0 s") == NULL, "no ETA of 0 s with runs left: %s", said);
  cr_expect_eq(db_int(db, "SELECT count(*) FROM runs WHERE status = 'interrupted'"), 2, "%s", said);
  char *argv[] = {jetsweep, "run", "studies/test-sweep.study", "-j", "2", "--db", db, "--out", out, NULL};
  cr_assert_eq(th_spawn(argv, msg, sizeof msg), 0, "%s", msg);
  cr_expect(strstr(msg, "2 interrupted runs to resume") != NULL, "%s", msg);
  cr_expect_eq(db_int(db, "SELECT count(*) FROM runs WHERE status = 'done'"), 2, "%s", msg);
}

Test(runner, sweep_records_results_once_and_resumes_after_kill, .timeout = 600) {
  char dir[] = "/tmp/jetsweep-test-XXXXXX", db[1100], out[1100], msg[8192], jetsweep[1024];
  sweep_dirs(dir, db, out, jetsweep);
  /* a runner killed with SIGKILL while its engines run; the next one resumes them */
  pid_t pid = fork();
  if (pid == 0) {
    execl(jetsweep, jetsweep, "run", "studies/test-sweep.study", "-j", "2", "--db", db, "--out", out,
          (char *)NULL);
    _exit(127);
  }
  /* both engines running, then the kill at once: a run of the test scene takes about 1.5 s alone
   * since the preparation's step is t_c/10, and a longer wait let both finish first */
  for (int i = 0; i < 400 && db_int(db, "SELECT count(*) FROM runs WHERE status = 'running'") < 2; i++)
    usleep(25000);
  usleep(200000);
  kill(pid, SIGKILL);
  waitpid(pid, NULL, 0);
  char *argv[] = {jetsweep, "run", "studies/test-sweep.study", "-j", "2", "--db", db, "--out", out, NULL};
  cr_assert_eq(th_spawn(argv, msg, sizeof msg), 0, "second runner: %s", msg);
  cr_expect(strstr(msg, "2 interrupted runs to resume") != NULL, "the dead runner's runs must be found: %s",
            msg);
  /* the killed runner's claim is given back: only an engine's own failure is an attempt */
  cr_expect_eq(db_int(db, "SELECT count(*) FROM runs WHERE attempts = 1"), 2, "each run claimed once more");
  cr_expect_eq(db_int(db, "SELECT count(*) FROM runs WHERE status = 'done'"), 2, "%s", msg);
  cr_expect_eq(db_int(db, "SELECT count(*) FROM results WHERE v_jet_early > 0"), 2);
  cr_expect_eq(db_int(db, "SELECT count(*) FROM fits"), 2);
  /* once more: nothing left to run */
  cr_assert_eq(th_spawn(argv, msg, sizeof msg), 0, "%s", msg);
  cr_expect(strstr(msg, "ran 0, done 0") != NULL, "a finished sweep must run nothing: %s", msg);
  /* the results table of the CLI has both points */
  char *res[] = {jetsweep, "results", "test-sweep", "--db", db, "--csv", NULL};
  cr_assert_eq(th_spawn(res, msg, sizeof msg), 0, "%s", msg);
  cr_expect(strstr(msg, "grain.density=2000") && strstr(msg, "grain.density=4000"), "%s", msg);
  /* export and plot */
  char csv[1200], plots[1200], png[1300];
  snprintf(csv, sizeof csv, "%s/r.csv", dir);
  snprintf(plots, sizeof plots, "%s/plots", dir);
  char *exp[] = {jetsweep, "export", "test-sweep", "--db", db, "--csv", csv, NULL};
  cr_assert_eq(th_spawn(exp, msg, sizeof msg), 0, "%s", msg);
  FILE *f = fopen(csv, "r");
  int lines = 0;
  for (int ch; f && (ch = fgetc(f)) != EOF;) lines += ch == '\n';
  if (f) fclose(f);
  cr_expect_eq(lines, 3, "export: a header and two runs");
  char *plot[] = {jetsweep, "plot", "test-sweep", "--db", db, "--plots", plots, NULL};
  cr_assert_eq(th_spawn(plot, msg, sizeof msg), 0, "%s", msg);
  snprintf(png, sizeof png, "%s/test-sweep-beta.png", plots);
  cr_expect(access(png, R_OK) == 0, "no %s", png);
  snprintf(png, sizeof png, "%s/test-sweep-vjet-grain.density.png", plots);
  cr_expect(access(png, R_OK) == 0, "no %s", png);
  /* the job log: a header and a line per run, each done with exit status 0 and its times */
  char *joblog[] = {jetsweep, "log", "test-sweep", "--db", db, NULL};
  cr_assert_eq(th_spawn(joblog, msg, sizeof msg), 0, "%s", msg);
  int log_lines = 0, log_done = 0;
  for (const char *l = msg; l && *l; l = strchr(l, '\n') ? strchr(l, '\n') + 1 : NULL) {
    log_lines++;
    log_done += strstr(l, "\t0\tdone\t") != NULL && strstr(l, "\t0\tdone\t") < strchr(l, '\n');
  }
  cr_expect(log_lines == 3 && log_done == 2 && !strncmp(msg, "run\thost\tstart\tend\t", 19), "%s", msg);
  /* what a reader needs: units on the axis, bars off the frame, points not joined, the fit's CI
   * and R^2 in its legend */
  char gp_path[1300], gp[8192] = "";
  snprintf(gp_path, sizeof gp_path, "%s/test-sweep-plots.gp", plots);
  th_read_text(gp_path, gp, sizeof gp);
  cr_expect(strstr(gp, "set xlabel 'grain.density (kg/m^3)'") && strstr(gp, "set offsets graph 0.05") &&
                !strstr(gp, "yerrorlines") && strstr(gp, "95% CI +-") && strstr(gp, "R^2 = "),
            "%s", gp);
  /* only the results table's page damaged: nothing is left to run, but the fit cannot read the
   * results, and the command says so (it exited 0, printing the database error as "no fit") */
  sqlite3 *h;
  cr_assert_eq(sqlite3_open(db, &h), SQLITE_OK);
  cr_assert_eq(sqlite3_exec(h, "PRAGMA wal_checkpoint(TRUNCATE)", NULL, NULL, NULL), SQLITE_OK);
  sqlite3_close(h);
  long long page = db_int(db, "PRAGMA page_size"),
            root = db_int(db, "SELECT rootpage FROM sqlite_master WHERE name = 'results'");
  int fd = open(db, O_WRONLY);
  cr_assert(fd >= 0 && page > 0 && root > 1);
  char junk[65536];
  memset(junk, 0x5a, sizeof junk);
  cr_assert_eq(pwrite(fd, junk, (size_t)page, (off_t)((root - 1) * page)), page);
  close(fd);
  int rc = th_spawn(argv, msg, sizeof msg);
  cr_expect_eq(rc, 4, "a damaged results table: exit %d: %s", rc, msg);
  cr_expect(strstr(msg, "malformed") != NULL && strstr(msg, "no fit") == NULL, "%s", msg);
}

/* Runs of database a whose results differ from database b's for the same run id (or that b
 * does not have); -1 when the databases cannot be read. */
static long long results_differ(const char *a, const char *b) {
  sqlite3 *h;
  long long n = -1;
  char sql[1400];
  snprintf(sql, sizeof sql, "ATTACH '%s' AS b", b);
  if (sqlite3_open_v2(a, &h, SQLITE_OPEN_READONLY, NULL) == SQLITE_OK &&
      sqlite3_exec(h, sql, NULL, NULL, NULL) == SQLITE_OK) {
    sqlite3_stmt *s;
    if (sqlite3_prepare_v2(
            h,
            "SELECT count(*) FROM results x LEFT JOIN b.results y ON y.run_id = x.run_id WHERE "
            "y.run_id IS NULL OR x.v_jet_early IS NOT y.v_jet_early OR x.steps != y.steps",
            -1, &s, NULL) == SQLITE_OK &&
        sqlite3_step(s) == SQLITE_ROW)
      n = sqlite3_column_int64(s, 0);
    sqlite3_finalize(s);
  }
  sqlite3_close(h);
  return n;
}

/* The complete run.h5 files under out/test-sweep/ (at most max): paths and modification times. */
static int complete_runs(const char *out, char path[][1600], struct timespec *mtime, int max) {
  char study[1200];
  snprintf(study, sizeof study, "%s/test-sweep", out);
  DIR *d = opendir(study);
  int n = 0;
  for (struct dirent *e; d && n < max && (e = readdir(d));) {
    if (e->d_name[0] == '.') continue;
    snprintf(path[n], 1600, "%s/%s/run.h5", study, e->d_name);
    struct stat st;
    if (stat(path[n], &st) == 0) mtime[n++] = st.st_mtim;
  }
  if (d) closedir(d);
  return n;
}

/* A run the study starts after another one ended gets that run's run.h5 for the ETA of its stages
 * (jetsim run --eta-from): its progress.log says so; the study's first run has none to take. */
Test(runner, a_run_takes_its_eta_from_the_studys_last_run) {
  char dir[] = "/tmp/jetsweep-eta-XXXXXX", db[1100], out[1100], msg[8192], jetsweep[1024];
  sweep_dirs(dir, db, out, jetsweep);
  char *argv[] = {jetsweep, "run", "studies/test-sweep.study", "-j", "1", "--db", db, "--out", out, NULL};
  cr_assert_eq(th_spawn(argv, msg, sizeof msg), 0, "%s", msg);
  char h5[8][1600];
  struct timespec written[8];
  int n = complete_runs(out, h5, written, 8), with_eta = 0;
  cr_assert_eq(n, 2);
  for (int k = 0; k < n; k++) {
    char log_path[1700], text[4096] = "";
    snprintf(log_path, sizeof log_path, "%.*s/progress.log", (int)(strlen(h5[k]) - strlen("/run.h5")), h5[k]);
    th_read_text(log_path, text, sizeof text);
    const char *from = strstr(text, "the ETA of stages to come from the steps of ");
    if (from) {
      with_eta++;
      cr_expect(strstr(from, "/run.h5") && !strstr(from, h5[k]), "another run's run.h5: %s", text);
    }
  }
  cr_expect_eq(with_eta, 1, "the second run takes the first's ETA, the first none");
}

Test(runner, a_runner_killed_before_during_or_after_ingesting_loses_and_repeats_nothing, .timeout = 900) {
  char dir[] = "/tmp/jetsweep-ingest-XXXXXX", db[1100], out[1100], msg[8192], jetsweep[1024];
  sweep_dirs(dir, db, out, jetsweep);
  char *ref[] = {jetsweep, "run", "studies/test-sweep.study", "-j", "2", "--db", db, "--out", out, NULL};
  cr_assert_eq(th_spawn(ref, msg, sizeof msg), 0, "uninterrupted sweep: %s", msg);
  { /* each run's directory keeps its engine's thermo log (the engine runs --quiet under jetsweep) */
    char h5[8][1600];
    struct timespec written[8];
    int n_h5 = complete_runs(out, h5, written, 8);
    cr_expect_eq(n_h5, 2);
    for (int k = 0; k < n_h5; k++) {
      char thermo[1700], text[4096] = "";
      snprintf(thermo, sizeof thermo, "%.*s/thermo.log", (int)(strlen(h5[k]) - strlen("/run.h5")), h5[k]);
      th_read_text(thermo, text, sizeof text);
      cr_expect(strstr(text, "stage") && strstr(text, " settle "), "%s: %s", thermo, text);
    }
  }
  /* the fault points are compiled into the tests' jetsweep only (make test-unit builds it) */
  const char *hooks = getenv("JETSWEEP_HOOKS");
  cr_assert(hooks && access(hooks, X_OK) == 0,
            "JETSWEEP_HOOKS must name build/jetsweep-hooks (make test-unit)");
  /* and bin/jetsweep never reads JETSWEEP_FAULT: the sweep ends as it would */
  {
    char fdir[] = "/tmp/jetsweep-ingest-XXXXXX", fdb[1100], fout[1100];
    sweep_dirs(fdir, fdb, fout, jetsweep);
    char *argv[] = {jetsweep, "run", "studies/test-sweep.study", "-j", "2", "--db", fdb, "--out", fout, NULL};
    setenv("JETSWEEP_FAULT", "during-ingest", 1);
    int rc = th_spawn(argv, msg, sizeof msg);
    unsetenv("JETSWEEP_FAULT");
    cr_expect_eq(rc, 0, "bin/jetsweep has no fault hook: %s", msg);
  }
  static const char *moments[] = {"before-ingest", "during-ingest", "after-ingest"};
  for (int m = 0; m < 3; m++) {
    char mdir[] = "/tmp/jetsweep-ingest-XXXXXX", mdb[1100], mout[1100];
    sweep_dirs(mdir, mdb, mout, jetsweep);
    char *argv[] = {(char *)hooks, "run",      "studies/test-sweep.study", "-j", "2", "--db", mdb, "--out",
                    mout,          "--jetsim", (char *)th_jetsim(),        NULL};
    setenv("JETSWEEP_FAULT", moments[m], 1);
    int rc = th_spawn(argv, msg, sizeof msg);
    unsetenv("JETSWEEP_FAULT");
    cr_assert_eq(rc, 128 + SIGKILL, "%s: the runner must die there: %s", moments[m], msg);
    /* the first run to end was being recorded: done after the commit, else still leased */
    long long done = db_int(mdb, "SELECT count(*) FROM runs WHERE status = 'done'");
    cr_expect_eq(done, m == 2 ? 1 : 0, "%s: %lld runs done at the kill", moments[m], done);
    cr_expect_eq(db_int(mdb, "SELECT count(*) FROM results"), m == 2 ? 1 : 0,
                 "%s: a results row without its done run (or lost)", moments[m]);
    /* when the recorded run started (ms), to see below that it is never started again */
    long long started =
        db_int(mdb, "SELECT coalesce(max(CAST(started * 1000 AS INTEGER)), -1) FROM runs WHERE "
                    "status = 'done'");
    /* a run whose engine ended before the kill is recorded from its run.h5, not run again */
    char h5[8][1600];
    struct timespec written[8];
    int n_h5 = complete_runs(mout, h5, written, 8);
    cr_expect_geq(n_h5, 1, "%s: the first engine to end left no run.h5", moments[m]);
    cr_assert_eq(th_spawn(argv, msg, sizeof msg), 0, "%s: restart: %s", moments[m], msg);
    for (int k = 0; k < n_h5; k++) {
      struct stat now;
      cr_expect(stat(h5[k], &now) == 0 && now.st_mtim.tv_sec == written[k].tv_sec &&
                    now.st_mtim.tv_nsec == written[k].tv_nsec,
                "%s: %s was written again", moments[m], h5[k]);
    }
    if (m < 2) cr_expect(strstr(msg, "recorded without running it again") != NULL, "%s: %s", moments[m], msg);
    cr_expect_eq(db_int(mdb, "SELECT count(*) FROM runs WHERE status = 'done'"), 2, "%s: %s", moments[m],
                 msg);
    cr_expect_eq(db_int(mdb, "SELECT count(*) FROM results"), 2, "%s", moments[m]);
    /* after the commit the recorded run is never run again */
    if (m == 2) {
      char q[160];
      snprintf(q, sizeof q, "SELECT count(*) FROM runs WHERE CAST(started * 1000 AS INTEGER) = %lld",
               started);
      cr_expect_eq(db_int(mdb, q), 1, "%s: the recorded run was started again", moments[m]);
    }
    /* the killed runner's claims were given back: every run ends with one attempt */
    cr_expect_eq(db_int(mdb, "SELECT count(*) FROM runs WHERE attempts = 1"), 2, "%s", moments[m]);
    cr_expect_eq(db_int(mdb, "SELECT count(*) FROM pragma_integrity_check WHERE integrity_check = 'ok'"), 1);
    cr_expect_eq(results_differ(mdb, db), 0, "%s: results differ from the uninterrupted sweep's", moments[m]);
  }
}

Test(runner, two_runners_at_once_share_the_work, .timeout = 600) {
  char dir[] = "/tmp/jetsweep-two-XXXXXX", db[1100], out[1100], msg[8192], jetsweep[1024];
  sweep_dirs(dir, db, out, jetsweep);
  pid_t other = fork();
  if (other == 0) {
    int devnull = open("/dev/null", O_WRONLY);
    dup2(devnull, 2);
    execl(jetsweep, jetsweep, "run", "studies/test-sweep.study", "-j", "1", "--db", db, "--out", out,
          (char *)NULL);
    _exit(127);
  }
  char *argv[] = {jetsweep, "run", "studies/test-sweep.study", "-j", "1", "--db", db, "--out", out, NULL};
  cr_expect_eq(th_spawn(argv, msg, sizeof msg), 0, "%s", msg);
  int status;
  waitpid(other, &status, 0);
  cr_expect(WIFEXITED(status) && WEXITSTATUS(status) == 0, "the other runner failed");
  cr_expect_eq(db_int(db, "SELECT count(*) FROM runs"), 2);
  cr_expect_eq(db_int(db, "SELECT count(*) FROM runs WHERE status = 'done' AND attempts = 1"), 2,
               "each point must run exactly once between the two runners");
  cr_expect_eq(db_int(db, "SELECT count(*) FROM results"), 2);
  cr_expect_eq(db_int(db, "SELECT count(*) FROM pragma_integrity_check WHERE integrity_check = 'ok'"), 1,
               "the database must be intact");
}

Test(runner, crash_hang_failure_and_bad_artifact_are_classified, .timeout = 600) {
  char dir[] = "/tmp/jetsweep-fake-XXXXXX", db[1100], out[1100], msg[8192], jetsweep[1024];
  char cwd[1024], fake[1100], real[1100];
  sweep_dirs(dir, db, out, jetsweep);
  cr_assert_not_null(getcwd(cwd, sizeof cwd));
  snprintf(fake, sizeof fake, "%s/tests/fake-engine.sh", cwd);
  snprintf(real, sizeof real, "%s", th_jetsim());
  setenv("JETSIM_REAL", real, 1);
  char *argv[] = {jetsweep,   "run",       "studies/test-faults-all.study",
                  "-j",       "2",         "--db",
                  db,         "--out",     out,
                  "--jetsim", fake,        "--timeout",
                  "5",        "--retries", "1",
                  NULL};
  cr_expect_eq(th_spawn(argv, msg, sizeof msg), 3, "failures make the sweep exit 3: %s", msg);
  static const char *expect[][2] = {{"1", "crash"}, {"2", "timeout"}, {"3", "numerical"}, {"4", "artifact"}};
  for (int k = 0; k < 4; k++) {
    char sql[512];
    snprintf(sql, sizeof sql,
             "SELECT count(*) FROM runs r JOIN params p ON p.run_id = r.id WHERE p.key = 'run.time' AND "
             "p.value_text = '%s' AND r.status = 'failed' AND r.failure = '%s'",
             expect[k][0], expect[k][1]);
    cr_expect_eq(db_int(db, sql), 1, "run.time = %s must fail as '%s'", expect[k][0], expect[k][1]);
  }
  /* crash, timeout and artifact are retried once (2 attempts), a numerical failure is not */
  cr_expect_eq(
      db_int(db,
             "SELECT count(*) FROM runs WHERE failure IN ('crash', 'timeout', 'artifact') AND attempts = 2"),
      3);
  cr_expect_eq(db_int(db, "SELECT attempts FROM runs WHERE failure = 'numerical'"), 1);
  cr_expect_eq(
      db_int(db, "SELECT count(*) FROM runs WHERE failure = 'numerical' AND error LIKE '%overlaps by 0.3%'"),
      1, "the engine's last stderr lines are kept");
  cr_expect_eq(db_int(db, "SELECT count(*) FROM runs WHERE status = 'done'"), 1,
               "the good point still finishes");
  cr_expect_eq(db_int(db, "SELECT count(*) FROM results"), 1, "failures are never ingested");
}

Test(runner, a_bad_study_leaves_the_database_untouched) {
  char dir[] = "/tmp/jetsweep-bad-XXXXXX", text[2048], path[1024], db[1100], msg[4096], jetsweep[1024];
  cr_assert_not_null(mkdtemp(dir));
  snprintf(db, sizeof db, "%s/r.db", dir);
  th_write_file(path, sizeof path, "bad.study", study_text("[sweep]\nrho = -1\n", text, sizeof text));
  char *argv[] = {(char *)th_bin("jetsweep", jetsweep, sizeof jetsweep), "run", path, "--db", db, NULL};
  cr_expect_eq(th_spawn(argv, msg, sizeof msg), 2, "%s", msg);
  cr_expect(access(db, F_OK) != 0, "a study that does not parse must not touch the database");
}

Test(runner, a_failing_point_is_classified_and_the_rest_finishes, .timeout = 600) {
  char dir[] = "/tmp/jetsweep-fault-XXXXXX", db[1100], out[1100], msg[8192], jetsweep[1024];
  sweep_dirs(dir, db, out, jetsweep);
  snprintf(db, sizeof db, "%s/not/yet/made/r.db", dir); /* the database's directory is made if missing */
  char *argv[] = {jetsweep, "run", "studies/test-faults.study", "-j", "2", "--db", db, "--out", out, NULL};
  cr_expect_eq(th_spawn(argv, msg, sizeof msg), 3, "a failed run makes the sweep exit 3: %s", msg);
  cr_expect_eq(db_int(db, "SELECT count(*) FROM runs WHERE status = 'done'"), 1);
  cr_expect_eq(db_int(db, "SELECT count(*) FROM runs WHERE status = 'failed' AND failure = 'numerical' AND "
                          "error LIKE '%press.max_time%' AND exit_code = 3"),
               1, "the failure must be stored with its class and the engine's message");
  cr_expect_eq(db_int(db, "SELECT count(*) FROM results"), 1, "a failed run is never ingested");
  /* nothing left to run, but the study still has a point failed for good: exit 3 again */
  cr_expect_eq(th_spawn(argv, msg, sizeof msg), 3, "a study with a point failed for good exits 3: %s", msg);
  cr_expect(strstr(msg, "ran 0, done 0") && strstr(msg, "1 point failed for good"), "%s", msg);
}

/* A runner that stops on an error (here: the run directory cannot be made, since --out names a
 * file) gives back the claims it holds: no run shows as running after it has exited. */
Test(runner, a_runner_stopped_by_an_error_leaves_no_run_running, .timeout = 300) {
  char dir[] = "/tmp/jetsweep-claim-XXXXXX", db[1100], out[1100], msg[8192], jetsweep[1024];
  sweep_dirs(dir, db, out, jetsweep);
  snprintf(out, sizeof out, "%s/a-file", dir);
  FILE *f = fopen(out, "w");
  cr_assert_not_null(f);
  fclose(f);
  char *argv[] = {jetsweep, "run", "studies/test-faults.study", "-j", "2", "--db", db, "--out", out, NULL};
  cr_expect_eq(th_spawn(argv, msg, sizeof msg), 4, "%s", msg);
  cr_expect_eq(db_int(db, "SELECT count(*) FROM runs WHERE status = 'running'"), 0,
               "claims left running after the runner exited: %s", msg);
}

/* The exit status of jetsweep run is how the study stands: an attempt that failed and was
 * retried successfully does not make it 3. */
Test(runner, a_point_done_after_a_failed_attempt_exits_0, .timeout = 600) {
  char dir[] = "/tmp/jetsweep-once-XXXXXX", db[1100], out[1100], msg[8192], jetsweep[1024];
  char cwd[1024], fake[1100];
  sweep_dirs(dir, db, out, jetsweep);
  cr_assert_not_null(getcwd(cwd, sizeof cwd));
  snprintf(fake, sizeof fake, "%s/tests/fake-engine.sh", cwd);
  setenv("JETSIM_REAL", th_jetsim(), 1);
  char *argv[] = {
      jetsweep, "run", "studies/test-faults-once.study", "-j", "2", "--db", db, "--out", out, "--jetsim",
      fake,     NULL};
  cr_expect_eq(th_spawn(argv, msg, sizeof msg), 0, "every point done: exit 0: %s", msg);
  cr_expect_eq(db_int(db, "SELECT count(*) FROM runs WHERE status = 'done'"), 2, "%s", msg);
  cr_expect_eq(db_int(db, "SELECT count(*) FROM runs WHERE attempts = 2"), 1, "the crash was retried");
  cr_expect(strstr(msg, "failed 1") && strstr(msg, "0 points failed for good"), "%s", msg);
}

Test(runner, a_version_1_database_is_migrated) {
  char dir[] = "/tmp/jetsweep-migrate-XXXXXX", path[1100];
  sqlite3 *db = fresh_db(dir, path);
  js_error err = {0};
  /* make it a version 1 file: the runs table as it was, a run in it */
  cr_assert_eq(
      sw_db_exec(
          db,
          "ALTER TABLE runs DROP COLUMN heartbeat; ALTER TABLE runs DROP COLUMN backend; "
          "ALTER TABLE runs DROP COLUMN slurm_job; ALTER TABLE runs DROP COLUMN slurm_task; "
          "ALTER TABLE results DROP COLUMN e_kin_peak; ALTER TABLE results DROP COLUMN t_e_kin_peak; "
          "DROP VIEW run_view; ALTER TABLE results DROP COLUMN jet_formed; "
          "ALTER TABLE results DROP COLUMN press_overlap_mean; ALTER TABLE results DROP COLUMN "
          "press_overlap_max; "
          "ALTER TABLE results DROP COLUMN press_elastic_per_grain; "
          "ALTER TABLE results DROP COLUMN press_ball_load; ALTER TABLE results DROP COLUMN "
          "release_overlap_mean; "
          "ALTER TABLE results DROP COLUMN release_overlap_max; "
          "ALTER TABLE results DROP COLUMN release_elastic_per_grain; "
          "ALTER TABLE results DROP COLUMN release_ball_load; "
          "ALTER TABLE results DROP COLUMN press_end_reason; ALTER TABLE results DROP COLUMN "
          "hold_end_reason; "
          "ALTER TABLE results DROP COLUMN fall_end_reason; ALTER TABLE results DROP COLUMN "
          "settle_packing_fraction; "
          "ALTER TABLE results DROP COLUMN press_end; ALTER TABLE results DROP COLUMN hold_end; "
          "ALTER TABLE results DROP COLUMN fall_end; "
          "DROP VIEW fit_view; ALTER TABLE fits DROP COLUMN beta_ci95; ALTER TABLE fits DROP COLUMN no_jet; "
          "CREATE VIEW fit_view AS SELECT s.name AS study, f.kind, f.beta, f.beta_se, f.intercept, "
          "f.intercept_se, f.r2, f.n, f.fitted FROM fits f JOIN studies s ON s.id = f.study_id; "
          "CREATE VIEW run_view AS SELECT s.name AS study, r.id AS run, r.status, r.replicate, r.point, "
          "r.attempts, r.failure, x.v_jet_early, x.t_v_jet_early, x.omega_n, x.kn, x.m_star, r.wall_s, "
          "r.artifact FROM runs r JOIN studies s ON s.id = r.study_id LEFT JOIN results x ON x.run_id = "
          "r.id; "
          "INSERT INTO studies(name, file, scene, created) VALUES ('s', 'f', 'c', 0); "
          "INSERT INTO runs(id, study_id, point, replicate, status) VALUES ('r', 1, '', 0, 'done'); "
          "PRAGMA user_version = 1;",
          &err),
      JS_OK, "%s", err.msg);
  sw_db_close(db);
  cr_expect_eq(opened_by_a_runner(path), 8);
  /* version 5: the run's id has its study's name in it */
  char id[17], sql[256];
  sw_run_id("r", "s", id);
  snprintf(sql, sizeof sql,
           "SELECT count(*) FROM runs WHERE id = '%s' AND backend = 'local' AND slurm_job IS NULL", id);
  cr_expect_eq(db_int(path, sql), 1, "the run must survive with the new columns and its new id");
  snprintf(
      sql, sizeof sql,
      "SELECT count(*) FROM run_view WHERE run = '%s' AND jet_formed IS NULL AND release_ball_load IS NULL",
      id);
  cr_expect_eq(db_int(path, sql), 1,
               "version 4: the view shows whether a jet formed and the stored compression");
  sqlite3 *check;
  cr_assert_eq(sqlite3_open(path, &check), SQLITE_OK);
  cr_expect_eq(sqlite3_exec(check, "SELECT beta_ci95, no_jet FROM fit_view", NULL, NULL, NULL), SQLITE_OK,
               "version 4: fit_view has beta's interval and the runs without a jet");
  cr_expect_eq(sqlite3_exec(check, "SELECT press_end_reason, hold_end_reason FROM results", NULL, NULL, NULL),
               SQLITE_OK, "version 6: the results say what ended the press and the hold");
  cr_expect_eq(
      sqlite3_exec(check, "SELECT fall_end_reason, settle_packing_fraction FROM results", NULL, NULL, NULL),
      SQLITE_OK, "version 7: the results say what ended the fall and how dense the pile settled");
  sqlite3_close(check);
  expect_results_columns_are_the_result_table(path);
}

/* A run.h5 with every result the table lists but one (drop), as a process run or a plain one. */
static void write_fake_run_h5(const char *dir, bool process, const char *drop) {
  char path[1100];
  snprintf(path, sizeof path, "%s/run.h5", dir);
  js_error err = {0};
  hid_t f = js_h5_create(path, &err);
  cr_assert(f >= 0, "%s", err.msg);
  hid_t keys = js_h5_group_create(f, "keys", &err);
  cr_assert(keys >= 0, "%s", err.msg);
  cr_assert_eq(js_h5_attr_string(keys, "process.enabled", process ? "on" : "off", &err), JS_OK);
  H5Gclose(keys);
  size_t n;
  const js_result_field *fields = js_result_fields(&n);
  for (size_t k = 0; k < n; k++) {
    if ((drop && !strcmp(fields[k].attr, drop)) || (!process && fields[k].process_only)) continue;
    if (fields[k].type == JS_RESULT_TEXT)
      cr_assert_eq(js_h5_attr_string(f, fields[k].attr, "at_rest", &err), JS_OK);
    else
      cr_assert_eq(js_h5_attr_double(f, fields[k].attr, (double)(k + 1), &err), JS_OK);
  }
  cr_assert_eq(js_h5_attr_string(f, "status", "complete", &err), JS_OK);
  H5Fclose(f);
}

/* The runner reads run.h5 by the result table: a process run's file that lacks one of its results
 * is refused with the result's name (it used to become NULL unseen); a plain run has none of the
 * process's results, and they are NULL; a whole file is recorded value for value. */
Test(runner, a_run_h5_lacking_a_result_is_refused_by_name) {
  char dir[] = "/tmp/jetsweep-artifact-XXXXXX", path[1100], why[600] = "";
  sqlite3 *db = fresh_db(dir, path);
  sw_artifact a;
  write_fake_run_h5(dir, true, "settle_packing_fraction");
  cr_expect_not(sw_artifact_read(dir, &a, why, sizeof why));
  cr_expect(strstr(why, "lacks the result settle_packing_fraction"), "%s", why);
  sw_artifact_free(&a);
  write_fake_run_h5(dir, false, NULL);
  cr_expect(sw_artifact_read(dir, &a, why, sizeof why), "a plain run: %s", why);
  sw_artifact_free(&a);
  write_fake_run_h5(dir, true, NULL);
  cr_assert(sw_artifact_read(dir, &a, why, sizeof why), "%s", why);
  js_error err = {0};
  cr_assert_eq(sw_db_exec(db,
                          "INSERT INTO studies(name, file, scene, created) VALUES ('s', 'f', 'c', 0); "
                          "INSERT INTO runs(id, study_id, point, replicate, status) VALUES ('r', 1, '', 0, "
                          "'done');",
                          &err),
               JS_OK, "%s", err.msg);
  cr_assert_eq(sw_artifact_record(db, "r", &a, &err), JS_OK, "%s", err.msg);
  sw_artifact_free(&a);
  sw_db_close(db);
  size_t n;
  const js_result_field *fields = js_result_fields(&n);
  for (size_t k = 0; k < n; k++) {
    char sql[256];
    if (fields[k].type == JS_RESULT_TEXT)
      snprintf(sql, sizeof sql, "SELECT %s = 'at_rest' FROM results", fields[k].column);
    else
      snprintf(sql, sizeof sql, "SELECT %s = %zu FROM results", fields[k].column, k + 1);
    cr_expect_eq(db_int(path, sql), 1, "%s", sql);
  }
  expect_results_columns_are_the_result_table(path);
}

/* A file of this schema version that lacks a results column (one a later result table added) gets
 * it when a runner opens it, NULL for the runs already there: a new result needs no migration. */
Test(runner, a_results_column_the_file_lacks_is_added_when_a_runner_opens_it) {
  char dir[] = "/tmp/jetsweep-columns-XXXXXX", path[1100];
  sqlite3 *db = fresh_db(dir, path);
  js_error err = {0};
  cr_assert_eq(sw_db_exec(db,
                          "ALTER TABLE results DROP COLUMN settle_packing_fraction; "
                          "INSERT INTO studies(name, file, scene, created) VALUES ('s', 'f', 'c', 0); "
                          "INSERT INTO runs(id, study_id, point, replicate, status) VALUES ('r', 1, '', 0, "
                          "'done'); INSERT INTO results(run_id, v_jet_early) VALUES ('r', 1.5);",
                          &err),
               JS_OK, "%s", err.msg);
  sw_db_close(db);
  cr_expect_eq(db_int(path, "SELECT count(*) FROM pragma_table_info('results') WHERE name = "
                            "'settle_packing_fraction'"),
               0);
  /* a query never changes the file: it says what adds the column */
  char msg[4096], jetsweep[1024];
  char *status[] = {(char *)th_bin("jetsweep", jetsweep, sizeof jetsweep), "status", "--db", path, NULL};
  cr_expect_neq(th_spawn(status, msg, sizeof msg), 0, "%s", msg);
  cr_expect(strstr(msg, "lacks settle_packing_fraction") &&
                strstr(msg, "the next `jetsweep run` on it adds it"),
            "%s", msg);
  cr_assert_eq(sw_db_open(&db, path, &err), JS_OK, "%s", err.msg);
  sw_db_close(db);
  cr_expect_eq(db_int(path, "SELECT count(*) FROM results WHERE settle_packing_fraction IS NULL AND "
                            "v_jet_early = 1.5"),
               1, "the column is back, NULL for the recorded run");
  cr_expect_eq(th_spawn(status, msg, sizeof msg), 0, "then queries read it: %s", msg);
  expect_results_columns_are_the_result_table(path);
}

/* Version 8: the stages' end reasons as words, read back from the numbers of the runs already
 * recorded. */
Test(runner, a_version_7_database_gains_the_reasons_as_words) {
  char dir[] = "/tmp/jetsweep-migrate-XXXXXX", path[1100];
  sqlite3 *db = fresh_db(dir, path);
  js_error err = {0};
  cr_assert_eq(
      sw_db_exec(db,
                 "ALTER TABLE results DROP COLUMN press_end; ALTER TABLE results DROP COLUMN hold_end; "
                 "ALTER TABLE results DROP COLUMN fall_end; "
                 "INSERT INTO studies(name, file, scene, created) VALUES ('s', 'f', 'c', 0); "
                 "INSERT INTO runs(id, study_id, point, replicate, status) VALUES ('r', 1, '', 0, "
                 "'done'); "
                 "INSERT INTO results(run_id, press_end_reason, hold_end_reason, fall_end_reason) "
                 "VALUES ('r', 2, 1, 3); PRAGMA user_version = 7;",
                 &err),
      JS_OK, "%s", err.msg);
  sw_db_close(db);
  cr_expect_eq(opened_by_a_runner(path), 8);
  cr_expect_eq(db_int(path, "SELECT count(*) FROM results WHERE press_end = 'overlap_limit' AND hold_end = "
                            "'at_rest' AND fall_end = 'whole_fall'"),
               1, "the recorded run's reasons as words");
  expect_results_columns_are_the_result_table(path);
}

/* A database of an older schema is not upgraded under a runner that is still working in it (an
 * older jetsweep, which could not record its runs after the upgrade): the open fails and says so,
 * for every command, and the file keeps its version. Once the runner's heartbeat is older than
 * the lease timeout, the upgrade goes ahead. */
Test(runner, an_older_database_is_not_migrated_under_a_live_runner) {
  char dir[] = "/tmp/jetsweep-migrate-XXXXXX", path[1100], sql[1024];
  sqlite3 *db = fresh_db(dir, path);
  js_error err = {0};
  snprintf(
      sql, sizeof sql,
      "ALTER TABLE results DROP COLUMN press_end_reason; ALTER TABLE results DROP COLUMN hold_end_reason; "
      "ALTER TABLE results DROP COLUMN fall_end_reason; ALTER TABLE results DROP COLUMN "
      "settle_packing_fraction; ALTER TABLE results DROP COLUMN press_end; ALTER TABLE results DROP COLUMN "
      "hold_end; ALTER TABLE results DROP COLUMN fall_end; "
      "INSERT INTO studies(name, file, scene, created) VALUES ('s', 'f', 'c', 0); "
      "INSERT INTO runs(id, study_id, point, replicate, status, heartbeat) VALUES ('r', 1, '', 0, "
      "'running', %.0f); PRAGMA user_version = 4;",
      (double)time(NULL));
  cr_assert_eq(sw_db_exec(db, sql, &err), JS_OK, "%s", err.msg);
  sw_db_close(db);
  cr_expect_neq(sw_db_open(&db, path, &err), JS_OK, "a live runner's database must not be upgraded");
  cr_expect(strstr(err.msg, "schema version 4") && strstr(err.msg, "1 runs in progress"), "%s", err.msg);
  cr_expect_eq(db_int(path, "PRAGMA user_version"), 4, "the file keeps its version");
  char msg[4096], jetsweep[1024];
  char *argv[] = {(char *)th_bin("jetsweep", jetsweep, sizeof jetsweep), "status", "--db", path, NULL};
  cr_expect_neq(th_spawn(argv, msg, sizeof msg), 0, "jetsweep status refuses too: %s", msg);
  cr_expect(strstr(msg, "schema version 4") && strstr(msg, "a query never changes a database"), "%s", msg);
  cr_expect_eq(db_int(path, "PRAGMA user_version"), 4);

  snprintf(sql, sizeof sql, "UPDATE runs SET heartbeat = %.0f",
           (double)time(NULL) - 2.0 * SW_LEASE_TIMEOUT_S);
  sqlite3 *raw;
  cr_assert_eq(sqlite3_open(path, &raw), SQLITE_OK);
  cr_assert_eq(sqlite3_exec(raw, sql, NULL, NULL, NULL), SQLITE_OK);
  sqlite3_close(raw);
  memset(&err, 0, sizeof err);
  cr_expect_eq(sw_db_open(&db, path, &err), JS_OK, "a runner silent for longer than the lease timeout: %s",
               err.msg);
  sw_db_close(db);
  cr_expect_eq(db_int(path, "PRAGMA user_version"), 8);
}

/* A query never upgrades a database, even with no runner at work: an older runner may still come
 * back to it between two of its runs. And a database in a directory its reader cannot write (a WAL
 * file's -shm cannot be made there) is read all the same. */
Test(runner, queries_read_an_older_or_unwritable_database_without_changing_it) {
  char dir[] = "/tmp/jetsweep-query-XXXXXX", path[1100], msg[4096], jetsweep[1024];
  sqlite3 *db = fresh_db(dir, path);
  js_error err = {0};
  cr_assert_eq(
      sw_db_exec(db, "INSERT INTO studies(name, file, scene, created) VALUES ('s', 'f', 'c', 0);", &err),
      JS_OK, "%s", err.msg);
  sw_db_close(db);
  char *argv[] = {(char *)th_bin("jetsweep", jetsweep, sizeof jetsweep), "status", "--db", path, NULL};
  cr_expect_eq(th_spawn(argv, msg, sizeof msg), 0, "%s", msg);
  /* read by a user who cannot write the directory: as root, nobody (setpriv drops to it), running a
   * copy of jetsweep in the directory (the checkout's own may lie where nobody cannot reach) */
  cr_assert_eq(chmod(dir, 0755), 0);
  cr_assert_eq(chmod(path, 0644), 0);
  char copy[1200];
  snprintf(copy, sizeof copy, "%s/jetsweep", dir);
  FILE *from = fopen(jetsweep, "rb"), *to = fopen(copy, "wb");
  cr_assert(from && to, "copying %s", jetsweep);
  char buf[65536];
  for (size_t k; (k = fread(buf, 1, sizeof buf, from)) > 0;) cr_assert_eq(fwrite(buf, 1, k, to), k);
  fclose(from), fclose(to);
  cr_assert_eq(chmod(copy, 0755), 0);
  char *as_nobody[] = {"/usr/bin/setpriv",
                       "--reuid=65534",
                       "--regid=65534",
                       "--clear-groups",
                       copy,
                       "status",
                       "--db",
                       path,
                       NULL};
  if (geteuid() == 0) {
    cr_expect_eq(th_spawn(as_nobody, msg, sizeof msg), 0, "a reader who cannot write the directory: %s", msg);
    cr_expect(strstr(msg, "study") != NULL, "%s", msg);
  } else {
    cr_assert_eq(chmod(dir, 0555), 0);
    cr_expect_eq(th_spawn(argv, msg, sizeof msg), 0, "a directory this user cannot write: %s", msg);
    cr_assert_eq(chmod(dir, 0755), 0);
  }
  /* an older schema, no runner anywhere: refused by a query, the file untouched */
  cr_assert_eq(sw_db_open(&db, path, &err), JS_OK, "%s", err.msg);
  cr_assert_eq(sw_db_exec(db,
                          "ALTER TABLE results DROP COLUMN settle_packing_fraction; PRAGMA user_version = 6;",
                          &err),
               JS_OK, "%s", err.msg);
  sw_db_close(db);
  cr_expect_neq(th_spawn(argv, msg, sizeof msg), 0, "%s", msg);
  cr_expect(strstr(msg, "the next `jetsweep run` on it upgrades it") != NULL, "%s", msg);
  cr_expect_eq(db_int(path, "PRAGMA user_version"), 6, "a query must not upgrade the file");
}

/* The mean V_jet of the study's done runs whose point has all the given "key=value" lines. */
static double group_mean(const char *db_path, const char *a, const char *b) {
  sqlite3 *h;
  double v = NAN;
  if (sqlite3_open_v2(db_path, &h, SQLITE_OPEN_READONLY, NULL) == SQLITE_OK) {
    sqlite3_stmt *s;
    if (sqlite3_prepare_v2(h,
                           "SELECT avg(x.v_jet_early) FROM runs r JOIN results x ON x.run_id = r.id WHERE "
                           "instr(r.point, ?1) > 0 AND instr(r.point, ?2) > 0",
                           -1, &s, NULL) == SQLITE_OK) {
      sqlite3_bind_text(s, 1, a, -1, SQLITE_STATIC);
      sqlite3_bind_text(s, 2, b, -1, SQLITE_STATIC);
      if (sqlite3_step(s) == SQLITE_ROW) v = sqlite3_column_double(s, 0);
    }
    sqlite3_finalize(s);
  }
  sqlite3_close(h);
  return v;
}

Test(runner, accuracy_report_compares_each_axis_with_its_reference, .timeout = 900) {
  char dir[] = "/tmp/jetsweep-accuracy-XXXXXX", db[1100], out[1100], msg[16384], jetsweep[1024], plots[1200];
  sweep_dirs(dir, db, out, jetsweep);
  snprintf(plots, sizeof plots, "%s/plots", dir);
  char *run[] = {jetsweep, "run", "studies/test-accuracy.study", "-j", "2", "--db", db, "--out", out, NULL};
  cr_assert_eq(th_spawn(run, msg, sizeof msg), 0, "%s", msg);
  cr_assert_eq(db_int(db, "SELECT count(*) FROM runs WHERE status = 'done'"), 6, "2 seeds x (base + 2)");
  char *report[] = {jetsweep,  "report", "accuracy", "studies/test-accuracy.study", "--db", db,
                    "--plots", plots,    NULL};
  cr_assert_eq(th_spawn(report, msg, sizeof msg), 0, "%s", msg);
  /* the base (dt 0.02, fall short) is the reference of both axes; compare with SQL averages */
  double ref = group_mean(db, "numerics.dt_fraction=0.02\n", "fall.mode=short\n");
  double dt05 = group_mean(db, "numerics.dt_fraction=0.05\n", "fall.mode=short\n");
  double skip = group_mean(db, "numerics.dt_fraction=0.02\n", "fall.mode=skip\n");
  char expect[128];
  snprintf(expect, sizeof expect, "%9.4f", ref);
  cr_expect(strstr(msg, expect) != NULL, "the reference's mean V_jet %s missing: %s", expect, msg);
  snprintf(expect, sizeof expect, "%+.2f%%", 100 * (dt05 - ref) / ref);
  cr_expect(strstr(msg, expect) != NULL, "dt 0.05's error %s missing: %s", expect, msg);
  snprintf(expect, sizeof expect, "%+.2f%%", 100 * (skip - ref) / ref);
  cr_expect(strstr(msg, expect) != NULL, "the skipped fall's error %s missing: %s", expect, msg);
  cr_expect(strstr(msg, "cheapest within 1 % of the reference V_jet (error + 2 SE):") != NULL, "%s", msg);
  cr_expect(strstr(msg, "converged? numerics.dt_fraction: 0.05 -> 0.02") != NULL, "%s", msg);
  char png[1300];
  snprintf(png, sizeof png, "%s/test-accuracy-accuracy.png", plots);
  cr_expect(access(png, R_OK) == 0, "no %s", png);
}

Test(runner, leases_of_other_hosts_expire_with_their_heartbeat) {
  char dir[] = "/tmp/jetsweep-lease-XXXXXX", path[1100];
  sqlite3 *db = fresh_db(dir, path);
  js_error err = {0};
  char sql[1024];
  /* two runs leased by runners on another host: one alive a minute ago, one silent for an hour;
   * and one leased on this host by a pid that does not run */
  snprintf(
      sql, sizeof sql,
      "INSERT INTO studies(name, file, scene, created) VALUES ('s', 'f', 'c', 0);"
      "INSERT INTO runs(id, study_id, point, replicate, status, pid, host, lease_start, heartbeat) VALUES "
      "('fresh', 1, '', 0, 'running', 1, 'elsewhere', 1, %.3f),"
      "('stale', 1, '', 0, 'running', 1, 'elsewhere', 1, %.3f);",
      sw_now() - 60, sw_now() - 3600);
  cr_assert_eq(sw_db_exec(db, sql, &err), JS_OK, "%s", err.msg);
  char host[256];
  sw_lease self;
  sw_lease_self(&self, "local", host);
  snprintf(
      sql, sizeof sql,
      "INSERT INTO runs(id, study_id, point, replicate, status, pid, host, lease_start, heartbeat) VALUES "
      "('dead', 1, '', 0, 'running', 999999999, '%s', 1, %.3f);"
      "UPDATE runs SET attempts = 3;",
      host, sw_now());
  cr_assert_eq(sw_db_exec(db, sql, &err), JS_OK, "%s", err.msg);
  int found = 0;
  cr_assert_eq(sw_ledger_recover(db, 1, &found, &err), JS_OK, "%s", err.msg);
  sw_db_close(db);
  cr_expect_eq(found, 2, "the stale lease and the dead local pid, not the fresh one");
  cr_expect_eq(db_int(path, "SELECT count(*) FROM runs WHERE id = 'fresh' AND status = 'running'"), 1);
  cr_expect_eq(
      db_int(path, "SELECT count(*) FROM runs WHERE id IN ('stale', 'dead') AND status = 'interrupted'"), 2);
  /* a dead runner's claim is not an attempt of the run: three runner kills must not use up the
   * retry budget of an engine's own crash */
  cr_expect_eq(db_int(path, "SELECT count(*) FROM runs WHERE id IN ('stale', 'dead') AND attempts = 2"), 2,
               "the recovered runs get their claim back");
  cr_expect_eq(db_int(path, "SELECT attempts FROM runs WHERE id = 'fresh'"), 3, "a live run keeps its count");
}

Test(runner, a_run_without_a_jet_is_flagged_shown_and_left_out_of_the_fit, .timeout = 600) {
  char dir[] = "/tmp/jetsweep-nojet-XXXXXX", db[1100], out[1100], msg[16384], jetsweep[1024];
  sweep_dirs(dir, db, out, jetsweep);
  char *argv[] = {jetsweep, "run", "studies/test-nojet.study", "-j", "2", "--db", db, "--out", out, NULL};
  cr_assert_eq(th_spawn(argv, msg, sizeof msg), 0, "a run without a jet is done, not failed: %s", msg);
  cr_expect_eq(db_int(db, "SELECT count(*) FROM runs WHERE status = 'done'"), 3, "%s", msg);
  cr_expect_eq(db_int(db, "SELECT count(*) FROM results WHERE jet_formed = 1 AND v_jet_early > 0"), 2);
  cr_expect_eq(db_int(db, "SELECT count(*) FROM results WHERE jet_formed = 0 AND v_jet_early IS NULL"), 1,
               "no jet: flagged, and no V_jet (not 0)");
  cr_expect_eq(db_int(db, "SELECT count(*) FROM fits WHERE kind = 'origin' AND n = 2 AND no_jet = 1 AND "
                          "beta_ci95 > 0"),
               1, "the fit uses the two runs with a jet, and stores beta's interval and the run left out");
  cr_expect(strstr(msg, "1 done run formed no jet and is left out of the fit") != NULL, "no warning: %s",
            msg);
  /* the compression at press end and at release is stored for every process run */
  cr_expect_eq(db_int(db,
                      "SELECT count(*) FROM results WHERE press_overlap_mean > 0 AND press_overlap_max >= "
                      "press_overlap_mean AND press_elastic_per_grain > 0 AND release_overlap_mean > 0 AND "
                      "release_elastic_per_grain > 0 AND press_ball_load > 0"),
               3);
  /* and what ended its fall, and how dense its pile settled */
  cr_expect_eq(db_int(db, "SELECT count(*) FROM results WHERE fall_end_reason IN (1, 2, 3) AND "
                          "settle_packing_fraction > 0.3 AND settle_packing_fraction < 0.74"),
               3);
  char *res[] = {jetsweep, "results", "test-nojet", "--db", db, NULL};
  cr_assert_eq(th_spawn(res, msg, sizeof msg), 0, "%s", msg);
  cr_expect(strstr(msg, "no jet") != NULL, "results must show the run without a jet: %s", msg);
  char *csv[] = {jetsweep, "results", "--csv", "test-nojet", "--db", db, NULL};
  cr_assert_eq(th_spawn(csv, msg, sizeof msg), 0, "--csv before the study is a flag, not a file: %s", msg);
  cr_expect(!strncmp(msg, "run,status,overrides,", 21), "results --csv STUDY prints CSV: %s", msg);
  /* an unknown study is an input error, not an empty answer */
  static const char *cmds[] = {"results", "status", "export", "plot", "fit"};
  for (int k = 0; k < 5; k++) {
    char *unknown[] = {jetsweep, (char *)cmds[k], "no-such-study", "--db", db, "--csv", "/dev/null", NULL};
    if (strcmp(cmds[k], "export") != 0) unknown[5] = NULL;
    cr_expect_eq(th_spawn(unknown, msg, sizeof msg), 2, "%s of an unknown study: %s", cmds[k], msg);
    cr_expect(strstr(msg, "'no-such-study' is not in") != NULL, "%s", msg);
    cr_expect(strstr(msg, "(it has: test-nojet)") != NULL, "the studies there are named: %s", msg);
  }
  char *fit[] = {jetsweep, "fit", "test-nojet", "--db", db, NULL};
  cr_assert_eq(th_spawn(fit, msg, sizeof msg), 0, "%s", msg);
  cr_expect(strstr(msg, "left out of the fit") && strstr(msg, "95 % CI"), "%s", msg);
  char *twice[] = {jetsweep, "fit", "test-nojet", "test-nojet", "--db", db, NULL};
  cr_expect_eq(th_spawn(twice, msg, sizeof msg), 2, "a study named twice would count its runs twice: %s",
               msg);
  cr_expect(strstr(msg, "'test-nojet' is named twice") != NULL, "%s", msg);
}

Test(runner, seeds_of_a_point_are_grouped_with_their_confidence_interval) {
  cr_expect_float_eq(sw_ci95(1.0, 3), 4.302652729911275 / sqrt(3.0), 1e-9, "t(0.975, 2) = 4.3027");
  cr_expect_float_eq(sw_ci95(2.0, 5), 2 * 2.776445105197793 / sqrt(5.0), 1e-9, "t(0.975, 4) = 2.7764");
  cr_expect(isnan(sw_ci95(1.0, 1)), "one run has no interval");
  double same_x[3] = {5, 5, 5}, y[3] = {1, 2, 3};
  sw_fit fit;
  js_error fit_err = {0};
  cr_expect_eq(sw_fit_compute(same_x, y, 3, &fit, &fit_err), JS_ERR_INPUT,
               "one sqrt(k_n/m*) for every run: no fit, not NaN");
  char dir[] = "/tmp/jetsweep-groups-XXXXXX", path[1100];
  sqlite3 *db = fresh_db(dir, path);
  js_error err = {0};
  /* two points of three seeds each, one run of the second without a jet, one still pending */
  const char *sql =
      "INSERT INTO studies VALUES (1, 'g', 'g.study', 'g.scene', 0);"
      "INSERT INTO runs(id, study_id, point, replicate, status) VALUES "
      "('a1', 1, 'grain.density=500\ninit.seed=1', 0, 'done'), ('a2', 1, 'grain.density=500\ninit.seed=2', "
      "0, "
      "'done'), ('a3', 1, 'grain.density=500\ninit.seed=3', 0, 'done'), ('b1', 1, "
      "'grain.density=900\ninit.seed=1', 0, 'done'), ('b2', 1, 'grain.density=900\ninit.seed=2', 0, 'done'), "
      "('b3', 1, 'grain.density=900\ninit.seed=3', 0, 'pending');"
      "INSERT INTO results(run_id, v_jet_early, omega_n, jet_formed) VALUES ('a1', 1.0, 10, 1), ('a2', 2.0, "
      "10, "
      "1), ('a3', 3.0, 10, 1), ('b1', 4.0, 7, 1), ('b2', NULL, 7, 0);";
  cr_assert_eq(sw_db_exec(db, sql, &err), JS_OK, "%s", err.msg);
  sw_point_group *g;
  int n;
  cr_assert_eq(sw_replicates_collect(db, "g", &g, &n, &err), JS_OK, "%s", err.msg);
  cr_assert_eq(n, 2, "two points, the seeds grouped");
  cr_expect_str_eq(g[0].point, "grain.density=500\n");
  cr_expect(g[0].n_done == 3 && g[0].n_jet == 3 && g[0].n_pending == 0);
  cr_expect_float_eq(g[0].v_mean, 2.0, 1e-12);
  cr_expect_float_eq(g[0].v_sd, 1.0, 1e-12);
  cr_expect_float_eq(g[0].v_ci95, sw_ci95(1.0, 3), 1e-12);
  cr_expect(g[1].n_done == 2 && g[1].n_jet == 1 && g[1].n_no_jet == 1 && g[1].n_pending == 1,
            "done %d jet %d no jet %d pending %d", g[1].n_done, g[1].n_jet, g[1].n_no_jet, g[1].n_pending);
  cr_expect_eq(g[0].n_no_jet, 0);
  cr_expect_float_eq(g[1].v_mean, 4.0, 1e-12);
  cr_expect(isnan(g[1].v_ci95), "one run with a jet: no interval");
  sw_replicates_free(g, n);
  sw_db_close(db);
}

/* jetsweep fit A B pools the runs of both studies (the fit of their union, a run without a jet
 * left out and counted) and stores nothing; a single study's fit is stored. */
Test(runner, a_fit_pools_several_studies_and_stores_none) {
  char dir[] = "/tmp/jetsweep-pool-XXXXXX", path[1100];
  sqlite3 *db = fresh_db(dir, path);
  js_error err = {0};
  const char *sql = "INSERT INTO studies VALUES (1, 'rho', 'r.study', 'r.scene', 0), (2, 'E', 'e.study', "
                    "'e.scene', 0);"
                    "INSERT INTO runs(id, study_id, point, replicate, status) VALUES "
                    "('r1', 1, 'grain.density=500', 0, 'done'), ('r2', 1, 'grain.density=2500', 0, 'done'), "
                    "('r3', 1, 'grain.density=8500', 0, 'done'), ('e1', 2, 'E=5e7', 0, 'done'), "
                    "('e2', 2, 'E=1e9', 0, 'done'), ('e3', 2, 'E=2e9', 0, 'done');"
                    "INSERT INTO results(run_id, v_jet_early, omega_n, jet_formed) VALUES "
                    "('r1', 1.8, 6e5, 1), ('r2', 0.96, 3.2e5, 1), ('r3', 0.78, 2e5, 1), "
                    "('e1', 0.86, 2.5e5, 1), ('e2', 2.47, 8.2e5, 1), ('e3', NULL, 9e5, 0);";
  cr_assert_eq(sw_db_exec(db, sql, &err), JS_OK, "%s", err.msg);
  double x[] = {6e5, 3.2e5, 2e5, 2.5e5, 8.2e5}, y[] = {1.8, 0.96, 0.78, 0.86, 2.47};
  sw_fit want, got;
  cr_assert_eq(sw_fit_compute(x, y, 5, &want, &err), JS_OK, "%s", err.msg);
  long long ids[] = {1, 2};
  cr_assert_eq(sw_fit_studies(db, ids, 2, &got, &err), JS_OK, "%s", err.msg);
  cr_expect_eq(got.n, 5);
  cr_expect_eq(got.no_jet, 1, "e3 formed no jet");
  cr_expect_float_eq(got.beta, want.beta, 1e-15);
  cr_expect_float_eq(got.r2_origin, want.r2_origin, 1e-12);
  cr_expect_float_eq(got.b, want.b, 1e-15);
  sqlite3_stmt *s;
  cr_assert_eq(sqlite3_prepare_v2(db, "SELECT count(*) FROM fits", -1, &s, NULL), SQLITE_OK);
  cr_assert_eq(sqlite3_step(s), SQLITE_ROW);
  cr_expect_eq(sqlite3_column_int(s, 0), 0, "a pooled fit is not stored");
  sqlite3_finalize(s);
  cr_assert_eq(sw_fit_study(db, 1, &got, &err), JS_OK, "%s", err.msg);
  cr_expect_eq(got.n, 3);
  cr_assert_eq(sqlite3_prepare_v2(db, "SELECT count(*) FROM fits WHERE study_id = 1", -1, &s, NULL),
               SQLITE_OK);
  cr_assert_eq(sqlite3_step(s), SQLITE_ROW);
  cr_expect_eq(sqlite3_column_int(s, 0), 2, "one study's fit is stored, through the origin and free");
  sqlite3_finalize(s);
  sw_db_close(db);
}

static void collect_row(void *user, const sw_result_row *row) {
  char *order = user;
  strncat(order, row->run, 8);
}

/* Points are listed by their values, numbers as numbers: rho = 500 before 2500 (as text it
 * comes after), E = 5e7 before 1e9, and a text value (fall.mode) as text. */
Test(runner, points_are_listed_by_their_values) {
  const char *before[][2] = {
      {"grain.density=500\n", "grain.density=2500\n"},
      {"grain.youngs_modulus=50000000\ninit.seed=2", "grain.youngs_modulus=1000000000\ninit.seed=1"},
      {"a=1\nb=2\n", "a=1\nb=10\n"},
      {"a=-3\n", "a=0.5\n"},
      {"fall.mode=full\n", "fall.mode=short\n"},
      {"a=1\n", "a=1\nb=0\n"},
      {"a=1\n", "b=0\n"},
  };
  for (size_t k = 0; k < sizeof before / sizeof before[0]; k++) {
    const char *x = before[k][0], *y = before[k][1];
    cr_expect_lt(sw_point_order(x, strlen(x), y, strlen(y)), 0, "case %zu: %s before %s", k, x, y);
    cr_expect_gt(sw_point_order(y, strlen(y), x, strlen(x)), 0, "case %zu reversed", k);
    cr_expect_eq(sw_point_order(x, strlen(x), x, strlen(x)), 0, "case %zu: equal to itself", k);
  }
  char dir[] = "/tmp/jetsweep-order-XXXXXX", path[1100];
  sqlite3 *db = fresh_db(dir, path);
  js_error err = {0};
  const char *sql = "INSERT INTO studies VALUES (1, 'o', 'o.study', 'o.scene', 0);"
                    "INSERT INTO runs(id, study_id, point, replicate, status) VALUES "
                    "('c', 1, 'grain.density=8500\ninit.seed=1', 0, 'done'), "
                    "('a', 1, 'grain.density=500\ninit.seed=1', 0, 'done'), "
                    "('b', 1, 'grain.density=2500\ninit.seed=1', 0, 'done');";
  cr_assert_eq(sw_db_exec(db, sql, &err), JS_OK, "%s", err.msg);
  char order[16] = "";
  cr_assert_eq(sw_db_each_result(db, "o", collect_row, order, &err), JS_OK, "%s", err.msg);
  cr_expect_str_eq(order, "abc", "the runs of jetsweep results");
  sw_point_group *g;
  int n;
  cr_assert_eq(sw_replicates_collect(db, "o", &g, &n, &err), JS_OK, "%s", err.msg);
  cr_assert_eq(n, 3);
  cr_expect_str_eq(g[0].point, "grain.density=500\n", "the points of jetsweep results");
  cr_expect_str_eq(g[2].point, "grain.density=8500\n");
  sw_replicates_free(g, n);
  sw_db_close(db);
}

/* A kill during a checkpoint's write leaves checkpoint_*.h5.tmp: that is no checkpoint to resume
 * from (the engine would fail on every retry), nor is a damaged .h5; the run starts afresh. */
Test(runner, a_stale_or_damaged_checkpoint_is_not_resumed) {
  char dir[] = "/tmp/jetsweep-stale-XXXXXX", path[1100];
  cr_assert_not_null(mkdtemp(dir));
  js_h5_quiet(); /* the damaged file's HDF5 error stack is expected */
  cr_expect(!sw_has_checkpoint(dir), "an empty directory");
  snprintf(path, sizeof path, "%s/checkpoint_000000001000.h5.tmp", dir);
  FILE *f = fopen(path, "w");
  cr_assert_not_null(f);
  fclose(f);
  cr_expect(!sw_has_checkpoint(dir), "an empty .tmp left by a kill is not a checkpoint");
  snprintf(path, sizeof path, "%s/checkpoint_000000000500.h5", dir);
  f = fopen(path, "w");
  cr_assert_not_null(f);
  fputs("not HDF5", f);
  fclose(f);
  cr_expect(!sw_has_checkpoint(dir), "a damaged checkpoint is not one either");
}

/* A database with a study "t" and one done run whose point and results hold the given text
 * and numbers; returns its path in path. */
static void database_with_one_run(char *dir, char path[1100], const char *point, double v_jet) {
  sqlite3 *db = fresh_db(dir, path);
  js_error err = {0};
  char sql[1024];
  char *quoted = sqlite3_mprintf("%Q", point);
  snprintf(sql, sizeof sql,
           "INSERT INTO studies(name, file, scene, created) VALUES ('t', 'f', 'c', 0);"
           "INSERT INTO runs(id, study_id, point, replicate, status) VALUES ('0123456789abcdef', 1, %s, 0, "
           "'done');"
           "INSERT INTO results(run_id, v_jet_early, t_v_jet_early, omega_n, jet_formed) VALUES "
           "('0123456789abcdef', %.17g, 1e-3, 3e5, 1);",
           quoted, v_jet);
  sqlite3_free(quoted);
  cr_assert_eq(sw_db_exec(db, sql, &err), JS_OK, "%s", err.msg);
  sw_db_close(db);
}

/* jetsweep results marks a run whose press stopped at press.overlap_limit (its compression short
 * of the setting), one whose hold ended at press.hold_max_time (released creeping) and one whose
 * fall ended at fall.max_time; a run with none of these has no mark. */
Test(runner, results_mark_a_press_stopped_at_the_limit_and_a_hold_and_a_fall_at_their_time) {
  char dir[] = "/tmp/jetsweep-marks-XXXXXX", path[1100], msg[8192], jetsweep[1024];
  database_with_one_run(dir, path, "grain.density=2000\n", 1.0);
  char *res[] = {(char *)th_bin("jetsweep", jetsweep, sizeof jetsweep), "results", "t", "--db", path, NULL};
  cr_assert_eq(th_spawn(res, msg, sizeof msg), 0, "%s", msg);
  cr_expect(!strstr(msg, "press.overlap_limit") && !strstr(msg, "press.hold_max_time") &&
                !strstr(msg, "fall.max_time"),
            "%s", msg);
  sqlite3 *raw;
  cr_assert_eq(sqlite3_open(path, &raw), SQLITE_OK);
  cr_assert_eq(
      sqlite3_exec(raw,
                   "UPDATE results SET press_end = 'overlap_limit', hold_end = 'hold_max_time', fall_end = "
                   "'fall_max_time'",
                   NULL, NULL, NULL),
      SQLITE_OK);
  sqlite3_close(raw);
  cr_assert_eq(th_spawn(res, msg, sizeof msg), 0, "%s", msg);
  cr_expect(strstr(msg, "[press stopped at press.overlap_limit]"), "%s", msg);
  cr_expect(strstr(msg, "[hold ended at press.hold_max_time]"), "%s", msg);
  cr_expect(strstr(msg, "[fall ended at fall.max_time]"), "%s", msg);
}

/* The CSV of results and export: RFC 4180 quoting (a quote inside a value is doubled, a comma
 * or a newline quotes the field) and numbers that read back to the database's double. */
Test(runner, csv_quotes_by_rfc4180_and_numbers_round_trip) {
  char dir[] = "/tmp/jetsweep-csv-XXXXXX", path[1100], msg[8192], jetsweep[1024], csv[1200];
  const double v = 0.1 + 0.2; /* 0.30000000000000004: %.9g would write 0.3 */
  database_with_one_run(dir, path, "init.file=a \"b\", c.csv\n", v);
  char *res[] = {
      (char *)th_bin("jetsweep", jetsweep, sizeof jetsweep), "results", "t", "--db", path, "--csv", NULL};
  cr_assert_eq(th_spawn(res, msg, sizeof msg), 0, "%s", msg);
  cr_expect(strstr(msg, ",\"init.file=a \"\"b\"\", c.csv\",0.30000000000000004,0.001,300000,\n") != NULL,
            "%s", msg);
  snprintf(csv, sizeof csv, "%s/r.csv", dir);
  char *exp[] = {jetsweep, "export", "t", "--db", path, "--csv", csv, NULL};
  cr_assert_eq(th_spawn(exp, msg, sizeof msg), 0, "%s", msg);
  FILE *f = fopen(csv, "r");
  cr_assert_not_null(f);
  char line[2][512] = {"", ""};
  cr_assert_not_null(fgets(line[0], sizeof line[0], f));
  cr_assert_not_null(fgets(line[1], sizeof line[1], f));
  fclose(f);
  /* wide: a column per key of the points, then whether a jet formed and V_jet with its unit */
  cr_expect(!strncmp(line[0], "run,replicate,status,attempts,init.file,jet_formed,v_jet_early (m/s),", 69),
            "%s", line[0]);
  const char *before = ",\"a \"\"b\"\", c.csv\",1,", *field = strstr(line[1], before);
  cr_assert_not_null(field, "%s", line[1]);
  cr_expect(strtod(field + strlen(before), NULL) == v, "export must give back the stored double: %s",
            line[1]);
}

/* A damaged database answers with an error naming it (exit 4), never with an empty table and
 * exit 0: status, results, export, fit, plan and run. */
Test(runner, a_damaged_database_is_an_error_naming_it) {
  char dir[] = "/tmp/jetsweep-damaged-XXXXXX", path[1100], msg[8192], jetsweep[1024], csv[1200];
  database_with_one_run(dir, path, "grain.density=2000\n", 1.0);
  /* overwrite the root pages of the runs and results tables with garbage */
  long long page = db_int(path, "PRAGMA page_size");
  long long roots[2] = {db_int(path, "SELECT rootpage FROM sqlite_master WHERE name = 'runs'"),
                        db_int(path, "SELECT rootpage FROM sqlite_master WHERE name = 'results'")};
  int fd = open(path, O_WRONLY);
  cr_assert(fd >= 0 && page > 0 && roots[0] > 1 && roots[1] > 1);
  char junk[65536];
  memset(junk, 0x5a, sizeof junk);
  for (int k = 0; k < 2; k++)
    cr_assert_eq(pwrite(fd, junk, (size_t)page, (off_t)((roots[k] - 1) * page)), page);
  close(fd);
  th_bin("jetsweep", jetsweep, sizeof jetsweep);
  snprintf(csv, sizeof csv, "%s/r.csv", dir);
  char study[1100], cwd[1024], scene_line[1300];
  cr_assert_not_null(getcwd(cwd, sizeof cwd));
  snprintf(scene_line, sizeof scene_line,
           "[study]\nname = t\nscene = %s/studies/scenes/quick.scene\n[sweep]\nrho = 1000, 2000\n", cwd);
  th_write_file(study, sizeof study, "t.study", scene_line);
  char *cmds[][9] = {
      {jetsweep, "status", "--db", path, NULL},
      {jetsweep, "status", "t", "--db", path, NULL},
      {jetsweep, "results", "t", "--db", path, NULL},
      {jetsweep, "results", "t", "--csv", "--db", path, NULL},
      {jetsweep, "export", "t", "--csv", csv, "--db", path, NULL},
      {jetsweep, "fit", "t", "--db", path, NULL},
      {jetsweep, "plan", study, "--db", path, NULL},
      {jetsweep, "run", study, "--db", path, "--out", dir, NULL},
  };
  for (size_t k = 0; k < sizeof cmds / sizeof cmds[0]; k++) {
    int rc = th_spawn(cmds[k], msg, sizeof msg);
    cr_expect_eq(rc, 4, "%s %s: exit %d: %s", cmds[k][1], cmds[k][2], rc, msg);
    cr_expect(strstr(msg, "malformed") && strstr(msg, path), "%s %s: the message must name the database: %s",
              cmds[k][1], cmds[k][2], msg);
  }
}

/* Two studies that share a point on one scene each get their own run of it: the run id has
 * the study's name in it (the second study used to find the run taken, run nothing and exit 0
 * with no results). */
Test(runner, two_studies_sharing_a_point_each_run_it, .timeout = 600) {
  char dir[] = "/tmp/jetsweep-share-XXXXXX", db[1100], out[1100], msg[8192], jetsweep[1024], cwd[1024];
  char text[2][1400], path[2][1100];
  sweep_dirs(dir, db, out, jetsweep);
  cr_assert_not_null(getcwd(cwd, sizeof cwd));
  for (int k = 0; k < 2; k++) {
    snprintf(text[k], sizeof text[k],
             "[study]\nname = share-%d\nscene = %s/studies/scenes/test-process.scene\n[sweep]\nrho = %s\n", k,
             cwd, k ? "2000, 4000" : "2000");
    th_write_file(path[k], sizeof path[k], "s.study", text[k]);
    char *argv[] = {jetsweep, "run", path[k], "-j", "2", "--db", db, "--out", out, NULL};
    cr_assert_eq(th_spawn(argv, msg, sizeof msg), 0, "study %d: %s", k, msg);
  }
  cr_expect_eq(db_int(db, "SELECT count(*) FROM run_view WHERE study = 'share-0' AND status = 'done'"), 1);
  cr_expect_eq(db_int(db, "SELECT count(*) FROM run_view WHERE study = 'share-1' AND status = 'done'"), 2,
               "the shared point must be run for the second study too");
  char *res[] = {jetsweep, "results", "share-1", "--db", db, "--csv", NULL};
  cr_assert_eq(th_spawn(res, msg, sizeof msg), 0, "%s", msg);
  cr_expect(strstr(msg, "grain.density=2000") && strstr(msg, "grain.density=4000"), "%s", msg);
}

/* jetsweep cancel cancels every job of the study: it stopped at 254 (a fixed argv), silently.
 * A stand-in scancel on PATH records what it is given. */
Test(runner, cancel_reaches_every_slurm_job) {
  char dir[] = "/tmp/jetsweep-cancel-XXXXXX", path[1100], msg[8192], jetsweep[1024], cwd[1024];
  sqlite3 *db = fresh_db(dir, path);
  js_error err = {0};
  cr_assert_eq(
      sw_db_exec(db, "INSERT INTO studies(name, file, scene, created) VALUES ('t', 'f', 'c', 0)", &err),
      JS_OK, "%s", err.msg);
  enum { JOBS = 300 };
  for (int k = 0; k < JOBS; k++) {
    char sql[512];
    snprintf(sql, sizeof sql,
             "INSERT INTO runs(id, study_id, point, replicate, status, backend, slurm_job, slurm_task) "
             "VALUES ('%016x', 1, 'p=%d', 0, 'running', 'slurm', %d, 0)",
             k, k, 5000 + k);
    cr_assert_eq(sw_db_exec(db, sql, &err), JS_OK, "%s", err.msg);
  }
  sw_db_close(db);
  char fake[1200], log[1200], text[1500], study[1100], study_text_buf[1400], new_path[4096];
  snprintf(fake, sizeof fake, "%s/scancel", dir);
  snprintf(log, sizeof log, "%s/scancel.log", dir);
  snprintf(text, sizeof text, "#!/bin/sh\nfor j in \"$@\"; do echo \"$j\" >> '%s'; done\n", log);
  FILE *f = fopen(fake, "w");
  cr_assert_not_null(f);
  fputs(text, f);
  fclose(f);
  cr_assert_eq(chmod(fake, 0755), 0);
  snprintf(new_path, sizeof new_path, "%s:%s", dir, getenv("PATH"));
  setenv("PATH", new_path, 1);
  cr_assert_not_null(getcwd(cwd, sizeof cwd));
  snprintf(study_text_buf, sizeof study_text_buf,
           "[study]\nname = t\nscene = %s/studies/scenes/quick.scene\n[sweep]\nrho = 1, 2\n", cwd);
  th_write_file(study, sizeof study, "t.study", study_text_buf);
  char *argv[] = {(char *)th_bin("jetsweep", jetsweep, sizeof jetsweep), "cancel", study, "--db", path, NULL};
  cr_assert_eq(th_spawn(argv, msg, sizeof msg), 0, "%s", msg);
  cr_expect(strstr(msg, "cancelled 300 Slurm jobs") != NULL, "%s", msg);
  f = fopen(log, "r");
  cr_assert_not_null(f);
  int n = 0, last = 0;
  for (int job; fscanf(f, "%d", &job) == 1; n++) last = job;
  fclose(f);
  cr_expect_eq(n, JOBS, "scancel must be given every job");
  cr_expect_eq(last, 5000 + JOBS - 1);
}

/* How many allocations argv makes, with the failing allocator preloaded but no limit. */
static long allocations_of(char *const argv[], const char *dir) {
  char count[1200], msg[4096];
  snprintf(count, sizeof count, "%s/count", dir);
  setenv("FAIL_MALLOC_COUNT", count, 1);
  th_spawn(argv, msg, sizeof msg);
  unsetenv("FAIL_MALLOC_COUNT");
  FILE *f = fopen(count, "r");
  long n = -1;
  if (f && fscanf(f, "%ld", &n) != 1) n = -1;
  if (f) fclose(f);
  return n;
}

/* Every allocation of a query, failed in turn (tests/fault/failmalloc.c, after SQLite's
 * fault.c): the command either ends with one error line and exit 4 or 5, or succeeds with the
 * whole answer; never a crash, never a partial answer with exit 0. */
Test(runner, every_allocation_failure_of_a_query_ends_cleanly, .timeout = 900) {
  const char *lib = getenv("FAILMALLOC");
  if (!lib || (getenv("JETSIM_SANITIZED") && atoi(getenv("JETSIM_SANITIZED"))))
    cr_skip_test("no FAILMALLOC, or a sanitized build (the preload and ASan's allocator exclude each other)");
  char dir[] = "/tmp/jetsweep-oom-XXXXXX", path[1100], jetsweep[1024], csv[1200];
  database_with_one_run(dir, path, "grain.density=2000\n", 1.25);
  th_bin("jetsweep", jetsweep, sizeof jetsweep);
  snprintf(csv, sizeof csv, "%s/r.csv", dir);
  char *cmds[][8] = {
      {jetsweep, "status", "--db", path, NULL},
      {jetsweep, "results", "t", "--db", path, NULL},
      {jetsweep, "export", "t", "--csv", csv, "--db", path, NULL},
  };
  char *help[] = {jetsweep, "--help", NULL};
  setenv("LD_PRELOAD", lib, 1);
  const long base = allocations_of(help, dir); /* the libraries' own, before main */
  cr_assert(base > 0, "the preloaded allocator did not count");
  for (size_t c = 0; c < sizeof cmds / sizeof cmds[0]; c++) {
    static char want[16384], got[16384];
    const long total = allocations_of(cmds[c], dir);
    cr_assert(total > base, "%s: %ld allocations", cmds[c][1], total);
    unsetenv("LD_PRELOAD");
    cr_assert_eq(th_spawn(cmds[c], want, sizeof want), 0, "%s", want);
    setenv("LD_PRELOAD", lib, 1);
    int failures = 0;
    for (long n = base; n <= total; n++) {
      char limit[32];
      snprintf(limit, sizeof limit, "%ld", n);
      setenv("FAIL_MALLOC_AFTER", limit, 1);
      int rc = th_spawn(cmds[c], got, sizeof got);
      unsetenv("FAIL_MALLOC_AFTER");
      if (rc == 0) {
        cr_expect_str_eq(got, want, "%s, allocation %ld failed: exit 0 with another answer", cmds[c][1],
                         n - base);
      } else {
        failures++;
        cr_expect(rc == 4 || rc == 5, "%s, allocation %ld failed: exit %d: %s", cmds[c][1], n - base, rc,
                  got);
        cr_expect(strstr(got, "jetsweep: error: ") != NULL, "%s, allocation %ld failed: no error line: %s",
                  cmds[c][1], n - base, got);
      }
    }
    cr_expect(failures > 0, "%s: no allocation failure was seen", cmds[c][1]);
  }
  unsetenv("LD_PRELOAD");
}
