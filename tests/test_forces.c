/* Gravity, rolling friction and cohesion against closed forms:
 * - free fall: velocity Verlet is exact for a constant force, x = x0 + v0 t - g t^2 / 2;
 * - a grain resting on a plane: overlap m g / k_n (grain-wall k_n);
 * - CDT rolling friction: a sphere rolling on a plane decelerates at (5/7) mu_r g
 *   (torque mu_r k_n delta R = mu_r m g R, rolling without slip: a = T/R / (m + I/R^2));
 * - SJKR2 cohesion: the contact is a linear oscillator of stiffness k_n - 4 pi R* k_CED, so it
 *   lasts pi / sqrt((k_n - 4 pi R* k_CED)/m* - (gamma_n/2m*)^2). */

#include <criterion/criterion.h>
#include <math.h>

#include "helpers.h"

TestSuite(forces, .init = th_fp_traps, .timeout = 300); /* generous: also run under ASan */

Test(forces, free_fall_is_exact) {
  js_config cfg;
  th_config_bare(&cfg);
  cfg.gravity = 9.8;
  double x[1][3] = {{0, 0, 0.1}}, v[1][3] = {{0.3, 0, 0.5}};
  js_sim sim;
  th_sim_with(&sim, &cfg, 1, x, v, NULL);
  js_error err;
  for (int s = 0; s < 20000; s++) cr_assert_eq(js_sim_step(&sim, &err), JS_OK);
  double t = js_sim_time(&sim);
  double z = 0.1 + 0.5 * t - 0.5 * 9.8 * t * t, vz = 0.5 - 9.8 * t;
  cr_expect(fabs(sim.p.x[0][2] - z) <= 1e-12 * fabs(z), "z = %.17g, exact %.17g", sim.p.x[0][2], z);
  cr_expect(fabs(sim.p.v[0][2] - vz) <= 1e-11 * fabs(vz), "vz = %.17g, exact %.17g", sim.p.v[0][2], vz);
  /* x = sum of 20,000 equal increments: rounding of order 1e-12 */
  cr_expect(fabs(sim.p.x[0][0] - 0.3 * t) <= 1e-11 * 0.3 * t, "x = %.17g, exact %.17g", sim.p.x[0][0],
            0.3 * t);
  js_sim_free(&sim);
}

Test(forces, resting_overlap_is_mg_over_kn) {
  js_config cfg;
  th_config_bare(&cfg);
  cfg.gravity = 9.8;
  cfg.plane.enabled = true;
  double R = 0.5 * cfg.grain.diameter;
  double x[1][3] = {{0, 0, R}}, v[1][3] = {{0, 0, 0}};
  js_sim sim;
  th_sim_with(&sim, &cfg, 1, x, v, NULL);
  js_error err;
  /* e = 0.7 damps the bounce within a few contact times; run 200 */
  long n = (long)(200 * sim.d.pw_mean.t_contact / sim.dt);
  for (long s = 0; s < n; s++) cr_assert_eq(js_sim_step(&sim, &err), JS_OK, "%s", err.msg);
  double delta = R - sim.p.x[0][2], expected = sim.p.mass[0] * 9.8 / sim.d.pw_mean.kn;
  cr_expect(fabs(delta - expected) <= 1e-6 * expected, "overlap %.9g, m g / k_n = %.9g", delta, expected);
  js_sim_free(&sim);
}

Test(forces, cdt_rolling_decelerates_at_five_sevenths_mu_r_g) {
  js_config cfg;
  th_config_bare(&cfg);
  cfg.gravity = 9.8;
  cfg.plane.enabled = true;
  cfg.grain.mat.friction = 0.5;
  cfg.grain.mat.rolling_friction = 0.05;
  double R = 0.5 * cfg.grain.diameter, v0 = 0.05;
  js_derived d;
  js_error err;
  cr_assert_eq(js_derive(&cfg, &d, &err), JS_OK);
  double m = 4.0 / 3.0 * M_PI * R * R * R * cfg.grain.density;
  double rest = m * 9.8 / d.pw_mean.kn;
  /* rolling without slip from the start: omega_y = v0 / (R - delta/2) */
  double x[1][3] = {{0, 0, R - rest}}, v[1][3] = {{v0, 0, 0}}, w[1][3] = {{0, v0 / (R - rest / 2), 0}};
  js_sim sim;
  th_sim_with(&sim, &cfg, 1, x, v, w);
  double a = 5.0 / 7.0 * 0.05 * 9.8, t_stop = v0 / a;
  /* measure between 20 % and 70 % of the stopping time */
  double t1 = 0.2 * t_stop, t2 = 0.7 * t_stop, v1 = 0, v2 = 0;
  while (js_sim_time(&sim) < t2) {
    cr_assert_eq(js_sim_step(&sim, &err), JS_OK, "%s", err.msg);
    if (v1 == 0 && js_sim_time(&sim) >= t1) v1 = sim.p.v[0][0], t1 = js_sim_time(&sim);
  }
  v2 = sim.p.v[0][0], t2 = js_sim_time(&sim);
  double measured = (v1 - v2) / (t2 - t1);
  cr_expect(fabs(measured - a) <= 0.01 * a, "deceleration %.6g m/s^2, (5/7) mu_r g = %.6g", measured, a);
  /* it stops and stays stopped: CDT chatter bounded by a few dt of deceleration */
  while (js_sim_time(&sim) < 1.3 * t_stop) cr_assert_eq(js_sim_step(&sim, &err), JS_OK);
  cr_expect(fabs(sim.p.v[0][0]) < 100 * a * sim.dt, "still moving at %.3g m/s", sim.p.v[0][0]);
  js_sim_free(&sim);
}

static void probe_pair(const js_sim *sim, double *ov, double *vn) {
  *ov = sim->p.radius[0] + sim->p.radius[1] - fabs(sim->p.x[1][0] - sim->p.x[0][0]);
  *vn = sim->p.v[1][0] - sim->p.v[0][0];
}

Test(forces, sjkr2_contact_time_follows_reduced_stiffness) {
  for (int k = 1; k <= 3; k++) {
    js_config cfg;
    th_config_bare(&cfg);
    cfg.numerics.dt_fraction = 1.0 / 200;
    cfg.numerics.sort_every = 0; /* keep ids = storage indices for the probe */
    js_derived d;
    js_error err;
    cr_assert_eq(js_derive(&cfg, &d, &err), JS_OK);
    double r_star = d.pp_mean.r_star, kn = d.pp_mean.kn, m = d.pp_mean.m_star;
    cfg.grain.mat.cohesion = 0.2 * k * kn / (4 * M_PI * r_star); /* k_coh = 20, 40, 60 % of k_n */
    double kc = 4 * M_PI * r_star * cfg.grain.mat.cohesion, g = d.pp_mean.gamma_n;
    double expected = M_PI / sqrt((kn - kc) / m - pow(g / (2 * m), 2));
    double R = 0.5 * cfg.grain.diameter;
    /* fast enough to escape the cohesion well */
    double x[2][3] = {{-R * 1.02, 0, 0}, {R * 1.02, 0, 0}}, v[2][3] = {{0.5, 0, 0}, {-0.5, 0, 0}};
    js_sim sim;
    th_sim_with(&sim, &cfg, 2, x, v, NULL);
    th_impact r = th_run_impact(&sim, probe_pair, 100000);
    cr_expect(fabs(r.duration - expected) <= 0.01 * expected,
              "k_coh = %.0f %% of k_n: contact %.6g s, expected %.6g s", 20.0 * k, r.duration, expected);
    js_sim_free(&sim);
  }
}

Test(forces, energy_is_conserved_without_dissipation) {
  /* 1,000 grains in a closed box, e = 1, mu_s = mu_r = 0, no gravity: kinetic + rotational +
   * elastic energy drifts by less than 1e-4 (relative) over 10^5 steps. */
  js_config cfg;
  th_config_bare(&cfg);
  cfg.grain.mat.restitution = 1.0;
  cfg.init.mode = JS_INIT_LATTICE;
  cfg.init.region = JS_REGION_BOX;
  cfg.init.n_grains = 1000;
  cfg.init.spacing = 1.6;
  cfg.init.velocity_sigma = 0.3;
  cfg.box.enabled = true;
  double side = 10 * 1.6 * 200e-6 + 1e-5;
  for (int d = 0; d < 3; d++) cfg.box.lo[d] = 0, cfg.box.hi[d] = side;
  js_sim sim;
  js_error err = {0};
  cr_assert_eq(js_sim_create(&sim, &cfg, &err), JS_OK, "%s", err.msg);
  cr_assert_eq(sim.p.n, 1000);
  js_energy e0 = js_sim_energy(&sim);
  double worst = 0;
  long collisions_seen = 0;
  for (long s = 1; s <= 100000; s++) {
    cr_assert_eq(js_sim_step(&sim, &err), JS_OK, "%s", err.msg);
    if (s % 1000 == 0) {
      js_energy e = js_sim_energy(&sim);
      worst = fmax(worst, fabs(e.total - e0.total) / e0.total);
      collisions_seen += sim.stats.n_contacts;
    }
  }
  cr_log_info("energy drift over 1e5 steps: %.3g relative", worst);
  cr_expect(worst < 1e-4, "relative energy drift %.3g", worst);
  cr_expect(collisions_seen > 100, "the gas must collide (%ld contacts sampled)", collisions_seen);
  js_sim_free(&sim);
}

Test(forces, energy_with_cohesion_includes_its_potential) {
  /* Two grains collide head on with e = 1 and SJKR2 or SJKR cohesion at 60 % of the collapse
   * threshold: kinetic + elastic energy, with the cohesion potential -k_CED * int A d(delta),
   * stays within 0.1 % of the initial kinetic energy at every step through the contact. The
   * springs alone would show a gain of 1.5x the kinetic energy at the deepest overlap: there
   * 1/2 (k_n - k_coh) delta^2 holds it all, and 1/2 k_n delta^2 is 1 / 0.4 of that. */
  for (int model = 0; model < 2; model++) {
    js_config cfg;
    th_config_bare(&cfg);
    cfg.grain.mat.restitution = 1.0;
    cfg.numerics.dt_fraction = 1.0 / 200;
    cfg.contact.cohesion_model = model == 0 ? JS_COHESION_SJKR2 : JS_COHESION_SJKR;
    js_derived d;
    js_error err;
    cr_assert_eq(js_derive(&cfg, &d, &err), JS_OK);
    cfg.grain.mat.cohesion = 0.6 * d.pp_mean.kn / (4 * M_PI * d.pp_mean.r_star);
    double R = 0.5 * cfg.grain.diameter;
    double x[2][3] = {{-R * 1.02, 0, 0}, {R * 1.02, 0, 0}}, v[2][3] = {{0.5, 0, 0}, {-0.5, 0, 0}};
    js_sim sim;
    th_sim_with(&sim, &cfg, 2, x, v, NULL);
    js_energy e0 = js_sim_energy(&sim);
    double worst = 0, deepest = 0;
    for (long s = 0; s < 20000; s++) {
      cr_assert_eq(js_sim_step(&sim, &err), JS_OK, "%s", err.msg);
      js_energy e = js_sim_energy(&sim);
      worst = fmax(worst, fabs(e.total - e0.total) / e0.kinetic);
      deepest = fmax(deepest, sim.stats.max_overlap);
    }
    cr_expect(deepest > 0.005, "the grains must have touched (overlap %.3g R)", deepest);
    cr_log_info("%s: energy error through the contact %.3g of the kinetic energy", model ? "SJKR" : "SJKR2",
                worst);
    cr_expect(worst < 1e-3, "%s: energy error %.3g of the kinetic energy", model ? "SJKR" : "SJKR2", worst);
    js_sim_free(&sim);
  }
}

/* A grain resting on a plane is a damped linear oscillator (k_n of the wall, m* = m): velocity
 * Verlet keeps its perturbation decaying below js_stable_step and lets it grow above it, for both
 * velocities the damping may see and a light and a heavy damping. This is the bound the
 * preparation's step is kept under (derive.c). */
Test(forces, a_resting_contact_is_stable_below_its_stable_step_and_grows_above) {
  const js_damping_velocity schemes[2] = {JS_DAMPING_PREDICTED, JS_DAMPING_HALF};
  const double restitution[2] = {0.7, 0.3};
  for (int s = 0; s < 2; s++)
    for (int e = 0; e < 2; e++)
      for (int above = 0; above < 2; above++) {
        js_config cfg;
        th_config_bare(&cfg);
        cfg.gravity = 9.8;
        cfg.plane.enabled = true;
        cfg.grain.mat.restitution = restitution[e];
        const double R = 0.5 * cfg.grain.diameter;
        double x[1][3] = {{0, 0, R}}, v[1][3] = {{0, 0, 0}};
        js_sim sim;
        th_sim_with(&sim, &cfg, 1, x, v, NULL);
        const js_contact_pair *pw = &sim.d.pw_mean;
        const double omega = sqrt(pw->kn / pw->m_star), z_rest = R - sim.p.mass[0] * 9.8 / pw->kn;
        const double bound = js_stable_step(omega, sim.d.grain_wall.zeta, schemes[s]);
        const double amp0 = 1e-3 * (R - z_rest); /* a small push: the contact never opens while it decays */
        sim.p.x[0][2] = z_rest;
        sim.p.v[0][2] = amp0 * omega;
        js_sim_forces_now(&sim);
        js_sim_set_step(&sim, (js_step_rule){(above ? 1.05 : 0.95) * bound, schemes[s]});
        js_error err;
        double amp = 0.0;
        bool guard = false;
        for (int k = 0; k < 300 && !guard; k++) {
          guard = js_sim_step(&sim, &err) != JS_OK; /* an overlap guard: it grew without bound */
          if (k >= 250) amp = fmax(amp, fabs(sim.p.x[0][2] - z_rest) + fabs(sim.p.v[0][2]) / omega);
        }
        if (above)
          cr_expect(guard || amp > 100 * amp0, "%s, e = %g, 1.05 x the bound: amplitude %.3g of %.3g",
                    s ? "half" : "predicted", restitution[e], amp, amp0);
        else
          cr_expect(!guard && amp < amp0, "%s, e = %g, 0.95 x the bound: amplitude %.3g of %.3g",
                    s ? "half" : "predicted", restitution[e], amp, amp0);
        js_sim_free(&sim);
      }
}
