/* The whole-run row: jetsim's whole process against LIGGGHTS 3.8, the time to the same result.
 * 1. jetsim runs the scene (fill, settle, press, hold, fall, release, jet, run.h5 written) as a
 *    process on one thread twice: with the paper's protocol (0.8.0's preparation: t_c/50 in every
 *    stage, PAPER_PROTOCOL) and with its defaults (the preparation's own step, doc/engine.md),
 *    whose V_jet doc/time-to-result.md shows to be the same within the seed scatter; the first's
 *    run.h5 gives each stage's steps and wall time and the press.
 * 2. LIGGGHTS gets the same grains at t = 0 (the scene's fill, written through engine/export.c),
 *    the same laws (Hooke, tangential history, k_t = 0.285714286 k_n, CDT rolling), the tube and
 *    its bottom as primitive walls, the ball as an STL icosphere (5,120 facets) that
 *    fix move/mesh drives down at press.speed from the height jetsim's press started at, and the
 *    same number of steps in every stage: settle, press, hold (the ball still), fall (no
 *    gravity), release (the ball removed, -V0), jet. The mesh has the grain's material (the
 *    data file's one atom type), so jetsim's ball is given the grain's friction for this row.
 * LIGGGHTS is told how long each stage lasts; jetsim finds out (its end checks are in its time),
 * and its overlap hold moves the ball a little where LIGGGHTS' stays still. What is compared is the
 * cost of the same process, not its result. Rounds alternate the three; medians. */

#include "whole_run.h"

#include <math.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "export.h"
#include "h5io.h"
#include "liggghts_deck.h"
#include "process.h"
#include "scene.h"
#include "sim.h"
#include "spawn.h"
#include "timing.h"

enum { MAX_ROUNDS = 16, STAGES = 5 };
static const char *const STAGE[STAGES] = {"settle", "press", "hold", "fall", "jet"};

/* What jetsim's run did, from its run.h5. */
typedef struct {
  double steps[STAGES], wall[STAGES];
  double press_time, press_end_z, dt, v0;
  double fill_wall;
} run_record;

static bool read_record(const char *dir, run_record *r) {
  char path[1200];
  snprintf(path, sizeof path, "%s/run.h5", dir);
  js_error err = {0};
  hid_t f = js_h5_open(path, &err);
  if (f < 0) return false;
  bool ok = true;
  for (int k = 0; k < STAGES; k++) {
    char name[64];
    snprintf(name, sizeof name, "cost_%s_steps", STAGE[k]);
    ok = ok && js_h5_get_attr_double(f, name, &r->steps[k], &err) == JS_OK;
    snprintf(name, sizeof name, "cost_%s_wall_s", STAGE[k]);
    ok = ok && js_h5_get_attr_double(f, name, &r->wall[k], &err) == JS_OK;
  }
  ok = ok && js_h5_get_attr_double(f, "cost_press_time", &r->press_time, &err) == JS_OK;
  ok = ok && js_h5_get_attr_double(f, "press_end_z", &r->press_end_z, &err) == JS_OK;
  ok = ok && js_h5_get_attr_double(f, "dt", &r->dt, &err) == JS_OK;
  ok = ok && js_h5_get_attr_double(f, "v0", &r->v0, &err) == JS_OK;
  ok = ok && js_h5_get_attr_double(f, "cost_fill_wall_s", &r->fill_wall, &err) == JS_OK;
  H5Fclose(f);
  return ok;
}

/* The scene's grains at t = 0, as jetsim fills them; *skin: jetsim's neighbour skin. */
static bool write_fill(const js_config *cfg, const char *path, double *skin) {
  js_sim sim;
  js_error err = {0};
  if (js_sim_create(&sim, cfg, &err) != JS_OK) return fprintf(stderr, "bench: whole: %s\n", err.msg), false;
  double lo[3], hi[3];
  js_export_tube_box(&sim.p, cfg, lo, hi);
  js_status st =
      js_export_lammps_data(path, &sim.p, cfg->grain.density, lo, hi, "jetsim bench: the fill", &err);
  if (st != JS_OK) fprintf(stderr, "bench: whole: %s\n", err.msg);
  *skin = sim.skin;
  js_sim_free(&sim);
  return st == JS_OK;
}

/* The LIGGGHTS deck of the whole protocol, each stage as many steps as jetsim's took. */
static bool write_deck(const char *path, const char *data, const char *stl, const js_config *cfg,
                       const run_record *r, double skin) {
  FILE *f = fopen(path, "w");
  if (!f) return false;
  th_liggghts_preamble(f, data, cfg, r->dt, skin);
  fprintf(f, "thermo 100000\n");
  fprintf(f, "run %.0f\n", r->steps[0]);
  th_liggghts_ball_press(f, stl, cfg->process.press_speed);
  fprintf(f, "run %.0f\nunfix press\nrun %.0f\n", r->steps[1], r->steps[2]);
  if (r->steps[3] > 0)
    fprintf(f, "unfix g\nrun %.0f\nfix g all gravity %.17g vector 0 0 -1\n", r->steps[3], cfg->gravity);
  fprintf(f, "unfix ball\nunfix cad\n");
  if (r->v0 > 0) fprintf(f, "velocity all set NULL NULL %.17g sum yes units box\n", -r->v0);
  fprintf(f, "run %.0f\n", r->steps[4]);
  return fclose(f) == 0;
}

/* The loop times of the deck's runs, in order, from LIGGGHTS' log; returns how many. */
static int loop_times(const char *log, double *t, int max) {
  FILE *f = fopen(log, "r");
  if (!f) return 0;
  char line[512];
  int n = 0;
  while (n < max && fgets(line, sizeof line, f))
    if (sscanf(line, "Loop time of %lf", &t[n]) == 1) n++;
  fclose(f);
  return n;
}

/* The keys that give the paper's protocol, jetsim 0.8.0's preparation: t_c/50 with the predicted
 * velocity in every stage, the ball 0.5 D above the pile, a constant press speed. */
static const char *const PAPER_PROTOCOL[] = {"numerics.preparation_dt_fraction=0.02",
                                             "numerics.preparation_damping_velocity=predicted",
                                             "press.gap=0.5", "press.speed_max=0.05", NULL};

/* jetsim run SCENE into out on one thread, the ball with the grain's material (the LIGGGHTS deck's
 * mesh has the one atom type's), with the extra --set assignments; its wall time, or < 0. */
static double run_jetsim(const char *jetsim, const char *scene_path, const char *out,
                         const char *const *extra) {
  char *argv[32] = {(char *)jetsim,
                    "run",
                    (char *)scene_path,
                    "--set",
                    "ball.friction=grain",
                    "--set",
                    "ball.rolling_friction=grain",
                    "--out",
                    (char *)out,
                    "--quiet",
                    "--threads",
                    "1"};
  int a = 12;
  for (int k = 0; extra && extra[k] && a < 30; k++) argv[a++] = "--set", argv[a++] = (char *)extra[k];
  argv[a] = NULL;
  return bench_timed_child((js_child){.argv = argv}, NULL);
}

static double total_steps(const run_record *r) {
  double n = 0;
  for (int k = 0; k < STAGES; k++) n += r->steps[k];
  return n;
}

void bench_whole_run(const char *scene_path, const char *dir, int rounds) {
  const char *jetsim = getenv("JETSIM") ? getenv("JETSIM") : "bin/jetsim";
  js_scene scene;
  js_error err = {0};
  if (js_scene_open(&scene, scene_path, NULL, 0, &err) != JS_OK) {
    fprintf(stderr, "bench: whole: %s\n", err.msg);
    return;
  }
  char out[1100], data[1100], stl[1100], deck[1100], log[1100];
  snprintf(data, sizeof data, "%s/whole-fill.data", dir);
  snprintf(stl, sizeof stl, "%s/whole-ball.stl", dir);
  snprintf(deck, sizeof deck, "%s/whole.liggghts", dir);
  snprintf(log, sizeof log, "%s/whole-liggghts.log", dir);
  double tj[MAX_ROUNDS], tp[MAX_ROUNDS], tl[MAX_ROUNDS], stage_l[MAX_ROUNDS][STAGES + 1] = {{0}};
  run_record rec[MAX_ROUNDS], def[MAX_ROUNDS];
  bool deck_written = false;
  int done = 0;
  printf("\n## Whole run: %s, jetsim (1 thread) with its defaults and with the paper's protocol, against "
         "LIGGGHTS 3.8 (1 rank) on the paper's protocol\n",
         scene_path);
  for (int r = 0; r < rounds; r++) {
    /* the paper's protocol: its steps are the deck's, stage by stage */
    snprintf(out, sizeof out, "%s/whole-jetsim-paper-%d", dir, r);
    tp[r] = run_jetsim(jetsim, scene_path, out, PAPER_PROTOCOL);
    if (tp[r] < 0 || !read_record(out, &rec[r])) {
      fprintf(stderr, "bench: whole: %s did not run the scene\n", jetsim);
      break;
    }
    snprintf(out, sizeof out, "%s/whole-jetsim-%d", dir, r);
    tj[r] = run_jetsim(jetsim, scene_path, out, NULL);
    if (tj[r] < 0 || !read_record(out, &def[r])) {
      fprintf(stderr, "bench: whole: %s did not run the scene with its defaults\n", jetsim);
      break;
    }
    if (!deck_written) { /* the protocol of the first round's run, for every LIGGGHTS round */
      double start_z = rec[r].press_end_z + scene.cfg.process.press_speed * rec[r].press_time;
      double skin = 0;
      deck_written = write_fill(&scene.cfg, data, &skin) &&
                     th_liggghts_ball_stl(stl, scene.cfg.ball.radius, start_z, 4) &&
                     write_deck(deck, data, stl, &scene.cfg, &rec[r], skin);
      if (!deck_written) {
        fprintf(stderr, "bench: whole: cannot write the LIGGGHTS files in %s\n", dir);
        break;
      }
    }
    /* not -screen none: LIGGGHTS' STL reader writes to the screen unchecked and crashes without one */
    char *largv[] = {"liggghts", "-in", deck, "-log", log, NULL};
    tl[r] = bench_timed_child((js_child){.argv = largv, .search_path = true}, NULL);
    if (tl[r] < 0) {
      fprintf(stderr, "bench: whole: liggghts failed (see %s)\n", log);
      break;
    }
    double lt[STAGES + 1];
    int n = loop_times(log, lt, STAGES + 1);
    int has_fall = rec[0].steps[3] > 0;
    /* the deck's runs: settle, press, hold, [fall], jet */
    for (int k = 0, run = 0; k < STAGES && run < n; k++)
      if (k != 3 || has_fall) stage_l[r][k] = lt[run++];
    printf("  round %d: jetsim %.1f s (defaults), %.1f s (the paper's protocol), LIGGGHTS %.1f s\n", r + 1,
           tj[r], tp[r], tl[r]);
    done++;
  }
  if (done > 0) {
    double mj = bench_median(tj, done), mp = bench_median(tp, done), ml = bench_median(tl, done);
    printf(
        "\n| whole run (wall s, median of %d) | jetsim, defaults | jetsim, the paper's protocol | LIGGGHTS, "
        "the "
        "paper's protocol | time to the same result: LIGGGHTS / jetsim defaults | at equal steps: LIGGGHTS / "
        "jetsim |\n|---|---|---|---|---|---|\n| %s (steps %.0f / %.0f / %.0f) | %.1f | %.1f | %.1f | %.2f x "
        "| %.2f x "
        "|\n",
        done, scene_path, total_steps(&def[0]), total_steps(&rec[0]), total_steps(&rec[0]), mj, mp, ml,
        ml / mj, ml / mp);
    printf("\n| stage | steps: defaults / the paper's protocol | jetsim defaults (s) | jetsim, the paper's "
           "protocol "
           "(s) | LIGGGHTS loop (s) | LIGGGHTS / jetsim defaults |\n|---|---|---|---|---|---|\n");
    for (int k = 0; k < STAGES; k++) {
      double wj[MAX_ROUNDS], wp[MAX_ROUNDS], wl[MAX_ROUNDS];
      for (int r = 0; r < done; r++) wj[r] = def[r].wall[k], wp[r] = rec[r].wall[k], wl[r] = stage_l[r][k];
      double a = bench_median(wj, done), p = bench_median(wp, done), b = bench_median(wl, done);
      char ratio[32] = "-";
      if (a > 0 && b > 0) snprintf(ratio, sizeof ratio, "%.2f x", b / a);
      printf("| %s | %.0f / %.0f | %.1f | %.1f | %.1f | %s |\n", STAGE[k], def[0].steps[k], rec[0].steps[k],
             a, p, b, ratio);
    }
  }
  js_scene_free(&scene);
}
