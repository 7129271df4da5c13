#include "init.h"

#include <errno.h>
#include <gsl/gsl_randist.h>
#include <gsl/gsl_rng.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "deposit.h"
#include "pour.h"
#include "walls.h"

void js_init_path(const js_config *cfg, const char *file, char *out, size_t len) {
  if (file[0] == '/')
    snprintf(out, len, "%s", file);
  else
    snprintf(out, len, "%s/%s", cfg->scene_dir, file);
}

/* Parses one CSV line: 6, 9 or 10 numbers. Returns the count, 0 for a blank/comment line,
 * -1 for a malformed line. */
static int parse_csv_line(const char *line, double vals[10]) {
  const char *s = line;
  while (*s == ' ' || *s == '\t') s++;
  if (*s == '#' || *s == '\n' || *s == '\r' || *s == '\0') return 0;
  int n = 0;
  for (;;) {
    char *end;
    double v = strtod(s, &end);
    if (end == s || !isfinite(v) || n == 10) return -1;
    vals[n++] = v;
    s = end;
    while (*s == ' ' || *s == '\t') s++;
    if (*s == ',') {
      s++;
      continue;
    }
    if (*s == '\n' || *s == '\r' || *s == '\0') break;
    return -1;
  }
  return (n == 6 || n == 9 || n == 10) ? n : -1;
}

js_status js_init_read_csv(const js_config *cfg, const char *path, js_particles *p, int *count,
                           js_error *err) {
  FILE *f = fopen(path, "r");
  if (!f) { /* a path the scene gives: bad input (exit 2), named as it was resolved */
    const int e = errno;
    char resolved[2 * JS_PATH_MAX];
    js_path_as_resolved(path, resolved, sizeof resolved);
    return js_error_set(err, JS_ERR_INPUT, "init.file: cannot open '%s': %s (looked for %s)", path,
                        strerror(e), resolved);
  }
  char line[1024];
  int lineno = 0, n = 0;
  js_status st = JS_OK;
  const double r_mean = 0.5 * cfg->grain.diameter, spread = cfg->grain.radius_spread;
  const double r_lo = r_mean * (1 - spread) * (1 - 1e-9), r_hi = r_mean * (1 + spread) * (1 + 1e-9);
  while (fgets(line, sizeof line, f)) {
    lineno++;
    double v[10];
    int k = parse_csv_line(line, v);
    if (k == 0) continue;
    if (k < 0) {
      st = js_error_set(err, JS_ERR_INPUT, "%s:%d: expected x,y,z,vx,vy,vz[,wx,wy,wz[,radius]] (SI numbers)",
                        path, lineno);
      break;
    }
    double r = k == 10 ? v[9] : r_mean;
    /* the cell grid, the skin and dt are sized from grain.diameter and grain.radius_spread:
     * a radius outside them would be missed by the neighbour search or resolved too coarsely */
    if (!(r >= r_lo && r <= r_hi)) {
      st = js_error_set(err, JS_ERR_INPUT,
                        "%s:%d: radius %g m is outside the %g .. %g m that grain.diameter and "
                        "grain.radius_spread allow",
                        path, lineno, r, r_mean * (1 - spread), r_mean * (1 + spread));
      break;
    }
    if (p) {
      js_particles_add(p, v, r, cfg->grain.density);
      int i = p->n - 1;
      memcpy(p->v[i], v + 3, sizeof(js_vec3));
      if (k >= 9) memcpy(p->w[i], v + 6, sizeof(js_vec3));
    }
    n++;
  }
  fclose(f);
  if (st == JS_OK && n == 0) st = js_error_set(err, JS_ERR_INPUT, "%s: no grains in the file", path);
  *count = n;
  return st;
}

/* Every grain of a file on the inside of each wall active at t = 0 (in front of a plane, inside the
 * tube or above its open top within its radius and at most its length higher, outside the ball),
 * overlapping none by more than numerics.max_overlap of its radius: a grain beyond a wall would fall
 * through it or be thrown out by a spring compressed past any physical state, and a run would go on
 * as if nothing were wrong. */
static js_status check_against_walls(const js_config *cfg, const js_particles *p, const char *path,
                                     js_error *err) {
  js_walls walls;
  js_walls_from_config(&walls, cfg);
  for (int i = 0; i < p->n; i++)
    for (int k = 0; k < walls.n; k++) {
      const js_wall *w = &walls.w[k];
      if (!w->active) continue;
      const double *x = p->x[i], r = p->radius[i];
      double gap, n[3],
          along = (x[0] - w->origin[0]) * w->normal[0] + (x[1] - w->origin[1]) * w->normal[1] +
                  (x[2] - w->origin[2]) * w->normal[2];
      const char *where = NULL;
      if (w->kind == JS_WALL_PLANE && along <= 0.0) where = "behind";
      if (w->kind == JS_WALL_CYLINDER) {
        /* above the open top a grain falls in (a stream, doc/process.md) if it lies within the tube's
         * radius and no more than the tube's length above it; below its bottom it is outside */
        const double z = x[2] - w->origin[2], dx = x[0] - w->origin[0], dy = x[1] - w->origin[1];
        if (z < 0.0 || z > 2.0 * w->length)
          where = "outside the length of";
        else if (z > w->length && sqrt(dx * dx + dy * dy) > w->radius - r)
          where = "above the top, outside the radius of";
      }
      if (!where && js_wall_gap(w, x, r, &gap, n) && gap < -cfg->numerics.max_overlap * r) where = "through";
      if (where)
        return js_error_set(
            err, JS_ERR_INPUT,
            "%s: grain %d (x = %g, %g, %g m) lies %s the wall '%s' (grains must start inside "
            "the walls, overlapping none by more than numerics.max_overlap = %g of their radius)",
            path, i + 1, x[0], x[1], x[2], where, w->name, cfg->numerics.max_overlap);
    }
  return JS_OK;
}

static js_status read_file(const js_config *cfg, js_particles *p, int *count, js_error *err) {
  char path[2 * JS_PATH_MAX];
  js_init_path(cfg, cfg->init.file, path, sizeof path);
  js_status st = js_init_read_csv(cfg, path, p, count, err);
  return st == JS_OK && p ? check_against_walls(cfg, p, path, err) : st;
}

js_status js_init_count(const js_config *cfg, int *n, js_error *err) {
  if (cfg->init.mode == JS_INIT_FILE) return read_file(cfg, NULL, n, err);
  *n = cfg->init.n_grains;
  return JS_OK;
}

/* Lattice sites inside the region, from the bottom up, until n are placed. */
static js_status fill_lattice(const js_config *cfg, js_particles *p, gsl_rng *rng, js_error *err) {
  js_walls walls;
  js_walls_from_config(&walls, cfg);
  double r_mean = 0.5 * cfg->grain.diameter;
  double r_max = r_mean * (1 + cfg->grain.radius_spread);
  double a = cfg->init.spacing * 2 * r_max;
  double shift = 0.5 * cfg->init.jitter * (a - 2 * r_max);
  double lo[3], hi[3];
  js_walls_region(cfg, lo, hi);
  int want = cfg->init.n_grains;
  /* sites keep r_max + the largest jitter from every wall */
  double margin = r_max + shift;
  int nx = (int)floor((hi[0] - lo[0] - 2 * margin) / a) + 1;
  int ny = (int)floor((hi[1] - lo[1] - 2 * margin) / a) + 1;
  for (int layer = 0; p->n < want; layer++) {
    double z = lo[2] + margin + layer * a;
    if (z + margin > hi[2])
      return js_error_set(err, JS_ERR_INPUT, "init: %d grains at spacing %g do not fit in the %s (placed %d)",
                          want, cfg->init.spacing, cfg->init.region == JS_REGION_TUBE ? "tube" : "box", p->n);
    for (int iy = 0; iy < ny && p->n < want; iy++)
      for (int ix = 0; ix < nx && p->n < want; ix++) {
        double x[3] = {lo[0] + margin + ix * a, lo[1] + margin + iy * a, z};
        if (cfg->init.region == JS_REGION_TUBE) {
          /* centre the square lattice on the axis and keep it inside the cylinder */
          x[0] = (ix - 0.5 * (nx - 1)) * a;
          x[1] = (iy - 0.5 * (ny - 1)) * a;
          double rc = 0.5 * cfg->tube.diameter;
          if (sqrt(x[0] * x[0] + x[1] * x[1]) + r_max + shift * sqrt(2.0) > rc) continue;
        }
        if (!js_walls_sphere_is_clear(&walls, x, r_max, shift)) continue;
        for (int d = 0; d < 3; d++) x[d] += shift * (2 * gsl_rng_uniform(rng) - 1);
        double s = cfg->grain.radius_spread;
        double r = r_mean * (1 + s * (2 * gsl_rng_uniform(rng) - 1));
        js_particles_add(p, x, r, cfg->grain.density);
      }
  }
  return JS_OK;
}

js_status js_init_fill(const js_config *cfg, js_particles *p, js_error *err) {
  if (cfg->init.mode == JS_INIT_FILE) {
    int n;
    return read_file(cfg, p, &n, err);
  }
  gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
  if (!rng) return js_error_set(err, JS_ERR_NOMEM, "out of memory for the random generator");
  gsl_rng_set(rng, (unsigned long)cfg->init.seed);
  js_status st = cfg->init.mode == JS_INIT_DEPOSIT ? js_deposit_fill(cfg, p, rng, err)
                 : cfg->init.mode == JS_INIT_POUR  ? js_pour_fill(cfg, p, rng, err)
                                                   : fill_lattice(cfg, p, rng, err);
  if (st == JS_OK && cfg->init.mode != JS_INIT_POUR) /* the stream's velocities are set */
    for (int i = 0; i < p->n; i++) {
      for (int d = 0; d < 3; d++)
        p->v[i][d] = cfg->init.velocity_sigma > 0 ? gsl_ran_gaussian(rng, cfg->init.velocity_sigma) : 0.0;
      p->v[i][2] += cfg->init.velocity_z;
    }
  gsl_rng_free(rng);
  return st;
}
