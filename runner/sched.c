#include "sched.h"

#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "db.h"
#include "h5io.h"

enum { MAX_JOBS = 64, MAX_ARGS = 512 };

static double now_s(void) {
  struct timespec ts;
  clock_gettime(CLOCK_REALTIME, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* A process's start time in clock ticks since boot (/proc/PID/stat, field 22), or -1. */
static long long start_ticks(pid_t pid) {
  char path[64], buf[1024];
  snprintf(path, sizeof path, "/proc/%d/stat", (int)pid);
  FILE *f = fopen(path, "r");
  if (!f) return -1;
  size_t n = fread(buf, 1, sizeof buf - 1, f);
  fclose(f);
  buf[n] = '\0';
  char *p = strrchr(buf, ')'); /* the command name may hold spaces */
  if (!p) return -1;
  long long v = -1;
  int field = 2;
  for (char *tok = strtok(p + 1, " "); tok; tok = strtok(NULL, " "))
    if (++field == 22) {
      v = atoll(tok);
      break;
    }
  return v;
}

static void host_name(char *buf, size_t len) {
  if (gethostname(buf, len) != 0) snprintf(buf, len, "unknown");
  buf[len - 1] = '\0';
}

js_status sw_sched_recover(sqlite3 *db, long long study_id, int *found, js_error *err) {
  *found = 0;
  char host[256];
  host_name(host, sizeof host);
  if (sw_db_begin(db, err) != JS_OK) return JS_ERR_IO;
  sqlite3_stmt *s, *u;
  if (sqlite3_prepare_v2(db, "SELECT id, pid, lease_start FROM runs WHERE study_id = ?1 AND status = 'running' AND host = ?2",
                         -1, &s, NULL) != SQLITE_OK ||
      sqlite3_prepare_v2(db,
                         "UPDATE runs SET status = 'interrupted', pid = NULL WHERE id = ?1 AND status = 'running' "
                         "AND pid = ?2 AND lease_start = ?3",
                         -1, &u, NULL) != SQLITE_OK)
    return sw_db_end(db, js_error_set(err, JS_ERR_IO, "database: %s", sqlite3_errmsg(db)), err);
  sqlite3_bind_int64(s, 1, study_id);
  sqlite3_bind_text(s, 2, host, -1, SQLITE_STATIC);
  while (sqlite3_step(s) == SQLITE_ROW) {
    pid_t pid = (pid_t)sqlite3_column_int(s, 1);
    double lease = sqlite3_column_double(s, 2);
    if (start_ticks(pid) == (long long)lease) continue; /* its runner is alive */
    sqlite3_bind_text(u, 1, (const char *)sqlite3_column_text(s, 0), -1, SQLITE_TRANSIENT);
    sqlite3_bind_int(u, 2, (int)pid);
    sqlite3_bind_double(u, 3, lease);
    if (sqlite3_step(u) == SQLITE_DONE) *found += sqlite3_changes(db);
    sqlite3_reset(u);
  }
  sqlite3_finalize(s);
  sqlite3_finalize(u);
  return sw_db_end(db, JS_OK, err);
}

typedef struct {
  pid_t pid;
  char id[17];
  char dir[2048];
  double started, term_sent;
  bool timed_out, stopped;
} job;

/* Claims the next runnable point (pending, interrupted, or failed with a retryable class
 * and attempts left) with this runner's lease, picking and leasing in one write transaction
 * so that two runners never claim the same point. Returns 1 with id/point filled, 0 if none,
 * -1 on a database error. */
static int claim(sqlite3 *db, long long study_id, int retries, const char *host, long long ticks, char id[17],
                 char **point, js_error *err) {
  if (sw_db_begin(db, err) != JS_OK) return -1;
  sqlite3_stmt *s = NULL, *u = NULL;
  js_status st = JS_OK;
  int found = 0;
  if (sqlite3_prepare_v2(db,
                         "SELECT id, point FROM runs WHERE study_id = ?1 AND (status IN ('pending', 'interrupted') OR "
                         "(status = 'failed' AND failure IN ('crash', 'timeout', 'io', 'artifact') AND attempts <= ?2)) "
                         "ORDER BY rowid LIMIT 1",
                         -1, &s, NULL) != SQLITE_OK)
    st = js_error_set(err, JS_ERR_IO, "database: %s", sqlite3_errmsg(db));
  if (st == JS_OK) {
    sqlite3_bind_int64(s, 1, study_id);
    sqlite3_bind_int(s, 2, retries);
    if (sqlite3_step(s) == SQLITE_ROW) {
      snprintf(id, 17, "%s", (const char *)sqlite3_column_text(s, 0));
      *point = strdup((const char *)sqlite3_column_text(s, 1));
      found = 1;
    }
  }
  if (st == JS_OK && found) {
    if (sqlite3_prepare_v2(db,
                           "UPDATE runs SET status = 'running', pid = ?2, host = ?3, lease_start = ?4, started = ?5, "
                           "attempts = attempts + 1 WHERE id = ?1",
                           -1, &u, NULL) != SQLITE_OK)
      st = js_error_set(err, JS_ERR_IO, "database: %s", sqlite3_errmsg(db));
    else {
      sqlite3_bind_text(u, 1, id, -1, SQLITE_STATIC);
      sqlite3_bind_int(u, 2, (int)getpid());
      sqlite3_bind_text(u, 3, host, -1, SQLITE_STATIC);
      sqlite3_bind_double(u, 4, (double)ticks);
      sqlite3_bind_double(u, 5, now_s());
      if (sqlite3_step(u) != SQLITE_DONE) st = js_error_set(err, JS_ERR_IO, "database: %s", sqlite3_errmsg(db));
    }
  }
  sqlite3_finalize(s);
  sqlite3_finalize(u);
  st = sw_db_end(db, st, err);
  if (st != JS_OK && found) free(*point);
  return st != JS_OK ? -1 : found;
}

static bool has_checkpoint(const char *dir) {
  DIR *d = opendir(dir);
  if (!d) return false;
  struct dirent *e;
  bool found = false;
  while (!found && (e = readdir(d))) found = !strncmp(e->d_name, "checkpoint_", 11);
  closedir(d);
  return found;
}

static js_status make_dirs(const char *path, js_error *err) {
  char buf[2048];
  snprintf(buf, sizeof buf, "%s", path);
  for (char *p = buf + 1; *p; p++)
    if (*p == '/') {
      *p = '\0';
      if (mkdir(buf, 0777) != 0 && errno != EEXIST) return js_error_set(err, JS_ERR_IO, "%s: %s", buf, strerror(errno));
      *p = '/';
    }
  if (mkdir(buf, 0777) != 0 && errno != EEXIST) return js_error_set(err, JS_ERR_IO, "%s: %s", buf, strerror(errno));
  return JS_OK;
}

/* Starts the engine for one point: jetsim run SCENE --set k=v ... --out DIR (or --resume). */
static js_status launch(const sw_study *study, const sw_run_options *opt, const char *point, job *j, js_error *err) {
  js_status st = make_dirs(j->dir, err);
  if (st != JS_OK) return st;
  char *copy = strdup(point), *argv[MAX_ARGS], threads[16];
  int n = 0;
  argv[n++] = (char *)opt->jetsim;
  argv[n++] = "run";
  argv[n++] = (char *)study->scene;
  for (char *line = strtok(copy, "\n"); line && n < MAX_ARGS - 10; line = strtok(NULL, "\n")) {
    argv[n++] = "--set";
    argv[n++] = line;
  }
  bool resume = has_checkpoint(j->dir);
  argv[n++] = resume ? "--resume" : "--out";
  argv[n++] = j->dir;
  snprintf(threads, sizeof threads, "%d", opt->threads);
  argv[n++] = "--threads";
  argv[n++] = threads;
  argv[n++] = "--quiet";
  argv[n] = NULL;
  char log[2100];
  snprintf(log, sizeof log, "%s/engine.log", j->dir);
  pid_t pid = fork();
  if (pid < 0) {
    free(copy);
    return js_error_set(err, JS_ERR_IO, "fork: %s", strerror(errno));
  }
  if (pid == 0) {
    prctl(PR_SET_PDEATHSIG, SIGTERM); /* a runner that dies takes its engines down cleanly */
    int fd = open(log, O_WRONLY | O_CREAT | O_APPEND, 0666);
    if (fd >= 0) dup2(fd, 1), dup2(fd, 2);
    for (int k = 3; k < 1024; k++) close(k); /* the database and anything else stay ours */
    execv(opt->jetsim, argv);
    fprintf(stderr, "jetsweep: cannot start %s: %s\n", opt->jetsim, strerror(errno));
    _exit(127);
  }
  free(copy);
  j->pid = pid;
  j->started = now_s();
  j->term_sent = 0;
  j->timed_out = j->stopped = false;
  return JS_OK;
}

/* The last lines of the engine's log (its error message), at most len bytes. */
static void log_tail(const char *dir, char *out, size_t len) {
  char path[2100];
  snprintf(path, sizeof path, "%s/engine.log", dir);
  out[0] = '\0';
  FILE *f = fopen(path, "r");
  if (!f) return;
  fseek(f, 0, SEEK_END);
  long size = ftell(f), from = size > (long)len - 1 ? size - (long)len + 1 : 0;
  fseek(f, from, SEEK_SET);
  size_t n = fread(out, 1, len - 1, f);
  out[n] = '\0';
  fclose(f);
}

typedef struct {
  double v_jet, t_v_jet, kn, m_star, omega, grains, steps;
  char version[64];
} artifact;

/* Reads a complete run.h5's summary; false if missing, incomplete or unreadable. */
static bool read_artifact(const char *dir, artifact *a) {
  char path[2100];
  snprintf(path, sizeof path, "%s/run.h5", dir);
  js_error err;
  hid_t f = js_h5_open(path, &err);
  if (f < 0) return false;
  char *status = NULL, *version = NULL;
  long steps = 0;
  bool ok = js_h5_get_attr_string(f, "status", &status, &err) == JS_OK && !strcmp(status, "complete") &&
            js_h5_get_attr_double(f, "kn_pp", &a->kn, &err) == JS_OK &&
            js_h5_get_attr_double(f, "m_star_pp", &a->m_star, &err) == JS_OK &&
            js_h5_get_attr_double(f, "omega_n", &a->omega, &err) == JS_OK &&
            js_h5_get_attr_double(f, "n_grains", &a->grains, &err) == JS_OK &&
            js_h5_get_attr_long(f, "steps", &steps, &err) == JS_OK;
  a->steps = (double)steps;
  /* plain runs have no jet: their V_jet stays NULL */
  if (ok && js_h5_get_attr_double(f, "v_jet_early", &a->v_jet, &err) != JS_OK) a->v_jet = NAN;
  if (ok && js_h5_get_attr_double(f, "t_v_jet_early", &a->t_v_jet, &err) != JS_OK) a->t_v_jet = NAN;
  snprintf(a->version, sizeof a->version, "%s",
           js_h5_get_attr_string(f, "jetsim_version", &version, &err) == JS_OK ? version : "?");
  free(status), free(version);
  H5Fclose(f);
  return ok;
}

static void bind_or_null(sqlite3_stmt *s, int i, double v) {
  if (isnan(v)) sqlite3_bind_null(s, i);
  else sqlite3_bind_double(s, i, v);
}

/* Records a finished engine: done (ingested in one transaction), interrupted or failed. */
static js_status finish(sqlite3 *db, job *j, int status, double cpu_s, sw_run_counts *counts, js_error *err) {
  double wall = now_s() - j->started;
  int code = WIFEXITED(status) ? WEXITSTATUS(status) : -WTERMSIG(status);
  const char *failure = NULL;
  artifact a;
  if (code == 0 && read_artifact(j->dir, &a)) failure = NULL;
  else if (code == 0) failure = "artifact";
  else if (j->timed_out) failure = "timeout";
  else if (j->stopped) failure = "stopped";
  else if (code == 2) failure = "input";
  else if (code == 3) failure = "numerical";
  else if (code == 4) failure = "io";
  else failure = "crash";
  js_status st = JS_OK;
  char tail[2048];
  if (sw_db_begin(db, err) != JS_OK) return JS_ERR_IO;
  sqlite3_stmt *s;
  if (!failure) {
    sqlite3_prepare_v2(db,
                       "INSERT OR REPLACE INTO results(run_id, v_jet_early, t_v_jet_early, kn, m_star, omega_n, n_grains, steps) "
                       "VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8)",
                       -1, &s, NULL);
    sqlite3_bind_text(s, 1, j->id, -1, SQLITE_STATIC);
    bind_or_null(s, 2, a.v_jet);
    bind_or_null(s, 3, a.t_v_jet);
    sqlite3_bind_double(s, 4, a.kn);
    sqlite3_bind_double(s, 5, a.m_star);
    sqlite3_bind_double(s, 6, a.omega);
    sqlite3_bind_int64(s, 7, (long long)a.grains);
    sqlite3_bind_int64(s, 8, (long long)a.steps);
    if (sqlite3_step(s) != SQLITE_DONE) st = js_error_set(err, JS_ERR_IO, "database: %s", sqlite3_errmsg(db));
    sqlite3_finalize(s);
  }
  if (st == JS_OK) {
    const char *sql = failure && !strcmp(failure, "stopped")
                          ? "UPDATE runs SET status = 'interrupted', pid = NULL, exit_code = ?2, wall_s = ?3, cpu_s = ?4 "
                            "WHERE id = ?1"
                          : "UPDATE runs SET status = ?5, pid = NULL, finished = ?6, exit_code = ?2, wall_s = ?3, "
                            "cpu_s = ?4, failure = ?7, error = ?8, artifact = ?9, engine_version = ?10 WHERE id = ?1";
    sqlite3_prepare_v2(db, sql, -1, &s, NULL);
    sqlite3_bind_text(s, 1, j->id, -1, SQLITE_STATIC);
    sqlite3_bind_int(s, 2, code);
    sqlite3_bind_double(s, 3, wall);
    sqlite3_bind_double(s, 4, cpu_s);
    if (!failure || strcmp(failure, "stopped") != 0) {
      char artifact_path[2100];
      snprintf(artifact_path, sizeof artifact_path, "%s/run.h5", j->dir);
      sqlite3_bind_text(s, 5, failure ? "failed" : "done", -1, SQLITE_STATIC);
      sqlite3_bind_double(s, 6, now_s());
      if (failure) {
        log_tail(j->dir, tail, 600);
        sqlite3_bind_text(s, 7, failure, -1, SQLITE_STATIC);
        sqlite3_bind_text(s, 8, tail, -1, SQLITE_TRANSIENT);
      }
      sqlite3_bind_text(s, 9, artifact_path, -1, SQLITE_TRANSIENT);
      if (!failure) sqlite3_bind_text(s, 10, a.version, -1, SQLITE_TRANSIENT);
    }
    if (sqlite3_step(s) != SQLITE_DONE) st = js_error_set(err, JS_ERR_IO, "database: %s", sqlite3_errmsg(db));
    sqlite3_finalize(s);
  }
  st = sw_db_end(db, st, err);
  if (st == JS_OK) {
    if (!failure) counts->done++;
    else if (!strcmp(failure, "stopped")) counts->interrupted++;
    else counts->failed++;
  }
  return st;
}

/* One progress line; the ETA assumes the runs left take as long as those finished so far. */
static void progress(const sw_run_counts *c, int running, int left, int total, double t0) {
  double elapsed = now_s() - t0;
  int finished = c->done + c->failed;
  double eta = finished > 0 ? elapsed / finished * (left + running) : NAN;
  char eta_text[32] = "ETA ?";
  if (!isnan(eta)) snprintf(eta_text, sizeof eta_text, "ETA %.0f s", eta);
  fprintf(stderr, "jetsweep: %d/%d done, %d failed, %d running, %.0f s elapsed, %s\n", c->done, total, c->failed,
          running, elapsed, eta_text);
}

static int count_runnable(sqlite3 *db, long long study_id, int retries) {
  sqlite3_stmt *s;
  int n = 0;
  if (sqlite3_prepare_v2(db,
                         "SELECT count(*) FROM runs WHERE study_id = ?1 AND (status IN ('pending', 'interrupted') OR "
                         "(status = 'failed' AND failure IN ('crash', 'timeout', 'io', 'artifact') AND attempts <= ?2))",
                         -1, &s, NULL) == SQLITE_OK) {
    sqlite3_bind_int64(s, 1, study_id);
    sqlite3_bind_int(s, 2, retries);
    if (sqlite3_step(s) == SQLITE_ROW) n = sqlite3_column_int(s, 0);
  }
  sqlite3_finalize(s);
  return n;
}

js_status sw_sched_run(sqlite3 *db, const sw_study *study, long long study_id, const sw_run_options *opt,
                       sw_run_counts *counts, js_error *err) {
  memset(counts, 0, sizeof *counts);
  char host[256];
  host_name(host, sizeof host);
  long long ticks = start_ticks(getpid());
  job jobs[MAX_JOBS];
  int running = 0, slots = opt->jobs < MAX_JOBS ? opt->jobs : MAX_JOBS;
  int total = count_runnable(db, study_id, opt->retries);
  double t0 = now_s(), last = 0;
  js_status st = JS_OK;
  bool exhausted = false;
  while (st == JS_OK && (running > 0 || (!exhausted && !(opt->stop && *opt->stop)))) {
    bool stopping = opt->stop && *opt->stop;
    while (st == JS_OK && !stopping && !exhausted && running < slots) {
      char id[17], *point = NULL;
      int got = claim(db, study_id, opt->retries, host, ticks, id, &point, err);
      if (got < 0) st = JS_ERR_IO;
      if (got <= 0) {
        exhausted = true;
        break;
      }
      job *j = &jobs[running];
      snprintf(j->id, sizeof j->id, "%s", id);
      snprintf(j->dir, sizeof j->dir, "%s/%s/%s", opt->out_root, study->name, id);
      st = launch(study, opt, point, j, err);
      free(point);
      if (st == JS_OK) running++, counts->ran++;
    }
    /* reap finished engines */
    int status;
    struct rusage ru;
    pid_t pid = wait4(-1, &status, WNOHANG, &ru);
    if (pid > 0) {
      for (int k = 0; k < running; k++)
        if (jobs[k].pid == pid) {
          double cpu = (double)ru.ru_utime.tv_sec + 1e-6 * ru.ru_utime.tv_usec + (double)ru.ru_stime.tv_sec +
                       1e-6 * ru.ru_stime.tv_usec;
          js_status fs = finish(db, &jobs[k], status, cpu, counts, err);
          if (st == JS_OK) st = fs;
          jobs[k] = jobs[--running];
          exhausted = false; /* a failure may have made a retry runnable */
          break;
        }
      continue;
    }
    /* timeouts and a stop request: SIGTERM (the engine checkpoints), SIGKILL 10 s later */
    double now = now_s();
    for (int k = 0; k < running; k++) {
      job *j = &jobs[k];
      bool late = opt->timeout_s > 0 && now - j->started > opt->timeout_s;
      if ((late || stopping) && j->term_sent == 0) {
        j->timed_out = late && !stopping, j->stopped = stopping;
        kill(j->pid, SIGTERM);
        j->term_sent = now;
      } else if (j->term_sent > 0 && now - j->term_sent > 10) {
        kill(j->pid, SIGKILL);
      }
    }
    if (!opt->quiet && now - last >= 2.0) {
      progress(counts, running, exhausted ? 0 : count_runnable(db, study_id, opt->retries), total, t0);
      last = now;
    }
    usleep(50000);
  }
  if (!opt->quiet) progress(counts, running, 0, total, t0);
  return st;
}
