#include "h5io.h"

#include "hash.h"

#include <errno.h>
#include <stdbool.h>
#include <stdio.h>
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

/* A sealed file: HDF5 after a user block of SEAL_BYTES that HDF5 never reads, which holds the
 * magic line, the size of the rest and its FNV-1a. */
enum { SEAL_BYTES = 512 };
static const char SEAL_MAGIC[] = "jetsim sealed HDF5 1\n";

hid_t js_h5_create_sealable(const char *path, js_error *err) {
  hid_t pl = H5Pcreate(H5P_FILE_CREATE);
  hid_t f = pl >= 0 && H5Pset_userblock(pl, SEAL_BYTES) >= 0 ? H5Fcreate(path, H5F_ACC_TRUNC, pl, H5P_DEFAULT)
                                                             : H5I_INVALID_HID;
  if (pl >= 0) H5Pclose(pl);
  if (f < 0) js_error_set(err, JS_ERR_IO, "%s: cannot create HDF5 file", path);
  return f;
}

/* The size and FNV-1a of the bytes after the user block of the open file f; false on a read error. */
static bool hash_after_block(FILE *f, long *size, unsigned long long *hash) {
  if (fseek(f, SEAL_BYTES, SEEK_SET) != 0) return false;
  unsigned long long h = JS_FNV_START;
  long n = 0;
  unsigned char buf[65536];
  size_t k;
  while ((k = fread(buf, 1, sizeof buf, f)) > 0) h = js_fnv1a(h, buf, (unsigned long)k), n += (long)k;
  *size = n, *hash = h;
  return !ferror(f);
}

js_status js_h5_seal(const char *path, js_error *err) {
  FILE *f = fopen(path, "r+b");
  if (!f) return js_error_set(err, JS_ERR_IO, "%s: cannot reopen to seal it: %s", path, strerror(errno));
  long size = 0;
  unsigned long long hash = 0;
  char block[SEAL_BYTES] = {0};
  bool ok = hash_after_block(f, &size, &hash);
  snprintf(block, sizeof block, "%ssize=%ld\nfnv1a=%016llx\n", SEAL_MAGIC, size, hash);
  ok = ok && fseek(f, 0, SEEK_SET) == 0 && fwrite(block, 1, sizeof block, f) == sizeof block;
  if (fclose(f) != 0) ok = false;
  return ok ? JS_OK : js_error_set(err, JS_ERR_IO, "%s: cannot seal: %s", path, strerror(errno));
}

js_status js_h5_check_seal(const char *path, js_error *err) {
  FILE *f = fopen(path, "rb");
  if (!f) return js_error_set(err, JS_ERR_IO, "%s: cannot open: %s", path, strerror(errno));
  char block[SEAL_BYTES + 1] = {0};
  long size = -1, want = -2;
  unsigned long long hash = 0, saved = 1;
  bool read = fread(block, 1, SEAL_BYTES, f) == SEAL_BYTES;
  const size_t m = sizeof SEAL_MAGIC - 1;
  bool parsed =
      read && !strncmp(block, SEAL_MAGIC, m) && sscanf(block + m, "size=%ld\nfnv1a=%llx", &want, &saved) == 2;
  bool hashed = parsed && hash_after_block(f, &size, &hash);
  fclose(f);
  if (!parsed) return js_error_set(err, JS_ERR_IO, "%s is damaged or not jetsim's: no seal", path);
  if (!hashed || size != want || hash != saved)
    return js_error_set(err, JS_ERR_IO, "%s is damaged: its bytes do not match its seal", path);
  return JS_OK;
}

hid_t js_h5_open_sealed(const char *path, js_error *err) {
  if (js_h5_check_seal(path, err) != JS_OK) return H5I_INVALID_HID;
  return js_h5_open(path, err);
}
