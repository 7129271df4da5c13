#include "walls.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "contact.h"

static js_wall *add_wall(js_walls *walls, js_wall_kind kind, const char *name) {
  js_wall *w = &walls->w[walls->n++];
  memset(w, 0, sizeof *w);
  w->kind = kind;
  snprintf(w->name, sizeof w->name, "%s", name);
  w->t_off = HUGE_VAL;
  w->active = true;
  return w;
}

static void add_plane(js_walls *walls, const char *name, const double point[3], const double normal[3],
                      const double velocity[3], double t_off) {
  js_wall *w = add_wall(walls, JS_WALL_PLANE, name);
  double len = sqrt(js_dot(normal, normal));
  for (int d = 0; d < 3; d++) {
    w->origin[d] = point[d];
    w->normal[d] = normal[d] / len;
    w->velocity[d] = velocity ? velocity[d] : 0.0;
  }
  w->t_off = t_off;
}

void js_walls_from_config(js_walls *walls, const js_config *cfg) {
  memset(walls, 0, sizeof *walls);
  if (cfg->box.enabled) {
    static const char *names[3][2] = {{"box_xlo", "box_xhi"}, {"box_ylo", "box_yhi"}, {"box_zlo", "box_zhi"}};
    for (int d = 0; d < 3; d++)
      for (int side = 0; side < 2; side++) {
        double p[3] = {0, 0, 0}, n[3] = {0, 0, 0};
        p[d] = side ? cfg->box.hi[d] : cfg->box.lo[d];
        n[d] = side ? -1.0 : 1.0;
        add_plane(walls, names[d][side], p, n, NULL, HUGE_VAL);
      }
  }
  if (cfg->plane.enabled)
    add_plane(walls, "plane", cfg->plane.point, cfg->plane.normal, cfg->plane.velocity, cfg->plane.t_off);
  if (cfg->tube.enabled) {
    js_wall *w = add_wall(walls, JS_WALL_CYLINDER, "tube");
    w->origin[2] = cfg->tube.bottom_z;
    w->radius = 0.5 * cfg->tube.diameter;
    w->length = cfg->tube.length;
    w->velocity[2] = cfg->tube.velocity_z;
    w->t_off = cfg->tube.t_off;
    if (cfg->tube.bottom) {
      double p[3] = {0, 0, cfg->tube.bottom_z}, n[3] = {0, 0, 1}, v[3] = {0, 0, cfg->tube.velocity_z};
      add_plane(walls, "tube_bottom", p, n, v, cfg->tube.t_off);
    }
  }
  if (cfg->ball.enabled) {
    js_wall *w = add_wall(walls, JS_WALL_SPHERE, "ball");
    w->law = JS_LAW_BALL;
    w->origin[2] = cfg->ball.center_z;
    w->radius = cfg->ball.radius;
    w->velocity[2] = cfg->ball.velocity_z;
    w->t_off = cfg->ball.t_off;
  }
  for (int i = 0; i < walls->n; i++) walls->w[i].active = walls->w[i].t_off > 0.0;
  /* the process brings the ball in at the press (process.c): before that it is not there, so
   * neither the fill nor the first forces may meet it where ball.center_z puts it */
  if (cfg->ball.enabled && cfg->process.enabled) walls->w[walls->n - 1].active = false;
}

bool js_walls_need_history(const js_derived *d, const js_config *cfg) {
  return d->grain_wall.mu_s > 0.0 || (cfg->ball.enabled && d->grain_ball.mu_s > 0.0) ||
         cfg->numerics.impact_correction;
}

js_status js_walls_alloc(js_walls *walls, int n_grains, bool with_history, js_error *err) {
  for (int i = 0; i < walls->n; i++) {
    js_wall *w = &walls->w[i];
    const size_t n = (size_t)(n_grains > 0 ? n_grains : 1);
    w->cand = js_alloc(n * sizeof(int));
    w->cap_cand = n_grains;
    w->hist = with_history ? js_alloc(n * sizeof(js_pair_history)) : NULL;
    w->part = js_alloc(n * sizeof *w->part);
    w->acts = js_alloc(n);
    if (!w->cand || (with_history && !w->hist) || !w->part || !w->acts) {
      js_walls_free(walls);
      return js_error_set(err, JS_ERR_NOMEM, "out of memory for wall '%s'", w->name);
    }
  }
  return JS_OK;
}

void js_walls_free(js_walls *walls) {
  for (int i = 0; i < walls->n; i++) {
    free(walls->w[i].cand);
    free(walls->w[i].hist);
    free(walls->w[i].part);
    free(walls->w[i].acts);
    walls->w[i].cand = NULL;
    walls->w[i].hist = NULL;
    walls->w[i].part = NULL;
    walls->w[i].acts = NULL;
  }
}

void js_walls_region(const js_config *cfg, double lo[3], double hi[3]) {
  if (cfg->init.region == JS_REGION_TUBE) {
    const double rc = 0.5 * cfg->tube.diameter;
    lo[0] = lo[1] = -rc, hi[0] = hi[1] = rc;
    lo[2] = cfg->tube.bottom_z, hi[2] = cfg->tube.bottom_z + cfg->tube.length;
  } else {
    memcpy(lo, cfg->box.lo, 3 * sizeof(double)), memcpy(hi, cfg->box.hi, 3 * sizeof(double));
  }
}

bool js_walls_sphere_is_clear(const js_walls *walls, const double x[3], double r, double shift) {
  for (int k = 0; k < walls->n; k++) {
    const js_wall *w = &walls->w[k];
    double gap, n[3], reach = w->kind == JS_WALL_SPHERE ? shift * sqrt(3.0) : shift;
    if (w->active && js_wall_gap(w, x, r, &gap, n) && gap < reach * (1 - 1e-12)) return false;
  }
  return true;
}

bool js_wall_gap(const js_wall *w, const double x[3], double radius, double *gap, double n[3]) {
  switch (w->kind) {
  case JS_WALL_PLANE: {
    double d = (x[0] - w->origin[0]) * w->normal[0] + (x[1] - w->origin[1]) * w->normal[1] +
               (x[2] - w->origin[2]) * w->normal[2];
    if (d <= 0.0) return false; /* behind the plane: not a contact of this side */
    memcpy(n, w->normal, sizeof(double[3]));
    *gap = d - radius;
    return true;
  }
  case JS_WALL_CYLINDER: {
    double z = x[2] - w->origin[2];
    if (z < 0.0 || z > w->length) return false;
    double dx = x[0] - w->origin[0], dy = x[1] - w->origin[1];
    double rho = sqrt(dx * dx + dy * dy);
    if (rho <= 0.0) return false;
    n[0] = -dx / rho, n[1] = -dy / rho, n[2] = 0.0; /* inwards, to the grain centre */
    *gap = w->radius - rho - radius;
    return true;
  }
  case JS_WALL_SPHERE: {
    double dx = x[0] - w->origin[0], dy = x[1] - w->origin[1], dz = x[2] - w->origin[2];
    double r = sqrt(dx * dx + dy * dy + dz * dz);
    if (r <= 0.0) return false;
    n[0] = dx / r, n[1] = dy / r, n[2] = dz / r;
    *gap = r - w->radius - radius;
    return true;
  }
  }
  return false;
}

void js_walls_build(js_walls *walls, const js_vec3 *pos, const double *radius, int n, double skin,
                    bool restart) {
  for (int k = 0; k < walls->n; k++) {
    js_wall *w = &walls->w[k];
    w->n_cand = 0;
    if (!restart) w->moved[0] = w->moved[1] = w->moved[2] = 0.0;
    if (!w->active) continue;
    js_wall at_build = *w;
    for (int d = 0; d < 3; d++) at_build.origin[d] = w->origin[d] - w->moved[d];
    for (int i = 0; i < n; i++) {
      double gap, nrm[3];
      /* a grain just outside the cylinder's axial extent may enter it within the skin */
      double x[3] = {pos[i][0], pos[i][1], pos[i][2]};
      if (w->kind == JS_WALL_CYLINDER) {
        double z = x[2] - at_build.origin[2];
        if (z < 0.0 && z > -skin) x[2] = at_build.origin[2];
        if (z > w->length && z < w->length + skin) x[2] = at_build.origin[2] + w->length;
      }
      if (js_wall_gap(&at_build, x, radius[i], &gap, nrm) && gap < skin)
        w->cand[w->n_cand++] = i;
      else if (w->hist)
        memset(&w->hist[i], 0, sizeof w->hist[i]);
    }
  }
}

void js_walls_advance(js_walls *walls, double t, double dt) {
  for (int k = 0; k < walls->n; k++) {
    js_wall *w = &walls->w[k];
    if (!w->active) continue;
    for (int d = 0; d < 3; d++) {
      w->origin[d] += w->velocity[d] * dt;
      w->moved[d] += w->velocity[d] * dt;
    }
    if (t >= w->t_off) {
      w->active = false;
      w->n_cand = 0;
      w->force[0] = w->force[1] = w->force[2] = 0.0;
    }
  }
}

double js_walls_max_moved(const js_walls *walls) {
  double m = 0.0;
  for (int k = 0; k < walls->n; k++) {
    const js_wall *w = &walls->w[k];
    if (!w->active) continue;
    double d = sqrt(js_dot(w->moved, w->moved));
    if (d > m) m = d;
  }
  return m;
}

/* One wall's contacts of the candidates c_lo .. c_hi-1, with the effects fixed at compile time.
 * Grains of one wall's list are distinct, so the loop writes each grain once; each candidate's
 * part of the wall's total goes to w->part, summed in list order by js_walls_totals. */
static inline __attribute__((always_inline)) void wall_loop(const int tang, const int roll, const int coh,
                                                            const bool poly, js_wall *w, int wall_index,
                                                            js_particles *p, const js_contact_ctx *ctx,
                                                            int c_lo, int c_hi, js_wall_stats *stats) {
  const bool correct = ctx->correct;
  static const double zero[3] = {0, 0, 0};
  for (int c = c_lo; c < c_hi; c++) {
    int i = w->cand[c];
    double gap;
    js_contact_geom g;
    w->acts[c] = 0;
    bool near = js_wall_gap(w, p->x[i], p->radius[i], &gap, g.n);
    if (!near || gap >= 0.0) {
      if (w->hist) {
        js_pair_history *h = &w->hist[i];
        if (correct && near && h->delta_prev > 0.0) {
          /* the contact ended inside this step */
          double fc = js_separation_correction(h->delta_prev, -gap, h->fd_prev);
          for (int d = 0; d < 3; d++) {
            p->f[i][d] += fc * g.n[d];
            w->part[c][d] = -(fc * g.n[d]);
          }
          w->part[c][3] = 0.0;
          w->acts[c] = 1; /* a force without work: only the separation's impulse */
        }
        memset(h, 0, sizeof *h);
      }
      continue;
    }
    g.delta = -gap;
    g.ri = p->radius[i];
    g.rj = 0.0;
    g.r = g.ri - g.delta;
    for (int d = 0; d < 3; d++) g.vr[d] = p->vp[i][d] - w->velocity[d];
    g.wi = p->wp[i];
    g.wj = zero;
    js_contact_out out;
    /* a wall contact's R* is the grain's radius, its m* the grain's mass */
    js_contact_eval(tang, roll, coh, poly, ctx, g.ri, p->mass[i], &g, tang || correct ? &w->hist[i] : NULL,
                    &out);
    for (int d = 0; d < 3; d++) {
      p->f[i][d] += out.f[d];
      p->t[i][d] += out.ti[d];
      w->part[c][d] = -out.f[d];
    }
    w->part[c][3] = js_dot(out.f, w->velocity);
    w->acts[c] = 2;
    stats->n_contacts++;
    double ov = g.delta / g.ri;
    if (ov > stats->max_overlap) *stats = (js_wall_stats){stats->n_contacts, ov, wall_index, c, i};
  }
}

#define WALL_VARIANT(T, R, C, P)                                                                             \
  static void wall_##T##R##C##P(js_wall *w, int k, js_particles *p, const js_contact_ctx *ctx, int lo,       \
                                int hi, js_wall_stats *st) {                                                 \
    wall_loop(T, R, C, P, w, k, p, ctx, lo, hi, st);                                                         \
  }
#define WALL_VARIANTS_C(T, R, P) WALL_VARIANT(T, R, 0, P) WALL_VARIANT(T, R, 1, P) WALL_VARIANT(T, R, 2, P)
#define WALL_VARIANTS_R(T, P)    WALL_VARIANTS_C(T, 0, P) WALL_VARIANTS_C(T, 1, P)
WALL_VARIANTS_R(0, 0)
WALL_VARIANTS_R(1, 0)
WALL_VARIANTS_R(0, 1)
WALL_VARIANTS_R(1, 1)

typedef void (*wall_fn)(js_wall *, int, js_particles *, const js_contact_ctx *, int, int, js_wall_stats *);
/* indexed [poly][tang][roll][coh] */
static const wall_fn WALL_KERNELS[2][2][2][3] = {
    {{{wall_0000, wall_0010, wall_0020}, {wall_0100, wall_0110, wall_0120}},
     {{wall_1000, wall_1010, wall_1020}, {wall_1100, wall_1110, wall_1120}}},
    {{{wall_0001, wall_0011, wall_0021}, {wall_0101, wall_0111, wall_0121}},
     {{wall_1001, wall_1011, wall_1021}, {wall_1101, wall_1111, wall_1121}}},
};

/* The first candidate of w's list at or after grain index i (the list is in grain order). */
static int first_candidate(const js_wall *w, int i) {
  int lo = 0, hi = w->n_cand;
  while (lo < hi) {
    const int mid = lo + (hi - lo) / 2;
    if (w->cand[mid] < i)
      lo = mid + 1;
    else
      hi = mid;
  }
  return lo;
}

void js_walls_force_block(js_walls *walls, js_particles *p, const js_effects e[JS_N_WALL_LAWS],
                          const js_contact_ctx ctx[JS_N_WALL_LAWS], int lo, int hi, js_wall_stats *stats) {
  wall_fn fn[JS_N_WALL_LAWS];
  for (int l = 0; l < JS_N_WALL_LAWS; l++)
    fn[l] = WALL_KERNELS[e[l].poly][e[l].tangential][e[l].rolling][e[l].cohesion];
  for (int k = 0; k < walls->n; k++) {
    js_wall *w = &walls->w[k];
    if (!w->active) continue;
    fn[w->law](w, k, p, &ctx[w->law], first_candidate(w, lo), first_candidate(w, hi), stats);
  }
}

void js_walls_totals(js_walls *walls, const js_contact_ctx ctx[JS_N_WALL_LAWS]) {
  for (int k = 0; k < walls->n; k++) {
    js_wall *w = &walls->w[k];
    if (!w->active) continue;
    double fsum[3] = {0, 0, 0}, power = 0.0;
    for (int c = 0; c < w->n_cand; c++) {
      if (!w->acts[c]) continue;
      for (int d = 0; d < 3; d++) fsum[d] += w->part[c][d];
      if (w->acts[c] == 2) power += w->part[c][3];
    }
    for (int d = 0; d < 3; d++) w->force[d] = fsum[d];
    w->work += power * ctx[w->law].dt;
  }
}

void js_wall_stats_merge(js_contact_stats *stats, js_wall_stats *best, const js_wall_stats *block) {
  stats->n_contacts += block->n_contacts;
  if (block->wall >= 0 &&
      (best->wall < 0 || block->max_overlap > best->max_overlap ||
       (block->max_overlap == best->max_overlap &&
        (block->wall < best->wall || (block->wall == best->wall && block->cand < best->cand)))))
    best->max_overlap = block->max_overlap, best->wall = block->wall, best->cand = block->cand,
    best->grain = block->grain;
  if (best->wall >= 0 && best->max_overlap > stats->max_overlap)
    stats->max_overlap = best->max_overlap, stats->max_overlap_grain = best->grain;
}
