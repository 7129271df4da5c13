#include "press.h"

#include <math.h>

#include "pile.h"
#include "walls.h"

double js_process_ball_start_z(const js_particles *p, double radius, double clear, double z_min) {
  double z = z_min;
  for (int i = 0; i < p->n; i++) {
    double reach = radius + p->radius[i] + clear, d2 = p->x[i][0] * p->x[i][0] + p->x[i][1] * p->x[i][1];
    if (d2 < reach * reach) z = fmax(z, p->x[i][2] + sqrt(reach * reach - d2));
  }
  return z;
}

/* Starts the press: the ball press.gap D above the settled surface on the axis and clear of
 * every grain under it by as much (the surface is not flat: near the wall a grain can stand
 * higher than the top on the axis), coming down. */
js_status js_press_start(js_sim *sim, js_process_state *ps, js_error *err) {
  const js_config *cfg = &sim->cfg;
  double D = cfg->grain.diameter;
  ps->z_surface = js_pile_surface(sim);
  ps->pile_weight = 0;
  for (int i = 0; i < sim->p.n; i++) ps->pile_weight += sim->p.mass[i] * cfg->gravity;
  js_wall *ball = js_pile_wall(sim, "ball");
  ball->origin[0] = ball->origin[1] = 0.0;
  double clear = cfg->process.press_gap * D;
  ball->origin[2] =
      js_process_ball_start_z(&sim->p, ball->radius, clear, ps->z_surface + clear + ball->radius);
  ball->velocity[2] = -cfg->process.press_speed;
  ball->active = true;
  return js_sim_rebuild(sim, err); /* the ball appeared: new wall lists */
}

/* The press's speed under load (press.speed_max): press.speed while the ball bears at most the
 * pile's weight, then press.speed sqrt(load / pile weight), at most press.speed_max. The inertial
 * number of the shear the ball drives, I = gamma' D sqrt(rho / P), grows with the speed and falls
 * with sqrt of the pressure under the ball: this speed keeps it at its value at the first full load. */
void js_press_speed_under_load(js_sim *sim, const js_process_state *ps) {
  const js_process_config *pc = &sim->cfg.process;
  js_wall *ball = js_pile_wall(sim, "ball");
  double ratio = ps->pile_weight > 0 ? ball->force[2] / ps->pile_weight : 0.0;
  double speed = pc->press_speed * sqrt(fmax(ratio, 1.0));
  ball->velocity[2] = -fmax(pc->press_speed, fmin(speed, pc->press_speed_max));
}

bool js_press_done(js_sim *sim, js_process_state *ps) {
  const js_config *cfg = &sim->cfg;
  js_wall *ball = js_pile_wall(sim, "ball");
  double load = ball->force[2];
  if (isnan(ps->full_load_z) && load >= ps->pile_weight) ps->full_load_z = ball->origin[2];
  if (cfg->process.press_mode == JS_PRESS_FORCE) return load >= cfg->process.press_force * ps->pile_weight;
  if (cfg->process.press_mode == JS_PRESS_OVERLAP) {
    /* stats.max_overlap is delta / R of the grain: half of it is in its diameters */
    if (0.5 * sim->stats.max_overlap >= cfg->process.press_overlap_limit)
      return ps->press_end_reason = JS_PRESS_ENDED_OVERLAP_LIMIT, true;
    return sim->step % JS_CHECK_EVERY == 0 && js_pile_mean_overlap(sim) >= cfg->process.press_overlap &&
           (ps->press_end_reason = JS_PRESS_ENDED_TARGET, true);
  }
  double beyond = cfg->process.press_beyond * cfg->grain.diameter;
  if (cfg->process.press_mode == JS_PRESS_DEPTH)
    return ball->origin[2] - ball->radius <= ps->z_surface - cfg->process.press_depth * ball->radius - beyond;
  /* contact: the first time the ball touches a grain of the outer ring (at the tube wall), the grains
   * fill its lower hemisphere out to the wall; then press.beyond further */
  if (isnan(ps->full_contact_z)) {
    double r_wall = 0.5 * cfg->tube.diameter - 0.75 * cfg->grain.diameter; /* the outer ring */
    for (int c = 0; c < ball->n_cand; c++) {
      int i = ball->cand[c];
      double gap, n[3], r2 = sim->p.x[i][0] * sim->p.x[i][0] + sim->p.x[i][1] * sim->p.x[i][1];
      if (r2 >= r_wall * r_wall && js_wall_gap(ball, sim->p.x[i], sim->p.radius[i], &gap, n) && gap < 0) {
        ps->full_contact_z = ball->origin[2];
        break;
      }
    }
  }
  return !isnan(ps->full_contact_z) && ball->origin[2] <= ps->full_contact_z - beyond;
}

/* Overlap mode, the hold: the ball moves to keep the stored overlap at target (the pile
 * creeps and would otherwise relax away from a fixed ball). The ball moves at a speed
 * proportional to the error, a quarter of press.speed at the edge of the tolerance band, at
 * most press.speed (a stiffer servo hunts: the pile's answer lags the ball), and so comes to
 * rest with the pile. No dead band: a ball that stood still inside the band and started at a
 * quarter of press.speed at its edge kicked the pile at every crossing, and a creeping pile
 * (e = 0.1) never came to rest (doc/press-and-jet.md). Returns whether the overlap is within
 * the tolerance. Called every JS_CHECK_EVERY steps.
 * follow_only (a press ended by press.overlap_limit, a grain caught at the ball): the ball only
 * follows the pile down, to the overlap the press reached, and never backs off, so it cannot
 * hunt around a caught grain; a pile above its target counts as kept. A fixed ball instead let
 * such piles lose nearly all their compression in the hold (doc/press-and-jet.md). */
static bool hold_overlap(js_sim *sim, double target, bool follow_only) {
  const js_process_config *pc = &sim->cfg.process;
  double error = 1.0 - js_pile_mean_overlap(sim) / target; /* > 0: too little */
  double u = error / pc->press_tolerance;
  bool inside = fabs(u) <= 1.0 || (follow_only && u < 0);
  bool blocked = 0.5 * sim->stats.max_overlap >= pc->press_overlap_limit && u > 0;
  if (blocked || (follow_only && u < 0)) u = 0.0; /* never squeeze a caught grain further */
  js_pile_wall(sim, "ball")->velocity[2] = -pc->press_speed * fmax(-1.0, fmin(1.0, 0.25 * u));
  return inside || blocked;
}

/* The servo of the hold and the fall (overlap mode, every JS_CHECK_EVERY steps, once the press has
 * ended). Returns whether the overlap is kept; true where no servo acts this step. */
bool js_press_servo_step(js_sim *sim, const js_process_state *ps) {
  if (sim->cfg.process.press_mode != JS_PRESS_OVERLAP || ps->press_end_reason == JS_PRESS_ENDED_NONE ||
      sim->step % JS_CHECK_EVERY)
    return true;
  return hold_overlap(sim, ps->hold_overlap, ps->press_end_reason == JS_PRESS_ENDED_OVERLAP_LIMIT);
}
