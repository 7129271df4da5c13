#pragma once
/* Drag of still air on each grain (air.enabled; doc/physics.md, "Air"): a sphere of diameter d
 * moving at v through air of density rho_a and viscosity mu, at the Reynolds number
 * Re = rho_a |v| d / mu, feels (Schiller and Naumann 1933; Clift, Grace and Weber 1978, Table 5.2)
 *   F = -3 pi mu d v (1 + 0.15 Re^0.687)       Re < 1000 (Stokes' law and its correction)
 *   F = -(pi / 8) C_d rho_a d^2 |v| v, C_d = 0.44   Re >= 1000 (Newton's regime)
 * The two meet within 0.4 % at Re = 1000. Buoyancy (rho_a / rho_grain ~ 5e-4) is left out. */

#include "config.h"
#include "particles.h"

/* The drag on one sphere of diameter d at velocity v, into f. */
void js_air_drag(const js_air_config *air, double d, const double v[3], double f[3]);

/* Adds the drag of grains lo .. hi-1, at the velocities the forces see (vp), to their forces. */
void js_air_drag_block(const js_air_config *air, js_particles *p, int lo, int hi);
