/* One grain caught in the wedge between the pressing ball and the tube wall (doc/press-and-jet.md,
 * "A grain caught by the ball"). The grain touches the wall and the ball below its equator, the
 * ball comes down. The wedge between the wall and the ball's tangent plane at the contact has
 * the angle theta of the contact below the equator, cos(theta) = (R_t - r) / (R_b + r): 34.5 deg
 * here (the test-process scene's tube and ball).
 * - With friction mu on both faces a wedge holds a body when theta < 2 atan(mu) (53 deg for
 *   mu = 0.5): rolling on one face is slipping on the other. Measured here, the grain is dragged
 *   down the wall at about 0.6 of the ball's speed, so the ball presses into it further with
 *   every micrometre it travels: the overlap grows with the travel (0.012 R per 10 um), until
 *   the press's overlap limit stops the ball with the pile's compression not yet stored.
 * - On a smooth ball nothing balances the wall friction's torque but the rolling friction, so
 *   the grain rolls down the wall ahead of the ball: its overlap stays at the onset's 5e-4 R,
 *   whatever the travel. */

#include <criterion/criterion.h>
#include <math.h>

#include "helpers.h"

static const double R_TUBE = 0.8e-3, R_BALL = 0.75e-3, BALL_SPEED = 0.02; /* m, m, m/s */
static const double TRAVEL = 40e-6; /* m the ball comes down: 0.4 of the grain's radius */

typedef struct {
  double max_overlap; /* grain-ball, over the run, in grain radii */
  double descent;     /* m the grain moved down */
} wedge_result;

static wedge_result press_into_wedge(double ball_friction) {
  js_config cfg;
  th_config_bare(&cfg);
  cfg.gravity = 9.81;
  cfg.grain.mat.friction = 0.5; /* the tube's too: wall.* defaults to the grain's */
  cfg.grain.mat.rolling_friction = 0.01;
  cfg.tube.enabled = true;
  cfg.tube.bottom = false;
  cfg.tube.diameter = 2 * R_TUBE;
  cfg.tube.bottom_z = -5e-3;
  cfg.tube.length = 10e-3;
  cfg.ball.enabled = true;
  cfg.ball.radius = R_BALL;
  cfg.ball.center_z = 0.0;
  cfg.ball.velocity_z = -BALL_SPEED;
  cfg.ball.friction = ball_friction;
  const double r = 0.5 * cfg.grain.diameter;
  const double rho = R_TUBE - r; /* touching the wall */
  double x[1][3] = {{rho, 0, -sqrt((R_BALL + r) * (R_BALL + r) - rho * rho)}}, v[1][3] = {{0, 0, 0}};
  js_sim sim;
  th_sim_with(&sim, &cfg, 1, x, v, NULL);
  const js_wall *ball = &sim.walls.w[sim.walls.n - 1];
  cr_assert_eq(ball->law, JS_LAW_BALL, "the ball is the last wall and follows the ball's law");
  wedge_result res = {0, 0};
  js_error err = {0};
  const long steps = (long)ceil(TRAVEL / BALL_SPEED / sim.dt);
  for (long s = 0; s < steps; s++) {
    cr_assert_eq(js_sim_step(&sim, &err), JS_OK, "%s", err.msg);
    double gap, n[3];
    if (js_wall_gap(ball, sim.p.x[0], sim.p.radius[0], &gap, n))
      res.max_overlap = fmax(res.max_overlap, -gap / r);
  }
  res.descent = x[0][2] - sim.p.x[0][2];
  js_sim_free(&sim);
  return res;
}

TestSuite(wedge, .init = th_fp_traps);

Test(wedge, a_ball_with_friction_presses_into_the_caught_grain) {
  wedge_result w = press_into_wedge(NAN); /* 'grain': mu = 0.5 */
  cr_log_info("ball with friction: largest overlap %.4f R, the grain went down %.3g of the ball's travel",
              w.max_overlap, w.descent / TRAVEL);
  cr_expect(w.descent < 0.8 * TRAVEL, "the grain went down %.3g um of the ball's %.3g um: it kept ahead",
            1e6 * w.descent, 1e6 * TRAVEL);
  cr_expect(w.max_overlap > 0.03, "largest overlap %.4f R: the ball did not press into the grain",
            w.max_overlap);
}

Test(wedge, a_grain_caught_by_a_smooth_ball_rolls_out_ahead_of_it) {
  wedge_result w = press_into_wedge(0.0);
  cr_log_info("smooth ball: largest overlap %.2e R, the grain went down %.3g of the ball's travel",
              w.max_overlap, w.descent / TRAVEL);
  cr_expect(w.descent > TRAVEL, "the grain went down %.3g um of the ball's %.3g um: held in the wedge",
            1e6 * w.descent, 1e6 * TRAVEL);
  cr_expect(w.max_overlap < 0.003, "largest overlap %.4f R: the ball pressed into the grain", w.max_overlap);
}
