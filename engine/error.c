#include "error.h"

#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

js_status js_error_set(js_error *err, js_status status, const char *fmt, ...) {
  if (err) {
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(err->msg, sizeof err->msg, fmt, ap);
    va_end(ap);
    err->status = status;
  }
  return status;
}

void js_error_prefix(js_error *err, const char *fmt, ...) {
  if (!err) return;
  char prefix[512];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(prefix, sizeof prefix, fmt, ap);
  va_end(ap);
  char old[sizeof err->msg];
  memcpy(old, err->msg, sizeof old);
  size_t n = strlen(prefix);
  if (n > sizeof err->msg - 3) n = sizeof err->msg - 3;
  memcpy(err->msg, prefix, n);
  memcpy(err->msg + n, ": ", 2);
  size_t room = sizeof err->msg - n - 3;
  size_t m = strlen(old);
  if (m > room) m = room;
  memcpy(err->msg + n + 2, old, m);
  err->msg[n + 2 + m] = '\0';
}

_Noreturn void js_assert_fail(const char *condition, const char *file, int line) {
  fprintf(stderr, "jetsim: internal error: %s:%d: %s does not hold\n", file, line, condition);
  abort();
}

void *js_alloc(size_t n_bytes) {
  size_t rounded = (n_bytes + 63) / 64 * 64;
  if (rounded == 0) rounded = 64;
  void *p = aligned_alloc(64, rounded);
  if (p) memset(p, 0, rounded);
  return p;
}

void js_path_as_resolved(const char *path, char *out, size_t len) {
  char cwd[4096];
  if (path[0] != '/' && getcwd(cwd, sizeof cwd))
    snprintf(out, len, "%s/%s", cwd, path);
  else
    snprintf(out, len, "%s", path);
}
