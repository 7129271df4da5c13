#include "process.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "export.h"
#include "jet.h"
#include "keys.h"
#include "pile.h"
#include "press.h"
#include "output.h"
#include "share.h"
#include "version.h"

const char *js_stage_name(js_stage stage) {
  static const char *names[] = {"settle", "press", "hold", "fall", "jet", "done"};
  return stage >= JS_STAGE_SETTLE && stage <= JS_STAGE_DONE ? names[stage] : "?";
}

/* Gravity or a velocity kick changes the total energy by design: the guard's reference
 * follows, and a gain counts as energy the scene supplied. */
static void rebase_energy(js_sim *sim, double before) {
  double after = js_sim_energy(sim).total;
  sim->energy0 += after - before;
  if (after > before) sim->available += after - before;
}

static void set_gravity(js_sim *sim, double g) {
  double before = js_sim_energy(sim).total;
  sim->gravity = g;
  rebase_energy(sim, before);
}

void js_process_release(js_sim *sim) {
  js_process_state *ps = &sim->proc;
  js_wall *ball = js_pile_wall(sim, "ball");
  const js_config *cfg = &sim->cfg;
  ps->ball_load_release = ball ? ball->force[2] : 0.0;
  ps->release = js_pile_compression(sim, ball);
  if (ball) {
    ball->active = false;
    ball->n_cand = 0;
    ball->force[0] = ball->force[1] = ball->force[2] = 0.0;
  }
  double before = js_sim_energy(sim).total;
  ps->v0 = sqrt(2.0 * cfg->gravity * cfg->process.height);
  for (int i = 0; i < sim->p.n; i++) sim->p.v[i][2] -= ps->v0;
  sim->gravity = cfg->gravity;
  rebase_energy(sim, before);
  ps->release_time = js_sim_time(sim);
  ps->stage = JS_STAGE_JET;
  ps->stage_start = ps->release_time;
  js_jet_early_init(&ps->early);
}

/* The process' DBSCAN and axis keys as the tip search takes them (m, grains, m). */
typedef struct {
  double eps;
  int min_pts;
  double axis_radius;
} tip_search;

static tip_search tip_search_of(const js_config *cfg) {
  return (tip_search){cfg->process.dbscan_eps * cfg->grain.diameter, cfg->process.dbscan_min_pts,
                      cfg->process.axis_radius * 0.5 * cfg->tube.diameter};
}

/* The jet's tip now (jet.c) above z_meniscus. */
static js_status find_tip(const js_sim *sim, js_jet_tip *tip, js_error *err) {
  const tip_search ts = tip_search_of(&sim->cfg);
  return js_jet_find_tip(&sim->p, sim->proc.z_meniscus, ts.eps, ts.min_pts, ts.axis_radius, tip, err);
}

static js_status jet_sample(js_runner *r, js_error *err) {
  js_sim *sim = &r->sim;
  js_process_state *ps = &sim->proc;
  const js_config *cfg = &sim->cfg;
  double D = cfg->grain.diameter;
  js_jet_tip tip;
  js_status st = find_tip(sim, &tip, err);
  if (st != JS_OK) return st;
  double t = js_sim_time(sim) - ps->release_time, L = tip.tip_z - ps->z_meniscus;
  double v_jet = t > 0 ? L / t : 0.0;
  js_jet_rule rule = {cfg->process.jet_window, cfg->process.jet_clear * D, cfg->process.jet_min_grains};
  js_jet_early_add(&ps->early, &rule, t, L, tip.jet_grains);
  double e_kin = js_pile_kinetic_per_grain(sim) * sim->p.n;
  if (e_kin > ps->e_kin_peak) ps->e_kin_peak = e_kin, ps->t_e_kin_peak = t;
  double row[JS_JET_COLS] = {
      t, tip.tip_z, L, v_jet, e_kin, (double)sim->stats.n_contacts, (double)tip.jet_grains};
  return js_series_append(&r->jet, row, err);
}

/* A particle snapshot in the jet stage (at release too): snapshots/ and run.xdmf. */
static js_status jet_snapshot(js_runner *r, js_error *err) {
  js_run_progress *pr = r->progress;
  if (pr->n_snapshots >= (int)(sizeof pr->snapshot_times / sizeof(double)))
    return js_error_set(err, JS_ERR_INPUT, "jet.snapshot_interval: too many snapshots");
  pr->snapshot_times[pr->n_snapshots] = js_sim_time(&r->sim);
  js_status st = js_output_snapshot(r->opt->out_dir, &r->sim, pr->n_snapshots, pr->snapshot_times, err);
  pr->n_snapshots++;
  return st;
}

static double fall_duration(const js_config *cfg) {
  if (cfg->process.fall_mode == JS_FALL_SKIP || cfg->process.height <= 0) return 0.0;
  double full = sqrt(2.0 * cfg->process.height / cfg->gravity);
  return cfg->process.fall_mode == JS_FALL_SHORT ? cfg->process.fall_fraction * full : full;
}

/* fall.end = rest: the pile is at rest in the falling frame by the settle's own measure (at
 * least settle.min_time into the fall, kinetic energy per grain below settle.ke_per_grain x
 * m g D). Without gravity and with the ball and tube falling with it, nothing drives it after
 * that: the rest of the fall would only let the stored compression creep (doc/time-to-result.md
 * measures the difference). */
static bool fall_at_rest(const js_sim *sim) {
  const js_process_config *pc = &sim->cfg.process;
  return sim->step % JS_CHECK_EVERY == 0 && js_sim_time(sim) - sim->proc.stage_start >= pc->settle_min_time &&
         js_pile_kinetic_per_grain(sim) < pc->settle_ke * js_pile_mgd(&sim->cfg);
}

/* The progress line's account of the stage: which of the five, and how far from its end
 * condition (or, where the end is a time, an ETA at the current rate). */
static void progress_note(const js_runner *r, double steps_per_s, char *buf, size_t len) {
  const js_sim *sim = &r->sim;
  const js_process_state *ps = &sim->proc;
  const js_process_config *pc = &sim->cfg.process;
  js_stage stage = (js_stage)ps->stage;
  double t_stage = js_sim_time(sim) - ps->stage_start, left = -1; /* s of simulated time to go */
  int n = snprintf(buf, len, "stage %d/5 %s: ", (int)stage + 1, js_stage_name(stage));
  if (n < 0 || (size_t)n >= len) return;
  buf += n, len -= (size_t)n;
  if (stage == JS_STAGE_PRESS && pc->press_mode == JS_PRESS_OVERLAP)
    snprintf(buf, len, "mean overlap %.3g of %.3g D", js_pile_mean_overlap(sim), pc->press_overlap);
  else if (stage == JS_STAGE_PRESS && pc->press_mode == JS_PRESS_FORCE)
    snprintf(buf, len, "ball load %.3g of %.3g pile weights",
             js_pile_wall((js_sim *)sim, "ball")->force[2] / ps->pile_weight, pc->press_force);
  else if (stage == JS_STAGE_PRESS)
    snprintf(buf, len, "ball bottom %.3g D below the surface",
             (ps->z_surface - (js_pile_wall((js_sim *)sim, "ball")->origin[2] - sim->cfg.ball.radius)) /
                 sim->cfg.grain.diameter);
  else if (stage == JS_STAGE_JET)
    left = pc->jet_time - t_stage;
  else if (stage == JS_STAGE_FALL && pc->fall_end == JS_FALL_END_TIME)
    left = fall_duration(&sim->cfg) - t_stage;
  else { /* settle, hold, a fall that ends at rest */
    int k = snprintf(buf, len, "kinetic energy %.3g of %.3g m g D",
                     js_pile_kinetic_per_grain(sim) / js_pile_mgd(&sim->cfg), pc->settle_ke);
    if (stage == JS_STAGE_HOLD && pc->press_mode == JS_PRESS_OVERLAP && k > 0 && (size_t)k < len)
      snprintf(buf + k, len - (size_t)k,
               ", mean overlap %.3g D (%.3g +- %.0f %%), ball %.3g D below the press end",
               js_pile_mean_overlap(sim), ps->hold_overlap, 100 * pc->press_tolerance,
               (ps->press_end_z - js_pile_wall((js_sim *)sim, "ball")->origin[2]) / sim->cfg.grain.diameter);
  }
  if (left >= 0)
    snprintf(buf, len, "%.3g of %.3g ms, ETA %.0f s", 1e3 * t_stage, 1e3 * (t_stage + left),
             left / sim->dt / fmax(steps_per_s, 1e-9));
}

/* output.release_state: the pile as the release finds it, before -V0 (the ball is not a grain and
 * is in neither file), for `process.start = release` and for other codes (doc/validation.md). */
static js_status write_release_state(const js_runner *r, js_error *err) {
  const js_sim *sim = &r->sim;
  const js_config *cfg = &sim->cfg;
  char path[JS_PATH_MAX + 32], what[160];
  snprintf(what, sizeof what, "jetsim %s: the pile at release, t = %.9g s, %d grains", JS_VERSION,
           js_sim_time(sim), sim->p.n);
  if ((size_t)snprintf(path, sizeof path, "%s/release.data", r->opt->out_dir) >= sizeof path)
    return js_error_set(err, JS_ERR_INPUT, "%s: output directory path too long", r->opt->out_dir);
  snprintf(path, sizeof path, "%s/release.csv", r->opt->out_dir);
  js_status st = js_export_csv(path, &sim->p, what, err);
  double lo[3], hi[3];
  js_export_tube_box(&sim->p, cfg, lo, hi);
  snprintf(path, sizeof path, "%s/release.data", r->opt->out_dir);
  if (st == JS_OK) st = js_export_lammps_data(path, &sim->p, cfg->grain.density, lo, hi, what, err);
  return st;
}

/* The release and the jet's first sample, L measured from js_jet_reference (L(0) = 0). */
static js_status start_jet(js_runner *r, js_error *err) {
  js_sim *sim = &r->sim;
  js_status st = sim->cfg.output.release_state ? write_release_state(r, err) : JS_OK;
  if (st != JS_OK) return st;
  js_runner_set_step(r, js_step_rule_jet(sim)); /* the jet's own step from here (forces anew below) */
  js_process_release(sim);
  st = js_sim_rebuild(sim, err);
  if (st == JS_OK) js_sim_forces_now(sim); /* the first half kick of the jet sees the kicked grains */
  const tip_search ts = tip_search_of(&sim->cfg);
  if (st == JS_OK)
    st = js_jet_reference(&sim->p, sim->cfg.grain.diameter, ts.eps, ts.min_pts, ts.axis_radius,
                          &sim->proc.z_meniscus, err);
  if (st == JS_OK) st = jet_sample(r, err);
  if (st == JS_OK && sim->cfg.process.jet_snapshots > 0) st = jet_snapshot(r, err);
  return st;
}

/* process.start = release: the grains as given are the pile at release (written by a run with
 * output.release_state; a file holds no contact history): the jet starts at once. The surface
 * and the pile weight the press would have measured are measured here. */
static js_status start_at_release(js_runner *r, js_error *err) {
  js_sim *sim = &r->sim;
  js_process_state *ps = &sim->proc;
  ps->z_surface = js_pile_surface(sim);
  ps->pile_weight = 0;
  for (int i = 0; i < sim->p.n; i++) ps->pile_weight += sim->p.mass[i] * sim->cfg.gravity;
  js_status st = start_jet(r, err);
  if (st == JS_OK) st = js_runner_checkpoint(r, err);
  return st;
}

/* The settle's contacts made softness times softer than the scene's (settle.stiffness_scale), or,
 * with softness 1, the scene's own again once the softened pile has come to rest: the laws derived
 * anew, the preparation's step of those laws, the forces of the state as it stands. */
static js_status soften_settle(js_runner *r, double softness, js_error *err) {
  js_sim *sim = &r->sim;
  js_status st = js_sim_soften(sim, softness, err);
  if (st != JS_OK) return st;
  js_runner_set_step(r,
                     (js_step_rule){sim->d.dt_preparation, sim->cfg.numerics.preparation_damping_velocity});
  js_sim_forces_now(sim);
  if (softness == 1.0) {
    sim->proc.settle_soft_end_t = js_sim_time(sim);
    if (!r->opt->quiet)
      fprintf(stderr,
              "jetsim: the softened pile came to rest at t = %.6g s: the scene's contacts from here\n",
              js_sim_time(sim));
  }
  return st;
}

/* Moves to the next stage at the current step; checkpoints the end of the last one. */
static js_status next_stage(js_runner *r, js_stage next, js_error *err) {
  js_sim *sim = &r->sim;
  js_process_state *ps = &sim->proc;
  js_status st = JS_OK;
  if (!r->opt->quiet)
    fprintf(stderr, "jetsim: %s ended at t = %.6g s (step %ld)\n", js_stage_name((js_stage)ps->stage),
            js_sim_time(sim), sim->step);
  js_stage done = (js_stage)ps->stage;
  double t = js_sim_time(sim), ke = js_pile_kinetic_per_grain(sim) / js_pile_mgd(&sim->cfg);
  ps->stage_time[done] = t - ps->stage_start;
  ps->stage_steps[done] = (double)sim->step - ps->stage_step0;
  ps->stage_step0 = (double)sim->step;
  js_wall *ball = js_pile_wall(sim, "ball");
  if (done == JS_STAGE_SETTLE) {
    ps->settle_end_t = t, ps->settle_end_ke = ke, ps->settle_packing = js_pile_packing_fraction(sim);
    if (!r->opt->quiet) fprintf(stderr, "jetsim: settled packing fraction %.4f\n", ps->settle_packing);
    if (r->opt->pile_out) { /* a shared pile (share.h), with its contact histories: its run ends here */
      ps->stage = JS_STAGE_DONE;
      return js_checkpoint_write_grains(r->opt->pile_out, sim, err);
    }
  }
  if (done == JS_STAGE_PRESS) {
    ps->press_end_t = t, ps->press_end_z = ball->origin[2], ps->press_end_load = ball->force[2];
    ps->press_end = js_pile_compression(sim, ball);
    if (ps->press_end_reason == 0) ps->press_end_reason = 1;
    /* the hold keeps the target (the press reached it), or after the limit what it reached */
    ps->hold_overlap = fmin(sim->cfg.process.press_overlap, ps->press_end.overlap_mean);
    if (ps->press_end_reason == 2 && !r->opt->quiet)
      fprintf(stderr,
              "jetsim: warning: the press stopped at press.overlap_limit (a grain caught between ball and "
              "tube) with a mean overlap of %.3g D, short of press.overlap = %.3g D\n",
              ps->press_end.overlap_mean, sim->cfg.process.press_overlap);
  }
  if (done == JS_STAGE_FALL) ps->fall_end_ke = ke;
  if (done == JS_STAGE_HOLD) {
    ps->hold_end_t = t, ps->hold_end_ke = ke;
    ball->velocity[2] = 0.0; /* the overlap hold may have left it moving */
  }
  ps->stage = next;
  ps->stage_start = t;
  if (next == JS_STAGE_PRESS) st = js_press_start(&r->sim, err);
  if (next == JS_STAGE_HOLD) js_pile_wall(sim, "ball")->velocity[2] = 0.0;
  if (next == JS_STAGE_FALL) set_gravity(sim, 0.0);
  if (next == JS_STAGE_JET) st = start_jet(r, err);
  if (st == JS_OK && next != JS_STAGE_DONE) st = js_runner_checkpoint(r, err);
  return st;
}

/* The fingerprint: the preparation keys, the engine version and the size of the process state
 * a checkpoint holds (a state from another version or layout is never reused). */
static js_status cache_path(const js_config *cfg, char *path, size_t len, js_error *err) {
  char tag[64];
  snprintf(tag, sizeof tag, "jetsim %s, process state %d\n", JS_VERSION, (int)JS_PROCESS_STATE_DOUBLES);
  unsigned long long h;
  js_status st = js_config_fingerprint(cfg, JS_KEYS_PREPARATION, tag, &h, err);
  if (st == JS_OK) snprintf(path, len, "%s/prepared-%016llx.h5", cfg->process.cache_dir, h);
  return st;
}

typedef struct {
  const js_process_state *ps;
} jet_summary;

static js_status write_summary(hid_t f, const void *ctx, js_error *err) {
  const js_process_state *ps = ((const jet_summary *)ctx)->ps;
  /* every value with its unit (/units); D: grain diameters; W: the pile's weight; m g D: the
   * rest criterion's unit; R: the grain's radius (stats.max_overlap is delta / R) */
  struct {
    const char *name;
    double v;
    const char *unit;
  } a[] = {{"v_jet_early", ps->early.v_max, "m/s"},
           {"t_v_jet_early", ps->early.t_max, "s after release"},
           {"jet_formed", js_jet_formed(&ps->early) ? 1.0 : 0.0, "1: a jet formed, 0: none"},
           {"t_jet_clear", ps->early.t_clear, "s after release"},
           {"v0", ps->v0, "m/s"},
           {"z_surface", ps->z_surface, "m"},
           {"z_meniscus", ps->z_meniscus, "m"},
           {"pile_weight", ps->pile_weight, "N"},
           {"ball_load_release", ps->ball_load_release, "N"},
           {"press_end_overlap_mean", ps->press_end.overlap_mean, "D"},
           {"press_end_overlap_max", ps->press_end.overlap_max, "D"},
           {"press_end_elastic_per_grain", ps->press_end.elastic_per_grain, "J"},
           {"press_end_ball_load", ps->press_end.ball_load, "W (pile weights)"},
           {"press_end_reason", ps->press_end_reason, "1: its target, 2: press.overlap_limit"},
           {"release_overlap_mean", ps->release.overlap_mean, "D"},
           {"release_overlap_max", ps->release.overlap_max, "D"},
           {"release_elastic_per_grain", ps->release.elastic_per_grain, "J"},
           {"release_ball_load", ps->release.ball_load, "W (pile weights)"},
           {"e_kin_peak", ps->e_kin_peak, "J"},
           {"t_e_kin_peak", ps->t_e_kin_peak, "s after release"},
           {"overlap_max_run", ps->overlap_max_run, "R (the grain's radius)"},
           {"overlap_max_jet", ps->overlap_max_jet, "R (the grain's radius)"},
           {"release_time", ps->release_time, "s"},
           {"press_full_load_z", ps->full_load_z, "m"},
           {"press_full_contact_z", ps->full_contact_z, "m"},
           {"settle_end_t", ps->settle_end_t, "s"},
           {"settle_end_ke", ps->settle_end_ke, "m g D per grain"},
           {"settle_packing_fraction", ps->settle_packing, "1"},
           {"settle_soft_end_t", ps->settle_soft_end_t, "s"},
           {"press_end_t", ps->press_end_t, "s"},
           {"press_end_z", ps->press_end_z, "m"},
           {"press_end_load", ps->press_end_load, "N"},
           {"hold_end_t", ps->hold_end_t, "s"},
           {"hold_end_ke", ps->hold_end_ke, "m g D per grain"},
           {"hold_end_reason", ps->hold_end_reason, "1: the pile at rest, 2: press.hold_max_time"},
           {"fall_end_ke", ps->fall_end_ke, "m g D per grain"},
           {"fall_end_reason", ps->fall_end_reason,
            "0: no fall, 1: the pile at rest, 2: fall.max_time, 3: the whole fall"}};
  js_status st = JS_OK;
  for (size_t k = 0; st == JS_OK && k < sizeof a / sizeof a[0]; k++)
    st = js_output_attr_with_unit(f, a[k].name, a[k].v, a[k].unit, err);
  /* the reasons as words too */
  static const char *const press_end[] = {"none", "target", "overlap_limit"},
                           *const hold_end[] = {"none", "at_rest", "hold_max_time"},
                           *const fall_end[] = {"no_fall", "at_rest", "fall_max_time", "whole_fall"};
  const int pr = (int)ps->press_end_reason, hr = (int)ps->hold_end_reason, fr = (int)ps->fall_end_reason;
  if (st == JS_OK) st = js_h5_attr_string(f, "press_end", pr >= 0 && pr <= 2 ? press_end[pr] : "?", err);
  if (st == JS_OK) st = js_h5_attr_string(f, "hold_end", hr >= 0 && hr <= 2 ? hold_end[hr] : "?", err);
  if (st == JS_OK) st = js_h5_attr_string(f, "fall_end", fr >= 0 && fr <= 3 ? fall_end[fr] : "?", err);
  if (st == JS_OK) st = js_output_attr_with_unit(f, "cost_fill_wall_s", ps->fill_wall, "s", err);
  for (int k = JS_STAGE_SETTLE; st == JS_OK && k < JS_STAGE_DONE; k++) {
    const char *stage = js_stage_name((js_stage)k);
    const char *what[3] = {"time", "steps", "wall_s"}, *unit[3] = {"s (simulated)", "steps", "s (wall)"};
    const double v[3] = {ps->stage_time[k], ps->stage_steps[k], ps->stage_wall[k]};
    for (int q = 0; st == JS_OK && q < 3; q++) {
      char name[48];
      snprintf(name, sizeof name, "cost_%s_%s", stage, what[q]);
      st = js_output_attr_with_unit(f, name, v[q], unit[q], err);
    }
  }
  return st;
}

/* One row of the stage table. */
static void cost_row(const char *name, double time, double steps, double wall, double total_wall,
                     bool cached) {
  fprintf(stderr, "jetsim: %-6s %8.3f ms %9.0f %7.1f s %6.1f %%%s\n", name, 1e3 * time, steps, wall,
          total_wall > 0 ? 100.0 * wall / total_wall : 0.0,
          cached ? "  (prepared state from process.cache_dir)" : "");
}

/* The table a user reads at the end of a run: what each stage simulated and cost. */
static void print_stage_costs(const js_sim *sim, bool cached) {
  const js_process_state *ps = &sim->proc;
  double wall = ps->fill_wall, steps = 0, time = 0;
  for (int k = JS_STAGE_SETTLE; k < JS_STAGE_DONE; k++)
    wall += ps->stage_wall[k], steps += ps->stage_steps[k], time += ps->stage_time[k];
  fprintf(
      stderr,
      "jetsim: stage    simulated     steps    wall     share   (dt = %.4g s before the release, %.4g s in "
      "the jet: numerics.preparation_dt_fraction and numerics.dt_fraction of the shortest contact time)\n",
      sim->d.dt_preparation, sim->d.dt);
  cost_row("fill", 0.0, 0.0, ps->fill_wall, wall, cached);
  for (int k = JS_STAGE_SETTLE; k < JS_STAGE_DONE; k++)
    cost_row(js_stage_name((js_stage)k), ps->stage_time[k], ps->stage_steps[k], ps->stage_wall[k], wall,
             cached && k <= JS_STAGE_HOLD);
  fprintf(stderr, "jetsim: total  %8.3f ms %9.0f %7.1f s\n", 1e3 * time, steps, wall);
}

/* The shared pile this run starts from (share.h), made now by a settle-only run of the base
 * scene when no run has made it yet. That run writes through a file of this process's own: two
 * runs may make the same pile at once, and each renames a whole file of the same bytes. */
/* What the stages' work needs besides the runner, computed once per run. */
typedef struct {
  js_runner *r;
  const char *cache; /* where the prepared state goes after the hold (process.cache_dir), or "" */
  double m_g_d;      /* the energy scale of the rest criterion */
  long every_jet, every_jet_snap; /* the jet's sampling and snapshot intervals, in jet steps */
} stage_loop;

/* A stage's work before each of its steps: what ends it (next_stage, which also begins the next
 * one), and what it does to the walls. *moved: it ended, or changed how the pile steps, and the
 * loop looks again before stepping. A stage that goes wrong returns an error. */
typedef js_status (*stage_work)(stage_loop *l, double t_stage, bool *moved, js_error *err);

/* settle and hold: at rest (kinetic energy per grain under settle.ke_per_grain x m g D, checked
 * every JS_CHECK_EVERY steps after settle.min_time); the hold keeps the stored overlap by its servo */
static js_status rest_stage(stage_loop *l, double t_stage, bool *moved, js_error *err) {
  js_runner *r = l->r;
  js_sim *sim = &r->sim;
  js_process_state *ps = &sim->proc;
  const js_process_config *pc = &sim->cfg.process;
  const js_stage stage = (js_stage)ps->stage;
  /* the stored overlap, in overlap mode; after a press ended by the overlap limit (a grain
   * caught at the ball) the ball only follows the pile down (hold_overlap) */
  bool kept = stage != JS_STAGE_HOLD || js_press_servo_step(sim);
  /* a pile that creeps under the servoed ball for good (strong damping, e = 0.1, on a smooth
   * ball) keeps its overlap but never comes to rest: after press.hold_max_time it is released
   * as it is, and marked (doc/press-and-jet.md) */
  /* after a softened settle, the scene's own contacts settle the pile again for at least
   * settle.min_time */
  const bool soft = stage == JS_STAGE_SETTLE && sim->softness > 1.0;
  const double since = stage == JS_STAGE_SETTLE && !soft && !isnan(ps->settle_soft_end_t)
                           ? js_sim_time(sim) - ps->settle_soft_end_t
                           : t_stage;
  bool check = sim->step % JS_CHECK_EVERY == 0 && kept && since >= pc->settle_min_time;
  bool at_rest = check && js_pile_kinetic_per_grain(sim) < pc->settle_ke * l->m_g_d;
  if (at_rest && soft) return *moved = true, soften_settle(r, 1.0, err);
  bool held_long =
      check && stage == JS_STAGE_HOLD && pc->press_mode == JS_PRESS_OVERLAP && t_stage >= pc->hold_max_time;
  if (at_rest || held_long) {
    *moved = true;
    if (stage == JS_STAGE_HOLD) ps->hold_end_reason = at_rest ? 1 : 2;
    if (!at_rest && !r->opt->quiet)
      fprintf(stderr,
              "jetsim: warning: the hold ended at press.hold_max_time = %g s with the overlap kept and the "
              "pile still creeping (kinetic energy per grain %.3g x m g D, at rest below %g)\n",
              pc->hold_max_time, js_pile_kinetic_per_grain(sim) / l->m_g_d, pc->settle_ke);
    js_status st = next_stage(r, stage == JS_STAGE_SETTLE ? JS_STAGE_PRESS : JS_STAGE_FALL, err);
    if (st == JS_OK && stage == JS_STAGE_HOLD && l->cache[0]) st = js_make_dirs(pc->cache_dir, err);
    if (st == JS_OK && stage == JS_STAGE_HOLD && l->cache[0])
      st = js_checkpoint_write_path(l->cache, sim, r->all, 1, r->progress, err);
    return st;
  }
  if (t_stage > pc->settle_max_time)
    return js_error_set(
        err, JS_ERR_NUMERIC,
        "%s did not come to rest within settle.max_time = %g s (kinetic energy per grain %.3g "
        "x m g D, threshold %g)",
        js_stage_name(stage), pc->settle_max_time, js_pile_kinetic_per_grain(sim) / l->m_g_d, pc->settle_ke);
  return JS_OK;
}

/* press: the ball comes down at press.speed (faster under load with press.speed_max) until
 * press.mode's target or press.overlap_limit (js_press_done) */
static js_status press_stage(stage_loop *l, double t_stage, bool *moved, js_error *err) {
  js_sim *sim = &l->r->sim;
  const js_process_config *pc = &sim->cfg.process;
  if (pc->press_speed_max > pc->press_speed && sim->step % JS_CHECK_EVERY == 0)
    js_press_speed_under_load(sim);
  if (js_press_done(sim)) return *moved = true, next_stage(l->r, JS_STAGE_HOLD, err);
  if (t_stage > pc->press_max_time)
    return js_error_set(err, JS_ERR_NUMERIC,
                        "press not done within press.max_time = %g s (ball load %.3g pile weights)",
                        pc->press_max_time, js_pile_wall(sim, "ball")->force[2] / sim->proc.pile_weight);
  return JS_OK;
}

/* fall: without gravity, the ball and tube falling with the pile, the overlap hold going on,
 * until the pile rests (fall.end = rest, at most fall.max_time) or the whole fall from H */
static js_status fall_stage(stage_loop *l, double t_stage, bool *moved, js_error *err) {
  js_runner *r = l->r;
  js_sim *sim = &r->sim;
  const js_process_config *pc = &sim->cfg.process;
  /* the overlap hold goes on through the fall: without gravity the pile, a strongly damped one
   * above all, creeps away from a fixed ball (e = 0.1 on the half scene kept a quarter of the
   * overlap the hold had kept; doc/press-and-jet.md) */
  js_press_servo_step(sim);
  /* a pile still moving after fall.max_time creeps under the servoed ball (e = 0.1 on the
   * half scene): its weight, what the fall relaxes, is well under 1 % of the press's load,
   * and the rest of the fall only squeezed a grain at the ball until press.overlap_limit
   * stopped the servo, and the pile lost a sixth of its overlap (doc/press-and-jet.md) */
  const bool rest = pc->fall_end == JS_FALL_END_REST;
  const double full = fall_duration(&sim->cfg);
  const int reason = t_stage >= full - 0.5 * sim->dt                        ? 3
                     : rest && fall_at_rest(sim)                            ? 1
                     : rest && t_stage >= pc->fall_max_time - 0.5 * sim->dt ? 2
                                                                            : 0;
  if (!reason) return JS_OK;
  *moved = true;
  sim->proc.fall_end_reason = full > 0.0 ? reason : 0;
  if (reason == 2 && !r->opt->quiet)
    fprintf(stderr,
            "jetsim: warning: the fall ended at fall.max_time = %g s with the pile still moving "
            "(kinetic energy per grain %.3g x m g D, at rest below %g)\n",
            pc->fall_max_time, js_pile_kinetic_per_grain(sim) / l->m_g_d, pc->settle_ke);
  return next_stage(r, JS_STAGE_JET, err);
}

/* jet: jet.time after the release, the tip sampled every jet.interval */
static js_status jet_stage(stage_loop *l, double t_stage, bool *moved, js_error *err) {
  js_runner *r = l->r;
  js_sim *sim = &r->sim;
  long since = lround(t_stage / sim->dt);
  js_status st = JS_OK;
  if (since > 0 && since % l->every_jet == 0) st = jet_sample(r, err);
  if (st == JS_OK && l->every_jet_snap > 0 && since % l->every_jet_snap == 0) st = jet_snapshot(r, err);
  if (st == JS_OK && t_stage >= sim->cfg.process.jet_time - 0.5 * sim->dt)
    return *moved = true, next_stage(r, JS_STAGE_DONE, err);
  return st;
}

/* The process's stages in their order: how each begins is next_stage's, what it does before each
 * step and what ends it is its work here, what its progress line says is progress_note's. */
static const struct {
  js_stage stage;
  stage_work before_step;
} STAGES[] = {{JS_STAGE_SETTLE, rest_stage},
              {JS_STAGE_PRESS, press_stage},
              {JS_STAGE_HOLD, rest_stage},
              {JS_STAGE_FALL, fall_stage},
              {JS_STAGE_JET, jet_stage}};
_Static_assert(sizeof STAGES / sizeof STAGES[0] == JS_STAGE_DONE,
               "a row per stage, in the order of js_stage");

static js_status shared_pile(const js_scene *scene, const js_run_options *opt, char *path, size_t len,
                             bool *interrupted, js_error *err) {
  *interrupted = false;
  const js_config *cfg = &scene->cfg;
  js_scene base;
  js_status st = js_share_open_base(scene, &base, err);
  if (st != JS_OK) return js_error_prefix(err, "settle.share_dir, the shared pile's scene"), st;
  st = js_share_pile_path(scene, &base.cfg, path, len, err);
  if (st == JS_OK) st = js_make_dirs(cfg->process.share_dir, err);
  if (st == JS_OK && access(path, R_OK) == 0 && !js_checkpoint_intact(path))
    js_checkpoint_set_aside(path,
                            "the shared pile is damaged (its bytes do not match its seal): settling it anew");
  if (st != JS_OK || access(path, R_OK) == 0) return js_scene_free(&base), st;
  char own[2 * JS_PATH_MAX + 32], dir[2 * JS_PATH_MAX + 32];
  snprintf(own, sizeof own, "%s.%ld", path, (long)getpid());
  snprintf(dir, sizeof dir, "%s.%ld.d", path, (long)getpid()); /* for a stop's checkpoint alone */
  if (!opt->quiet) fprintf(stderr, "jetsim: settling the shared pile %s (the scene file's material)\n", path);
  js_run_options o = {.out_dir = dir, .quiet = opt->quiet, .stop = opt->stop, .pile_out = own};
  js_run_summary sum;
  st = js_process_run(&base, &o, &sum, err);
  js_scene_free(&base);
  js_checkpoint_remove_all(dir);
  char log[sizeof dir + 16];
  snprintf(log, sizeof log, "%s/progress.log", dir); /* the pile's run log goes with its directory */
  remove(log);
  rmdir(dir);
  *interrupted = st == JS_OK && sum.interrupted;
  if (st != JS_OK) js_error_prefix(err, "settle.share_dir, settling the shared pile %s", path);
  if (st != JS_OK || *interrupted) return remove(own), st;
  if (rename(own, path) != 0) {
    int e = errno;
    remove(own);
    return js_error_set(err, JS_ERR_IO, "%s: cannot rename to %s: %s", own, path, strerror(e));
  }
  if (!opt->quiet) fprintf(stderr, "jetsim: shared pile written in %.1f s: %s\n", sum.wall_s, path);
  return JS_OK;
}

js_status js_process_run(const js_scene *scene, const js_run_options *opt, js_run_summary *summary,
                         js_error *err) {
  memset(summary, 0, sizeof *summary);
  const js_config *cfg = &scene->cfg;
  char cache[2 * JS_PATH_MAX] = "";
  bool cached = false;
  js_status st = JS_OK;
  if (cfg->process.cache_dir[0] && !opt->resume && cfg->process.start == JS_START_FILL) {
    st = cache_path(cfg, cache, sizeof cache, err);
    cached = st == JS_OK && access(cache, R_OK) == 0;
    if (cached && !js_checkpoint_intact(cache)) { /* prepared anew, and written again after the hold */
      js_checkpoint_set_aside(cache, "the prepared state in process.cache_dir is damaged (its bytes do not "
                                     "match its seal): preparing the pile anew");
      cached = false;
    }
  }
  const double t_begin = js_clock_s();
  double pile_wall = 0.0; /* spent here making the shared pile (0 when another run made it) */
  char pile[2 * JS_PATH_MAX] = "";
  js_run_options own = *opt; /* with the shared pile to start from */
  if (st == JS_OK && cfg->process.share_dir[0] && !opt->resume && !cached) {
    bool stopped = false;
    st = shared_pile(scene, opt, pile, sizeof pile, &stopped, err);
    if (st == JS_OK && stopped) return summary->interrupted = true, JS_OK; /* nothing of this run yet */
    own.pile = pile;
    pile_wall = js_clock_s() - t_begin;
  }
  if (st != JS_OK) return st;
  /* the preparation's step (numerics.preparation_dt_fraction) until the release; a run that starts
   * at the release takes the jet's from the start */
  js_step_rule preparation;
  if (cfg->process.start == JS_START_FILL) {
    js_derived d;
    st = js_derive(cfg, &d, err);
    if (st != JS_OK) return st;
    preparation = (js_step_rule){d.dt_preparation, cfg->numerics.preparation_damping_velocity};
    own.first_step = &preparation;
  }
  opt = &own;
  js_runner r;
  st = js_runner_open(&r, scene, opt, cached ? cache : NULL, err);
  js_sim *sim = &r.sim;
  js_process_state *ps = &sim->proc;
  if (st == JS_OK && !opt->resume && !cached) {
    ps->stage = JS_STAGE_SETTLE;
    if (pile[0]) r.t0 = t_begin; /* the run waited for the shared pile: its fill and wall time hold it */
    ps->fill_wall = js_clock_s() - r.t0; /* from the run's own start, as its wall_seconds */
    if (!opt->quiet) {
      char mode[32]; /* as the scene writes it: the key table names every choice */
      js_key_format(cfg, js_key_find("init.mode"), mode, sizeof mode);
      if (pile[0])
        fprintf(stderr,
                "jetsim: fill ended: %d grains of the shared pile (init.mode = %s) in %.1f s, %.1f s of "
                "it making the pile\n",
                sim->p.n, mode, ps->fill_wall, pile_wall);
      else
        fprintf(stderr, "jetsim: fill ended: %d grains (init.mode = %s) in %.1f s\n", sim->p.n, mode,
                ps->fill_wall);
    }
    /* a pile the run fills itself first settles with softened contacts (settle.stiffness_scale) */
    if (!pile[0] && cfg->process.start == JS_START_FILL && cfg->process.settle_stiffness_scale > 1.0)
      st = soften_settle(&r, cfg->process.settle_stiffness_scale, err);
  }
  if (st == JS_OK && !opt->resume && cfg->process.start == JS_START_RELEASE) st = start_at_release(&r, err);
  if (st == JS_OK && cached) { /* this run spent no wall time on what the cache spared */
    ps->fill_wall = 0.0;
    for (int k = JS_STAGE_SETTLE; k <= JS_STAGE_HOLD; k++) ps->stage_wall[k] = 0.0;
  }
  if (st == JS_OK)
    ps->overlap_max_run = fmax(ps->overlap_max_run, sim->stats.max_overlap); /* the first forces */
  r.note = progress_note;
  const js_process_config *pc = &cfg->process;
  double wall_mark = js_clock_s();
  double m_g_d = js_pile_mgd(cfg);
  /* after a failed open there is no time step (dt = 0): nothing below runs, but no (long)inf either */
  const double dt_jet = sim->d.dt; /* the jet's step (the preparation may take another) */
  long every_jet = st == JS_OK ? (long)fmax(1.0, round(pc->jet_interval / dt_jet)) : 1;
  long every_jet_snap =
      st == JS_OK && pc->jet_snapshots > 0 ? (long)fmax(1.0, round(pc->jet_snapshots / dt_jet)) : 0;
  stage_loop loop = {&r, cache, m_g_d, every_jet, every_jet_snap};
  while (st == JS_OK && ps->stage != JS_STAGE_DONE && !r.interrupted) {
    js_stage stage = (js_stage)ps->stage;
    double now = js_clock_s(); /* charged every step, so that a checkpoint holds it up to date */
    ps->stage_wall[stage] += now - wall_mark;
    wall_mark = now;
    bool moved = false; /* the stage ended, or changed how it steps: look again before stepping */
    st = STAGES[stage].before_step(&loop, js_sim_time(sim) - ps->stage_start, &moved, err);
    if (st != JS_OK || moved) continue;
    st = js_runner_step(&r, err);
    if (st == JS_OK) ps->overlap_max_run = fmax(ps->overlap_max_run, sim->stats.max_overlap);
    if (st == JS_OK && stage == JS_STAGE_JET)
      ps->overlap_max_jet = fmax(ps->overlap_max_jet, sim->stats.max_overlap);
  }
  summary->steps = sim->step;
  summary->t_end = js_sim_time(sim);
  summary->n_grains = sim->p.n;
  summary->interrupted = r.interrupted;
  summary->v_jet_early = ps->early.v_max;
  summary->t_v_jet_early = ps->early.t_max;
  summary->wall_s = js_clock_s() - r.t0;
  summary->particle_steps_per_s = (double)(sim->step - r.start_step) * sim->p.n / fmax(summary->wall_s, 1e-9);
  jet_summary js = {ps};
  const bool finish = st == JS_OK && !r.interrupted && !opt->pile_out;
  if (finish && !opt->quiet) print_stage_costs(sim, cached);
  if (finish) st = js_runner_finish(&r, write_summary, &js, err);
  js_runner_close(&r);
  return st;
}
