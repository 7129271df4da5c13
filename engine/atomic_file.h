#pragma once
/* A text file written whole or not at all: opened as path.tmp and renamed to path once closed
 * without an error, so that a reader never sees a partial file (export.c, history_file.c, dump.c). */

#include <stddef.h>
#include <stdio.h>

#include "error.h"

/* Opens path.tmp for writing; tmp (len bytes) receives its name. NULL with err filled. */
FILE *js_atomic_open(const char *path, char *tmp, size_t len, js_error *err);

/* Closes f, reporting any write error (and removing tmp then), and renames tmp to path. */
js_status js_atomic_commit(FILE *f, const char *tmp, const char *path, js_error *err);
