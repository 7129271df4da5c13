#pragma once
/* What the process measures of the pile and its walls: the ball and tube by name, the kinetic
 * energy per grain and its unit m g D, the overlaps of the grain contacts, the compression the
 * pile stores, the free surface on the axis and the packing fraction. */

#include "process_state.h"
#include "sim.h"

/* The wall called name ("ball", "tube", ...), or NULL. */
js_wall *js_pile_wall(js_sim *sim, const char *name);

/* Kinetic energy (translational) per grain, J. */
double js_pile_kinetic_per_grain(const js_sim *sim);

/* m g D of a grain of the mean diameter: the unit of the rest criterion (settle.ke_per_grain). */
double js_pile_rest_energy_unit(const js_config *cfg);

/* Mean and largest normal overlap of the grain-grain contacts, in grain diameters (0 without
 * contacts). */
void js_pile_overlaps(const js_sim *sim, double *mean, double *max);
double js_pile_mean_overlap(const js_sim *sim);

/* The compression the pile stores now: overlaps of the grain-grain contacts in grain diameters,
 * the contacts' elastic energy per grain, the ball's load in pile weights (pile_weight, N; ball
 * may be NULL). */
js_compression js_pile_compression(const js_sim *sim, const js_wall *ball, double pile_weight);

/* The free surface on the axis: the top of the highest grain within process.axis_radius of it. */
double js_pile_surface(const js_sim *sim);

/* The packing fraction between 2 D above the tube's bottom and 2 D below the surface on the axis;
 * NaN for a pile too low to have such a slab. */
double js_pile_packing_fraction(const js_sim *sim);
