/* jetplot: pictures of a jet run, drawn by gnuplot (Debian's gnuplot-nox, pngcairo):
 *   DIR/plots/frame_NNN.png  side view (x, z) of a slab through the axis (|y| < 2 D), each
 *                            grain a disc of its size coloured by speed, the tube walls and
 *                            the surface at release marked, for every snapshot after release
 *                            (jet.snapshot_interval), like Fig. 2(a)
 *   DIR/plots/v_jet.png      V_jet(t) = L/t after release (Fig. 2d), the early V_jet marked
 *   DIR/plots/e_kin.png      E_k(t) after release (Fig. 2c)
 * Usage: jetplot DIR. gnuplot runs as a child process with a script file (no shell). */

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "jetsim.h"

static int fail(const char *fmt, const char *arg) {
  fprintf(stderr, "jetplot: error: ");
  fprintf(stderr, fmt, arg);
  fputc('\n', stderr);
  return 4;
}

/* Reads a 1-D dataset of /group; returns malloc'd values and their count, or NULL. */
static double *read_column(hid_t f, const char *path, long *n) {
  *n = js_h5_rows(f, path);
  if (*n < 0) return NULL;
  double *v = malloc((size_t)(*n + 1) * sizeof(double));
  js_error err;
  if (!v || js_h5_read_doubles(f, path, v, *n, 1, &err) != JS_OK) return free(v), NULL;
  return v;
}

static int run_gnuplot(const char *script) {
  char *argv[] = {"gnuplot", (char *)script, NULL};
  return js_run_program(argv);
}

/* One frame: positions and speeds of a snapshot into a data file and a gnuplot command. */
typedef struct {
  double tube_r;    /* m */
  double z_surface; /* m, the jet tip at release: L's reference */
  double slab;      /* m, grains with |y| below this are drawn */
} frame_geometry;

static int frame(FILE *gp, const char *dir, const char *plots, int k, double t_after,
                 const frame_geometry *geo) {
  char path[4096];
  snprintf(path, sizeof path, "%s/snapshots/snap_%06d.h5", dir, k);
  js_error err;
  hid_t f = js_h5_open(path, &err);
  if (f < 0) return fail("%s: cannot open", path);
  long n = js_h5_rows(f, "position");
  double *x = malloc((size_t)(n + 1) * 3 * sizeof(double)), *v = malloc((size_t)(n + 1) * 3 * sizeof(double));
  double *r = malloc((size_t)(n + 1) * sizeof(double));
  int ok = n > 0 && x && v && r && js_h5_read_doubles(f, "position", x, n, 3, &err) == JS_OK &&
           js_h5_read_doubles(f, "velocity", v, n, 3, &err) == JS_OK &&
           js_h5_read_doubles(f, "radius", r, n, 1, &err) == JS_OK;
  H5Fclose(f);
  if (!ok) return free(x), free(v), free(r), fail("%s: no grains", path);
  char data[8192];
  snprintf(data, sizeof data, "%s/frame_%03d.dat", plots, k);
  FILE *d = fopen(data, "w");
  if (!d) return free(x), free(v), free(r), fail("%s: cannot write", data);
  for (long i = 0; i < n; i++) /* the slab through the axis: x, z, radius in mm, speed */
    if (fabs(x[3 * i + 1]) < geo->slab)
      fprintf(d, "%.6g %.6g %.6g %.6g\n", 1e3 * x[3 * i], 1e3 * x[3 * i + 2], 1e3 * r[i],
              sqrt(v[3 * i] * v[3 * i] + v[3 * i + 1] * v[3 * i + 1] + v[3 * i + 2] * v[3 * i + 2]));
  fclose(d);
  free(x), free(v), free(r);
  double w = 1e3 * geo->tube_r, zs = 1e3 * geo->z_surface;
  fprintf(gp,
          "set output '%s/frame_%03d.png'\nset title 't = %.2f ms after release (slab |y| < %.2g mm)'\n"
          "unset arrow\nset arrow from %g, graph 0 to %g, graph 1 nohead lw 2 lc rgb 'black'\n"
          "set arrow from %g, graph 0 to %g, graph 1 nohead lw 2 lc rgb 'black'\n"
          "set arrow from %g, %g to %g, %g nohead front dt 2 lw 2 lc rgb 'black'\n"
          "unset label\nset label 'L = 0: the surface at release' at %g, %g font ',9' front\n"
          "set xrange [%g:%g]\n"
          "plot '%s' using 1:2:3:4 with circles fs solid 0.9 noborder lc palette notitle\n",
          plots, k, 1e3 * t_after, 1e3 * geo->slab, -w, -w, w, w, -w, zs, w, zs, -0.95 * w, zs + 0.06 * w,
          -1.15 * w, 1.15 * w, data);
  return 0;
}

int main(int argc, char **argv) {
  if (argc != 2 || !strcmp(argv[1], "--help")) {
    fprintf(argc == 2 ? stdout : stderr,
            "usage: jetplot DIR   (DIR of a `jetsim run` with process.enabled)\n"
            "writes DIR/plots/frame_NNN.png, v_jet.png, e_kin.png with gnuplot\n");
    return argc == 2 ? 0 : 2;
  }
  js_h5_quiet();
  const char *dir = argv[1];
  char path[8192], plots[4096], script[8192];
  snprintf(path, sizeof path, "%s/run.h5", dir);
  js_error err = {0};
  hid_t f = js_h5_open(path, &err);
  if (f < 0) return fail("%s: cannot open (a completed run?)", path);
  double release = 0, tube_d = 0, snaps = 0, z_surface = 0, grain_d = 200e-6;
  long n_t, n_v, n_e;
  if (js_h5_get_attr_double(f, "release_time", &release, &err) != JS_OK) {
    H5Fclose(f);
    return fail("%s: not a process run (no release_time)", path);
  }
  hid_t keys = H5Gopen2(f, "keys", H5P_DEFAULT);
  js_h5_get_attr_double(keys, "tube.diameter", &tube_d, &err);
  js_h5_get_attr_double(keys, "grain.diameter", &grain_d, &err);
  H5Gclose(keys);
  js_h5_get_attr_double(f, "z_meniscus", &z_surface, &err);
  double v_early = NAN, t_early = NAN; /* the early V_jet (jet.window) and its time after release */
  if (js_h5_get_attr_double(f, "v_jet_early", &v_early, &err) != JS_OK) v_early = NAN;
  if (js_h5_get_attr_double(f, "t_v_jet_early", &t_early, &err) != JS_OK) t_early = NAN;
  frame_geometry geo = {0.5 * tube_d, z_surface, 2 * grain_d};
  long n_snap = 0;
  js_h5_get_attr_long(f, "n_snapshots", &n_snap, &err);
  (void)snaps;
  double *t = read_column(f, "jet/t", &n_t), *vj = read_column(f, "jet/v_jet", &n_v),
         *ek = read_column(f, "jet/e_kin", &n_e);
  H5Fclose(f);
  if (!t || !vj || !ek || n_t != n_v || n_t != n_e) return fail("%s: no /jet series", path);
  snprintf(plots, sizeof plots, "%s/plots", dir);
  if (mkdir(plots, 0777) != 0 && errno != EEXIST) return fail("%s: cannot create", plots);
  snprintf(path, sizeof path, "%s/jet.dat", plots);
  FILE *d = fopen(path, "w");
  if (!d) return fail("%s: cannot write", path);
  for (long i = 0; i < n_t; i++) fprintf(d, "%.9g %.9g %.9g\n", 1e3 * t[i], vj[i], ek[i]);
  fclose(d);
  free(t), free(vj), free(ek);
  snprintf(script, sizeof script, "%s/plots.gp", plots);
  FILE *gp = fopen(script, "w");
  if (!gp) return fail("%s: cannot write", script);
  fprintf(gp, "set terminal pngcairo size 900,600\nset grid\nset xlabel 't after release (ms)'\n");
  /* the early V_jet, the result the database keeps, marked on its curve */
  char early[256] = "";
  if (isfinite(v_early) && isfinite(t_early))
    snprintf(early, sizeof early,
             ", '+' using (%.9g):(%.9g) every ::0::0 with points pt 7 ps 1.8 lc rgb 'red' "
             "title 'early V_{jet} = %.3g m/s at %.3g ms (jet.window)'",
             1e3 * t_early, v_early, v_early, 1e3 * t_early);
  fprintf(gp,
          "set output '%s/v_jet.png'\nset ylabel 'V_{jet} = L/t (m/s)'\nset key below\n"
          "plot '%s' using 1:2 with lines lw 2 title 'V_{jet}(t) = L/t'%s\n",
          plots, path, early);
  fprintf(gp,
          "set output '%s/e_kin.png'\nset ylabel 'E_k (J)'\n"
          "plot '%s' using 1:3 with lines lw 2 title 'E_k(t)'\n",
          plots, path);
  fprintf(gp,
          "set terminal pngcairo size 500,900\nset size ratio -1\nset xlabel 'x (mm)'\nset ylabel 'z (mm)'\n"
          "set cblabel '|v| (m/s)'\nset palette rgbformulae 22,13,-31\nset cbrange [0:*]\n");
  /* the snapshot files' times: absolute; frames after release only */
  int frames = 0;
  for (long k = 0; k < n_snap; k++) {
    char sp[4096];
    snprintf(sp, sizeof sp, "%s/snapshots/snap_%06ld.h5", dir, k);
    hid_t s = js_h5_open(sp, &err);
    if (s < 0) continue;
    double ts = 0;
    js_h5_get_attr_double(s, "time", &ts, &err);
    H5Fclose(s);
    if (ts + 1e-12 < release) continue;
    if (frame(gp, dir, plots, (int)k, ts - release, &geo) != 0) return fclose(gp), 4;
    frames++;
  }
  fclose(gp);
  int rc = run_gnuplot(script);
  if (rc != 0) return fail("gnuplot failed on %s (is gnuplot-nox installed?)", script);
  printf("jetplot: %s/v_jet.png, %s/e_kin.png and %d frames\n", plots, plots, frames);
  return 0;
}
