#include "kernel.h"

#include <string.h>

#include "models.h"

js_effects js_effects_of(const js_config *cfg, const js_derived *d) {
  js_effects e = {
      .tangential = d->pp.mu_s > 0.0,
      .rolling = d->pp.mu_r > 0.0,
      .cohesion = d->pp.k_ced > 0.0
                      ? (cfg->contact.cohesion_model == JS_COHESION_SJKR ? JS_COH_SJKR : JS_COH_SJKR2)
                      : JS_COH_NONE,
      .poly = cfg->grain.radius_spread > 0.0,
  };
  return e;
}

/* Every pair writes only its own slots (force, torques, history): any thread count gives
 * the same bits. Pairs out of contact get zero force and lose their history. */
static inline __attribute__((always_inline)) void
pair_loop(const int tang, const int roll, const int coh, const bool poly, js_neighbors *nb,
          const js_particles *p, const js_contact_law *law, const js_contact_pair *mono, bool limit_force,
          bool correct, double dt, js_contact_stats *stats) {
  const int n = p->n;
  long n_contacts = 0;
  double max_ov = 0.0;
  const js_vec3 *x = p->x, *v = p->vp, *w = p->wp;
  const double *rad = p->radius;
#pragma omp parallel for schedule(dynamic, 512) reduction(+ : n_contacts) reduction(max : max_ov) if (n > JS_OMP_MIN)
  for (int i = 0; i < n; i++) {
    for (int k = nb->row_start[i]; k < nb->row_start[i + 1]; k++) {
      const int j = nb->partner[k];
      const double dx = x[i][0] - x[j][0], dy = x[i][1] - x[j][1], dz = x[i][2] - x[j][2];
      const double r2 = dx * dx + dy * dy + dz * dz;
      const double rsum = rad[i] + rad[j];
      if (r2 >= rsum * rsum) {
        nb->touch[k] = 0;
        if (nb->with_history) {
          js_pair_history *h = &nb->hist[k];
          if (h->delta_prev == 0.0 && h->shear[0] == 0.0 && h->shear[1] == 0.0 && h->shear[2] == 0.0)
            continue;                           /* apart now and at the last step: nothing to write */
          if (correct && h->delta_prev > 0.0) { /* the contact ended inside this step */
            const double r = sqrt(r2);
            const double fc = js_separation_correction(h->delta_prev, rsum - r, h->fd_prev) / r;
            nb->force[k][0] = fc * dx, nb->force[k][1] = fc * dy, nb->force[k][2] = fc * dz;
            if (tang || roll) {
              memset(nb->torque_i[k], 0, sizeof(js_vec3));
              memset(nb->torque_j[k], 0, sizeof(js_vec3));
            }
            nb->touch[k] = 1;
          }
          memset(h, 0, sizeof *h);
        }
        continue;
      }
      js_contact_geom g;
      const double r = sqrt(r2), rinv = 1.0 / r;
      g.n[0] = dx * rinv, g.n[1] = dy * rinv, g.n[2] = dz * rinv;
      g.r = r;
      g.delta = rsum - r;
      g.ri = rad[i], g.rj = rad[j];
      for (int d = 0; d < 3; d++) g.vr[d] = v[i][d] - v[j][d];
      g.wi = w[i], g.wj = w[j];
      js_coeffs c;
      if (poly) {
        const double r_star = rad[i] * rad[j] / rsum;
        const double m_star = p->mass[i] * p->mass[j] / (p->mass[i] + p->mass[j]);
        js_contact_pair pr = js_contact_law_eval(law, r_star, m_star, JS_COHESION_SJKR2, false);
        c = (js_coeffs){pr.kn, pr.kt, pr.gamma_n, pr.gamma_t, law->mu_s, law->mu_r, law->k_ced, r_star};
      } else {
        c = (js_coeffs){mono->kn,  mono->kt,  mono->gamma_n, mono->gamma_t,
                        law->mu_s, law->mu_r, law->k_ced,    mono->r_star};
      }
      js_contact_out out;
      js_contact_force(tang, roll, coh, limit_force, &g, &c, tang ? nb->hist[k].shear : NULL, dt, &out);
      if (correct) {
        js_pair_history *h = &nb->hist[k];
        if (h->delta_prev <= 0.0) {
          const double fc = js_onset_correction(g.delta, out.vn, out.fd, dt);
          for (int d = 0; d < 3; d++) out.f[d] += fc * g.n[d];
        }
        h->delta_prev = g.delta;
        h->fd_prev = out.fd;
      }
      nb->touch[k] = 1;
      memcpy(nb->force[k], out.f, sizeof(js_vec3));
      if (tang || roll) {
        memcpy(nb->torque_i[k], out.ti, sizeof(js_vec3));
        memcpy(nb->torque_j[k], out.tj, sizeof(js_vec3));
      }
      n_contacts++;
      const double ov = g.delta / (g.ri < g.rj ? g.ri : g.rj);
      if (ov > max_ov) max_ov = ov;
    }
  }
  stats->n_contacts += n_contacts;
  if (max_ov > stats->max_overlap) {
    stats->max_overlap = max_ov;
    stats->max_overlap_grain = -2; /* a grain-grain contact: located on demand */
  }
}

#define PAIR_VARIANT(T, R, C, P)                                                                             \
  static void pair_##T##R##C##P(js_neighbors *nb, const js_particles *p, const js_contact_law *law,          \
                                const js_contact_pair *mono, bool lf, bool cor, double dt,                   \
                                js_contact_stats *st) {                                                      \
    pair_loop(T, R, C, P, nb, p, law, mono, lf, cor, dt, st);                                                \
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

/* One grain's sum over its pairs, rows then columns; torques only when pairs have them. */
static inline __attribute__((always_inline)) void gather_loop(const bool torques, const js_neighbors *nb,
                                                              js_particles *p, double gravity) {
  const int n = p->n;
#pragma omp parallel for schedule(static) if (n > JS_OMP_MIN)
  for (int i = 0; i < n; i++) {
    double f[3] = {0.0, 0.0, -p->mass[i] * gravity}, t[3] = {0.0, 0.0, 0.0};
    for (int k = nb->row_start[i]; k < nb->row_start[i + 1]; k++) {
      if (!nb->touch[k]) continue;
      for (int d = 0; d < 3; d++) f[d] += nb->force[k][d];
      if (torques)
        for (int d = 0; d < 3; d++) t[d] += nb->torque_i[k][d];
    }
    for (int c = nb->col_start[i]; c < nb->col_start[i + 1]; c++) {
      const int k = nb->col_pair[c];
      if (!nb->touch[k]) continue;
      for (int d = 0; d < 3; d++) f[d] -= nb->force[k][d];
      if (torques)
        for (int d = 0; d < 3; d++) t[d] += nb->torque_j[k][d];
    }
    memcpy(p->f[i], f, sizeof f);
    memcpy(p->t[i], t, sizeof t);
  }
}

void js_gather(const js_neighbors *nb, js_particles *p, double gravity, bool torques) {
  if (torques)
    gather_loop(true, nb, p, gravity);
  else
    gather_loop(false, nb, p, gravity);
}
