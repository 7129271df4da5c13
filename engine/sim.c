#include "sim.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "history_file.h"
#include "init.h"
#include "memory.h"
#include "air.h"
#include "contact.h"

static js_status setup(js_sim *sim, const js_config *cfg, int n, js_error *err) {
  memset(sim, 0, sizeof *sim);
  sim->cfg = *cfg;
  js_status st = js_memory_check(n, err); /* before anything is allocated */
  if (st == JS_OK) st = js_derive(cfg, &sim->d, err);
  if (st != JS_OK) return st;
  sim->eff = js_effects_of(&sim->d.grain_grain, cfg);
  sim->wall_eff[JS_LAW_WALL] = js_effects_of(&sim->d.grain_wall, cfg);
  sim->wall_eff[JS_LAW_BALL] = js_effects_of(&sim->d.grain_ball, cfg);
  sim->pair_kernel = js_pair_kernel_select(sim->eff);
  sim->dt = sim->d.dt;
  sim->damping = cfg->numerics.damping_velocity;
  sim->softness = 1.0;
  sim->gravity = cfg->gravity;
  sim->skin = cfg->numerics.skin * 2 * sim->d.r_max;
  js_walls_from_config(&sim->walls, cfg);
  st = js_particles_alloc(&sim->p, n, err);
  if (st == JS_OK)
    st = js_neighbors_alloc(&sim->nb, n, sim->eff.tangential || cfg->numerics.impact_correction, err);
  sim->nb.apart_springs_until_rebuild = cfg->contact.apart_springs == JS_APART_UNTIL_REBUILD;
  if (st == JS_OK) st = js_walls_alloc(&sim->walls, n, js_walls_need_history(&sim->d, cfg), err);
  if (st != JS_OK) return st;
  sim->old_of_new = malloc((size_t)(n > 0 ? n : 1) * sizeof(int));
  if (!sim->old_of_new) return js_error_set(err, JS_ERR_NOMEM, "out of memory");
  return JS_OK;
}

js_status js_sim_create_empty(js_sim *sim, const js_config *cfg, int n_grains, js_error *err) {
  return setup(sim, cfg, n_grains, err);
}

js_status js_sim_create_stepping(js_sim *sim, const js_config *cfg, const js_step_rule *rule, js_error *err) {
  int n;
  memset(sim, 0, sizeof *sim);
  js_status st = js_init_count(cfg, &n, err);
  if (st == JS_OK) st = setup(sim, cfg, n, err);
  if (st == JS_OK && rule) sim->dt = rule->dt, sim->damping = rule->damping;
  if (st == JS_OK) st = js_init_fill(cfg, &sim->p, err);
  if (st == JS_OK) st = js_sim_rebuild(sim, err);
  if (st == JS_OK && cfg->init.history[0]) { /* the springs before the first forces, which use them */
    char path[2 * JS_PATH_MAX];
    js_init_path(cfg, cfg->init.history, path, sizeof path);
    st = js_history_apply(path, &sim->p, &sim->nb, &sim->walls, err);
  }
  if (st == JS_OK) js_sim_begin(sim);
  return st;
}

js_status js_sim_create(js_sim *sim, const js_config *cfg, js_error *err) {
  return js_sim_create_stepping(sim, cfg, NULL, err);
}

/* Energy the scene can release, and a floor for quiet scenes (1 % of lifting every grain by
 * one diameter at 1 m/s^2), against which the guard measures a gain. */
static void energy_reference(js_sim *sim) {
  js_energy e = js_sim_energy(sim);
  double zmin = HUGE_VAL, mass = 0.0;
  for (int i = 0; i < sim->p.n; i++) {
    if (sim->p.x[i][2] < zmin) zmin = sim->p.x[i][2];
    mass += sim->p.mass[i];
  }
  if (sim->p.n == 0) zmin = 0.0;
  sim->energy0 = e.total;
  sim->available = e.kinetic + e.rotational + e.elastic + e.potential - mass * sim->gravity * zmin;
  sim->energy_floor = 0.01 * mass * (sim->cfg.gravity + 1.0) * 2.0 * sim->d.r_mean;
}

static void forces(js_sim *sim, bool advance, bool kick);

void js_sim_begin(js_sim *sim) {
  js_sim_forces_now(sim);
  energy_reference(sim);
}

js_status js_sim_start(js_sim *sim, js_error *err) {
  js_status st = js_sim_rebuild(sim, err);
  if (st == JS_OK) js_sim_begin(sim);
  return st;
}

void js_sim_free(js_sim *sim) {
  js_particles_free(&sim->p);
  js_neighbors_free(&sim->nb);
  js_walls_free(&sim->walls);
  free(sim->old_of_new);
  sim->old_of_new = NULL;
}

js_status js_sim_rebuild(js_sim *sim, js_error *err) {
  int every = sim->cfg.numerics.sort_every;
  bool sort = every > 0 && sim->nb.rebuilds % every == 0;
  void *extra[JS_MAX_WALLS];
  size_t extra_size[JS_MAX_WALLS];
  int n_extra = 0;
  for (int k = 0; k < sim->walls.n; k++)
    if (sim->walls.w[k].hist) {
      extra_size[n_extra] = sizeof(js_pair_history);
      extra[n_extra++] = sim->walls.w[k].hist;
    }
  const js_reorder reorder = {sort, n_extra, extra, extra_size, sim->old_of_new};
  js_status st = js_neighbors_build(&sim->nb, &sim->p, sim->skin, sim->d.r_max, &reorder, err);
  if (st == JS_OK) js_walls_build(&sim->walls, sim->p.x, sim->p.radius, sim->p.n, sim->skin, false);
  return st;
}

static void kick_range(js_particles *p, double dt, int lo, int hi);

/* What each block of grains does in the kernel's parallel region after its pair forces: its walls'
 * contacts, and (kick) the step's second half kick. */
typedef struct {
  js_sim *sim;
  const js_contact_ctx *walls; /* indexed by js_wall_law */
  bool kick;
  js_wall_stats *stats; /* one per block */
} block_tail;

static void block_tail_fn(void *ctx, int lo, int hi, int thread) {
  block_tail *c = ctx;
  js_sim *sim = c->sim;
  js_walls_force_block(&sim->walls, &sim->p, sim->wall_eff, c->walls, lo, hi, &c->stats[thread]);
  if (sim->cfg.air.enabled) js_air_drag_block(&sim->cfg.air, &sim->p, lo, hi); /* each grain alone */
  if (c->kick) kick_range(&sim->p, sim->dt, lo, hi);
}

/* advance: whether the tangential springs grow by this step's slip and are kept (not at an evaluation
 * that does not step: js_sim_forces_now);
 * kick: the second half kick follows in the same parallel region, each block's grains once their
 * forces are complete (pairs, then the walls in order, as for one thread: the same bits) */
static void forces(js_sim *sim, bool advance, bool kick) {
  js_contact_stats stats = {.n_contacts = 0, .max_overlap = 0.0, .max_overlap_grain = -1};
  const bool limit_force = sim->cfg.contact.limit_force, correct = sim->cfg.numerics.impact_correction;
  const double dt_history = advance ? sim->dt : 0.0;
  /* the batch pays where most listed pairs touch and costs where most are apart (doc/engine.md) */
  const bool batch = sim->cfg.numerics.batch && sim->pair_touch_share >= sim->cfg.numerics.batch_min_share;
  const js_contact_ctx pairs = {
      &sim->d.grain_grain, &sim->d.pp_mean, limit_force, correct, sim->dt, dt_history, batch};
  const js_contact_ctx walls[JS_N_WALL_LAWS] = {
      [JS_LAW_WALL] = {&sim->d.grain_wall, &sim->d.pw_mean, limit_force, correct, sim->dt, dt_history, false},
      [JS_LAW_BALL] = {&sim->d.grain_ball, &sim->d.pw_mean, limit_force, correct, sim->dt, dt_history,
                       false}};
  const int blocks = js_pair_kernel_threads(sim->p.n);
  js_wall_stats per_block[blocks];
  for (int b = 0; b < blocks; b++) per_block[b] = (js_wall_stats){0, 0.0, -1, -1, -1};
  block_tail tail_ctx = {sim, walls, kick, per_block};
  const js_block_tail tail = {block_tail_fn, &tail_ctx};
  sim->pair_kernel(&sim->nb, &sim->p, &pairs, sim->gravity, &stats, &tail);
  sim->pair_touch_share = sim->nb.n_pairs > 0 ? (double)stats.n_contacts / sim->nb.n_pairs : 0.0;
  js_walls_totals(&sim->walls, walls);
  js_wall_stats best = {0, 0.0, -1, -1, -1};
  for (int b = 0; b < blocks; b++) js_wall_stats_merge(&stats, &best, &per_block[b]);
  sim->stats = stats;
}

void js_sim_forces(js_sim *sim) { forces(sim, true, false); }

void js_sim_forces_now(js_sim *sim) {
  memcpy(sim->p.vp, sim->p.v, (size_t)sim->p.n * sizeof(js_vec3));
  memcpy(sim->p.wp, sim->p.w, (size_t)sim->p.n * sizeof(js_vec3));
  forces(sim, false, false);
}

/* The first half kick and the drift: v += dt/2 F/m, w += dt/2 T/I, x += dt v, and the
 * velocities the next force evaluation sees: predicted, v(n+1/2) + dt/2 a(n) (the full-step
 * velocity up to the change of force within the step), or the half-step velocity as LIGGGHTS
 * uses. Returns the largest squared displacement since the last list build. Local restrict
 * pointers: the arrays never overlap, and without them every store reloads the others. */
static double kick_drift(js_particles *p, double dt, bool predict) {
  const int n = p->n;
  const double h = 0.5 * dt, hp = predict ? h : 0.0;
  double *restrict x = &p->x[0][0], *restrict v = &p->v[0][0], *restrict w = &p->w[0][0];
  double *restrict vp = &p->vp[0][0], *restrict wp = &p->wp[0][0];
  const double *restrict f = &p->f[0][0], *restrict t = &p->t[0][0], *restrict xr = &p->x_ref[0][0];
  const double *restrict im = p->inv_mass, *restrict ii = p->inv_inertia;
  double max_d2 = 0.0;
#pragma omp parallel for schedule(static) reduction(max : max_d2) if (n > JS_OMP_MIN)
  for (int i = 0; i < n; i++) {
    /* components written out: a 3-long inner loop compiled to more instructions (callgrind) */
    const int e = 3 * i;
    const double a0 = f[e] * im[i], a1 = f[e + 1] * im[i], a2 = f[e + 2] * im[i];
    const double b0 = t[e] * ii[i], b1 = t[e + 1] * ii[i], b2 = t[e + 2] * ii[i];
    const double v0 = v[e] + h * a0, v1 = v[e + 1] + h * a1, v2 = v[e + 2] + h * a2;
    const double w0 = w[e] + h * b0, w1 = w[e + 1] + h * b1, w2 = w[e + 2] + h * b2;
    v[e] = v0, v[e + 1] = v1, v[e + 2] = v2;
    w[e] = w0, w[e + 1] = w1, w[e + 2] = w2;
    vp[e] = v0 + hp * a0, vp[e + 1] = v1 + hp * a1, vp[e + 2] = v2 + hp * a2;
    wp[e] = w0 + hp * b0, wp[e + 1] = w1 + hp * b1, wp[e + 2] = w2 + hp * b2;
    const double x0 = x[e] + dt * v0, x1 = x[e + 1] + dt * v1, x2 = x[e + 2] + dt * v2;
    x[e] = x0, x[e + 1] = x1, x[e + 2] = x2;
    const double d0 = x0 - xr[e], d1 = x1 - xr[e + 1], dd2 = x2 - xr[e + 2];
    const double d2 = d0 * d0 + d1 * d1 + dd2 * dd2;
    max_d2 = d2 > max_d2 ? d2 : max_d2;
  }
  return max_d2;
}

/* The second half kick of grains lo .. hi-1: v += dt/2 F/m, w += dt/2 T/I (each block's own, in the
 * kernel's parallel region). */
static void kick_range(js_particles *p, double dt, int lo, int hi) {
  const double h = 0.5 * dt;
  double *restrict v = &p->v[0][0], *restrict w = &p->w[0][0];
  const double *restrict f = &p->f[0][0], *restrict t = &p->t[0][0];
  const double *restrict im = p->inv_mass, *restrict ii = p->inv_inertia;
  for (int i = lo; i < hi; i++) {
    /* components written out: a 3-long inner loop compiled to more instructions (callgrind) */
    const int e = 3 * i;
    v[e] += h * f[e] * im[i], v[e + 1] += h * f[e + 1] * im[i], v[e + 2] += h * f[e + 2] * im[i];
    w[e] += h * t[e] * ii[i], w[e + 1] += h * t[e + 1] * ii[i], w[e + 2] += h * t[e + 2] * ii[i];
  }
}

/* Storage index of the grain in the deepest grain-grain contact (only after a guard trip). */
static int deepest_pair_grain(const js_sim *sim, double *ov_out) {
  const js_particles *p = &sim->p;
  double best = -1.0;
  int who = -1;
  for (int i = 0; i < p->n; i++)
    for (int k = sim->nb.row_start[i]; k < sim->nb.row_start[i + 1]; k++) {
      int j = sim->nb.partner[k];
      double delta = js_pair_overlap(p, i, j);
      double ov = delta / fmin(p->radius[i], p->radius[j]);
      if (ov > best) best = ov, who = p->radius[i] <= p->radius[j] ? i : j;
    }
  *ov_out = best;
  return who;
}

js_step_rule js_step_rule_scene(const js_sim *sim) {
  return (js_step_rule){sim->d.dt, sim->cfg.numerics.damping_velocity};
}

void js_sim_set_step(js_sim *sim, js_step_rule rule) {
  sim->damping = rule.damping;
  if (rule.dt == sim->dt) return;
  sim->t_base = js_sim_time(sim);
  sim->step_base = sim->step;
  sim->dt = rule.dt;
}

js_status js_sim_soften(js_sim *sim, double softness, js_error *err) {
  if (softness == sim->softness) return JS_OK;
  const double before = js_sim_energy(sim).total;
  js_status st = js_derive_softened(&sim->cfg, softness, &sim->d, err);
  if (st != JS_OK) return st;
  sim->softness = softness;
  const double after = js_sim_energy(sim).total;
  /* as a change of gravity: the reference follows, and a gain is energy the scene supplied */
  sim->energy0 += after - before;
  if (after > before) sim->available += after - before;
  return JS_OK;
}

js_status js_sim_check_start(const js_sim *sim, js_error *err) {
  if (!(sim->stats.max_overlap > sim->cfg.numerics.max_overlap)) return JS_OK;
  double ov = sim->stats.max_overlap;
  int i = sim->stats.max_overlap_grain;
  if (i == JS_GRAIN_OF_A_PAIR) i = deepest_pair_grain(sim, &ov);
  return js_error_set(
      err, JS_ERR_INPUT,
      "at the start, grain %d overlaps by %.3g of its radius, beyond numerics.max_overlap = %g "
      "(two grains at one place in init.file?)",
      i >= 0 ? sim->p.id[i] : -1, ov, sim->cfg.numerics.max_overlap);
}

js_status js_sim_step(js_sim *sim, js_error *err) {
  double max_d2 = kick_drift(&sim->p, sim->dt, sim->damping == JS_DAMPING_PREDICTED);
  sim->step++;
  js_walls_advance(&sim->walls, js_sim_time(sim), sim->dt);
  double reach = sqrt(max_d2) + js_walls_max_moved(&sim->walls);
  if (reach > 0.5 * sim->skin) {
    js_status st = js_sim_rebuild(sim, err);
    if (st != JS_OK) return st;
  }
  forces(sim, true, true); /* and the second half kick, in the same parallel region */
  if (sim->stats.max_overlap > sim->cfg.numerics.max_overlap) {
    double ov = sim->stats.max_overlap;
    int i = sim->stats.max_overlap_grain;
    if (i == JS_GRAIN_OF_A_PAIR) i = deepest_pair_grain(sim, &ov);
    return js_error_set(err, JS_ERR_NUMERIC,
                        "step %ld (t = %.6g s): grain %d overlaps by %.3g of its radius, beyond "
                        "numerics.max_overlap = %g (time step too large for this stiffness?)",
                        sim->step, js_sim_time(sim), i >= 0 ? sim->p.id[i] : -1, ov,
                        sim->cfg.numerics.max_overlap);
  }
  return JS_OK;
}

/* The potential of the cohesion force -k_CED A(delta) while overlapping (contact.h):
 * -k_CED * integral_0^delta A. Simpson's rule on 8 panels: exact for SJKR2 (A linear in delta)
 * and SJKR at a wall (quadratic), within 1e-6 for SJKR between grains (smooth in delta).
 * Without it every contact that forms would look like energy gained. */
static double cohesion_potential(int coh, double k_ced, double ri, double rj, double r_star, double delta) {
  if (coh == JS_COH_NONE || k_ced == 0.0 || delta <= 0.0) return 0.0;
  enum { PANELS = 8 };
  double sum = 0.0;
  for (int k = 0; k <= PANELS; k++) {
    double d = delta * k / PANELS;
    js_contact_geom g = {.delta = d, .r = ri + rj - d, .ri = ri, .rj = rj};
    sum += (k == 0 || k == PANELS ? 1.0 : (k % 2 ? 4.0 : 2.0)) * js_cohesion_area(coh, &g, r_star);
  }
  return -k_ced * sum * delta / (3.0 * PANELS);
}

js_energy js_sim_energy(const js_sim *sim) {
  const js_particles *p = &sim->p;
  js_energy e = {0};
  for (int i = 0; i < p->n; i++) {
    double m = p->mass[i], inertia = 1.0 / p->inv_inertia[i];
    e.kinetic += 0.5 * m * js_dot(p->v[i], p->v[i]);
    e.rotational += 0.5 * inertia * js_dot(p->w[i], p->w[i]);
    e.potential += m * sim->gravity * p->x[i][2];
  }
  /* elastic energy of the normal springs, 1/2 k_n delta^2, and the cohesion potential */
  const js_neighbors *nb = &sim->nb;
  const int coh_pp = sim->eff.cohesion;
  /* the model's area law even where k_CED = 0 (the potential is then 0) */
  const int coh_pw = 1 + (int)sim->cfg.contact.cohesion_model;
  for (int i = 0; i < p->n; i++)
    for (int k = nb->row_start[i]; k < nb->row_start[i + 1]; k++) {
      int j = nb->partner[k];
      double delta = js_pair_overlap(p, i, j);
      if (delta <= 0) continue;
      double r_star = p->radius[i] * p->radius[j] / (p->radius[i] + p->radius[j]);
      double m_star = p->mass[i] * p->mass[j] / (p->mass[i] + p->mass[j]);
      double kn = js_contact_law_eval(&sim->d.grain_grain, r_star, m_star).kn;
      e.elastic += 0.5 * kn * delta * delta + cohesion_potential(coh_pp, sim->d.grain_grain.k_ced,
                                                                 p->radius[i], p->radius[j], r_star, delta);
    }
  for (int k = 0; k < sim->walls.n; k++) {
    const js_wall *w = &sim->walls.w[k];
    if (!w->active) continue;
    for (int c = 0; c < w->n_cand; c++) {
      int i = w->cand[c];
      double gap, n[3];
      if (!js_wall_gap(w, p->x[i], p->radius[i], &gap, n) || gap >= 0) continue;
      double kn = js_contact_law_eval(&sim->d.grain_wall, p->radius[i], p->mass[i]).kn;
      e.elastic += 0.5 * kn * gap * gap +
                   cohesion_potential(coh_pw, sim->d.grain_wall.k_ced, p->radius[i], 0.0, p->radius[i], -gap);
    }
  }
  e.total = e.kinetic + e.rotational + e.potential + e.elastic;
  return e;
}

js_status js_sim_check(const js_sim *sim, const js_energy *e, js_error *err) {
  const js_particles *p = &sim->p;
  for (int i = 0; i < p->n; i++)
    for (int d = 0; d < 3; d++) {
      const char *what = NULL;
      if (!isfinite(p->x[i][d]))
        what = "position";
      else if (!isfinite(p->v[i][d]))
        what = "velocity";
      else if (!isfinite(p->w[i][d]))
        what = "angular velocity";
      if (what)
        return js_error_set(err, JS_ERR_NUMERIC, "step %ld (t = %.6g s): grain %d: %s is %g", sim->step,
                            js_sim_time(sim), p->id[i], what,
                            !isfinite(p->x[i][d]) ? p->x[i][d]
                                                  : (!isfinite(p->v[i][d]) ? p->v[i][d] : p->w[i][d]));
    }
  double work = 0.0;
  for (int k = 0; k < sim->walls.n; k++) work += sim->walls.w[k].work;
  double gain = e->total - sim->energy0 - work;
  double scale = fmax(sim->available + fabs(work), sim->energy_floor);
  if (gain > sim->cfg.numerics.energy_guard * scale)
    return js_error_set(err, JS_ERR_NUMERIC,
                        "step %ld (t = %.6g s): total energy grew by %.4g J, more than "
                        "numerics.energy_guard = %g of the %.4g J the scene can supply "
                        "(time step too large?)",
                        sim->step, js_sim_time(sim), gain, sim->cfg.numerics.energy_guard, scale);
  return JS_OK;
}

int js_sim_find_id(const js_sim *sim, int id) {
  for (int i = 0; i < sim->p.n; i++)
    if (sim->p.id[i] == id) return i;
  return -1;
}
