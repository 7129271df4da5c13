#include "order.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* One field of a point: [start, end) of its key or its value. */
typedef struct {
  const char *s;
  size_t n;
} field;

/* The next field of p, ending at '=' (a key) or at '\n' (a value); NULL at the end. */
static const char *next_field(const char *p, const char *end, char stop, field *f) {
  if (p >= end) return NULL;
  const char *q = p;
  while (q < end && *q != stop && *q != '\n') q++;
  f->s = p, f->n = (size_t)(q - p);
  return q < end ? q + 1 : end;
}

static int compare_text(field a, field b) {
  int c = memcmp(a.s, b.s, a.n < b.n ? a.n : b.n);
  return c ? c : (a.n > b.n) - (a.n < b.n);
}

/* A value that is a whole finite number ("2500", "1e9", "-0.5"), into *x. */
static int as_number(field f, double *x) {
  char buf[64];
  if (f.n == 0 || f.n >= sizeof buf) return 0;
  memcpy(buf, f.s, f.n), buf[f.n] = '\0';
  char *end;
  *x = strtod(buf, &end);
  return *end == '\0' && isfinite(*x);
}

int sw_point_order(const char *a, size_t la, const char *b, size_t lb) {
  const char *pa = a, *pb = b, *ea = a + la, *eb = b + lb;
  for (;;) {
    field ka, kb, va, vb;
    pa = next_field(pa, ea, '=', &ka);
    pb = next_field(pb, eb, '=', &kb);
    if (!pa || !pb) return (pa != NULL) - (pb != NULL); /* the shorter point first */
    int c = compare_text(ka, kb);
    if (c) return c;
    pa = next_field(pa, ea, '\n', &va);
    pb = next_field(pb, eb, '\n', &vb);
    if (!pa || !pb) return (pa != NULL) - (pb != NULL);
    double xa, xb;
    if (as_number(va, &xa) && as_number(vb, &xb)) {
      if (xa != xb) return xa < xb ? -1 : 1;
    } else if ((c = compare_text(va, vb)) != 0) {
      return c;
    }
  }
}
