#pragma once
/* The engine library's public face: what jetsweep (runner/) and the tools (engine/tools/)
 * may use of libjetsim.a. Everything else in engine/ is internal to jetsim and may change
 * with it; tests/check-includes.sh fails when runner/ or engine/tools/ include anything of
 * engine/ but this header. It pulls in nothing of the engine's state (sim.h): what the runner
 * needs of a run is its directory and its run.h5. (Tests are inside the engine and may use any
 * header.) */

#include "error.h"        /* js_status and js_error: what every fallible call returns and fills */
#include "h5io.h"         /* reading run.h5 and the snapshots */
#include "hash.h"         /* FNV-1a: the runner's run ids */
#include "ini_lines.h"    /* INI files read whole-line, with file:line errors */
#include "keys.h"         /* the scene key table: study values are checked against it */
#include "result_table.h" /* what run.h5 holds that the results table keeps */
#include "run_dir.h"      /* making a run directory; whether a run in it can be resumed */
#include "scene.h"        /* a scene with a point's overrides, opened to check them (plan, run) */
#include "spawn.h"        /* starting a program: fork and exec with an argv */
#include "version.h"      /* JS_VERSION */
