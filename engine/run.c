#include "run.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>

#include "checkpoint.h"
#include "output.h"
#include "series.h"
#include "sim.h"

static double now_s(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* Steps between two events of the given interval (>= 1), or 0 when the interval is 0. */
static long steps_per(double interval, double dt) {
  if (!(interval > 0)) return 0;
  long k = lround(interval / dt);
  return k < 1 ? 1 : k;
}

static js_status make_dir(const char *dir, js_error *err) {
  if (mkdir(dir, 0777) != 0 && errno != EEXIST)
    return js_error_set(err, JS_ERR_IO, "%s: cannot create output directory: %s", dir, strerror(errno));
  return JS_OK;
}

static void progress_line(const js_sim *sim, long total, double elapsed) {
  double frac = (double)sim->step / (double)total;
  double rate = elapsed > 0 ? (double)sim->step / elapsed : 0;
  fprintf(stderr, "jetsim: t = %.4g s, step %ld/%ld (%.1f%%), %.3g steps/s, ETA %.0f s\n", js_sim_time(sim),
          sim->step, total, 100 * frac, rate, rate > 0 ? (double)(total - sim->step) / rate : 0.0);
}

js_status js_run(const js_scene *scene, const js_run_options *opt, js_run_summary *summary, js_error *err) {
  memset(summary, 0, sizeof *summary);
  const js_config *cfg = &scene->cfg;
  js_sim sim;
  js_series series = {0};
  js_run_progress *progress = calloc(1, sizeof *progress); /* 32 KiB: not on the stack */
  if (!progress) return js_error_set(err, JS_ERR_NOMEM, "out of memory");
  js_status st = make_dir(opt->out_dir, err);
  if (st != JS_OK) {
    free(progress);
    return st;
  }
  if (opt->resume) {
    char path[2 * JS_PATH_MAX];
    st = js_checkpoint_newest(opt->out_dir, path, sizeof path, err);
    if (st == JS_OK) st = js_checkpoint_read(path, cfg, &sim, &series, progress, err);
    if (st == JS_OK && !opt->quiet) fprintf(stderr, "jetsim: resuming from %s\n", path);
  } else {
    st = js_sim_create(&sim, cfg, err);
    if (st == JS_OK) {
      js_energy e = js_sim_energy(&sim);
      st = js_series_sample(&series, &sim, &e, err);
    }
  }
  if (st != JS_OK) {
    js_sim_free(&sim);
    js_series_free(&series);
    free(progress);
    return st;
  }
  const long total = (long)ceil(cfg->run_time / sim.dt - 1e-9);
  const long every_sample = steps_per(cfg->output.series_interval, sim.dt);
  const long every_snap = steps_per(cfg->output.snapshot_interval, sim.dt);
  const long every_ckpt = steps_per(cfg->output.checkpoint_interval, sim.dt);
  const long max_snaps = (long)(sizeof progress->snapshot_times / sizeof(double));
  if (every_snap > 0 && total / every_snap + 1 > max_snaps) {
    js_sim_free(&sim);
    js_series_free(&series);
    free(progress);
    return js_error_set(err, JS_ERR_INPUT, "output.snapshot_interval: %ld snapshots requested, at most %ld",
                        total / every_snap + 1, max_snaps);
  }
  const double t0 = now_s();
  double last_ckpt = t0, last_progress = t0;
  const long start_step = sim.step;
  if (every_snap > 0 && sim.step == 0 && progress->n_snapshots == 0) {
    progress->snapshot_times[0] = 0.0;
    st = js_output_snapshot(opt->out_dir, &sim, 0, progress->snapshot_times, err);
    progress->n_snapshots = 1;
  }
  while (st == JS_OK && sim.step < total) {
    st = js_sim_step(&sim, err);
    if (st != JS_OK) break;
    bool last = sim.step == total;
    if (last || sim.step % every_sample == 0) {
      js_energy e = js_sim_energy(&sim);
      st = js_series_sample(&series, &sim, &e, err);
      if (st == JS_OK) st = js_sim_check(&sim, &e, err);
    }
    if (st == JS_OK && every_snap > 0 && sim.step % every_snap == 0) {
      progress->snapshot_times[progress->n_snapshots] = js_sim_time(&sim);
      st = js_output_snapshot(opt->out_dir, &sim, progress->n_snapshots, progress->snapshot_times, err);
      progress->n_snapshots++;
    }
    double t = now_s();
    bool stop = opt->stop && *opt->stop;
    bool ckpt = (every_ckpt > 0 && sim.step % every_ckpt == 0) ||
                (cfg->output.checkpoint_wall > 0 && t - last_ckpt >= cfg->output.checkpoint_wall) || stop;
    if (st == JS_OK && ckpt && !last) {
      st = js_checkpoint_write(opt->out_dir, &sim, &series, progress, cfg->output.keep_checkpoints, err);
      last_ckpt = t;
    }
    if (st == JS_OK && stop && !last) {
      summary->interrupted = true;
      break;
    }
    if (!opt->quiet && t - last_progress >= 2.0) {
      progress_line(&sim, total, t - t0);
      last_progress = t;
    }
  }
  double wall = now_s() - t0;
  summary->steps = sim.step;
  summary->t_end = js_sim_time(&sim);
  summary->wall_s = wall;
  summary->n_grains = sim.p.n;
  summary->particle_steps_per_s = wall > 0 ? (double)(sim.step - start_step) * sim.p.n / wall : 0;
  if (st == JS_OK && !summary->interrupted) {
    st = js_output_run(opt->out_dir, scene, &sim, &series, progress->n_snapshots, wall, err);
    if (st == JS_OK) js_checkpoint_remove_all(opt->out_dir);
  }
  js_sim_free(&sim);
  js_series_free(&series);
  free(progress);
  return st;
}
