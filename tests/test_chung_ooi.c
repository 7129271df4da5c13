/* Chung & Ooi (2011), "Benchmark tests for verifying discrete element modelling codes at
 * particle impact level", Granular Matter 13:643-656: tests 3, 4, 6 and 7 in their
 * linear-spring (Hooke) form, against rigid-body impulse theory.
 *
 * In gross sliding the friction impulse is J_t = mu * I, I = integral of |F_n| over the
 * contact (the Coulomb limit uses |F_n|, as LIGGGHTS does). For the linear spring-dashpot
 * I follows from the analytic delta(t) (th_abs_impulse); for e -> 1 it is m*(1+e)V_n and the
 * relations become the paper's: V_t'/V_t = 1 - mu(1+e)/tan(theta), omega R = 2.5 mu (1+e) V_n.
 * Regime boundary (sphere on a plane, no initial spin): the contact slides throughout when
 * the slip V_t - omega R exceeds 3.5 mu I / m, i.e. tan(theta) > 3.5 mu (1+e). Test 4 stays
 * at least 1.5x beyond it, test 6 at least 2x, test 7 at least 3.5x: nearer the boundary the
 * elastic tangential spring falls behind mu |F_n| where F_n passes through zero into the
 * dashpot's tension at the end of the contact (it needs k_t v_slip >> mu |dF_n/dt|), and the
 * friction impulse comes out below mu I: test 7 (e = 0.5) measured 2.6 % below at 1.5x and
 * 1.6 % at 2x, within 1 % from 3.5x on. The sticking side is checked in test 4.
 * dt = t_c/100; tolerance 1 % on every closed-form quantity. */

#include <criterion/criterion.h>
#include <math.h>

#include "helpers.h"

/* integral of |k delta + gamma delta'| over the analytic contact from delta = 0 back to 0 */
static double th_abs_impulse(double k, double gamma, double m, double v0) {
  double a = gamma / (2 * m), wd = sqrt(k / m - a * a), T = M_PI / wd;
  int n = 200000;
  double h = T / n, sum = 0;
  for (int i = 0; i <= n; i++) {
    double t = i * h, ex = exp(-a * t);
    double d = v0 / wd * ex * sin(wd * t), dd = v0 * ex * (cos(wd * t) - a / wd * sin(wd * t));
    double f = fabs(k * d + gamma * dd);
    sum += (i == 0 || i == n) ? f : (i % 2 ? 4 * f : 2 * f);
  }
  return sum * h / 3;
}

/* Test 4's alumina sphere (and the material of tests 3 and 6 here) */
static void alumina(js_config *cfg) {
  th_config_bare(cfg);
  cfg->grain.diameter = 5e-3;
  cfg->grain.mat.youngs_modulus = 380e9;
  cfg->grain.mat.poisson_ratio = 0.23;
  cfg->grain.density = 4000;
  cfg->grain.mat.friction = 0.092;
  cfg->grain.mat.restitution = 0.98;
  cfg->grain.char_velocity = 3.9;
  cfg->numerics.dt_fraction = 0.01;
}

/* Test 7's aluminium-alloy spheres (Chung & Ooi: R = 0.1 m, E = 70 GPa, nu = 0.33,
 * rho = 2700, mu = 0.4, e = 0.5, V_n = 0.2 m/s) */
static void alloy(js_config *cfg) {
  th_config_bare(cfg);
  cfg->grain.diameter = 0.2;
  cfg->grain.mat.youngs_modulus = 70e9;
  cfg->grain.mat.poisson_ratio = 0.33;
  cfg->grain.density = 2700;
  cfg->grain.mat.friction = 0.4;
  cfg->grain.mat.restitution = 0.5;
  cfg->grain.char_velocity = 0.2;
  cfg->numerics.dt_fraction = 0.01;
}

static void probe_plane(const js_sim *sim, double *ov, double *vn) {
  *ov = sim->p.radius[0] - sim->p.x[0][2];
  *vn = sim->p.v[0][2];
}

typedef struct {
  double vt, vn, wy;  /* after the impact */
  double impulse_abs; /* expected integral of |F_n| */
  double mass, radius;
} plane_result;

/* A sphere hits the plane z = 0 with velocity (vt, 0, -vn) and spin (0, wy, 0). */
static plane_result plane_impact(js_config *cfg, double vt, double vn, double wy) {
  cfg->plane.enabled = true;
  double R = 0.5 * cfg->grain.diameter;
  double x[1][3] = {{0, 0, R * 1.001}}, v[1][3] = {{vt, 0, -vn}}, w[1][3] = {{0, wy, 0}};
  js_sim sim;
  th_sim_with(&sim, cfg, 1, x, v, w);
  th_run_impact(&sim, probe_plane, 1000000);
  plane_result r = {sim.p.v[0][0], sim.p.v[0][2], sim.p.w[0][1], 0, sim.p.mass[0], R};
  const js_contact_pair *c = &sim.d.pw_mean;
  r.impulse_abs = th_abs_impulse(c->kn, c->gamma_n, c->m_star, vn);
  js_sim_free(&sim);
  return r;
}

#define ASSERT_REL(value, expected, rel, ...)                                                                \
  cr_expect(fabs((value) - (expected)) <= (rel)*fabs(expected), __VA_ARGS__)

TestSuite(chung_ooi, .init = th_fp_traps, .timeout = 120);

/* Test 3: normal impact on a plane, several e: the rebound ratio is e. */
Test(chung_ooi, test3_normal_restitution) {
  for (double e = 0.2; e < 1.01; e += 0.2) {
    js_config cfg;
    alumina(&cfg);
    cfg.grain.mat.restitution = e;
    plane_result r = plane_impact(&cfg, 0.0, 3.9, 0.0);
    ASSERT_REL(r.vn, e * 3.9, 0.01, "e = %.1f: rebound %.5f m/s, expected %.5f", e, r.vn, e * 3.9);
    cr_expect(fabs(r.vt) < 1e-12 && fabs(r.wy) < 1e-9, "a normal impact must not spin");
  }
}

/* Test 4: |V| = 3.9 m/s at incident angles theta from the normal. */
Test(chung_ooi, test4_oblique_sliding) {
  const double mu = 0.092, e = 0.98;
  double boundary = 3.5 * mu * (1 + e); /* tan(theta) of the regime boundary, ~0.64 (32.5 deg) */
  for (double deg = 45; deg <= 85; deg += 10) {
    double th = deg * M_PI / 180, vt = 3.9 * sin(th), vn = 3.9 * cos(th);
    cr_assert(tan(th) > 1.5 * boundary);
    js_config cfg;
    alumina(&cfg);
    plane_result r = plane_impact(&cfg, vt, vn, 0.0);
    double dv = mu * r.impulse_abs / r.mass; /* tangential speed lost */
    /* for e = 0.98 the dashpot's tension is tiny: I is m(1+e)V_n within 0.2 % */
    ASSERT_REL(r.impulse_abs, r.mass * (1 + e) * vn, 0.002, "impulse %g", r.impulse_abs);
    ASSERT_REL(r.vt / vt, 1 - dv / vt, 0.01, "theta = %.0f: V_t'/V_t = %.5f, expected %.5f", deg, r.vt / vt,
               1 - dv / vt);
    ASSERT_REL(r.wy * r.radius, 2.5 * dv, 0.01, "theta = %.0f: omega R = %.5f, expected %.5f", deg,
               r.wy * r.radius, 2.5 * dv);
    ASSERT_REL(r.vn, e * vn, 0.01, "theta = %.0f: normal rebound %.5f, expected %.5f", deg, r.vn, e * vn);
  }
}

/* Test 4, sticking side: well below the boundary the sphere leaves rolling without gross
 * slip, so it keeps more than the sliding relation allows (V_t'/V_t > 1 - mu(1+e)/tan). */
Test(chung_ooi, test4_oblique_sticking) {
  const double mu = 0.092, e = 0.98;
  double th = atan(0.3 * 3.5 * mu * (1 + e)); /* tan = 0.3 x boundary, ~11 deg */
  double vt = 3.9 * sin(th), vn = 3.9 * cos(th);
  js_config cfg;
  alumina(&cfg);
  plane_result r = plane_impact(&cfg, vt, vn, 0.0);
  cr_expect(r.vt / vt > 1 - mu * (1 + e) / tan(th) + 0.1, "V_t'/V_t = %.4f", r.vt / vt);
  cr_expect(r.vt / vt < 1.0, "friction must slow the sphere: %.4f", r.vt / vt);
}

/* Test 6: normal velocity V_n with an initial spin, no tangential velocity: the slip is
 * -omega R; sliding throughout when |omega R| > 3.5 mu I/m. */
Test(chung_ooi, test6_spin_on_plane) {
  const double mu = 0.092, vn = 0.2;
  for (int k = 0; k < 3; k++) {
    js_config cfg;
    alumina(&cfg);
    cfg.grain.char_velocity = vn;
    double R = 0.5 * cfg.grain.diameter;
    double boundary = 3.5 * mu * (1 + 0.98) * vn / R;
    double w0 = (2.0 + 2.0 * k) * boundary; /* rad/s, 2x .. 6x the boundary */
    plane_result r = plane_impact(&cfg, 0.0, vn, w0);
    double dv = mu * r.impulse_abs / r.mass;
    /* slip = -omega R < 0: friction pushes the sphere to -x... no: slip at the contact is
     * vt - R wy = -R w0 < 0, so the tangential impulse is along +x */
    ASSERT_REL(r.vt, dv, 0.01, "w0 = %.1f: V_t' = %.6f, expected %.6f", w0, r.vt, dv);
    ASSERT_REL(r.wy * R, w0 * R - 2.5 * dv, 0.01, "w0 = %.1f: omega' R = %.6f, expected %.6f", w0, r.wy * R,
               w0 * R - 2.5 * dv);
  }
}

static void probe_pair(const js_sim *sim, double *ov, double *vn) {
  int a = js_sim_find_id(sim, 0), b = js_sim_find_id(sim, 1);
  *ov = sim->p.radius[a] + sim->p.radius[b] - (sim->p.x[b][0] - sim->p.x[a][0]);
  *vn = sim->p.v[b][0] - sim->p.v[a][0];
}

/* Test 7: two identical spheres, V_n = 0.2 m/s each, both spinning omega about z. The slip
 * of A against B is 2 omega R; each sphere gets J_t = mu I (m* = m/2, approach 2 V_n);
 * sliding throughout when 2 omega R > 7 mu I / m.
 * Run with contact.tangential_damping = off: in the LIGGGHTS law (doc/physics.md) only the spring
 * part k_t s is held to mu |F_n|, so below the limit the dashpot -gamma_t v_t acts unbounded;
 * early in a fast-slipping contact it then exceeds Coulomb and the friction impulse is no
 * longer mu I (test7_tangential_damping_exceeds_coulomb pins that down). */
static void run_test7(bool tangential_damping, double *measured_over_expected) {
  const double vn = 0.2, mu = 0.4;
  for (int k = 0; k < 3; k++) {
    js_config cfg;
    alloy(&cfg);
    cfg.contact.tangential_damping = tangential_damping;
    double R = 0.5 * cfg.grain.diameter;
    double x[2][3] = {{-R * 1.001, 0, 0}, {R * 1.001, 0, 0}};
    double v[2][3] = {{vn, 0, 0}, {-vn, 0, 0}};
    js_sim sim;
    double m = 4.0 / 3.0 * M_PI * R * R * R * cfg.grain.density;
    /* expected impulse from the grain-grain law */
    js_derived d;
    js_error err;
    cr_assert_eq(js_derive(&cfg, &d, &err), JS_OK);
    double impulse = th_abs_impulse(d.pp_mean.kn, d.pp_mean.gamma_n, d.pp_mean.m_star, 2 * vn);
    double boundary = 7 * mu * impulse / m / (2 * R);
    double w0 = (3.5 + 1.5 * k) * boundary; /* 3.5x, 5x, 6.5x the boundary */
    double w[2][3] = {{0, 0, w0}, {0, 0, w0}};
    th_sim_with(&sim, &cfg, 2, x, v, w);
    th_run_impact(&sim, probe_pair, 1000000);
    int a = js_sim_find_id(&sim, 0), b = js_sim_find_id(&sim, 1);
    double dv = mu * impulse / m;
    measured_over_expected[k] = sim.p.v[b][1] / dv;
    if (tangential_damping) {
      js_sim_free(&sim);
      continue;
    }
    ASSERT_REL(sim.p.v[a][1], -dv, 0.01, "w0 = %.3f: V_A,y = %.6f, expected %.6f", w0, sim.p.v[a][1], -dv);
    ASSERT_REL(sim.p.v[b][1], dv, 0.01, "w0 = %.3f: V_B,y = %.6f, expected %.6f", w0, sim.p.v[b][1], dv);
    ASSERT_REL(sim.p.w[a][2] * R, w0 * R - 2.5 * dv, 0.01, "w0 = %.3f: omega_A R = %.6f, expected %.6f", w0,
               sim.p.w[a][2] * R, w0 * R - 2.5 * dv);
    ASSERT_REL(sim.p.w[b][2] * R, w0 * R - 2.5 * dv, 0.01, "omega_B R = %.6f", sim.p.w[b][2] * R);
    /* normal rebound: e of the approach speed */
    ASSERT_REL(sim.p.v[b][0] - sim.p.v[a][0], 0.5 * 2 * vn, 0.01, "normal rebound %.6f",
               sim.p.v[b][0] - sim.p.v[a][0]);
    js_sim_free(&sim);
  }
}

Test(chung_ooi, test7_two_spinning_spheres) {
  double ratio[3];
  run_test7(false, ratio);
}

/* With tangential damping on, e = 0.5: the tangential impulse exceeds mu * I (by ~40 % here),
 * the signature of the unbounded dashpot in the stick branch. If this starts failing, the
 * tangential law changed. */
Test(chung_ooi, test7_tangential_damping_exceeds_coulomb) {
  double ratio[3];
  run_test7(true, ratio);
  for (int k = 0; k < 3; k++) {
    cr_log_info("test 7 with tangential damping: impulse / (mu I) = %.4f", ratio[k]);
    cr_expect(ratio[k] > 1.1, "ratio %.4f", ratio[k]);
  }
}
