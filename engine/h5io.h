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

/* Sealed files (checkpoints, prepared states, shared piles): created with a user block that HDF5
 * does not read, sealed once closed with the size and FNV-1a of every byte after it, and opened
 * only when those match, so that HDF5 never parses a file that is damaged or not jetsim's. */
hid_t js_h5_create_sealable(const char *path, js_error *err); /* truncates; H5I_INVALID_HID on failure */
js_status js_h5_seal(const char *path, js_error *err);        /* the closed file at path */
js_status js_h5_check_seal(const char *path, js_error *err);  /* JS_ERR_IO naming path when damaged */
hid_t js_h5_open_sealed(const char *path, js_error *err);     /* read-only, after js_h5_check_seal */

/* rows x cols datasets (cols = 1: one-dimensional). */
js_status js_h5_write_doubles(hid_t loc, const char *name, const double *data, long rows, int cols,
                              js_error *err);
js_status js_h5_write_ints(hid_t loc, const char *name, const int *data, long rows, int cols, js_error *err);

/* Reads exactly rows x cols values; fails when the dataset's shape differs. */
js_status js_h5_read_doubles(hid_t loc, const char *name, double *data, long rows, int cols, js_error *err);
js_status js_h5_read_ints(hid_t loc, const char *name, int *data, long rows, int cols, js_error *err);
/* Number of rows of a dataset, or -1. */
long js_h5_rows(hid_t loc, const char *name);

js_status js_h5_attr_double(hid_t loc, const char *name, double v, js_error *err);
js_status js_h5_attr_long(hid_t loc, const char *name, long v, js_error *err);
js_status js_h5_attr_string(hid_t loc, const char *name, const char *v, js_error *err);
js_status js_h5_get_attr_double(hid_t loc, const char *name, double *v, js_error *err);
js_status js_h5_get_attr_long(hid_t loc, const char *name, long *v, js_error *err);
/* Allocates *v (caller frees). */
js_status js_h5_get_attr_string(hid_t loc, const char *name, char **v, js_error *err);
