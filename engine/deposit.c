#include "deposit.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "walls.h"

/* Grains are dropped one at a time, the quasi-static limit of a slow pour: each comes down at
 * a random (x, y) until it rests on three supports (grains, the floor, the tube wall). The
 * descent is a projected gradient: a small step down, then every overlap with a grain or a
 * wall pushed out along its normal, repeated until the grain no longer goes down (doc/
 * time-to-result.md, "The deposited fill"). Resting grains are never moved again. */

enum {
  PUSH_PASSES = 16,   /* overlap projections after each step down, at most */
  CLEAN_PASSES = 200, /* at the end, until the overlaps are below CLEAN_OVERLAP */
  STALL_WINDOW = 25,  /* steps over which a grain must go down by STALL_DROP steps, or the step halves */
  MAX_STEPS = 20000,  /* a grain still descending after this many steps rests where it is */
};
/* The step starts at STEP_START radii. Where the grain stalls, the cycle of a step down and the
 * projections has a fixed point that stands off some supports by a gap of the order of the
 * step; halving the step until STEP_END brings the grain onto them (a gap of 1e-5 R is a fall
 * whose energy is 1e-5 m g R, far below what the settle calls at rest). */
static const double STEP_START = 0.05, STEP_END = 1e-5; /* in the grain's radius */
static const double STALL_DROP = 1e-3;                  /* in steps, over STALL_WINDOW steps */
static const double CLEAN_OVERLAP = 1e-6;               /* in the grain's radius */
/* A step is taken when the projections leave less than this fraction of it as overlap; a grain
 * pushed into a wedge of supports (where alternating projections hardly converge) steps back
 * and tries a shorter step instead, so that it never sinks into an overlap. */
static const double ACCEPT_OVERLAP = 1e-3;

/* Placed grains binned by vertical column (x, y cells), newest first. */
typedef struct {
  double lo[2], cell;
  int nx, ny;
  int *head; /* per column: the newest grain in it, or -1 */
  int *next; /* per grain: the one placed before it in its column, or -1 */
} columns;

static int column_of(const columns *c, double x, double y, int *ix, int *iy) {
  *ix = (int)floor((x - c->lo[0]) / c->cell), *iy = (int)floor((y - c->lo[1]) / c->cell);
  *ix = *ix < 0 ? 0 : (*ix >= c->nx ? c->nx - 1 : *ix);
  *iy = *iy < 0 ? 0 : (*iy >= c->ny ? c->ny - 1 : *iy);
  return *iy * c->nx + *ix;
}

/* Every placed grain whose surface may come within `reach` of a grain of radius r at x. */
static int gather(const columns *c, const js_particles *p, const double x[3], double r, double reach,
                  double r_max, int *cand, int cap) {
  int ix, iy, n = 0;
  column_of(c, x[0], x[1], &ix, &iy);
  double range = r + r_max + reach;
  int span = (int)ceil(range / c->cell);
  for (int jy = iy - span; jy <= iy + span; jy++)
    for (int jx = ix - span; jx <= ix + span; jx++) {
      if (jx < 0 || jy < 0 || jx >= c->nx || jy >= c->ny) continue;
      for (int j = c->head[jy * c->nx + jx]; j >= 0; j = c->next[j]) {
        double dx = x[0] - p->x[j][0], dy = x[1] - p->x[j][1], dz = x[2] - p->x[j][2];
        double lim = r + p->radius[j] + reach;
        if (dx * dx + dy * dy + dz * dz < lim * lim && n < cap) cand[n++] = j;
      }
    }
  return n;
}

/* Highest centre height at which a grain of radius r coming straight down at (x, y) first
 * touches a placed grain, or -inf. */
static double first_touch(const columns *c, const js_particles *p, double x, double y, double r,
                          double r_max) {
  int ix, iy;
  column_of(c, x, y, &ix, &iy);
  int span = (int)ceil((r + r_max) / c->cell);
  double top = -HUGE_VAL;
  for (int jy = iy - span; jy <= iy + span; jy++)
    for (int jx = ix - span; jx <= ix + span; jx++) {
      if (jx < 0 || jy < 0 || jx >= c->nx || jy >= c->ny) continue;
      for (int j = c->head[jy * c->nx + jx]; j >= 0; j = c->next[j]) {
        double dx = x - p->x[j][0], dy = y - p->x[j][1], s = r + p->radius[j];
        double h2 = s * s - dx * dx - dy * dy;
        if (h2 > 0) top = fmax(top, p->x[j][2] + sqrt(h2));
      }
    }
  return top;
}

/* One pass of pushing the grain at x out of every overlap; returns the largest overlap met. */
static double push_out(double x[3], double r, const js_particles *p, const int *cand, int n_cand,
                       const js_walls *walls) {
  double worst = 0.0;
  for (int k = 0; k < n_cand; k++) {
    const int j = cand[k];
    double d[3] = {x[0] - p->x[j][0], x[1] - p->x[j][1], x[2] - p->x[j][2]};
    double dist = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]), ov = r + p->radius[j] - dist;
    if (ov <= 0 || dist <= 0) continue;
    worst = fmax(worst, ov);
    for (int q = 0; q < 3; q++) x[q] += ov * d[q] / dist;
  }
  for (int k = 0; k < walls->n; k++) {
    double gap, n[3];
    if (!walls->w[k].active || !js_wall_gap(&walls->w[k], x, r, &gap, n) || gap >= 0) continue;
    worst = fmax(worst, -gap);
    for (int q = 0; q < 3; q++) x[q] -= gap * n[q];
  }
  return worst;
}

/* Brings a grain of radius r down from x to where it rests. */
static void descend(double x[3], double r, double r_max, const columns *c, const js_particles *p,
                    const js_walls *walls, int *cand, int cap) {
  const double reach = 4.0 * r; /* candidates are gathered anew when the grain moved half of it */
  double centre[3], history[STALL_WINDOW];
  memcpy(centre, x, sizeof centre);
  int n_cand = gather(c, p, x, r, reach, r_max, cand, cap);
  double step_down = STEP_START * r;
  for (int step = 0, since = 0; step < MAX_STEPS; step++, since++) {
    double before[3];
    memcpy(before, x, sizeof before);
    x[2] -= step_down;
    double left = HUGE_VAL; /* the overlap the last pass found */
    for (int pass = 0; pass < PUSH_PASSES && left > ACCEPT_OVERLAP * step_down; pass++)
      left = push_out(x, r, p, cand, n_cand, walls);
    bool stalled = left > ACCEPT_OVERLAP * step_down; /* a wedge the projections cannot leave: step back */
    if (stalled) memcpy(x, before, sizeof before);
    double moved2 = 0;
    for (int q = 0; q < 3; q++) moved2 += (x[q] - centre[q]) * (x[q] - centre[q]);
    if (moved2 > 0.25 * reach * reach) {
      memcpy(centre, x, sizeof centre);
      n_cand = gather(c, p, x, r, reach, r_max, cand, cap);
    }
    if (since >= STALL_WINDOW && history[step % STALL_WINDOW] - x[2] < STALL_DROP * STALL_WINDOW * step_down)
      stalled = true;
    if (stalled) {
      step_down *= 0.5, since = 0;
      if (step_down < STEP_END * r) break;
    }
    history[step % STALL_WINDOW] = x[2];
  }
  for (int pass = 0; pass < CLEAN_PASSES && push_out(x, r, p, cand, n_cand, walls) > CLEAN_OVERLAP * r;
       pass++) {
  }
}

js_status js_deposit_fill(const js_config *cfg, js_particles *p, gsl_rng *rng, js_error *err) {
  const bool tube = cfg->init.region == JS_REGION_TUBE;
  if (tube && !cfg->tube.bottom)
    return js_error_set(err, JS_ERR_INPUT,
                        "init.mode = deposit in the tube needs tube.bottom = on (a floor)");
  js_walls walls;
  js_walls_from_config(&walls, cfg);
  const double r_mean = 0.5 * cfg->grain.diameter, s = cfg->grain.radius_spread;
  const double r_max = r_mean * (1 + s);
  double lo[3], hi[3];
  js_walls_region(cfg, lo, hi);
  columns c = {.lo = {lo[0], lo[1]}, .cell = 2 * r_max};
  c.nx = (int)ceil((hi[0] - lo[0]) / c.cell), c.ny = (int)ceil((hi[1] - lo[1]) / c.cell);
  c.nx = c.nx < 1 ? 1 : c.nx, c.ny = c.ny < 1 ? 1 : c.ny;
  const int want = cfg->init.n_grains, cap = 4096;
  c.head = malloc(sizeof(int) * (size_t)c.nx * (size_t)c.ny);
  c.next = malloc(sizeof(int) * (size_t)want);
  int *cand = malloc(sizeof(int) * cap);
  js_status st = JS_OK;
  if (!c.head || !c.next || !cand)
    st = js_error_set(err, JS_ERR_NOMEM, "out of memory for the deposited fill");
  if (st == JS_OK)
    for (int k = 0; k < c.nx * c.ny; k++) c.head[k] = -1;
  while (st == JS_OK && p->n < want) {
    const double r = r_mean * (1 + s * (2 * gsl_rng_uniform(rng) - 1));
    double x[3];
    do { /* a random point of the region's cross-section, r from its sides */
      x[0] = lo[0] + r + (hi[0] - lo[0] - 2 * r) * gsl_rng_uniform(rng);
      x[1] = lo[1] + r + (hi[1] - lo[1] - 2 * r) * gsl_rng_uniform(rng);
    } while (tube &&
             x[0] * x[0] + x[1] * x[1] > (0.5 * cfg->tube.diameter - r) * (0.5 * cfg->tube.diameter - r));
    x[2] = fmax(lo[2] + r, first_touch(&c, p, x[0], x[1], r, r_max));
    descend(x, r, r_max, &c, p, &walls, cand, cap);
    if (x[2] + r > hi[2] || x[2] - r < lo[2] - r) {
      st = js_error_set(err, JS_ERR_INPUT, "init: %d deposited grains do not fit in the %s (placed %d)", want,
                        tube ? "tube" : "box", p->n);
      break;
    }
    int ix, iy, col = column_of(&c, x[0], x[1], &ix, &iy);
    c.next[p->n] = c.head[col];
    c.head[col] = p->n;
    js_particles_add(p, x, r, cfg->grain.density);
  }
  free(c.head), free(c.next), free(cand);
  return st;
}
