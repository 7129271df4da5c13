#pragma once
/* What every bench section measures with: a monotonic clock, the median of rounds, and the
 * wall time of a child process. */

#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>
#include <unistd.h>

#include "spawn.h"

static inline double bench_now_s(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static inline int bench_cmp_double(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

/* Sorts v in place. */
static inline double bench_median(double *v, int n) {
  qsort(v, (size_t)n, sizeof *v, bench_cmp_double);
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

/* Wall seconds of child from its start to its exit, its stdout and stderr written to out_path
 * (NULL: /dev/null); -1 when it could not start or did not exit 0. Our stdout is flushed first,
 * or the child would write its buffered lines again. */
static inline double bench_timed_child(js_child child, const char *out_path) {
  int fd = open(out_path ? out_path : "/dev/null", O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (fd < 0) return -1.0;
  child.out_fd = fd;
  fflush(stdout);
  double t0 = bench_now_s();
  pid_t pid = js_spawn(&child);
  int code = pid < 0 ? -1 : js_wait(pid, NULL);
  double t = bench_now_s() - t0;
  close(fd);
  return code == 0 ? t : -1.0;
}
