#pragma once
/* The engine library's public face: what jetsweep (runner/) and the tools (engine/tools/)
 * may use of libjetsim.a. Everything else in engine/ is internal to jetsim and may change
 * with it; tests/check-includes.sh fails when runner/ or engine/tools/ include anything of
 * engine/ but this header. (Tests are inside the engine and may use any header.) */

#include "checkpoint.h"   /* js_checkpoint_newest: whether a run directory can be resumed */
#include "error.h"        /* js_status and js_error: what every fallible call returns and fills */
#include "h5io.h"         /* reading run.h5 and the snapshots */
#include "hash.h"         /* FNV-1a: the runner's run ids */
#include "ini_lines.h"    /* INI files read whole-line, with file:line errors */
#include "keys.h"         /* the scene key table: study values are checked against it */
#include "output.h"       /* js_make_dirs */
#include "result_table.h" /* what run.h5 holds that the results table keeps */
#include "spawn.h"        /* starting a program: fork and exec with an argv */
#include "version.h"      /* JS_VERSION */
