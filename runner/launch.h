#pragma once
/* How one engine is started for a run, the same for every backend: its directory
 * (out/<study>/<run id>/), its argv (jetsim run SCENE --set key=value ... --threads T
 * --quiet, then --out DIR for a fresh run or --resume DIR when a checkpoint is there), its log
 * (DIR/engine.log, stdout and stderr). Always an argv for execv, never a shell string. */

#include <stdbool.h>

#include "error.h"
#include "output.h" /* js_make_dirs */

enum { SW_MAX_ARGS = 512 };

/* Whether dir holds a checkpoint the engine can resume from: a complete, readable
 * checkpoint_*.h5 (a checkpoint_*.h5.tmp left by a kill, or a damaged file, is not one: the run
 * then starts afresh instead of failing on every retry). */
bool sw_has_checkpoint(const char *dir);

/* Fills argv[0..] with the engine's arguments up to (not including) --out/--resume; returns
 * their count. The --set values point into *storage (malloc'd; the caller frees it). */
int sw_engine_args(const char *jetsim, const char *scene, const char *point, int threads, char **argv,
                   char **storage);

/* In a forked child: appends --out DIR or --resume DIR to argv[0..n-1], sends stdout and
 * stderr to DIR/engine.log, closes every other descriptor and execs the engine. Does not
 * return (exit 127 when the engine cannot start). */
_Noreturn void sw_engine_exec(char **argv, int n, const char *dir);
