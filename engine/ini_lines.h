#pragma once
/* libinih with line numbers for every key and whole lines only: Debian's libinih is built
 * without INI_HANDLER_LINENO, so the reader given to ini_parse_stream counts the lines it
 * returns and the handler reads js_ini_file.line; and it reads at most INI_MAX_LINE bytes of
 * a line, handing the rest over as another line, so the reader refuses a longer line instead.
 * Used by scene files (jetsim) and study files (jetsweep). */

#include <ini.h>
#include <stdio.h>

#include "error.h"

typedef struct {
  FILE *file;
  int line;      /* number of the line read last: the one the handler is called for */
  int too_long;  /* the first line longer than the parser's buffer, or 0 */
  int limit;     /* the longest line the parser takes, in characters */
  int nul;       /* the line of a NUL byte, or 0 */
  int malformed; /* the first line inih cannot take, or 0 */
} js_ini_file;

/* Parses f->file with handler, counting lines into f->line. path names the file in errors.
 * The handler sets *handler_failed (after filling err) to stop at its first error. Returns
 * JS_OK, JS_ERR_INPUT for the handler's error, a line too long or a malformed line (file:line
 * in err), or JS_ERR_IO. */
js_status js_ini_parse_file(js_ini_file *f, ini_handler handler, void *user, const int *handler_failed,
                            const char *path, js_error *err);
