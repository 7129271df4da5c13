/* jetsweep: the study runner's command line. Errors end as one line on stderr and exit 2
 * (bad input), 3 (run/sync: a point of the study failed for good), 4 (I/O, database). */

#include <errno.h>
#include <gsl/gsl_errno.h>
#include <limits.h>
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "accuracy.h"
#include "db.h"
#include "figure.h"
#include "fit.h"
#include "jetsim.h"
#include "joblog.h"
#include "options.h"
#include "replicates.h"
#include "report.h"
#include "sched.h"
#include "slurm.h"
#include "study.h"
#include "task.h"

static const char USAGE[] =
    "usage:\n"
    "  jetsweep --help | --version\n"
    "  jetsweep plan STUDY [--db FILE]\n"
    "  jetsweep run STUDY [-j N] [--threads T] [--timeout S] [--retries N] [--db FILE] [--out DIR] [--jetsim "
    "PATH]\n"
    "  jetsweep run STUDY --backend slurm [--partition P] [--time T] [--cpus-per-run C] [--max-parallel K]\n"
    "               [--detach] [--poll S] [--retries N] [--db FILE] [--out DIR] [--jetsim PATH]\n"
    "  jetsweep sync STUDY [--partition P] [--time T] [--cpus-per-run C] [--max-parallel K] [...]\n"
    "  jetsweep cancel STUDY [--db FILE]\n"
    "  jetsweep report accuracy STUDY [--plots DIR] [--db FILE]\n"
    "  jetsweep status [STUDY] [--db FILE]\n"
    "  jetsweep results STUDY [--csv] [--db FILE]\n"
    "  jetsweep fit STUDY... [--db FILE]\n"
    "  jetsweep export STUDY --csv FILE [--db FILE]\n"
    "  jetsweep log STUDY [--db FILE]\n"
    "  jetsweep plot STUDY [--plots DIR] [--db FILE]\n"
    "  jetsweep figure PNG STUDY... [--db FILE]\n"
    "\n"
    "  plan     print the study's expanded points (id, replicate, overrides); with a database,\n"
    "           say which are new, unchanged, or in the database but no longer in the file (kept)\n"
    "  run      run every point not done yet, -j N engines at once (default 1; -j x --threads must\n"
    "           not exceed the cores); resumes interrupted runs from their checkpoints; records the\n"
    "           results, then fits V_jet = beta sqrt(k_n/m*). Ctrl-C stops the engines (they\n"
    "           checkpoint) and marks their runs interrupted: the same command resumes.\n"
    "           --backend slurm submits the runnable runs as Slurm job arrays (split at the\n"
    "           cluster's MaxArraySize, at most K tasks of an array at once, C cpus = engine\n"
    "           threads per run) and polls squeue every S s (default 10, backed off up to 60 s\n"
    "           while slurmctld does not answer) until every run has ended; --detach returns\n"
    "           after submitting. results/ must be on a file system the nodes share, and jetsim\n"
    "           and jetsweep at the same paths on every node.\n"
    "  sync     slurm: ingest the runs that ended, mark lost or cancelled ones interrupted and\n"
    "           resubmit what is runnable (they resume from their checkpoints); then return\n"
    "  cancel   slurm: scancel the study's jobs; the next sync or run marks them interrupted\n"
    "  report accuracy  for a study with [vary] axes (studies/accuracy.study): V_jet and the E_k\n"
    "           peak per value with their seed scatter, the error against each axis's [reference],\n"
    "           the cost (wall, CPU, particle-steps), and the cheapest values within 1/2/5 %;\n"
    "           a PNG in DIR (default results/plots)\n"
    "  status   runs per status, per study\n"
    "  results  one row per run: id, status, V_jet (or \"no jet\"), sqrt(k_n/m*), ball load at\n"
    "           release, overrides, and a mark where the press stopped at press.overlap_limit or\n"
    "           the hold at press.hold_max_time; then one row per point (its seeds together): runs,\n"
    "           done, no jet, mean V_jet with its 95 % CI; points in the order of their values;\n"
    "           --csv: the runs only, for scripts\n"
    "  fit      recompute and print the beta fits (every run with a jet; runs that formed no jet\n"
    "           are left out, with a warning), beta with its 95 % CI; with several studies, one\n"
    "           fit over all their runs together, printed and not stored\n"
    "  export   write the study's runs as CSV to FILE: a column per swept key (its unit in the\n"
    "           header), jet formed, V_jet, stored compression, k_n, m*, wall and CPU seconds\n"
    "  log      the runs as a job log, tab-separated, in the order they started: host, start and\n"
    "           end (UTC), wall and CPU seconds, exit status, status, attempts, failure, overrides\n"
    "  plot     PNG plots (gnuplot) in DIR (default results/plots): V_jet against each swept key,\n"
    "           and V_jet against sqrt(k_n/m*) with the beta line (the paper's Fig. 3); one point\n"
    "           per point of the study, its seeds' mean with the 95 % CI as error bar\n"
    "  figure   one PNG of several studies of the database (1 to 12), laid out like the paper's\n"
    "           Fig. 3: a panel per study, V_jet against the one key it sweeps besides init.seed\n"
    "           (log axis when its values span 20x), then V_jet of every study against\n"
    "           sqrt(k_n/m*) with the beta line of each study whose points differ in it; means\n"
    "           with their 95 % CI; writes PNG's gnuplot script and data files beside it\n"
    "\n"
    "defaults: --db results/results.db, --out results, --jetsim = jetsim beside jetsweep,\n"
    "          --timeout 0 (none), --retries 2 (crash, timeout, io, artifact failures),\n"
    "          --backend local\n"
    "\n"
    "exit status: 0 done (run, sync: every point of the study is done, or submitted with\n"
    "          --detach, whatever attempts failed on the way and were retried); 2 bad input or\n"
    "          an unknown study; 3 (run, sync) a point of the study has failed for good, also\n"
    "          when nothing ran now; 4 I/O or database failure; 130 stopped by Ctrl-C/SIGTERM\n";

static volatile sig_atomic_t stop_requested; /* set by on_signal only */

static void on_signal(int sig) {
  (void)sig;
  stop_requested = 1;
}

static int fail(const js_error *err) {
  fprintf(stderr, "jetsweep: error: %s\n", err->msg);
  return err->status == JS_ERR_INPUT ? 2 : 4;
}

/* This executable's path (/proc/self/exe), or "" */
static void self_path(char *buf, size_t len) {
  ssize_t n = readlink("/proc/self/exe", buf, len - 1);
  buf[n > 0 ? n : 0] = '\0';
}

/* The jetsim beside this executable. */
static void default_jetsim(char *buf, size_t len) {
  char self[PATH_MAX];
  self_path(self, sizeof self);
  if (!self[0]) {
    snprintf(buf, len, "bin/jetsim");
    return;
  }
  char *slash = strrchr(self, '/');
  if (slash && (size_t)(slash - self) + 8 < len) {
    memcpy(buf, self, (size_t)(slash - self));
    strcpy(buf + (slash - self), "/jetsim");
  } else {
    snprintf(buf, len, "bin/jetsim");
  }
}

/* plan's listing of the runs of the study that are no longer in its file */
typedef struct {
  const sw_point *pts;
  int n;
} plan_file;

static void print_if_not_in_file(void *user, const char *id, const char *point) {
  const plan_file *f = user;
  for (int i = 0; i < f->n; i++)
    if (!strcmp(f->pts[i].id, id)) return;
  char line[2048];
  sw_report_one_line(point, line, sizeof line);
  printf("%s  --   %-9s %s\n", id, "not in file (kept)", line);
}

static int cmd_plan(sw_args *a) {
  sw_study study;
  js_error err = {0};
  sw_point *pts;
  int n;
  if (sw_study_load(&study, a->study, &err) != JS_OK) return fail(&err);
  if (sw_study_expand(&study, &pts, &n, &err) != JS_OK) return sw_study_free(&study), fail(&err);
  if (sw_study_check_points(&study, pts, n, &err) != JS_OK)
    return sw_points_free(pts, n), sw_study_free(&study), fail(&err);
  sqlite3 *db = NULL;
  long long sid = -1;
  js_status st = JS_OK;
  if (access(a->db, R_OK) == 0) {
    st = sw_db_open_query(&db, a->db, &err);
    if (st == JS_OK) st = sw_db_study_id(db, study.name, &sid, &err);
  }
  if (st == JS_OK) printf("study %s: %d points on %s\n", study.name, n, study.scene);
  for (int i = 0; st == JS_OK && i < n; i++) {
    char line[2048];
    sw_report_one_line(pts[i].canonical, line, sizeof line);
    bool known = false;
    if (sid >= 0) st = sw_db_run_exists(db, pts[i].id, &known, &err);
    const char *state = sid < 0 ? "" : known ? "unchanged" : "new";
    if (st == JS_OK) printf("%s  r%-3d %-9s %s\n", pts[i].id, pts[i].replicate, state, line);
  }
  /* runs of the study no longer in the file: kept, never deleted */
  plan_file in_file = {pts, n};
  if (st == JS_OK && sid >= 0) st = sw_db_each_run(db, sid, print_if_not_in_file, &in_file, &err);
  if (db) sw_db_close(db);
  sw_points_free(pts, n);
  sw_study_free(&study);
  return st == JS_OK ? 0 : fail(&err);
}

static void print_fit(const sw_fit *f) {
  if (f->no_jet > 0)
    fprintf(stderr, "jetsweep: warning: %d done run%s formed no jet and %s left out of the fit\n", f->no_jet,
            f->no_jet > 1 ? "s" : "", f->no_jet > 1 ? "are" : "is");
  printf(
      "fit V_jet = beta sqrt(k_n/m*): beta = %.6g m, 95 %% CI %.4g .. %.4g m (standard error %.3g m; R^2 = "
      "%.4f, n = %d runs)\n",
      f->beta, f->beta - f->beta_ci95, f->beta + f->beta_ci95, f->beta_se, f->r2_origin, f->n);
  printf(
      "fit V_jet = a + b sqrt(k_n/m*): a = %.4g m/s, b = %.6g m (standard errors %.3g m/s and %.3g m; R^2 = "
      "%.4f)\n",
      f->a, f->b, f->a_se, f->b_se, f->r2_linear);
}

/* The seeds of each point grouped: n, mean early V_jet with its 95 % CI, runs without a jet. */
static js_status print_points(sqlite3 *db, const char *study, js_error *err) {
  sw_point_group *g;
  int n;
  js_status st = sw_replicates_collect(db, study, &g, &n, err);
  if (st != JS_OK) return st;
  printf(
      "\nper point (the seeds of a point together; the mean and its 95 %% CI over the runs with a jet):\n");
  printf("%5s %6s %7s %12s %12s %10s %14s  %s\n", "runs", "done", "no jet", "V_jet (m/s)", "+- 95% CI",
         "sd/mean", "sqrt(kn/m*)", "overrides but init.seed");
  for (int k = 0; k < n; k++) {
    char line[2048], mean[32] = "-", ci[32] = "-", rel[32] = "-", om[32] = "-";
    sw_report_one_line(g[k].point, line, sizeof line);
    if (!isnan(g[k].v_mean)) snprintf(mean, sizeof mean, "%.4g", g[k].v_mean);
    if (!isnan(g[k].v_ci95)) snprintf(ci, sizeof ci, "%.3g", g[k].v_ci95);
    if (!isnan(g[k].v_sd)) snprintf(rel, sizeof rel, "%.1f %%", 100 * g[k].v_sd / g[k].v_mean);
    if (!isnan(g[k].omega_n)) snprintf(om, sizeof om, "%.6g", g[k].omega_n);
    printf("%5d %6d %7d %12s %12s %10s %14s  %s\n", g[k].n_done + g[k].n_pending, g[k].n_done, g[k].n_no_jet,
           mean, ci, rel, om, line[0] ? line : "(no overrides)");
  }
  sw_replicates_free(g, n);
  return JS_OK;
}

/* run and sync: sync is a detached Slurm run (ingest, resubmit, return) */
static void keep_counts(void *user, const sw_status_counts *c) {
  sw_status_counts *kept = user;
  *kept = *c;
  kept->study = NULL; /* the callback's text lives only for the call */
}

/* The checks of run's options that need no file: 0, or the exit status of a usage error. */
static int check_run_args(const sw_args *a) {
  long cores = sysconf(_SC_NPROCESSORS_ONLN);
  if (!a->slurm && (a->detach || a->partition || a->time_limit || a->max_parallel || a->poll))
    return sw_usage_error("--detach, --partition, --time, --max-parallel and --poll need --backend slurm",
                          NULL);
  if (!a->slurm && (long)a->jobs * a->threads > cores) {
    char msg[96];
    snprintf(msg, sizeof msg, "-j %d x --threads %d exceeds the %ld cores", a->jobs, a->threads, cores);
    return sw_usage_error(msg, NULL);
  }
  return 0;
}

/* The study and its database, ready to run: the study loaded and its points checked, the
 * database (and its directory, results/ by default: a fresh checkout or an installed jetsweep
 * run elsewhere has none) opened with the study's points in it and the runs a dead runner left
 * taken back. Prints what there is to do. On failure nothing is left open. */
static js_status open_study_to_run(const sw_args *a, sw_study *study, sqlite3 **db, long long *sid,
                                   js_error *err) {
  sw_point *pts;
  int n, added, recovered;
  *db = NULL;
  js_status st = sw_study_load(study, a->study, err);
  if (st != JS_OK) return st;
  st = sw_study_expand(study, &pts, &n, err);
  if (st != JS_OK) return sw_study_free(study), st;
  st = sw_study_check_points(study, pts, n, err);
  char db_dir[PATH_MAX];
  snprintf(db_dir, sizeof db_dir, "%s", a->db);
  char *slash = strrchr(db_dir, '/');
  if (slash && slash != db_dir) *slash = '\0';
  if (st == JS_OK && slash && slash != db_dir) st = js_make_dirs(db_dir, err);
  if (st == JS_OK) st = sw_db_open(db, a->db, err);
  if (st == JS_OK) st = sw_db_study(*db, study, sid, err);
  if (st == JS_OK) st = sw_db_add_points(*db, *sid, pts, n, &added, err);
  if (st == JS_OK) st = sw_ledger_recover(*db, *sid, &recovered, err);
  /* the runs to resume: those a runner left behind just now (recovered) and those a runner
   * stopped by Ctrl-C already marked interrupted */
  sw_status_counts before = {0};
  if (st == JS_OK) st = sw_db_each_status(*db, study->name, keep_counts, &before, err);
  sw_points_free(pts, n);
  if (st != JS_OK) {
    if (*db) sw_db_close(*db);
    *db = NULL;
    return sw_study_free(study), st;
  }
  fprintf(stderr, "jetsweep: study %s: %d points, %d new, %d interrupted runs to resume\n", study->name, n,
          added, before.interrupted);
  return JS_OK;
}

/* The sweep itself on the chosen backend; on failure, the claims this runner still holds are
 * given back (best effort: the database may be what failed). */
static js_status sweep(const sw_args *a, sqlite3 *db, const sw_study *study, long long sid, sw_run_counts *c,
                       js_error *err) {
  char jetsim[PATH_MAX];
  if (a->jetsim)
    snprintf(jetsim, sizeof jetsim, "%s", a->jetsim);
  else
    default_jetsim(jetsim, sizeof jetsim);
  struct sigaction sa = {0};
  sa.sa_handler = on_signal;
  sigaction(SIGINT, &sa, NULL);
  sigaction(SIGTERM, &sa, NULL);
  char self[PATH_MAX];
  self_path(self, sizeof self);
  sw_run_options opt = {.jetsim = jetsim,
                        .out_root = a->out,
                        .jobs = a->jobs,
                        .threads = a->threads,
                        .retries = a->retries,
                        .timeout_s = a->timeout,
                        .stop = &stop_requested,
                        .detach = a->detach,
                        .partition = a->partition,
                        .time_limit = a->time_limit,
                        .max_parallel = a->max_parallel,
                        .poll_s = a->poll,
                        .jetsweep = self};
  sw_sweep sw = {db, study, sid, &opt, c};
  sw_backend backend;
  js_status st = a->slurm ? sw_slurm_backend(&backend, &sw, err) : sw_local_backend(&backend, &sw, err);
  if (st == JS_OK) st = sw_sched_run(&sw, &backend, err);
  if (st != JS_OK) {
    int released = 0;
    js_error ignored;
    if (sw_ledger_release(db, sid, &released, &ignored) == JS_OK && released > 0)
      fprintf(stderr, "jetsweep: %d run%s marked interrupted: the same command resumes %s\n", released,
              released == 1 ? "" : "s", released == 1 ? "it" : "them");
  }
  return st;
}

static int cmd_run(sw_args *a) {
  int rc = check_run_args(a);
  if (rc) return rc;
  sw_study study;
  js_error err = {0};
  sqlite3 *db;
  long long sid;
  if (open_study_to_run(a, &study, &db, &sid, &err) != JS_OK) return fail(&err);
  sw_run_counts c = {0};
  js_status st = sweep(a, db, &study, sid, &c, &err);
  rc = st == JS_OK ? 0 : fail(&err);
  if (st == JS_OK && study.fit_beta && !stop_requested && !a->detach) {
    sw_fit f;
    js_error ferr = {0};
    js_status fst = sw_fit_study(db, sid, &f, &ferr);
    if (fst == JS_OK)
      print_fit(&f);
    else if (fst == JS_ERR_INPUT || fst == JS_ERR_NUMERIC) /* too few runs, or runs that fit no line */
      fprintf(stderr, "jetsweep: no fit: %s\n", ferr.msg);
    else /* the database could not be read: the study's results are not what they seem */
      rc = fail(&ferr);
  }
  if (rc == 0 && stop_requested) rc = 130;
  if (a->detach && st == JS_OK)
    fprintf(stderr, "jetsweep: %s: submitted; `jetsweep sync %s` ingests what has ended\n", study.name,
            a->study);
  /* the exit status says how the study stands, not how this call's attempts went: 3 while a
   * point has failed for good (also when nothing ran now), 0 when every point is done or
   * still to come (detached), whatever attempts failed on the way */
  int failed_for_good = 0;
  if (rc == 0 && sw_ledger_failed_for_good(db, sid, a->retries, &failed_for_good, &err) != JS_OK)
    rc = fail(&err);
  if (rc == 0 && failed_for_good > 0) rc = 3;
  fprintf(stderr, "jetsweep: %s: ran %d, done %d, failed %d, interrupted %d; %d point%s failed for good\n",
          study.name, c.ran, c.done, c.failed, c.interrupted, failed_for_good,
          failed_for_good == 1 ? "" : "s");
  sw_db_close(db);
  sw_study_free(&study);
  return rc;
}

/* The existing database: for queries alone (query: read-only, never upgraded) or to write. */
static int open_existing(sw_args *a, bool query, sqlite3 **db, js_error *err) {
  if (access(a->db, R_OK) != 0) {
    js_error_set(err, JS_ERR_IO, "%s: no database yet (run a study first)", a->db);
    return 0;
  }
  return (query ? sw_db_open_query(db, a->db, err) : sw_db_open(db, a->db, err)) == JS_OK;
}

/* The existing database and, when a->study is given, that study in it: an unknown study is
 * an input error (exit 2), never an empty answer. */
static int open_named(sw_args *a, sqlite3 **db, long long *sid, js_error *err) {
  if (!open_existing(a, true, db, err)) return 0;
  *sid = -1;
  if (a->study && sw_db_study_id(*db, a->study, sid, err) != JS_OK) return sw_db_close(*db), 0;
  if (!a->study || *sid >= 0) return 1;
  sw_db_unknown_study(*db, a->study, a->db, err);
  sw_db_close(*db);
  return 0;
}

static void print_status(void *user, const sw_status_counts *c) {
  (void)user;
  printf("%-24s %6d %6d %8d %8d %12d %6d\n", c->study, c->done, c->failed, c->running, c->pending,
         c->interrupted, c->total);
}

static int cmd_status(sw_args *a) {
  sqlite3 *db;
  long long sid;
  js_error err = {0};
  if (!open_named(a, &db, &sid, &err)) return fail(&err);
  printf("%-24s %6s %6s %8s %8s %12s %6s\n", "study", "done", "failed", "running", "pending", "interrupted",
         "total");
  int rc = sw_db_each_status(db, a->study, print_status, NULL, &err) == JS_OK ? 0 : fail(&err);
  sw_db_close(db);
  return rc;
}

static void print_result(void *user, const sw_result_row *r) {
  (void)user;
  char line[2048], load[32] = "-";
  sw_report_one_line(r->point, line, sizeof line);
  /* a pile whose compression is not the setting, or that was released creeping */
  size_t used = strlen(line);
  if (!strcmp(r->press_end, "overlap_limit") && used < sizeof line)
    used += (size_t)snprintf(line + used, sizeof line - used, " [press stopped at press.overlap_limit]");
  if (!strcmp(r->hold_end, "hold_max_time") && used < sizeof line)
    used += (size_t)snprintf(line + used, sizeof line - used, " [hold ended at press.hold_max_time]");
  if (!strcmp(r->fall_end, "fall_max_time") && used < sizeof line)
    snprintf(line + used, sizeof line - used, " [fall ended at fall.max_time]");
  if (!isnan(r->release_ball_load)) snprintf(load, sizeof load, "%.3g", r->release_ball_load);
  if (!isnan(r->v_jet_early))
    printf("%-16s %-11s %12.5g %12.4g %14.6g %11s  %s\n", r->run, r->status, r->v_jet_early,
           1e3 * r->t_v_jet_early, r->omega_n, load, line);
  else if (r->jet_formed == 0)
    printf("%-16s %-11s %12s %12s %14.6g %11s  %s\n", r->run, "done", "no jet", "-", r->omega_n, load, line);
  else
    printf("%-16s %-11s %12s %12s %14s %11s  %s %s\n", r->run, r->status, "-", "-", "-", load, line,
           r->failure);
}

static int cmd_results(sw_args *a) {
  sqlite3 *db;
  long long sid;
  js_error err = {0};
  if (!open_named(a, &db, &sid, &err)) return fail(&err);
  js_status st;
  if (a->csv) {
    st = sw_report_csv(db, a->study, stdout, &err);
  } else {
    printf("%-16s %-11s %12s %12s %14s %11s  %s\n", "run", "status", "V_jet (m/s)", "t_V_jet (ms)",
           "sqrt(kn/m*)", "load/weight", "overrides");
    printf("%-16s %-11s %12s %13s %13s %11s\n", "", "", "", "after release", "(1/s)", "of the pile");
    st = sw_db_each_result(db, a->study, print_result, NULL, &err);
    if (st == JS_OK) st = print_points(db, a->study, &err);
  }
  sw_db_close(db);
  return st == JS_OK ? 0 : fail(&err);
}

static int cmd_export(sw_args *a) {
  if (!a->csv_file) return sw_usage_error("export needs --csv FILE", NULL);
  sqlite3 *db;
  long long sid;
  js_error err = {0};
  if (!open_named(a, &db, &sid, &err)) return fail(&err);
  int rc = sw_report_export(db, a->study, a->csv_file, &err) == JS_OK ? 0 : fail(&err);
  sw_db_close(db);
  return rc;
}

static int cmd_log(sw_args *a) {
  sqlite3 *db;
  long long sid;
  js_error err = {0};
  if (!open_named(a, &db, &sid, &err)) return fail(&err);
  int rc = sw_joblog(db, a->study, stdout, &err) == JS_OK ? 0 : fail(&err);
  sw_db_close(db);
  return rc;
}

static int cmd_plot(sw_args *a) {
  sqlite3 *db;
  long long sid;
  js_error err = {0};
  if (!open_named(a, &db, &sid, &err)) return fail(&err);
  const char *dir = a->plots ? a->plots : "results/plots";
  int rc = sw_report_plot(db, a->study, dir, &err) == JS_OK ? 0 : fail(&err);
  if (rc == 0) printf("jetsweep: plots of %s in %s\n", a->study, dir);
  sw_db_close(db);
  return rc;
}

/* jetsweep fit STUDY... [--db FILE]: one study's fits are recomputed and stored; several studies
 * are fitted together (their runs pooled) and nothing is stored. */
static int cmd_fit(int argc, char **argv) {
  sw_args a;
  const char *studies[64];
  int n, rc = sw_parse_names(argc, argv, &a, NULL, studies, 64, &n, "a fit pools at most 64 studies");
  if (rc) return rc;
  if (n == 0) return sw_usage_error("usage: jetsweep fit STUDY... [--db FILE]", NULL);
  sqlite3 *db;
  js_error err = {0};
  if (!open_existing(&a, n > 1, &db, &err)) return fail(&err);
  long long ids[64];
  js_status st = JS_OK;
  for (int k = 0; k < n && st == JS_OK; k++) {
    st = sw_db_study_id(db, studies[k], &ids[k], &err);
    if (st == JS_OK && ids[k] < 0) st = sw_db_unknown_study(db, studies[k], a.db, &err);
    for (int j = 0; j < k && st == JS_OK; j++) /* its runs would count twice */
      if (ids[j] == ids[k]) st = js_error_set(&err, JS_ERR_INPUT, "study '%s' is named twice", studies[k]);
  }
  sw_fit f;
  if (st == JS_OK) st = n == 1 ? sw_fit_study(db, ids[0], &f, &err) : sw_fit_studies(db, ids, n, &f, &err);
  if (st == JS_OK && n > 1) printf("the runs of %d studies together (not stored):\n", n);
  rc = st == JS_OK ? (print_fit(&f), 0) : fail(&err);
  sw_db_close(db);
  return rc;
}

/* jetsweep figure PNG STUDY... [--db FILE] */
static int cmd_figure(int argc, char **argv) {
  sw_args a;
  const char *png = NULL, *studies[13]; /* one more than a figure draws: sw_figure_write says so */
  int n, rc = sw_parse_names(argc, argv, &a, &png, studies, 13, &n, "a figure draws at most 12 studies");
  if (rc) return rc;
  if (!png || n == 0) return sw_usage_error("usage: jetsweep figure PNG STUDY... [--db FILE]", NULL);
  sqlite3 *db;
  js_error err = {0};
  if (!open_existing(&a, true, &db, &err)) return fail(&err);
  rc = sw_figure_write(db, studies, n, png, &err) == JS_OK ? 0 : fail(&err);
  if (rc == 0) printf("jetsweep: figure of %d stud%s in %s\n", n, n == 1 ? "y" : "ies", png);
  sw_db_close(db);
  return rc;
}

/* The study file and the existing database (report, cancel); *sid is -1 when the study is
 * not in it. Returns 0, or the exit status of a failure (nothing left to free). */
static int open_study(sw_args *a, bool query, sw_study *study, sqlite3 **db, long long *sid) {
  js_error err = {0};
  if (sw_study_load(study, a->study, &err) != JS_OK) return fail(&err);
  if (!open_existing(a, query, db, &err)) return sw_study_free(study), fail(&err);
  if (sw_db_study_id(*db, study->name, sid, &err) != JS_OK)
    return sw_db_close(*db), sw_study_free(study), fail(&err);
  return 0;
}

static int cmd_report(sw_args *a) {
  sw_study study;
  js_error err = {0};
  sqlite3 *db;
  long long sid;
  int rc = open_study(a, true, &study, &db, &sid);
  if (rc) return rc;
  if (sid < 0)
    rc = (sw_db_unknown_study(db, study.name, a->db, &err), fail(&err));
  else if (sw_report_accuracy(db, &study, sid, a->plots ? a->plots : "results/plots", stdout, &err) != JS_OK)
    rc = fail(&err);
  sw_db_close(db);
  sw_study_free(&study);
  return rc;
}

static int cmd_cancel(sw_args *a) {
  sw_study study;
  js_error err = {0};
  sqlite3 *db;
  long long sid;
  int cancelled = 0, rc = open_study(a, false, &study, &db, &sid);
  if (rc) return rc;
  if (sid >= 0) {
    sw_run_options opt = {.out_root = a->out};
    sw_run_counts c = {0};
    sw_sweep sweep = {db, &study, sid, &opt, &c};
    rc = sw_slurm_cancel(&sweep, &cancelled, &err) == JS_OK ? 0 : fail(&err);
  }
  if (rc == 0) fprintf(stderr, "jetsweep: %s: cancelled %d Slurm jobs\n", study.name, cancelled);
  sw_db_close(db);
  sw_study_free(&study);
  return rc;
}

int main(int argc, char **argv) {
  gsl_set_error_handler_off();
  js_h5_quiet();
  if (argc < 2) return fputs(USAGE, stderr), 2;
  const char *cmd = argv[1];
  if (!strcmp(cmd, "--help") || !strcmp(cmd, "-h") || !strcmp(cmd, "help")) return fputs(USAGE, stdout), 0;
  if (!strcmp(cmd, "--version")) return puts("jetsweep (jetsim " JS_VERSION ")"), 0;
  sw_args a;
  int rc;
  if (!strcmp(cmd, "plan")) return (rc = sw_parse_options(argc - 1, argv + 1, &a, 1, 0)) ? rc : cmd_plan(&a);
  if (!strcmp(cmd, "run")) return (rc = sw_parse_options(argc - 1, argv + 1, &a, 1, 0)) ? rc : cmd_run(&a);
  if (!strcmp(cmd, "sync")) {
    if ((rc = sw_parse_options(argc - 1, argv + 1, &a, 1, 0))) return rc;
    a.slurm = a.detach = 1;
    return cmd_run(&a);
  }
  if (!strcmp(cmd, "report")) {
    if (argc < 3 || strcmp(argv[2], "accuracy") != 0)
      return sw_usage_error("usage: jetsweep report accuracy STUDY", NULL);
    return (rc = sw_parse_options(argc - 2, argv + 2, &a, 1, 0)) ? rc : cmd_report(&a);
  }
  if (!strcmp(cmd, "cancel"))
    return (rc = sw_parse_options(argc - 1, argv + 1, &a, 1, 0)) ? rc : cmd_cancel(&a);
  if (!strcmp(cmd, "task"))
    return argc == 3 ? sw_task_main(argv[2]) : sw_usage_error("usage: jetsweep task MANIFEST", NULL);
  if (!strcmp(cmd, "status"))
    return (rc = sw_parse_options(argc - 1, argv + 1, &a, 0, 0)) ? rc : cmd_status(&a);
  if (!strcmp(cmd, "results"))
    return (rc = sw_parse_options(argc - 1, argv + 1, &a, 1, 0)) ? rc : cmd_results(&a);
  if (!strcmp(cmd, "fit")) return cmd_fit(argc - 1, argv + 1);
  if (!strcmp(cmd, "export"))
    return (rc = sw_parse_options(argc - 1, argv + 1, &a, 1, 1)) ? rc : cmd_export(&a);
  if (!strcmp(cmd, "log")) return (rc = sw_parse_options(argc - 1, argv + 1, &a, 1, 0)) ? rc : cmd_log(&a);
  if (!strcmp(cmd, "plot")) return (rc = sw_parse_options(argc - 1, argv + 1, &a, 1, 0)) ? rc : cmd_plot(&a);
  if (!strcmp(cmd, "figure")) return cmd_figure(argc - 1, argv + 1);
  return sw_usage_error("unknown command", cmd);
}
