#include "kernel.h"

#include <omp.h>
#include <string.h>

#include "batch.h"
#include "contact.h"

/* Grain i's fields, loaded once for all the pairs of its row into a local struct, which no
 * store of a force can alias: the compiler need not reload them from the particle arrays
 * (cachegrind, 3,000 grains: 1.1 % fewer instructions in the pair loop). */
typedef struct {
  double x[3], v[3], w[3]; /* position; velocity and angular velocity the forces see (vp, wp) */
  double r, m;             /* radius, mass */
} grain_i;

static inline __attribute__((always_inline)) grain_i load_grain(const js_particles *p, int i) {
  grain_i g = {.r = p->radius[i], .m = p->mass[i]};
  for (int d = 0; d < 3; d++) g.x[d] = p->x[i][d], g.v[d] = p->vp[i][d], g.w[d] = p->wp[i][d];
  return g;
}

/* Pair (i, j) as a row sees it: d = x_i - x_j, its square length and the sum of the radii. */
typedef struct {
  double dx, dy, dz, r2, rsum;
} pair_distance;

static inline __attribute__((always_inline)) pair_distance distance_of(const js_particles *p,
                                                                       const grain_i *gi, int j) {
  const double dx = gi->x[0] - p->x[j][0], dy = gi->x[1] - p->x[j][1], dz = gi->x[2] - p->x[j][2];
  return (pair_distance){dx, dy, dz, dx * dx + dy * dy + dz * dz, gi->r + p->radius[j]};
}

/* Pair k, apart (r2 >= rsum^2, dx = x_i - x_j): returns true and its force on i when it acts this
 * step, the separation correction of a contact that ended inside the step (its torques are
 * zero). Pairs apart lose their history (with contact.apart_springs = until_rebuild, all but the
 * spring). */
static inline __attribute__((always_inline)) bool pair_apart(js_neighbors *nb, const js_contact_ctx *ctx,
                                                             int k, double dx, double dy, double dz,
                                                             double r2, double rsum, double f[3]) {
  if (!nb->with_history) return false;
  js_pair_history *h = &nb->hist[k];
  const bool keep_spring = nb->apart_springs_until_rebuild;
  if (h->delta_prev == 0.0 &&
      (keep_spring || (h->shear[0] == 0.0 && h->shear[1] == 0.0 && h->shear[2] == 0.0)))
    return false; /* apart now and at the last step: nothing to write */
  bool acts = false;
  if (ctx->correct && h->delta_prev > 0.0) { /* the contact ended inside this step */
    const double r = sqrt(r2);
    const double fc = js_separation_correction(h->delta_prev, rsum - r, h->fd_prev) / r;
    f[0] = fc * dx, f[1] = fc * dy, f[2] = fc * dz;
    acts = true;
  }
  if (keep_spring)
    h->delta_prev = 0.0, h->fd_prev = 0.0; /* the spring waits for the pair to touch again, or the rebuild */
  else
    memset(h, 0, sizeof *h);
  return acts;
}

/* The contact of pair k (grain i, its fields in gi, and j = partner[k]): returns true and its
 * force on i and torques on i and j when the pair acts this step. Updates the pair's history;
 * pairs out of contact lose it (after the separation correction, the one case in which a pair
 * that is apart acts). */
static inline __attribute__((always_inline)) bool
pair_eval(const int tang, const int roll, const int coh, const bool poly, js_neighbors *nb,
          const js_particles *p, const js_contact_ctx *ctx, const grain_i *gi, int k, double f[3],
          double ti[3], double tj[3], long *n_contacts, double *max_ov) {
  const double *rad = p->radius;
  const int j = nb->partner[k];
  const pair_distance pd = distance_of(p, gi, j);
  const double dx = pd.dx, dy = pd.dy, dz = pd.dz, r2 = pd.r2, rsum = pd.rsum;
  if (r2 >= rsum * rsum) {
    if (!pair_apart(nb, ctx, k, dx, dy, dz, r2, rsum, f)) return false;
    for (int d = 0; d < 3; d++) ti[d] = tj[d] = 0.0;
    return true;
  }
  js_contact_geom g;
  const double r = sqrt(r2), rinv = 1.0 / r;
  g.n[0] = dx * rinv, g.n[1] = dy * rinv, g.n[2] = dz * rinv;
  g.r = r;
  g.delta = rsum - r;
  g.ri = gi->r, g.rj = rad[j];
  for (int d = 0; d < 3; d++) g.vr[d] = gi->v[d] - p->vp[j][d];
  g.wi = gi->w, g.wj = p->wp[j];
  const double r_star = poly ? gi->r * rad[j] / rsum : ctx->mono->r_star;
  const double m_star = poly ? gi->m * p->mass[j] / (gi->m + p->mass[j]) : ctx->mono->m_star;
  js_contact_out out;
  js_contact_eval(tang, roll, coh, poly, ctx, r_star, m_star, &g, tang || ctx->correct ? &nb->hist[k] : NULL,
                  &out);
  for (int d = 0; d < 3; d++) f[d] = out.f[d], ti[d] = out.ti[d], tj[d] = out.tj[d];
  (*n_contacts)++;
  const double ov = g.delta / (g.ri < g.rj ? g.ri : g.rj);
  if (ov > *max_ov) *max_ov = ov;
  return true;
}

/* First grain of thread t's block of T: blocks are contiguous in storage order (the cell
 * order: slabs of the packing) and hold about equal work, a grain counting 1 and each of its
 * pairs 1 (a dilute cloud, with no pairs, still splits by grains). */
static int block_start(const js_neighbors *nb, int n, int t, int T) {
  if (t >= T) return n;
  const long target = ((long)nb->n_pairs + n) * t / T;
  int lo = 0, hi = n;
  while (lo < hi) {
    const int mid = lo + (hi - lo) / 2;
    if ((long)nb->row_start[mid] + mid < target)
      lo = mid + 1;
    else
      hi = mid;
  }
  return lo;
}

/* Adds pair k's force and torque on i from its phase-1 slot (a partner in a later block), if it
 * acted. */
static inline __attribute__((always_inline)) void add_slot(const js_neighbors *nb, int k, bool torques,
                                                           double fi[3], double ti[3]) {
  if (!nb->touch[k]) return;
  for (int d = 0; d < 3; d++) fi[d] += nb->force[k][d];
  if (torques)
    for (int d = 0; d < 3; d++) ti[d] += nb->torque_i[k][d];
}

/* Adds a pair's force f and torque tqi to grain i's sums, and -f and tqj to its partner j. */
static inline __attribute__((always_inline)) void add_pair(js_particles *p, int j, bool torques,
                                                           const double f[3], const double tqi[3],
                                                           const double tqj[3], double fi[3], double ti[3]) {
  for (int d = 0; d < 3; d++) fi[d] += f[d], p->f[j][d] -= f[d];
  if (torques)
    for (int d = 0; d < 3; d++) ti[d] += tqi[d], p->t[j][d] += tqj[d];
}

/* Row i of the block that ends before grain hi, after phase 1 (pair_loop): its grain's sum starts
 * from p->f[i] and p->t[i], adds its pairs by index (those whose partner lies beyond hi from
 * their slots) and gives each partner the opposite force and its torque. */
static inline __attribute__((always_inline)) void own_row(const int tang, const int roll, const int coh,
                                                          const bool poly, js_neighbors *nb, js_particles *p,
                                                          const js_contact_ctx *ctx, int i, int hi,
                                                          long *n_contacts, double *max_ov) {
  const bool torques = tang || roll;
  const grain_i gi = load_grain(p, i);
  double fi[3], ti[3];
  memcpy(fi, p->f[i], sizeof fi);
  memcpy(ti, p->t[i], sizeof ti);
  for (int k = nb->row_start[i]; k < nb->row_start[i + 1]; k++) {
    const int j = nb->partner[k];
    if (j >= hi) { /* computed in phase 1 */
      add_slot(nb, k, torques, fi, ti);
      continue;
    }
    double f[3], tqi[3], tqj[3];
    if (pair_eval(tang, roll, coh, poly, nb, p, ctx, &gi, k, f, tqi, tqj, n_contacts, max_ov))
      add_pair(p, j, torques, f, tqi, tqj, fi, ti);
  }
  memcpy(p->f[i], fi, sizeof fi);
  memcpy(p->t[i], ti, sizeof ti);
}

/* What own_rows_batched found a pair to be when it gathered the batch. */
enum { PAIR_SLOT, PAIR_APART, PAIR_APART_ACTS, PAIR_IN_BATCH };

/* Rows [lo, hi) as own_row gives them, for equal-size grains with the impact correction
 * (js_batch_applies), a run of rows at a time: their pairs are sorted by what they are (apart ones
 * are settled at once), the contacts in touch gathered into a batch and evaluated together
 * (batch.h), and then every sum is made in own_row's order, the same bits. A row with more pairs
 * than a batch holds goes through own_row. */
static inline __attribute__((always_inline)) void
own_rows_batched(const int tang, const int roll, const int coh, js_neighbors *nb, js_particles *p,
                 const js_contact_ctx *ctx, int lo, int hi, long *n_contacts, double *max_ov) {
  const bool torques = tang || roll;
  const js_batch_eval eval = js_batch_eval_select(tang, roll, coh);
  const double *rad = p->radius;
  _Alignas(64) js_contact_batch b;
  unsigned char what[JS_BATCH];
  double f_apart[JS_BATCH][3];
  for (int i0 = lo; i0 < hi;) {
    const int k0 = nb->row_start[i0];
    int i1 = i0;
    while (i1 < hi && nb->row_start[i1 + 1] - k0 <= JS_BATCH) i1++;
    if (i1 == i0) {
      own_row(tang, roll, coh, false, nb, p, ctx, i0++, hi, n_contacts, max_ov);
      continue;
    }
    b.m = 0;
    for (int i = i0; i < i1; i++) {
      const grain_i gi = load_grain(p, i);
      for (int k = nb->row_start[i]; k < nb->row_start[i + 1]; k++) {
        const int j = nb->partner[k], s = k - k0;
        if (j >= hi) {
          what[s] = PAIR_SLOT;
          continue;
        }
        const pair_distance pd = distance_of(p, &gi, j);
        const double dx = pd.dx, dy = pd.dy, dz = pd.dz, r2 = pd.r2, rsum = pd.rsum;
        if (r2 >= rsum * rsum) {
          what[s] = pair_apart(nb, ctx, k, dx, dy, dz, r2, rsum, f_apart[s]) ? PAIR_APART_ACTS : PAIR_APART;
          continue;
        }
        what[s] = PAIR_IN_BATCH;
        const int q = b.m++;
        const js_pair_history *h = &nb->hist[k];
        b.dx[q] = dx, b.dy[q] = dy, b.dz[q] = dz, b.r2[q] = r2, b.ri[q] = gi.r, b.rj[q] = rad[j];
        for (int d = 0; d < 3; d++) {
          b.vr[d][q] = gi.v[d] - p->vp[j][d], b.wi[d][q] = gi.w[d], b.wj[d][q] = p->wp[j][d];
          b.shear[d][q] = h->shear[d];
        }
        b.delta_prev[q] = h->delta_prev, b.fd_prev[q] = h->fd_prev;
      }
    }
    eval(&b, ctx);
    *n_contacts += b.m;
    for (int q = 0; q < b.m; q++)
      if (b.ov[q] > *max_ov) *max_ov = b.ov[q];
    int q = 0;
    for (int i = i0; i < i1; i++) {
      double fi[3], ti[3];
      memcpy(fi, p->f[i], sizeof fi);
      memcpy(ti, p->t[i], sizeof ti);
      for (int k = nb->row_start[i]; k < nb->row_start[i + 1]; k++) {
        const int j = nb->partner[k], s = k - k0;
        double f[3], tqi[3] = {0.0, 0.0, 0.0}, tqj[3] = {0.0, 0.0, 0.0};
        if (what[s] == PAIR_APART) continue;
        if (what[s] == PAIR_SLOT) { /* computed in phase 1 */
          add_slot(nb, k, torques, fi, ti);
          continue;
        }
        if (what[s] == PAIR_APART_ACTS) {
          memcpy(f, f_apart[s], sizeof f);
        } else {
          js_pair_history *h = &nb->hist[k];
          for (int d = 0; d < 3; d++) {
            f[d] = b.f[d][q], tqi[d] = b.ti[d][q], tqj[d] = b.tj[d][q];
            h->shear[d] = b.shear[d][q];
          }
          h->delta_prev = b.delta_prev[q], h->fd_prev = b.fd_prev[q];
          q++;
        }
        add_pair(p, j, torques, f, tqi, tqj, fi, ti);
      }
      memcpy(p->f[i], fi, sizeof fi);
      memcpy(p->t[i], ti, sizeof ti);
    }
    i0 = i1;
  }
}

/* f_i = m_i g + the pair forces on i, t_i likewise, with each pair's force added to both of
 * its grains as it is computed (no per-pair store, no second pass). Every grain sums in one
 * order for any thread count, the order of one thread: gravity, then the pairs in which it
 * is the partner, then its own pairs, each by pair index. With T threads, the grains are cut
 * into T blocks; a pair whose partner lies in a later block is computed first (phase 1) into
 * its slot, and after a barrier the later block starts its grains' sums from those slots
 * (they hold the lowest pair indices), then every block runs its own rows. */
int js_pair_kernel_threads(int n_grains) { return n_grains > JS_OMP_MIN ? omp_get_max_threads() : 1; }

static inline __attribute__((always_inline)) void
pair_loop(const int tang, const int roll, const int coh, const bool poly, js_neighbors *nb, js_particles *p,
          const js_contact_ctx *ctx_in, double gravity, js_contact_stats *stats, const js_block_tail *tail) {
  const int n = p->n;
  const bool torques = tang || roll;
  long n_contacts = 0;
  double max_ov = 0.0;
  const int teams = js_pair_kernel_threads(n);
#pragma omp parallel num_threads(teams) reduction(+ : n_contacts) reduction(max : max_ov) if (teams > 1)
  {
    /* a copy of the context in each thread, which no store of a force can alias, so that its
     * flags and step need not be reloaded through the pointer (cachegrind: 0.5 % fewer
     * instructions in the pair loop) */
    const js_contact_ctx local = *ctx_in, *const ctx = &local;
    const int T = omp_get_num_threads(), t = omp_get_thread_num();
    const int lo = block_start(nb, n, t, T), hi = block_start(nb, n, t + 1, T);
    JS_ASSERT(0 <= lo && lo <= hi && hi <= n && (t < T - 1 || hi == n));
    const int first_own_pair = nb->row_start[lo];
    for (int i = lo; i < hi && T > 1; i++) {
      const grain_i gi = load_grain(p, i);
      for (int k = nb->row_start[i]; k < nb->row_start[i + 1]; k++)
        if (nb->partner[k] >= hi)
          nb->touch[k] = pair_eval(tang, roll, coh, poly, nb, p, ctx, &gi, k, nb->force[k], nb->torque_i[k],
                                   nb->torque_j[k], &n_contacts, &max_ov);
    }
#pragma omp barrier
    for (int i = lo; i < hi; i++) {
      double f[3] = {0.0, 0.0, -p->mass[i] * gravity}, tq[3] = {0.0, 0.0, 0.0};
      for (int c = nb->col_start[i]; c < nb->col_start[i + 1] && T > 1; c++) { /* one thread: no slots */
        const int k = nb->col_pair[c];
        if (k >= first_own_pair) break; /* the rest come from this block's rows */
        JS_ASSERT(nb->partner[k] == i);
        if (!nb->touch[k]) continue;
        for (int d = 0; d < 3; d++) f[d] -= nb->force[k][d];
        if (torques)
          for (int d = 0; d < 3; d++) tq[d] += nb->torque_j[k][d];
      }
      memcpy(p->f[i], f, sizeof f);
      memcpy(p->t[i], tq, sizeof tq);
    }
    if (js_batch_applies(poly, ctx))
      own_rows_batched(tang, roll, coh, nb, p, ctx, lo, hi, &n_contacts, &max_ov);
    else
      for (int i = lo; i < hi; i++) own_row(tang, roll, coh, poly, nb, p, ctx, i, hi, &n_contacts, &max_ov);
    /* the block's grains have every pair force now: the rows of this block touch only its own grains */
    if (tail) tail->fn(tail->ctx, lo, hi, t);
  }
  stats->n_contacts += n_contacts;
  if (max_ov > stats->max_overlap) {
    stats->max_overlap = max_ov;
    stats->max_overlap_grain = JS_GRAIN_OF_A_PAIR; /* located on demand */
  }
}

#define PAIR_VARIANT(T, R, C, P)                                                                             \
  static void pair_##T##R##C##P(js_neighbors *nb, js_particles *p, const js_contact_ctx *ctx, double g,      \
                                js_contact_stats *st, const js_block_tail *tail) {                           \
    pair_loop(T, R, C, P, nb, p, ctx, g, st, tail);                                                          \
  }
#define PAIR_VARIANTS_C(T, R, P) PAIR_VARIANT(T, R, 0, P) PAIR_VARIANT(T, R, 1, P) PAIR_VARIANT(T, R, 2, P)
#define PAIR_VARIANTS_R(T, P)    PAIR_VARIANTS_C(T, 0, P) PAIR_VARIANTS_C(T, 1, P)
PAIR_VARIANTS_R(0, 0)
PAIR_VARIANTS_R(1, 0)
PAIR_VARIANTS_R(0, 1)
PAIR_VARIANTS_R(1, 1)

/* indexed [poly][tang][roll][coh] */
static const js_pair_kernel PAIR_KERNELS[2][2][2][3] = {
    {{{pair_0000, pair_0010, pair_0020}, {pair_0100, pair_0110, pair_0120}},
     {{pair_1000, pair_1010, pair_1020}, {pair_1100, pair_1110, pair_1120}}},
    {{{pair_0001, pair_0011, pair_0021}, {pair_0101, pair_0111, pair_0121}},
     {{pair_1001, pair_1011, pair_1021}, {pair_1101, pair_1111, pair_1121}}},
};

js_pair_kernel js_pair_kernel_select(js_effects e) {
  return PAIR_KERNELS[e.poly][e.tangential][e.rolling][e.cohesion];
}
