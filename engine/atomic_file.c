#include "atomic_file.h"

#include <errno.h>
#include <stdbool.h>
#include <string.h>

FILE *js_atomic_open(const char *path, char *tmp, size_t len, js_error *err) {
  if ((size_t)snprintf(tmp, len, "%s.tmp", path) >= len) {
    js_error_set(err, JS_ERR_INPUT, "%s: path too long", path);
    return NULL;
  }
  FILE *f = fopen(tmp, "w");
  if (!f) js_error_set(err, JS_ERR_IO, "%s: cannot write: %s", tmp, strerror(errno));
  return f;
}

js_status js_atomic_commit(FILE *f, const char *tmp, const char *path, js_error *err) {
  bool failed = ferror(f) != 0;
  int saved = errno;
  if (fclose(f) != 0 && !failed) failed = true, saved = errno;
  if (failed) {
    remove(tmp);
    return js_error_set(err, JS_ERR_IO, "%s: write failed: %s", tmp, strerror(saved));
  }
  if (rename(tmp, path) != 0)
    return js_error_set(err, JS_ERR_IO, "%s: cannot rename to %s: %s", tmp, path, strerror(errno));
  return JS_OK;
}
