#include "export.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "atomic_file.h"
#include "history_file.h"
#include "version.h"

js_status js_export_csv(const char *path, const js_particles *p, const char *comment, js_error *err) {
  char tmp[4096];
  FILE *f = js_atomic_open(path, tmp, sizeof tmp, err);
  if (!f) return err->status;
  fprintf(f, "# %s\n# x,y,z,vx,vy,vz,wx,wy,wz,radius (SI)\n", comment);
  for (int i = 0; i < p->n; i++)
    fprintf(f, "%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g\n", p->x[i][0], p->x[i][1],
            p->x[i][2], p->v[i][0], p->v[i][1], p->v[i][2], p->w[i][0], p->w[i][1], p->w[i][2], p->radius[i]);
  return js_atomic_commit(f, tmp, path, err);
}

js_status js_export_lammps_data(const char *path, const js_particles *p, double density, const double lo[3],
                                const double hi[3], const char *title, js_error *err) {
  char tmp[4096];
  FILE *f = js_atomic_open(path, tmp, sizeof tmp, err);
  if (!f) return err->status;
  fprintf(f, "%s\n\n%d atoms\n1 atom types\n\n", title, p->n);
  fprintf(f, "%.17g %.17g xlo xhi\n%.17g %.17g ylo yhi\n%.17g %.17g zlo zhi\n\nAtoms # sphere\n\n", lo[0],
          hi[0], lo[1], hi[1], lo[2], hi[2]);
  for (int i = 0; i < p->n; i++)
    fprintf(f, "%d 1 %.17g %.17g %.17g %.17g %.17g\n", i + 1, 2 * p->radius[i], density, p->x[i][0],
            p->x[i][1], p->x[i][2]);
  fprintf(f, "\nVelocities\n\n");
  for (int i = 0; i < p->n; i++)
    fprintf(f, "%d %.17g %.17g %.17g %.17g %.17g %.17g\n", i + 1, p->v[i][0], p->v[i][1], p->v[i][2],
            p->w[i][0], p->w[i][1], p->w[i][2]);
  return js_atomic_commit(f, tmp, path, err);
}

void js_export_tube_box(const js_particles *p, const js_config *cfg, double lo[3], double hi[3]) {
  double rt = 0.5 * cfg->tube.diameter + 1e-4, top = cfg->tube.bottom_z + cfg->tube.length;
  for (int i = 0; i < p->n; i++) top = fmax(top, p->x[i][2] + cfg->grain.diameter);
  lo[0] = lo[1] = -rt, lo[2] = cfg->tube.bottom_z - 1e-4;
  hi[0] = hi[1] = rt, hi[2] = top;
}

/* The pile as it stands, for another run or another code: DIR/NAME.csv, NAME.data and
 * NAME-history.csv (the ball is not a grain, and its contacts are not the pile's). */
js_status js_export_pile_state(const char *dir, const char *name, const js_sim *sim, js_error *err) {
  const js_config *cfg = &sim->cfg;
  char path[JS_PATH_MAX + 64], what[160];
  snprintf(what, sizeof what, "jetsim %s: the pile at the end of %s, t = %.9g s, %d grains", JS_VERSION, name,
           js_sim_time(sim), sim->p.n);
  if ((size_t)snprintf(path, sizeof path, "%s/%s-history.csv", dir, name) >= sizeof path)
    return js_error_set(err, JS_ERR_INPUT, "%s: output directory path too long", dir);
  snprintf(path, sizeof path, "%s/%s.csv", dir, name);
  js_status st = js_export_csv(path, &sim->p, what, err);
  double lo[3], hi[3];
  js_export_tube_box(&sim->p, cfg, lo, hi);
  snprintf(path, sizeof path, "%s/%s.data", dir, name);
  if (st == JS_OK) st = js_export_lammps_data(path, &sim->p, cfg->grain.density, lo, hi, what, err);
  snprintf(path, sizeof path, "%s/%s-history.csv", dir, name);
  if (st == JS_OK) st = js_history_write(path, &sim->p, &sim->nb, &sim->walls, "ball", what, err);
  return st;
}
