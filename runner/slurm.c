/* The Slurm backend: the study's runnable runs go to the cluster as job arrays
 * (sbatch --array=0-(n-1)%K, split at the cluster's MaxArraySize). Each array task runs
 * `jetsweep task MANIFEST` (runner/task.c), which reads its run directory from the manifest
 * line of its task index and the engine's argv from DIR/argv, both written here: no shell
 * string is built from study values. The batch script is fixed text; the manifest and this
 * executable reach it as environment variables.
 *
 * Watching: squeue (which keeps ended jobs for the cluster's MinJobAge) gives each task's
 * state, and each task leaves DIR/task.exit with the engine's exit status when the engine
 * exited by itself. The runner stays the only database writer. Slurm states map onto the
 * runner's classes: COMPLETED -> done (or artifact), FAILED -> the engine's class (or crash),
 * TIMEOUT -> timeout, OUT_OF_MEMORY -> crash, CANCELLED / PREEMPTED / NODE_FAIL / BOOT_FAIL /
 * DEADLINE or a task squeue no longer knows -> interrupted (resubmitted, resumes from its
 * checkpoint). When slurmctld does not answer, the runner waits, doubling the poll interval
 * up to 60 s, and tries again. */
#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "db.h"
#include "launch.h"
#include "sched.h"
#include "slurm.h"
#include "jetsim.h"

enum { MAX_POLL_S = 60, OUTPUT_MAX = 1 << 20 };

typedef struct {
  sw_lease lease;
  char host[256];
  char out[1024]; /* absolute out_root (short enough for the paths built on it) */
  char jetsim[PATH_MAX], scene[PATH_MAX], jetsweep[PATH_MAX];
  int max_array;          /* the cluster's MaxArraySize, 0 until known */
  double poll_s, pause_s; /* the base poll interval and the current one (backed off) */
} slurm_backend;

/* Runs a Slurm command (argv[0] from PATH) with extra environment (NULL-terminated "K=V"
 * list, may be NULL); its stdout and stderr go to *out (malloc'd, NUL-terminated). Returns
 * its exit status, or -1 when it could not be started or was killed. */
static int slurm_cmd(char *const argv[], char *const env[], char **out) {
  int fd[2];
  *out = calloc(1, 1); /* NULL when out of memory: the helpers below take NULL as no output */
  if (!*out || pipe(fd) != 0) return -1;
  pid_t pid = js_spawn(&(js_child){.argv = argv, .env = env, .out_fd = fd[1], .search_path = true});
  if (pid < 0) {
    close(fd[0]), close(fd[1]);
    return -1;
  }
  close(fd[1]);
  size_t len = 0, cap = 1; /* *out (1 byte) grows as the output comes */
  char *buf = *out;
  ssize_t got;
  char spill[4096];
  for (;;) {
    if (len + 1 == cap && cap < OUTPUT_MAX) {
      char *bigger = realloc(buf, cap < 4096 ? 4096 : cap * 2);
      if (bigger) buf = bigger, cap = cap < 4096 ? 4096 : cap * 2;
    }
    /* full (OUTPUT_MAX, or out of memory): the rest is read, so that the child ends, and dropped */
    bool full = len + 1 == cap;
    got = full ? read(fd[0], spill, sizeof spill) : read(fd[0], buf + len, cap - len - 1);
    if (got < 0 && errno == EINTR) continue;
    if (got <= 0) break;
    if (!full) len += (size_t)got;
  }
  buf[len] = '\0';
  close(fd[0]);
  *out = buf;
  int code = js_wait(pid, NULL);
  return code >= 128 ? -1 : code;
}

/* The first line of a command's output, for a message. */
static const char *first_line(char *text) {
  if (!text) return "(no output)";
  char *nl = strchr(text, '\n');
  if (nl) *nl = '\0';
  return text[0] ? text : "(no output)";
}

/* Slurm's answer when the controller cannot be reached: worth waiting for. */
static bool unreachable(const char *text) {
  return text && (strstr(text, "Unable to contact") || strstr(text, "Socket timed out") ||
                  strstr(text, "Connection refused") || strstr(text, "Zero Bytes were transmitted") ||
                  strstr(text, "Communication connection failure"));
}

static void back_off(slurm_backend *b, const char *what, const char *text) {
  b->pause_s = b->pause_s * 2 < MAX_POLL_S ? b->pause_s * 2 : MAX_POLL_S;
  fprintf(stderr, "jetsweep: slurm: %s: %s; trying again in %.0f s\n", what, text, b->pause_s);
}

static bool read_max_array(slurm_backend *b) {
  char *argv[] = {"scontrol", "show", "config", NULL}, *out;
  int rc = slurm_cmd(argv, NULL, &out);
  char *p = rc == 0 && out ? strstr(out, "MaxArraySize") : NULL;
  if (p && (p = strchr(p, '='))) b->max_array = atoi(p + 1);
  if (rc != 0) back_off(b, "scontrol show config", first_line(out));
  free(out);
  return b->max_array > 0;
}

static js_status write_file_atomic(const char *path, const char *text, js_error *err) {
  char tmp[PATH_MAX + 8];
  snprintf(tmp, sizeof tmp, "%s.tmp", path);
  FILE *f = fopen(tmp, "w");
  if (!f) return js_error_set(err, JS_ERR_IO, "%s: %s", tmp, strerror(errno));
  bool ok = fputs(text, f) >= 0;
  ok = fclose(f) == 0 && ok;
  if (!ok || rename(tmp, path) != 0) return js_error_set(err, JS_ERR_IO, "%s: cannot write", path);
  return JS_OK;
}

/* DIR/argv: the engine's arguments, one per line (no value holds a newline: points are
 * "key=value" lines and the paths are checked). */
static js_status write_argv(const slurm_backend *b, const sw_sweep *s, const char *point, const char *dir,
                            js_error *err) {
  char *argv[SW_MAX_ARGS], *storage;
  int n = sw_engine_args(b->jetsim, b->scene, point, s->opt->threads, argv, &storage);
  size_t len = 0;
  for (int k = 0; k < n; k++) len += strlen(argv[k]) + 1;
  char *text = malloc(len + 1), *p = text;
  if (!text) return free(storage), js_error_set(err, JS_ERR_NOMEM, "out of memory");
  for (int k = 0; k < n; k++) p += sprintf(p, "%s\n", argv[k]);
  char path[PATH_MAX + 8];
  snprintf(path, sizeof path, "%s/argv", dir);
  js_status st = write_file_atomic(path, text, err);
  free(text), free(storage);
  return st;
}

/* The batch script every array task runs: fixed text, no study value in it. */
static const char TASK_SCRIPT[] =
    "#!/bin/sh\n"
    "# jetsweep array task: the run of this task index, read from the manifest\n"
    "exec \"$JETSWEEP_BIN\" task \"$JETSWEEP_MANIFEST\"\n";

/* Submits one array of n claimed runs; on a controller that cannot be reached the runs are
 * handed back (interrupted, the attempt not counted) and *later is set. */
static js_status submit(slurm_backend *b, const sw_sweep *s, char (*ids)[17], char **points, int n,
                        bool *later, js_error *err) {
  char dir[PATH_MAX], slurm_dir[1280], manifest[PATH_MAX], script[PATH_MAX];
  snprintf(slurm_dir, sizeof slurm_dir, "%s/%s/slurm", b->out, s->study->name);
  js_status st = js_make_dirs(slurm_dir, err);
  snprintf(script, sizeof script, "%s/task.sh", slurm_dir);
  if (st == JS_OK) st = write_file_atomic(script, TASK_SCRIPT, err);
  size_t cap = (size_t)n * (PATH_MAX + 1) + 1, used = 0;
  char *lines = malloc(cap);
  if (!lines && st == JS_OK) st = js_error_set(err, JS_ERR_NOMEM, "out of memory");
  if (lines) lines[0] = '\0';
  for (int k = 0; st == JS_OK && k < n; k++) {
    snprintf(dir, sizeof dir, "%s/%s/%s", b->out, s->study->name, ids[k]);
    st = js_make_dirs(dir, err);
    if (st == JS_OK) st = write_argv(b, s, points[k], dir, err);
    char artifact[PATH_MAX + 8];
    snprintf(artifact, sizeof artifact, "%s/run.h5", dir);
    if (st == JS_OK) st = sw_ledger_set_artifact(s->db, ids[k], artifact, err);
    used += (size_t)snprintf(lines + used, cap - used, "%s\n", dir);
  }
  snprintf(manifest, sizeof manifest, "%s/manifest-%s.txt", slurm_dir, ids[0]);
  if (st == JS_OK) st = write_file_atomic(manifest, lines, err);
  free(lines);
  if (st != JS_OK) return st;

  char array[64], cpus[32], output[PATH_MAX + 32], name[160];
  if (s->opt->max_parallel > 0)
    snprintf(array, sizeof array, "--array=0-%d%%%d", n - 1, s->opt->max_parallel);
  else
    snprintf(array, sizeof array, "--array=0-%d", n - 1);
  snprintf(cpus, sizeof cpus, "--cpus-per-task=%d", s->opt->threads);
  snprintf(output, sizeof output, "--output=%s/slurm-%%A_%%a.out", slurm_dir);
  snprintf(name, sizeof name, "--job-name=jetsweep-%s", s->study->name);
  char *argv[16], part[300], time_limit[300];
  int a = 0;
  argv[a++] = "sbatch", argv[a++] = "--parsable", argv[a++] = name, argv[a++] = array, argv[a++] = cpus;
  argv[a++] = output;
  if (s->opt->partition) snprintf(part, sizeof part, "--partition=%s", s->opt->partition), argv[a++] = part;
  if (s->opt->time_limit)
    snprintf(time_limit, sizeof time_limit, "--time=%s", s->opt->time_limit), argv[a++] = time_limit;
  argv[a++] = script;
  argv[a] = NULL;
  char env_bin[PATH_MAX + 16], env_manifest[PATH_MAX + 24];
  snprintf(env_bin, sizeof env_bin, "JETSWEEP_BIN=%s", b->jetsweep);
  snprintf(env_manifest, sizeof env_manifest, "JETSWEEP_MANIFEST=%s", manifest);
  char *env[] = {env_bin, env_manifest, NULL}, *out;
  int rc = slurm_cmd(argv, env, &out);
  long long job = rc == 0 ? atoll(out) : 0; /* --parsable: "JOBID" or "JOBID;CLUSTER" */
  if (job > 0) {
    st = sw_ledger_set_slurm_jobs(s->db, ids, n, job, err);
    if (st == JS_OK) s->counts->ran += n;
    fprintf(stderr, "jetsweep: slurm: submitted %d runs as array job %lld\n", n, job);
  } else {
    bool wait = rc != 0 && unreachable(out);
    for (int k = 0; k < n && st == JS_OK; k++) st = sw_ledger_interrupt(s->db, ids[k], true, s->counts, err);
    if (st == JS_OK && wait)
      back_off(b, "sbatch", first_line(out)), *later = true;
    else if (st == JS_OK)
      st = js_error_set(err, JS_ERR_INPUT, "sbatch refused the study's array: %s", first_line(out));
  }
  free(out);
  return st;
}

/* Claimed runs whose run.h5 is already complete and without a checkpoint (the engine ended, the
 * runner that started it did not record it) are recorded from the file, as the local backend
 * does, not submitted again. The others move to the front of ids and points; *n becomes their
 * count. A recorded run's point is freed here, the others' stay the caller's. */
static js_status record_complete(const slurm_backend *b, const sw_sweep *s, char (*ids)[17], char **points,
                                 int *n, js_error *err) {
  js_status st = JS_OK;
  int kept = 0;
  for (int k = 0; k < *n; k++) {
    char dir[PATH_MAX];
    double wall;
    snprintf(dir, sizeof dir, "%s/%s/%s", b->out, s->study->name, ids[k]);
    if (st == JS_OK && sw_run_complete(dir, &wall)) {
      fprintf(stderr, "jetsweep: %s: %s/run.h5 is complete: recorded without running it again\n", ids[k],
              dir);
      sw_outcome done = {.code = 0, .wall_s = wall, .cpu_s = NAN};
      st = sw_ledger_finish(s->db, ids[k], dir, &done, s->counts, err);
      free(points[k]);
      continue;
    }
    if (kept != k) memcpy(ids[kept], ids[k], sizeof ids[k]), points[kept] = points[k];
    kept++;
  }
  *n = kept;
  return st;
}

static js_status slurm_start(void *self, const sw_sweep *s, int *started, js_error *err) {
  slurm_backend *b = self;
  *started = 0;
  if (b->max_array <= 0 && !read_max_array(b)) return JS_OK; /* the controller is away: later */
  int chunk = b->max_array < 10000 ? b->max_array : 10000;
  char(*ids)[17] = malloc((size_t)chunk * sizeof *ids);
  char **points = malloc((size_t)chunk * sizeof *points);
  js_status st = ids && points ? JS_OK : js_error_set(err, JS_ERR_NOMEM, "out of memory");
  bool later = false;
  while (st == JS_OK && !later) {
    int n;
    st = sw_ledger_claim(s->db, s->study_id, s->opt->retries, &b->lease, chunk, ids, points, &n, err);
    if (st != JS_OK || n == 0) break;
    st = record_complete(b, s, ids, points, &n, err);
    if (st == JS_OK && n == 0) continue; /* every claimed run was complete: claim the next ones */
    if (st == JS_OK) st = submit(b, s, ids, points, n, &later, err);
    for (int k = 0; k < n; k++) free(points[k]);
    if (st == JS_OK && !later) *started += n;
  }
  free(ids), free(points);
  return st;
}

/* squeue's view of the study's tasks: "JOB TASK STATE" lines. */
typedef struct {
  long long job;
  int task;
  char state[32];
} task_state;

/* Returns the number of tasks, or -1 when out of memory. */
static int parse_squeue(char *text, task_state **out) {
  int n = 0, cap = 0;
  task_state *t = NULL;
  char *save = NULL;
  for (char *line = strtok_r(text, "\n", &save); line; line = strtok_r(NULL, "\n", &save)) {
    task_state x;
    if (sscanf(line, "%lld %d %31s", &x.job, &x.task, x.state) != 3) continue; /* "N/A" tasks are not ours */
    if (!sw_grow_rows((void **)&t, n, &cap, sizeof *t)) return free(t), *out = NULL, -1;
    t[n++] = x;
  }
  *out = t;
  return n;
}

static const char *find_state(const task_state *t, int n, long long job, int task) {
  for (int k = 0; k < n; k++)
    if (t[k].job == job && t[k].task == task) return t[k].state;
  return NULL;
}

static bool state_is(const char *state, const char *const *list) {
  for (; *list; list++)
    if (!strcmp(state, *list)) return true;
  return false;
}

/* DIR/task.exit, written by the task when the engine exited by itself: "JOB TASK CODE WALL
 * CPU". Only an exit of this very task counts (a stale file of an earlier attempt does not). */
static bool read_task_exit(const char *dir, long long job, int task, sw_outcome *o) {
  char path[PATH_MAX + 16];
  snprintf(path, sizeof path, "%s/task.exit", dir);
  FILE *f = fopen(path, "r");
  if (!f) return false;
  long long j;
  int t, code;
  double wall, cpu;
  bool ok = fscanf(f, "%lld %d %d %lf %lf", &j, &t, &code, &wall, &cpu) == 5 && j == job && t == task;
  fclose(f);
  if (ok) *o = (sw_outcome){.code = code, .wall_s = wall, .cpu_s = cpu};
  return ok;
}

static const char *const ACTIVE[] = {
    "PENDING",   "RUNNING",   "CONFIGURING",  "COMPLETING",  "SUSPENDED",     "REQUEUED", "RESIZING",
    "SIGNALING", "STAGE_OUT", "REQUEUE_HOLD", "REQUEUE_FED", "RESV_DEL_HOLD", "STOPPED",  NULL};
static const char *const LOST[] = {"CANCELLED", "PREEMPTED", "NODE_FAIL", "BOOT_FAIL",
                                   "DEADLINE",  "REVOKED",   NULL};

/* Decides one slurm run: still active (true), or recorded as ended. */
static js_status resolve(const sw_sweep *s, const char *id, const char *dir, long long job, int task,
                         const char *state, bool *active, js_error *err) {
  sw_outcome o = {0};
  char note[160];
  *active = false;
  if (read_task_exit(dir, job, task, &o)) return sw_ledger_finish(s->db, id, dir, &o, s->counts, err);
  if (state && state_is(state, ACTIVE)) {
    *active = true;
    return JS_OK;
  }
  if (!state || state_is(state, LOST)) return sw_ledger_interrupt(s->db, id, false, s->counts, err);
  snprintf(note, sizeof note, "slurm: task %lld_%d ended %s (see its slurm-%lld_%d.out)", job, task, state,
           job, task);
  o = (sw_outcome){.code = -1, .note = note, .wall_s = NAN, .cpu_s = NAN};
  if (!strcmp(state, "COMPLETED"))
    o.code = 0; /* done if its run.h5 is complete */
  else if (!strcmp(state, "TIMEOUT"))
    o.failure = "timeout";
  else
    o.failure = "crash"; /* FAILED without an engine exit, OUT_OF_MEMORY, ... */
  return sw_ledger_finish(s->db, id, dir, &o, s->counts, err);
}

static js_status slurm_watch(void *self, const sw_sweep *s, int *active, js_error *err) {
  slurm_backend *b = self;
  *active = 0;
  sw_slurm_run *rows;
  int n;
  js_status st = sw_ledger_slurm_running(s->db, s->study_id, &rows, &n, err);
  if (st != JS_OK || n == 0) return free(rows), st;
  /* squeue first, the exit files after: a task squeue calls ended has written its file */
  char name[160], *out;
  snprintf(name, sizeof name, "--name=jetsweep-%s", s->study->name);
  char *argv[] = {"squeue", "--noheader", "--array", "--states=all", name, "--format=%F %K %T", NULL};
  int rc = slurm_cmd(argv, NULL, &out);
  if (rc != 0) {
    back_off(b, "squeue", first_line(out));
    *active = n;
  } else {
    b->pause_s = b->poll_s;
    task_state *tasks;
    int nt = parse_squeue(out, &tasks);
    if (nt < 0) st = js_error_set(err, JS_ERR_NOMEM, "out of memory");
    for (int k = 0; st == JS_OK && k < n; k++) {
      sw_slurm_run *r = &rows[k];
      char dir[sizeof r->artifact];
      snprintf(dir, sizeof dir, "%s", r->artifact);
      char *slash = strrchr(dir, '/');
      if (slash) *slash = '\0';
      bool still = true;
      if (!r->has_job) /* claimed, not yet submitted: by a live runner, or lost with a dead one */
        still = !strcmp(r->host, b->host) && sw_start_ticks(r->pid) == r->ticks;
      if (!r->has_job && !still)
        st = sw_ledger_interrupt(s->db, r->id, true, s->counts, err);
      else if (r->has_job)
        st = resolve(s, r->id, dir, r->job, r->task, find_state(tasks, nt, r->job, r->task), &still, err);
      *active += still;
    }
    free(tasks);
  }
  free(out);
  free(rows);
  return st;
}

static bool slurm_stop(void *self, const sw_sweep *s) {
  (void)self, (void)s;
  fprintf(stderr, "jetsweep: slurm: the submitted runs go on; `jetsweep sync` collects them, "
                  "`jetsweep cancel` stops them\n");
  return false;
}

static double slurm_pause_s(const void *self) { return ((const slurm_backend *)self)->pause_s; }

static void slurm_destroy(void *self) { free(self); }

static const sw_backend_ops SLURM = {"slurm",    slurm_start,   slurm_watch,
                                     slurm_stop, slurm_pause_s, slurm_destroy};

static js_status absolute(const char *path, char *out, const char *what, js_error *err) {
  if (!realpath(path, out)) return js_error_set(err, JS_ERR_INPUT, "%s %s: %s", what, path, strerror(errno));
  if (strchr(out, '\n')) return js_error_set(err, JS_ERR_INPUT, "%s %s: a newline in the path", what, path);
  return JS_OK;
}

js_status sw_slurm_backend(sw_backend *b, const sw_sweep *s, js_error *err) {
  slurm_backend *sb = calloc(1, sizeof *sb);
  if (!sb) return js_error_set(err, JS_ERR_NOMEM, "out of memory");
  char out[PATH_MAX];
  js_status st = js_make_dirs(s->opt->out_root, err);
  if (st == JS_OK) st = absolute(s->opt->out_root, out, "--out", err);
  if (st == JS_OK && strlen(out) >= sizeof sb->out)
    st = js_error_set(err, JS_ERR_INPUT, "--out %s: the path is too long for Slurm runs", out);
  if (st == JS_OK) memcpy(sb->out, out, strlen(out) + 1); /* fits: checked above */
  if (st == JS_OK) st = absolute(s->opt->jetsim, sb->jetsim, "engine", err);
  if (st == JS_OK) st = absolute(s->study->scene, sb->scene, "scene", err);
  if (st == JS_OK) st = absolute(s->opt->jetsweep, sb->jetsweep, "jetsweep", err);
  if (st != JS_OK) {
    free(sb);
    return st;
  }
  sw_lease_self(&sb->lease, "slurm", sb->host);
  sb->poll_s = sb->pause_s = s->opt->poll_s > 0 ? s->opt->poll_s : 10;
  *b = (sw_backend){&SLURM, sb};
  return JS_OK;
}

/* scancel takes the jobs in batches of this many, so that no argv grows without bound */
enum { CANCEL_BATCH = 200 };

js_status sw_slurm_cancel(const sw_sweep *s, int *cancelled, js_error *err) {
  *cancelled = 0;
  long long *jobs;
  int n;
  js_status st = sw_ledger_slurm_jobs(s->db, s->study_id, &jobs, &n, err);
  for (int from = 0; st == JS_OK && from < n; from += CANCEL_BATCH) {
    int batch = n - from < CANCEL_BATCH ? n - from : CANCEL_BATCH;
    char *argv[CANCEL_BATCH + 2], ids[CANCEL_BATCH][24], *out;
    argv[0] = "scancel";
    for (int k = 0; k < batch; k++) {
      snprintf(ids[k], sizeof ids[k], "%lld", jobs[from + k]);
      argv[k + 1] = ids[k];
    }
    argv[batch + 1] = NULL;
    int rc = slurm_cmd(argv, NULL, &out);
    if (rc == 0)
      *cancelled += batch;
    else
      st = js_error_set(err, JS_ERR_IO, "scancel: %s", first_line(out));
    free(out);
  }
  free(jobs);
  return st;
}
