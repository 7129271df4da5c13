#include "h5io.h"

#include "hash.h"

#include <stdlib.h>
#include <string.h>

void js_h5_quiet(void) {
  /* HDF5 1.10 frees a file whose H5Fclose failed (a full disk) but keeps its id, and the
   * library's own exit handler then closes it again and crashes. Its memory is the process's
   * to the end anyway: no exit handler. Must come before any other HDF5 call. */
  H5dont_atexit();
  H5Eset_auto2(H5E_DEFAULT, NULL, NULL);
}

hid_t js_h5_create(const char *path, js_error *err) {
  hid_t f = H5Fcreate(path, H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  if (f < 0) js_error_set(err, JS_ERR_IO, "%s: cannot create HDF5 file", path);
  return f;
}

hid_t js_h5_open(const char *path, js_error *err) {
  hid_t f = H5Fopen(path, H5F_ACC_RDONLY, H5P_DEFAULT);
  if (f < 0) js_error_set(err, JS_ERR_IO, "%s: cannot open HDF5 file", path);
  return f;
}

/* A creation property list of class cls without modification times: the same content then gives
 * the same bytes (a shared pile written by two runs, test_share.c). H5I_INVALID_HID on failure. */
static hid_t untimed(hid_t cls) {
  hid_t pl = H5Pcreate(cls);
  if (pl >= 0 && H5Pset_obj_track_times(pl, 0) < 0) H5Pclose(pl), pl = H5I_INVALID_HID;
  return pl;
}

hid_t js_h5_group_create(hid_t loc, const char *name, js_error *err) {
  hid_t pl = untimed(H5P_GROUP_CREATE);
  hid_t g = pl < 0 ? H5I_INVALID_HID : H5Gcreate2(loc, name, H5P_DEFAULT, pl, H5P_DEFAULT);
  if (pl >= 0) H5Pclose(pl);
  if (g < 0) js_error_set(err, JS_ERR_IO, "HDF5: cannot create group '%s'", name);
  return g;
}

static js_status write_any(hid_t loc, const char *name, hid_t type, const void *data, long rows, int cols,
                           js_error *err) {
  hsize_t dims[2] = {(hsize_t)rows, (hsize_t)cols};
  hid_t space = H5Screate_simple(cols == 1 ? 1 : 2, dims, NULL), pl = untimed(H5P_DATASET_CREATE);
  hid_t set = space < 0 || pl < 0 ? -1 : H5Dcreate2(loc, name, type, space, H5P_DEFAULT, pl, H5P_DEFAULT);
  herr_t rc = set < 0 ? -1 : (rows > 0 ? H5Dwrite(set, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) : 0);
  if (set >= 0) H5Dclose(set);
  if (pl >= 0) H5Pclose(pl);
  if (space >= 0) H5Sclose(space);
  if (rc < 0) return js_error_set(err, JS_ERR_IO, "HDF5: cannot write dataset '%s'", name);
  return JS_OK;
}

js_status js_h5_write_doubles(hid_t loc, const char *name, const double *data, long rows, int cols,
                              js_error *err) {
  return write_any(loc, name, H5T_NATIVE_DOUBLE, data, rows, cols, err);
}
js_status js_h5_write_ints(hid_t loc, const char *name, const int *data, long rows, int cols, js_error *err) {
  return write_any(loc, name, H5T_NATIVE_INT, data, rows, cols, err);
}
js_status js_h5_write_longs(hid_t loc, const char *name, const long *data, long rows, js_error *err) {
  return write_any(loc, name, H5T_NATIVE_LONG, data, rows, 1, err);
}

long js_h5_rows(hid_t loc, const char *name) {
  if (H5Lexists(loc, name, H5P_DEFAULT) <= 0) return -1;
  hid_t set = H5Dopen2(loc, name, H5P_DEFAULT);
  if (set < 0) return -1;
  hid_t space = H5Dget_space(set);
  hsize_t dims[2] = {0, 0};
  int nd = H5Sget_simple_extent_dims(space, dims, NULL);
  H5Sclose(space);
  H5Dclose(set);
  return nd < 1 ? -1 : (long)dims[0];
}

static js_status read_any(hid_t loc, const char *name, hid_t type, void *data, long rows, int cols,
                          js_error *err) {
  if (H5Lexists(loc, name, H5P_DEFAULT) <= 0)
    return js_error_set(err, JS_ERR_IO, "HDF5: dataset '%s' is missing", name);
  hid_t set = H5Dopen2(loc, name, H5P_DEFAULT);
  if (set < 0) return js_error_set(err, JS_ERR_IO, "HDF5: cannot open dataset '%s'", name);
  hid_t space = H5Dget_space(set);
  hsize_t dims[2] = {0, 1};
  int nd = H5Sget_simple_extent_dims(space, dims, NULL);
  H5Sclose(space);
  if (nd < 1 || (long)dims[0] != rows || (nd == 2 ? (int)dims[1] : 1) != cols) {
    H5Dclose(set);
    return js_error_set(err, JS_ERR_IO, "HDF5: dataset '%s' has an unexpected shape", name);
  }
  herr_t rc = rows > 0 ? H5Dread(set, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) : 0;
  H5Dclose(set);
  if (rc < 0) return js_error_set(err, JS_ERR_IO, "HDF5: cannot read dataset '%s'", name);
  return JS_OK;
}

js_status js_h5_read_doubles(hid_t loc, const char *name, double *data, long rows, int cols, js_error *err) {
  return read_any(loc, name, H5T_NATIVE_DOUBLE, data, rows, cols, err);
}
js_status js_h5_read_ints(hid_t loc, const char *name, int *data, long rows, int cols, js_error *err) {
  return read_any(loc, name, H5T_NATIVE_INT, data, rows, cols, err);
}
js_status js_h5_read_longs(hid_t loc, const char *name, long *data, long rows, js_error *err) {
  return read_any(loc, name, H5T_NATIVE_LONG, data, rows, 1, err);
}

static js_status attr_any(hid_t loc, const char *name, hid_t type, const void *v, js_error *err) {
  hid_t space = H5Screate(H5S_SCALAR);
  hid_t a = H5Acreate2(loc, name, type, space, H5P_DEFAULT, H5P_DEFAULT);
  herr_t rc = a < 0 ? -1 : H5Awrite(a, type, v);
  if (a >= 0) H5Aclose(a);
  H5Sclose(space);
  if (rc < 0) return js_error_set(err, JS_ERR_IO, "HDF5: cannot write attribute '%s'", name);
  return JS_OK;
}

js_status js_h5_attr_double(hid_t loc, const char *name, double v, js_error *err) {
  return attr_any(loc, name, H5T_NATIVE_DOUBLE, &v, err);
}
js_status js_h5_attr_long(hid_t loc, const char *name, long v, js_error *err) {
  return attr_any(loc, name, H5T_NATIVE_LONG, &v, err);
}
js_status js_h5_attr_string(hid_t loc, const char *name, const char *v, js_error *err) {
  hid_t type = H5Tcopy(H5T_C_S1);
  H5Tset_size(type, strlen(v) + 1);
  H5Tset_strpad(type, H5T_STR_NULLTERM);
  js_status st = attr_any(loc, name, type, v, err);
  H5Tclose(type);
  return st;
}

static js_status get_attr(hid_t loc, const char *name, hid_t type, void *v, js_error *err) {
  if (H5Aexists(loc, name) <= 0) return js_error_set(err, JS_ERR_IO, "HDF5: attribute '%s' is missing", name);
  hid_t a = H5Aopen(loc, name, H5P_DEFAULT);
  herr_t rc = a < 0 ? -1 : H5Aread(a, type, v);
  if (a >= 0) H5Aclose(a);
  if (rc < 0) return js_error_set(err, JS_ERR_IO, "HDF5: cannot read attribute '%s'", name);
  return JS_OK;
}

js_status js_h5_get_attr_double(hid_t loc, const char *name, double *v, js_error *err) {
  return get_attr(loc, name, H5T_NATIVE_DOUBLE, v, err);
}
js_status js_h5_get_attr_long(hid_t loc, const char *name, long *v, js_error *err) {
  return get_attr(loc, name, H5T_NATIVE_LONG, v, err);
}

js_status js_h5_get_attr_string(hid_t loc, const char *name, char **v, js_error *err) {
  if (H5Aexists(loc, name) <= 0) return js_error_set(err, JS_ERR_IO, "HDF5: attribute '%s' is missing", name);
  hid_t a = H5Aopen(loc, name, H5P_DEFAULT);
  hid_t ftype = H5Aget_type(a);
  size_t size = H5Tget_size(ftype);
  hid_t mtype = H5Tcopy(H5T_C_S1);
  H5Tset_size(mtype, size + 1);
  char *buf = calloc(size + 2, 1);
  herr_t rc = buf ? H5Aread(a, mtype, buf) : -1;
  H5Tclose(mtype);
  H5Tclose(ftype);
  H5Aclose(a);
  if (rc < 0) {
    free(buf);
    return js_error_set(err, JS_ERR_IO, "HDF5: cannot read attribute '%s'", name);
  }
  *v = buf;
  return JS_OK;
}

/* The digest's state: the sum of one FNV-1a hash per object (dataset or attribute: its path, its
 * type's size and class and its bytes), so that the order objects are visited in does not matter. */
typedef struct {
  unsigned long long sum;
  const char *skip; /* an attribute of the root left out: the digest's own */
  bool failed;
} digest_state;

/* FNV-1a of an object's path, its type's class and size, and n_bytes of data. */
static unsigned long long object_hash(const char *path, hid_t type, const void *data, size_t n_bytes) {
  unsigned long long h = js_fnv1a(JS_FNV_START, path, (unsigned long)strlen(path) + 1);
  const int cls = (int)H5Tget_class(type);
  const size_t size = H5Tget_size(type);
  h = js_fnv1a(h, &cls, sizeof cls);
  h = js_fnv1a(h, &size, sizeof size);
  return js_fnv1a(h, data, (unsigned long)n_bytes);
}

static herr_t digest_attribute(hid_t loc, const char *name, const H5A_info_t *info, void *op) {
  (void)info;
  digest_state *d = op;
  char path[600];
  ssize_t n = H5Iget_name(loc, path, sizeof path - 300);
  if (n < 0) return d->failed = true, -1;
  if (d->skip && !strcmp(path, "/") && !strcmp(name, d->skip)) return 0;
  snprintf(path + n, sizeof path - (size_t)n, "@%s", name);
  hid_t a = H5Aopen(loc, name, H5P_DEFAULT), ft = a < 0 ? -1 : H5Aget_type(a);
  hid_t mt =
      ft < 0 ? -1 : (H5Tget_class(ft) == H5T_STRING ? H5Tcopy(ft) : H5Tget_native_type(ft, H5T_DIR_ASCEND));
  hid_t space = a < 0 ? -1 : H5Aget_space(a);
  hssize_t count = space < 0 ? -1 : H5Sget_simple_extent_npoints(space);
  size_t bytes = mt < 0 || count < 0 ? 0 : (size_t)count * H5Tget_size(mt);
  void *buf = bytes ? calloc(1, bytes) : NULL;
  herr_t rc = mt < 0 || count < 0 || (bytes && !buf) ? -1 : (bytes ? H5Aread(a, mt, buf) : 0);
  if (rc >= 0) d->sum += object_hash(path, mt, buf, bytes);
  free(buf);
  if (space >= 0) H5Sclose(space);
  if (mt >= 0) H5Tclose(mt);
  if (ft >= 0) H5Tclose(ft);
  if (a >= 0) H5Aclose(a);
  if (rc < 0) d->failed = true;
  return rc < 0 ? -1 : 0;
}

static herr_t digest_object(hid_t root, const char *name, const H5O_info_t *info, void *op) {
  digest_state *d = op;
  hid_t o = H5Oopen(root, name, H5P_DEFAULT);
  if (o < 0) return d->failed = true, -1;
  hsize_t at = 0;
  herr_t rc = H5Aiterate2(o, H5_INDEX_NAME, H5_ITER_INC, &at, digest_attribute, d);
  if (rc >= 0 && info->type == H5O_TYPE_DATASET) {
    hid_t ft = H5Dget_type(o), mt = ft < 0 ? -1 : H5Tget_native_type(ft, H5T_DIR_ASCEND);
    hid_t space = H5Dget_space(o);
    hssize_t count = space < 0 ? -1 : H5Sget_simple_extent_npoints(space);
    size_t bytes = mt < 0 || count < 0 ? 0 : (size_t)count * H5Tget_size(mt);
    void *buf = bytes ? malloc(bytes) : NULL;
    rc = mt < 0 || count < 0 || (bytes && !buf)
             ? -1
             : (bytes ? H5Dread(o, mt, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf) : 0);
    if (rc >= 0) d->sum += object_hash(name, mt, buf, bytes);
    free(buf);
    if (space >= 0) H5Sclose(space);
    if (mt >= 0) H5Tclose(mt);
    if (ft >= 0) H5Tclose(ft);
  }
  H5Oclose(o);
  if (rc < 0) d->failed = true;
  return rc < 0 ? -1 : 0;
}

js_status js_h5_digest(hid_t file, const char *skip, unsigned long long *digest, js_error *err) {
  digest_state d = {0, skip, false};
  herr_t rc = H5Ovisit2(file, H5_INDEX_NAME, H5_ITER_INC, digest_object, &d, H5O_INFO_BASIC);
  if (rc < 0 || d.failed)
    return js_error_set(err, JS_ERR_IO, "HDF5: cannot read every object to check the file");
  *digest = d.sum;
  return JS_OK;
}
