#include "memory.h"

#include <math.h>
#include <stdio.h>
#include <string.h>
#include <sys/resource.h>

/* The measured ~1 kB a grain with half as much again for the list of a denser pile and the
 * scratch of a rebuild. */
static const double BYTES_PER_GRAIN = 1536.0;
static const double BASE_BYTES = 64.0 * 1024 * 1024; /* the program, HDF5, the series */

double js_memory_needed(long n_grains) { return BASE_BYTES + BYTES_PER_GRAIN * (double)n_grains; }

/* A /proc/meminfo field in bytes, or -1. */
static double meminfo(const char *field) {
  FILE *f = fopen("/proc/meminfo", "r");
  if (!f) return -1;
  char line[256];
  double v = -1;
  size_t len = strlen(field);
  while (fgets(line, sizeof line, f))
    if (!strncmp(line, field, len) && line[len] == ':') {
      double kb;
      if (sscanf(line + len + 1, "%lf", &kb) == 1) v = 1024.0 * kb;
      break;
    }
  fclose(f);
  return v;
}

double js_memory_available(void) {
  double avail = meminfo("MemAvailable"), swap = meminfo("SwapFree");
  double v = avail < 0 ? HUGE_VAL : avail + (swap > 0 ? swap : 0);
  const int limits[2] = {RLIMIT_AS, RLIMIT_DATA};
  for (int k = 0; k < 2; k++) {
    struct rlimit rl;
    if (getrlimit(limits[k], &rl) == 0 && rl.rlim_cur != RLIM_INFINITY) v = fmin(v, (double)rl.rlim_cur);
  }
  return v;
}

js_status js_memory_check(long n_grains, js_error *err) {
  const double need = js_memory_needed(n_grains), have = js_memory_available();
  if (need <= have) return JS_OK;
  const double gib = 1024.0 * 1024 * 1024;
  return js_error_set(err, JS_ERR_NOMEM,
                      "%ld grains need about %.1f GiB (%.1f kB a grain), more than the %.1f GiB this "
                      "machine can give the run",
                      n_grains, need / gib, BYTES_PER_GRAIN / 1024, have / gib);
}
