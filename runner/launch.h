#pragma once
/* How one engine is started for a run, the same for every backend: its directory
 * (out/<study>/<run id>/), its argv (jetsim run SCENE --set key=value ... --threads T
 * --quiet, then --out DIR for a fresh run or --resume DIR when a checkpoint is there), its log
 * (DIR/engine.log, stdout and stderr). Always an argv for execv, never a shell string. */

#include <stdbool.h>
#include <sys/types.h>

#include "jetsim.h"

enum { SW_MAX_ARGS = 512 };

/* Whether dir holds a checkpoint the engine can resume from: a complete, readable
 * checkpoint_*.h5 (a checkpoint_*.h5.tmp left by a kill, or a damaged file, is not one: the run
 * then starts afresh instead of failing on every retry). */
bool sw_has_checkpoint(const char *dir);

/* Whether the run in dir has already ended: no checkpoint to resume, and a run.h5 that its
 * engine completed (status "complete"). It happens when a runner dies after its engine ended
 * and before it recorded the run; the directory is the point's own (its id hashes the study,
 * the overrides, the replicate and the scene), so the file is this run's result and need not
 * be computed again. *wall_s: the run's wall time from the file (NaN when absent). */
bool sw_run_complete(const char *dir, double *wall_s);

/* Fills argv[0..] with the engine's arguments up to (not including) --out/--resume (argv has
 * room for eight more: the caller may add --eta-from FILE); returns their count, or -1 when out
 * of memory. The --set values point into *storage (malloc'd; the
 * caller frees it). */
int sw_engine_args(const char *jetsim, const char *scene, const char *point, int threads, char **argv,
                   char **storage);

/* Starts the engine of the run in dir: appends --out DIR or --resume DIR to argv[0..n-1]
 * (argv has room for three more), sends its stdout and stderr to DIR/engine.log, and, with
 * die_with_parent, makes it stop (SIGTERM: it checkpoints) when this process dies. *pid is the
 * engine's. */
js_status sw_engine_start(char **argv, int n, const char *dir, bool die_with_parent, pid_t *pid,
                          js_error *err);
