#include "dump.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "atomic_file.h"

js_status js_dump_write(const char *path, const js_sim *sim, js_error *err) {
  const js_particles *p = &sim->p;
  int *order = malloc((size_t)(p->n > 0 ? p->n : 1) * sizeof *order); /* storage index by id */
  if (!order) return js_error_set(err, JS_ERR_NOMEM, "out of memory writing %s", path);
  double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
  for (int i = 0; i < p->n; i++) {
    order[p->id[i]] = i;
    for (int d = 0; d < 3; d++) {
      lo[d] = fmin(lo[d], p->x[i][d] - p->radius[i]);
      hi[d] = fmax(hi[d], p->x[i][d] + p->radius[i]);
    }
  }
  if (p->n == 0)
    for (int d = 0; d < 3; d++) lo[d] = 0.0, hi[d] = 1.0; /* a box LAMMPS accepts */
  char tmp[JS_PATH_MAX * 3 + 8];
  FILE *f = js_atomic_open(path, tmp, sizeof tmp, err);
  if (!f) {
    free(order);
    return err->status;
  }
  /* no "ITEM: TIME": the read_dump of the LAMMPS that Debian packages refuses it (the time is in
   * the snapshot's .h5 and in run.xdmf) */
  fprintf(f, "ITEM: TIMESTEP\n%ld\nITEM: NUMBER OF ATOMS\n%d\nITEM: BOX BOUNDS ff ff ff\n", sim->step, p->n);
  for (int d = 0; d < 3; d++) fprintf(f, "%.17g %.17g\n", lo[d], hi[d]);
  fputs("ITEM: ATOMS id type x y z vx vy vz omegax omegay omegaz radius\n", f);
  for (int k = 0; k < p->n; k++) {
    int i = order[k];
    fprintf(f, "%d 1 %.9g %.9g %.9g %.9g %.9g %.9g %.9g %.9g %.9g %.9g\n", k + 1, p->x[i][0], p->x[i][1],
            p->x[i][2], p->v[i][0], p->v[i][1], p->v[i][2], p->w[i][0], p->w[i][1], p->w[i][2], p->radius[i]);
  }
  free(order);
  return js_atomic_commit(f, tmp, path, err);
}
