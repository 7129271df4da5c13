#include "pile.h"

#include <math.h>
#include <string.h>

js_wall *js_pile_wall(js_sim *sim, const char *name) {
  for (int k = 0; k < sim->walls.n; k++)
    if (!strcmp(sim->walls.w[k].name, name)) return &sim->walls.w[k];
  return NULL;
}

double js_pile_kinetic_per_grain(const js_sim *sim) {
  double e = 0.0;
  for (int i = 0; i < sim->p.n; i++) e += 0.5 * sim->p.mass[i] * js_dot(sim->p.v[i], sim->p.v[i]);
  return e / (sim->p.n > 0 ? sim->p.n : 1);
}

/* Highest grain centre within radius of the axis, or -inf. */
static double top_near_axis(const js_sim *sim, double radius) {
  double top = -HUGE_VAL, r2 = radius * radius;
  for (int i = 0; i < sim->p.n; i++)
    if (sim->p.x[i][0] * sim->p.x[i][0] + sim->p.x[i][1] * sim->p.x[i][1] <= r2)
      top = fmax(top, sim->p.x[i][2]);
  return top;
}

/* m g D of a grain of the mean diameter: the unit of the settle threshold. */
double js_pile_rest_energy_unit(const js_config *cfg) {
  double r = 0.5 * cfg->grain.diameter;
  return cfg->gravity * cfg->grain.diameter * 4.0 / 3.0 * M_PI * r * r * r * cfg->grain.density;
}

/* Mean and largest normal overlap of the grain-grain contacts, in grain diameters (0 without
 * contacts). */
void js_pile_overlaps(const js_sim *sim, double *mean, double *max) {
  const js_particles *p = &sim->p;
  double sum = 0, top = 0;
  long n = 0;
  for (int i = 0; i < p->n; i++)
    for (int k = sim->nb.row_start[i]; k < sim->nb.row_start[i + 1]; k++) {
      int j = sim->nb.partner[k];
      double delta = js_pair_overlap(p, i, j);
      if (delta > 0) sum += delta, top = fmax(top, delta), n++;
    }
  *mean = n ? sum / n / sim->cfg.grain.diameter : 0.0;
  *max = top / sim->cfg.grain.diameter;
}

double js_pile_mean_overlap(const js_sim *sim) {
  double mean, max;
  js_pile_overlaps(sim, &mean, &max);
  return mean;
}

/* The compression the pile stores now: overlaps of the grain-grain contacts in grain
 * diameters, the contacts' elastic energy per grain, the ball's load in pile weights. */
js_compression js_pile_compression(const js_sim *sim, const js_wall *ball, double pile_weight) {
  const js_particles *p = &sim->p;
  js_compression c;
  js_pile_overlaps(sim, &c.overlap_mean, &c.overlap_max);
  c.elastic_per_grain = js_sim_energy(sim).elastic / (p->n > 0 ? p->n : 1);
  c.ball_load = ball && pile_weight > 0 ? ball->force[2] / pile_weight : 0.0;
  return c;
}

/* The free surface on the axis: the top of the highest grain near it. */
double js_pile_surface(const js_sim *sim) {
  const js_config *cfg = &sim->cfg;
  return top_near_axis(sim, cfg->process.axis_radius * 0.5 * cfg->tube.diameter) + 0.5 * cfg->grain.diameter;
}

/* The packing fraction of the pile between 2 D above the tube's bottom and 2 D below the
 * surface on the axis: the grain volume whose centres lie in that slab over the slab's volume
 * (the slab holds many layers, so cutting grains at its faces averages out). NaN for a pile
 * too low to have such a slab. */
double js_pile_packing_fraction(const js_sim *sim) {
  const js_config *cfg = &sim->cfg;
  double D = cfg->grain.diameter, lo = cfg->tube.bottom_z + 2 * D, hi = js_pile_surface(sim) - 2 * D;
  if (!(hi - lo > 2 * D)) return NAN;
  double volume = 0, rt = 0.5 * cfg->tube.diameter;
  for (int i = 0; i < sim->p.n; i++)
    if (sim->p.x[i][2] >= lo && sim->p.x[i][2] < hi) volume += 4.0 / 3.0 * M_PI * pow(sim->p.radius[i], 3);
  return volume / (M_PI * rt * rt * (hi - lo));
}
