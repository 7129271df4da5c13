#include "liggghts_deck.h"

#include <math.h>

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

void th_liggghts_ball_press(FILE *f, const char *stl, double speed) {
  fprintf(f,
          "fix cad all mesh/surface file %s type 1\n"
          "fix ball all wall/gran " TH_LIGGGHTS_MODEL " mesh n_meshes 1 meshes cad " TH_LIGGGHTS_KEYWORDS "\n"
          "fix press all move/mesh mesh cad linear 0 0 %.17g\n",
          stl, -speed);
}

void th_liggghts_dump_springs(FILE *f, const char *pile_dump, const char *pairs_dump) {
  fprintf(f,
          "dump pairs all local 1 %s c_springs[1] c_springs[2] c_springs[4] c_springs[5] c_springs[6]\n"
          "dump_modify pairs format \"%%.17g %%.17g %%.17g %%.17g %%.17g\"\n"
          "dump pile all custom 1 %s id x y z vx vy vz omegax omegay omegaz radius "
          "f_history_tube[1] f_history_tube[2] f_history_tube[3] f_history_bottom[1] f_history_bottom[2] "
          "f_history_bottom[3]\ndump_modify pile sort id format \"%%d %%.17g %%.17g %%.17g %%.17g %%.17g "
          "%%.17g %%.17g %%.17g %%.17g %%.17g %%.17g %%.17g %%.17g %%.17g %%.17g %%.17g\"\n"
          "run 0\nundump pairs\nundump pile\n",
          pairs_dump, pile_dump);
}

void th_liggghts_release_and_jet(FILE *f, const js_config *cfg, double dt, double v0, const char *dump) {
  if (v0 > 0) fprintf(f, "velocity all set NULL NULL %.17g sum yes units box\n", -v0);
  th_liggghts_dump_and_run(f, dump, lround(fmax(1.0, round(cfg->process.jet_interval / dt))),
                           lround(cfg->process.jet_time / dt));
}

/* Where the facets go: f (NULL: nowhere), the corners' radius and the centre's height, and the
 * facets' area and area-weighted distance of their planes from the centre so far. */
typedef struct {
  FILE *f;
  double radius, z0;
  double area, moment;
} stl_out;

/* One facet of the ball, its corners on the unit sphere, scaled and moved to (0, 0, z0). */
static void facet(stl_out *o, const double a[3], const double b[3], const double c[3]) {
  double u[3], v[3], n[3];
  for (int d = 0; d < 3; d++) u[d] = b[d] - a[d], v[d] = c[d] - a[d];
  n[0] = u[1] * v[2] - u[2] * v[1], n[1] = u[2] * v[0] - u[0] * v[2], n[2] = u[0] * v[1] - u[1] * v[0];
  double len = sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
  o->area += 0.5 * len, o->moment += 0.5 * (n[0] * a[0] + n[1] * a[1] + n[2] * a[2]);
  if (!o->f) return;
  fprintf(o->f, " facet normal %.9g %.9g %.9g\n  outer loop\n", n[0] / len, n[1] / len, n[2] / len);
  const double *p[3] = {a, b, c};
  for (int k = 0; k < 3; k++)
    fprintf(o->f, "   vertex %.17g %.17g %.17g\n", o->radius * p[k][0], o->radius * p[k][1],
            o->z0 + o->radius * p[k][2]);
  fprintf(o->f, "  endloop\n endfacet\n");
}

static void midpoint(const double a[3], const double b[3], double m[3]) {
  for (int d = 0; d < 3; d++) m[d] = 0.5 * (a[d] + b[d]);
  double len = sqrt(m[0] * m[0] + m[1] * m[1] + m[2] * m[2]);
  for (int d = 0; d < 3; d++) m[d] /= len;
}

/* Each level splits a triangle into four, the new corners pushed out onto the sphere. */
static void subdivide(stl_out *o, const double a[3], const double b[3], const double c[3], int level) {
  if (level == 0) return facet(o, a, b, c);
  double ab[3], bc[3], ca[3];
  midpoint(a, b, ab), midpoint(b, c, bc), midpoint(c, a, ca);
  subdivide(o, a, ab, ca, level - 1);
  subdivide(o, ab, b, bc, level - 1);
  subdivide(o, ca, bc, c, level - 1);
  subdivide(o, ab, bc, ca, level - 1);
}

static void icosphere(stl_out *o, int level) {
  const double g = 0.5 * (1.0 + sqrt(5.0)), s = 1.0 / sqrt(1.0 + g * g);
  const double v[12][3] = {{-s, g * s, 0}, {s, g * s, 0}, {-s, -g * s, 0}, {s, -g * s, 0},
                           {0, -s, g * s}, {0, s, g * s}, {0, -s, -g * s}, {0, s, -g * s},
                           {g * s, 0, -s}, {g * s, 0, s}, {-g * s, 0, -s}, {-g * s, 0, s}};
  static const int faces[20][3] = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                                   {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                                   {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                                   {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
  for (int k = 0; k < 20; k++) subdivide(o, v[faces[k][0]], v[faces[k][1]], v[faces[k][2]], level);
}

bool th_liggghts_ball_stl(const char *path, double radius, double z0, int level) {
  stl_out unit = {NULL, 1.0, 0.0, 0.0, 0.0};
  icosphere(&unit, level); /* the planes' mean distance for corners on the unit sphere */
  FILE *f = fopen(path, "w");
  if (!f) return false;
  stl_out o = {f, radius * unit.area / unit.moment, z0, 0.0, 0.0};
  fprintf(f, "solid ball\n");
  icosphere(&o, level);
  fprintf(f, "endsolid ball\n");
  return fclose(f) == 0;
}
