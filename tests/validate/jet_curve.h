#pragma once
/* The jet measured alike in jetsim and in LIGGGHTS (make validate): jetsim's own series from
 * run.h5, and LIGGGHTS' dumped frames measured by jetsim's tip search (engine/jet.c: DBSCAN, the
 * tip at release as L's reference, the early-V_jet rule) and E_k = sum m v^2 / 2; then the two
 * curves compared sample by sample. Used by tests/validate/test_release.c and test_history.c. */

#include "config.h"

typedef struct {
  long n;
  double *t, *L, *ek;  /* per sample: s after release, m, J */
  double v_early;      /* m/s, NaN if no jet formed */
  double t_early, ek0; /* s; J at release (after the kick) */
} jet_curve;

void jc_free(jet_curve *c);

/* jetsim's jet series and early V_jet from dir/run.h5. */
jet_curve jc_jetsim(const char *dir);

/* LIGGGHTS' frames in dump (id x y z vx vy vz radius, every jet.interval steps from the release
 * at step 0, time step dt), measured as process.c measures jetsim's. */
jet_curve jc_liggghts(const char *dump, const js_config *cfg, double dt, int n_grains);

typedef struct {
  double dv;  /* relative difference of the early V_jet */
  double dek; /* largest |E_k difference| over the samples, relative to E_k's largest value after 0.1 ms */
  double dL;  /* largest |L difference| over the samples, in grain diameters */
} jc_difference;

/* b against a, sample by sample (the samples must be at the same times). */
jc_difference jc_compare(const jet_curve *a, const jet_curve *b, double D);

/* One line: V_jet, L at 1/3, 2/3 and the end, E_k at 0, 0.5, 1 and 2 ms. */
void jc_print(const char *name, const jet_curve *c, double D);
