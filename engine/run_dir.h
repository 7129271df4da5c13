#pragma once
/* A run's directory as the programs that look into one see it (jetsweep, the tools): making it,
 * and whether a run in it can be resumed. Needs nothing of the engine's state. */

#include <stdbool.h>
#include <stddef.h>

#include "error.h"

/* Creates path and its parents (as mkdir -p). (output.c) */
js_status js_make_dirs(const char *path, js_error *err);

/* Path of the newest intact checkpoint in dir: one whose bytes match its seal (h5io.h; fails
 * with JS_ERR_IO if none). With set_aside, each newer one that is damaged is renamed to
 * NAME.damaged, with a warning on stderr, and never tried again. (checkpoint.c) */
js_status js_checkpoint_newest(const char *dir, bool set_aside, char *path, size_t len, js_error *err);
