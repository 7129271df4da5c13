#include "pour.h"

#include <math.h>
#include <stdlib.h>

#include "walls.h"

/* Why no grain of the stream meets another before it lands: grain k is at
 *   z_k(t) = h + v0 (t_k - t) - g (t_k - t)^2 / 2,   v_k(t) = -v0 + g (t_k - t)   (t <= t_k),
 * the same path shifted in time. For grains j and k with t_j > t_k the vertical distance
 * z_j - z_k grows at g (t_j - t_k) while the horizontal one stays fixed; and z_j > z_k at t = 0
 * as long as every t_k < v0 / g (the paths still rise with t_k there). So grains placed clear
 * of each other at t = 0 stay clear until they reach the floor or the pile. The stream is
 * densest at its top, where the last grains move slowest: there the solid fraction is
 * rate V_grain / ((v0 - g T) A) with T = N / rate. */

enum { TRIES = 1000 }; /* random points tried for one grain before the stream counts as too dense */

/* Placed grains binned in cubic cells, newest first. */
typedef struct {
  double lo[3], cell;
  int n[3];
  int *head; /* per cell: the newest grain in it, or -1 */
  int *next; /* per grain: the one placed before it in its cell, or -1 */
} cells;

static int coord(const cells *c, double x, int d) {
  int k = (int)floor((x - c->lo[d]) / c->cell);
  return k < 0 ? 0 : (k >= c->n[d] ? c->n[d] - 1 : k);
}

static int cell_of(const cells *c, const double x[3]) {
  return (coord(c, x[2], 2) * c->n[1] + coord(c, x[1], 1)) * c->n[0] + coord(c, x[0], 0);
}

/* Whether a grain of radius r at x overlaps a placed grain (cells are 2 r_max wide: the 27
 * around x hold every grain that can touch it). */
static bool overlaps(const cells *c, const js_particles *p, const double x[3], double r) {
  int k[3];
  for (int d = 0; d < 3; d++) k[d] = coord(c, x[d], d);
  for (int kz = k[2] - 1; kz <= k[2] + 1; kz++)
    for (int ky = k[1] - 1; ky <= k[1] + 1; ky++)
      for (int kx = k[0] - 1; kx <= k[0] + 1; kx++) {
        if (kx < 0 || ky < 0 || kz < 0 || kx >= c->n[0] || ky >= c->n[1] || kz >= c->n[2]) continue;
        for (int j = c->head[(kz * c->n[1] + ky) * c->n[0] + kx]; j >= 0; j = c->next[j]) {
          double dx = x[0] - p->x[j][0], dy = x[1] - p->x[j][1], dz = x[2] - p->x[j][2];
          double s = r + p->radius[j];
          if (dx * dx + dy * dy + dz * dz < s * s) return true;
        }
      }
  return false;
}

/* Where a grain due at the entry plane h at time t, moving down at v0 there, starts at t = 0. */
static double start_height(double h, double v0, double g, double t) { return h + v0 * t - 0.5 * g * t * t; }

js_status js_pour_fill(const js_config *cfg, js_particles *p, gsl_rng *rng, js_error *err) {
  const bool tube = cfg->init.region == JS_REGION_TUBE;
  const double r_mean = 0.5 * cfg->grain.diameter, s = cfg->grain.radius_spread, r_max = r_mean * (1 + s);
  const double g = cfg->gravity, v0 = cfg->init.pour_speed, rate = cfg->init.pour_rate;
  const int want = cfg->init.n_grains;
  const double rc = 0.5 * cfg->tube.diameter;
  double lo[3], hi[3];
  js_walls_region(cfg, lo, hi);
  const double h = lo[2] + (cfg->init.pour_height > 0 ? cfg->init.pour_height : hi[2] - lo[2]);
  const double T = (want - 1) / rate, z_last = start_height(h, v0, g, T); /* the last grain's start */
  if (h - r_max < lo[2] || h > hi[2])
    return js_error_set(err, JS_ERR_INPUT,
                        "init.pour_height: %g m is not between one grain radius above the %s's floor and "
                        "its top (%g m)",
                        h - lo[2], tube ? "tube" : "box", hi[2] - lo[2]);
  if (!tube && z_last + r_max > hi[2])
    return js_error_set(err, JS_ERR_INPUT,
                        "init.pour_rate: the stream's last grains start above the box (at %g m, the box "
                        "ends at %g m): raise init.pour_rate or lower init.pour_height",
                        z_last, hi[2]);
  if (!(g * T < v0))
    return js_error_set(err, JS_ERR_INPUT,
                        "init.pour_rate: %d grains at %g grains/s take %g s, and at init.pour_speed = %g m/s "
                        "the paths of the last grains would cross those of the first (it needs "
                        "pour_speed > g * %g s = %g m/s, or a higher rate)",
                        want, rate, T, v0, T, g * T);
  const double area = tube ? M_PI * (rc - r_mean) * (rc - r_mean) : (hi[0] - lo[0]) * (hi[1] - lo[1]);
  const double top_fraction = rate * (4.0 / 3.0) * M_PI * r_mean * r_mean * r_mean / ((v0 - g * T) * area);
  cells c = {.lo = {lo[0], lo[1], lo[2]}, .cell = 2 * r_max};
  c.n[0] = (int)ceil((hi[0] - lo[0]) / c.cell), c.n[1] = (int)ceil((hi[1] - lo[1]) / c.cell);
  c.n[2] = (int)ceil((z_last + r_max - lo[2]) / c.cell);
  for (int d = 0; d < 3; d++) c.n[d] = c.n[d] < 1 ? 1 : c.n[d];
  const size_t n_cells = (size_t)c.n[0] * (size_t)c.n[1] * (size_t)c.n[2];
  c.head = malloc(sizeof(int) * n_cells);
  c.next = malloc(sizeof(int) * (size_t)want);
  js_walls walls;
  js_walls_from_config(&walls, cfg);
  js_status st = JS_OK;
  if (!c.head || !c.next) st = js_error_set(err, JS_ERR_NOMEM, "out of memory for the poured fill");
  if (st == JS_OK)
    for (size_t k = 0; k < n_cells; k++) c.head[k] = -1;
  for (int k = 0; st == JS_OK && k < want; k++) {
    const double r = r_mean * (1 + s * (2 * gsl_rng_uniform(rng) - 1));
    const double t_k = k / rate;
    double x[3] = {0, 0, start_height(h, v0, g, t_k)};
    int tries = 0;
    for (; tries < TRIES; tries++) {
      x[0] = lo[0] + r + (hi[0] - lo[0] - 2 * r) * gsl_rng_uniform(rng);
      x[1] = lo[1] + r + (hi[1] - lo[1] - 2 * r) * gsl_rng_uniform(rng);
      if (tube && x[0] * x[0] + x[1] * x[1] > (rc - r) * (rc - r)) continue;
      if (!overlaps(&c, p, x, r) && js_walls_sphere_is_clear(&walls, x, r, 0.0)) break;
    }
    if (tries == TRIES) {
      st = js_error_set(err, JS_ERR_INPUT,
                        "init.pour_rate: no room for grain %d of the stream after %d tries (the stream's "
                        "solid fraction reaches %.2f at its top): lower init.pour_rate or raise "
                        "init.pour_speed",
                        k, TRIES, top_fraction);
      break;
    }
    const int cell = cell_of(&c, x);
    c.next[p->n] = c.head[cell];
    c.head[cell] = p->n;
    js_particles_add(p, x, r, cfg->grain.density);
    p->v[p->n - 1][0] = p->v[p->n - 1][1] = 0.0;
    p->v[p->n - 1][2] = -v0 + g * t_k;
  }
  free(c.head), free(c.next);
  return st;
}
