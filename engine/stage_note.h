#pragma once
/* What a process run's progress line says: the stage, how far it is from its end condition, and
 * the wall time left in the stage and in the whole run (at the current rate). */

#include <stddef.h>

#include "process_state.h"
#include "sim.h"
#include "stage_eta.h"

/* Writes the note of the process in state ps into buf; eta keeps what the estimates need between two lines.
 */
void js_stage_note(const js_sim *sim, const js_process_state *ps, js_stage_eta *eta, double steps_per_s,
                   char *buf, size_t len);
