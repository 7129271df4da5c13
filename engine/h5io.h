#pragma once
/* Small HDF5 helpers: whole datasets and scalar attributes, each reporting failures through
 * js_error with the file's path and the object's name. */

#include <hdf5.h>

#include "error.h"

/* Silences HDF5's own error printing (errors come back as js_error instead). */
void js_h5_quiet(void);

hid_t js_h5_create(const char *path, js_error *err); /* truncates; H5I_INVALID_HID on failure */
hid_t js_h5_open(const char *path, js_error *err);   /* read-only */
/* A group without modification times (as every dataset written here: the same content, the same
 * bytes); H5I_INVALID_HID on failure, with err filled. */
hid_t js_h5_group_create(hid_t loc, const char *name, js_error *err);

/* rows x cols datasets (cols = 1: one-dimensional). */
js_status js_h5_write_doubles(hid_t loc, const char *name, const double *data, long rows, int cols,
                              js_error *err);
js_status js_h5_write_ints(hid_t loc, const char *name, const int *data, long rows, int cols, js_error *err);
js_status js_h5_write_longs(hid_t loc, const char *name, const long *data, long rows, js_error *err);

/* Reads exactly rows x cols values; fails when the dataset's shape differs. */
js_status js_h5_read_doubles(hid_t loc, const char *name, double *data, long rows, int cols, js_error *err);
js_status js_h5_read_ints(hid_t loc, const char *name, int *data, long rows, int cols, js_error *err);
js_status js_h5_read_longs(hid_t loc, const char *name, long *data, long rows, js_error *err);
/* Number of rows of a dataset, or -1. */
long js_h5_rows(hid_t loc, const char *name);

js_status js_h5_attr_double(hid_t loc, const char *name, double v, js_error *err);
js_status js_h5_attr_long(hid_t loc, const char *name, long v, js_error *err);
js_status js_h5_attr_string(hid_t loc, const char *name, const char *v, js_error *err);
js_status js_h5_get_attr_double(hid_t loc, const char *name, double *v, js_error *err);
js_status js_h5_get_attr_long(hid_t loc, const char *name, long *v, js_error *err);
/* A digest of every dataset and attribute in the file (their paths, types and bytes as read),
 * but the root attribute named skip (may be NULL): two files with the same objects and values have
 * the same digest, and a byte changed in any value changes it (checkpoints carry theirs). */
js_status js_h5_digest(hid_t file, const char *skip, unsigned long long *digest, js_error *err);

/* Allocates *v (caller frees). */
js_status js_h5_get_attr_string(hid_t loc, const char *name, char **v, js_error *err);
