#include "launch.h"

#include <errno.h>
#include <fcntl.h>
#include <signal.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "checkpoint.h"

bool sw_has_checkpoint(const char *dir) {
  char path[2 * JS_PATH_MAX];
  js_error ignored;
  return js_checkpoint_newest(dir, path, sizeof path, &ignored) == JS_OK;
}

int sw_engine_args(const char *jetsim, const char *scene, const char *point, int threads, char **argv,
                   char **storage) {
  size_t len = strlen(point);
  char *copy = malloc(len + 32);
  memcpy(copy, point, len + 1);
  char *threads_text = copy + len + 1;
  snprintf(threads_text, 31, "%d", threads);
  int n = 0;
  argv[n++] = (char *)jetsim;
  argv[n++] = "run";
  argv[n++] = (char *)scene;
  char *save = NULL;
  for (char *line = strtok_r(copy, "\n", &save); line && n < SW_MAX_ARGS - 10;
       line = strtok_r(NULL, "\n", &save)) {
    argv[n++] = "--set";
    argv[n++] = line;
  }
  argv[n++] = "--threads";
  argv[n++] = threads_text;
  argv[n++] = "--quiet";
  *storage = copy;
  return n;
}

_Noreturn void sw_engine_exec(char **argv, int n, const char *dir) {
  argv[n++] = sw_has_checkpoint(dir) ? "--resume" : "--out";
  argv[n++] = (char *)dir;
  argv[n] = NULL;
  char log[2100];
  snprintf(log, sizeof log, "%s/engine.log", dir);
  int fd = open(log, O_WRONLY | O_CREAT | O_APPEND, 0666);
  if (fd >= 0) dup2(fd, 1), dup2(fd, 2);
  for (int k = 3; k < 1024; k++) close(k); /* the database and anything else stay the runner's */
  signal(SIGTERM, SIG_DFL);                /* an ignored signal would stay ignored across exec */
  signal(SIGINT, SIG_DFL);
  execv(argv[0], argv);
  fprintf(stderr, "jetsweep: cannot start %s: %s\n", argv[0], strerror(errno));
  _exit(127);
}
