/* `jetsweep report accuracy STUDY`: what accuracy costs, from a study with [vary] axes
 * (studies/accuracy.study). For each value of each axis (the other [vary] keys at their base
 * value, every grid point such as the seeds pooled as replicates): the mean and the seed
 * scatter (sample standard deviation) of the early V_jet and of the jet stage's E_k peak,
 * their error against the axis's reference value, and the cost (wall and CPU seconds,
 * particle-steps) against the reference's. A difference counts as an error only when it
 * exceeds twice its standard error, sqrt(s^2/n + s_ref^2/n_ref); otherwise it is reported
 * as within the scatter. Then, for 1 %, 2 % and 5 %, the cheapest value of each axis whose
 * V_jet (and, separately, E_k peak) provably stays that close to the reference: the error
 * plus twice its standard error within the tolerance. When the seed scatter alone is wider
 * than the tolerance, the axis is reported as unresolved at that tolerance. */
#include "accuracy.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "db.h"
#include "jetsim.h"
#include "replicates.h"

typedef struct {
  int n;
  double v, v2, e, e2, wall, cpu, psteps; /* sums */
} cell;

static double mean(double sum, int n) { return n > 0 ? sum / n : NAN; }

static double sdev(double sum, double sum2, int n) {
  if (n < 2) return NAN;
  double m = sum / n, var = (sum2 - n * m * m) / (n - 1);
  return var > 0 ? sqrt(var) : 0.0;
}

/* The [vary] axes' cells: cells[a][k] for value k of vary axis a. */
typedef struct {
  int axis[SW_MAX_AXES], n; /* study axis indices of the [vary] keys */
  cell *cells[SW_MAX_AXES];
} table;

static js_status collect(sqlite3 *db, const sw_study *study, long long study_id, table *t, js_error *err) {
  memset(t, 0, sizeof *t);
  for (int a = 0; a < study->n_axes; a++)
    if (study->axes[a].vary) {
      t->axis[t->n] = a;
      if (!(t->cells[t->n++] = calloc((size_t)study->axes[a].n, sizeof(cell))))
        return js_error_set(err, JS_ERR_NOMEM, "out of memory");
    }
  if (t->n == 0) return js_error_set(err, JS_ERR_INPUT, "%s: no [vary] keys: nothing to report", study->path);
  sqlite3_stmt *s;
  if (sqlite3_prepare_v2(
          db,
          "SELECT r.point, x.v_jet_early, x.e_kin_peak, r.wall_s, r.cpu_s, x.steps * x.n_grains "
          "FROM runs r JOIN results x ON x.run_id = r.id WHERE r.study_id = ?1 AND r.status = 'done' "
          "AND x.v_jet_early IS NOT NULL",
          -1, &s, NULL) != SQLITE_OK)
    return sw_db_fail(db, err);
  sqlite3_bind_int64(s, 1, study_id);
  bool row = true;
  js_status st;
  while ((st = sw_db_step(db, s, &row, err)) == JS_OK && row) {
    const char *point = (const char *)sqlite3_column_text(s, 0);
    int changed = -1, n_changed = 0, index[SW_MAX_AXES] = {0};
    for (int v = 0; v < t->n; v++) {
      const sw_axis *ax = &study->axes[t->axis[v]];
      size_t len;
      const char *val = sw_point_value(point, ax->key, &len);
      index[v] = -1;
      for (int k = 0; val && k < ax->n; k++)
        if (strlen(ax->values[k]) == len && !strncmp(ax->values[k], val, len)) index[v] = k;
      if (index[v] < 0)
        n_changed = 99; /* not a point of this study's axes */
      else if (index[v] > 0)
        changed = v, n_changed++;
    }
    if (n_changed > 1) continue;
    double v_jet = sqlite3_column_double(s, 1), ek = sqlite3_column_double(s, 2);
    for (int v = 0; v < t->n; v++) {
      if (changed >= 0 && v != changed) continue; /* a variation belongs to its own axis only */
      cell *c = &t->cells[v][index[v]];
      c->n++;
      c->v += v_jet, c->v2 += v_jet * v_jet;
      c->e += ek, c->e2 += ek * ek;
      c->wall += sqlite3_column_double(s, 3), c->cpu += sqlite3_column_double(s, 4);
      c->psteps += sqlite3_column_double(s, 5);
    }
  }
  sqlite3_finalize(s);
  return st;
}

/* Relative error of a against the reference r, and whether it exceeds twice its standard error. */
static double rel_error(double sa, double sa2, int na, double sr, double sr2, int nr, bool *significant) {
  double ma = mean(sa, na), mr = mean(sr, nr), da = sdev(sa, sa2, na), dr = sdev(sr, sr2, nr);
  double se = sqrt((isnan(da) ? 0 : da * da / na) + (isnan(dr) ? 0 : dr * dr / nr));
  *significant = fabs(ma - mr) > 2 * se;
  return (ma - mr) / mr;
}

/* |error| + 2 SE of a cell's quantity (0: V_jet, 1: E_k peak) against the reference, relative
 * to the reference's mean; for the reference itself 2 SE of its own mean (sqrt(2) s / sqrt(n)),
 * the resolution the seeds allow. */
static double error_band(const cell *c, const cell *ref, int q) {
  double sa = q ? c->e : c->v, sa2 = q ? c->e2 : c->v2, sr = q ? ref->e : ref->v, sr2 = q ? ref->e2 : ref->v2;
  double mr = mean(sr, ref->n), da = sdev(sa, sa2, c->n), dr = sdev(sr, sr2, ref->n);
  double se = sqrt((isnan(da) ? 0 : da * da / c->n) + (isnan(dr) ? 0 : dr * dr / ref->n));
  return (fabs(mean(sa, c->n) - mr) + 2 * se) / fabs(mr);
}

static void plot(const sw_study *study, const table *t, const char *dir) {
  if (mkdir(dir, 0777) != 0 && errno != EEXIST) return;
  char script[4096], data[4200];
  snprintf(script, sizeof script, "%s/%s-accuracy.gp", dir, study->name);
  FILE *gp = fopen(script, "w");
  if (!gp) return;
  fprintf(gp,
          "set terminal pngcairo size 1000,650\nset output '%s/%s-accuracy.png'\nset grid\nset logscale x\n"
          "set xlabel 'CPU time relative to the axis reference'\n"
          "set ylabel '|V_{jet} error| (%%), bars: 2 standard errors of the seed scatter'\n"
          "set key outside right noenhanced\nplot",
          dir, study->name);
  for (int v = 0; v < t->n; v++) {
    const sw_axis *ax = &study->axes[t->axis[v]];
    const cell *ref = &t->cells[v][ax->reference];
    snprintf(data, sizeof data, "%s/%s-accuracy-%s.dat", dir, study->name, ax->key);
    FILE *d = fopen(data, "w");
    if (!d) continue;
    for (int k = 0; k < ax->n; k++) {
      const cell *c = &t->cells[v][k];
      if (c->n == 0 || ref->n == 0) continue;
      double err = fabs(mean(c->v, c->n) / mean(ref->v, ref->n) - 1);
      fprintf(d, "%.6g %.6g %.6g \"%s\"\n", mean(c->cpu, c->n) / mean(ref->cpu, ref->n), 100 * err,
              100 * (error_band(c, ref, 0) - err), ax->values[k]);
    }
    fclose(d);
    fprintf(gp,
            "%s '%s' using 1:2:3 with yerrorbars lc %d pt 7 ps 1.3 title '%s', '' using 1:2:4 with labels "
            "offset 1.5,0.7 tc lt %d noenhanced notitle",
            v ? "," : "", data, v + 1, ax->key, v + 1);
  }
  fprintf(gp, "\n");
  fclose(gp);
  char *argv[] = {"gnuplot", script, NULL};
  if (js_run_program(argv) == 0) fprintf(stderr, "jetsweep: plot %s/%s-accuracy.png\n", dir, study->name);
}

/* Convergence: the last refinement of each axis, from the next cheaper value to the reference. */
static void print_convergence(FILE *out, const sw_study *study, const table *t) {
  for (int v = 0; v < t->n; v++) {
    const sw_axis *ax = &study->axes[t->axis[v]];
    const cell *ref = &t->cells[v][ax->reference];
    int prev = -1;
    for (int k = 0; k < ax->n; k++) {
      const cell *c = &t->cells[v][k];
      if (k == ax->reference || c->n == 0 || ref->n == 0 || mean(c->cpu, c->n) > mean(ref->cpu, ref->n))
        continue;
      if (prev < 0 || mean(c->cpu, c->n) > mean(t->cells[v][prev].cpu, t->cells[v][prev].n)) prev = k;
    }
    if (prev < 0) continue;
    const cell *c = &t->cells[v][prev];
    bool sig;
    double e = rel_error(c->v, c->v2, c->n, ref->v, ref->v2, ref->n, &sig);
    fprintf(
        out,
        "converged? %s: %s -> %s (reference) changes V_jet by %+.2f %%, %s the seed scatter (sd %.2f %%)\n",
        ax->key, ax->values[prev], ax->values[ax->reference], 100 * e, sig ? "BEYOND" : "within",
        100 * sdev(ref->v, ref->v2, ref->n) / mean(ref->v, ref->n));
  }
}

/* The cheapest value of each axis whose error band stays within 1, 2 and 5 % of the reference. */
static void print_cheapest(FILE *out, const sw_study *study, const table *t) {
  static const double tolerances[] = {0.01, 0.02, 0.05};
  static const char *const quantity[] = {"V_jet", "E_k peak"};
  for (int q = 0; q < 2; q++)
    for (int tol = 0; tol < 3; tol++) {
      fprintf(out, "cheapest within %.0f %% of the reference %s (error + 2 SE):", 100 * tolerances[tol],
              quantity[q]);
      for (int v = 0; v < t->n; v++) {
        const sw_axis *ax = &study->axes[t->axis[v]];
        const cell *ref = &t->cells[v][ax->reference];
        int best = -1;
        double band_ref = NAN;
        for (int k = 0; k < ax->n; k++) {
          const cell *c = &t->cells[v][k];
          if (c->n == 0 || ref->n == 0) continue;
          double band = error_band(c, ref, q);
          if (k == ax->reference) band_ref = band;
          if (!(band <= tolerances[tol])) continue;
          if (best < 0 || mean(c->cpu, c->n) < mean(t->cells[v][best].cpu, t->cells[v][best].n)) best = k;
        }
        if (best >= 0 && (best != ax->reference || band_ref <= tolerances[tol]))
          fprintf(out, " %s=%s (%.2fx)", ax->key, ax->values[best],
                  mean(t->cells[v][best].cpu, t->cells[v][best].n) / mean(ref->cpu, ref->n));
        else
          fprintf(out, " %s unresolved (scatter +-%.1f %%)", ax->key, 100 * band_ref);
      }
      fprintf(out, "\n");
    }
}

js_status sw_report_accuracy(sqlite3 *db, const sw_study *study, long long study_id, const char *dir,
                             FILE *out, js_error *err) {
  table t;
  js_status st = collect(db, study, study_id, &t, err);
  if (st != JS_OK) {
    for (int v = 0; v < t.n; v++) free(t.cells[v]);
    return st;
  }
  fprintf(out,
          "accuracy of %s (scene %s): error against each axis's reference; +- is the seed scatter (sd)\n",
          study->name, study->scene);
  fprintf(out, "%-22s %-8s %2s %18s %9s %20s %9s %9s %9s %6s %11s\n", "axis", "value", "n", "V_jet (m/s)",
          "error", "E_k peak (J)", "error", "wall (s)", "CPU (s)", "cost", "p-steps");
  for (int v = 0; v < t.n; v++) {
    const sw_axis *ax = &study->axes[t.axis[v]];
    const cell *ref = &t.cells[v][ax->reference];
    for (int k = 0; k < ax->n; k++) {
      const cell *c = &t.cells[v][k];
      if (c->n == 0) {
        fprintf(out, "%-22s %-8s %2d  (no done runs)\n", ax->key, ax->values[k], 0);
        continue;
      }
      bool sig_v = false, sig_e = false;
      double ev = ref->n ? rel_error(c->v, c->v2, c->n, ref->v, ref->v2, ref->n, &sig_v) : NAN;
      double ee = ref->n ? rel_error(c->e, c->e2, c->n, ref->e, ref->e2, ref->n, &sig_e) : NAN;
      char ev_text[32], ee_text[32];
      if (k == ax->reference)
        snprintf(ev_text, sizeof ev_text, "ref"), snprintf(ee_text, sizeof ee_text, "ref");
      else {
        snprintf(ev_text, sizeof ev_text, "%+.2f%%%s", 100 * ev, sig_v ? "" : "~");
        snprintf(ee_text, sizeof ee_text, "%+.2f%%%s", 100 * ee, sig_e ? "" : "~");
      }
      fprintf(out, "%-22s %-8s %2d %9.4f +- %6.4f %9s %11.4g +- %7.2g %9s %9.1f %9.1f %5.2fx %11.3g\n",
              ax->key, ax->values[k], c->n, mean(c->v, c->n), sdev(c->v, c->v2, c->n), ev_text,
              mean(c->e, c->n), sdev(c->e, c->e2, c->n), ee_text, mean(c->wall, c->n), mean(c->cpu, c->n),
              ref->n ? mean(c->cpu, c->n) / mean(ref->cpu, ref->n) : NAN, mean(c->psteps, c->n));
    }
  }
  fprintf(out,
          "(~: within twice the standard error of the seed scatter; cost: CPU time / the reference's)\n");
  print_convergence(out, study, &t);
  print_cheapest(out, study, &t);
  if (dir) plot(study, &t, dir);
  for (int v = 0; v < t.n; v++) free(t.cells[v]);
  return JS_OK;
}
