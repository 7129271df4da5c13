/* Cross-checks against Debian's liggghts (LIGGGHTS 3.8, the paper's own solver) on scenes both
 * can express: a head-on two-sphere impact and a sphere falling onto a plane, Table 2 grains
 * (E = 100 MPa, nu = 0.24, rho = 2500, V = 0.62 m/s, D = 200 um), mu = 0, no gravity.
 * LIGGGHTS: pair_style gran model hooke tangential history, fix wall/gran ... zplane.
 * Compared: the rebound/approach speed ratio and the contact duration (zero crossings of the
 * overlap, interpolated within the step), measured the same way on both outputs.
 * 1. jetsim in LIGGGHTS' scheme (numerics.damping_velocity = half, impact_correction = off)
 *    must reproduce LIGGGHTS to 1e-6: the same laws and the same integrator.
 * 2. jetsim's default scheme agrees with LIGGGHTS within 1 % at dt = t_c/200 (both converge).
 * 3. At dt = t_c/50 both are compared with the closed form (e, t_c) and their errors printed:
 *    LIGGGHTS' error there is the scheme's, see doc/engine.md ("Integration"). */

#include <criterion/criterion.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

#include "helpers.h"

typedef struct {
  double ratio, duration;
} measured;

static const double R = 100e-6, V0 = 0.5;

/* Runs LIGGGHTS on the pair (plane = false) or the sphere-plane impact; parses its per-step
 * output (time, overlap, normal velocity). */
static measured run_liggghts(bool plane, double e, double dt, long steps, double gap) {
  char dir[] = "/tmp/jetsim-lg-XXXXXX";
  cr_assert_not_null(mkdtemp(dir));
  char path[1024];
  snprintf(path, sizeof path, "%s/in.impact", dir);
  FILE *f = fopen(path, "w");
  cr_assert_not_null(f);
  fprintf(f,
          "atom_style granular\natom_modify map array\nboundary f f f\nnewton off\n"
          "communicate single vel yes\nunits si\n"
          "region reg block -0.001 0.001 -0.001 0.001 -0.001 0.001 units box\ncreate_box 1 reg\n"
          "neighbor 0.00002 bin\nneigh_modify delay 0\n"
          "fix m1 all property/global youngsModulus peratomtype 1e8\n"
          "fix m2 all property/global poissonsRatio peratomtype 0.24\n"
          "fix m3 all property/global coefficientRestitution peratomtypepair 1 %.17g\n"
          "fix m4 all property/global coefficientFriction peratomtypepair 1 0.0\n"
          "fix m5 all property/global characteristicVelocity scalar 0.62\n"
          "pair_style gran model hooke tangential history\npair_coeff * *\n"
          "timestep %.17g\nfix integr all nve/sphere\n",
          e, dt);
  if (plane) {
    fprintf(f, "fix wall all wall/gran model hooke tangential history primitive type 1 zplane 0.0\n");
    fprintf(f, "create_atoms 1 single 0 0 %.17g units box\n", R + gap);
    fprintf(f, "set atom 1 diameter %.17g density 2500 vz %.17g\n", 2 * R, -V0);
    fprintf(f, "variable d equal %.17g-z[1]\nvariable v equal vz[1]\n", R);
  } else {
    fprintf(f, "create_atoms 1 single %.17g 0 0 units box\ncreate_atoms 1 single %.17g 0 0 units box\n",
            -(R + gap), R + gap);
    fprintf(f, "set atom 1 diameter %.17g density 2500 vx %.17g\n", 2 * R, V0 / 2);
    fprintf(f, "set atom 2 diameter %.17g density 2500 vx %.17g\n", 2 * R, -V0 / 2);
    fprintf(f, "variable d equal %.17g-(x[2]-x[1])\nvariable v equal vx[2]-vx[1]\n", 2 * R);
  }
  fprintf(
      f, "variable t equal time\nfix out all print 1 \"${t} ${d} ${v}\" file %s/out.txt screen no\nrun %ld\n",
      dir, steps);
  fclose(f);
  char msg[8192];
  char *argv[] = {"/usr/bin/liggghts", "-in", path, "-log", "none", "-screen", "none", NULL};
  cr_assert_eq(th_spawn(argv, msg, sizeof msg), 0, "liggghts failed: %s", msg);
  snprintf(path, sizeof path, "%s/out.txt", dir);
  f = fopen(path, "r");
  cr_assert_not_null(f);
  char line[512];
  double t, d, v, pt = 0, pd = -gap, t0 = -1, t1 = -1, v_last = 0;
  while (fgets(line, sizeof line, f)) {
    if (line[0] == '#' || sscanf(line, "%lf %lf %lf", &t, &d, &v) != 3) continue;
    if (t0 < 0 && pd <= 0 && d > 0)
      t0 = pt + (t - pt) * (0 - pd) / (d - pd);
    else if (t0 >= 0 && t1 < 0 && pd > 0 && d <= 0)
      t1 = pt + (t - pt) * pd / (pd - d);
    pt = t, pd = d, v_last = v;
  }
  fclose(f);
  cr_assert(t0 >= 0 && t1 > t0, "no complete contact in the LIGGGHTS output");
  return (measured){fabs(v_last) / V0, t1 - t0};
}

static void probe_pair(const js_sim *sim, double *ov, double *vn) {
  int a = js_sim_find_id(sim, 0), b = js_sim_find_id(sim, 1);
  *ov = 2 * R - (sim->p.x[b][0] - sim->p.x[a][0]);
  *vn = sim->p.v[b][0] - sim->p.v[a][0];
}

static void probe_plane(const js_sim *sim, double *ov, double *vn) {
  *ov = R - sim->p.x[0][2];
  *vn = sim->p.v[0][2];
}

static measured run_jetsim(bool plane, double e, double dt_fraction, bool liggghts_scheme, double gap,
                           double *dt_out, double *tc_out) {
  js_config cfg;
  th_config_bare(&cfg);
  cfg.grain.mat.restitution = e;
  cfg.numerics.dt_fraction = dt_fraction;
  if (liggghts_scheme) {
    cfg.numerics.damping_velocity = JS_DAMPING_HALF;
    cfg.numerics.impact_correction = false;
  }
  js_sim sim;
  if (plane) {
    cfg.plane.enabled = true;
    double x[1][3] = {{0, 0, R + gap}}, v[1][3] = {{0, 0, -V0}};
    th_sim_with(&sim, &cfg, 1, x, v, NULL);
    /* LIGGGHTS takes dt from the input: use the grain-wall contact time for both */
  } else {
    double x[2][3] = {{-(R + gap), 0, 0}, {R + gap, 0, 0}}, v[2][3] = {{V0 / 2, 0, 0}, {-V0 / 2, 0, 0}};
    th_sim_with(&sim, &cfg, 2, x, v, NULL);
  }
  *dt_out = sim.dt;
  *tc_out = plane ? sim.d.pw_mean.t_contact : sim.d.pp_mean.t_contact;
  th_impact r = th_run_impact(&sim, plane ? probe_plane : probe_pair, 1000000);
  js_sim_free(&sim);
  return (measured){r.v_out / r.v_in, r.duration};
}

static void compare(bool plane) {
  const char *name = plane ? "sphere-plane" : "two-sphere";
  static const double es[] = {0.3, 0.7, 0.9};
  for (int k = 0; k < 3; k++) {
    double e = es[k], gap = 0.05 * R, dt, tc;
    for (int fine = 0; fine < 2; fine++) {
      double frac = fine ? 1.0 / 200 : 1.0 / 50;
      measured ours_lg = run_jetsim(plane, e, frac, true, gap, &dt, &tc);
      long steps = (long)(3 * tc / dt) + 100;
      measured lg = run_liggghts(plane, e, dt, steps, gap);
      measured ours = run_jetsim(plane, e, frac, false, gap, &dt, &tc);
      cr_expect(fabs(ours_lg.ratio - lg.ratio) <= 1e-6 * lg.ratio &&
                    fabs(ours_lg.duration - lg.duration) <= 1e-6 * lg.duration,
                "%s e=%.1f dt=t_c/%.0f: jetsim in LIGGGHTS' scheme %.9f / %.9g s, LIGGGHTS %.9f / %.9g s",
                name, e, 1 / frac, ours_lg.ratio, ours_lg.duration, lg.ratio, lg.duration);
      if (fine)
        cr_expect(fabs(ours.ratio - lg.ratio) <= 0.01 * lg.ratio &&
                      fabs(ours.duration - lg.duration) <= 0.01 * lg.duration,
                  "%s e=%.1f dt=t_c/200: jetsim %.6f / %.6g s, LIGGGHTS %.6f / %.6g s", name, e, ours.ratio,
                  ours.duration, lg.ratio, lg.duration);
      cr_log_info("%s e=%.1f dt=t_c/%.0f: ratio-e: LIGGGHTS %+.3f %%, jetsim %+.3f %%; t_c: LIGGGHTS %+.3f "
                  "%%, jetsim %+.3f %%",
                  name, e, 1 / frac, 100 * (lg.ratio - e) / e, 100 * (ours.ratio - e) / e,
                  100 * (lg.duration - tc) / tc, 100 * (ours.duration - tc) / tc);
    }
  }
}

TestSuite(liggghts, .timeout = 300);

Test(liggghts, two_sphere_impact) { compare(false); }
Test(liggghts, sphere_plane_impact) { compare(true); }
