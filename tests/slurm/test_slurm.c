/* jetsweep's Slurm backend on a real single-node Slurm (tests/slurm/cluster.sh starts munged,
 * slurmctld and slurmd for each test and stops them by their pids). What is compared:
 * - results through Slurm are bit-identical to the local backend's for the same points, and
 *   an array larger than the cluster's MaxArraySize (4 here) is split;
 * - --detach then `jetsweep sync`: every run ingested exactly once, a numerical failure
 *   (exit 3) recorded with its class and not resubmitted;
 * - a task cancelled mid-run (scancel) while its runner is killed (SIGKILL): the restarted
 *   runner resubmits it, the engine resumes from its checkpoint, and the result equals an
 *   uninterrupted run;
 * - slurmctld stopped for a while: the runner waits and retries instead of failing;
 * - `jetsweep cancel` stops a study's jobs (they checkpoint); a later sync resubmits them and
 *   they resume;
 * - a run that finished but was never recorded is recorded from its run.h5, not submitted again.
 * The tests skip themselves when not run as root or when Slurm is not installed. */

#include <criterion/criterion.h>
#include <dirent.h>
#include <signal.h>
#include <sqlite3.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "helpers.h"

static char cluster_dir[128], conf_env[512], work[256];
static pid_t background_runner; /* killed at the end of a test that failed before reaping it */

static const char *repo_path(const char *rel, char *buf, size_t len) {
  char cwd[512];
  cr_assert_not_null(getcwd(cwd, sizeof cwd));
  snprintf(buf, len, "%s/%s", cwd, rel);
  return buf;
}

static const char *jetsweep(void) {
  static char buf[1024];
  snprintf(buf, sizeof buf, "%s", th_jetsim());
  strcpy(strrchr(buf, '/') + 1, "jetsweep");
  return buf;
}

static int cluster(const char *cmd) {
  char script[1024], out[4096];
  char *argv[] = {"/bin/sh", (char *)repo_path("tests/slurm/cluster.sh", script, sizeof script), (char *)cmd,
                  cluster_dir, NULL};
  int rc = th_spawn(argv, out, sizeof out);
  if (rc != 0 && rc != 77) cr_log_error("cluster.sh %s: %s", cmd, out);
  return rc;
}

static void start_cluster(void) {
  snprintf(cluster_dir, sizeof cluster_dir, "/tmp/jetsweep-slurm-XXXXXX");
  cr_assert_not_null(mkdtemp(cluster_dir));
  snprintf(work, sizeof work, "%s/work", cluster_dir);
  cr_assert_eq(mkdir(work, 0777), 0);
  int rc = cluster("start");
  if (rc == 77) cr_skip_test("needs root and Debian's slurm-wlm and munge");
  cr_assert_eq(rc, 0, "the test cluster did not start (logs in %s)", cluster_dir);
  snprintf(conf_env, sizeof conf_env, "%s/slurm.conf", cluster_dir);
  setenv("SLURM_CONF", conf_env, 1);
}

static void stop_cluster(void) {
  if (background_runner > 0) kill(background_runner, SIGKILL), waitpid(background_runner, NULL, 0);
  if (cluster_dir[0]) cluster("stop");
}

TestSuite(slurm, .init = start_cluster, .fini = stop_cluster, .timeout = 600);

/* A study on the small process scene in the work directory. */
static const char *write_study(const char *name, const char *body, char *path, size_t len) {
  char scene[1024];
  snprintf(path, len, "%s/%s.study", work, name);
  FILE *f = fopen(path, "w");
  cr_assert_not_null(f);
  fprintf(f, "[study]\nname = %s\nscene = %s\n%s", name,
          repo_path("studies/scenes/test-process.scene", scene, sizeof scene), body);
  fclose(f);
  return path;
}

/* jetsweep with args (NULL-terminated after study) on the database and output tree tag. */
static int sweep(char *out, int len, const char *cmd, const char *study, const char *tag, char *const *more) {
  char db[512], dir[512];
  snprintf(db, sizeof db, "%s/%s.db", work, tag);
  snprintf(dir, sizeof dir, "%s/%s", work, tag);
  char *argv[32] = {(char *)jetsweep(), (char *)cmd, (char *)study, "--db", db, "--out", dir};
  int n = 7;
  for (int k = 0; more && more[k]; k++) argv[n++] = more[k];
  argv[n] = NULL;
  return th_spawn(argv, out, len);
}

static pid_t sweep_in_background(const char *study, const char *tag, const char *log) {
  char db[512], dir[512];
  snprintf(db, sizeof db, "%s/%s.db", work, tag);
  snprintf(dir, sizeof dir, "%s/%s", work, tag);
  pid_t pid = fork();
  cr_assert_neq(pid, -1);
  if (pid == 0) {
    if (!freopen(log, "w", stderr) || dup2(2, 1) < 0) _exit(127);
    execl(jetsweep(), jetsweep(), "run", study, "--backend", "slurm", "--poll", "1", "--db", db, "--out", dir,
          (char *)NULL);
    _exit(127);
  }
  background_runner = pid;
  return pid;
}

static sqlite3 *open_db(const char *tag) {
  char db[512];
  snprintf(db, sizeof db, "%s/%s.db", work, tag);
  sqlite3 *h;
  cr_assert_eq(sqlite3_open(db, &h), SQLITE_OK);
  sqlite3_busy_timeout(h, 10000);
  return h;
}

static long long query_int(sqlite3 *db, const char *sql) {
  sqlite3_stmt *s;
  cr_assert_eq(sqlite3_prepare_v2(db, sql, -1, &s, NULL), SQLITE_OK, "%s: %s", sql, sqlite3_errmsg(db));
  long long v = sqlite3_step(s) == SQLITE_ROW ? sqlite3_column_int64(s, 0) : -1;
  sqlite3_finalize(s);
  return v;
}

/* Waits up to max_s for sql to give a nonzero count (the runner may not have created the
 * schema yet). */
static bool wait_for(sqlite3 *db, const char *sql, double max_s) {
  for (double t = 0; t < max_s; t += 0.25) {
    sqlite3_stmt *s;
    bool yes = false;
    if (sqlite3_prepare_v2(db, sql, -1, &s, NULL) == SQLITE_OK)
      yes = sqlite3_step(s) == SQLITE_ROW && sqlite3_column_int64(s, 0) > 0;
    sqlite3_finalize(s);
    if (yes) return true;
    usleep(250000);
  }
  return false;
}

static bool file_contains(const char *path, const char *text) {
  FILE *f = fopen(path, "r");
  if (!f) return false;
  static char buf[1 << 16];
  size_t n = fread(buf, 1, sizeof buf - 1, f);
  fclose(f);
  buf[n] = '\0';
  return strstr(buf, text) != NULL;
}

/* The run directory of the study's only run (its artifact's directory). */
static void only_run_dir(sqlite3 *db, char *dir, size_t len) {
  sqlite3_stmt *s;
  sqlite3_prepare_v2(db, "SELECT artifact FROM runs", -1, &s, NULL);
  cr_assert_eq(sqlite3_step(s), SQLITE_ROW);
  snprintf(dir, len, "%s", (const char *)sqlite3_column_text(s, 0));
  sqlite3_finalize(s);
  *strrchr(dir, '/') = '\0';
}

/* Waits up to max_s for the engine's first checkpoint in dir. */
static bool wait_for_checkpoint(const char *dir, double max_s) {
  for (double t = 0; t < max_s; t += 0.25) {
    DIR *d = opendir(dir);
    struct dirent *e;
    bool found = false;
    while (d && (e = readdir(d)))
      if (!strncmp(e->d_name, "checkpoint_", 11)) found = true;
    if (d) closedir(d);
    if (found) return true;
    usleep(250000);
  }
  return false;
}

/* Runs of two databases with the same id whose V_jet differ (or are missing in one). */
static long long results_differ(const char *tag_a, const char *tag_b) {
  sqlite3 *a = open_db(tag_a);
  char sql[1024];
  snprintf(sql, sizeof sql, "ATTACH '%s/%s.db' AS b", work, tag_b);
  cr_assert_eq(sqlite3_exec(a, sql, NULL, NULL, NULL), SQLITE_OK);
  long long n =
      query_int(a, "SELECT count(*) FROM results x LEFT JOIN b.results y ON y.run_id = x.run_id "
                   "WHERE y.run_id IS NULL OR x.v_jet_early IS NOT y.v_jet_early OR x.steps != y.steps");
  sqlite3_close(a);
  return n;
}

Test(slurm, results_equal_the_local_backend_and_big_arrays_are_split) {
  char path[512], out[16384];
  write_study("five", "[sweep]\nrho = 2000, 3000, 4000, 5000, 6000\n", path, sizeof path);
  char *slurm_args[] = {"--backend", "slurm", "--poll", "1", "--max-parallel", "2", NULL};
  int rc = sweep(out, sizeof out, "run", path, "viaslurm", slurm_args);
  cr_assert_eq(rc, 0, "slurm sweep: %s", out);
  sqlite3 *db = open_db("viaslurm");
  cr_expect_eq(query_int(db, "SELECT count(*) FROM runs WHERE status = 'done' AND attempts = 1"), 5, "%s",
               out);
  /* MaxArraySize = 4: five runs need two arrays, tasks 0-3 and 0 */
  cr_expect_eq(query_int(db, "SELECT count(DISTINCT slurm_job) FROM runs"), 2);
  cr_expect_eq(query_int(db, "SELECT max(slurm_task) FROM runs"), 3);
  cr_expect_eq(query_int(db,
                         "SELECT count(*) FROM (SELECT slurm_job, count(*) c FROM runs GROUP BY slurm_job) "
                         "WHERE c = 4"),
               1);
  sqlite3_close(db);
  char *local_args[] = {"-j", "2", NULL};
  rc = sweep(out, sizeof out, "run", path, "local", local_args);
  cr_assert_eq(rc, 0, "local sweep: %s", out);
  cr_expect_eq(results_differ("viaslurm", "local"), 0, "Slurm and local results differ");
  cr_expect_eq(results_differ("local", "viaslurm"), 0, "Slurm and local results differ");
}

Test(slurm, detach_then_sync_ingests_every_run_once) {
  char path[512], out[16384];
  /* press.max_time = 1e-4: the press cannot finish, the engine exits 3 (numerical) */
  write_study("detach", "[sweep]\npress.max_time = 1e-4, 0.2, 0.3\n", path, sizeof path);
  char *detach[] = {"--backend", "slurm", "--detach", NULL};
  cr_assert_eq(sweep(out, sizeof out, "run", path, "detach", detach), 0, "%s", out);
  sqlite3 *db = open_db("detach");
  cr_expect_eq(query_int(db, "SELECT count(*) FROM runs WHERE status = 'running' AND slurm_job IS NOT NULL"),
               3, "--detach returns with the runs submitted: %s", out);
  bool settled = false;
  for (int k = 0; k < 120 && !settled; k++) {
    int rc = sweep(out, sizeof out, "sync", path, "detach", NULL);
    cr_assert(rc == 0 || rc == 3, "sync: exit %d: %s", rc, out); /* 3: it recorded a failed run */
    settled = query_int(db, "SELECT count(*) FROM runs WHERE status IN ('done', 'failed')") == 3;
    if (!settled) sleep(1);
  }
  cr_assert(settled, "the runs did not end: %s", out);
  cr_expect_eq(query_int(db, "SELECT count(*) FROM runs WHERE status = 'done'"), 2);
  cr_expect_eq(query_int(db, "SELECT count(*) FROM runs WHERE failure = 'numerical' AND exit_code = 3"), 1);
  cr_expect_eq(query_int(db, "SELECT count(*) FROM runs WHERE attempts != 1"), 0,
               "a run was submitted twice");
  cr_expect_eq(query_int(db, "SELECT count(*) FROM results"), 2);
  /* one more sync: nothing to ingest, nothing to submit; the exit status says how the study
   * stands: a point failed for good (doc/jetsweep.md, "Exit status of jetsweep run") */
  cr_assert_eq(sweep(out, sizeof out, "sync", path, "detach", NULL), 3, "%s", out);
  cr_expect(strstr(out, "ran 0, done 0, failed 0") != NULL, "a settled study was touched again: %s", out);
  cr_expect_eq(query_int(db, "SELECT count(DISTINCT slurm_job) FROM runs"), 1);
  sqlite3_close(db);
}

Test(slurm, a_cancelled_task_resumes_from_its_checkpoint_after_the_runner_is_killed) {
  char path[512], out[16384], log[512], dir[1024];
  write_study("cancel", "[fixed]\njet.time = 20e-3\noutput.checkpoint_interval = 10e-3\n", path, sizeof path);
  snprintf(log, sizeof log, "%s/runner.log", work);
  pid_t runner = sweep_in_background(path, "cancel", log);
  sqlite3 *db = open_db("cancel");
  cr_assert(wait_for(db, "SELECT count(*) FROM runs WHERE slurm_job IS NOT NULL", 60), "never submitted");
  long long job = query_int(db, "SELECT slurm_job FROM runs");
  only_run_dir(db, dir, sizeof dir);
  /* wait for the engine's first checkpoint, then cancel the task and kill the runner */
  cr_assert(wait_for_checkpoint(dir, 60), "no checkpoint in %s", dir);
  char job_text[32];
  snprintf(job_text, sizeof job_text, "%lld", job);
  char *scancel[] = {"/usr/bin/scancel", job_text, NULL};
  cr_assert_eq(th_spawn(scancel, out, sizeof out), 0, "scancel: %s", out);
  kill(runner, SIGKILL);
  waitpid(runner, NULL, 0);
  background_runner = 0;
  char engine_log[1100];
  snprintf(engine_log, sizeof engine_log, "%s/engine.log", dir);
  for (int k = 0; k < 120 && !file_contains(engine_log, "interrupted at step"); k++) usleep(250000);
  cr_assert(file_contains(engine_log, "interrupted at step"), "the engine did not stop on scancel");
  cr_expect_eq(query_int(db, "SELECT count(*) FROM runs WHERE status = 'running'"), 1,
               "the dead runner's lease");

  char *slurm_args[] = {"--backend", "slurm", "--poll", "1", NULL};
  cr_assert_eq(sweep(out, sizeof out, "run", path, "cancel", slurm_args), 0, "restart: %s", out);
  cr_expect_eq(query_int(db, "SELECT count(*) FROM runs WHERE status = 'done' AND attempts = 2"), 1, "%s",
               out);
  cr_expect_neq(query_int(db, "SELECT slurm_job FROM runs"), job, "the lost task was not resubmitted");
  cr_expect(file_contains(engine_log, "resuming from"), "the resubmitted task did not resume");
  sqlite3_close(db);
  /* the resumed run's result equals an uninterrupted one */
  cr_assert_eq(sweep(out, sizeof out, "run", path, "cancel-local", NULL), 0, "local: %s", out);
  cr_expect_eq(results_differ("cancel", "cancel-local"), 0,
               "the resumed run differs from an uninterrupted one");
}

Test(slurm, the_runner_waits_while_slurmctld_is_down) {
  char path[512], log[512];
  write_study("ctld", "[sweep]\nrho = 2000, 3000\n", path, sizeof path);
  snprintf(log, sizeof log, "%s/runner.log", work);
  pid_t runner = sweep_in_background(path, "ctld", log);
  sqlite3 *db = open_db("ctld");
  cr_assert(wait_for(db, "SELECT count(*) = 2 FROM runs WHERE slurm_job IS NOT NULL", 60), "never submitted");
  cr_assert_eq(cluster("stopctld"), 0);
  sleep(15); /* longer than the runs: their ends are reported once slurmctld is back */
  cr_assert_eq(cluster("startctld"), 0);
  int status = 0;
  pid_t ended = 0;
  for (int k = 0; k < 480 && (ended = waitpid(runner, &status, WNOHANG)) == 0; k++) usleep(250000);
  if (ended == runner) background_runner = 0;
  cr_assert(ended == runner && WIFEXITED(status) && WEXITSTATUS(status) == 0, "the runner failed (log %s)",
            log);
  cr_expect(file_contains(log, "trying again"), "the runner never saw slurmctld down");
  cr_expect_eq(query_int(db, "SELECT count(*) FROM runs WHERE status = 'done' AND attempts = 1"), 2);
  sqlite3_close(db);
}

Test(slurm, cancel_stops_the_jobs_and_a_later_sync_resumes_them) {
  char path[512], out[16384], dir[1024], engine_log[1100];
  write_study("pause", "[fixed]\njet.time = 20e-3\noutput.checkpoint_interval = 10e-3\n", path, sizeof path);
  char *detach[] = {"--backend", "slurm", "--detach", NULL};
  cr_assert_eq(sweep(out, sizeof out, "run", path, "pause", detach), 0, "%s", out);
  sqlite3 *db = open_db("pause");
  long long job = query_int(db, "SELECT slurm_job FROM runs");
  only_run_dir(db, dir, sizeof dir);
  snprintf(engine_log, sizeof engine_log, "%s/engine.log", dir);
  /* cancel once the engine has written a checkpoint */
  cr_assert(wait_for_checkpoint(dir, 60), "no checkpoint in %s", dir);
  cr_assert_eq(sweep(out, sizeof out, "cancel", path, "pause", NULL), 0, "%s", out);
  cr_expect(strstr(out, "cancelled 1 Slurm jobs") != NULL, "%s", out);
  for (int k = 0; k < 120 && !file_contains(engine_log, "interrupted at step"); k++) usleep(250000);
  cr_assert(file_contains(engine_log, "interrupted at step"), "the engine did not stop on cancel");
  /* sync until the run is done: it is resubmitted and resumes */
  bool done = false;
  for (int k = 0; k < 120 && !done; k++) {
    int rc = sweep(out, sizeof out, "sync", path, "pause", NULL);
    cr_assert(rc == 0, "sync: exit %d: %s", rc, out);
    done = query_int(db, "SELECT count(*) FROM runs WHERE status = 'done'") == 1;
    if (!done) sleep(1);
  }
  cr_assert(done, "the cancelled run never finished: %s", out);
  cr_expect_eq(query_int(db, "SELECT attempts FROM runs"), 2);
  cr_expect_neq(query_int(db, "SELECT slurm_job FROM runs"), job, "it must have been resubmitted");
  cr_expect(file_contains(engine_log, "resuming from"), "the resubmitted task did not resume");
  sqlite3_close(db);
}

/* A run whose engine finished but whose runner never recorded it (its row interrupted, no result,
 * run.h5 complete and no checkpoint) is recorded from run.h5 by the next runner, not submitted
 * to Slurm again: no new array job, run.h5 untouched, one result. */
Test(slurm, a_finished_run_the_runner_did_not_record_is_not_submitted_again) {
  char path[512], out[16384], dir[1024], h5[1100];
  write_study("finished", "", path, sizeof path);
  char *slurm_args[] = {"--backend", "slurm", "--poll", "1", NULL};
  cr_assert_eq(sweep(out, sizeof out, "run", path, "finished", slurm_args), 0, "%s", out);
  sqlite3 *db = open_db("finished");
  long long job = query_int(db, "SELECT slurm_job FROM runs");
  only_run_dir(db, dir, sizeof dir);
  snprintf(h5, sizeof h5, "%s/run.h5", dir);
  struct stat before, after;
  cr_assert_eq(stat(h5, &before), 0);
  /* the moment after the engine ended and before its runner recorded it */
  cr_assert_eq(sqlite3_exec(db,
                            "DELETE FROM results; UPDATE runs SET status = 'interrupted', slurm_job = NULL, "
                            "slurm_task = NULL",
                            NULL, NULL, NULL),
               SQLITE_OK);
  cr_assert_eq(sweep(out, sizeof out, "run", path, "finished", slurm_args), 0, "%s", out);
  cr_expect(strstr(out, "recorded without running it again") != NULL, "%s", out);
  cr_expect(strstr(out, "submitted") == NULL, "nothing may go to Slurm again: %s", out);
  cr_expect_eq(query_int(db, "SELECT count(*) FROM runs WHERE status = 'done'"), 1);
  cr_expect_eq(query_int(db, "SELECT count(*) FROM results"), 1);
  cr_expect_eq(query_int(db, "SELECT count(*) FROM runs WHERE slurm_job IS NOT NULL"), 0,
               "no new array job (the first was job %lld)", job);
  cr_assert_eq(stat(h5, &after), 0);
  cr_expect(before.st_mtim.tv_sec == after.st_mtim.tv_sec && before.st_mtim.tv_nsec == after.st_mtim.tv_nsec,
            "run.h5 was written again");
  sqlite3_close(db);
}
