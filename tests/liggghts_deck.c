#include "liggghts_deck.h"

void th_liggghts_preamble(FILE *f, const char *data, const js_config *cfg, double dt, double skin) {
  const js_material *m = &cfg->grain.mat;
  fprintf(f,
          "atom_style granular\natom_modify map array\nboundary f f m\nnewton off\n"
          "communicate single vel yes\nunits si\nread_data %s\nneighbor %.17g bin\nneigh_modify delay 0\n"
          "fix m1 all property/global youngsModulus peratomtype %.17g\n"
          "fix m2 all property/global poissonsRatio peratomtype %.17g\n"
          "fix m3 all property/global coefficientRestitution peratomtypepair 1 %.17g\n"
          "fix m4 all property/global coefficientFriction peratomtypepair 1 %.17g\n"
          "fix m5 all property/global coefficientRollingFriction peratomtypepair 1 %.17g\n"
          "fix m6 all property/global characteristicVelocity scalar %.17g\n"
          "pair_style gran " TH_LIGGGHTS_MODEL " " TH_LIGGGHTS_KEYWORDS "\npair_coeff * *\ntimestep %.17g\n",
          data, skin, m->youngs_modulus, m->poisson_ratio, m->restitution, m->friction, m->rolling_friction,
          cfg->grain.char_velocity, dt);
  fprintf(f,
          "fix tube all wall/gran " TH_LIGGGHTS_MODEL
          " primitive type 1 zcylinder %.17g 0 0 " TH_LIGGGHTS_KEYWORDS "\n",
          0.5 * cfg->tube.diameter);
  fprintf(f,
          "fix bottom all wall/gran " TH_LIGGGHTS_MODEL " primitive type 1 zplane %.17g " TH_LIGGGHTS_KEYWORDS
          "\n",
          cfg->tube.bottom_z);
  fprintf(f, "fix g all gravity %.17g vector 0 0 -1\nfix integr all nve/sphere\n", cfg->gravity);
}

void th_liggghts_dump_and_run(FILE *f, const char *dump, long every, long steps) {
  fprintf(f,
          "dump d all custom %ld %s id x y z vx vy vz radius\n"
          "dump_modify d format \"%%d %%.17g %%.17g %%.17g %%.17g %%.17g %%.17g %%.17g\"\nrun %ld\n",
          every, dump, steps);
}
