#include "csv.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

void sw_shortest_double(double v, char out[32]) {
  int digits = 1;
  for (; digits < 17; digits++) {
    snprintf(out, 32, "%.*g", digits, v);
    if (strtod(out, NULL) == v) break;
  }
  snprintf(out, 32, "%.*g", digits, v); /* 17 digits always read back (IEEE 754 binary64) */
  /* 300000, not 3e+05: up to 17 digits before the point, the plain notation (more digits,
   * the same double) */
  const char *e = strchr(out, 'e');
  int exponent = e ? atoi(e + 1) : 0;
  if (e && exponent >= 0 && exponent < 17) snprintf(out, 32, "%.*g", exponent + 1, v);
}

void sw_csv_text(FILE *out, const char *text) {
  if (!text) return;
  if (!strpbrk(text, ",\"\r\n")) {
    fputs(text, out);
    return;
  }
  fputc('"', out);
  for (const char *p = text; *p; p++) {
    if (*p == '"') fputc('"', out);
    fputc(*p, out);
  }
  fputc('"', out);
}

void sw_csv_number(FILE *out, double v) {
  if (isnan(v)) return;
  char text[32];
  sw_shortest_double(v, text);
  fputs(text, out);
}
