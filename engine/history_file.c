#include "history_file.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "atomic_file.h"

js_status js_history_write(const char *path, const js_particles *p, const js_neighbors *nb,
                           const js_walls *walls, const char *except_wall, const char *comment,
                           js_error *err) {
  char tmp[JS_PATH_MAX + 8];
  FILE *f = js_atomic_open(path, tmp, sizeof tmp, err);
  if (!f) return err->status;
  fprintf(f, "# %s\n# a,b,sx,sy,sz: the tangential spring of grain a against b (a grain or a wall), m\n",
          comment);
  if (nb->with_history)
    for (int i = 0; i < p->n; i++)
      for (int k = nb->row_start[i]; k < nb->row_start[i + 1]; k++) {
        const int j = nb->partner[k];
        const double *s = nb->hist[k].shear;
        if (js_pair_overlap(p, i, j) > 0.0)
          fprintf(f, "%d,%d,%.17g,%.17g,%.17g\n", i + 1, j + 1, s[0], s[1], s[2]);
      }
  for (int w = 0; w < walls->n; w++) {
    const js_wall *wall = &walls->w[w];
    if (!wall->active || !wall->hist || (except_wall && strcmp(wall->name, except_wall) == 0)) continue;
    for (int c = 0; c < wall->n_cand; c++) {
      const int i = wall->cand[c];
      double gap, n[3];
      const double *s = wall->hist[i].shear;
      if (js_wall_gap(wall, p->x[i], p->radius[i], &gap, n) && gap < 0.0)
        fprintf(f, "%d,%s,%.17g,%.17g,%.17g\n", i + 1, wall->name, s[0], s[1], s[2]);
    }
  }
  return js_atomic_commit(f, tmp, path, err);
}

/* One row: grain a, and b either a grain (*b_grain >= 1) or a wall's name (b_wall), and s.
 * Returns 1 for a row, 0 for a comment or blank line, -1 for a malformed one. */
static int parse_row(const char *line, long *a, long *b_grain, char *b_wall, size_t wall_len, double s[3]) {
  const char *c = line;
  while (*c == ' ' || *c == '\t') c++;
  if (*c == '#' || *c == '\n' || *c == '\r' || *c == '\0') return 0;
  char *end;
  *a = strtol(c, &end, 10);
  if (end == c || *end != ',') return -1;
  c = end + 1;
  *b_grain = 0, b_wall[0] = '\0';
  if (isdigit((unsigned char)*c)) {
    *b_grain = strtol(c, &end, 10);
    if (*end != ',') return -1;
  } else {
    size_t n = strcspn(c, ",");
    if (n == 0 || n >= wall_len || c[n] != ',') return -1;
    memcpy(b_wall, c, n), b_wall[n] = '\0';
    end = (char *)c + n;
  }
  c = end + 1;
  for (int d = 0; d < 3; d++) {
    s[d] = strtod(c, &end);
    if (end == c || !isfinite(s[d]) || (d < 2 && *end != ',')) return -1;
    c = end + (d < 2);
  }
  while (*c == ' ' || *c == '\t' || *c == '\r' || *c == '\n') c++;
  return *c == '\0' ? 1 : -1;
}

/* The history a row names, the contact's overlap (m) and whether the stored spring is b's
 * against a (the list holds the pair the other way round); NULL with err filled. */
static js_pair_history *row_target(const js_particles *p, js_neighbors *nb, js_walls *walls,
                                   const int *index_of, long a, long b_grain, const char *b_wall,
                                   double *overlap, bool *flipped, const char *where, js_error *err) {
  const int i = index_of[a - 1];
  *flipped = false;
  if (b_grain > 0) {
    if (b_grain > p->n || b_grain == a)
      return js_error_set(err, JS_ERR_INPUT,
                          "%s: grain %ld: the pile has grains 1 .. %d (and not a with itself)", where,
                          b_grain, p->n),
             NULL;
    if (!nb->with_history)
      return js_error_set(
                 err, JS_ERR_INPUT,
                 "%s: the scene keeps no history of grain contacts (no friction, no impact correction)",
                 where),
             NULL;
    const int j = index_of[b_grain - 1], k = js_neighbors_find(nb, i, j, flipped);
    *overlap = js_pair_overlap(p, i, j);
    if (k < 0 || !(*overlap > 0.0))
      return js_error_set(err, JS_ERR_INPUT,
                          "%s: grains %ld and %ld do not touch (gap %.3g m): not this pile's history", where,
                          a, b_grain, -*overlap),
             NULL;
    return &nb->hist[k];
  }
  for (int w = 0; w < walls->n; w++) {
    js_wall *wall = &walls->w[w];
    if (strcmp(wall->name, b_wall) != 0) continue;
    double gap = HUGE_VAL, n[3];
    if (!wall->active || !wall->hist || !js_wall_gap(wall, p->x[i], p->radius[i], &gap, n) || !(gap < 0.0))
      return js_error_set(err, JS_ERR_INPUT,
                          "%s: grain %ld does not touch the wall '%s'%s: not this pile's history", where, a,
                          b_wall,
                          !wall->active ? " (not there at the start)"
                          : !wall->hist ? " (no history kept)"
                                        : ""),
             NULL;
    *overlap = -gap;
    return &wall->hist[i];
  }
  return js_error_set(err, JS_ERR_INPUT, "%s: no wall '%s' in the scene", where, b_wall), NULL;
}

static js_status apply_rows(FILE *f, const char *path, const js_particles *p, js_neighbors *nb,
                            js_walls *walls, const int *index_of, js_error *err) {
  char line[512], wall[32], where[JS_PATH_MAX + 32];
  for (int lineno = 1; fgets(line, sizeof line, f); lineno++) {
    long a, b;
    double s[3];
    snprintf(where, sizeof where, "%s:%d", path, lineno);
    const int k = parse_row(line, &a, &b, wall, sizeof wall, s);
    if (k == 0) continue;
    if (k < 0)
      return js_error_set(err, JS_ERR_INPUT, "%s: expected a,b,sx,sy,sz (b: a grain or a wall)", where);
    if (a < 1 || a > p->n)
      return js_error_set(err, JS_ERR_INPUT, "%s: grain %ld: the pile has grains 1 .. %d", where, a, p->n);
    double overlap;
    bool flipped;
    js_pair_history *h = row_target(p, nb, walls, index_of, a, b, wall, &overlap, &flipped, where, err);
    if (!h) return err->status;
    if (h->delta_prev > 0.0)
      return js_error_set(err, JS_ERR_INPUT, "%s: this contact was given before", where);
    for (int d = 0; d < 3; d++) h->shear[d] = flipped ? -s[d] : s[d];
    h->delta_prev = overlap;
  }
  return ferror(f) ? js_error_set(err, JS_ERR_IO, "%s: read failed", path) : JS_OK;
}

js_status js_history_apply(const char *path, const js_particles *p, js_neighbors *nb, js_walls *walls,
                           js_error *err) {
  FILE *f = fopen(path, "r");
  if (!f) {
    const int e = errno;
    char resolved[2 * JS_PATH_MAX];
    js_path_as_resolved(path, resolved, sizeof resolved);
    return js_error_set(err, JS_ERR_INPUT, "init.history: cannot open '%s': %s (looked for %s)", path,
                        strerror(e), resolved);
  }
  int *index_of = malloc((size_t)(p->n > 0 ? p->n : 1) * sizeof(int));
  if (!index_of) {
    fclose(f);
    return js_error_set(err, JS_ERR_NOMEM, "out of memory for init.history");
  }
  for (int i = 0; i < p->n; i++) index_of[p->id[i]] = i;
  js_status st = apply_rows(f, path, p, nb, walls, index_of, err);
  free(index_of);
  fclose(f);
  return st;
}
