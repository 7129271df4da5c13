#pragma once
/* Contact laws derived from the materials: Hooke stiffness from E and V, damping from e,
 * tangential stiffness, contact times and the time step.
 * Reference: LIGGGHTS 3.8 normal_model_hooke.h, tangential_model_history.h,
 * cohesion_model_sjkr2.h / sjkr.h, rolling_model_cdt.h, as summarised in doc/physics.md. */

#include <stdbool.h>

#include "config.h"
#include "error.h"

/* One kind of contact (grain-grain or grain-wall). For any R*, m* of that kind:
 *   k_n = kn_coef * R*^(2/5) * m*^(1/5)       (Hooke with characteristic velocity V)
 *   gamma_n = 2 * zeta * sqrt(m* k_n),  zeta = |ln e| / sqrt(ln^2 e + pi^2)
 *   k_t = kt_to_kn * k_n,  gamma_t = gamma_n (tangential damping on) or 0 */
typedef struct {
  double e_star;  /* Pa */
  double kn_coef; /* N/m per (m^(2/5) kg^(1/5)) */
  double zeta;    /* damping ratio */
  double kt_to_kn;
  bool tangential_damping;
  double mu_s, mu_r, k_ced;
} js_contact_law;

/* The law evaluated for one pair (R*, m*). */
typedef struct {
  double r_star, m_star;
  double kn, kt, gamma_n, gamma_t;
  double t_contact;  /* s, pi / sqrt(kn/m* - (gamma_n/2m*)^2) */
  double k_cohesion; /* N/m, the cohesion's negative stiffness (dA/ddelta * k_CED) */
} js_contact_pair;

typedef struct {
  js_contact_law grain_grain, grain_wall; /* the grain-grain and grain-wall laws */
  /* the grain-ball law: grain_wall with the ball's friction (the same stiffness and damping, so
   * pw_mean and pw_min serve it too) */
  js_contact_law grain_ball;
  js_contact_pair pp_mean, pw_mean; /* for grains of the mean diameter */
  js_contact_pair pp_min, pw_min;   /* for the smallest grains (shortest contacts) */
  bool has_walls;
  double t_contact; /* s, shortest among the contact kinds present */
  double dt;        /* s, numerics.dt_fraction * t_contact */
  /* s, numerics.preparation_dt_fraction * t_contact, at most 2/3 of the step at which the stiffest
   * damped mode of a dense pile turns unstable (derive.c) */
  double dt_preparation;
  double t_rayleigh;
  double r_min, r_max, r_mean; /* m */
} js_derived;

/* The longest step (s) at which velocity Verlet keeps the damped linear mode x'' = -omega^2 x -
 * 2 zeta omega u bounded, u the velocity the damping sees (numerics.damping_velocity). */
double js_stable_step(double omega, double zeta, js_damping_velocity damping);

/* Hooke k_n for one pair: (16/15) sqrt(R*) E* [15 m* V^2 / (16 sqrt(R*) E*)]^(1/5). */
double js_hooke_kn(double e_star, double r_star, double m_star, double v_char);

/* E* of two materials: [(1-nu_i^2)/E_i + (1-nu_j^2)/E_j]^-1. */
double js_effective_modulus(double e_i, double nu_i, double e_j, double nu_j);

/* The law's values for a contact of (R*, m*): k_n, k_t, the damping, the contact time
 * (k_cohesion is left 0: js_cohesion_stiffness gives it, for the set-up checks). The kernels
 * call it per contact when the radii differ. */
js_contact_pair js_contact_law_eval(const js_contact_law *law, double r_star, double m_star);

/* The cohesion stiffness k_CED dA/ddelta at small overlap of a contact of R*, for the model
 * (a wall contact: R* = the grain's radius). */
double js_cohesion_stiffness(const js_contact_law *law, double r_star, js_cohesion_model model, bool wall);

/* Derives everything from cfg. Fails (JS_ERR_INPUT) when cohesion would collapse a contact:
 * k_cohesion >= k_n, i.e. k_CED >= k_n / (4 pi R*) for SJKR2 grain-grain. */
js_status js_derive(const js_config *cfg, js_derived *out, js_error *err);

/* The same with every contact softness times softer (k_n, k_t and the cohesion over softness; the
 * same restitution), and the contact times and steps that follow: the settle's softened contacts
 * (settle.stiffness_scale, process.c). softness = 1 gives js_derive's bits. */
js_status js_derive_softened(const js_config *cfg, double softness, js_derived *out, js_error *err);
