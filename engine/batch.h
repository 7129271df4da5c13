#pragma once
/* A batch of grain-grain contacts in touch, held in columns (one array per quantity), and the
 * loop that evaluates them all with the contact law of contact.h. The loop has no branch and no
 * call, so the compiler turns it into vector instructions; it is compiled for AVX-512, AVX2 and
 * the x86-64 baseline, and the processor's best is chosen when the program starts (batch.c).
 * Every contact goes through the same operations on the same values as in the scalar kernel
 * (correctly rounded +, -, *, /, sqrt, no fused multiply-add), so it gives the same bits. */

#include "contact.h"

enum { JS_BATCH = 64 }; /* contacts per batch: the columns stay in the first-level cache */

typedef struct {
  int m; /* contacts in the batch */
  /* in: x_i - x_j and its square, the radii, v_i - v_j and the spins the forces see */
  double dx[JS_BATCH], dy[JS_BATCH], dz[JS_BATCH], r2[JS_BATCH], ri[JS_BATCH], rj[JS_BATCH];
  double vr[3][JS_BATCH], wi[3][JS_BATCH], wj[3][JS_BATCH];
  /* in and out: the history (js_pair_history) */
  double shear[3][JS_BATCH], delta_prev[JS_BATCH], fd_prev[JS_BATCH];
  /* out: the force on i, the torques on i and j, the overlap over the smaller radius */
  double f[3][JS_BATCH], ti[3][JS_BATCH], tj[3][JS_BATCH], ov[JS_BATCH];
} js_contact_batch;

/* Evaluates the b->m contacts of b with ctx's law and step, for equal-size grains (the law's mean
 * r* and m*), the impact correction on and no force limit: the settings for which js_batch_applies
 * is true. */
typedef void (*js_batch_eval)(js_contact_batch *restrict b, const js_contact_ctx *ctx);

/* Whether a pair kernel for these effects can hand its contacts to a batch under ctx. */
static inline bool js_batch_applies(const bool poly, const js_contact_ctx *ctx) {
  return ctx->batch && !poly && ctx->correct && !ctx->limit_force;
}

/* The batch evaluation compiled for exactly these effects (coh: JS_COH_*). */
js_batch_eval js_batch_eval_select(int tang, int roll, int coh);
