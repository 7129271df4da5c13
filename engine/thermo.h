#pragma once
/* DIR/thermo.log: a run's state every output.log_steps steps in columns, as LAMMPS' thermo
 * output prints it (step, time, stage, kinetic energy, contacts, largest overlap, ball load), so
 * that a run, also one jetsweep started, can be followed or plotted with any column tool. A
 * resumed run appends from its checkpoint's step: the rows between that checkpoint and the
 * stop appear twice, the later ones being the run that went on. */

#include <stdbool.h>

#include "sim.h"

/* Appends the row of the current step (the header first when the file is new). false when the
 * file could not be written (the caller warns once and writes no more rows). */
bool js_thermo_row(const char *dir, const js_sim *sim, const char *stage);
