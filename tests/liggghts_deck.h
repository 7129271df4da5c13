#pragma once
/* The part of a LIGGGHTS 3.8 input deck that every comparison with jetsim shares: the grains
 * from a data file (engine/export.c), the scene's grain laws as LIGGGHTS writes them (Hooke,
 * tangential history with tangential damping and k_t = 0.285714286 k_n, CDT rolling friction),
 * the tube and its bottom as primitive walls, gravity and velocity Verlet. Used by make validate
 * (tests/validate/test_release.c) and make bench (tests/bench/whole_run.c). */

#include <stdio.h>

#include "config.h"

/* LIGGGHTS' ktToKnUser factor (normal_model_hooke.h): jetsim is given the same k_t / k_n. */
#define TH_LIGGGHTS_KT_TO_KN "0.285714286"

/* The models of every granular interaction, and the model keywords: pair_style takes them in
 * this order, fix wall/gran takes the keywords after the wall's own arguments. */
#define TH_LIGGGHTS_MODEL    "model hooke tangential history rolling_friction cdt"
#define TH_LIGGGHTS_KEYWORDS "tangential_damping on ktToKnUser on"

/* Writes the shared part (to the gravity and the integrator) for time step dt and skin. */
void th_liggghts_preamble(FILE *f, const char *data, const js_config *cfg, double dt, double skin);
