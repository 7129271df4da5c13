#include "figure.h"

#include "db.h"
#include "fit.h"
#include "label.h"
#include "replicates.h"

#include <math.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

enum { MAX_PANELS = 12 }; /* studies in one figure: letters (a) to (l) */

/* What the figure needs of one study, read from its groups (the seeds of a point together). */
typedef struct {
  char key[256]; /* the key the study sweeps */
  int points, done, no_jet, not_done;
  bool log_x;        /* the swept values are all positive and span a factor of 20 or more */
  bool omega_varies; /* the points span more than one sqrt(k_n/m*): the beta line means something */
  sw_stored_fit fit;
} panel;

typedef struct {
  double x;          /* the swept value */
  const char *value; /* ... as the point gives it, len characters */
  int len;
  const sw_point_group *group;
} line;

static int by_x(const void *a, const void *b) {
  const double x = ((const line *)a)->x, y = ((const line *)b)->x;
  return (x > y) - (x < y);
}

/* Writes the study's data file, one line per point that has a jet: the swept value, the mean
 * early V_jet, its 95 % CI (0 below two runs) and sqrt(k_n/m*), and fills *p. */
static js_status write_panel_data(sqlite3 *db, const char *study, const char *path, panel *p, js_error *err) {
  *p = (panel){0};
  char **keys;
  int n_keys;
  js_status st = sw_swept_keys(db, study, &keys, &n_keys, err);
  if (st != JS_OK) return st;
  if (n_keys == 0)
    return js_error_set(err, JS_ERR_INPUT,
                        "study '%s': no key but init.seed has two values among its done runs yet", study);
  if (n_keys > 1) {
    st = js_error_set(err, JS_ERR_INPUT,
                      "study '%s' sweeps %d keys besides init.seed among its done runs; a panel draws one "
                      "(jetsweep plot draws each)",
                      study, n_keys);
    sw_swept_keys_free(keys, n_keys);
    return st;
  }
  snprintf(p->key, sizeof p->key, "%s", keys[0]);
  sw_point_group *g;
  int n_groups;
  st = sw_replicates_collect(db, study, &g, &n_groups, err);
  /* the points with a jet in the order of their swept value, for the panel's line */
  line *lines = st == JS_OK && n_groups > 0 ? calloc((size_t)n_groups, sizeof *lines) : NULL;
  if (st == JS_OK && n_groups > 0 && !lines) st = js_error_set(err, JS_ERR_NOMEM, "out of memory");
  int n_lines = 0;
  for (int k = 0; st == JS_OK && k < n_groups; k++) {
    p->points++, p->done += g[k].n_done, p->no_jet += g[k].n_no_jet, p->not_done += g[k].n_pending;
    size_t len;
    const char *v = sw_point_value(g[k].point, keys[0], &len);
    if (v && !isnan(g[k].v_mean)) lines[n_lines++] = (line){strtod(v, NULL), v, (int)len, &g[k]};
  }
  if (n_lines > 1) qsort(lines, (size_t)n_lines, sizeof *lines, by_x);
  FILE *d = NULL;
  if (st == JS_OK && !(d = fopen(path, "w"))) st = js_error_set(err, JS_ERR_IO, "%s: cannot write", path);
  double x_min = INFINITY, x_max = -INFINITY, w_min = INFINITY, w_max = -INFINITY;
  for (int k = 0; st == JS_OK && k < n_lines; k++) {
    const sw_point_group *pg = lines[k].group;
    x_min = fmin(x_min, lines[k].x), x_max = fmax(x_max, lines[k].x);
    w_min = fmin(w_min, pg->omega_n), w_max = fmax(w_max, pg->omega_n);
    fprintf(d, "%.*s %.9g %.9g %.9g\n", lines[k].len, lines[k].value, pg->v_mean,
            isnan(pg->v_ci95) ? 0.0 : pg->v_ci95, pg->omega_n);
  }
  free(lines);
  if (d && fclose(d) != 0 && st == JS_OK) st = js_error_set(err, JS_ERR_IO, "%s: cannot write", path);
  if (st == JS_OK && !(x_max >= x_min))
    st = js_error_set(err, JS_ERR_INPUT, "study '%s' has no done run with a jet to draw", study);
  p->log_x = x_min > 0.0 && x_max >= 20.0 * x_min;
  p->omega_varies = w_max > w_min * (1.0 + 1e-6);
  if (st == JS_OK) st = sw_fit_stored_origin(db, study, &p->fit, err);
  sw_replicates_free(g, n_groups);
  sw_swept_keys_free(keys, n_keys);
  return st;
}

static bool quotable(const char *s) { return !strchr(s, '\'') && !strchr(s, '"') && !strchr(s, '\n'); }

js_status sw_figure_write(sqlite3 *db, const char *const *studies, int n_studies, const char *png,
                          js_error *err) {
  const size_t pl = strlen(png);
  if (pl < 5 || strcmp(png + pl - 4, ".png") != 0)
    return js_error_set(err, JS_ERR_INPUT, "%s: the figure's file must end in .png", png);
  if (!quotable(png)) return js_error_set(err, JS_ERR_INPUT, "%s: no quotes in the figure's path", png);
  if (n_studies < 1 || n_studies > MAX_PANELS)
    return js_error_set(err, JS_ERR_INPUT, "a figure draws 1 to %d studies, not %d", MAX_PANELS, n_studies);
  for (int k = 0; k < n_studies; k++) {
    long long sid;
    js_status st = sw_db_study_id(db, studies[k], &sid, err);
    if (st != JS_OK) return st;
    if (sid < 0) return sw_db_unknown_study(db, studies[k], "the database", err);
    if (!quotable(studies[k]))
      return js_error_set(err, JS_ERR_INPUT, "study '%s': no quotes in a name", studies[k]);
  }
  char base[4096], script[4096 + 8], data[MAX_PANELS][4096 + 8];
  snprintf(base, sizeof base, "%.*s", (int)(pl - 4), png);
  snprintf(script, sizeof script, "%s.gp", base);
  panel p[MAX_PANELS];
  for (int k = 0; k < n_studies; k++) {
    snprintf(data[k], sizeof data[k], "%s-%c.dat", base, 'a' + k);
    js_status st = write_panel_data(db, studies[k], data[k], &p[k], err);
    if (st != JS_OK) return st;
  }
  FILE *gp = fopen(script, "w");
  if (!gp) return js_error_set(err, JS_ERR_IO, "%s: cannot write", script);
  const int panels = n_studies + 1, cols = panels < 3 ? panels : 3, rows = (panels + cols - 1) / cols;
  fprintf(gp,
          "set terminal pngcairo size %d,%d font ',10'\nset output '%s'\nset multiplot layout %d,%d\n"
          "set grid\nset ylabel 'early V_{jet} (m/s)'\nset yrange [0:*]\nset key bottom right\n"
          "set offsets graph 0.05, graph 0.05, 0, 0\n",
          480 * cols, 400 * rows, png, rows, cols);
  for (int k = 0; k < n_studies; k++) {
    fprintf(gp, "set title \"(%c) %s\\n%d points, %d runs done, %d without a jet", 'a' + k, studies[k],
            p[k].points, p[k].done, p[k].no_jet);
    if (p[k].not_done) fprintf(gp, ", %d not done", p[k].not_done);
    char label[256];
    sw_key_label(p[k].key, label, sizeof label);
    fprintf(gp, "\" noenhanced\nset xlabel '%s' noenhanced\n%s\nset xrange [*:*]\n", label,
            p[k].log_x ? "set logscale x" : "unset logscale x");
    /* a study keeps its colour and symbol in its panel and in the last one */
    fprintf(gp, "plot '%s' using 1:2:3 with yerrorbars lc %d pt %d title 'mean, 95%% CI of the seeds'\n",
            data[k], k + 1, 5 + 2 * (k % 4));
  }
  /* the last panel, Fig. 3(d): every study's points against sqrt(k_n/m*), and the beta lines */
  fprintf(gp,
          "set title \"(%c) V_jet against sqrt(k_n/m*)\\nlines: beta fitted through the origin "
          "to every run\" noenhanced\nset xlabel 'sqrt(k_n/m*) (1/s)'\nunset logscale x\n"
          "set format x '%%.0s%%c'\n" /* 200k, not 200000: six-digit tick labels run into each other */
          "set xrange [0:*]\nset offsets 0, graph 0.05, 0, 0\nset key noenhanced at graph 0.03, graph 0.97 "
          "left top Left reverse\nplot ",
          'a' + n_studies);
  for (int k = 0; k < n_studies; k++)
    fprintf(gp, "%s'%s' using 4:2:3 with yerrorbars lc %d pt %d title '%s'", k ? ", " : "", data[k], k + 1,
            5 + 2 * (k % 4), studies[k]);
  for (int k = 0; k < n_studies; k++)
    if (p[k].omega_varies && p[k].fit.have)
      fprintf(gp, ", %.9g*x lc %d title '%s: beta = %.2f ± %.2f µm, R² = %.3f'", p[k].fit.beta, k + 1,
              studies[k], 1e6 * p[k].fit.beta, 1e6 * p[k].fit.ci95, p[k].fit.r2);
  fprintf(gp, "\nunset multiplot\n");
  if (fclose(gp) != 0) return js_error_set(err, JS_ERR_IO, "%s: cannot write", script);
  char *argv[] = {"gnuplot", script, NULL};
  if (js_run_program(argv) != 0) return js_error_set(err, JS_ERR_IO, "gnuplot failed on %s", script);
  return JS_OK;
}
