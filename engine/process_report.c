#include "process_report.h"

#include <stdio.h>

#include "jet.h"
#include "output.h"
#include "stage.h"

js_status js_process_write_summary(hid_t f, const void *ctx, js_error *err) {
  const js_process_state *ps = ctx;
  /* the results the database keeps, with the result table's units (engine/result_table.c) */
  const struct {
    const char *name;
    double v;
  } kept[] = {{"v_jet_early", ps->early.v_max},
              {"t_v_jet_early", ps->early.t_max},
              {"jet_formed", js_jet_formed(&ps->early) ? 1.0 : 0.0},
              {"e_kin_peak", ps->e_kin_peak},
              {"t_e_kin_peak", ps->t_e_kin_peak},
              {"press_end_overlap_mean", ps->press_end.overlap_mean},
              {"press_end_overlap_max", ps->press_end.overlap_max},
              {"press_end_elastic_per_grain", ps->press_end.elastic_per_grain},
              {"press_end_ball_load", ps->press_end.ball_load},
              {"release_overlap_mean", ps->release.overlap_mean},
              {"release_overlap_max", ps->release.overlap_max},
              {"release_elastic_per_grain", ps->release.elastic_per_grain},
              {"release_ball_load", ps->release.ball_load},
              {"press_end_reason", ps->press_end_reason},
              {"hold_end_reason", ps->hold_end_reason},
              {"fall_end_reason", ps->fall_end_reason},
              {"settle_packing_fraction", ps->settle_packing},
              {"jet_width", ps->focus_width},
              {"jet_spread", ps->focus_spread},
              {"jet_tip_grains", ps->focus_tip_grains}};
  js_status st = JS_OK;
  for (size_t k = 0; st == JS_OK && k < sizeof kept / sizeof kept[0]; k++)
    st = js_output_result(f, kept[k].name, kept[k].v, err);
  /* and the rest with their units: m g D is the rest criterion's unit, R the grain's radius
   * (stats.max_overlap is delta / R) */
  const struct {
    const char *name;
    double v;
    const char *unit;
  } a[] = {{"t_jet_clear", ps->early.t_clear, "s after release"},
           {"v0", ps->v0, "m/s"},
           {"z_surface", ps->z_surface, "m"},
           {"z_meniscus", ps->z_meniscus, "m"},
           {"pile_weight", ps->pile_weight, "N"},
           {"ball_load_release", ps->ball_load_release, "N"},
           {"overlap_max_run", ps->overlap_max_run, "R (the grain's radius)"},
           {"overlap_max_jet", ps->overlap_max_jet, "R (the grain's radius)"},
           {"release_time", ps->release_time, "s"},
           {"press_full_load_z", ps->full_load_z, "m"},
           {"press_full_contact_z", ps->full_contact_z, "m"},
           {"settle_end_t", ps->settle_end_t, "s"},
           {"settle_end_ke", ps->settle_end_ke, "m g D per grain"},
           {"settle_soft_end_t", ps->settle_soft_end_t, "s"},
           {"press_end_t", ps->press_end_t, "s"},
           {"press_end_z", ps->press_end_z, "m"},
           {"release_ball_z", ps->release_ball_z, "m"},
           {"press_end_load", ps->press_end_load, "N"},
           {"hold_end_t", ps->hold_end_t, "s"},
           {"hold_end_ke", ps->hold_end_ke, "m g D per grain"},
           {"fall_end_ke", ps->fall_end_ke, "m g D per grain"}};
  for (size_t k = 0; st == JS_OK && k < sizeof a / sizeof a[0]; k++)
    st = js_output_attr_with_unit(f, a[k].name, a[k].v, a[k].unit, err);
  /* the reasons as words too */
  if (st == JS_OK)
    st = js_output_result_text(f, "press_end", js_end_reason_word('p', ps->press_end_reason), err);
  if (st == JS_OK)
    st = js_output_result_text(f, "hold_end", js_end_reason_word('h', ps->hold_end_reason), err);
  if (st == JS_OK)
    st = js_output_result_text(f, "fall_end", js_end_reason_word('f', ps->fall_end_reason), err);
  if (st == JS_OK) st = js_output_attr_with_unit(f, "cost_fill_wall_s", ps->fill_wall, "s", err);
  for (int k = JS_STAGE_SETTLE; st == JS_OK && k < JS_STAGE_DONE; k++) {
    const char *stage = js_stage_name((js_stage)k);
    const char *what[3] = {"time", "steps", "wall_s"}, *unit[3] = {"s (simulated)", "steps", "s (wall)"};
    const double v[3] = {ps->stage_time[k], ps->stage_steps[k], ps->stage_wall[k]};
    for (int q = 0; st == JS_OK && q < 3; q++) {
      char name[48];
      snprintf(name, sizeof name, "cost_%s_%s", stage, what[q]);
      st = js_output_attr_with_unit(f, name, v[q], unit[q], err);
    }
  }
  return st;
}

/* One row of the stage table. */
static void cost_row(const char *name, double time, double steps, double wall, double total_wall,
                     bool cached) {
  fprintf(stderr, "jetsim: %-6s %8.3f ms %9.0f %7.1f s %6.1f %%%s\n", name, 1e3 * time, steps, wall,
          total_wall > 0 ? 100.0 * wall / total_wall : 0.0,
          cached ? "  (prepared state from process.cache_dir)" : "");
}

/* The table a user reads at the end of a run: what each stage simulated and cost. */
void js_process_print_costs(const js_sim *sim, const js_process_state *ps, bool cached) {
  double wall = ps->fill_wall, steps = 0, time = 0;
  for (int k = JS_STAGE_SETTLE; k < JS_STAGE_DONE; k++)
    wall += ps->stage_wall[k], steps += ps->stage_steps[k], time += ps->stage_time[k];
  fprintf(
      stderr,
      "jetsim: stage    simulated     steps    wall     share   (dt = %.4g s before the release, %.4g s in "
      "the jet: numerics.preparation_dt_fraction and numerics.dt_fraction of the shortest contact time)\n",
      sim->d.dt_preparation, sim->d.dt);
  cost_row("fill", 0.0, 0.0, ps->fill_wall, wall, cached);
  for (int k = JS_STAGE_SETTLE; k < JS_STAGE_DONE; k++)
    cost_row(js_stage_name((js_stage)k), ps->stage_time[k], ps->stage_steps[k], ps->stage_wall[k], wall,
             cached && k <= JS_STAGE_HOLD);
  fprintf(stderr, "jetsim: total  %8.3f ms %9.0f %7.1f s\n", 1e3 * time, steps, wall);
}
