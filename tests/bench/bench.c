/* make bench: particle-steps per second of jetsim (1 and 2 threads) and LAMMPS (lmp,
 * pair gran/hooke/history + fix wall/gran hooke/history, 1 and 2 MPI ranks) on the same
 * dense tube packing, the same laws (Hooke k_n, k_t = 2/7 k_n, gamma from e, mu = 0.5,
 * tangential damping), the same time step and skin; measured in alternating rounds
 * (jetsim, LAMMPS, jetsim, LAMMPS, ...) so that drift of a shared machine cancels in the
 * ratios. Then the cost of each effect in jetsim, on the same packing.
 * Usage: bench SCENE [steps] [rounds] */

#include <malloc.h>
#include <math.h>
#include <stdbool.h>
#include <omp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "scene.h"
#include "sim.h"

static double now_s(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static void die(const char *what, const js_error *err) {
  fprintf(stderr, "bench: %s: %s\n", what, err ? err->msg : "");
  exit(1);
}

/* Writes the packing as jetsim CSV and as a LAMMPS data file (atom_style sphere). */
static void write_packing(const js_sim *sim, const char *csv, const char *data) {
  FILE *c = fopen(csv, "w"), *d = fopen(data, "w");
  if (!c || !d) die("cannot write the packing", NULL);
  const js_particles *p = &sim->p;
  double zmax = 0;
  for (int i = 0; i < p->n; i++) zmax = fmax(zmax, p->x[i][2]);
  double rt = 0.5 * sim->cfg.tube.diameter + 1e-4;
  fprintf(d, "jetsim bench packing\n\n%d atoms\n1 atom types\n\n", p->n);
  fprintf(d, "%.17g %.17g xlo xhi\n%.17g %.17g ylo yhi\n%.17g %.17g zlo zhi\n\nAtoms # sphere\n\n", -rt, rt,
          -rt, rt, sim->cfg.tube.bottom_z - 1e-4, zmax + 2e-3);
  for (int i = 0; i < p->n; i++) {
    fprintf(c, "%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g\n", p->x[i][0], p->x[i][1],
            p->x[i][2], p->v[i][0], p->v[i][1], p->v[i][2], p->w[i][0], p->w[i][1], p->w[i][2], p->radius[i]);
    fprintf(d, "%d 1 %.17g %.17g %.17g %.17g %.17g\n", i + 1, 2 * p->radius[i], sim->cfg.grain.density,
            p->x[i][0], p->x[i][1], p->x[i][2]);
  }
  fprintf(d, "\nVelocities\n\n");
  for (int i = 0; i < p->n; i++)
    fprintf(d, "%d %.17g %.17g %.17g %.17g %.17g %.17g\n", i + 1, p->v[i][0], p->v[i][1], p->v[i][2],
            p->w[i][0], p->w[i][1], p->w[i][2]);
  fclose(c);
  fclose(d);
}

static void write_lammps_input(const js_sim *sim, const char *data, const char *in, long steps) {
  FILE *f = fopen(in, "w");
  if (!f) die("cannot write the LAMMPS input", NULL);
  const js_contact_pair *pp = &sim->d.pp_mean, *pw = &sim->d.pw_mean;
  double mu = sim->d.pp.mu_s;
  /* LAMMPS' damping coefficients are per effective mass: gamma / m* */
  fprintf(f, "atom_style sphere\natom_modify map array\nboundary f f f\nnewton off\ncomm_modify vel "
             "yes\nunits si\n");
  fprintf(f, "read_data %s\n", data);
  fprintf(f, "pair_style gran/hooke/history %.17g %.17g %.17g %.17g %.17g 1\npair_coeff * *\n", pp->kn,
          pp->kt, pp->gamma_n / pp->m_star, pp->gamma_t / pp->m_star, mu);
  fprintf(f, "neighbor %.17g bin\nneigh_modify delay 0 every 1 check yes\n", sim->skin);
  fprintf(f, "fix 1 all nve/sphere\nfix 2 all gravity %.17g vector 0 0 -1\n", sim->cfg.gravity);
  fprintf(f, "fix 3 all wall/gran hooke/history %.17g %.17g %.17g %.17g %.17g 1 zcylinder %.17g\n", pw->kn,
          pw->kt, pw->gamma_n / pw->m_star, pw->gamma_t / pw->m_star, mu, 0.5 * sim->cfg.tube.diameter);
  fprintf(f, "fix 4 all wall/gran hooke/history %.17g %.17g %.17g %.17g %.17g 1 zplane %.17g NULL\n", pw->kn,
          pw->kt, pw->gamma_n / pw->m_star, pw->gamma_t / pw->m_star, mu, sim->cfg.tube.bottom_z);
  fprintf(f, "timestep %.17g\nthermo %ld\nrun %ld\n", sim->dt, steps, steps);
  fclose(f);
}

/* The same packing, laws and step for LIGGGHTS 3.8 (atom_style granular reads the same data
 * file): pair gran model hooke tangential history derives k_n and the damping from E, nu, e
 * and the characteristic velocity exactly as jetsim does (README, Validation). */
static void write_liggghts_input(const js_sim *sim, const char *data, const char *in, long steps) {
  FILE *f = fopen(in, "w");
  if (!f) die("cannot write the LIGGGHTS input", NULL);
  const js_config *c = &sim->cfg;
  fprintf(
      f,
      "atom_style granular\natom_modify map array\nboundary f f f\nnewton off\ncommunicate single vel yes\n"
      "units si\nread_data %s\n",
      data);
  fprintf(f, "neighbor %.17g bin\nneigh_modify delay 0 every 1 check yes\n", sim->skin);
  fprintf(f,
          "fix m1 all property/global youngsModulus peratomtype %.17g\n"
          "fix m2 all property/global poissonsRatio peratomtype %.17g\n"
          "fix m3 all property/global coefficientRestitution peratomtypepair 1 %.17g\n"
          "fix m4 all property/global coefficientFriction peratomtypepair 1 %.17g\n"
          "fix m5 all property/global characteristicVelocity scalar %.17g\n",
          c->grain.mat.youngs_modulus, c->grain.mat.poisson_ratio, c->grain.mat.restitution,
          c->grain.mat.friction, c->grain.char_velocity);
  fprintf(f, "pair_style gran model hooke tangential history\npair_coeff * *\ntimestep %.17g\n", sim->dt);
  fprintf(f, "fix tube all wall/gran model hooke tangential history primitive type 1 zcylinder %.17g 0 0\n",
          0.5 * c->tube.diameter);
  fprintf(f, "fix bottom all wall/gran model hooke tangential history primitive type 1 zplane %.17g\n",
          c->tube.bottom_z);
  fprintf(f, "fix g all gravity %.17g vector 0 0 -1\nfix integr all nve/sphere\nthermo %ld\nrun %ld\n",
          c->gravity, steps, steps);
  fclose(f);
}

/* Runs lmp or liggghts (ranks 1: directly; 2: mpirun) and returns its loop time in seconds, or
 * -1 when it did not run. */
static double run_reference(const char *program, const char *in, int ranks, const char *dir) {
  char log[1024];
  snprintf(log, sizeof log, "%s/%s-%d.out", dir, program, ranks);
  fflush(stdout); /* or the child would write our buffered lines again */
  pid_t pid = fork();
  if (pid == 0) {
    FILE *o = freopen(log, "w", stdout);
    (void)o;
    bool lmp = !strcmp(program, "lmp");
    if (ranks == 1 && lmp)
      execlp("lmp", "lmp", "-in", in, "-log", "none", "-nocite", (char *)NULL);
    else if (ranks == 1)
      execlp(program, program, "-in", in, "-log", "none", (char *)NULL);
    else
      execlp("mpirun", "mpirun", "--allow-run-as-root", "--oversubscribe", "-np", "2", program, "-in", in,
             "-log", "none", (char *)NULL);
    _exit(127);
  }
  int status;
  waitpid(pid, &status, 0);
  FILE *f = fopen(log, "r");
  char line[512];
  double t = -1;
  while (f && fgets(line, sizeof line, f))
    if (sscanf(line, "Loop time of %lf", &t) == 1) break;
  if (f) fclose(f);
  return t;
}

/* Times `steps` steps of the scene loaded from the packing CSV, with the given overrides. */
static double run_jetsim(const char *scene_path, const char *csv, int threads, long steps,
                         const char *const *extra, int n_extra, long *contacts) {
  const char *sets[16] = {"init.mode=file"};
  char file_set[1100];
  snprintf(file_set, sizeof file_set, "init.file=%s", csv);
  sets[1] = file_set;
  int n = 2;
  for (int i = 0; i < n_extra && n < 16; i++) sets[n++] = extra[i];
  js_scene scene;
  js_error err = {0};
  if (js_scene_open(&scene, scene_path, sets, n, &err) != JS_OK) die("scene", &err);
  omp_set_num_threads(threads);
  js_sim sim;
  if (js_sim_create(&sim, &scene.cfg, &err) != JS_OK) die("set-up", &err);
  double t0 = now_s();
  for (long s = 0; s < steps; s++)
    if (js_sim_step(&sim, &err) != JS_OK) die("step", &err);
  double t = now_s() - t0;
  if (contacts) *contacts = sim.stats.n_contacts;
  js_sim_free(&sim);
  js_scene_free(&scene);
  return t;
}

/* Bytes held by malloc now (glibc mallinfo2: small blocks and mmap'd ones), so that memory
 * freed by an earlier measurement and reused does not hide what a set-up takes. */
static double heap_bytes(void) {
  struct mallinfo2 m = mallinfo2();
  return (double)m.uordblks + (double)m.hblkhd;
}

/* Cost per particle-step against the grain count: the scene's lattice (touching, 6 contacts a
 * grain) in a tube widened as sqrt(N) so that the column keeps its height; about 2e7
 * particle-steps per measurement, 1 and 2 threads. Memory: heap bytes per grain taken by the
 * set-up, and the growth over the run (the lists settle after the first rebuilds). */
static void scaling(const char *scene_path, int rounds);

static int cmp_double(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

static double median(double *v, int n) {
  qsort(v, (size_t)n, sizeof *v, cmp_double);
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

int main(int argc, char **argv) {
  if (argc < 2) {
    fprintf(stderr, "usage: bench SCENE [steps] [rounds]\n");
    return 2;
  }
  const char *scene_path = argv[1];
  long steps = argc > 2 ? atol(argv[2]) : 2000;
  int rounds = argc > 3 ? atoi(argv[3]) : 3;
  char dir[] = "/tmp/jetsim-bench-XXXXXX";
  if (!mkdtemp(dir)) die("mkdtemp", NULL);
  char csv[1024], data[1024], in[1024], in_lg[1024];
  snprintf(csv, sizeof csv, "%s/packing.csv", dir);
  snprintf(data, sizeof data, "%s/packing.data", dir);
  snprintf(in, sizeof in, "%s/in.bench", dir);
  snprintf(in_lg, sizeof in_lg, "%s/in.liggghts", dir);

  /* prepare the packing: the scene's lattice falls for run.time */
  js_scene scene;
  js_error err = {0};
  if (js_scene_open(&scene, scene_path, NULL, 0, &err) != JS_OK) die("scene", &err);
  omp_set_num_threads(2);
  js_sim sim;
  if (js_sim_create(&sim, &scene.cfg, &err) != JS_OK) die("set-up", &err);
  double t0 = now_s();
  long prep = (long)ceil(scene.cfg.run_time / sim.dt);
  for (long s = 0; s < prep; s++)
    if (js_sim_step(&sim, &err) != JS_OK) die("preparation", &err);
  double zmax = 0;
  for (int i = 0; i < sim.p.n; i++) zmax = fmax(zmax, sim.p.x[i][2]);
  printf(
      "packing: %d grains, prepared in %ld steps (%.1f s), %ld contacts (%.2f per grain), top at %.2f mm\n",
      sim.p.n, prep, now_s() - t0, sim.stats.n_contacts, 2.0 * sim.stats.n_contacts / sim.p.n, 1e3 * zmax);
  printf("dt = %.4g s (t_c/%.0f), skin = %.3g m, %ld steps per measurement, %d rounds\n", sim.dt,
         sim.d.t_contact / sim.dt, sim.skin, steps, rounds);
  write_packing(&sim, csv, data);
  write_lammps_input(&sim, data, in, steps);
  write_liggghts_input(&sim, data, in_lg, steps);
  int n = sim.p.n;
  js_sim_free(&sim);
  js_scene_free(&scene);

  double j1[16], j2[16], l1[16], l2[16], g1[16];
  for (int r = 0; r < rounds && r < 16; r++) {
    j1[r] = run_jetsim(scene_path, csv, 1, steps, NULL, 0, NULL);
    l1[r] = run_reference("lmp", in, 1, dir);
    g1[r] = run_reference("liggghts", in_lg, 1, dir);
    j2[r] = run_jetsim(scene_path, csv, 2, steps, NULL, 0, NULL);
    l2[r] = run_reference("lmp", in, 2, dir);
    printf("round %d: jetsim 1t %.3f s, lmp 1 rank %.3f s, liggghts 1 rank %.3f s, jetsim 2t %.3f s, lmp 2 "
           "ranks "
           "%.3f s\n",
           r + 1, j1[r], l1[r], g1[r], j2[r], l2[r]);
    fflush(stdout);
  }
  double ps = (double)n * (double)steps;
  double mj1 = median(j1, rounds), mj2 = median(j2, rounds), ml1 = median(l1, rounds),
         ml2 = median(l2, rounds), mg1 = median(g1, rounds);
  printf("\n| code | particle-steps/s | ratio |\n|---|---|---|\n");
  printf("| jetsim, 1 thread | %.3g | %.2f x LAMMPS 1 rank, %.2f x LIGGGHTS 1 rank |\n", ps / mj1, ml1 / mj1,
         mg1 / mj1);
  printf("| jetsim, 2 threads | %.3g | %.2f x jetsim 1 thread, %.2f x LAMMPS 2 ranks |\n", ps / mj2,
         mj1 / mj2, ml2 / mj2);
  printf("| LAMMPS, 1 rank | %.3g | |\n", ml1 > 0 ? ps / ml1 : 0);
  printf("| LAMMPS, 2 ranks (mpirun) | %.3g | |\n", ml2 > 0 ? ps / ml2 : 0);
  printf("| LIGGGHTS 3.8, 1 rank | %.3g | |\n", mg1 > 0 ? ps / mg1 : 0);

  /* cost of each effect, 1 thread, on the same packing */
  static const char *normal_only[] = {"mu_s=0", "mu_r=0", "k_CED=0"};
  static const char *tangential[] = {"mu_s=0.5", "mu_r=0", "k_CED=0"};
  static const char *rolling[] = {"mu_s=0.5", "mu_r=0.01", "k_CED=0"};
  static const char *cohesion[] = {"mu_s=0.5", "mu_r=0.01", "k_CED=50e3"};
  static const char *generic[] = {"mu_s=1e-9", "mu_r=1e-9", "k_CED=1e-9"};
  static const char *no_correction[] = {"mu_s=0.5", "mu_r=0", "k_CED=0", "numerics.impact_correction=off",
                                        "numerics.damping_velocity=half"};
  struct {
    const char *name;
    const char *const *sets;
    int n;
  } rows[] = {{"normal only", normal_only, 3},
              {"+ tangential history", tangential, 3},
              {"+ rolling (CDT)", rolling, 3},
              {"+ cohesion (SJKR2)", cohesion, 3},
              {"all kernels on, coefficients 1e-9", generic, 3},
              {"tangential, LIGGGHTS scheme (no prediction/correction)", no_correction, 5}};
  printf("\n| effects (1 thread) | particle-steps/s | cost vs normal only |\n|---|---|---|\n");
  double base = 0;
  for (size_t k = 0; k < sizeof rows / sizeof rows[0]; k++) {
    double t[16];
    for (int r = 0; r < rounds && r < 16; r++)
      t[r] = run_jetsim(scene_path, csv, 1, steps, rows[k].sets, rows[k].n, NULL);
    double m = median(t, rounds);
    if (k == 0) base = m;
    printf("| %s | %.3g | %.2f |\n", rows[k].name, ps / m, m / base);
    fflush(stdout);
  }
  scaling(scene_path, rounds);
  return 0;
}

static void scaling(const char *scene_path, int rounds) {
  static const int counts[] = {1000, 10000, 75000, 300000};
  printf("\n| grains | ns per particle-step, 1 thread | 2 threads | 2-thread speed-up | bytes per grain | "
         "memory "
         "growth over the run |\n|---|---|---|---|---|---|\n");
  for (int c = 0; c < 4; c++) {
    int n = counts[c];
    char grains[64], diameter[64], length[64];
    double scale = sqrt(n / 10000.0);
    snprintf(grains, sizeof grains, "init.n_grains=%d", n);
    snprintf(diameter, sizeof diameter, "tube.diameter=%.6g", 4e-3 * scale);
    snprintf(length, sizeof length, "tube.length=%.6g", 24e-3);
    const char *sets[] = {grains, diameter, length};
    long steps = (long)fmax(20, 2e7 / n);
    double t[2][16], bytes = 0, growth = 0;
    for (int r = 0; r < rounds && r < 16; r++)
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
        double t0 = now_s();
        for (long s = 0; s < steps; s++)
          if (js_sim_step(&sim, &err) != JS_OK) die("step", &err);
        t[threads - 1][r] = now_s() - t0;
        if (r == 0 && threads == 1) bytes = (settled - before) / n, growth = heap_bytes() - settled;
        js_sim_free(&sim);
        js_scene_free(&scene);
      }
    double m1 = median(t[0], rounds), m2 = median(t[1], rounds), ps = (double)n * (double)steps;
    printf("| %d | %.1f | %.1f | %.2f | %.0f | %.0f B |\n", n, 1e9 * m1 / ps, 1e9 * m2 / ps, m1 / m2, bytes,
           growth);
    fflush(stdout);
  }
}
