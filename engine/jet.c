#include "jet.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

typedef struct {
  double lo[3], size;
  int dims[3];
  int *start, *order; /* cells: points of cell c are order[start[c] .. start[c+1]) */
} point_grid;

static int coord(const point_grid *g, double v, int d) {
  int c = (int)((v - g->lo[d]) / g->size);
  return c < 0 ? 0 : (c >= g->dims[d] ? g->dims[d] - 1 : c);
}

/* Cells at least eps wide and no more than about 4 a point (a sparse spray gets larger
 * cells; the distance test keeps the result exact). */
static int grid_build(point_grid *g, const js_vec3 *x, int n, double eps) {
  double hi[3] = {-HUGE_VAL, -HUGE_VAL, -HUGE_VAL};
  for (int d = 0; d < 3; d++) g->lo[d] = HUGE_VAL;
  for (int i = 0; i < n; i++)
    for (int d = 0; d < 3; d++) g->lo[d] = fmin(g->lo[d], x[i][d]), hi[d] = fmax(hi[d], x[i][d]);
  g->size = eps;
  for (;;) {
    double cells = 1;
    for (int d = 0; d < 3; d++) cells *= floor((hi[d] - g->lo[d]) / g->size) + 1;
    if (cells <= 4.0 * n + 1000) break;
    g->size *= cbrt(cells / (4.0 * n + 1000)) * 1.01;
  }
  long total = 1;
  for (int d = 0; d < 3; d++) total *= g->dims[d] = (int)floor((hi[d] - g->lo[d]) / g->size) + 1;
  g->start = calloc((size_t)total + 1, sizeof(int));
  g->order = malloc((size_t)n * sizeof(int));
  int *cell = malloc((size_t)n * sizeof(int));
  if (!g->start || !g->order || !cell) {
    free(cell);
    return -1;
  }
  for (int i = 0; i < n; i++) {
    cell[i] = (coord(g, x[i][2], 2) * g->dims[1] + coord(g, x[i][1], 1)) * g->dims[0] + coord(g, x[i][0], 0);
    g->start[cell[i] + 1]++;
  }
  for (long c = 0; c < total; c++) g->start[c + 1] += g->start[c];
  for (int i = 0; i < n; i++) g->order[g->start[cell[i]]++] = i;
  for (long c = total; c > 0; c--) g->start[c] = g->start[c - 1];
  g->start[0] = 0;
  free(cell);
  return 0;
}

/* Runs body for every point j within eps of point i (i itself included). */
#define FOR_NEIGHBOURS(g, x, i, eps2, j, body)                                                               \
  do {                                                                                                       \
    int cx_ = coord(g, x[i][0], 0), cy_ = coord(g, x[i][1], 1), cz_ = coord(g, x[i][2], 2);                  \
    for (int z_ = cz_ - 1; z_ <= cz_ + 1; z_++)                                                              \
      for (int y_ = cy_ - 1; y_ <= cy_ + 1; y_++)                                                            \
        for (int x_ = cx_ - 1; x_ <= cx_ + 1; x_++) {                                                        \
          if (x_ < 0 || y_ < 0 || z_ < 0 || x_ >= (g)->dims[0] || y_ >= (g)->dims[1] || z_ >= (g)->dims[2])  \
            continue;                                                                                        \
          int c_ = (z_ * (g)->dims[1] + y_) * (g)->dims[0] + x_;                                             \
          for (int k_ = (g)->start[c_]; k_ < (g)->start[c_ + 1]; k_++) {                                     \
            int j = (g)->order[k_];                                                                          \
            double dx_ = x[i][0] - x[j][0], dy_ = x[i][1] - x[j][1], dz_ = x[i][2] - x[j][2];                \
            if (dx_ * dx_ + dy_ * dy_ + dz_ * dz_ <= (eps2)) body;                                           \
          }                                                                                                  \
        }                                                                                                    \
  } while (0)

int js_dbscan(const js_vec3 *x, int n, double eps, int min_pts, int *labels, js_error *err) {
  if (n == 0) return 0;
  point_grid g = {0};
  unsigned char *core = malloc((size_t)n);
  int *stack = malloc((size_t)n * sizeof(int));
  if (!core || !stack || grid_build(&g, x, n, eps) != 0) {
    free(core), free(stack), free(g.start), free(g.order);
    js_error_set(err, JS_ERR_NOMEM, "out of memory for DBSCAN of %d points", n);
    return -1;
  }
  const double eps2 = eps * eps;
  for (int i = 0; i < n; i++) {
    int count = 0;
    FOR_NEIGHBOURS(&g, x, i, eps2, j, {
      (void)j;
      count++;
    });
    core[i] = count >= min_pts;
    labels[i] = -1;
  }
  int clusters = 0;
  for (int seed = 0; seed < n; seed++) {
    if (labels[seed] != -1 || !core[seed]) continue;
    int top = 0;
    labels[seed] = clusters;
    stack[top++] = seed;
    while (top > 0) {
      int p = stack[--top];
      FOR_NEIGHBOURS(&g, x, p, eps2, q, {
        if (labels[q] == -1) {
          labels[q] = clusters;
          if (core[q]) stack[top++] = q; /* each point is pushed once: when it is labelled */
        }
      });
    }
    clusters++;
  }
  free(core), free(stack), free(g.start), free(g.order);
  return clusters;
}

static int compare_doubles(const void *a, const void *b) {
  const double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

/* The focus of the jet cluster (label jet among the m points looked at, of the grains idx[k]):
 * scratch holds m doubles. */
static js_jet_focus focus_of(const js_particles *p, const int *idx, const int *labels, int m, int jet,
                             double z_ref, double tip_z, double *scratch) {
  js_jet_focus f = {NAN, NAN, 0};
  double half = z_ref + 0.5 * (tip_z - z_ref), diameter = 0, angle2 = 0;
  int n = 0, upper = 0, moving = 0;
  for (int k = 0; k < m; k++) {
    const int i = idx[k];
    if (labels[k] != jet || !(p->x[i][2] > z_ref)) continue;
    n++, diameter += 2.0 * p->radius[i];
    const double vr = hypot(p->v[i][0], p->v[i][1]), vz = p->v[i][2];
    if (vr > 0 || vz != 0) angle2 += pow(atan2(vr, vz), 2), moving++;
    if (p->x[i][2] >= half) scratch[upper++] = hypot(p->x[i][0], p->x[i][1]);
  }
  if (n == 0) return f;
  diameter /= n;
  for (int k = 0; k < m; k++)
    if (labels[k] == jet && p->x[idx[k]][2] > z_ref && p->x[idx[k]][2] >= tip_z - 2.0 * diameter)
      f.tip_grains++;
  if (moving > 0) f.spread = sqrt(angle2 / moving) * 180.0 / acos(-1.0);
  if (upper > 0) {
    qsort(scratch, (size_t)upper, sizeof *scratch, compare_doubles);
    f.width = scratch[(int)ceil(0.8 * upper) - 1]; /* the smallest radius holding 80 % of them */
  }
  return f;
}

js_status js_jet_find_tip(const js_particles *p, double z_ref, double eps, int min_pts, double axis_radius,
                          js_jet_tip *tip, js_error *err) {
  memset(tip, 0, sizeof *tip);
  tip->tip_z = z_ref;
  tip->focus = (js_jet_focus){NAN, NAN, 0};
  int m = 0;
  js_vec3 *pts = malloc((size_t)(p->n + 1) * sizeof(js_vec3));
  int *labels = malloc((size_t)(p->n + 1) * sizeof(int)), *idx = malloc((size_t)(p->n + 1) * sizeof(int));
  double *scratch = malloc((size_t)(p->n + 1) * sizeof(double));
  if (!pts || !labels || !idx || !scratch) {
    free(pts), free(labels), free(idx), free(scratch);
    return js_error_set(err, JS_ERR_NOMEM, "out of memory for the jet tip");
  }
  for (int i = 0; i < p->n; i++)
    if (p->x[i][2] > z_ref - 3 * eps) idx[m] = i, memcpy(pts[m++], p->x[i], sizeof(js_vec3));
  int clusters = js_dbscan(pts, m, eps, min_pts, labels, err);
  js_status st = clusters < 0 ? JS_ERR_NOMEM : JS_OK;
  int *on_axis = st == JS_OK ? calloc((size_t)clusters + 1, sizeof(int)) : NULL;
  if (st == JS_OK && !on_axis) st = js_error_set(err, JS_ERR_NOMEM, "out of memory for the jet tip");
  if (st == JS_OK) {
    tip->clusters = clusters;
    double r2 = axis_radius * axis_radius;
    for (int k = 0; k < m; k++) {
      if (labels[k] < 0) {
        tip->noise++;
        continue;
      }
      if (pts[k][2] > z_ref && pts[k][0] * pts[k][0] + pts[k][1] * pts[k][1] <= r2) on_axis[labels[k]]++;
    }
    int jet = -1;
    for (int c = 0; c < clusters; c++)
      if (on_axis[c] > 0 && (jet < 0 || on_axis[c] > on_axis[jet])) jet = c;
    if (jet >= 0) {
      tip->jet_grains = on_axis[jet];
      for (int k = 0; k < m; k++)
        if (labels[k] == jet && pts[k][0] * pts[k][0] + pts[k][1] * pts[k][1] <= r2)
          tip->tip_z = fmax(tip->tip_z, pts[k][2]);
      tip->focus = focus_of(p, idx, labels, m, jet, z_ref, tip->tip_z, scratch);
    }
  }
  free(pts), free(labels), free(on_axis), free(idx), free(scratch);
  return st;
}

js_status js_jet_reference(const js_particles *p, double diameter, double eps, int min_pts,
                           double axis_radius, double *z_ref, js_error *err) {
  double top = -HUGE_VAL, r2 = 2.25 * diameter * diameter;
  for (int i = 0; i < p->n; i++)
    if (p->x[i][0] * p->x[i][0] + p->x[i][1] * p->x[i][1] <= r2) top = fmax(top, p->x[i][2]);
  js_jet_tip tip;
  js_status st = js_jet_find_tip(p, top, eps, min_pts, axis_radius, &tip, err);
  if (st == JS_OK) *z_ref = tip.tip_z;
  return st;
}

void js_jet_early_init(js_jet_early *e) { e->v_max = e->t_max = e->t_clear = NAN; }

void js_jet_early_add(js_jet_early *e, const js_jet_rule *rule, double t, double L, int grains) {
  /* the window bound with a relative margin: samples fall on multiples of dt */
  if (!(t > 0) || t > rule->window * (1 + 1e-9) || L < rule->clear_height || grains < rule->min_grains)
    return;
  if (!js_jet_formed(e)) e->t_clear = t;
  double v = L / t;
  if (!(v <= e->v_max)) e->v_max = v, e->t_max = t; /* also the first: v_max is NaN */
}
