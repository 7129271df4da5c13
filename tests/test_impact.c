/* Two-body impacts against the closed forms of the linear spring-dashpot
 * (doc/physics.md): the rebound/approach speed ratio is e, and the contact lasts
 * t_c = pi / sqrt(k_n/m* - (gamma_n/2m*)^2). Grain-grain uses R* = R/2, m* = m/2; every wall
 * (plane, the tube's inner cylinder, the ball's outer sphere) uses R* = R, m* = m.
 * Tolerances (the engine's accuracy targets): at dt = t_c/200, ratio within 0.5 % of e and
 * duration within 1 %; at the default dt = t_c/50, both within 2 %. */

#include <criterion/criterion.h>
#include <math.h>

#include "helpers.h"

static const double E_VALUES[] = {0.1, 0.3, 0.5, 0.7, 0.9, 1.0};
enum { N_E = sizeof E_VALUES / sizeof E_VALUES[0] };
static const double V0 = 0.5; /* m/s approach speed */

typedef enum { PAIR, PLANE, TUBE, BALL } target;

static void probe_pair(const js_sim *sim, double *ov, double *vn) {
  int a = js_sim_find_id(sim, 0), b = js_sim_find_id(sim, 1);
  const double *xa = sim->p.x[a], *xb = sim->p.x[b];
  double d[3] = {xa[0] - xb[0], xa[1] - xb[1], xa[2] - xb[2]};
  double r = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
  *ov = sim->p.radius[a] + sim->p.radius[b] - r;
  *vn = ((sim->p.v[a][0] - sim->p.v[b][0]) * d[0] + (sim->p.v[a][1] - sim->p.v[b][1]) * d[1] +
         (sim->p.v[a][2] - sim->p.v[b][2]) * d[2]) /
        r;
}

static void probe_wall(const js_sim *sim, double *ov, double *vn) {
  const js_wall *w = &sim->walls.w[0];
  double gap, n[3];
  cr_assert(js_wall_gap(w, sim->p.x[0], sim->p.radius[0], &gap, n));
  *ov = -gap;
  *vn = sim->p.v[0][0] * n[0] + sim->p.v[0][1] * n[1] + sim->p.v[0][2] * n[2];
}

/* Sets up the impact and returns the expected contact time. */
static double setup(js_sim *sim, target tg, double e, double dt_fraction, double gap_frac) {
  js_config cfg;
  th_config_bare(&cfg);
  cfg.grain.mat.restitution = e;
  cfg.numerics.dt_fraction = dt_fraction;
  double R = 0.5 * cfg.grain.diameter, gap = gap_frac * R;
  if (tg == PAIR) {
    double x[2][3] = {{-R - gap, 0, 0}, {R + gap, 0, 0}}, v[2][3] = {{V0 / 2, 0, 0}, {-V0 / 2, 0, 0}};
    th_sim_with(sim, &cfg, 2, x, v, NULL);
    cr_assert_eq(sim->walls.n, 0);
    return sim->d.pp_mean.t_contact;
  }
  double x[1][3] = {{0, 0, 0}}, v[1][3] = {{0, 0, 0}};
  if (tg == PLANE) {
    cfg.plane.enabled = true; /* z = 0, normal +z */
    x[0][2] = R + gap, v[0][2] = -V0;
  } else if (tg == TUBE) {
    cfg.tube.enabled = true;
    cfg.tube.bottom = false;
    cfg.tube.diameter = 2e-3;
    cfg.tube.bottom_z = -1e-3;
    cfg.tube.length = 2e-3;
    x[0][0] = 1e-3 - R - gap, v[0][0] = V0; /* moving out, against the inner wall */
  } else {
    cfg.ball.enabled = true;
    cfg.ball.radius = 1e-3;
    cfg.ball.center_z = 0.0;
    x[0][2] = 1e-3 + R + gap, v[0][2] = -V0; /* coming down onto the top of the ball */
  }
  th_sim_with(sim, &cfg, 1, x, v, NULL);
  cr_assert_eq(sim->walls.n, 1);
  /* for a lone wall the wall contact sets dt */
  cr_assert(fabs(sim->d.t_contact - sim->d.pw_mean.t_contact) < 1e-20 ||
            sim->d.pp_mean.t_contact < sim->d.pw_mean.t_contact);
  return sim->d.pw_mean.t_contact;
}

/* Five initial gaps put the contact's onset at different phases of a time step: the error of
 * a dashpot's force jump depends on that phase, so every phase must meet the tolerance. */
static void check(target tg, double dt_fraction, double tol_ratio, double tol_time) {
  static const char *names[] = {"grain-grain", "plane", "tube", "ball"};
  double worst_ratio = 0, worst_time = 0;
  for (int k = 0; k < N_E * 5; k++) {
    js_sim sim;
    double e = E_VALUES[k / 5];
    double tc = setup(&sim, tg, e, dt_fraction, 0.05 + 0.0137 * (k % 5));
    th_impact r = th_run_impact(&sim, tg == PAIR ? probe_pair : probe_wall, 100000);
    double ratio = r.v_out / r.v_in;
    cr_expect(fabs(ratio - e) <= tol_ratio * e, "%s e=%.1f dt=t_c*%.4g: rebound ratio %.6f (error %.3f %%)",
              names[tg], e, dt_fraction, ratio, 100 * (ratio - e) / e);
    cr_expect(fabs(r.duration - tc) <= tol_time * tc,
              "%s e=%.1f dt=t_c*%.4g: contact %.6g s, expected %.6g s (error %.3f %%)", names[tg], e,
              dt_fraction, r.duration, tc, 100 * (r.duration - tc) / tc);
    worst_ratio = fmax(worst_ratio, fabs(ratio - e) / e);
    worst_time = fmax(worst_time, fabs(r.duration - tc) / tc);
    js_sim_free(&sim);
  }
  cr_log_info("%s dt=t_c*%.4g: worst rebound-ratio error %.4f %%, worst contact-time error %.4f %%",
              names[tg], dt_fraction, 100 * worst_ratio, 100 * worst_time);
}

TestSuite(impact, .init = th_fp_traps, .timeout = 300); /* generous: also run under ASan */

Test(impact, pair_fine) { check(PAIR, 1.0 / 200, 0.005, 0.01); }
Test(impact, pair_default) { check(PAIR, 1.0 / 50, 0.02, 0.02); }
Test(impact, plane_fine) { check(PLANE, 1.0 / 200, 0.005, 0.01); }
Test(impact, plane_default) { check(PLANE, 1.0 / 50, 0.02, 0.02); }
Test(impact, tube_fine) { check(TUBE, 1.0 / 200, 0.005, 0.01); }
Test(impact, tube_default) { check(TUBE, 1.0 / 50, 0.02, 0.02); }
Test(impact, ball_fine) { check(BALL, 1.0 / 200, 0.005, 0.01); }
Test(impact, ball_default) { check(BALL, 1.0 / 50, 0.02, 0.02); }
/* numerics.preset = fast takes t_c/30 (doc/accuracy.md): 5 % bounds there */
Test(impact, pair_fast_preset) { check(PAIR, 1.0 / 30, 0.05, 0.05); }
Test(impact, plane_fast_preset) { check(PLANE, 1.0 / 30, 0.05, 0.05); }
