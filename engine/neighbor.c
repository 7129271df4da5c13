#include "neighbor.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

js_status js_neighbors_alloc(js_neighbors *nb, int n_grains, bool with_history, js_error *err) {
  memset(nb, 0, sizeof *nb);
  nb->n_grains = n_grains;
  size_t ni = (size_t)(n_grains + 1) * sizeof(int);
  nb->row_start = js_alloc(ni);
  nb->col_start = js_alloc(ni);
  nb->old_row_start = js_alloc(ni);
  nb->cell_of = js_alloc(ni);
  nb->order = js_alloc(ni);
  nb->scratch = js_alloc((size_t)(n_grains + 1) * sizeof(js_pair_history));
  nb->with_history = with_history;
  if (!nb->row_start || !nb->col_start || !nb->old_row_start || !nb->cell_of || !nb->order || !nb->scratch) {
    js_neighbors_free(nb);
    return js_error_set(err, JS_ERR_NOMEM, "out of memory for the neighbour list");
  }
  return JS_OK;
}

void js_neighbors_free(js_neighbors *nb) {
  free(nb->row_start);
  free(nb->partner);
  free(nb->col_start);
  free(nb->col_pair);
  free(nb->hist);
  free(nb->touch);
  free(nb->force);
  free(nb->torque_i);
  free(nb->torque_j);
  free(nb->old_row_start);
  free(nb->old_partner);
  free(nb->old_hist);
  free(nb->cell_start);
  free(nb->cell_of);
  free(nb->order);
  free(nb->scratch);
  memset(nb, 0, sizeof *nb);
}

/* Grows the pair arrays to hold at least need pairs (keeps old_* arrays the same size). */
static js_status reserve_pairs(js_neighbors *nb, int need, js_error *err) {
  if (need <= nb->cap_pairs && nb->partner) return JS_OK; /* a list of no pairs still gets its arrays */
  int cap = need + need / 4 + 64;
  bool with = nb->with_history;
  size_t v3 = (size_t)cap * sizeof(js_vec3), iz = (size_t)cap * sizeof(int);
  size_t hz = (size_t)cap * sizeof(js_pair_history);
  int *partner = js_alloc(iz), *col_pair = js_alloc(iz), *old_partner = js_alloc(iz);
  js_vec3 *force = js_alloc(v3), *ti = js_alloc(v3), *tj = js_alloc(v3);
  js_pair_history *sh = with ? js_alloc(hz) : NULL, *old_sh = with ? js_alloc(hz) : NULL;
  unsigned char *touch = js_alloc((size_t)cap);
  if (!partner || !col_pair || !old_partner || !force || !ti || !tj || !touch || (with && (!sh || !old_sh))) {
    free(partner), free(col_pair), free(old_partner), free(force), free(ti), free(tj), free(touch);
    free(sh), free(old_sh);
    return js_error_set(err, JS_ERR_NOMEM, "out of memory for %d neighbour pairs", cap);
  }
  /* the old list must survive: it is copied into the new old_* arrays */
  if (nb->cap_pairs > 0) {
    memcpy(old_partner, nb->old_partner, (size_t)nb->cap_pairs * sizeof(int));
    if (with) memcpy(old_sh, nb->old_hist, (size_t)nb->cap_pairs * sizeof(js_pair_history));
  }
  free(nb->partner), free(nb->col_pair), free(nb->old_partner);
  free(nb->force), free(nb->torque_i), free(nb->torque_j), free(nb->touch);
  free(nb->hist);
  free(nb->old_hist);
  nb->partner = partner, nb->col_pair = col_pair, nb->old_partner = old_partner;
  nb->force = force, nb->torque_i = ti, nb->torque_j = tj, nb->touch = touch;
  nb->hist = sh;
  nb->old_hist = old_sh;
  nb->cap_pairs = cap;
  return JS_OK;
}

/* Lays the grid over the bounding box of pos; cells at least cell_min wide, and no more
 * than about 4 cells a grain (a dilute spray then gets coarser cells, never a huge grid). */
static js_status setup_grid(js_neighbors *nb, const js_vec3 *pos, int n, double cell_min, js_error *err) {
  double lo[3] = {HUGE_VAL, HUGE_VAL, HUGE_VAL}, hi[3] = {-HUGE_VAL, -HUGE_VAL, -HUGE_VAL};
  for (int i = 0; i < n; i++)
    for (int d = 0; d < 3; d++) {
      if (pos[i][d] < lo[d]) lo[d] = pos[i][d];
      if (pos[i][d] > hi[d]) hi[d] = pos[i][d];
    }
  if (n == 0) lo[0] = lo[1] = lo[2] = hi[0] = hi[1] = hi[2] = 0;
  for (int d = 0; d < 3; d++)
    if (!isfinite(lo[d]) || !isfinite(hi[d]))
      return js_error_set(err, JS_ERR_NUMERIC, "grain position is not finite at list build");
  double size = cell_min;
  double max_cells = 4.0 * n + 1000.0;
  for (;;) {
    double cells = 1;
    for (int d = 0; d < 3; d++) cells *= floor((hi[d] - lo[d]) / size) + 1;
    if (cells <= max_cells) break;
    size *= cbrt(cells / max_cells) * 1.01;
  }
  long total = 1;
  for (int d = 0; d < 3; d++) {
    nb->lo[d] = lo[d];
    nb->dims[d] = (int)floor((hi[d] - lo[d]) / size) + 1;
    total *= nb->dims[d];
  }
  nb->cell_size = size;
  if (total + 1 > nb->n_cells_cap) {
    free(nb->cell_start);
    nb->cell_start = js_alloc((size_t)(total + 1) * sizeof(int));
    if (!nb->cell_start) return js_error_set(err, JS_ERR_NOMEM, "out of memory for the grid");
    nb->n_cells_cap = total + 1;
  }
  return JS_OK;
}

static inline int cell_coord(const js_neighbors *nb, double x, int d) {
  int c = (int)((x - nb->lo[d]) / nb->cell_size);
  return c < 0 ? 0 : (c >= nb->dims[d] ? nb->dims[d] - 1 : c);
}

static inline int cell_index(const js_neighbors *nb, const double *x) {
  return (cell_coord(nb, x[2], 2) * nb->dims[1] + cell_coord(nb, x[1], 1)) * nb->dims[0] +
         cell_coord(nb, x[0], 0);
}

/* Counting sort of grains by cell: cell_start and order (grains of each cell, ascending). */
static void bin_grains(js_neighbors *nb, const js_vec3 *pos, int n) {
  long n_cells = (long)nb->dims[0] * nb->dims[1] * nb->dims[2];
  memset(nb->cell_start, 0, (size_t)(n_cells + 1) * sizeof(int));
  for (int i = 0; i < n; i++) {
    nb->cell_of[i] = cell_index(nb, pos[i]);
    nb->cell_start[nb->cell_of[i] + 1]++;
  }
  for (long c = 0; c < n_cells; c++) nb->cell_start[c + 1] += nb->cell_start[c];
  for (int i = 0; i < n; i++) nb->order[nb->cell_start[nb->cell_of[i]]++] = i;
  /* cell_start was advanced to the ends: shift back */
  for (long c = n_cells; c > 0; c--) nb->cell_start[c] = nb->cell_start[c - 1];
  nb->cell_start[0] = 0;
}

/* Visits, for grain i, every j > i of the 27 surrounding cells within cutoff; count-only
 * when out is NULL. Returns the number found. Order: cells by (z, y, x), grains ascending. */
static int scan_row(const js_neighbors *nb, const js_vec3 *pos, const double *radius, int i, double skin,
                    int *out) {
  const double *xi = pos[i];
  int cx = cell_coord(nb, xi[0], 0), cy = cell_coord(nb, xi[1], 1), cz = cell_coord(nb, xi[2], 2);
  int found = 0;
  for (int z = cz - 1; z <= cz + 1; z++) {
    if (z < 0 || z >= nb->dims[2]) continue;
    for (int y = cy - 1; y <= cy + 1; y++) {
      if (y < 0 || y >= nb->dims[1]) continue;
      for (int x = cx - 1; x <= cx + 1; x++) {
        if (x < 0 || x >= nb->dims[0]) continue;
        int c = (z * nb->dims[1] + y) * nb->dims[0] + x;
        for (int k = nb->cell_start[c]; k < nb->cell_start[c + 1]; k++) {
          int j = nb->order[k];
          if (j <= i) continue;
          double dx = xi[0] - pos[j][0], dy = xi[1] - pos[j][1], dz = xi[2] - pos[j][2];
          double cut = radius[i] + radius[j] + skin;
          if (dx * dx + dy * dy + dz * dz < cut * cut) {
            if (out) out[found] = j;
            found++;
          }
        }
      }
    }
  }
  return found;
}

static js_status build_list(js_neighbors *nb, const js_vec3 *pos, const double *radius, int n, double skin,
                            double r_max, js_error *err) {
  js_status st = setup_grid(nb, pos, n, 2 * r_max + skin, err);
  if (st != JS_OK) return st;
  bin_grains(nb, pos, n);
  nb->row_start[0] = 0;
#pragma omp parallel for schedule(dynamic, 256) if (n > JS_OMP_MIN)
  for (int i = 0; i < n; i++) nb->row_start[i + 1] = scan_row(nb, pos, radius, i, skin, NULL);
  for (int i = 0; i < n; i++) nb->row_start[i + 1] += nb->row_start[i];
  st = reserve_pairs(nb, nb->row_start[n], err);
  if (st != JS_OK) return st;
#pragma omp parallel for schedule(dynamic, 256) if (n > JS_OMP_MIN)
  for (int i = 0; i < n; i++) scan_row(nb, pos, radius, i, skin, nb->partner + nb->row_start[i]);
  nb->n_pairs = nb->row_start[n];
  /* transposed index: for each grain, the pairs where it is the partner, ascending */
  memset(nb->col_start, 0, (size_t)(n + 1) * sizeof(int));
  for (int k = 0; k < nb->n_pairs; k++) nb->col_start[nb->partner[k] + 1]++;
  for (int i = 0; i < n; i++) nb->col_start[i + 1] += nb->col_start[i];
  int *fill = nb->order; /* reuse: the grid is not needed any more */
  memcpy(fill, nb->col_start, (size_t)n * sizeof(int));
  for (int i = 0; i < n; i++)
    for (int k = nb->row_start[i]; k < nb->row_start[i + 1]; k++) {
      JS_ASSERT(nb->partner[k] > i && nb->partner[k] < n); /* each pair once, (lower, higher) */
      nb->col_pair[fill[nb->partner[k]]++] = k;
    }
  nb->rebuilds++;
  return JS_OK;
}

/* Index of (lo, hi) in the old list, or -1. */
static int find_old(const js_neighbors *nb, int lo, int hi) {
  for (int k = nb->old_row_start[lo]; k < nb->old_row_start[lo + 1]; k++)
    if (nb->old_partner[k] == hi) return k;
  return -1;
}

int js_neighbors_find(const js_neighbors *nb, int i, int j, bool *flipped) {
  int lo = i < j ? i : j, hi = i < j ? j : i;
  *flipped = i > j;
  for (int k = nb->row_start[lo]; k < nb->row_start[lo + 1]; k++)
    if (nb->partner[k] == hi) return k;
  return -1;
}

/* Keeps the current list as the old one (for the history transfer). */
static void save_old(js_neighbors *nb) {
  int n = nb->n_grains;
  memcpy(nb->old_row_start, nb->row_start, (size_t)(n + 1) * sizeof(int));
  if (nb->n_pairs > 0) {
    memcpy(nb->old_partner, nb->partner, (size_t)nb->n_pairs * sizeof(int));
    if (nb->with_history) memcpy(nb->old_hist, nb->hist, (size_t)nb->n_pairs * sizeof(js_pair_history));
  }
}

js_status js_neighbors_build(js_neighbors *nb, js_particles *p, double skin, double r_max,
                             const js_reorder *reorder, js_error *err) {
  int n = p->n;
  int *old_of_new = reorder->old_of_new;
  bool had_list = nb->rebuilds > 0;
  if (had_list) save_old(nb);
  for (int i = 0; i < n; i++) old_of_new[i] = i;
  if (reorder->sort) {
    js_status st = setup_grid(nb, p->x, n, 2 * r_max + skin, err);
    if (st != JS_OK) return st;
    bin_grains(nb, p->x, n);
    memcpy(old_of_new, nb->order, (size_t)n * sizeof(int));
    js_particles_permute(p, old_of_new, nb->scratch);
    for (int e = 0; e < reorder->n_extra; e++)
      js_permute(reorder->extra[e], reorder->extra_size[e], n, old_of_new, nb->scratch);
  }
  memcpy(p->x_ref, p->x, (size_t)n * sizeof(js_vec3));
  js_status st = build_list(nb, p->x, p->radius, n, skin, r_max, err);
  if (st != JS_OK) return st;
  if (!nb->with_history) return JS_OK;
    /* carry each history over to the same two grains in the new list */
#pragma omp parallel for schedule(dynamic, 256) if (n > JS_OMP_MIN)
  for (int i = 0; i < n; i++) {
    for (int k = nb->row_start[i]; k < nb->row_start[i + 1]; k++) {
      memset(&nb->hist[k], 0, sizeof nb->hist[k]);
      if (!had_list) continue;
      int oi = old_of_new[i], oj = old_of_new[nb->partner[k]];
      int lo = oi < oj ? oi : oj, hi = oi < oj ? oj : oi;
      int ko = find_old(nb, lo, hi);
      if (ko < 0 || (nb->apart_springs_until_rebuild && js_pair_overlap(p, i, nb->partner[k]) <= 0.0))
        continue;
      nb->hist[k] = nb->old_hist[ko];
      if (oi > oj) /* the pair is held the other way round now: shear of i against j flips */
        for (int d = 0; d < 3; d++) nb->hist[k].shear[d] = -nb->old_hist[ko].shear[d];
    }
  }
  return JS_OK;
}

js_status js_neighbors_build_from_ref(js_neighbors *nb, js_particles *p, double skin, double r_max,
                                      js_error *err) {
  js_status st = build_list(nb, p->x_ref, p->radius, p->n, skin, r_max, err);
  if (st == JS_OK && nb->with_history && nb->n_pairs > 0)
    memset(nb->hist, 0, (size_t)nb->n_pairs * sizeof(js_pair_history));
  return st;
}

js_status js_neighbors_validate(const js_neighbors *nb, const js_particles *p, double skin, js_error *err) {
  const int n = p->n;
  if (nb->row_start[0] != 0 || nb->row_start[n] != nb->n_pairs)
    return js_error_set(err, JS_ERR_NUMERIC, "neighbour list: rows cover %d..%d of %d pairs",
                        nb->row_start[0], nb->row_start[n], nb->n_pairs);
  long want = 0;
  for (int i = 0; i < n; i++) {
    for (int j = i + 1; j < n; j++) {
      double dx = p->x_ref[i][0] - p->x_ref[j][0], dy = p->x_ref[i][1] - p->x_ref[j][1];
      double dz = p->x_ref[i][2] - p->x_ref[j][2], cut = p->radius[i] + p->radius[j] + skin;
      bool near = dx * dx + dy * dy + dz * dz < cut * cut;
      int listed = 0;
      for (int k = nb->row_start[i]; k < nb->row_start[i + 1]; k++) listed += nb->partner[k] == j;
      if (listed != (near ? 1 : 0))
        return js_error_set(err, JS_ERR_NUMERIC,
                            "neighbour list: pair (%d, %d) %s the cutoff is listed %d times", i, j,
                            near ? "within" : "beyond", listed);
      want += near;
    }
    for (int k = nb->row_start[i]; k < nb->row_start[i + 1]; k++)
      if (nb->partner[k] <= i || nb->partner[k] >= n)
        return js_error_set(err, JS_ERR_NUMERIC, "neighbour list: grain %d lists partner %d", i,
                            nb->partner[k]);
  }
  if (want != nb->n_pairs)
    return js_error_set(err, JS_ERR_NUMERIC, "neighbour list: %d pairs, the search finds %ld", nb->n_pairs,
                        want);
  for (int j = 0; j < n; j++)
    for (int c = nb->col_start[j]; c < nb->col_start[j + 1]; c++) {
      int k = nb->col_pair[c];
      if (k < 0 || k >= nb->n_pairs || nb->partner[k] != j)
        return js_error_set(err, JS_ERR_NUMERIC,
                            "neighbour list: the transposed index of grain %d holds pair %d", j, k);
    }
  if (nb->col_start[n] != nb->n_pairs)
    return js_error_set(err, JS_ERR_NUMERIC, "neighbour list: the transposed index holds %d of %d pairs",
                        nb->col_start[n], nb->n_pairs);
  return JS_OK;
}
