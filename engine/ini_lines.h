#pragma once
/* libinih with line numbers for every key: Debian's libinih is built without
 * INI_HANDLER_LINENO, so the reader given to ini_parse_stream counts the lines it returns and
 * the handler reads js_ini_file.line. Used by scene files (jetsim) and study files (jetsweep). */

#include <ini.h>
#include <stdio.h>

typedef struct {
  FILE *file;
  int line; /* number of the line read last: the one the handler is called for */
} js_ini_file;

/* ini_parse_stream over f.file, counting lines into f->line. Returns what ini_parse_stream
 * returns: 0, the line of the first syntax error, or < 0. */
int js_ini_parse_counting(js_ini_file *f, ini_handler handler, void *user);
