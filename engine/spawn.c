#include "spawn.h"

#include <errno.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

/* In the child: never returns. */
static _Noreturn void exec_child(const js_child *c, pid_t parent) {
  if (c->die_with_parent) {
    prctl(PR_SET_PDEATHSIG, SIGTERM);
    /* a parent that died between fork and prctl sent no signal: the child is an orphan */
    if (getppid() != parent) _exit(127);
  }
  if (c->out_fd >= 0) dup2(c->out_fd, 1), dup2(c->out_fd, 2);
  for (int k = 3; k < 1024; k++) close(k); /* the parent's database and files stay the parent's */
  signal(SIGTERM, SIG_DFL);
  signal(SIGINT, SIG_DFL);
  for (int k = 0; c->env && c->env[k]; k++) putenv(c->env[k]);
  if (c->search_path)
    execvp(c->argv[0], c->argv);
  else
    execv(c->argv[0], c->argv);
  fprintf(stderr, "cannot start %s: %s\n", c->argv[0], strerror(errno));
  _exit(127);
}

pid_t js_spawn(const js_child *child) {
  pid_t parent = getpid(), pid = fork();
  if (pid == 0) exec_child(child, parent);
  return pid;
}

int js_wait(pid_t pid, struct rusage *ru) {
  int status;
  pid_t r;
  while ((r = wait4(pid, &status, 0, ru)) < 0 && errno == EINTR) {
  }
  if (r != pid) return -1;
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

int js_run_program(char *const argv[]) {
  pid_t pid = js_spawn(&(js_child){.argv = argv, .out_fd = -1, .search_path = true});
  if (pid < 0) return -1;
  int code = js_wait(pid, NULL);
  return code >= 128 ? -1 : code;
}

/* OpenMP threads that wait at a barrier spin by default (libgomp polls about 300,000 times
 * before it sleeps). When another process holds one of the cores, the spinning thread takes
 * the time its partner needs to reach the barrier: on 2 cores with one busy, 2 threads ran
 * several times slower than 1 (doc/benchmarks.md, "Sharing the machine"). Passive waiting
 * sleeps at once. The exec keeps the pid, the arguments and the rest of the environment. */
void js_exec_waiting_passively(char **argv) {
  if (getenv("OMP_WAIT_POLICY")) return;
  if (setenv("OMP_WAIT_POLICY", "passive", 0) != 0) return;
  execv("/proc/self/exe", argv);
}
