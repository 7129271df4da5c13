#pragma once
/* The memory a run needs, estimated before anything is allocated, against what the machine can
 * give it: a scene too large for the machine stops at once with exit 5 and the estimate, instead of
 * being killed by the kernel's out-of-memory killer partway through its allocations. */

#include "error.h"

/* Bytes a run of n grains takes, all included: grains, neighbour list with its histories, walls,
 * scratch. About 1 kB a grain, measured from 1,000 to 300,000 grains (doc/benchmarks.md, "Cost
 * against the grain count"); the estimate keeps a margin above it. */
double js_memory_needed(long n_grains);

/* Bytes this process can still allocate: the machine's available memory (MemAvailable of
 * /proc/meminfo, plus free swap), bounded by the address-space and data limits; +inf if unknown. */
double js_memory_available(void);

/* JS_ERR_NOMEM with the estimate and what is available when n grains do not fit. */
js_status js_memory_check(long n_grains, js_error *err);
