#include "ini_lines.h"

static char *read_counting(char *buf, int size, void *stream) {
  js_ini_file *f = stream;
  char *s = fgets(buf, size, f->file);
  if (s) f->line++;
  return s;
}

int js_ini_parse_counting(js_ini_file *f, ini_handler handler, void *user) {
  f->line = 0;
  return ini_parse_stream(read_counting, f, handler, user);
}
