#pragma once
/* The grains written for another run or another code to start from:
 *   - as init.file CSV (x,y,z,vx,vy,vz,wx,wy,wz,radius per line, SI), which `init.mode = file`
 *     reads back bit for bit (%.17g);
 *   - as a LAMMPS data file (atom_style sphere; LIGGGHTS' atom_style granular reads the same
 *     columns): "id type diameter density x y z" under Atoms, "id vx vy vz wx wy wz" under
 *     Velocities, all grains of type 1.
 * Both are written as path.tmp and renamed, so that a reader never sees a partial file. Grains
 * appear in storage order; neither format carries contact history. */

#include "config.h"
#include "error.h"
#include "particles.h"
#include "sim.h"

/* comment: the first line, after "# " (no newline in it). */
js_status js_export_csv(const char *path, const js_particles *p, const char *comment, js_error *err);

/* The box [lo, hi] must hold every grain; title: the data file's first line. */
js_status js_export_lammps_data(const char *path, const js_particles *p, double density, const double lo[3],
                                const double hi[3], const char *title, js_error *err);

/* A data file's box for grains in the scene's tube: the tube's cross-section and bottom with a
 * 0.1 mm margin, up to the tube's top or a diameter above the highest grain. */
void js_export_tube_box(const js_particles *p, const js_config *cfg, double lo[3], double hi[3]);

/* DIR/NAME.csv and DIR/NAME.data, the pile as it stands (the ball is not a grain and is in
 * neither file), and DIR/NAME-history.csv, its contacts' tangential springs (history_file.h; the
 * ball's contacts left out): output.release_state at the release (NAME "release", before -V0),
 * output.stage_piles at the end of each stage of the preparation (NAME the stage's). */
js_status js_export_pile_state(const char *dir, const char *name, const js_sim *sim, js_error *err);
