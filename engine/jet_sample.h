#pragma once
/* What the jet stage measures (doc/press-and-jet.md): the reference of L at the release, each
 * sample of the tip (DBSCAN, jet.c) into the run driver's jet series with the early-V_jet rule and
 * the kinetic energy's peak, and the particle snapshots of the jet. */

#include "error.h"
#include "process_state.h"
#include "run.h"

/* z_meniscus: the jet tip at the release (L = 0 from here), by the process's DBSCAN keys. */
js_status js_jet_sample_reference(const js_sim *sim, double *z_meniscus, js_error *err);

/* One sample of the jet now: t after the release, the tip, L, L/t, E_k, contacts, jet grains
 * into r->jet; the early V_jet and the peak of E_k into ps. */
js_status js_jet_sample(js_driver *r, js_process_state *ps, js_error *err);

/* A particle snapshot in the jet stage (the release's own frame too): snapshots/ and run.xdmf. */
js_status js_jet_sample_snapshot(js_driver *r, js_error *err);
