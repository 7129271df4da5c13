#pragma once
/* The contact law: the force of one contact, with the effects chosen at compile time, so that
 * a kernel built without an effect does no work for it. The grain-grain kernel (kernel.c) and
 * the wall kernel (walls.c) both evaluate a contact through js_contact_eval, so both follow
 * exactly the same laws, corrections and history.
 * References (doc/physics.md): LIGGGHTS 3.8 normal_model_hooke.h (Hooke + viscous damping,
 * limitForce), tangential_model_history.h (shear history, projection, Coulomb truncation, no
 * damping while sliding), cohesion_model_sjkr2.h / sjkr.h (F = -k_CED A while overlapping;
 * LIGGGHTS' default tangentialReduce off: cohesion does not enter the Coulomb limit),
 * rolling_model_cdt.h (T_r = mu_r k_n delta R* w_rel/|w_rel|, its part along n removed). */

#include <math.h>
#include <stdbool.h>

#include "config.h"
#include "derive.h"
#include "error.h"

/* The cohesion a kernel is built for: none, or the configured model (js_cohesion_model + 1). */
enum { JS_COH_NONE = 0, JS_COH_SJKR2 = 1 + JS_COHESION_SJKR2, JS_COH_SJKR = 1 + JS_COHESION_SJKR };

/* The effects a contact law calls for, chosen once at set-up: a kernel is compiled for each
 * combination (2 x 2 x 3 x 2 for the grain pairs, as many for the walls). */
typedef struct {
  int tangential, rolling, cohesion, poly; /* cohesion: JS_COH_* */
} js_effects;

static inline js_effects js_effects_of(const js_contact_law *law, const js_config *cfg) {
  return (js_effects){.tangential = law->mu_s > 0.0,
                      .rolling = law->mu_r > 0.0,
                      .cohesion = law->k_ced > 0.0 ? 1 + (int)cfg->contact.cohesion_model : JS_COH_NONE,
                      .poly = cfg->grain.radius_spread > 0.0};
}

typedef struct {
  double kn, kt, gamma_n, gamma_t; /* N/m, N/m, kg/s, kg/s */
  double mu_s, mu_r, k_ced;
  double r_star;
} js_coeffs;

/* Geometry and kinematics of one contact. For a wall contact j is the wall: rj = 0 marks it,
 * wj = 0, cj = 0. */
typedef struct {
  double n[3];   /* unit normal from j to i */
  double delta;  /* overlap, > 0 */
  double r;      /* centre distance (grain-grain) or centre-to-wall distance */
  double ri, rj; /* radii (rj = 0 for a wall) */
  double vr[3];  /* v_i - v_j at the centres (v_j: the wall's velocity) */
  const double *wi, *wj;
} js_contact_geom;

/* What a contact remembers from one step to the next: the tangential spring (shear of i
 * against j) and, for the impact correction, the overlap and the dashpot's normal force of
 * the last evaluation. All zero: no contact at the last evaluation. */
typedef struct {
  double shear[3];
  double delta_prev; /* m */
  double fd_prev;    /* N, -gamma_n v_n along n */
} js_pair_history;

typedef struct {
  double f[3];         /* force on i (on j: -f) */
  double ti[3], tj[3]; /* torques on i and on j */
  double vn;           /* normal relative velocity, negative while approaching */
  double fd;           /* the dashpot's part of the normal force, along n */
} js_contact_out;

static inline double js_dot(const double a[3], const double b[3]) {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

static inline void js_cross(const double a[3], const double b[3], double out[3]) {
  out[0] = a[1] * b[2] - a[2] * b[1];
  out[1] = a[2] * b[0] - a[0] * b[2];
  out[2] = a[0] * b[1] - a[1] * b[0];
}

/* Cohesion area A(delta) for the chosen model (see the file header). */
static inline double js_cohesion_area(const int coh, const js_contact_geom *g, double r_star) {
  const bool wall = g->rj == 0.0;
  if (coh == JS_COH_SJKR2) return wall ? 2.0 * M_PI * g->ri * g->delta : 4.0 * M_PI * r_star * g->delta;
  if (wall) return M_PI * (2.0 * g->ri * g->delta - g->delta * g->delta);
  const double r = g->r, ri = g->ri, rj = g->rj;
  return -0.25 * M_PI * (r - ri - rj) * (r + ri - rj) * (r - ri + rj) * (r + ri + rj) / (r * r);
}

/* Computes the contact's force and torques; updates the shear history s (if TANG).
 * tang, roll, coh are compile-time constants at every call site. */
static inline __attribute__((always_inline)) void
js_contact_force(const int tang, const int roll, const int coh, const bool limit_force,
                 const js_contact_geom *g, const js_coeffs *c, double *s, double dt, js_contact_out *out) {
  const double *n = g->n;
  const double vn = js_dot(g->vr, n);
  out->vn = vn;
  out->fd = -c->gamma_n * vn;
  double fn = c->kn * g->delta + out->fd;
  if (limit_force && fn < 0.0) fn = 0.0;
  double fn_total = fn;
  if (coh) fn_total -= c->k_ced * js_cohesion_area(coh, g, c->r_star);
  for (int d = 0; d < 3; d++) {
    out->f[d] = fn_total * n[d];
    out->ti[d] = 0.0;
    out->tj[d] = 0.0;
  }
  if (tang) {
    /* lever arms to the contact point; relative velocity there: vr - (ci wi + cj wj) x n */
    const double ci = g->ri - 0.5 * g->delta;
    const double cj = g->rj == 0.0 ? 0.0 : g->rj - 0.5 * g->delta;
    double wsum[3], wxn[3], vt[3];
    for (int d = 0; d < 3; d++) wsum[d] = ci * g->wi[d] + cj * g->wj[d];
    js_cross(wsum, n, wxn);
    for (int d = 0; d < 3; d++) vt[d] = g->vr[d] - vn * n[d] - wxn[d];
    /* An evaluation that advances the spring (dt > 0) projects it onto the tangent plane, cuts it
     * to the Coulomb limit and keeps it; one that does not (a run's first forces, the forces
     * evaluated anew at the release) uses the spring as it stands and changes nothing, as
     * LIGGGHTS' setup does (update_history = computeflag && shearupdate): a pile handed over with
     * its springs, or read back from a file, keeps them exactly until its first step. */
    const bool advance = dt > 0.0;
    double sv[3];
    for (int d = 0; d < 3; d++) sv[d] = s[d] + vt[d] * dt;
    const double sn = advance ? js_dot(sv, n) : 0.0;
    for (int d = 0; d < 3; d++) sv[d] -= sn * n[d];
    const double s2 = js_dot(sv, sv);
    const double ft_friction = c->mu_s * fabs(fn);
    double ft[3];
    if (c->kt * c->kt * s2 > ft_friction * ft_friction) {
      /* sliding: |F_t| = mu |F_n|, spring shortened to match, no damping */
      const double scale = ft_friction / (c->kt * sqrt(s2));
      for (int d = 0; d < 3; d++) {
        sv[d] *= scale;
        ft[d] = -c->kt * sv[d];
      }
    } else {
      for (int d = 0; d < 3; d++) ft[d] = -c->kt * sv[d] - c->gamma_t * vt[d];
    }
    if (advance)
      for (int d = 0; d < 3; d++) s[d] = sv[d];
    double nxft[3];
    js_cross(n, ft, nxft);
    for (int d = 0; d < 3; d++) {
      out->f[d] += ft[d];
      out->ti[d] = -ci * nxft[d];
      out->tj[d] = -cj * nxft[d];
    }
  }
  if (roll) {
    double wrel[3];
    for (int d = 0; d < 3; d++) wrel[d] = g->wi[d] - (g->rj == 0.0 ? 0.0 : g->wj[d]);
    const double wmag2 = js_dot(wrel, wrel);
    if (wmag2 > 0.0) {
      /* the torque against w_rel, without its part along n: rolling resists rolling, not twisting
       * (LIGGGHTS' default, torsion_torque off) */
      const double tr = c->mu_r * c->kn * g->delta * c->r_star / sqrt(wmag2), wn = js_dot(wrel, n);
      for (int d = 0; d < 3; d++) {
        const double t = tr * (wrel[d] - wn * n[d]);
        out->ti[d] -= t;
        out->tj[d] += t;
      }
    }
  }
}

/* The impact correction (doc/physics.md and doc/engine.md, "Integration"): velocity Verlet delivers a force
 * as the trapezoid of its values at the step ends, which is exact for the spring but not for the dashpot,
 * whose force jumps when a contact begins or ends inside a step. The missing impulse fd * (2s - 1) dt/2, with
 * s the fraction of the step in contact, is added as a force of half that size at the evaluation that sees
 * the change: it then acts in both half kicks around it. Onset: s from the overlap now and the one a step
 * ago, estimated as delta + dt v_n. */
static inline double js_onset_correction(double delta, double vn, double fd, double dt) {
  const double delta_old = delta + dt * vn;
  const double s = delta_old >= 0.0 ? 1.0 : delta / (delta - delta_old);
  return 0.5 * fd * (2.0 * s - 1.0);
}

/* Separation: delta_prev > 0 at the last evaluation, delta_now <= 0 now. */
static inline double js_separation_correction(double delta_prev, double delta_now, double fd_prev) {
  const double s = delta_prev / (delta_prev - delta_now);
  return 0.5 * fd_prev * (2.0 * s - 1.0);
}

/* What every contact of one kernel call shares: its law and the step's settings. */
typedef struct {
  const js_contact_law *law;   /* the law: grain-grain or grain-wall */
  const js_contact_pair *mono; /* its values for the mean grains, used when every radius is the same */
  bool limit_force;            /* no attractive normal spring-dashpot force (LIGGGHTS limitForce) */
  bool correct;                /* the impact correction at the onset and the end of a contact */
  double dt;                   /* s, the time step */
  /* s by which the tangential springs advance: dt, or 0 for an evaluation that does not step (a
   * run's first, the release's), which leaves every spring as it is (LIGGGHTS' setup does not
   * update the shear history either) */
  double dt_history;
  bool batch; /* the grain-grain kernel may evaluate contacts in batches (batch.h) */
} js_contact_ctx;

/* One contact in touch, the same for a grain pair and a grain on a wall: the coefficients (for
 * this contact's r_star and m_star when the radii differ, else the law's mean ones), the
 * force and torques, the onset correction, and the history for the next step. h is the
 * contact's history; it is used for the tangential spring (tang) and the correction. */
static inline __attribute__((always_inline)) void js_contact_eval(const int tang, const int roll,
                                                                  const int coh, const bool poly,
                                                                  const js_contact_ctx *ctx, double r_star,
                                                                  double m_star, const js_contact_geom *g,
                                                                  js_pair_history *h, js_contact_out *out) {
  JS_ASSERT(g->delta > 0.0); /* callers evaluate contacts in touch only */
  const js_contact_law *law = ctx->law;
  const js_contact_pair *mono = ctx->mono;
  const double dt = ctx->dt;
  js_coeffs c;
  if (poly) {
    const js_contact_pair pr = js_contact_law_eval(law, r_star, m_star);
    c = (js_coeffs){pr.kn, pr.kt, pr.gamma_n, pr.gamma_t, law->mu_s, law->mu_r, law->k_ced, r_star};
  } else {
    c = (js_coeffs){mono->kn,  mono->kt,  mono->gamma_n, mono->gamma_t,
                    law->mu_s, law->mu_r, law->k_ced,    r_star};
  }
  js_contact_force(tang, roll, coh, ctx->limit_force, g, &c, tang ? h->shear : NULL, ctx->dt_history, out);
  if (ctx->correct) {
    if (h->delta_prev <= 0.0) {
      const double fc = js_onset_correction(g->delta, out->vn, out->fd, dt);
      for (int d = 0; d < 3; d++) out->f[d] += fc * g->n[d];
    }
    h->delta_prev = g->delta;
    h->fd_prev = out->fd;
  }
}
