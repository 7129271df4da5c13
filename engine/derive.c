#include "derive.h"

#include <math.h>

double js_effective_modulus(double e_i, double nu_i, double e_j, double nu_j) {
  return 1.0 / ((1 - nu_i * nu_i) / e_i + (1 - nu_j * nu_j) / e_j);
}

double js_hooke_kn(double e_star, double r_star, double m_star, double v_char) {
  double sr = sqrt(r_star);
  return 16.0 / 15.0 * sr * e_star * pow(15.0 * m_star * v_char * v_char / (16.0 * sr * e_star), 0.2);
}

/* kn_coef such that k_n = kn_coef * R*^(2/5) m*^(1/5) reproduces js_hooke_kn. */
static double kn_coef(double e_star, double v_char) {
  return 16.0 / 15.0 * e_star * pow(15.0 * v_char * v_char / (16.0 * e_star), 0.2);
}

static double damping_ratio(double e) {
  double l = log(e);
  return fabs(l) / sqrt(l * l + M_PI * M_PI);
}

js_contact_pair js_contact_law_eval(const js_contact_law *law, double r_star, double m_star) {
  js_contact_pair p = {.r_star = r_star, .m_star = m_star};
  p.kn = law->kn_coef * pow(r_star, 0.4) * pow(m_star, 0.2);
  p.kt = law->kt_to_kn * p.kn;
  p.gamma_n = 2.0 * law->zeta * sqrt(m_star * p.kn);
  p.gamma_t = law->tangential_damping ? p.gamma_n : 0.0;
  double w2 = p.kn / m_star - pow(p.gamma_n / (2 * m_star), 2);
  p.t_contact = M_PI / sqrt(w2);
  return p;
}

double js_cohesion_stiffness(const js_contact_law *law, double r_star, js_cohesion_model model, bool wall) {
  /* dA/ddelta at small overlap: SJKR2 4 pi R* (wall 2 pi R_i), SJKR 2 pi R* (wall 2 pi R_i) */
  double slope = wall ? 2 * M_PI * r_star : (model == JS_COHESION_SJKR2 ? 4 : 2) * M_PI * r_star;
  return slope * law->k_ced;
}

/* The law for a contact of r_star and m_star, with its cohesion stiffness. */
static js_contact_pair law_with_cohesion(const js_contact_law *law, double r_star, double m_star,
                                         js_cohesion_model model, bool wall) {
  js_contact_pair p = js_contact_law_eval(law, r_star, m_star);
  p.k_cohesion = js_cohesion_stiffness(law, r_star, model, wall);
  return p;
}

static double sphere_mass(double r, double rho) { return 4.0 / 3.0 * M_PI * r * r * r * rho; }

/* Refuses a law whose cohesion stiffness reaches k_n; names the k_CED limit. */
static js_status check_cohesion(const js_contact_pair *p, double k_ced, const char *kind, js_error *err) {
  if (p->k_cohesion < p->kn) return JS_OK;
  return js_error_set(err, JS_ERR_INPUT,
                      "grain.cohesion: %s cohesion stiffness %.4g N/m >= k_n = %.4g N/m: every "
                      "overlap would attract and the packing collapse; k_CED must be below "
                      "%.6g J/m^3",
                      kind, p->k_cohesion, p->kn, k_ced * p->kn / p->k_cohesion);
}

/* A derived quantity must be finite and positive (or zero where zero_ok); the message names the
 * keys it is made of, with the values the user gave them. */
static js_status check_finite(const js_config *cfg, const char *name, double v, bool zero_ok, js_error *err) {
  if (isfinite(v) && (v > 0 || (zero_ok && v == 0))) return JS_OK;
  const js_grain_config *g = &cfg->grain;
  return js_error_set(
      err, JS_ERR_INPUT,
      "grain.youngs_modulus = %g Pa, grain.density = %g kg/m^3, grain.char_velocity = %g m/s and "
      "grain.diameter = %g m give %s = %g, not a finite positive number: one of them (or of the "
      "wall's) lies far outside its physical range",
      g->mat.youngs_modulus, g->density, g->char_velocity, g->diameter, name, v);
}

double js_stable_step(double omega, double zeta, js_damping_velocity damping) {
  /* velocity Verlet on x'' = -omega^2 x - 2 zeta omega u. With u the half-step velocity the step is
   * a leapfrog whose characteristic polynomial is l^2 - (2 - (omega dt)^2 - 2 zeta omega dt) l +
   * (1 - 2 zeta omega dt); Jury's conditions leave omega dt < 2 (sqrt(1 + zeta^2) - zeta). With the
   * predicted velocity (its extrapolation by dt/2 a doubles the damping's lead) the bound is the same
   * with 2 zeta for zeta, as the eigenvalues of the step's 3x3 amplification matrix show; both are
   * checked on the engine's own integrator (tests/test_forces.c) */
  const double z = damping == JS_DAMPING_PREDICTED ? 2.0 * zeta : zeta;
  return 2.0 * (sqrt(1.0 + z * z) - z) / omega;
}

/* The stiffest mode of a dense pile as a multiple of one contact's frequency sqrt(k_n/m*); its
 * damping ratio is that multiple of the contact's (the dashpots scale with the springs). Measured
 * on the pressed half-scene pile, whose agitation sets in where this mode's bound lies
 * (doc/engine.md, "The preparation's time step"). */
static const double DENSE_MODE = 3.0;
/* The share of that bound the preparation's step may take. */
static const double STABLE_SHARE = 2.0 / 3.0;

/* The longest step the preparation may take: STABLE_SHARE of the bound of the dense mode of the
 * stiffest, most damped contact kind present. */
static double preparation_step_bound(const js_derived *d, js_damping_velocity damping) {
  const js_contact_pair *kinds[2] = {&d->pp_min, &d->pw_min};
  const double zeta[2] = {d->grain_grain.zeta, d->grain_wall.zeta};
  double bound = HUGE_VAL;
  for (int k = 0; k < (d->has_walls ? 2 : 1); k++) {
    const double omega = sqrt(kinds[k]->kn / kinds[k]->m_star);
    bound = fmin(bound, js_stable_step(DENSE_MODE * omega, DENSE_MODE * zeta[k], damping));
  }
  return STABLE_SHARE * bound;
}

static js_status derive(const js_config *cfg, double softness, js_derived *out, js_error *err) {
  const js_grain_config *g = &cfg->grain;
  js_material wm = js_config_wall_material(cfg);
  double rho = g->density, v = g->char_velocity;
  out->r_mean = 0.5 * g->diameter;
  out->r_min = out->r_mean * (1 - g->radius_spread);
  out->r_max = out->r_mean * (1 + g->radius_spread);
  out->has_walls = cfg->box.enabled || cfg->plane.enabled || cfg->tube.enabled || cfg->ball.enabled;

  double e_pp = js_effective_modulus(g->mat.youngs_modulus, g->mat.poisson_ratio, g->mat.youngs_modulus,
                                     g->mat.poisson_ratio);
  double e_pw =
      js_effective_modulus(g->mat.youngs_modulus, g->mat.poisson_ratio, wm.youngs_modulus, wm.poisson_ratio);
  out->grain_grain = (js_contact_law){.e_star = e_pp,
                                      .kn_coef = kn_coef(e_pp, v),
                                      .zeta = damping_ratio(g->mat.restitution),
                                      .kt_to_kn = cfg->contact.kt_to_kn,
                                      .tangential_damping = cfg->contact.tangential_damping,
                                      .mu_s = g->mat.friction,
                                      .mu_r = g->mat.rolling_friction,
                                      .k_ced = g->mat.cohesion};
  out->grain_wall = (js_contact_law){.e_star = e_pw,
                                     .kn_coef = kn_coef(e_pw, v),
                                     .zeta = damping_ratio(wm.restitution),
                                     .kt_to_kn = cfg->contact.kt_to_kn,
                                     .tangential_damping = cfg->contact.tangential_damping,
                                     .mu_s = wm.friction,
                                     .mu_r = wm.rolling_friction,
                                     .k_ced = wm.cohesion};
  /* softened contacts: every stiffness (and the cohesion, whose force is a stiffness too) over
   * softness; the damping follows k_n through zeta, so that e stays (exact for softness = 1) */
  out->grain_grain.kn_coef /= softness, out->grain_grain.k_ced /= softness;
  out->grain_wall.kn_coef /= softness, out->grain_wall.k_ced /= softness;
  js_material bm = js_config_ball_material(cfg);
  out->grain_ball = out->grain_wall;
  out->grain_ball.mu_s = bm.friction;
  out->grain_ball.mu_r = bm.rolling_friction;
  js_cohesion_model cm = cfg->contact.cohesion_model;
  double m_mean = sphere_mass(out->r_mean, rho), m_min = sphere_mass(out->r_min, rho);
  out->pp_mean = law_with_cohesion(&out->grain_grain, out->r_mean / 2, m_mean / 2, cm, false);
  out->pw_mean = law_with_cohesion(&out->grain_wall, out->r_mean, m_mean, cm, true);
  out->pp_min = law_with_cohesion(&out->grain_grain, out->r_min / 2, m_min / 2, cm, false);
  out->pw_min = law_with_cohesion(&out->grain_wall, out->r_min, m_min, cm, true);

  /* For one density k_n / k_cohesion is the same for every equal pair and lowest for the most
   * unequal one, so the smallest-with-largest pair is the one to check. */
  double m_max = sphere_mass(out->r_max, rho);
  js_contact_pair pp_mixed =
      law_with_cohesion(&out->grain_grain, out->r_min * out->r_max / (out->r_min + out->r_max),
                        m_min * m_max / (m_min + m_max), cm, false);
  /* values each in range can still overflow together (rho = 1e308 makes every mass inf): refuse
   * them here, not at the first step */
  js_status st = check_finite(cfg, "k_n (grain-grain)", out->pp_min.kn, false, err);
  if (st == JS_OK) st = check_finite(cfg, "k_n (grain-wall)", out->pw_min.kn, false, err);
  if (st == JS_OK) st = check_finite(cfg, "m* of the smallest grains", m_min / 2, false, err);
  if (st == JS_OK) st = check_finite(cfg, "gamma_n", out->pp_min.gamma_n, true, err);
  if (st == JS_OK) st = check_finite(cfg, "k_n (smallest with largest grain)", pp_mixed.kn, false, err);
  if (st == JS_OK) st = check_cohesion(&pp_mixed, out->grain_grain.k_ced, "grain-grain", err);
  if (st == JS_OK && out->has_walls)
    st = check_cohesion(&out->pw_min, out->grain_wall.k_ced, "grain-wall", err);
  if (st != JS_OK) return st;

  out->t_contact = out->pp_min.t_contact;
  if (out->has_walls && out->pw_min.t_contact < out->t_contact) out->t_contact = out->pw_min.t_contact;
  out->dt = cfg->numerics.dt_fraction * out->t_contact;
  out->dt_preparation = fmin(cfg->numerics.preparation_dt_fraction * out->t_contact,
                             preparation_step_bound(out, cfg->numerics.preparation_damping_velocity));
  double nu = g->mat.poisson_ratio;
  double shear = g->mat.youngs_modulus / (2 * (1 + nu));
  out->t_rayleigh = M_PI * out->r_min * sqrt(rho / shear) / (0.1631 * nu + 0.8766);
  st = check_finite(cfg, "the contact time", out->t_contact, false, err);
  if (st == JS_OK) st = check_finite(cfg, "the time step", out->dt, false, err);
  return st == JS_OK ? check_finite(cfg, "the preparation's time step", out->dt_preparation, false, err) : st;
}

js_status js_derive(const js_config *cfg, js_derived *out, js_error *err) {
  return derive(cfg, 1.0, out, err);
}

js_status js_derive_softened(const js_config *cfg, double softness, js_derived *out, js_error *err) {
  return derive(cfg, softness, out, err);
}
