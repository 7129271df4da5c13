#include "run.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>

double js_clock_s(void) {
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

/* The output keys' intervals in steps of the current dt. */
static void output_intervals(js_driver *r) {
  const js_output_config *out = &r->scene->cfg.output;
  r->every_sample = steps_per(out->series_interval, r->sim.dt);
  r->every_snap = steps_per(out->snapshot_interval, r->sim.dt);
  r->every_ckpt = steps_per(out->checkpoint_interval, r->sim.dt);
}

void js_driver_set_step(js_driver *r, js_step_rule rule) {
  js_sim_set_step(&r->sim, rule);
  output_intervals(r);
}

/* A row of DIR/thermo.log every output.log_steps steps (of every step size: a step is a step). */
static void thermo_row(js_driver *r) {
  const int every = r->scene->cfg.output.log_steps;
  if (every <= 0 || r->thermo_failed || r->sim.step % every != 0) return;
  if (!js_thermo_row(r->opt->out_dir, &r->sim, r->stage ? r->stage(r) : "run")) {
    fprintf(stderr, "jetsim: warning: cannot write %s/thermo.log: no thermo log for this run\n",
            r->opt->out_dir);
    r->thermo_failed = true;
  }
}

static js_status sample(js_driver *r, js_error *err) {
  js_energy e = js_sim_energy(&r->sim);
  js_status st = js_series_sample(&r->main, &r->sim, &e, err);
  return st == JS_OK ? js_sim_check(&r->sim, &e, err) : st;
}

/* The newest checkpoint of the run that reads whole, past any that are damaged (each set aside,
 * with a warning): one whose keys differ is an error, not a reason to go further back. */
static js_status resume_newest_intact(js_driver *r, js_error *err) {
  char path[2 * JS_PATH_MAX];
  for (;;) {
    js_status st = js_checkpoint_newest(r->opt->out_dir, true, path, sizeof path, err);
    if (st != JS_OK) return st;
    st = js_checkpoint_read(path, &r->scene->cfg, JS_KEYS_PHYSICS, &r->sim, r->all, 2, r->progress, err);
    if (st == JS_OK) {
      fprintf(stderr, "jetsim: resuming from %s\n", path);
      return JS_OK;
    }
    if (st != JS_ERR_IO) return st;
    js_sim_free(&r->sim);
    for (int k = 0; k < 2; k++) r->all[k]->n = 0;
    js_checkpoint_set_aside(path, err->msg);
  }
}

/* One line into DIR/progress.log (appended, so that a resumed run's log goes on), the wall
 * seconds since the run's start first. A log that cannot be written costs the run nothing: a
 * warning once, then no log. */
static void log_progress(js_driver *r, double now, const char *line) {
  if (r->log_failed) return;
  char path[JS_PATH_MAX + 32];
  snprintf(path, sizeof path, "%s/progress.log", r->opt->out_dir);
  FILE *f = fopen(path, "a");
  bool ok = f && fprintf(f, "%.1f s: %s\n", now - r->t0, line) > 0;
  if (f && fclose(f) != 0) ok = false;
  if (!ok) {
    fprintf(stderr, "jetsim: warning: cannot write %s: no progress log for this run\n", path);
    r->log_failed = true;
  }
}

js_status js_driver_open(js_driver *r, const js_scene *scene, const js_run_options *opt, const char *from,
                         js_error *err) {
  memset(r, 0, sizeof *r);
  r->t0 = js_clock_s(); /* the run's wall time includes making the grains */
  r->scene = scene;
  r->opt = opt;
  js_series_init_main(&r->main);
  js_series_init_jet(&r->jet);
  r->all[0] = &r->main, r->all[1] = &r->jet;
  r->progress = calloc(1, sizeof *r->progress); /* 32 KiB: not on the stack */
  if (!r->progress) return js_error_set(err, JS_ERR_NOMEM, "out of memory");
  r->progress->section = opt->section;
  r->clock = (js_snapshot_clock){0.0, "s since the run's start"};
  js_status st = js_make_dirs(opt->out_dir, err);
  if (st != JS_OK) return st;
  if (from) {
    st = js_checkpoint_read(from, &scene->cfg, JS_KEYS_PREPARATION, &r->sim, r->all, 0, r->progress, err);
    if (st == JS_OK) /* not a progress line: where a run began is worth keeping in any log */
      fprintf(stderr, "jetsim: starting from the prepared state %s\n", from);
  } else if (opt->resume) {
    st = resume_newest_intact(r, err);
  } else {
    if (opt->pile) {
      st = js_checkpoint_read_grains(opt->pile, &scene->cfg, opt->first_step, &r->sim, err);
      if (st == JS_OK) js_sim_begin(&r->sim);
    } else {
      st = js_sim_create_stepping(&r->sim, &scene->cfg, opt->first_step, err);
    }
    if (st == JS_OK) st = js_sim_check_start(&r->sim, err);
    if (st == JS_OK) st = sample(r, err);
  }
  if (st != JS_OK) return st;
  output_intervals(r);
  r->last_ckpt = r->last_progress = js_clock_s();
  r->start_step = r->last_progress_step = r->sim.step;
  char line[JS_PATH_MAX + 160];
  snprintf(line, sizeof line, "%s at step %ld, t = %.5g s%s%s", opt->resume ? "resumed" : "started",
           r->sim.step, js_sim_time(&r->sim),
           opt->eta_from ? "; the ETA of stages to come from the steps of " : "",
           opt->eta_from ? opt->eta_from : "");
  log_progress(r, r->last_progress, line);
  if (r->every_snap > 0 && r->sim.step == 0 && r->progress->n_snapshots == 0) {
    r->progress->snapshot_times[0] = 0.0;
    st = js_output_snapshot(opt->out_dir, &r->sim, 0, r->progress->snapshot_times,
                            r->progress->snapshot_walls, &r->clock, err);
    r->progress->n_snapshots = 1;
  }
  return st;
}

js_status js_driver_checkpoint(js_driver *r, js_error *err) {
  r->last_ckpt = js_clock_s();
  return js_checkpoint_write(r->opt->out_dir, &r->sim, r->all, 2, r->progress,
                             r->scene->cfg.output.keep_checkpoints, err);
}

js_status js_driver_step(js_driver *r, js_error *err) {
  js_sim *sim = &r->sim;
  js_status st = js_sim_step(sim, err);
  if (st != JS_OK) return st;
  thermo_row(r);
  const long steps = js_sim_steps_at_dt(sim); /* the intervals count steps of the current dt */
  if (steps % r->every_sample == 0) st = sample(r, err);
  if (st == JS_OK && r->every_snap > 0 && steps % r->every_snap == 0) {
    const long max_snaps = (long)(sizeof r->progress->snapshot_times / sizeof(double));
    if (r->progress->n_snapshots >= max_snaps)
      return js_error_set(err, JS_ERR_INPUT, "output.snapshot_interval: more than %ld snapshots", max_snaps);
    r->progress->snapshot_times[r->progress->n_snapshots] = js_sim_time(sim);
    st = js_output_snapshot(r->opt->out_dir, sim, r->progress->n_snapshots, r->progress->snapshot_times,
                            r->progress->snapshot_walls, &r->clock, err);
    r->progress->n_snapshots++;
  }
  if (st != JS_OK) return st;
  double t = js_clock_s(), wall_every = r->scene->cfg.output.checkpoint_wall;
  bool stop = r->opt->stop && *r->opt->stop;
  if ((r->every_ckpt > 0 && steps % r->every_ckpt == 0) ||
      (wall_every > 0 && t - r->last_ckpt >= wall_every) || stop)
    st = js_driver_checkpoint(r, err);
  if (st == JS_OK && stop) r->interrupted = true;
  /* a line every 2 s on a terminal, every 10 s into the run's progress.log alone (--quiet) */
  if (t - r->last_progress >= (r->opt->quiet ? 10.0 : 2.0)) {
    /* the rate since the last line: a mean since the start would hide that a dense pile runs
     * several times slower than a dilute one */
    double rate = (double)(sim->step - r->last_progress_step) / (t - r->last_progress);
    char where[160] = "", line[320];
    if (r->note)
      r->note(r, rate, where, sizeof where);
    else
      snprintf(where, sizeof where, "%.0f %% of run.time, ETA %.0f s",
               100.0 * js_sim_time(sim) / r->scene->cfg.run_time,
               (r->scene->cfg.run_time - js_sim_time(sim)) / sim->dt / fmax(rate, 1e-9));
    snprintf(line, sizeof line, "t = %.5g s, step %ld, %.3g steps/s; %s", js_sim_time(sim), sim->step, rate,
             where);
    if (!r->opt->quiet) fprintf(stderr, "jetsim: %s\n", line);
    log_progress(r, t, line);
    r->last_progress = t, r->last_progress_step = sim->step;
  }
  return st;
}

js_status js_driver_finish(js_driver *r, js_output_extra extra, const void *ctx, js_error *err) {
  js_status st = JS_OK;
  if (r->main.n == 0 || r->main.col[1][r->main.n - 1] != (double)r->sim.step) st = sample(r, err);
  if (st == JS_OK) {
    const js_output_contents contents = {
        r->all, r->jet.n > 0 ? 2 : 1, r->progress->n_snapshots, js_clock_s() - r->t0, extra, ctx};
    st = js_output_run(r->opt->out_dir, r->scene, &r->sim, &contents, err);
  }
  if (st == JS_OK) {
    js_checkpoint_remove_all(r->opt->out_dir);
    char line[160];
    snprintf(line, sizeof line, "done at step %ld, t = %.5g s: run.h5 written", r->sim.step,
             js_sim_time(&r->sim));
    log_progress(r, js_clock_s(), line);
  }
  return st;
}

void js_driver_close(js_driver *r) {
  js_sim_free(&r->sim);
  js_series_free(&r->main);
  js_series_free(&r->jet);
  free(r->progress);
  r->progress = NULL;
}

js_status js_run(const js_scene *scene, const js_run_options *opt, js_run_summary *summary, js_error *err) {
  memset(summary, 0, sizeof *summary);
  js_driver r;
  js_status st = js_driver_open(&r, scene, opt, NULL, err);
  const long total = st == JS_OK ? (long)ceil(scene->cfg.run_time / r.sim.dt - 1e-9) : 0;
  while (st == JS_OK && r.sim.step < total && !r.interrupted) st = js_driver_step(&r, err);
  summary->steps = r.sim.step;
  summary->t_end = js_sim_time(&r.sim);
  summary->n_grains = r.sim.p.n;
  summary->wall_s = js_clock_s() - r.t0;
  summary->particle_steps_per_s =
      (double)(r.sim.step - r.start_step) * r.sim.p.n / fmax(summary->wall_s, 1e-9);
  summary->interrupted = r.interrupted;
  if (st == JS_OK && !r.interrupted) st = js_driver_finish(&r, NULL, NULL, err);
  js_driver_close(&r);
  return st;
}
