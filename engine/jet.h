#pragma once
/* Measuring the jet (paper, Section 2.2 and Fig. 1c): DBSCAN (Ester et al. 1996) over grain
 * centres, accelerated by a cell grid of size eps; the tip is the top of the cluster that
 * forms the jet, on the axis; L = tip - initial free surface, V_jet = L / t. */

#include <stdbool.h>

#include "error.h"
#include "particles.h"

/* DBSCAN of n points: labels[i] = cluster (0, 1, ...) or -1 (noise). A point is core when at
 * least min_pts points (itself included) lie within eps (distance <= eps). Clusters are
 * seeded in index order and grown completely one after the other, so a border point takes
 * the first cluster that reaches it: the labels of scikit-learn's DBSCAN, up to renumbering.
 * Returns the number of clusters, or -1 (err set) when out of memory. */
int js_dbscan(const js_vec3 *x, int n, double eps, int min_pts, int *labels, js_error *err);

/* How focused the jet is, of the jet cluster's grains above z_ref (doc/beyond.md, "Focus"):
 * its width, the radius from the axis holding 80 % of the grains of its upper half (from
 * z_ref + L/2 to the tip); the spread of their velocity directions, the RMS angle from +z;
 * and the grains of its tip, within two grain diameters below the tip. NaN and 0 without a jet. */
typedef struct {
  double width;   /* m */
  double spread;  /* degrees */
  int tip_grains; /* grains */
} js_jet_focus;

typedef struct {
  double tip_z;   /* m, top of the jet cluster on the axis (grain centre); z_ref if none */
  int jet_grains; /* grains of the jet cluster above z_ref and near the axis */
  int clusters;   /* clusters among the grains looked at */
  int noise;      /* noise grains among them (dispersed, "atomized") */
  js_jet_focus focus;
} js_jet_tip;

/* Finds the tip among grains above z_ref - 3 eps: the jet cluster is the cluster with the
 * most grains above z_ref within axis_radius of the axis (x = y = 0). */
js_status js_jet_find_tip(const js_particles *p, double z_ref, double eps, int min_pts, double axis_radius,
                          js_jet_tip *tip, js_error *err);

/* L's reference at release, the initial free surface on the axis: the tip js_jet_find_tip finds
 * above the highest grain centre within 1.5 diameters of the axis. That grain alone sits on the
 * meniscus' slope, below the tip; from this reference L(0) = 0. */
js_status js_jet_reference(const js_particles *p, double diameter, double eps, int min_pts,
                           double axis_radius, double *z_ref, js_error *err);

/* The early jet velocity (the paper's max of V_jet = L/t for t <= 10 ms), made robust: a sample
 * counts only when the jet stands clear, L >= clear_height with at least min_grains grains in
 * the jet cluster above the surface. Before that, L/t of a tip that has hardly moved (or of one
 * grain thrown up) is noise that can exceed the jet's real speed. No counting sample within the
 * window: no jet formed. */
typedef struct {
  double window;       /* s after release */
  double clear_height; /* m */
  int min_grains;
} js_jet_rule;

typedef struct {
  double v_max, t_max; /* m/s, s: the largest L/t of the counting samples; NaN before the first */
  double t_clear;      /* s, the first counting sample; NaN before it */
} js_jet_early;

void js_jet_early_init(js_jet_early *e);

/* Adds the sample (t after release, L, grains of the jet cluster above the surface). */
void js_jet_early_add(js_jet_early *e, const js_jet_rule *rule, double t, double L, int grains);

static inline bool js_jet_formed(const js_jet_early *e) { return e->t_clear == e->t_clear; }
