#include "jet_sample.h"

#include "jet.h"
#include "output.h"
#include "pile.h"

/* The process' DBSCAN and axis keys as the tip search takes them (m, grains, m). */
typedef struct {
  double eps;
  int min_pts;
  double axis_radius;
} tip_search;

static tip_search tip_search_of(const js_config *cfg) {
  return (tip_search){cfg->process.dbscan_eps * cfg->grain.diameter, cfg->process.dbscan_min_pts,
                      cfg->process.axis_radius * 0.5 * cfg->tube.diameter};
}

js_status js_jet_sample_reference(const js_sim *sim, double *z_meniscus, js_error *err) {
  const tip_search ts = tip_search_of(&sim->cfg);
  return js_jet_reference(&sim->p, sim->cfg.grain.diameter, ts.eps, ts.min_pts, ts.axis_radius, z_meniscus,
                          err);
}

/* The jet's tip now (jet.c) above z_meniscus. */
static js_status find_tip(const js_sim *sim, double z_meniscus, js_jet_tip *tip, js_error *err) {
  const tip_search ts = tip_search_of(&sim->cfg);
  return js_jet_find_tip(&sim->p, z_meniscus, ts.eps, ts.min_pts, ts.axis_radius, tip, err);
}

js_status js_jet_sample(js_driver *r, js_process_state *ps, js_error *err) {
  js_sim *sim = &r->sim;
  const js_config *cfg = &sim->cfg;
  double D = cfg->grain.diameter;
  js_jet_tip tip;
  js_status st = find_tip(sim, ps->z_meniscus, &tip, err);
  if (st != JS_OK) return st;
  double t = js_sim_time(sim) - ps->release_time, L = tip.tip_z - ps->z_meniscus;
  double v_jet = t > 0 ? L / t : 0.0;
  js_jet_rule rule = {cfg->process.jet_window, cfg->process.jet_clear * D, cfg->process.jet_min_grains};
  js_jet_early_add(&ps->early, &rule, t, L, tip.jet_grains);
  if (ps->early.t_max == t) /* this sample is the early V_jet's: the jet's focus then */
    ps->focus_width = tip.focus.width / D, ps->focus_spread = tip.focus.spread,
    ps->focus_tip_grains = tip.focus.tip_grains;
  double e_kin = js_pile_kinetic_per_grain(sim) * sim->p.n;
  if (e_kin > ps->e_kin_peak) ps->e_kin_peak = e_kin, ps->t_e_kin_peak = t;
  double row[JS_JET_COLS] = {t,
                             tip.tip_z,
                             L,
                             v_jet,
                             e_kin,
                             (double)sim->stats.n_contacts,
                             (double)tip.jet_grains,
                             tip.focus.width,
                             tip.focus.spread,
                             (double)tip.focus.tip_grains};
  return js_series_append(&r->jet, row, err);
}

js_status js_jet_sample_snapshot(js_driver *r, js_error *err) {
  js_run_progress *pr = r->progress;
  if (pr->n_snapshots >= (int)(sizeof pr->snapshot_times / sizeof(double)))
    return js_error_set(err, JS_ERR_INPUT, "jet.snapshot_interval: too many snapshots");
  pr->snapshot_times[pr->n_snapshots] = js_sim_time(&r->sim);
  js_status st = js_output_snapshot(r->opt->out_dir, &r->sim, pr->n_snapshots, pr->snapshot_times,
                                    pr->snapshot_walls, &r->clock, err);
  pr->n_snapshots++;
  return st;
}
