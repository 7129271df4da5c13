#include "sched.h"

#include <math.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

/* One progress line; the ETA assumes the runs left take as long as those finished so far. */
static void progress(const sw_run_counts *c, int active, int left, int total, double t0) {
  double elapsed = sw_now() - t0;
  int finished = c->done + c->failed;
  double eta = finished > 0 ? elapsed / finished * (left + active) : NAN;
  char eta_text[32] = "ETA ?";
  if (!isnan(eta)) snprintf(eta_text, sizeof eta_text, "ETA %.0f s", eta);
  fprintf(stderr, "jetsweep: %d/%d done, %d failed, %d running, %.0f s elapsed, %s\n", c->done, total,
          c->failed, active, elapsed, eta_text);
}

js_status sw_sched_run(const sw_sweep *s, sw_backend *b, js_error *err) {
  const sw_run_options *opt = s->opt;
  memset(s->counts, 0, sizeof *s->counts);
  int total = -1, active = 0;
  /* on a terminal a line every 2 s; in a log file every 30 s */
  double t0 = sw_now(), last = 0, every = isatty(2) ? 2.0 : 30.0;
  js_status st = JS_OK;
  bool stop_sent = false;
  for (;;) {
    bool stopping = opt->stop && *opt->stop;
    int started = 0;
    int runnable = 0;
    st = b->ops->watch(b->self, s, &active, err);
    if (st == JS_OK) st = sw_ledger_runnable(s->db, s->study_id, opt->retries, &runnable, err);
    if (total < 0) total = active + runnable; /* this sweep's runs */
    if (st == JS_OK && !stopping) st = b->ops->start(b->self, s, &started, err);
    active += started;
    if (st != JS_OK || opt->detach) break;
    if (stopping && !stop_sent) {
      stop_sent = true;
      if (!b->ops->stop(b->self, s)) break;
    }
    if (started > 0 && (st = sw_ledger_runnable(s->db, s->study_id, opt->retries, &runnable, err)) != JS_OK)
      break;
    if (active == 0 && (stopping || (started == 0 && runnable == 0))) break;
    double now = sw_now();
    if (!opt->quiet && now - last >= every) {
      progress(s->counts, active, runnable, total, t0);
      last = now;
    }
    usleep((useconds_t)(1e6 * b->ops->pause_s(b->self)));
  }
  if (st != JS_OK && active > 0 && !strcmp(b->ops->name, "local")) {
    /* an error ends the sweep: the engines checkpoint and stop before the runner does, so that none
     * goes on writing a run directory that another runner will claim (Slurm jobs run on without it) */
    js_error ignored;
    b->ops->stop(b->self, s);
    for (double until = sw_now() + 120; active > 0 && sw_now() < until;) {
      if (b->ops->watch(b->self, s, &active, &ignored) != JS_OK)
        continue; /* the job is reaped all the same */
      usleep(50000);
    }
  }
  int left = 0;
  js_error ignored;
  if (sw_ledger_runnable(s->db, s->study_id, opt->retries, &left, &ignored) != JS_OK) left = 0;
  if (!opt->quiet && opt->stop && *opt->stop && left > 0)
    fprintf(stderr, "jetsweep: stopped: %d/%d done, %d failed, %d to resume (run the same command again)\n",
            s->counts->done, total, s->counts->failed, left);
  else if (!opt->quiet)
    progress(s->counts, active, left, total, t0);
  b->ops->destroy(b->self);
  return st;
}
