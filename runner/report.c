#include "report.h"

#include "csv.h"
#include "db.h"
#include "runs_csv.h"
#include "fit.h"
#include "replicates.h"
#include "jetsim.h"
#include "label.h"

#include <errno.h>
#include <math.h>
#include <stdbool.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

void sw_report_one_line(const char *point, char *out, size_t len) {
  snprintf(out, len, "%s", point);
  for (char *p = out; *p; p++)
    if (*p == '\n') *p = p[1] ? ' ' : '\0';
}

static void csv_row(void *user, const sw_result_row *r) {
  FILE *out = user;
  char line[2048];
  sw_report_one_line(r->point, line, sizeof line);
  sw_csv_text(out, r->run);
  fputc(',', out);
  sw_csv_text(out, r->status);
  fputc(',', out);
  sw_csv_text(out, line);
  fputc(',', out);
  sw_csv_number(out, r->v_jet_early);
  fputc(',', out);
  sw_csv_number(out, r->t_v_jet_early);
  fputc(',', out);
  sw_csv_number(out, r->omega_n);
  fputc(',', out);
  sw_csv_text(out, r->failure);
  fputc('\n', out);
}

js_status sw_report_csv(sqlite3 *db, const char *study, FILE *out, js_error *err) {
  fputs("run,status,overrides,v_jet_early_m_s,t_v_jet_early_s,sqrt_kn_over_mstar_1_s,failure\n", out);
  return sw_db_each_result(db, study, csv_row, out, err);
}

js_status sw_report_export(sqlite3 *db, const char *study, const char *path, js_error *err) {
  char tmp[4096];
  snprintf(tmp, sizeof tmp, "%s.tmp", path);
  FILE *f = fopen(tmp, "w");
  if (!f) return js_error_set(err, JS_ERR_IO, "%s: cannot write: %s", tmp, strerror(errno));
  js_status st = sw_runs_csv(db, study, f, err);
  if (fclose(f) != 0 && st == JS_OK) st = js_error_set(err, JS_ERR_IO, "%s: write failed", tmp);
  if (st == JS_OK && rename(tmp, path) != 0)
    st = js_error_set(err, JS_ERR_IO, "%s: cannot rename to %s: %s", tmp, path, strerror(errno));
  if (st != JS_OK) unlink(tmp);
  return st;
}

static int run_gnuplot(const char *script) {
  char *argv[] = {"gnuplot", (char *)script, NULL};
  return js_run_program(argv);
}

/* One plot per swept key: each point's mean V_jet with its 95 % CI as the error bar (the seeds of
 * a point together), into the script gp; returns the plots written. */
static int plot_per_key(FILE *gp, const char *study, const char *dir, char **keys, int n_keys,
                        const sw_point_group *g, int n_groups) {
  int plots = 0;
  for (int q = 0; q < n_keys; q++) {
    const char *key = keys[q];
    char data[4096];
    snprintf(data, sizeof data, "%s/%s-vjet-%s.dat", dir, study, key);
    FILE *d = fopen(data, "w");
    if (!d) continue;
    for (int k = 0; k < n_groups; k++) {
      size_t len;
      const char *v = sw_point_value(g[k].point, key, &len);
      if (v && !isnan(g[k].v_mean))
        fprintf(d, "%.*s %.9g %.9g\n", (int)len, v, g[k].v_mean, isnan(g[k].v_ci95) ? 0.0 : g[k].v_ci95);
    }
    fclose(d);
    char label[256];
    sw_key_label(key, label, sizeof label);
    /* points with their bars, not joined; the offsets keep the end points' bars off the frame */
    fprintf(gp,
            "set output '%s/%s-vjet-%s.png'\nset xlabel '%s' noenhanced\nset offsets graph 0.05, graph 0.05, "
            "0, 0\n"
            "plot '%s' using 1:2:3 with yerrorbars pt 7 title '%s (mean, 95%% CI of the seeds)' noenhanced\n",
            dir, study, key, label, data, study);
    plots++;
  }
  return plots;
}

/* Fig. 3(d): V_jet against sqrt(k_n/m*), each point's mean and CI, and the fitted beta line (fit,
 * when there is one); returns the plots written (0 or 1). */
static int plot_beta(FILE *gp, const char *study, const char *dir, const sw_point_group *g, int n_groups,
                     const sw_stored_fit *fit) {
  char data[4096];
  snprintf(data, sizeof data, "%s/%s-beta.dat", dir, study);
  FILE *d = fopen(data, "w");
  int n = 0;
  for (int k = 0; d && k < n_groups; k++)
    if (!isnan(g[k].v_mean) && !isnan(g[k].omega_n))
      fprintf(d, "%.9g %.9g %.9g\n", g[k].omega_n, g[k].v_mean, isnan(g[k].v_ci95) ? 0.0 : g[k].v_ci95), n++;
  if (d) fclose(d);
  if (n == 0) return 0;
  fprintf(gp,
          "set output '%s/%s-beta.png'\nset xlabel 'sqrt(k_n/m*) (1/s)' noenhanced\nset xrange [0:*]\n"
          "set yrange [0:*]\nset offsets 0, graph 0.05, 0, 0\n",
          dir, study);
  if (!isnan(fit->beta))
    fprintf(gp,
            "plot '%s' using 1:2:3 with yerrorbars pt 7 title '%s (mean, 95%% CI)' noenhanced, %.9g*x "
            "title 'beta = %.3g m, 95%% CI +-%.2g m, R^2 = %.3f' noenhanced\n",
            data, study, fit->beta, fit->beta, fit->ci95, fit->r2);
  else
    fprintf(gp, "plot '%s' using 1:2:3 with yerrorbars pt 7 title '%s (mean, 95%% CI)'\n", data, study);
  return 1;
}

js_status sw_report_plot(sqlite3 *db, const char *study, const char *dir, js_error *err) {
  if (mkdir(dir, 0777) != 0 && errno != EEXIST)
    return js_error_set(err, JS_ERR_IO, "%s: %s", dir, strerror(errno));
  char script[4096];
  snprintf(script, sizeof script, "%s/%s-plots.gp", dir, study);
  FILE *gp = fopen(script, "w");
  if (!gp) return js_error_set(err, JS_ERR_IO, "%s: cannot write", script);
  /* the legend below the plot, where it covers no data */
  fprintf(gp,
          "set terminal pngcairo size 900,600\nset grid\nset ylabel 'early V_{jet} (m/s)'\nset key below\n");
  char **keys;
  int n_keys;
  js_status st = sw_swept_keys(db, study, &keys, &n_keys, err);
  if (st != JS_OK) return fclose(gp), st;
  sw_point_group *g;
  int n_groups;
  st = sw_replicates_collect(db, study, &g, &n_groups, err);
  if (st != JS_OK) {
    sw_swept_keys_free(keys, n_keys), fclose(gp);
    return st;
  }
  int plots = plot_per_key(gp, study, dir, keys, n_keys, g, n_groups);
  sw_swept_keys_free(keys, n_keys);
  sw_stored_fit fit = {false, NAN, NAN, NAN};
  st = sw_fit_stored_origin(db, study, &fit, err);
  if (st == JS_OK) plots += plot_beta(gp, study, dir, g, n_groups, &fit);
  sw_replicates_free(g, n_groups);
  fclose(gp);
  if (st != JS_OK) return st;
  if (plots == 0)
    return js_error_set(err, JS_ERR_INPUT, "study '%s' has no done runs with a jet to plot", study);
  if (run_gnuplot(script) != 0) return js_error_set(err, JS_ERR_IO, "gnuplot failed on %s", script);
  return JS_OK;
}
