/* jetsim: the DEM engine's command line. Every error ends as one line on stderr and the
 * exit status of its class (0 ok, 2 bad input, 3 numerical failure, 4 I/O failure). */

#include <getopt.h>
#include <gsl/gsl_errno.h>
#include <omp.h>
#include <signal.h>
#include <math.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "error.h"
#include "h5io.h"
#include "keys.h"
#include "output.h"
#include "process.h"
#include "run.h"
#include "scene.h"
#include "sim.h"
#include "spawn.h"
#include "version.h"

enum { MAX_SETS = 256 };

static const char USAGE[] =
    "usage:\n"
    "  jetsim run SCENE [--set KEY=VALUE]... --out DIR [--threads N] [--quiet] [--eta-from RUN_H5]\n"
    "  jetsim run SCENE [--set KEY=VALUE]... --resume DIR [--threads N] [--quiet] [--eta-from RUN_H5]\n"
    "  jetsim info SCENE [--set KEY=VALUE]...\n"
    "  jetsim keys\n"
    "  jetsim --help | --version\n"
    "\n"
    "commands:\n"
    "  run    simulate SCENE (an INI file) for run.time; write DIR/run.h5 (created as\n"
    "         run.h5.tmp and renamed when complete), snapshots and checkpoints as the\n"
    "         output.* keys say; print a one-line summary. --resume DIR continues from the\n"
    "         newest checkpoint in DIR and ends with the same state as an uninterrupted run.\n"
    "  info   print the derived quantities (k_n, m*, t_c, dt, ...) as `key = value` lines\n"
    "  keys   print every scene key with its alias, unit, default, range and meaning\n"
    "\n"
    "options (before or after SCENE; a value as the next word or joined: --threads=2):\n"
    "  --set KEY=VALUE  override a scene key: section.key, or an alias of a grain key\n"
    "                   (E, nu, rho, mu_s, mu_r, e, k_CED, V, D); may repeat\n"
    "  --out DIR        output directory (created if missing)\n"
    "  --resume DIR     continue the run in DIR from its newest checkpoint\n"
    "  --threads N      OpenMP threads (default 1); results are bit-identical for any N\n"
    "  --quiet          no progress lines on stderr (DIR/progress.log has them every 10 s)\n"
    "  --eta-from RUN_H5  an earlier run's run.h5 (of a similar scene): the progress lines' ETA\n"
    "                   of the stages to come takes their steps from it (jetsweep passes one)\n"
    "\n"
    "SIGINT/SIGTERM: write a checkpoint and exit with 128 + the signal number.\n"
    "exit status: 0 success, 2 bad input, 3 numerical failure (a guard stopped the run),\n"
    "             4 I/O failure, 5 out of memory.\n";

static volatile sig_atomic_t stop_requested; /* the one signal flag: set by on_signal only */
static volatile sig_atomic_t stop_signal;

static void on_signal(int sig) {
  stop_requested = 1;
  stop_signal = sig;
}

static int fail(const js_error *err) {
  fprintf(stderr, "jetsim: error: %s\n", err->msg);
  return err->status ? (int)err->status : 1;
}

static int usage_error(const char *msg, const char *arg) {
  fprintf(stderr, "jetsim: error: %s%s%s (see jetsim --help)\n", msg, arg ? ": " : "", arg ? arg : "");
  return JS_ERR_INPUT;
}

typedef struct {
  const char *scene, *out, *resume, *eta_from;
  const char *sets[MAX_SETS];
  int n_sets, threads, quiet;
} cli_args;

/* Parses the command's arguments (argv[0] is the command word) with getopt_long: options before
 * or after SCENE, a value as the next word or joined (--set=KEY=VALUE, --threads=2); returns 0
 * or an exit status. */
static int parse_args(int argc, char **argv, cli_args *a, int allow_run_opts) {
  memset(a, 0, sizeof *a);
  a->threads = 1;
  enum { OPT_SET = 256, OPT_OUT, OPT_RESUME, OPT_THREADS, OPT_QUIET, OPT_ETA_FROM };
  const struct option run_options[] = {{"set", required_argument, NULL, OPT_SET},
                                       {"out", required_argument, NULL, OPT_OUT},
                                       {"resume", required_argument, NULL, OPT_RESUME},
                                       {"threads", required_argument, NULL, OPT_THREADS},
                                       {"quiet", no_argument, NULL, OPT_QUIET},
                                       {"eta-from", required_argument, NULL, OPT_ETA_FROM},
                                       {NULL, 0, NULL, 0}};
  const struct option info_options[] = {{"set", required_argument, NULL, OPT_SET}, {NULL, 0, NULL, 0}};
  optind = 0; /* GNU: start afresh */
  opterr = 0; /* the messages are ours */
  int c;
  /* "-" first: SCENE comes back as option 1, in its place */
  while ((c = getopt_long(argc, argv, "-:", allow_run_opts ? run_options : info_options, NULL)) != -1) {
    const char *v = optarg;
    char *end;
    long n;
    switch (c) {
    case 1:
      if (a->scene) return usage_error("unexpected argument", v);
      a->scene = v;
      break;
    case OPT_SET:
      if (a->n_sets == MAX_SETS) return usage_error("too many --set options", NULL);
      a->sets[a->n_sets++] = v;
      break;
    case OPT_OUT:
      a->out = v;
      break;
    case OPT_RESUME:
      a->resume = v;
      break;
    case OPT_THREADS:
      n = strtol(v, &end, 10);
      if (end == v || *end || n < 1 || n > 1024) return usage_error("--threads must be 1..1024", v);
      a->threads = (int)n;
      break;
    case OPT_QUIET:
      a->quiet = 1;
      break;
    case OPT_ETA_FROM:
      a->eta_from = v;
      break;
    case ':':
      return usage_error("missing value", argv[optind - 1]);
    default:
      return usage_error("unknown option", argv[optind - 1]);
    }
  }
  if (!a->scene) return usage_error("missing SCENE", NULL);
  return 0;
}

static int cmd_keys(void) {
  size_t n;
  const js_key *keys = js_keys(&n);
  printf("%-28s %-6s %-7s %-20s %-22s %s\n", "key", "alias", "unit", "default", "range", "meaning");
  for (size_t i = 0; i < n; i++) {
    const js_key *k = &keys[i];
    char range[64] = "-";
    if (k->type == JS_KEY_DOUBLE || k->type == JS_KEY_INT || k->type == JS_KEY_LONG ||
        k->type == JS_KEY_MATERIAL)
      snprintf(range, sizeof range, "%s%g, %g%s", k->lo_open ? "(" : "[", k->lo, k->hi,
               k->hi_open ? ")" : "]");
    else if (k->type == JS_KEY_ENUM)
      snprintf(range, sizeof range, "%s", k->choices);
    else if (k->type == JS_KEY_BOOL)
      snprintf(range, sizeof range, "on|off");
    printf("%-28s %-6s %-7s %-20s %-22s %s\n", k->name, k->alias ? k->alias : "-", k->unit,
           k->def[0] ? k->def : "\"\"", range, k->help);
  }
  return 0;
}

static int cmd_info(int argc, char **argv) {
  cli_args a;
  int rc = parse_args(argc, argv, &a, 0);
  if (rc) return rc;
  js_scene scene;
  js_error err = {0};
  if (js_scene_open(&scene, a.scene, a.sets, a.n_sets, &err) != JS_OK) return fail(&err);
  js_sim sim;
  js_status st = js_sim_create(&sim, &scene.cfg, &err);
  if (st == JS_OK) js_output_info(stdout, &sim);
  js_sim_free(&sim);
  js_scene_free(&scene);
  return st == JS_OK ? 0 : fail(&err);
}

/* argv is the whole command line (jetsim run ...): the exec for the wait policy needs it. */
static int cmd_run(int argc, char **argv) {
  cli_args a;
  int rc = parse_args(argc - 1, argv + 1, &a, 1);
  if (rc) return rc;
  if (a.out && a.resume && strcmp(a.out, a.resume) != 0)
    return usage_error("--out and --resume name different directories", NULL);
  const char *dir = a.resume ? a.resume : a.out;
  if (!dir) return usage_error("run needs --out DIR (or --resume DIR)", NULL);
  struct stat resume_dir;
  if (a.resume && (stat(a.resume, &resume_dir) != 0 || !S_ISDIR(resume_dir.st_mode)))
    return usage_error("--resume names no directory of a run", a.resume);
  /* only with more threads than one does the wait policy matter; a 1-thread run is not
   * executed again (under valgrind an exec would leave the tool). See spawn.h. */
  if (a.threads > 1) js_exec_waiting_passively(argv);
  omp_set_num_threads(a.threads);
  js_scene scene;
  js_error err = {0};
  if (js_scene_open(&scene, a.scene, a.sets, a.n_sets, &err) != JS_OK) return fail(&err);
  struct sigaction sa;
  memset(&sa, 0, sizeof sa);
  sa.sa_handler = on_signal;
  sigaction(SIGINT, &sa, NULL);
  sigaction(SIGTERM, &sa, NULL);
  js_run_options opt = {.out_dir = dir,
                        .resume = a.resume != NULL,
                        .quiet = a.quiet,
                        .stop = &stop_requested,
                        .eta_from = a.eta_from};
  js_run_summary sum;
  js_status st =
      scene.cfg.process.enabled ? js_process_run(&scene, &opt, &sum, &err) : js_run(&scene, &opt, &sum, &err);
  bool scene_process_enabled = scene.cfg.process.enabled;
  js_scene_free(&scene);
  if (st != JS_OK) return fail(&err);
  if (sum.interrupted && sum.steps == 0) { /* stopped while settling a shared pile (settle.share_dir) */
    fprintf(stderr, "jetsim: interrupted before the run's first step: no checkpoint, the run starts anew\n");
    return 128 + stop_signal;
  }
  if (sum.interrupted) {
    fprintf(stderr, "jetsim: interrupted at step %ld (t = %.6g s); checkpoint written in %s\n", sum.steps,
            sum.t_end, dir);
    return 128 + stop_signal;
  }
  if (scene_process_enabled && isnan(sum.v_jet_early))
    printf("jetsim: done: %d grains, %ld steps, t = %.6g s, NO JET FORMED (the tip never stood jet.clear "
           "above the surface with jet.min_grains grains within jet.window), %.2f s wall, %.3g "
           "particle-steps/s, %s/run.h5\n",
           sum.n_grains, sum.steps, sum.t_end, sum.wall_s, sum.particle_steps_per_s, dir);
  else if (scene_process_enabled)
    printf("jetsim: done: %d grains, %ld steps, t = %.6g s, early V_jet = %.4g m/s at %.4g ms after release, "
           "%.2f s wall, %.3g particle-steps/s, %s/run.h5\n",
           sum.n_grains, sum.steps, sum.t_end, sum.v_jet_early, 1e3 * sum.t_v_jet_early, sum.wall_s,
           sum.particle_steps_per_s, dir);
  else
    printf("jetsim: done: %d grains, %ld steps, t = %.6g s, %.2f s wall, %.3g particle-steps/s, %s/run.h5\n",
           sum.n_grains, sum.steps, sum.t_end, sum.wall_s, sum.particle_steps_per_s, dir);
  return 0;
}

int main(int argc, char **argv) {
  gsl_set_error_handler_off();
  js_h5_quiet();
  if (argc < 2) {
    fputs(USAGE, stderr);
    return JS_ERR_INPUT;
  }
  const char *cmd = argv[1];
  if (!strcmp(cmd, "--help") || !strcmp(cmd, "-h") || !strcmp(cmd, "help")) {
    fputs(USAGE, stdout);
    return 0;
  }
  if (!strcmp(cmd, "--version")) {
    puts("jetsim " JS_VERSION);
    return 0;
  }
  if (!strcmp(cmd, "keys")) return cmd_keys();
  if (!strcmp(cmd, "info")) return cmd_info(argc - 1, argv + 1);
  if (!strcmp(cmd, "run")) return cmd_run(argc, argv);
  return usage_error("unknown command", cmd);
}
