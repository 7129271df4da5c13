/* make bench: particle-steps per second of jetsim (1 and 2 threads), LAMMPS (lmp, pair
 * gran/hooke/history + fix wall/gran hooke/history, 1 and 2 MPI ranks) and LIGGGHTS 3.8 (pair
 * gran model hooke tangential history + fix wall/gran, 1 rank) on three configurations:
 *   packing  a dense tube packing settled under its weight (bench-tube.scene)
 *   jet      the half-scale process right after release (bench-jet.scene)
 *   cloud    a dilute cloud falling freely, no walls (bench-cloud.scene)
 * with the same laws (Hooke k_n, k_t = 2/7 k_n, gamma from e, mu = 0.5, tangential damping),
 * the same state, time step and skin; measured in alternating rounds (jetsim, LAMMPS,
 * LIGGGHTS, jetsim, LAMMPS, ...) so that drift of a shared machine cancels in the ratios.
 * Then the cost of each effect in jetsim, and the cost per particle-step against the grain
 * count, and sharing the machine: the jetsim executable and LAMMPS beside a process that keeps
 * one core busy; and the whole run of the quick scene against LIGGGHTS on the same protocol
 * (whole_run.c). Usage: bench SCENE_DIR [steps] [rounds] [packing|jet|cloud|effects|scaling|shared|whole ...]
 * (shared and whole run bin/jetsim, or the executable named by $JETSIM). */

#include <malloc.h>
#include <math.h>
#include <omp.h>
#include <signal.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "export.h"
#include "h5io.h"
#include "process.h"
#include "scene.h"
#include "sim.h"
#include "spawn.h"
#include "timing.h"
#include "whole_run.h"

enum { MAX_ROUNDS = 16, MAX_SETS = 16 };

static void die(const char *what, const js_error *err) {
  fprintf(stderr, "bench: %s: %s\n", what, err ? err->msg : "");
  exit(1);
}

/* A configuration: the scene the timing runs load, with its grains from `csv`, and the
 * files for the reference codes. */
typedef struct {
  const char *name, *what;
  char scene[1024], csv[1100], data[1100], in_lmp[1100], in_lgg[1100];
  bool walls; /* tube cylinder and bottom, else none */
  int n;
  double dt; /* jetsim's time step for this state */
} bench_config;

/* The overrides that load a configuration's grains (and keep its process and ball out). */
static int file_sets(const bench_config *c, char *file_set, size_t len, const char **sets) {
  snprintf(file_set, len, "init.file=%s", c->csv);
  sets[0] = "init.mode=file";
  sets[1] = file_set;
  sets[2] = "process.enabled=off";
  sets[3] = "ball.enabled=off";
  return 4;
}

static void write_csv(const char *path, int n, const double *x, const double *v, const double *w,
                      const double *r) {
  FILE *c = fopen(path, "w");
  if (!c) die("cannot write", NULL);
  for (int i = 0; i < n; i++)
    fprintf(c, "%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g\n", x[3 * i], x[3 * i + 1],
            x[3 * i + 2], v[3 * i], v[3 * i + 1], v[3 * i + 2], w[3 * i], w[3 * i + 1], w[3 * i + 2], r[i]);
  fclose(c);
}

static void write_sim_csv(const js_sim *sim, const char *path) {
  const js_particles *p = &sim->p;
  write_csv(path, p->n, &p->x[0][0], &p->v[0][0], &p->w[0][0], p->radius);
}

/* The state as a LAMMPS data file (atom_style sphere; LIGGGHTS' granular reads it too). */
static void write_data(const js_sim *sim, const bench_config *c) {
  const js_particles *p = &sim->p;
  double lo[3] = {HUGE_VAL, HUGE_VAL, HUGE_VAL}, hi[3] = {-HUGE_VAL, -HUGE_VAL, -HUGE_VAL};
  for (int i = 0; i < p->n; i++)
    for (int k = 0; k < 3; k++) lo[k] = fmin(lo[k], p->x[i][k]), hi[k] = fmax(hi[k], p->x[i][k]);
  for (int k = 0; k < 3; k++) lo[k] -= 1e-3, hi[k] += 2e-3;
  if (c->walls) {
    double rt = 0.5 * sim->cfg.tube.diameter + 1e-4;
    lo[0] = lo[1] = -rt, hi[0] = hi[1] = rt, lo[2] = sim->cfg.tube.bottom_z - 1e-4;
  }
  char title[128];
  snprintf(title, sizeof title, "jetsim bench %s", c->name);
  js_error err = {0};
  if (js_export_lammps_data(c->data, p, sim->cfg.grain.density, lo, hi, title, &err) != JS_OK)
    die("cannot write the data file", &err);
}

/* Shrink-wrapped where grains may leave the data file's box: z (the jet rises), and every
 * side of the cloud. */
static const char *boundary(const bench_config *c) { return c->walls ? "f f m" : "m m m"; }

static void write_lammps_input(const js_sim *sim, const bench_config *c, long steps) {
  FILE *f = fopen(c->in_lmp, "w");
  if (!f) die("cannot write the LAMMPS input", NULL);
  const js_contact_pair *pp = &sim->d.pp_mean, *pw = &sim->d.pw_mean;
  double mu = sim->d.grain_grain.mu_s;
  /* LAMMPS' damping coefficients are per effective mass: gamma / m* */
  fprintf(f, "atom_style sphere\natom_modify map array\nboundary %s\nnewton off\ncomm_modify vel yes\n",
          boundary(c));
  fprintf(f, "units si\nread_data %s\n", c->data);
  fprintf(f, "pair_style gran/hooke/history %.17g %.17g %.17g %.17g %.17g 1\npair_coeff * *\n", pp->kn,
          pp->kt, pp->gamma_n / pp->m_star, pp->gamma_t / pp->m_star, mu);
  fprintf(f, "neighbor %.17g bin\nneigh_modify delay 0 every 1 check yes\n", sim->skin);
  fprintf(f, "fix 1 all nve/sphere\nfix 2 all gravity %.17g vector 0 0 -1\n", sim->cfg.gravity);
  if (c->walls) {
    fprintf(f, "fix 3 all wall/gran hooke/history %.17g %.17g %.17g %.17g %.17g 1 zcylinder %.17g\n", pw->kn,
            pw->kt, pw->gamma_n / pw->m_star, pw->gamma_t / pw->m_star, mu, 0.5 * sim->cfg.tube.diameter);
    fprintf(f, "fix 4 all wall/gran hooke/history %.17g %.17g %.17g %.17g %.17g 1 zplane %.17g NULL\n",
            pw->kn, pw->kt, pw->gamma_n / pw->m_star, pw->gamma_t / pw->m_star, mu, sim->cfg.tube.bottom_z);
  }
  fprintf(f, "timestep %.17g\nthermo %ld\nrun %ld\n", sim->dt, steps, steps);
  fclose(f);
}

/* The same state, laws and step for LIGGGHTS 3.8: pair gran model hooke tangential history
 * derives k_n and the damping from E, nu, e and the characteristic velocity exactly as jetsim
 * does (doc/validation.md). */
static void write_liggghts_input(const js_sim *sim, const bench_config *c, long steps) {
  FILE *f = fopen(c->in_lgg, "w");
  if (!f) die("cannot write the LIGGGHTS input", NULL);
  const js_config *cfg = &sim->cfg;
  fprintf(f,
          "atom_style granular\natom_modify map array\nboundary %s\nnewton off\ncommunicate single vel "
          "yes\nunits si\nread_data %s\n",
          boundary(c), c->data);
  fprintf(f, "neighbor %.17g bin\nneigh_modify delay 0 every 1 check yes\n", sim->skin);
  fprintf(f,
          "fix m1 all property/global youngsModulus peratomtype %.17g\n"
          "fix m2 all property/global poissonsRatio peratomtype %.17g\n"
          "fix m3 all property/global coefficientRestitution peratomtypepair 1 %.17g\n"
          "fix m4 all property/global coefficientFriction peratomtypepair 1 %.17g\n"
          "fix m5 all property/global characteristicVelocity scalar %.17g\n",
          cfg->grain.mat.youngs_modulus, cfg->grain.mat.poisson_ratio, cfg->grain.mat.restitution,
          cfg->grain.mat.friction, cfg->grain.char_velocity);
  fprintf(f, "pair_style gran model hooke tangential history\npair_coeff * *\ntimestep %.17g\n", sim->dt);
  if (c->walls) {
    fprintf(f, "fix tube all wall/gran model hooke tangential history primitive type 1 zcylinder %.17g 0 0\n",
            0.5 * cfg->tube.diameter);
    fprintf(f, "fix bottom all wall/gran model hooke tangential history primitive type 1 zplane %.17g\n",
            cfg->tube.bottom_z);
  }
  fprintf(f, "fix g all gravity %.17g vector 0 0 -1\nfix integr all nve/sphere\nthermo %ld\nrun %ld\n",
          cfg->gravity, steps, steps);
  fclose(f);
}

/* Runs lmp or liggghts (ranks 1: directly; 2: mpirun) and returns its loop time in seconds, or
 * -1 when it did not run. */
static double run_reference(const char *program, const char *in, int ranks, const char *dir) {
  char log[1024];
  snprintf(log, sizeof log, "%s/%s-%d.out", dir, program, ranks);
  const bool lmp = !strcmp(program, "lmp");
  char *const lmp_argv[] = {"lmp", "-in", (char *)in, "-log", "none", "-nocite", NULL};
  char *const one_argv[] = {(char *)program, "-in", (char *)in, "-log", "none", NULL};
  char *const mpi_argv[] = {"mpirun",
                            "--allow-run-as-root",
                            "--oversubscribe",
                            "-np",
                            "2",
                            (char *)program,
                            "-in",
                            (char *)in,
                            "-log",
                            "none",
                            NULL};
  char *const *argv = ranks == 1 ? (lmp ? lmp_argv : one_argv) : mpi_argv;
  bench_timed_child((js_child){.argv = argv, .search_path = true}, log); /* the loop time is its log's */
  FILE *f = fopen(log, "r");
  char line[512];
  double t = -1;
  while (f && fgets(line, sizeof line, f))
    if (sscanf(line, "Loop time of %lf", &t) == 1) break;
  if (f) fclose(f);
  if (t < 0) fprintf(stderr, "bench: %s (%d ranks) did not run: see %s\n", program, ranks, log);
  return t;
}

/* Times `steps` steps of the configuration with extra overrides; the contacts and rebuilds
 * of the run when asked. */
static double run_jetsim(const bench_config *c, int threads, long steps, const char *const *extra,
                         int n_extra, long *contacts, long *rebuilds) {
  const char *sets[MAX_SETS];
  char file_set[1200];
  int n = file_sets(c, file_set, sizeof file_set, sets);
  for (int i = 0; i < n_extra && n < MAX_SETS; i++) sets[n++] = extra[i];
  js_scene scene;
  js_error err = {0};
  if (js_scene_open(&scene, c->scene, sets, n, &err) != JS_OK) die("scene", &err);
  omp_set_num_threads(threads);
  js_sim sim;
  if (js_sim_create(&sim, &scene.cfg, &err) != JS_OK) die("set-up", &err);
  long rebuilds0 = sim.nb.rebuilds;
  double t0 = bench_now_s();
  for (long s = 0; s < steps; s++)
    if (js_sim_step(&sim, &err) != JS_OK) die("step", &err);
  double t = bench_now_s() - t0;
  if (contacts) *contacts = sim.stats.n_contacts;
  if (rebuilds) *rebuilds = sim.nb.rebuilds - rebuilds0;
  js_sim_free(&sim);
  js_scene_free(&scene);
  return t;
}

/* packing: the scene's lattice, left run.time to settle under its weight. */
static void prepare_packing(bench_config *c) {
  js_scene scene;
  js_error err = {0};
  if (js_scene_open(&scene, c->scene, NULL, 0, &err) != JS_OK) die("scene", &err);
  omp_set_num_threads(2);
  js_sim sim;
  if (js_sim_create(&sim, &scene.cfg, &err) != JS_OK) die("set-up", &err);
  long prep = (long)ceil(scene.cfg.run_time / sim.dt);
  for (long s = 0; s < prep; s++)
    if (js_sim_step(&sim, &err) != JS_OK) die("preparation", &err);
  write_sim_csv(&sim, c->csv);
  js_sim_free(&sim);
  js_scene_free(&scene);
}

/* jet: the process (fast preset) up to the release; its /final is the state right after. */
static void prepare_jet(bench_config *c, const char *dir) {
  static const char *sets[] = {"numerics.preset=fast"};
  js_scene scene;
  js_error err = {0};
  if (js_scene_open(&scene, c->scene, sets, 1, &err) != JS_OK) die("scene", &err);
  omp_set_num_threads(2);
  char out[1100], h5[1200];
  snprintf(out, sizeof out, "%s/jet-run", dir);
  snprintf(h5, sizeof h5, "%s/run.h5", out);
  js_run_options opt = {.out_dir = out, .quiet = true};
  js_run_summary sum;
  if (js_process_run(&scene, &opt, &sum, &err) != JS_OK) die("process", &err);
  int n = sum.n_grains;
  double *x = malloc((size_t)n * 10 * sizeof(double)), *v = x + 3 * n, *w = v + 3 * n, *r = w + 3 * n;
  hid_t f = js_h5_open(h5, &err);
  hid_t g = f < 0 ? -1 : H5Gopen2(f, "final", H5P_DEFAULT);
  if (g < 0 || js_h5_read_doubles(g, "position", x, n, 3, &err) != JS_OK ||
      js_h5_read_doubles(g, "velocity", v, n, 3, &err) != JS_OK ||
      js_h5_read_doubles(g, "omega", w, n, 3, &err) != JS_OK ||
      js_h5_read_doubles(g, "radius", r, n, 1, &err) != JS_OK)
    die("reading the state after release", &err);
  H5Gclose(g);
  H5Fclose(f);
  write_csv(c->csv, n, x, v, w, r);
  free(x);
  js_scene_free(&scene);
}

/* cloud: the scene's lattice with its random velocities, as created; the box only bounds the
 * lattice (its walls are off in the timing runs). */
static void prepare_cloud(bench_config *c) {
  static const char *sets[] = {"box.enabled=on"};
  js_scene scene;
  js_error err = {0};
  if (js_scene_open(&scene, c->scene, sets, 1, &err) != JS_OK) die("scene", &err);
  js_sim sim;
  if (js_sim_create(&sim, &scene.cfg, &err) != JS_OK) die("set-up", &err);
  write_sim_csv(&sim, c->csv);
  js_sim_free(&sim);
  js_scene_free(&scene);
}

/* Prepares the state, then writes the reference codes' files from the sim the timing runs
 * create, so that all codes start from the same grains, step and coefficients. */
static void prepare(bench_config *c, const char *dir, long steps) {
  snprintf(c->csv, sizeof c->csv, "%s/%s.csv", dir, c->name);
  snprintf(c->data, sizeof c->data, "%s/%s.data", dir, c->name);
  snprintf(c->in_lmp, sizeof c->in_lmp, "%s/%s.lammps", dir, c->name);
  snprintf(c->in_lgg, sizeof c->in_lgg, "%s/%s.liggghts", dir, c->name);
  double t0 = bench_now_s();
  if (!strcmp(c->name, "packing"))
    prepare_packing(c);
  else if (!strcmp(c->name, "jet"))
    prepare_jet(c, dir);
  else
    prepare_cloud(c);
  double t_prep = bench_now_s() - t0;
  const char *sets[MAX_SETS];
  char file_set[1200];
  int n = file_sets(c, file_set, sizeof file_set, sets);
  js_scene scene;
  js_error err = {0};
  if (js_scene_open(&scene, c->scene, sets, n, &err) != JS_OK) die("scene", &err);
  js_sim sim;
  if (js_sim_create(&sim, &scene.cfg, &err) != JS_OK) die("set-up", &err);
  c->n = sim.p.n;
  c->dt = sim.dt;
  write_data(&sim, c);
  write_lammps_input(&sim, c, steps);
  write_liggghts_input(&sim, c, steps);
  printf("\n%s: %s\n  %d grains, prepared in %.1f s, %ld contacts (%.2f per grain), %d list pairs; dt = %.4g "
         "s (t_c/%.0f), skin %.3g m\n",
         c->name, c->what, c->n, t_prep, sim.stats.n_contacts, 2.0 * sim.stats.n_contacts / sim.p.n,
         sim.nb.n_pairs, sim.dt, sim.d.t_contact / sim.dt, sim.skin);
  js_sim_free(&sim);
  js_scene_free(&scene);
}

/* jetsim 1t, LAMMPS 1, LIGGGHTS 1, jetsim 2t, LAMMPS 2, round after round; medians. */
static void compare(const bench_config *c, const char *dir, long steps, int rounds) {
  double j1[MAX_ROUNDS], j2[MAX_ROUNDS], l1[MAX_ROUNDS], l2[MAX_ROUNDS], g1[MAX_ROUNDS];
  long contacts = 0, rebuilds = 0;
  for (int r = 0; r < rounds; r++) {
    j1[r] = run_jetsim(c, 1, steps, NULL, 0, &contacts, &rebuilds);
    l1[r] = run_reference("lmp", c->in_lmp, 1, dir);
    g1[r] = run_reference("liggghts", c->in_lgg, 1, dir);
    j2[r] = run_jetsim(c, 2, steps, NULL, 0, NULL, NULL);
    l2[r] = run_reference("lmp", c->in_lmp, 2, dir);
    printf("  round %d: jetsim 1t %.3f s, lmp 1 rank %.3f s, liggghts 1 rank %.3f s, jetsim 2t %.3f s, lmp 2 "
           "ranks %.3f s\n",
           r + 1, j1[r], l1[r], g1[r], j2[r], l2[r]);
    fflush(stdout);
  }
  double ps = (double)c->n * (double)steps;
  double mj1 = bench_median(j1, rounds), mj2 = bench_median(j2, rounds), ml1 = bench_median(l1, rounds),
         ml2 = bench_median(l2, rounds), mg1 = bench_median(g1, rounds);
  printf("  jetsim at the end: %ld contacts, %ld list rebuilds in %ld steps\n", contacts, rebuilds, steps);
  printf("\n| %s | particle-steps/s | ratio |\n|---|---|---|\n", c->name);
  printf("| jetsim, 1 thread | %.3g | %.2f x LAMMPS 1 rank, %.2f x LIGGGHTS 1 rank |\n", ps / mj1, ml1 / mj1,
         mg1 / mj1);
  printf("| jetsim, 2 threads | %.3g | %.2f x jetsim 1 thread, %.2f x LAMMPS 2 ranks |\n", ps / mj2,
         mj1 / mj2, ml2 / mj2);
  printf("| LAMMPS, 1 rank | %.3g | |\n", ml1 > 0 ? ps / ml1 : 0);
  printf("| LAMMPS, 2 ranks (mpirun) | %.3g | |\n", ml2 > 0 ? ps / ml2 : 0);
  printf("| LIGGGHTS 3.8, 1 rank | %.3g | |\n", mg1 > 0 ? ps / mg1 : 0);
  fflush(stdout);
}

/* The cost of each effect, 1 thread: the grain-grain laws on the packing, and walls on the
 * cloud (none, or a tube and bottom around it that no grain reaches). */
static void effects(const bench_config *packing, const bench_config *cloud, long steps, int rounds) {
  static const char *normal_only[] = {"mu_s=0", "mu_r=0", "k_CED=0"};
  static const char *tangential[] = {"mu_s=0.5", "mu_r=0", "k_CED=0"};
  static const char *air[] = {"mu_s=0.5", "mu_r=0", "k_CED=0", "air.enabled=on"};
  static const char *rolling[] = {"mu_s=0.5", "mu_r=0.01", "k_CED=0"};
  static const char *rolling_one_at_a_time[] = {"mu_s=0.5", "mu_r=0.01", "k_CED=0", "numerics.batch=off"};
  static const char *cohesion[] = {"mu_s=0.5", "mu_r=0.01", "k_CED=50e3"};
  static const char *generic[] = {"mu_s=1e-9", "mu_r=1e-9", "k_CED=1e-9"};
  static const char *no_correction[] = {"mu_s=0.5", "mu_r=0", "k_CED=0", "numerics.impact_correction=off",
                                        "numerics.damping_velocity=half"};
  static const char *no_walls[] = {"tube.enabled=off"};
  static const char *far_walls[] = {"tube.enabled=on", "tube.diameter=40e-3", "tube.bottom_z=-10e-3"};
  struct {
    const bench_config *c;
    const char *name;
    const char *const *sets;
    int n;
  } rows[] = {{packing, "packing: normal only", normal_only, 3},
              {packing, "packing: + tangential history", tangential, 3},
              {packing, "packing: + tangential history, + air drag (air.enabled)", air, 4},
              {packing, "packing: + rolling (CDT)", rolling, 3},
              {packing, "packing: + rolling, contacts one at a time (numerics.batch = off)",
               rolling_one_at_a_time, 4},
              {packing, "packing: + cohesion (SJKR2)", cohesion, 3},
              {packing, "packing: all kernels on, coefficients 1e-9", generic, 3},
              {packing, "packing: tangential, LIGGGHTS scheme (no prediction/correction)", no_correction, 5},
              {cloud, "cloud: no walls", no_walls, 1},
              {cloud, "cloud: + tube and bottom walls, out of reach", far_walls, 3}};
  enum { N_ROWS = sizeof rows / sizeof rows[0] };
  double t[N_ROWS][MAX_ROUNDS];
  for (int r = 0; r < rounds; r++) /* every row once per round: drift cancels in the ratios */
    for (size_t k = 0; k < N_ROWS; k++)
      t[k][r] = run_jetsim(rows[k].c, 1, steps, rows[k].sets, rows[k].n, NULL, NULL);
  printf("\n| effects (1 thread) | particle-steps/s | cost vs the first row of its configuration |\n"
         "|---|---|---|\n");
  double base = 0;
  for (size_t k = 0; k < N_ROWS; k++) {
    double m = bench_median(t[k], rounds);
    if (k == 0 || rows[k].c != rows[k - 1].c) base = m;
    printf("| %s | %.3g | %.2f |\n", rows[k].name, (double)rows[k].c->n * (double)steps / m, m / base);
    fflush(stdout);
  }
}

/* A process that keeps one core busy, as another user's single-threaded job would. */
static pid_t start_competitor(void) {
  fflush(stdout);
  pid_t pid = fork();
  if (pid == 0) {
    volatile unsigned long spin = 0;
    for (;;) spin++;
  }
  if (pid < 0) die("fork", NULL);
  return pid;
}

static void stop_competitor(pid_t pid) {
  kill(pid, SIGKILL);
  waitpid(pid, NULL, 0);
}

/* Wall seconds of the jetsim executable running `steps` steps of the configuration as a whole
 * process (reading the grains, building the lists, writing run.h5: what a user waits for),
 * with `threads` threads and OMP_WAIT_POLICY = policy (NULL: jetsim's own choice). */
static double run_jetsim_process(const char *jetsim, const bench_config *c, int threads, const char *policy,
                                 long steps, const char *dir) {
  char file_set[1200], time_set[64], threads_arg[16], out[1100];
  const char *sets[MAX_SETS];
  int n = file_sets(c, file_set, sizeof file_set, sets);
  snprintf(time_set, sizeof time_set, "run.time=%.17g", (double)steps * c->dt);
  snprintf(threads_arg, sizeof threads_arg, "%d", threads);
  snprintf(out, sizeof out, "%s/shared-run", dir);
  const char *argv[2 * MAX_SETS + 12];
  int a = 0;
  argv[a++] = jetsim, argv[a++] = "run", argv[a++] = c->scene;
  for (int k = 0; k < n; k++) argv[a++] = "--set", argv[a++] = sets[k];
  argv[a++] = "--set", argv[a++] = time_set, argv[a++] = "--threads", argv[a++] = threads_arg;
  argv[a++] = "--quiet", argv[a++] = "--out", argv[a++] = out, argv[a] = NULL;
  char policy_env[64];
  snprintf(policy_env, sizeof policy_env, "OMP_WAIT_POLICY=%s", policy ? policy : "");
  char *const env[] = {policy_env, NULL};
  /* without a policy the child inherits this bench's (passive: see main), as jetsim sets it */
  char log[1200];
  snprintf(log, sizeof log, "%s/shared-run.out", dir);
  double t = bench_timed_child((js_child){.argv = (char *const *)argv, .env = policy ? env : NULL}, log);
  if (t < 0) fprintf(stderr, "bench: %s did not run: see %s\n", jetsim, log);
  return t;
}

/* Sharing the machine: 1 and 2 threads of jetsim (waiting passively, its default, and
 * spinning, libgomp's default) and 1 and 2 ranks of LAMMPS, on the packing, with the machine
 * otherwise idle and with one core kept busy by another process. Whole-process wall times. */
static void shared(const bench_config *c, const char *dir, long steps, int rounds) {
  const char *jetsim = getenv("JETSIM") ? getenv("JETSIM") : "bin/jetsim";
  if (access(jetsim, X_OK) != 0) {
    fprintf(stderr, "bench: shared: no executable %s (make all, or set JETSIM)\n", jetsim);
    return;
  }
  enum { J1, J2, J2_SPIN, L1, L2, N_ROWS };
  static const char *names[N_ROWS] = {"jetsim, 1 thread", "jetsim, 2 threads (waiting passively: default)",
                                      "jetsim, 2 threads, spinning (OMP_WAIT_POLICY=active)",
                                      "LAMMPS, 1 rank", "LAMMPS, 2 ranks"};
  double t[2][N_ROWS][MAX_ROUNDS];
  for (int r = 0; r < rounds; r++)
    for (int busy = 0; busy < 2; busy++) {
      pid_t comp = busy ? start_competitor() : -1;
      t[busy][J1][r] = run_jetsim_process(jetsim, c, 1, NULL, steps, dir);
      t[busy][J2][r] = run_jetsim_process(jetsim, c, 2, NULL, steps, dir);
      t[busy][J2_SPIN][r] = run_jetsim_process(jetsim, c, 2, "active", steps, dir);
      t[busy][L1][r] = run_reference("lmp", c->in_lmp, 1, dir);
      t[busy][L2][r] = run_reference("lmp", c->in_lmp, 2, dir);
      if (busy) stop_competitor(comp);
      printf("  round %d, %s: jetsim 1t %.2f s, 2t %.2f s, 2t spinning %.2f s; lmp 1 rank %.2f s (loop), 2 "
             "ranks %.2f s\n",
             r + 1, busy ? "one core busy" : "idle", t[busy][J1][r], t[busy][J2][r], t[busy][J2_SPIN][r],
             t[busy][L1][r], t[busy][L2][r]);
      fflush(stdout);
    }
  printf(
      "\n| sharing the machine (%s, %ld steps) | idle: s | speed vs 1 thread/rank | one core busy: s | speed "
      "vs 1 thread/rank |\n|---|---|---|---|---|\n",
      c->name, steps);
  double m[2][N_ROWS];
  for (int busy = 0; busy < 2; busy++)
    for (int k = 0; k < N_ROWS; k++) m[busy][k] = bench_median(t[busy][k], rounds);
  for (int k = 0; k < N_ROWS; k++) {
    const int base = k < L1 ? J1 : L1;
    printf("| %s | %.2f | %.2f | %.2f | %.2f |\n", names[k], m[0][k], m[0][base] / m[0][k], m[1][k],
           m[1][base] / m[1][k]);
  }
  printf("(jetsim: whole process; LAMMPS: its loop time)\n");
  fflush(stdout);
}

/* Bytes held by malloc now (glibc mallinfo2: small blocks and mmap'd ones), so that memory
 * freed by an earlier measurement and reused does not hide what a set-up takes. */
static double heap_bytes(void) {
  struct mallinfo2 m = mallinfo2();
  return (double)m.uordblks + (double)m.hblkhd;
}

/* Cost per particle-step against the grain count: the packing scene's lattice (touching, 6
 * contacts a grain) in a tube widened as sqrt(N) so that the column keeps its height; about
 * 2e7 particle-steps per measurement, 1 and 2 threads. Memory: heap bytes per grain taken by
 * the set-up, and the growth over the run (the lists settle after the first rebuilds). */
static void scaling(const char *scene_path, int rounds) {
  static const int counts[] = {1000, 10000, 75000, 300000};
  printf("\n| grains | ns per particle-step, 1 thread | 2 threads | 2-thread speed-up | bytes per grain | "
         "memory growth over the run |\n|---|---|---|---|---|---|\n");
  for (int c = 0; c < 4; c++) {
    int n = counts[c];
    char grains[64], diameter[64], length[64];
    double scale = sqrt(n / 10000.0);
    snprintf(grains, sizeof grains, "init.n_grains=%d", n);
    snprintf(diameter, sizeof diameter, "tube.diameter=%.6g", 4e-3 * scale);
    snprintf(length, sizeof length, "tube.length=%.6g", 24e-3);
    const char *sets[] = {grains, diameter, length};
    long steps = (long)fmax(20, 2e7 / n);
    double t[2][MAX_ROUNDS], bytes = 0, growth = 0;
    for (int r = 0; r < rounds; r++)
      for (int threads = 1; threads <= 2; threads++) {
        js_scene scene;
        js_error err = {0};
        if (js_scene_open(&scene, scene_path, sets, 3, &err) != JS_OK) die("scene", &err);
        omp_set_num_threads(threads);
        double before = heap_bytes();
        js_sim sim;
        if (js_sim_create(&sim, &scene.cfg, &err) != JS_OK) die("set-up", &err);
        for (long s = 0; s < steps / 10; s++) /* the first rebuilds settle the lists' sizes */
          if (js_sim_step(&sim, &err) != JS_OK) die("step", &err);
        double settled = heap_bytes();
        double t0 = bench_now_s();
        for (long s = 0; s < steps; s++)
          if (js_sim_step(&sim, &err) != JS_OK) die("step", &err);
        t[threads - 1][r] = bench_now_s() - t0;
        if (r == 0 && threads == 1) bytes = (settled - before) / n, growth = heap_bytes() - settled;
        js_sim_free(&sim);
        js_scene_free(&scene);
      }
    double m1 = bench_median(t[0], rounds), m2 = bench_median(t[1], rounds), ps = (double)n * (double)steps;
    printf("| %d | %.1f | %.1f | %.2f | %.0f | %.0f B |\n", n, 1e9 * m1 / ps, 1e9 * m2 / ps, m1 / m2, bytes,
           growth);
    fflush(stdout);
  }
}

static bool wanted(int argc, char **argv, const char *section) {
  if (argc <= 4) return true;
  for (int a = 4; a < argc; a++)
    if (!strcmp(argv[a], section)) return true;
  return false;
}

int main(int argc, char **argv) {
  js_exec_waiting_passively(argv); /* as jetsim does: the 2-thread rows measure what it does */
  if (argc < 2) {
    fprintf(stderr,
            "usage: bench SCENE_DIR [steps] [rounds] [packing|jet|cloud|effects|scaling|shared|whole ...]\n");
    return 2;
  }
  long steps = argc > 2 ? atol(argv[2]) : 2000;
  int rounds = argc > 3 ? atoi(argv[3]) : 3;
  if (steps < 1 || rounds < 1 || rounds > MAX_ROUNDS) {
    fprintf(stderr, "bench: steps must be >= 1 and rounds 1..%d\n", MAX_ROUNDS);
    return 2;
  }
  static const char *sections[] = {"packing", "jet", "cloud", "effects", "scaling", "shared", "whole"};
  for (int a = 4; a < argc; a++) {
    bool known = false;
    for (int s = 0; s < 7; s++) known = known || !strcmp(argv[a], sections[s]);
    if (!known) {
      fprintf(stderr, "bench: unknown section '%s' (packing, jet, cloud, effects, scaling, shared, whole)\n",
              argv[a]);
      return 2;
    }
  }
  char dir[] = "/tmp/jetsim-bench-XXXXXX";
  if (!mkdtemp(dir)) die("mkdtemp", NULL);
  bench_config configs[3] = {
      {.name = "packing", .what = "a dense tube packing settled under its weight", .walls = true},
      {.name = "jet", .what = "the half-scale process right after release", .walls = true},
      {.name = "cloud", .what = "a dilute cloud falling freely, no walls", .walls = false}};
  static const char *files[] = {"bench-tube.scene", "bench-jet.scene", "bench-cloud.scene"};
  for (int k = 0; k < 3; k++) snprintf(configs[k].scene, sizeof configs[k].scene, "%s/%s", argv[1], files[k]);
  printf("%ld steps per measurement, %d rounds; files in %s\n", steps, rounds, dir);
  bool prepared[3] = {false, false, false};
  for (int k = 0; k < 3; k++)
    if (wanted(argc, argv, configs[k].name) || (k != 1 && wanted(argc, argv, "effects")) ||
        (k == 0 && wanted(argc, argv, "shared"))) {
      prepare(&configs[k], dir, steps);
      prepared[k] = true;
      if (wanted(argc, argv, configs[k].name)) compare(&configs[k], dir, steps, rounds);
    }
  if (wanted(argc, argv, "effects") && prepared[0] && prepared[2])
    effects(&configs[0], &configs[2], steps, rounds);
  if (wanted(argc, argv, "scaling")) scaling(configs[0].scene, rounds);
  if (wanted(argc, argv, "shared") && prepared[0]) shared(&configs[0], dir, steps, rounds);
  if (wanted(argc, argv, "whole")) {
    char quick[1100]; /* BENCH_WHOLE_SCENE picks another process scene (half.scene: ~30 min a round) */
    snprintf(quick, sizeof quick, "%s/quick.scene", argv[1]);
    bench_whole_run(getenv("BENCH_WHOLE_SCENE") ? getenv("BENCH_WHOLE_SCENE") : quick, dir, rounds);
  }
  return 0;
}
