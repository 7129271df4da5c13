#pragma once
/* The grains as a LAMMPS `dump custom` text frame: what OVITO, which has no XDMF reader, and
 * LAMMPS' own tools read (https://docs.lammps.org/dump.html). */

#include "error.h"
#include "sim.h"

/* Writes path (via path.tmp and a rename) with the timestep, the grains' bounding box
 * and one line per grain in id order: id type x y z vx vy vz omegax omegay omegaz radius (SI
 * units, 9 significant digits; ids from 1 as LAMMPS counts them, type 1). */
js_status js_dump_write(const char *path, const js_sim *sim, js_error *err);
