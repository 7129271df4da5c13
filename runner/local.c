/* The local backend: a pool of at most -j engine processes on this machine, each started
 * with fork/exec (runner/launch.h) and reaped with wait4 (wall and CPU seconds). A runner
 * that dies takes its engines down (PR_SET_PDEATHSIG); a per-run timeout and a stop request
 * send SIGTERM (the engine checkpoints) and SIGKILL 10 s later. */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include "launch.h"
#include "sched.h"

enum { MAX_JOBS = 64 };

typedef struct {
  pid_t pid;
  char id[17];
  char dir[2048];
  double started, term_sent;
  bool timed_out, stopped;
} job;

typedef struct {
  job jobs[MAX_JOBS];
  int running, slots;
  sw_lease lease;
  char host[256];
  double heartbeat;
} local_pool;

static js_status launch(const sw_sweep *s, const char *point, job *j, js_error *err) {
  js_status st = js_make_dirs(j->dir, err);
  if (st != JS_OK) return st;
  char *argv[SW_MAX_ARGS], *storage;
  int n = sw_engine_args(s->opt->jetsim, s->study->scene, point, s->opt->threads, argv, &storage);
  if (n < 0) return js_error_set(err, JS_ERR_NOMEM, "out of memory");
  char earlier[2200]; /* the ETA in the run's progress.log from the study's last run */
  st = sw_ledger_newest_artifact(s->db, s->study_id, earlier, sizeof earlier, err);
  if (st != JS_OK) return free(storage), st;
  if (earlier[0]) argv[n++] = "--eta-from", argv[n++] = earlier;
  pid_t pid;
  /* a runner that dies takes its engines down cleanly (they checkpoint on SIGTERM) */
  st = sw_engine_start(argv, n, j->dir, true, &pid, err);
  free(storage);
  if (st != JS_OK) return st;
  j->pid = pid;
  j->started = sw_now();
  j->term_sent = 0;
  j->timed_out = j->stopped = false;
  return JS_OK;
}

static js_status local_start(void *self, const sw_sweep *s, int *started, js_error *err) {
  local_pool *p = self;
  *started = 0;
  while (p->running < p->slots) {
    char id[1][17], *point[1];
    int got;
    if (sw_ledger_claim(s->db, s->study_id, s->opt->retries, &p->lease, 1, id, point, &got, err) != JS_OK)
      return JS_ERR_IO;
    if (got == 0) break;
    job *j = &p->jobs[p->running];
    snprintf(j->id, sizeof j->id, "%s", id[0]);
    snprintf(j->dir, sizeof j->dir, "%s/%s/%s", s->opt->out_root, s->study->name, id[0]);
    double wall;
    if (sw_run_complete(j->dir, &wall)) { /* ended before its runner could record it */
      free(point[0]);
      fprintf(stderr, "jetsweep: %s: %s/run.h5 is complete: recorded without running it again\n", j->id,
              j->dir);
      sw_outcome done = {.code = 0, .wall_s = wall, .cpu_s = NAN};
      if (sw_ledger_finish(s->db, j->id, j->dir, &done, s->counts, err) != JS_OK) return JS_ERR_IO;
      continue;
    }
    js_status st = launch(s, point[0], j, err);
    free(point[0]);
    if (st != JS_OK) return st;
    p->running++, s->counts->ran++, ++*started;
  }
  return JS_OK;
}

static js_status reap(local_pool *p, const sw_sweep *s, pid_t pid, int status, const struct rusage *ru,
                      js_error *err) {
  for (int k = 0; k < p->running; k++) {
    job *j = &p->jobs[k];
    if (j->pid != pid) continue;
    sw_outcome o = {.code = WIFEXITED(status) ? WEXITSTATUS(status) : -WTERMSIG(status),
                    .wall_s = sw_now() - j->started,
                    .cpu_s = (double)ru->ru_utime.tv_sec + 1e-6 * (double)ru->ru_utime.tv_usec +
                             (double)ru->ru_stime.tv_sec + 1e-6 * (double)ru->ru_stime.tv_usec};
    if (o.code != 0 && j->timed_out) o.failure = "timeout";
    js_status st = o.code != 0 && j->stopped ? sw_ledger_interrupt(s->db, j->id, false, s->counts, err)
                                             : sw_ledger_finish(s->db, j->id, j->dir, &o, s->counts, err);
    *j = p->jobs[--p->running];
    return st;
  }
  return JS_OK;
}

static js_status local_watch(void *self, const sw_sweep *s, int *active, js_error *err) {
  local_pool *p = self;
  js_status st = JS_OK;
  int status;
  struct rusage ru;
  pid_t pid;
  while (st == JS_OK && p->running > 0 && (pid = wait4(-1, &status, WNOHANG, &ru)) > 0)
    st = reap(p, s, pid, status, &ru, err);
  double now = sw_now();
  for (int k = 0; k < p->running; k++) {
    job *j = &p->jobs[k];
    if (s->opt->timeout_s > 0 && now - j->started > s->opt->timeout_s && j->term_sent == 0) {
      j->timed_out = true;
      kill(j->pid, SIGTERM);
      j->term_sent = now;
    } else if (j->term_sent > 0 && now - j->term_sent > 10) {
      kill(j->pid, SIGKILL);
    }
  }
  if (st == JS_OK && p->running > 0 && now - p->heartbeat > SW_LEASE_TIMEOUT_S / 10) {
    st = sw_ledger_heartbeat(s->db, &p->lease, err);
    p->heartbeat = now;
  }
  *active = p->running;
  return st;
}

static bool local_stop(void *self, const sw_sweep *s) {
  (void)s;
  local_pool *p = self;
  double now = sw_now();
  for (int k = 0; k < p->running; k++) {
    job *j = &p->jobs[k];
    j->stopped = true;
    if (j->term_sent == 0) kill(j->pid, SIGTERM), j->term_sent = now;
  }
  return true;
}

static double local_pause_s(const void *self) {
  (void)self;
  return 0.05;
}

static void local_destroy(void *self) { free(self); }

static const sw_backend_ops LOCAL = {"local",    local_start,   local_watch,
                                     local_stop, local_pause_s, local_destroy};

js_status sw_local_backend(sw_backend *b, const sw_sweep *s, js_error *err) {
  local_pool *p = calloc(1, sizeof *p);
  if (!p) return js_error_set(err, JS_ERR_NOMEM, "out of memory");
  p->slots = s->opt->jobs < MAX_JOBS ? s->opt->jobs : MAX_JOBS;
  sw_lease_self(&p->lease, "local", p->host);
  p->heartbeat = sw_now();
  *b = (sw_backend){&LOCAL, p};
  return JS_OK;
}
