#include "launch.h"

#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <signal.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

js_status sw_make_dirs(const char *path, js_error *err) {
  char buf[2048];
  snprintf(buf, sizeof buf, "%s", path);
  for (char *p = buf + 1; *p; p++)
    if (*p == '/') {
      *p = '\0';
      if (mkdir(buf, 0777) != 0 && errno != EEXIST)
        return js_error_set(err, JS_ERR_IO, "%s: %s", buf, strerror(errno));
      *p = '/';
    }
  if (mkdir(buf, 0777) != 0 && errno != EEXIST)
    return js_error_set(err, JS_ERR_IO, "%s: %s", buf, strerror(errno));
  return JS_OK;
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
  argv[n++] = has_checkpoint(dir) ? "--resume" : "--out";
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
