#pragma once
/* The replicates of a study's points grouped: the runs whose overrides differ only in
 * init.seed (seeds swept, or replicates = N) are one point, summarised by the mean early V_jet
 * of the runs that formed a jet, its 95 % confidence interval (Student's t), and how many runs
 * formed no jet. One packing is not a measurement: this is what the reports show. */

#include <sqlite3.h>

#include "jetsim.h"

typedef struct {
  char *point;    /* the overrides without init.seed, "key=value" lines (owned) */
  int n_done;     /* runs done */
  int n_jet;      /* ... of which formed a jet (their V_jet is in the mean) */
  int n_no_jet;   /* ... of which formed no jet (jet_formed = 0) */
  int n_pending;  /* runs not done: pending, running, interrupted or failed */
  double v_mean;  /* m/s, mean early V_jet over n_jet runs; NaN when none */
  double v_sd;    /* m/s, sample standard deviation; NaN below 2 runs */
  double v_ci95;  /* m/s, half-width of the 95 % confidence interval of the mean; NaN below 2 */
  double omega_n; /* 1/s, sqrt(k_n/m*) of the point (the same for every seed) */
} sw_point_group;

/* The study's groups in the order of their overrides. *groups is the caller's to free with
 * sw_replicates_free; an unknown study gives none. */
js_status sw_replicates_collect(sqlite3 *db, const char *study, sw_point_group **groups, int *n,
                                js_error *err);

void sw_replicates_free(sw_point_group *groups, int n);

/* The keys the study sweeps: those with more than one numeric value among its done runs,
 * init.seed left out, sorted. *keys (each key and the array) is the caller's to free with
 * sw_swept_keys_free. */
js_status sw_swept_keys(sqlite3 *db, const char *study, char ***keys, int *n, js_error *err);
void sw_swept_keys_free(char **keys, int n);

/* The value of key in a point's "key=value" lines, or NULL (points into point). */
const char *sw_point_value(const char *point, const char *key, size_t *len);

/* Half-width of the two-sided 95 % interval of a mean of n values with sample sd (t quantile). */
double sw_ci95(double sd, int n);
