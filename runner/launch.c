#include "launch.h"

#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "jetsim.h"

bool sw_has_checkpoint(const char *dir) {
  char path[2 * JS_PATH_MAX];
  js_error ignored;
  return js_checkpoint_newest(dir, false, path, sizeof path, &ignored) == JS_OK;
}

bool sw_run_complete(const char *dir, double *wall_s) {
  *wall_s = NAN;
  if (sw_has_checkpoint(dir)) return false;
  char path[2 * JS_PATH_MAX];
  snprintf(path, sizeof path, "%s/run.h5", dir);
  if (access(path, R_OK) != 0) return false;
  js_error ignored;
  hid_t f = js_h5_open(path, &ignored);
  if (f < 0) return false;
  char *status = NULL;
  bool complete =
      js_h5_get_attr_string(f, "status", &status, &ignored) == JS_OK && !strcmp(status, "complete");
  if (complete && js_h5_get_attr_double(f, "wall_seconds", wall_s, &ignored) != JS_OK) *wall_s = NAN;
  free(status);
  H5Fclose(f);
  return complete;
}

int sw_engine_args(const char *jetsim, const char *scene, const char *point, int threads, char **argv,
                   char **storage) {
  size_t len = strlen(point);
  char *copy = malloc(len + 32);
  if (!copy) return *storage = NULL, -1;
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

js_status sw_engine_start(char **argv, int n, const char *dir, bool die_with_parent, pid_t *pid,
                          js_error *err) {
  argv[n++] = sw_has_checkpoint(dir) ? "--resume" : "--out";
  argv[n++] = (char *)dir;
  argv[n] = NULL;
  char log[2100];
  snprintf(log, sizeof log, "%s/engine.log", dir);
  int fd = open(log, O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0666);
  if (fd < 0) return js_error_set(err, JS_ERR_IO, "%s: %s", log, strerror(errno));
  *pid = js_spawn(&(js_child){.argv = argv, .out_fd = fd, .die_with_parent = die_with_parent});
  int fork_errno = errno;
  close(fd);
  if (*pid < 0) return js_error_set(err, JS_ERR_IO, "fork: %s", strerror(fork_errno));
  return JS_OK;
}
