#pragma once
/* What a process run reports of itself when it ends: its summary in run.h5 (the results the
 * database keeps, with the result table's units, the rest with theirs, the reasons the stages
 * ended as words, each stage's cost) and the table of what each stage simulated and cost. */

#include <stdbool.h>

#include "h5io.h"
#include "process_state.h"
#include "sim.h"

/* A js_output_extra: the summary of the process state ctx (a const js_process_state *). */
js_status js_process_write_summary(hid_t f, const void *ctx, js_error *err);

/* The table a user reads at the end of a run (stderr); cached: the preparation came from
 * process.cache_dir. */
void js_process_print_costs(const js_sim *sim, const js_process_state *ps, bool cached);
