/* `jetsweep task MANIFEST`: the body of one Slurm array task (runner/slurm.c submits it).
 * Line SLURM_ARRAY_TASK_ID of the manifest is the run's directory; DIR/argv holds the
 * engine's arguments, one per line. Under an exclusive lock on DIR/task.lock (so that two
 * tasks never run one directory at once) it starts the engine like the local backend does
 * (runner/launch.h: --resume when a checkpoint is there), waits, and when the engine exited
 * by itself writes DIR/task.exit, "JOB TASK CODE WALL CPU", for the runner to ingest. An
 * engine stopped by a signal (scancel, preemption, time limit: it checkpoints on SIGTERM)
 * leaves no exit file; the runner reads the task's fate from Slurm. */
#include "task.h"

#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/file.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include "launch.h"
#include "jetsim.h"
#include "ledger.h"

static int task_fail(const char *what, const char *detail) {
  fprintf(stderr, "jetsweep task: error: %s: %s\n", what, detail);
  return 4;
}

/* Line index (0-based) of path into out; false if there is none. */
static bool nth_line(const char *path, long index, char *out, size_t len) {
  FILE *f = fopen(path, "r");
  if (!f) return false;
  bool found = false;
  for (long k = 0; !found && fgets(out, (int)len, f); k++) found = k == index;
  fclose(f);
  if (found) out[strcspn(out, "\n")] = '\0';
  return found && out[0];
}

int sw_task_main(const char *manifest) {
  const char *task_env = getenv("SLURM_ARRAY_TASK_ID"), *job_env = getenv("SLURM_ARRAY_JOB_ID");
  if (!task_env || !job_env) return task_fail("not in a Slurm array task", "SLURM_ARRAY_TASK_ID is not set");
  long task = atol(task_env);
  long long job = atoll(job_env);
  char dir[PATH_MAX], path[PATH_MAX + 16];
  if (!nth_line(manifest, task, dir, sizeof dir)) return task_fail(manifest, "no line for this task index");

  /* the engine's argv, one argument per line; room is left for --out/--resume DIR */
  snprintf(path, sizeof path, "%s/argv", dir);
  FILE *f = fopen(path, "r");
  if (!f) return task_fail(path, strerror(errno));
  char *argv[SW_MAX_ARGS], line[4096];
  int n = 0;
  bool out_of_memory = false;
  while (n < SW_MAX_ARGS - 3 && fgets(line, sizeof line, f)) {
    line[strcspn(line, "\n")] = '\0';
    if (!(argv[n++] = strdup(line))) out_of_memory = true;
  }
  fclose(f);
  if (out_of_memory) return task_fail(path, "out of memory");
  if (n < 3) return task_fail(path, "fewer than 3 arguments");

  snprintf(path, sizeof path, "%s/task.lock", dir);
  int lock = open(path, O_RDWR | O_CREAT, 0666);
  if (lock < 0 || flock(lock, LOCK_EX) != 0) return task_fail(path, strerror(errno));
  snprintf(path, sizeof path, "%s/task.exit", dir);
  unlink(path); /* an earlier attempt's */

  /* SIGTERM (scancel, time limit) reaches every process of the task: the engine checkpoints
   * and exits, and this process waits for it instead of dying first */
  signal(SIGTERM, SIG_IGN);
  signal(SIGINT, SIG_IGN);
  double t0 = sw_now();
  pid_t pid;
  js_error err = {0};
  js_status st = sw_engine_start(argv, n, dir, false, &pid, &err);
  struct rusage ru;
  int code = st == JS_OK ? js_wait(pid, &ru) : -1;
  for (int k = 0; k < n; k++) free(argv[k]);
  if (st != JS_OK) return task_fail("engine", err.msg);
  if (code < 0) return task_fail("wait4", strerror(errno));
  /* below 128 the engine ended by itself: its exit file, for the runner. 128 + N (stopped by
   * signal N after its checkpoint, or killed) leaves none: the runner asks Slurm instead */
  if (code < 128) {
    double cpu = (double)ru.ru_utime.tv_sec + 1e-6 * (double)ru.ru_utime.tv_usec +
                 (double)ru.ru_stime.tv_sec + 1e-6 * (double)ru.ru_stime.tv_usec;
    char tmp[PATH_MAX + 24];
    snprintf(tmp, sizeof tmp, "%s.tmp", path);
    FILE *out = fopen(tmp, "w");
    if (!out) return task_fail(tmp, strerror(errno));
    fprintf(out, "%lld %ld %d %.3f %.3f\n", job, task, code, sw_now() - t0, cpu);
    if (fflush(out) != 0 || fsync(fileno(out)) != 0 || fclose(out) != 0 || rename(tmp, path) != 0)
      return task_fail(path, strerror(errno));
  }
  close(lock);
  return code;
}
