#pragma once
/* What the Slurm backend offers besides running (runner/slurm.c). */

#include "sched.h"

/* Cancels (scancel) the Slurm jobs of the study's running runs; *cancelled counts the jobs.
 * The runs become interrupted at the next watch (sync), once Slurm calls them CANCELLED. */
js_status sw_slurm_cancel(const sw_sweep *s, int *cancelled, js_error *err);
