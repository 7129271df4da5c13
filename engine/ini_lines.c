#include "ini_lines.h"

#include <string.h>

/* fgets for inih, counting lines. A line that does not fit the buffer (no newline read, and
 * more than a newline or the end of the file after it) ends the parse: handing inih the rest
 * as a line of its own would read a comment's tail as a key. */
static char *read_counting(char *buf, int size, void *stream) {
  js_ini_file *f = stream;
  char *s = fgets(buf, size, f->file);
  if (!s) return NULL;
  f->line++;
  if (!strchr(s, '\n')) {
    int c = fgetc(f->file);
    if (c != EOF && c != '\n') {
      f->too_long = f->line, f->limit = size - 1;
      return NULL;
    }
  }
  return s;
}

js_status js_ini_parse_file(js_ini_file *f, ini_handler handler, void *user, const int *handler_failed,
                            const char *path, js_error *err) {
  f->line = f->too_long = 0;
  int rc = ini_parse_stream(read_counting, f, handler, user);
  if (*handler_failed) return JS_ERR_INPUT;
  if (f->too_long)
    return js_error_set(err, JS_ERR_INPUT, "%s:%d: line longer than %d characters (split it, or shorten it)",
                        path, f->too_long, f->limit);
  if (rc > 0)
    return js_error_set(err, JS_ERR_INPUT, "%s:%d: malformed line (expected [section] or key = value)", path,
                        rc);
  if (rc < 0) return js_error_set(err, JS_ERR_IO, "%s: cannot parse the file", path);
  return JS_OK;
}
