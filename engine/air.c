#include "air.h"

#include <math.h>

void js_air_drag(const js_air_config *air, double d, const double v[3], double f[3]) {
  const double speed = sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
  const double re = air->density * speed * d / air->viscosity, pi = acos(-1.0);
  /* the force over the velocity, a drag coefficient in kg/s */
  const double c = re < 1000.0 ? 3.0 * pi * air->viscosity * d * (1.0 + 0.15 * pow(re, 0.687))
                               : pi / 8.0 * 0.44 * air->density * d * d * speed;
  for (int k = 0; k < 3; k++) f[k] = -c * v[k];
}

void js_air_drag_block(const js_air_config *air, js_particles *p, int lo, int hi) {
  for (int i = lo; i < hi; i++) {
    double f[3];
    js_air_drag(air, 2.0 * p->radius[i], p->vp[i], f);
    p->f[i][0] += f[0], p->f[i][1] += f[1], p->f[i][2] += f[2];
  }
}
