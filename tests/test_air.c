/* Drag of still air (engine/air.h) against closed forms: a grain falling from rest reaches the
 * terminal velocity where drag balances its weight. At a Reynolds number well below 1 that is
 * Stokes' v_t = rho g d^2 / (18 mu); in Newton's regime (Re above 1000) v_t = sqrt(4 rho g d /
 * (3 C_d rho_a)), C_d = 0.44; between them the root of m g = |F(v)| of the law itself. The law's
 * two branches meet at Re = 1000, and without air.enabled a grain falls freely. */

#include <criterion/criterion.h>
#include <math.h>

#include "air.h"
#include "helpers.h"
#include "sim.h"

static const double RHO = 2500.0, G = 9.81;

/* The vertical speed of a grain of diameter d fallen from rest for `tau_n` times v_guess / g,
 * stepped at a 500th of that time: no contact sets the step of a lone grain. */
static double fall(double d, bool air, double v_guess, double tau_n) {
  js_config cfg;
  th_config_bare(&cfg);
  cfg.grain.diameter = d;
  cfg.grain.density = RHO;
  cfg.gravity = G;
  cfg.air.enabled = air;
  cfg.air.density = 1.204, cfg.air.viscosity = 1.825e-5;
  double x[1][3] = {{0, 0, 0}}, v[1][3] = {{0, 0, 0}};
  js_sim sim;
  th_sim_with(&sim, &cfg, 1, x, v, NULL);
  const double tau = v_guess / G, dt = tau / 500;
  js_sim_set_step(&sim, (js_step_rule){dt, JS_DAMPING_PREDICTED});
  js_error err = {0};
  for (long k = 0; k < (long)(tau_n * 500); k++) cr_assert_eq(js_sim_step(&sim, &err), JS_OK, "%s", err.msg);
  const double vz = -sim.p.v[0][2], t = js_sim_time(&sim);
  js_sim_free(&sim);
  if (!air) cr_expect(fabs(vz - G * t) < 1e-9 * G * t, "free fall: %.9g m/s after %.6g s", vz, t);
  return vz;
}

/* The speed at which the law's drag equals the weight of the grain (bisection). */
static double law_terminal(double d) {
  const js_air_config air = {true, 1.204, 1.825e-5};
  const double weight = RHO * acos(-1.0) / 6.0 * d * d * d * G;
  double lo = 0, hi = 100;
  for (int k = 0; k < 200; k++) {
    const double mid = 0.5 * (lo + hi), v[3] = {0, 0, -mid};
    double f[3];
    js_air_drag(&air, d, v, f);
    if (f[2] < weight)
      lo = mid;
    else
      hi = mid;
  }
  return 0.5 * (lo + hi);
}

Test(air, a_falling_grain_reaches_the_terminal_velocity_of_stokes_and_newton) {
  const double mu = 1.825e-5, rho_a = 1.204;
  /* 10 um: Re = 0.005, Stokes within 0.4 % (the finite-Re correction 0.15 Re^0.687) */
  const double d1 = 10e-6, stokes = RHO * G * d1 * d1 / (18 * mu), v1 = fall(d1, true, stokes, 12);
  cr_expect(fabs(v1 / stokes - 1) < 0.005, "10 um: %.6g m/s, Stokes %.6g m/s", v1, stokes);
  cr_expect(fabs(v1 / law_terminal(d1) - 1) < 1e-4, "10 um: %.6g m/s, the law's %.6g", v1, law_terminal(d1));
  /* the paper's 45 um grains: Re near 0.5, 8 % below Stokes */
  const double d2 = 45e-6, v2 = fall(d2, true, law_terminal(d2), 12);
  cr_expect(fabs(v2 / law_terminal(d2) - 1) < 1e-4, "45 um: %.6g m/s, the law's %.6g", v2, law_terminal(d2));
  cr_expect(v2 < 0.95 * RHO * G * d2 * d2 / (18 * mu), "45 um: below Stokes");
  /* 2 mm: Re near 1500, Newton's regime */
  const double d3 = 2e-3, newton = sqrt(4 * RHO * G * d3 / (3 * 0.44 * rho_a)),
               v3 = fall(d3, true, newton, 12);
  cr_expect(fabs(v3 / newton - 1) < 1e-3, "2 mm: %.6g m/s, Newton %.6g m/s (Re %.0f)", v3, newton,
            rho_a * v3 * d3 / mu);
  cr_log_info(
      "terminal velocities: 10 um %.6g m/s (Stokes %.6g), 45 um %.6g m/s, 2 mm %.6g m/s (Newton %.6g)", v1,
      stokes, v2, v3, newton);
  /* without air a grain falls freely */
  fall(d2, false, law_terminal(d2), 2);
}

Test(air, the_laws_two_branches_meet_at_re_1000) {
  const js_air_config air = {true, 1.204, 1.825e-5};
  const double d = 1e-3, v_re = 1000 * air.viscosity / (air.density * d);
  double below[3], above[3];
  js_air_drag(&air, d, (double[3]){0, 0, v_re * (1 - 1e-9)}, below);
  js_air_drag(&air, d, (double[3]){0, 0, v_re * (1 + 1e-9)}, above);
  cr_expect(fabs(below[2] / above[2] - 1) < 0.005, "at Re = 1000: %.6g N below, %.6g N above", below[2],
            above[2]);
  cr_expect(below[2] < 0 && above[2] < 0, "drag opposes the motion");
}
