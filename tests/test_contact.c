/* Every compiled variant of the contact kernels (2 tangential x 2 rolling x 3 cohesion x 2
 * polydispersity, for the grain pairs and for the walls: 48) against a reference evaluation of
 * the same contacts with the effects as run-time flags (engine/contact.h js_contact_eval
 * called with variables), on the random contacts of a pressed, polydisperse, cohesive tube.
 * A variant that drops or adds an effect, or a dispatch table with a wrong entry, differs. */

#include <criterion/criterion.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "contact.h"
#include "scene.h"
#include "sim.h"

static const char *SCENE = "studies/scenes/test-determinism.scene";

typedef struct {
  double (*f)[3], (*t)[3];
} sums;

static sums sums_new(int n) {
  sums s = {calloc((size_t)n, sizeof *s.f), calloc((size_t)n, sizeof *s.t)};
  cr_assert(s.f && s.t);
  return s;
}

/* The reference: gravity, then every pair and every wall contact in list order, the effects
 * read from e at run time. Histories are updated as the kernels update them. */
/* Returns the number of wall contacts it evaluated (the walls must have been tested too). */
static long reference(js_sim *sim, js_effects e, js_effects we, sums *out) {
  long wall_contacts = 0;
  js_particles *p = &sim->p;
  js_neighbors *nb = &sim->nb;
  const bool lf = sim->cfg.contact.limit_force, cor = sim->cfg.numerics.impact_correction;
  const js_contact_ctx pairs = {&sim->d.grain_grain, &sim->d.pp_mean, lf, cor, sim->dt, sim->dt, false};
  const js_contact_ctx walls = {&sim->d.grain_wall, &sim->d.pw_mean, lf, cor, sim->dt, sim->dt, false};
  for (int i = 0; i < p->n; i++) {
    out->f[i][0] = out->f[i][1] = 0.0, out->f[i][2] = -p->mass[i] * sim->gravity;
    out->t[i][0] = out->t[i][1] = out->t[i][2] = 0.0;
  }
  for (int i = 0; i < p->n; i++)
    for (int k = nb->row_start[i]; k < nb->row_start[i + 1]; k++) {
      const int j = nb->partner[k];
      double dx[3];
      for (int d = 0; d < 3; d++) dx[d] = p->x[i][d] - p->x[j][d];
      const double r = sqrt(js_dot(dx, dx)), rsum = p->radius[i] + p->radius[j];
      js_pair_history *h = nb->with_history ? &nb->hist[k] : NULL;
      if (r >= rsum) {
        if (h && cor && h->delta_prev > 0.0) {
          const double fc = js_separation_correction(h->delta_prev, rsum - r, h->fd_prev) / r;
          for (int d = 0; d < 3; d++) out->f[i][d] += fc * dx[d], out->f[j][d] -= fc * dx[d];
        }
        if (h) memset(h, 0, sizeof *h);
        continue;
      }
      js_contact_geom g = {.r = r, .delta = rsum - r, .ri = p->radius[i], .rj = p->radius[j]};
      const double rinv = 1.0 / r;
      for (int d = 0; d < 3; d++) g.n[d] = dx[d] * rinv, g.vr[d] = p->vp[i][d] - p->vp[j][d];
      g.wi = p->wp[i], g.wj = p->wp[j];
      const double r_star = e.poly ? p->radius[i] * p->radius[j] / rsum : sim->d.pp_mean.r_star;
      const double m_star = p->mass[i] * p->mass[j] / (p->mass[i] + p->mass[j]);
      js_contact_out o;
      js_contact_eval(e.tangential, e.rolling, e.cohesion, e.poly, &pairs, r_star, m_star, &g, h, &o);
      for (int d = 0; d < 3; d++) {
        out->f[i][d] += o.f[d], out->f[j][d] -= o.f[d];
        out->t[i][d] += o.ti[d], out->t[j][d] += o.tj[d];
      }
    }
  for (int w = 0; w < sim->walls.n; w++) {
    js_wall *wall = &sim->walls.w[w];
    if (!wall->active) continue;
    for (int c = 0; c < wall->n_cand; c++) {
      const int i = wall->cand[c];
      double gap;
      js_contact_geom g;
      const bool near = js_wall_gap(wall, p->x[i], p->radius[i], &gap, g.n);
      js_pair_history *h = wall->hist ? &wall->hist[i] : NULL;
      if (!near || gap >= 0.0) {
        if (h && cor && near && h->delta_prev > 0.0) {
          const double fc = js_separation_correction(h->delta_prev, -gap, h->fd_prev);
          for (int d = 0; d < 3; d++) out->f[i][d] += fc * g.n[d];
        }
        if (h) memset(h, 0, sizeof *h);
        continue;
      }
      static const double zero[3] = {0, 0, 0};
      g.delta = -gap, g.ri = p->radius[i], g.rj = 0.0, g.r = g.ri - g.delta;
      for (int d = 0; d < 3; d++) g.vr[d] = p->vp[i][d] - wall->velocity[d];
      g.wi = p->wp[i], g.wj = zero;
      js_contact_out o;
      wall_contacts++;
      js_contact_eval(we.tangential, we.rolling, we.cohesion, we.poly, &walls, g.ri, p->mass[i], &g, h, &o);
      for (int d = 0; d < 3; d++) out->f[i][d] += o.f[d], out->t[i][d] += o.ti[d];
    }
  }
  return wall_contacts;
}

/* Largest |a - b| over the grains, against the largest |b|. */
static double rel_diff(double (*a)[3], double (*b)[3], int n) {
  double diff = 0.0, scale = 0.0;
  for (int i = 0; i < n; i++)
    for (int d = 0; d < 3; d++)
      diff = fmax(diff, fabs(a[i][d] - b[i][d])), scale = fmax(scale, fabs(b[i][d]));
  return scale > 0 ? diff / scale : diff;
}

static void check_variant(int tang, int roll, int coh, int poly) {
  char sets[10][64];
  snprintf(sets[0], 64, "grain.friction=%s", tang ? "0.5" : "0");
  snprintf(sets[1], 64, "grain.rolling_friction=%s", roll ? "0.05" : "0");
  snprintf(sets[2], 64, "grain.cohesion=%s", coh ? "50e3" : "0");
  snprintf(sets[3], 64, "contact.cohesion_model=%s", coh == JS_COH_SJKR ? "sjkr" : "sjkr2");
  snprintf(sets[4], 64, "grain.radius_spread=%s", poly ? "0.1" : "0");
  snprintf(sets[5], 64, "init.spacing=1.0");
  snprintf(sets[6], 64, "init.velocity_z=-1"); /* the column falls onto the bottom and packs */
  /* a narrow tube: many grains on its wall and on its bottom */
  snprintf(sets[7], 64, "tube.diameter=1.2e-3");
  snprintf(sets[8], 64, "init.n_grains=500");
  snprintf(sets[9], 64, "ball.enabled=off");
  const char *argv[10] = {sets[0], sets[1], sets[2], sets[3], sets[4],
                          sets[5], sets[6], sets[7], sets[8], sets[9]};
  js_scene scene;
  js_error err = {0};
  cr_assert_eq(js_scene_open(&scene, SCENE, argv, 10, &err), JS_OK, "%s", err.msg);
  js_sim sim;
  cr_assert_eq(js_sim_create(&sim, &scene.cfg, &err), JS_OK, "%s", err.msg);
  js_effects e = sim.eff, we = sim.wall_eff[JS_LAW_WALL]; /* the ball is off */
  cr_assert(e.tangential == tang && e.rolling == roll && e.cohesion == coh && e.poly == poly,
            "the set-up chose the effects (%d %d %d %d)", e.tangential, e.rolling, e.cohesion, e.poly);
  cr_assert(we.tangential == tang && we.rolling == roll && we.cohesion == coh && we.poly == poly);
  /* until the pile is dense: many contacts, some beginning and some ending at every step */
  for (int s = 0; s < 40000 && sim.stats.n_contacts < 600; s++)
    cr_assert_eq(js_sim_step(&sim, &err), JS_OK, "%s", err.msg);
  cr_assert(sim.stats.n_contacts >= 200, "only %ld contacts", sim.stats.n_contacts);
  /* the same state twice: the compiled kernels, then the reference, from the same histories */
  const int n = sim.p.n;
  const size_t hist_bytes = (size_t)sim.nb.n_pairs * sizeof(js_pair_history);
  js_pair_history *saved = sim.nb.with_history ? malloc(hist_bytes) : NULL, *kernel_hist = NULL;
  if (saved) memcpy(saved, sim.nb.hist, hist_bytes);
  js_pair_history *saved_w[JS_MAX_WALLS] = {0};
  for (int w = 0; w < sim.walls.n; w++)
    if (sim.walls.w[w].hist) {
      saved_w[w] = malloc((size_t)n * sizeof(js_pair_history));
      memcpy(saved_w[w], sim.walls.w[w].hist, (size_t)n * sizeof(js_pair_history));
    }
  js_sim_forces(&sim);
  sums got = sums_new(n), want = sums_new(n);
  memcpy(got.f, sim.p.f, (size_t)n * sizeof *got.f);
  memcpy(got.t, sim.p.t, (size_t)n * sizeof *got.t);
  if (saved) {
    kernel_hist = malloc(hist_bytes);
    memcpy(kernel_hist, sim.nb.hist, hist_bytes);
    memcpy(sim.nb.hist, saved, hist_bytes);
  }
  for (int w = 0; w < sim.walls.n; w++)
    if (saved_w[w]) memcpy(sim.walls.w[w].hist, saved_w[w], (size_t)n * sizeof(js_pair_history));
  const long wall_contacts = reference(&sim, e, we, &want);
  cr_assert(wall_contacts >= 15, "only %ld wall contacts", wall_contacts);
  /* the kernels sum each grain in their own fixed order: rounding only */
  double df = rel_diff(got.f, want.f, n), dt = rel_diff(got.t, want.t, n);
  cr_expect(df < 1e-12, "variant t%d r%d c%d p%d: forces differ by %g of the largest", tang, roll, coh, poly,
            df);
  cr_expect(dt < 1e-12 || !(tang || roll), "variant t%d r%d c%d p%d: torques differ by %g", tang, roll, coh,
            poly, dt);
  if (!(tang || roll)) cr_expect(rel_diff(got.t, want.t, n) == 0.0, "no torque without friction or rolling");
  if (saved) {
    /* each field against the largest of its kind (the geometry's rounding differs a little) */
    double scale[5] = {0}, diff[5] = {0};
    for (long k = 0; k < sim.nb.n_pairs; k++) {
      const double a[5] = {kernel_hist[k].shear[0], kernel_hist[k].shear[1], kernel_hist[k].shear[2],
                           kernel_hist[k].delta_prev, kernel_hist[k].fd_prev};
      const double b[5] = {sim.nb.hist[k].shear[0], sim.nb.hist[k].shear[1], sim.nb.hist[k].shear[2],
                           sim.nb.hist[k].delta_prev, sim.nb.hist[k].fd_prev};
      for (int q = 0; q < 5; q++)
        scale[q] = fmax(scale[q], fabs(b[q])), diff[q] = fmax(diff[q], fabs(a[q] - b[q]));
    }
    for (int q = 0; q < 5; q++)
      cr_expect(diff[q] <= 1e-12 * scale[q], "variant t%d r%d c%d p%d: history field %d differs by %g of %g",
                tang, roll, coh, poly, q, diff[q], scale[q]);
  }
  free(saved), free(kernel_hist), free(got.f), free(got.t), free(want.f), free(want.t);
  for (int w = 0; w < JS_MAX_WALLS; w++) free(saved_w[w]);
  js_sim_free(&sim);
  js_scene_free(&scene);
}

Test(contact, every_compiled_variant_matches_the_run_time_evaluation, .timeout = 600) {
  int checked = 0;
  for (int tang = 0; tang < 2; tang++)
    for (int roll = 0; roll < 2; roll++)
      for (int coh = JS_COH_NONE; coh <= JS_COH_SJKR; coh++)
        for (int poly = 0; poly < 2; poly++) check_variant(tang, roll, coh, poly), checked++;
  cr_expect_eq(checked, 24, "24 pair variants and as many wall variants");
}
