#include "thermo.h"

#include <math.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

/* The load the ball carries (+z, N), NaN in a scene without a ball. */
static double ball_load(const js_sim *sim) {
  for (int k = 0; k < sim->walls.n; k++)
    if (!strcmp(sim->walls.w[k].name, "ball")) return sim->walls.w[k].force[2];
  return NAN;
}

bool js_thermo_row(const char *dir, const js_sim *sim, const char *stage) {
  char path[4200];
  if ((size_t)snprintf(path, sizeof path, "%s/thermo.log", dir) >= sizeof path) return false;
  const bool fresh = access(path, F_OK) != 0;
  FILE *f = fopen(path, "a");
  if (!f) return false;
  bool ok = true;
  if (fresh)
    ok = fprintf(
             f,
             "# jetsim thermo: max_overlap is the largest contact overlap over the grain radius; ball_load "
             "the ball's load along +z\n"
             "%10s %14s %-7s %14s %9s %12s %12s\n"
             "%10s %14s %-7s %14s %9s %12s %12s\n",
             "step", "t", "stage", "e_kin", "contacts", "max_overlap", "ball_load", "#", "s", "-", "J", "1",
             "R", "N") > 0;
  const js_energy e = js_sim_energy(sim);
  ok = ok && fprintf(f, "%10ld %14.8g %-7s %14.6g %9ld %12.5g %12.5g\n", sim->step, js_sim_time(sim), stage,
                     e.kinetic, (long)sim->stats.n_contacts, sim->stats.max_overlap, ball_load(sim)) > 0;
  if (fclose(f) != 0) ok = false;
  return ok;
}
