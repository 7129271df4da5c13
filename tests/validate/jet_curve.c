#include "jet_curve.h"

#include <criterion/criterion.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "h5io.h"
#include "jet.h"
#include "particles.h"

void jc_free(jet_curve *c) { free(c->t), free(c->L), free(c->ek); }

static double *read_column(hid_t f, const char *name, long n) {
  double *v = malloc((size_t)n * sizeof(double));
  js_error err = {0};
  cr_assert_not_null(v);
  cr_assert_eq(js_h5_read_doubles(f, name, v, n, 1, &err), JS_OK, "%s", err.msg);
  return v;
}

/* jetsim's own jet series and early V_jet from run.h5. */
jet_curve jc_jetsim(const char *dir) {
  char path[1024];
  snprintf(path, sizeof path, "%s/run.h5", dir);
  js_error err = {0};
  hid_t f = js_h5_open(path, &err);
  cr_assert(f >= 0, "%s", err.msg);
  jet_curve c = {.n = js_h5_rows(f, "jet/t")};
  cr_assert(c.n > 10, "%s: no jet series", path);
  c.t = read_column(f, "jet/t", c.n), c.L = read_column(f, "jet/L", c.n),
  c.ek = read_column(f, "jet/e_kin", c.n);
  cr_assert_eq(js_h5_get_attr_double(f, "v_jet_early", &c.v_early, &err), JS_OK, "%s", err.msg);
  cr_assert_eq(js_h5_get_attr_double(f, "t_v_jet_early", &c.t_early, &err), JS_OK, "%s", err.msg);
  c.ek0 = c.ek[0];
  H5Fclose(f);
  return c;
}

/* Reads LIGGGHTS' frames and measures them as jetsim measures itself (process.c: the surface
 * reference from the tip at release, then L, the early rule, E_k). */
jet_curve jc_liggghts(const char *dump, const js_config *cfg, double dt, int n_grains) {
  FILE *f = fopen(dump, "r");
  cr_assert_not_null(f, "%s: no LIGGGHTS output", dump);
  js_particles p = {0};
  js_error err = {0};
  cr_assert_eq(js_particles_alloc(&p, n_grains, &err), JS_OK);
  const js_process_config *pc = &cfg->process;
  const double D = cfg->grain.diameter, eps = pc->dbscan_eps * D,
               axis = pc->axis_radius * 0.5 * cfg->tube.diameter;
  const js_jet_rule rule = {pc->jet_window, pc->jet_clear * D, pc->jet_min_grains};
  js_jet_early early;
  js_jet_early_init(&early);
  jet_curve c = {0};
  long cap = 0, step;
  double z_meniscus = 0;
  char line[1024];
  while (fgets(line, sizeof line, f)) {
    if (strncmp(line, "ITEM: TIMESTEP", 14)) continue;
    cr_assert_eq(fscanf(f, "%ld", &step), 1);
    int n = 0;
    while (fgets(line, sizeof line, f) && strncmp(line, "ITEM: NUMBER", 12)) continue;
    cr_assert_eq(fscanf(f, "%d", &n), 1);
    cr_assert_eq(n, n_grains, "LIGGGHTS lost grains: %d of %d", n, n_grains);
    while (fgets(line, sizeof line, f) && strncmp(line, "ITEM: ATOMS", 11)) continue;
    double ek = 0;
    for (int i = 0; i < n; i++) {
      int id;
      double v[3], r;
      cr_assert_eq(fscanf(f, "%d %lf %lf %lf %lf %lf %lf %lf", &id, &p.x[i][0], &p.x[i][1], &p.x[i][2], &v[0],
                          &v[1], &v[2], &r),
                   8);
      ek +=
          0.5 * cfg->grain.density * 4.0 / 3.0 * M_PI * r * r * r * (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    }
    p.n = n;
    js_jet_tip tip;
    if (c.n == 0) /* the release */
      cr_assert_eq(js_jet_reference(&p, D, eps, pc->dbscan_min_pts, axis, &z_meniscus, &err), JS_OK);
    cr_assert_eq(js_jet_find_tip(&p, z_meniscus, eps, pc->dbscan_min_pts, axis, &tip, &err), JS_OK);
    if (c.n == cap) {
      cap = cap ? 2 * cap : 256;
      c.t = realloc(c.t, (size_t)cap * sizeof(double)), c.L = realloc(c.L, (size_t)cap * sizeof(double));
      c.ek = realloc(c.ek, (size_t)cap * sizeof(double));
      cr_assert(c.t && c.L && c.ek);
    }
    c.t[c.n] = (double)step * dt, c.L[c.n] = tip.tip_z - z_meniscus, c.ek[c.n] = ek;
    js_jet_early_add(&early, &rule, c.t[c.n], c.L[c.n], tip.jet_grains);
    c.n++;
  }
  fclose(f);
  js_particles_free(&p);
  cr_assert(c.n > 10, "%s: too few frames", dump);
  c.v_early = early.v_max, c.t_early = early.t_max, c.ek0 = c.ek[0];
  return c;
}

jc_difference jc_compare(const jet_curve *a, const jet_curve *b, double D) {
  jc_difference d = {fabs(a->v_early - b->v_early) / a->v_early, 0, 0};
  long n = a->n < b->n ? a->n : b->n;
  double scale = 0;
  for (long k = 0; k < n; k++) {
    cr_assert(fabs(a->t[k] - b->t[k]) < 1e-9, "sample %ld: t %.9g against %.9g", k, a->t[k], b->t[k]);
    if (a->t[k] >= 1e-4) scale = fmax(scale, a->ek[k]);
  }
  for (long k = 0; k < n; k++) {
    if (a->t[k] >= 1e-4) d.dek = fmax(d.dek, fabs(a->ek[k] - b->ek[k]) / scale);
    d.dL = fmax(d.dL, fabs(a->L[k] - b->L[k]) / D);
  }
  return d;
}

void jc_print(const char *name, const jet_curve *c, double D) {
  printf("  %-22s V_jet %.4f m/s at %.3f ms; L at 1/2/3 ms:", name, c->v_early, 1e3 * c->t_early);
  for (long k = 0; k < c->n; k++)
    if (k == c->n / 3 || k == 2 * c->n / 3 || k == c->n - 1) printf(" %.2f", c->L[k] / D);
  printf(" D; E_k at 0/0.5/1/2 ms:");
  for (long k = 0; k < c->n; k++)
    if (k == 0 || fabs(c->t[k] - 5e-4) < 1e-5 || fabs(c->t[k] - 1e-3) < 1e-5 || fabs(c->t[k] - 2e-3) < 1e-5)
      printf(" %.3e", c->ek[k]);
  printf(" J\n");
}
