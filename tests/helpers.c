#define _GNU_SOURCE /* feenableexcept */
#include "helpers.h"

#include <criterion/criterion.h>
#include <fenv.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

#include "h5io.h"
#include "init.h"
#include "scene.h"
#include "keys.h"

void th_fp_traps(void) { feenableexcept(FE_INVALID | FE_DIVBYZERO | FE_OVERFLOW); }

void th_config_bare(js_config *cfg) {
  js_config_defaults(cfg);
  cfg->gravity = 0.0;
  cfg->grain.mat.friction = 0.0;
  cfg->grain.mat.rolling_friction = 0.0;
  cfg->init.mode = JS_INIT_FILE; /* grains come from the test */
  cfg->run_time = 1.0;
}

void th_sim_with(js_sim *sim, const js_config *cfg, int n, const double (*x)[3], const double (*v)[3],
                 const double (*w)[3]) {
  js_error err = {0};
  js_status st = js_sim_create_empty(sim, cfg, n, &err);
  cr_assert_eq(st, JS_OK, "sim set-up: %s", err.msg);
  for (int i = 0; i < n; i++) {
    js_particles_add(&sim->p, x[i], 0.5 * cfg->grain.diameter, cfg->grain.density);
    memcpy(sim->p.v[i], v[i], sizeof(double[3]));
    if (w) memcpy(sim->p.w[i], w[i], sizeof(double[3]));
  }
  st = js_sim_start(sim, &err);
  cr_assert_eq(st, JS_OK, "sim start: %s", err.msg);
}

th_impact th_run_impact(js_sim *sim, th_probe probe, long max_steps) {
  th_impact r = {0};
  double ov, vn, prev_ov;
  probe(sim, &prev_ov, &vn);
  r.v_in = fabs(vn);
  double t_start = -1, t_end = -1, prev_t = js_sim_time(sim);
  js_error err = {0};
  for (long s = 0; s < max_steps; s++) {
    js_status st = js_sim_step(sim, &err);
    cr_assert_eq(st, JS_OK, "step: %s", err.msg);
    double t = js_sim_time(sim);
    probe(sim, &ov, &vn);
    if (t_start < 0 && prev_ov <= 0 && ov > 0) {
      t_start = prev_t + (t - prev_t) * (0 - prev_ov) / (ov - prev_ov);
      r.v_in = r.v_in; /* the approach speed before any force acted */
    } else if (t_start >= 0 && prev_ov > 0 && ov <= 0) {
      t_end = prev_t + (t - prev_t) * prev_ov / (prev_ov - ov);
      r.steps = s + 1;
      /* velocities are constant once apart: take them one step later */
      js_sim_step(sim, &err);
      probe(sim, &ov, &vn);
      r.v_out = fabs(vn);
      r.duration = t_end - t_start;
      return r;
    }
    prev_ov = ov;
    prev_t = t;
  }
  cr_assert_fail("the impact did not end within %ld steps", max_steps);
  return r;
}

int th_spawn(char *const argv[], char *err_out, int len) {
  int pipefd[2];
  cr_assert_eq(pipe(pipefd), 0);
  pid_t pid = fork();
  cr_assert_neq(pid, -1);
  if (pid == 0) {
    dup2(pipefd[1], 1);
    dup2(pipefd[1], 2);
    close(pipefd[0]);
    close(pipefd[1]); /* else every descendant holds the pipe open */
    execv(argv[0], argv);
    _exit(127);
  }
  close(pipefd[1]);
  int used = 0;
  char buf[4096];
  ssize_t k;
  while ((k = read(pipefd[0], buf, sizeof buf)) > 0) {
    if (err_out && used < len - 1) {
      int take = (int)k < len - 1 - used ? (int)k : len - 1 - used;
      memcpy(err_out + used, buf, (size_t)take);
      used += take;
    }
  }
  if (err_out) err_out[used] = '\0';
  close(pipefd[0]);
  int status;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

const char *th_jetsim(void) {
  const char *p = getenv("JETSIM");
  return p ? p : "bin/jetsim";
}

const char *th_bin(const char *name, char *buf, size_t len) {
  snprintf(buf, len, "%s", th_jetsim());
  char *slash = strrchr(buf, '/');
  snprintf(slash ? slash + 1 : buf, len - (size_t)(slash ? slash + 1 - buf : 0), "%s", name);
  return buf;
}

const char *th_write_file(char *buf, int len, const char *name, const char *text) {
  char dir[] = "/tmp/jetsim-test-XXXXXX";
  cr_assert_not_null(mkdtemp(dir));
  snprintf(buf, (size_t)len, "%s/%s", dir, name);
  FILE *f = fopen(buf, "w");
  cr_assert_not_null(f);
  fputs(text, f);
  fclose(f);
  return buf;
}

double th_run_attr(const char *dir, const char *name) {
  char path[1024];
  snprintf(path, sizeof path, "%s/run.h5", dir);
  js_error err = {0};
  hid_t f = js_h5_open(path, &err);
  cr_assert(f >= 0, "%s", err.msg);
  double v = NAN;
  cr_assert_eq(js_h5_get_attr_double(f, name, &v, &err), JS_OK, "%s: %s", path, err.msg);
  H5Fclose(f);
  return v;
}

js_particles th_fill(const char *scene_path, const char *const *sets, int n_sets, js_config *cfg_out) {
  js_scene scene;
  js_error err = {0};
  cr_assert_eq(js_scene_open(&scene, scene_path, sets, n_sets, &err), JS_OK, "%s", err.msg);
  js_particles p;
  cr_assert_eq(js_particles_alloc(&p, scene.cfg.init.n_grains, &err), JS_OK);
  cr_assert_eq(js_init_fill(&scene.cfg, &p, &err), JS_OK, "%s", err.msg);
  *cfg_out = scene.cfg;
  js_scene_free(&scene);
  return p;
}

char *th_read_text(const char *path, char *buf, size_t len) {
  FILE *f = fopen(path, "r");
  cr_assert_not_null(f, "no %s", path);
  buf[fread(buf, 1, len - 1, f)] = '\0';
  fclose(f);
  return buf;
}

int th_seeds(const char *var, long *seeds, int max) {
  const char *list = getenv(var) ? getenv(var) : "1";
  int n = 0;
  for (const char *s = list; *s;) {
    char *end;
    long seed = strtol(s, &end, 10);
    cr_assert(end != s && seed > 0 && n < max && (*end == ',' || *end == '\0'),
              "%s: '%s' is not a list of at most %d seeds", var, list, max);
    seeds[n++] = seed;
    s = *end == ',' ? end + 1 : end;
  }
  return n;
}
