#include "ini_lines.h"

#include <string.h>

/* Whether inih will take the line: blank, a comment, a [section] with its ']', or a line with
 * '=' or ':' (inih's own rules). inih goes on after a line it cannot take, and a handler's
 * error on a later line would then be reported instead of it: the reader stops there first. */
static int well_formed(const char *s) {
  if (!strncmp(s, "\xEF\xBB\xBF", 3)) s += 3; /* a UTF-8 byte order mark, which inih skips */
  while (*s == ' ' || *s == '\t' || *s == '\r') s++;
  if (*s == '\0' || *s == '\n' || *s == ';' || *s == '#') return 1;
  if (*s == '[') return strchr(s, ']') != NULL;
  return strpbrk(s, "=:") != NULL;
}

/* fgets for inih, counting lines, one byte at a time so that a NUL byte is seen (fgets would
 * cut the line there: "rho = 15\0 00" read as 15). A line that does not fit the buffer (inih
 * would hand the rest over as a line of its own, reading a comment's tail as a key), a NUL
 * byte or a malformed line ends the parse with the line recorded. */
static char *read_counting(char *buf, int size, void *stream) {
  js_ini_file *f = stream;
  int n = 0, c = EOF;
  while (n < size - 1 && (c = fgetc(f->file)) != EOF) {
    if (c == '\0') {
      f->line++, f->nul = f->line;
      return NULL;
    }
    buf[n++] = (char)c;
    if (c == '\n') break;
  }
  if (n == 0) return NULL;
  buf[n] = '\0';
  f->line++;
  if (buf[n - 1] != '\n' && c != EOF) {
    int next = fgetc(f->file);
    if (next != EOF && next != '\n') {
      f->too_long = f->line, f->limit = size - 1;
      return NULL;
    }
  }
  if (!well_formed(buf)) {
    f->malformed = f->line;
    return NULL;
  }
  return buf;
}

js_status js_ini_parse_file(js_ini_file *f, ini_handler handler, void *user, const int *handler_failed,
                            const char *path, js_error *err) {
  f->line = f->too_long = f->nul = f->malformed = 0;
  int rc = ini_parse_stream(read_counting, f, handler, user);
  if (*handler_failed) return JS_ERR_INPUT;
  if (f->too_long)
    return js_error_set(err, JS_ERR_INPUT, "%s:%d: line longer than %d characters (split it, or shorten it)",
                        path, f->too_long, f->limit);
  if (f->nul) return js_error_set(err, JS_ERR_INPUT, "%s:%d: a NUL byte (not a text file?)", path, f->nul);
  if (f->malformed) rc = f->malformed;
  if (rc > 0)
    return js_error_set(err, JS_ERR_INPUT, "%s:%d: malformed line (expected [section] or key = value)", path,
                        rc);
  if (rc < 0) return js_error_set(err, JS_ERR_IO, "%s: cannot parse the file", path);
  return JS_OK;
}
