/* Closed forms of the contact laws (doc/physics.md, LIGGGHTS normal_model_hooke.h):
 *   k_n = (16/15) sqrt(R*) E* [15 m* V^2 / (16 sqrt(R*) E*)]^(1/5)
 *   t_c = pi / sqrt(k_n/m* - (gamma_n/2m*)^2),  gamma_n = sqrt(4 m* k_n ln^2 e / (ln^2 e + pi^2))
 * Check values: the paper's Table 2 grains (R = 100 um, rho = 2500, nu = 0.24). */

#include <criterion/criterion.h>
#include <math.h>

#include "derive.h"
#include "helpers.h"
#include "keys.h"

static js_derived derive_table2(double E, double V) {
  js_config cfg;
  js_config_defaults(&cfg);
  cfg.grain.mat.youngs_modulus = E;
  cfg.grain.char_velocity = V;
  cfg.tube.enabled = true; /* a wall, so that the grain-wall law is part of dt */
  js_derived d;
  js_error err = {0};
  cr_assert_eq(js_derive(&cfg, &d, &err), JS_OK, "%s", err.msg);
  return d;
}

#define ASSERT_REL(value, expected, rel)                                                                     \
  cr_assert(fabs((value) - (expected)) <= (rel)*fabs(expected), "%s = %.8g, expected %.8g (rel %g)", #value, \
            (double)(value), (double)(expected), (double)(rel))

Test(derive, kn_table2_case_a) {
  js_derived d = derive_table2(100e6, 0.62);
  /* paper: 552.8 N/m; doc/physics.md: 552.78 grain-grain, 837.9 grain-wall; to 5e-5 relative */
  ASSERT_REL(d.pp_mean.kn, 552.78, 5e-5);
  ASSERT_REL(d.pw_mean.kn, 837.9, 5e-5);
}

Test(derive, kn_table2_case_b) {
  js_derived d = derive_table2(630e6, 1.0);
  ASSERT_REL(d.pp_mean.kn, 2917.90, 5e-6);
  ASSERT_REL(d.pw_mean.kn, 4422.7, 5e-5);
}

Test(derive, kn_closed_form_matches_the_scaled_law) {
  /* js_contact_law_eval uses k_n = c R*^(2/5) m*^(1/5): equal to the LIGGGHTS form */
  js_derived d = derive_table2(100e6, 0.62);
  double m = 4.0 / 3.0 * M_PI * 1e-12 * 2500;
  double kn = js_hooke_kn(d.grain_grain.e_star, 50e-6, m / 2, 0.62);
  ASSERT_REL(d.pp_mean.kn, kn, 1e-13);
}

Test(derive, undamped_contact_times) {
  /* doc/physics.md: undamped t_c 9.67 us (case a) and 4.21 us (case b), grain-grain */
  for (int c = 0; c < 2; c++) {
    js_derived d = derive_table2(c ? 630e6 : 100e6, c ? 1.0 : 0.62);
    double t0 = M_PI / sqrt(d.pp_mean.kn / d.pp_mean.m_star);
    ASSERT_REL(t0, c ? 4.21e-6 : 9.67e-6, 1.5e-3);
  }
}

Test(derive, damped_contact_time_and_dt) {
  /* doc/physics.md: with e = 0.7, t_c = 9.73 us grain-grain and 11.2 us grain-wall */
  js_derived d = derive_table2(100e6, 0.62);
  ASSERT_REL(d.pp_mean.t_contact, 9.73e-6, 1e-3);
  ASSERT_REL(d.pw_mean.t_contact, 11.2e-6, 2e-3);
  ASSERT_REL(d.t_contact, d.pp_mean.t_contact, 1e-15); /* the shorter one sets dt */
  ASSERT_REL(d.dt, d.t_contact / 50, 1e-15);
}

Test(derive, damping_gives_restitution) {
  /* gamma_n from e: the damped oscillator's rebound ratio exp(-pi zeta / sqrt(1 - zeta^2)) is e */
  for (double e = 0.1; e < 1.0; e += 0.2) {
    js_config cfg;
    js_config_defaults(&cfg);
    cfg.grain.mat.restitution = e;
    js_derived d;
    js_error err;
    cr_assert_eq(js_derive(&cfg, &d, &err), JS_OK);
    double m = d.pp_mean.m_star, k = d.pp_mean.kn, g = d.pp_mean.gamma_n;
    double zeta = g / (2 * sqrt(m * k));
    ASSERT_REL(exp(-M_PI * zeta / sqrt(1 - zeta * zeta)), e, 1e-12);
  }
}

Test(derive, cohesion_beyond_collapse_is_refused) {
  js_config cfg;
  js_config_defaults(&cfg);
  js_derived d;
  js_error err = {0};
  /* SJKR2 grain-grain: k_coh = 4 pi R* k_CED; collapse at k_CED = k_n / (4 pi R*) */
  double limit = 552.7836 / (4 * M_PI * 50e-6); /* ~0.88 MJ/m^3 (doc/physics.md) */
  cr_assert(limit > 0.87e6 && limit < 0.89e6);
  cfg.grain.mat.cohesion = 0.99 * limit;
  cr_assert_eq(js_derive(&cfg, &d, &err), JS_OK, "%s", err.msg);
  cfg.grain.mat.cohesion = 1.001 * limit;
  cr_assert_eq(js_derive(&cfg, &d, &err), JS_ERR_INPUT);
  cr_assert(strstr(err.msg, "grain.cohesion") != NULL, "message: %s", err.msg);
}

Test(derive, table_defaults_are_valid) {
  size_t n;
  const js_key *keys = js_keys(&n);
  js_config cfg;
  for (size_t i = 0; i < n; i++) {
    js_error err = {0};
    cr_expect_eq(js_key_set(&cfg, &keys[i], keys[i].def, &err), JS_OK, "%s: %s", keys[i].name, err.msg);
  }
}

/* The ball's law is the walls' but for its friction: smooth by default, the grain's with
 * 'grain' (NaN), any value set; the stiffness and damping stay the walls'. */
Test(derive, the_ball_has_its_own_friction_and_the_walls_stiffness) {
  js_config cfg;
  js_config_defaults(&cfg);
  cfg.tube.enabled = cfg.ball.enabled = true;
  js_derived d;
  js_error err = {0};
  cr_assert_eq(js_derive(&cfg, &d, &err), JS_OK, "%s", err.msg);
  cr_expect(d.grain_ball.mu_s == 0 && d.grain_ball.mu_r == 0, "default ball: mu_s %g, mu_r %g",
            d.grain_ball.mu_s, d.grain_ball.mu_r);
  cr_expect(d.grain_wall.mu_s == cfg.grain.mat.friction &&
            d.grain_wall.mu_r == cfg.grain.mat.rolling_friction);
  cr_expect(d.grain_ball.kn_coef == d.grain_wall.kn_coef && d.grain_ball.zeta == d.grain_wall.zeta &&
            d.grain_ball.k_ced == d.grain_wall.k_ced);
  cfg.ball.friction = NAN, cfg.ball.rolling_friction = 0.2;
  cr_assert_eq(js_derive(&cfg, &d, &err), JS_OK, "%s", err.msg);
  cr_expect(d.grain_ball.mu_s == cfg.grain.mat.friction && d.grain_ball.mu_r == 0.2, "mu_s %g, mu_r %g",
            d.grain_ball.mu_s, d.grain_ball.mu_r);
}
