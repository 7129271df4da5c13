#include "batch.h"

/* Built with -fno-trapping-math and -ffp-contract=off (Makefile): the first lets the compiler
 * evaluate both sides of the law's few conditions and select (it changes no value: no operation
 * is reordered or fused), without which the loop has branches and stays scalar; the second keeps
 * a * b + c two roundings on every instruction set, as in the scalar kernel. */

/* The law's flags as constants, and its coefficients copied next to the loop: a flag read
 * through a pointer inside the loop keeps it from being vectorized (gcc 12). */
static inline __attribute__((always_inline)) void batch_eval(const int tang, const int roll, const int coh,
                                                             js_contact_batch *restrict b,
                                                             const js_contact_ctx *ctx_in) {
  const js_contact_law law = *ctx_in->law;
  const js_contact_pair mono = *ctx_in->mono;
  js_contact_ctx ctx = *ctx_in;
  ctx.law = &law, ctx.mono = &mono;
  ctx.correct = true, ctx.limit_force = false; /* js_batch_applies */
  const int m = b->m;
  for (int q = 0; q < m; q++) {
    /* as pair_eval (kernel.c) builds the contact */
    js_contact_geom g;
    const double r = sqrt(b->r2[q]), rinv = 1.0 / r;
    g.n[0] = b->dx[q] * rinv, g.n[1] = b->dy[q] * rinv, g.n[2] = b->dz[q] * rinv;
    g.r = r;
    g.delta = (b->ri[q] + b->rj[q]) - r;
    g.ri = b->ri[q], g.rj = b->rj[q];
    double wi[3], wj[3];
    for (int d = 0; d < 3; d++) g.vr[d] = b->vr[d][q], wi[d] = b->wi[d][q], wj[d] = b->wj[d][q];
    g.wi = wi, g.wj = wj;
    js_pair_history h = {{b->shear[0][q], b->shear[1][q], b->shear[2][q]}, b->delta_prev[q], b->fd_prev[q]};
    js_contact_out out;
    js_contact_eval(tang, roll, coh, false, &ctx, mono.r_star, mono.m_star, &g, &h, &out);
    for (int d = 0; d < 3; d++) {
      b->f[d][q] = out.f[d], b->ti[d][q] = out.ti[d], b->tj[d][q] = out.tj[d];
      b->shear[d][q] = h.shear[d];
    }
    b->delta_prev[q] = h.delta_prev, b->fd_prev[q] = h.fd_prev;
    b->ov[q] = g.delta / (g.ri < g.rj ? g.ri : g.rj);
  }
}

#define BATCH_VARIANT(T, R, C)                                                                               \
  __attribute__((target_clones("avx512f", "avx2", "default"))) static void batch_##T##R##C(                  \
      js_contact_batch *restrict b, const js_contact_ctx *ctx) {                                             \
    batch_eval(T, R, C, b, ctx);                                                                             \
  }
#define BATCH_VARIANTS_C(T, R) BATCH_VARIANT(T, R, 0) BATCH_VARIANT(T, R, 1) BATCH_VARIANT(T, R, 2)
BATCH_VARIANTS_C(0, 0)
BATCH_VARIANTS_C(0, 1)
BATCH_VARIANTS_C(1, 0)
BATCH_VARIANTS_C(1, 1)

/* indexed [tang][roll][coh] */
static const js_batch_eval BATCH_EVALS[2][2][3] = {
    {{batch_000, batch_001, batch_002}, {batch_010, batch_011, batch_012}},
    {{batch_100, batch_101, batch_102}, {batch_110, batch_111, batch_112}},
};

js_batch_eval js_batch_eval_select(int tang, int roll, int coh) { return BATCH_EVALS[tang][roll][coh]; }
