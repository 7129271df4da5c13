#include "process.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "export.h"
#include "jet.h"
#include "jet_sample.h"
#include "keys.h"
#include "pile.h"
#include "press.h"
#include "process_report.h"
#include "output.h"
#include "share.h"
#include "stage_note.h"
#include "version.h"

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

void js_process_release(js_sim *sim, js_process_state *ps) {
  js_wall *ball = js_pile_wall(sim, "ball");
  const js_config *cfg = &sim->cfg;
  ps->ball_load_release = ball ? ball->force[2] : 0.0;
  ps->release_ball_z = ball && ball->active ? ball->origin[2] : NAN;
  ps->release = js_pile_compression(sim, ball, ps->pile_weight);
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

/* The process's state, which it gave the run driver it drives (js_process_run). */
static js_process_state *state_of(const js_driver *r) { return r->caller_state; }

/* fall.end = rest: the pile is at rest in the falling frame by the settle's own measure (at
 * least settle.min_time into the fall, kinetic energy per grain below settle.ke_per_grain x
 * m g D). Without gravity and with the ball and tube falling with it, nothing drives it after
 * that: the rest of the fall would only let the stored compression creep (doc/time-to-result.md
 * measures the difference). */
static bool fall_at_rest(const js_sim *sim, const js_process_state *ps) {
  const js_process_config *pc = &sim->cfg.process;
  return sim->step % JS_CHECK_EVERY == 0 && js_sim_time(sim) - ps->stage_start >= pc->settle_min_time &&
         js_pile_kinetic_per_grain(sim) < pc->settle_ke * js_pile_rest_energy_unit(&sim->cfg);
}

static const char *stage_label(const js_driver *r) { return js_stage_name((js_stage)state_of(r)->stage); }

/* The progress line's account of the stage (stage_note.h), with the ETA's memory in note_ctx. */
static void progress_note(const js_driver *r, double steps_per_s, char *buf, size_t len) {
  js_stage_note(&r->sim, state_of(r), r->note_ctx, steps_per_s, buf, len);
}

/* The release and the jet's first sample, L measured from js_jet_reference (L(0) = 0). */
static js_status start_jet(js_driver *r, js_error *err) {
  js_sim *sim = &r->sim;
  js_status st =
      sim->cfg.output.release_state ? js_export_pile_state(r->opt->out_dir, "release", sim, err) : JS_OK;
  if (st != JS_OK) return st;
  js_driver_set_step(r, js_step_rule_scene(sim)); /* the jet's own step from here (forces anew below) */
  js_process_state *ps = state_of(r);
  js_process_release(sim, ps);
  /* run.xdmf's frames in seconds after the release from here on (all of them: it is rewritten) */
  r->clock = (js_snapshot_clock){ps->release_time, "s after the release"};
  st = js_sim_rebuild(sim, err);
  if (st == JS_OK) js_sim_forces_now(sim); /* the first half kick of the jet sees the kicked grains */
  if (st == JS_OK) st = js_jet_sample_reference(sim, &ps->z_meniscus, err);
  if (st == JS_OK) st = js_jet_sample(r, ps, err);
  if (st == JS_OK && sim->cfg.process.jet_snapshots > 0) st = js_jet_sample_snapshot(r, err);
  return st;
}

/* process.start = release: the grains as given are the pile at release (written by a run with
 * output.release_state, with the springs init.history gave them): the jet starts at once. The surface
 * and the pile weight the press would have measured are measured here. */
static js_status start_at_release(js_driver *r, js_error *err) {
  js_sim *sim = &r->sim;
  js_process_state *ps = state_of(r);
  ps->z_surface = js_pile_surface(sim);
  ps->pile_weight = 0;
  for (int i = 0; i < sim->p.n; i++) ps->pile_weight += sim->p.mass[i] * sim->cfg.gravity;
  js_status st = start_jet(r, err);
  if (st == JS_OK) st = js_driver_checkpoint(r, err);
  return st;
}

/* The settle's contacts made softness times softer than the scene's (settle.stiffness_scale), or,
 * with softness 1, the scene's own again once the softened pile has come to rest: the laws derived
 * anew, the preparation's step of those laws, the forces of the state as it stands. */
static js_status soften_settle(js_driver *r, double softness, js_error *err) {
  js_sim *sim = &r->sim;
  js_status st = js_sim_soften(sim, softness, err);
  if (st != JS_OK) return st;
  js_driver_set_step(r,
                     (js_step_rule){sim->d.dt_preparation, sim->cfg.numerics.preparation_damping_velocity});
  js_sim_forces_now(sim);
  if (softness == 1.0) {
    state_of(r)->settle_soft_end_t = js_sim_time(sim);
    if (!r->opt->quiet)
      fprintf(stderr,
              "jetsim: the softened pile came to rest at t = %.6g s: the scene's contacts from here\n",
              js_sim_time(sim));
  }
  return st;
}

/* What a stage records when it ends (its time, steps and kinetic energy are next_stage's), given
 * the time t and the kinetic energy ke in m g D per grain; *stop: the run ends here. */
typedef js_status (*stage_end)(js_driver *r, double t, double ke, bool *stop, js_error *err);
/* How a stage begins, at the step the last one ended. */
typedef js_status (*stage_begin)(js_driver *r, js_error *err);

/* settle: the settled pile's packing; a run that makes a shared pile (share.h) writes it, with its
 * contact histories, and ends */
static js_status end_settle(js_driver *r, double t, double ke, bool *stop, js_error *err) {
  js_process_state *ps = state_of(r);
  ps->settle_end_t = t, ps->settle_end_ke = ke, ps->settle_packing = js_pile_packing_fraction(&r->sim);
  if (!r->opt->quiet) fprintf(stderr, "jetsim: settled packing fraction %.4f\n", ps->settle_packing);
  if (!r->opt->pile_out) return JS_OK;
  *stop = true;
  ps->stage = JS_STAGE_DONE;
  return js_checkpoint_write_grains(r->opt->pile_out, &r->sim, err);
}

/* press: where the ball stands and what the pile stores; the hold keeps the target (the press
 * reached it), or after press.overlap_limit what it reached */
static js_status end_press(js_driver *r, double t, double ke, bool *stop, js_error *err) {
  (void)ke, (void)stop, (void)err;
  js_sim *sim = &r->sim;
  js_process_state *ps = state_of(r);
  js_wall *ball = js_pile_wall(sim, "ball");
  ps->press_end_t = t, ps->press_end_z = ball->origin[2], ps->press_end_load = ball->force[2];
  ps->press_end = js_pile_compression(sim, ball, ps->pile_weight);
  if (ps->press_end_reason == JS_PRESS_ENDED_NONE) ps->press_end_reason = JS_PRESS_ENDED_TARGET;
  ps->hold_overlap = fmin(sim->cfg.process.press_overlap, ps->press_end.overlap_mean);
  if (ps->press_end_reason == JS_PRESS_ENDED_OVERLAP_LIMIT && !r->opt->quiet)
    fprintf(stderr,
            "jetsim: warning: the press stopped at press.overlap_limit (a grain caught between ball and "
            "tube) with a mean overlap of %.3g D, short of press.overlap = %.3g D\n",
            ps->press_end.overlap_mean, sim->cfg.process.press_overlap);
  return JS_OK;
}

/* hold: the ball stops (the overlap hold may have left it moving) */
static js_status end_hold(js_driver *r, double t, double ke, bool *stop, js_error *err) {
  (void)stop, (void)err;
  js_process_state *ps = state_of(r);
  ps->hold_end_t = t, ps->hold_end_ke = ke;
  js_pile_wall(&r->sim, "ball")->velocity[2] = 0.0;
  return JS_OK;
}

static js_status end_fall(js_driver *r, double t, double ke, bool *stop, js_error *err) {
  (void)t, (void)stop, (void)err;
  state_of(r)->fall_end_ke = ke;
  return JS_OK;
}

static js_status begin_press(js_driver *r, js_error *err) {
  return js_press_start(&r->sim, state_of(r), err);
}

static js_status begin_hold(js_driver *r, js_error *err) {
  (void)err;
  js_pile_wall(&r->sim, "ball")->velocity[2] = 0.0;
  return JS_OK;
}

/* fall: the falling frame has no gravity */
static js_status begin_fall(js_driver *r, js_error *err) {
  (void)err;
  set_gravity(&r->sim, 0.0);
  return JS_OK;
}

/* A stage's work before each of its steps: what ends it (next_stage, which also begins the next
 * one), and what it does to the walls. *moved: it ended, or changed how the pile steps, and the
 * loop looks again before stepping. A stage that goes wrong returns an error. */
typedef struct stage_loop stage_loop;
typedef js_status (*stage_work)(stage_loop *l, double t_stage, bool *moved, js_error *err);
static js_status rest_stage(stage_loop *l, double t_stage, bool *moved, js_error *err);
static js_status press_stage(stage_loop *l, double t_stage, bool *moved, js_error *err);
static js_status fall_stage(stage_loop *l, double t_stage, bool *moved, js_error *err);
static js_status jet_stage(stage_loop *l, double t_stage, bool *moved, js_error *err);

/* The process's stages in their order: how each begins, what it does before each step and what
 * ends it, what it records when it ends (NULL: nothing of its own). What its progress line says
 * is stage_note.c's. */
static const struct {
  js_stage stage;
  stage_begin begin;
  stage_work before_step;
  stage_end end;
} STAGES[] = {{JS_STAGE_SETTLE, NULL, rest_stage, end_settle},
              {JS_STAGE_PRESS, begin_press, press_stage, end_press},
              {JS_STAGE_HOLD, begin_hold, rest_stage, end_hold},
              {JS_STAGE_FALL, begin_fall, fall_stage, end_fall},
              {JS_STAGE_JET, start_jet, jet_stage, NULL}};
_Static_assert(sizeof STAGES / sizeof STAGES[0] == JS_STAGE_DONE,
               "a row per stage, in the order of js_stage");

/* Moves to the next stage at the current step: the last one's time, steps and what it records,
 * the next one's beginning, and a checkpoint of the state between them. */
static js_status next_stage(js_driver *r, js_stage next, js_error *err) {
  js_sim *sim = &r->sim;
  js_process_state *ps = state_of(r);
  const js_stage done = (js_stage)ps->stage;
  if (!r->opt->quiet)
    fprintf(stderr, "jetsim: %s ended at t = %.6g s (step %ld)\n", js_stage_name(done), js_sim_time(sim),
            sim->step);
  double t = js_sim_time(sim), ke = js_pile_kinetic_per_grain(sim) / js_pile_rest_energy_unit(&sim->cfg);
  ps->stage_time[done] = t - ps->stage_start;
  ps->stage_steps[done] = (double)sim->step - ps->stage_step0;
  ps->stage_step0 = (double)sim->step;
  bool stop = false;
  js_status st = STAGES[done].end ? STAGES[done].end(r, t, ke, &stop, err) : JS_OK;
  if (st == JS_OK && sim->cfg.output.stage_piles && done != JS_STAGE_JET)
    st = js_export_pile_state(r->opt->out_dir, js_stage_name(done), sim, err);
  if (st != JS_OK || stop) return st;
  ps->stage = next;
  ps->stage_start = t;
  if (next != JS_STAGE_DONE && STAGES[next].begin) st = STAGES[next].begin(r, err);
  if (st == JS_OK && next != JS_STAGE_DONE) st = js_driver_checkpoint(r, err);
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

/* What the stages' work needs besides the run driver, computed once per run. */
struct stage_loop {
  js_driver *r;
  const char *cache; /* where the prepared state goes after the hold (process.cache_dir), or "" */
  double rest_unit;  /* the energy scale of the rest criterion */
  long every_jet, every_jet_snap; /* the jet's sampling and snapshot intervals, in jet steps */
};

/* settle and hold: at rest (kinetic energy per grain under settle.ke_per_grain x m g D, checked
 * every JS_CHECK_EVERY steps after settle.min_time); the hold keeps the stored overlap by its servo */
static js_status rest_stage(stage_loop *l, double t_stage, bool *moved, js_error *err) {
  js_driver *r = l->r;
  js_sim *sim = &r->sim;
  js_process_state *ps = state_of(r);
  const js_process_config *pc = &sim->cfg.process;
  const js_stage stage = (js_stage)ps->stage;
  /* the stored overlap, in overlap mode; after a press ended by the overlap limit (a grain
   * caught at the ball) the ball only follows the pile down (hold_overlap) */
  bool kept = stage != JS_STAGE_HOLD || js_press_servo_step(sim, ps);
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
  bool at_rest = check && js_pile_kinetic_per_grain(sim) < pc->settle_ke * l->rest_unit;
  if (at_rest && soft) return *moved = true, soften_settle(r, 1.0, err);
  bool held_long =
      check && stage == JS_STAGE_HOLD && pc->press_mode == JS_PRESS_OVERLAP && t_stage >= pc->hold_max_time;
  if (at_rest || held_long) {
    *moved = true;
    if (stage == JS_STAGE_HOLD)
      ps->hold_end_reason = at_rest ? JS_HOLD_ENDED_AT_REST : JS_HOLD_ENDED_MAX_TIME;
    if (!at_rest && !r->opt->quiet)
      fprintf(stderr,
              "jetsim: warning: the hold ended at press.hold_max_time = %g s with the overlap kept and the "
              "pile still creeping (kinetic energy per grain %.3g x m g D, at rest below %g)\n",
              pc->hold_max_time, js_pile_kinetic_per_grain(sim) / l->rest_unit, pc->settle_ke);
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
        js_stage_name(stage), pc->settle_max_time, js_pile_kinetic_per_grain(sim) / l->rest_unit,
        pc->settle_ke);
  return JS_OK;
}

/* press: the ball comes down at press.speed (faster under load with press.speed_max) until
 * press.mode's target or press.overlap_limit (js_press_done) */
static js_status press_stage(stage_loop *l, double t_stage, bool *moved, js_error *err) {
  js_sim *sim = &l->r->sim;
  js_process_state *ps = state_of(l->r);
  const js_process_config *pc = &sim->cfg.process;
  if (pc->press_speed_max > pc->press_speed && sim->step % JS_CHECK_EVERY == 0)
    js_press_speed_under_load(sim, ps);
  if (js_press_done(sim, ps)) return *moved = true, next_stage(l->r, JS_STAGE_HOLD, err);
  if (t_stage > pc->press_max_time)
    return js_error_set(err, JS_ERR_NUMERIC,
                        "press not done within press.max_time = %g s (ball load %.3g pile weights)",
                        pc->press_max_time, js_pile_wall(sim, "ball")->force[2] / ps->pile_weight);
  return JS_OK;
}

/* fall: without gravity, the ball and tube falling with the pile, the overlap hold going on,
 * until the pile rests (fall.end = rest, at most fall.max_time) or the whole fall from H */
static js_status fall_stage(stage_loop *l, double t_stage, bool *moved, js_error *err) {
  js_driver *r = l->r;
  js_sim *sim = &r->sim;
  js_process_state *ps = state_of(r);
  const js_process_config *pc = &sim->cfg.process;
  /* the overlap hold goes on through the fall: without gravity the pile, a strongly damped one
   * above all, creeps away from a fixed ball (e = 0.1 on the half scene kept a quarter of the
   * overlap the hold had kept; doc/press-and-jet.md) */
  js_press_servo_step(sim, ps);
  /* a pile still moving after fall.max_time creeps under the servoed ball (e = 0.1 on the
   * half scene): its weight, what the fall relaxes, is well under 1 % of the press's load,
   * and the rest of the fall only squeezed a grain at the ball until press.overlap_limit
   * stopped the servo, and the pile lost a sixth of its overlap (doc/press-and-jet.md) */
  const bool rest = pc->fall_end == JS_FALL_END_REST;
  const double full = js_fall_duration(&sim->cfg);
  const js_fall_ended reason = t_stage >= full - 0.5 * sim->dt                        ? JS_FALL_ENDED_WHOLE
                               : rest && fall_at_rest(sim, ps)                        ? JS_FALL_ENDED_AT_REST
                               : rest && t_stage >= pc->fall_max_time - 0.5 * sim->dt ? JS_FALL_ENDED_MAX_TIME
                                                                                      : JS_FALL_ENDED_NO_FALL;
  if (reason == JS_FALL_ENDED_NO_FALL) return JS_OK; /* not ended yet */
  *moved = true;
  ps->fall_end_reason = full > 0.0 ? reason : JS_FALL_ENDED_NO_FALL;
  if (reason == JS_FALL_ENDED_MAX_TIME && !r->opt->quiet)
    fprintf(stderr,
            "jetsim: warning: the fall ended at fall.max_time = %g s with the pile still moving "
            "(kinetic energy per grain %.3g x m g D, at rest below %g)\n",
            pc->fall_max_time, js_pile_kinetic_per_grain(sim) / l->rest_unit, pc->settle_ke);
  return next_stage(r, JS_STAGE_JET, err);
}

/* jet: jet.time after the release, the tip sampled every jet.interval */
static js_status jet_stage(stage_loop *l, double t_stage, bool *moved, js_error *err) {
  js_driver *r = l->r;
  js_sim *sim = &r->sim;
  long since = lround(t_stage / sim->dt);
  js_status st = JS_OK;
  if (since > 0 && since % l->every_jet == 0) st = js_jet_sample(r, state_of(r), err);
  /* the release's own frame is start_jet's: one frame per time */
  if (st == JS_OK && l->every_jet_snap > 0 && since > 0 && since % l->every_jet_snap == 0)
    st = js_jet_sample_snapshot(r, err);
  if (st == JS_OK && t_stage >= sim->cfg.process.jet_time - 0.5 * sim->dt)
    return *moved = true, next_stage(r, JS_STAGE_DONE, err);
  return st;
}

/* The shared pile this run starts from (share.h), made now by a settle-only run of the base
 * scene when no run has made it yet. That run writes through a file of this process's own: two
 * runs may make the same pile at once, and each renames a whole file of the same bytes. */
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
  snprintf(log, sizeof log, "%s/progress.log", dir); /* the pile's run logs go with its directory */
  remove(log);
  snprintf(log, sizeof log, "%s/thermo.log", dir);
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

/* Where a run starts: a prepared state from process.cache_dir, a shared pile, or its own fill. */
typedef struct {
  char cache[2 * JS_PATH_MAX]; /* the prepared state's path (process.cache_dir), or "" */
  bool cached;                 /* ... and it is there: the run starts after the hold */
  char pile[2 * JS_PATH_MAX];  /* the shared pile it starts from (settle.share_dir), or "" */
  double t_begin, pile_wall;   /* when the run began; spent making the shared pile (0: another run made it) */
  js_step_rule preparation;    /* the preparation's step (numerics.preparation_dt_fraction) */
} run_start;

/* Finds where the run starts (making the shared pile when none is there yet) and the options it
 * opens with (own: opt with the pile and the preparation's step); *stopped: interrupted while
 * making the pile, with nothing of this run yet. */
static js_status find_start(const js_scene *scene, const js_run_options *opt, run_start *s,
                            js_run_options *own, bool *stopped, js_error *err) {
  const js_config *cfg = &scene->cfg;
  memset(s, 0, sizeof *s);
  *own = *opt, *stopped = false;
  js_status st = JS_OK;
  if (cfg->process.cache_dir[0] && !opt->resume && cfg->process.start == JS_START_FILL) {
    st = cache_path(cfg, s->cache, sizeof s->cache, err);
    s->cached = st == JS_OK && access(s->cache, R_OK) == 0;
    if (s->cached && !js_checkpoint_intact(s->cache)) { /* prepared anew, and written again after the hold */
      js_checkpoint_set_aside(s->cache,
                              "the prepared state in process.cache_dir is damaged (its bytes do not "
                              "match its seal): preparing the pile anew");
      s->cached = false;
    }
  }
  s->t_begin = js_clock_s();
  if (st == JS_OK && cfg->process.share_dir[0] && !opt->resume && !s->cached) {
    st = shared_pile(scene, opt, s->pile, sizeof s->pile, stopped, err);
    own->pile = s->pile;
    s->pile_wall = js_clock_s() - s->t_begin;
  }
  /* the preparation's step until the release; a run that starts at the release takes the jet's
   * from the start */
  if (st == JS_OK && cfg->process.start == JS_START_FILL) {
    js_derived d;
    st = js_derive(cfg, &d, err);
    s->preparation = (js_step_rule){d.dt_preparation, cfg->numerics.preparation_damping_velocity};
    own->first_step = &s->preparation;
  }
  return st;
}

/* A run's first moments after its fill (not after a resume): the settle begins, softened
 * (settle.stiffness_scale) when the run filled its own pile; or the jet at once (process.start =
 * release). A run from the prepared state begins at the fall and spent nothing on what it spared. */
static js_status begin(js_driver *r, const run_start *s, js_error *err) {
  js_sim *sim = &r->sim;
  js_process_state *ps = state_of(r);
  const js_config *cfg = &r->scene->cfg;
  js_status st = JS_OK;
  if (!r->opt->resume && !s->cached) {
    ps->stage = JS_STAGE_SETTLE;
    if (s->pile[0])
      r->t0 = s->t_begin; /* the run waited for the shared pile: its fill and wall time hold it */
    ps->fill_wall = js_clock_s() - r->t0; /* from the run's own start, as its wall_seconds */
    if (!r->opt->quiet) {
      char mode[32]; /* as the scene writes it: the key table names every choice */
      js_key_format(cfg, js_key_find("init.mode"), mode, sizeof mode);
      if (s->pile[0])
        fprintf(stderr,
                "jetsim: fill ended: %d grains of the shared pile (init.mode = %s) in %.1f s, %.1f s of "
                "it making the pile\n",
                sim->p.n, mode, ps->fill_wall, s->pile_wall);
      else
        fprintf(stderr, "jetsim: fill ended: %d grains (init.mode = %s) in %.1f s\n", sim->p.n, mode,
                ps->fill_wall);
    }
    if (!s->pile[0] && cfg->process.start == JS_START_FILL && cfg->process.settle_stiffness_scale > 1.0)
      st = soften_settle(r, cfg->process.settle_stiffness_scale, err);
  }
  if (st == JS_OK && !r->opt->resume && cfg->process.start == JS_START_RELEASE) st = start_at_release(r, err);
  if (st == JS_OK && s->cached) {
    ps->fill_wall = 0.0;
    for (int k = JS_STAGE_SETTLE; k <= JS_STAGE_HOLD; k++) ps->stage_wall[k] = 0.0;
  }
  if (st == JS_OK)
    ps->overlap_max_run = fmax(ps->overlap_max_run, sim->stats.max_overlap); /* the first forces */
  return st;
}

/* The stages, one step at a time, until the jet is done or a stop is asked for: each stage's
 * work before each step (STAGES), its wall time charged every step (so that a checkpoint holds
 * it up to date), the largest overlaps of the run and of the jet. */
static js_status run_stages(js_driver *r, const char *cache, js_error *err) {
  js_sim *sim = &r->sim;
  js_process_state *ps = state_of(r);
  const js_process_config *pc = &r->scene->cfg.process;
  js_stage_eta eta; /* the progress lines' ETA */
  js_stage_eta_init(&eta);
  js_status st = JS_OK;
  if (r->opt->eta_from) {
    const char *names[JS_STAGE_DONE];
    for (int k = 0; k < JS_STAGE_DONE; k++) names[k] = js_stage_name((js_stage)k);
    st = js_stage_eta_read(&eta, r->opt->eta_from, names, JS_STAGE_DONE, err);
  }
  r->note = progress_note;
  r->note_ctx = &eta;
  r->stage = stage_label;
  const double dt_jet = sim->d.dt; /* the jet's step (the preparation takes another) */
  stage_loop loop = {r, cache, js_pile_rest_energy_unit(&r->scene->cfg),
                     (long)fmax(1.0, round(pc->jet_interval / dt_jet)),
                     pc->jet_snapshots > 0 ? (long)fmax(1.0, round(pc->jet_snapshots / dt_jet)) : 0};
  double wall_mark = js_clock_s();
  while (st == JS_OK && ps->stage != JS_STAGE_DONE && !r->interrupted) {
    js_stage stage = (js_stage)ps->stage;
    double now = js_clock_s();
    ps->stage_wall[stage] += now - wall_mark;
    wall_mark = now;
    bool moved = false; /* the stage ended, or changed how it steps: look again before stepping */
    st = STAGES[stage].before_step(&loop, js_sim_time(sim) - ps->stage_start, &moved, err);
    if (st != JS_OK || moved) continue;
    st = js_driver_step(r, err);
    if (st == JS_OK) ps->overlap_max_run = fmax(ps->overlap_max_run, sim->stats.max_overlap);
    if (st == JS_OK && stage == JS_STAGE_JET)
      ps->overlap_max_jet = fmax(ps->overlap_max_jet, sim->stats.max_overlap);
  }
  r->note_ctx = NULL; /* eta ends here */
  return st;
}

js_status js_process_run(const js_scene *scene, const js_run_options *opt, js_run_summary *summary,
                         js_error *err) {
  memset(summary, 0, sizeof *summary);
  run_start start;
  js_run_options own;
  bool stopped;
  js_status st = find_start(scene, opt, &start, &own, &stopped, err);
  if (st != JS_OK) return st;
  if (stopped) return summary->interrupted = true, JS_OK; /* nothing of this run yet */
  /* the process's own state, beside the sim's: in each checkpoint as a section the run driver carries,
   * read back by a resume or from a prepared state */
  js_process_state ps;
  js_process_state_init(&ps);
  own.section = (js_checkpoint_section){"process_state", (double *)&ps, JS_PROCESS_STATE_DOUBLES};
  js_driver r;
  st = js_driver_open(&r, scene, &own, start.cached ? start.cache : NULL, err);
  r.caller_state = &ps;
  if (ps.stage >= JS_STAGE_JET) /* resumed after the release */
    r.clock = (js_snapshot_clock){ps.release_time, "s after the release"};
  if (st == JS_OK) st = begin(&r, &start, err);
  if (st == JS_OK) st = run_stages(&r, start.cache, err);
  const js_sim *sim = &r.sim;
  summary->steps = sim->step;
  summary->t_end = js_sim_time(sim);
  summary->n_grains = sim->p.n;
  summary->interrupted = r.interrupted;
  summary->v_jet_early = ps.early.v_max;
  summary->t_v_jet_early = ps.early.t_max;
  summary->wall_s = js_clock_s() - r.t0;
  summary->particle_steps_per_s = (double)(sim->step - r.start_step) * sim->p.n / fmax(summary->wall_s, 1e-9);
  const bool finish = st == JS_OK && !r.interrupted && !own.pile_out;
  if (finish && !own.quiet) js_process_print_costs(sim, &ps, start.cached);
  if (finish) st = js_driver_finish(&r, js_process_write_summary, &ps, err);
  js_driver_close(&r);
  return st;
}
