#include "checkpoint.h"

#include <dirent.h>
#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "h5io.h"
#include "keys.h"
#include "output.h"

static const char PREFIX[] = "checkpoint_";
/* Attribute names of the two fingerprints a checkpoint carries. */
static const char *fingerprint_name(js_keys_filter f) {
  return f == JS_KEYS_PREPARATION ? "fingerprint_preparation" : "fingerprint";
}

enum { HIST_DOUBLES = sizeof(js_pair_history) / sizeof(double) };

static bool hist_is_zero(const js_pair_history *h) {
  static const js_pair_history zero;
  return memcmp(h, &zero, sizeof zero) == 0;
}

/* Whether every field of h is zero in value (-0 included). */
static bool hist_is_zero_value(const js_pair_history *h) {
  const double *v = (const double *)h;
  for (int d = 0; d < HIST_DOUBLES; d++)
    if (v[d] != 0.0) return false;
  return true;
}

/* Contact histories that are not zero, as (id_i, id_j) and the record of i against j. */
static js_status write_pairs(hid_t f, const js_sim *sim, js_error *err) {
  const js_neighbors *nb = &sim->nb;
  long count = 0;
  if (nb->with_history)
    for (int k = 0; k < nb->n_pairs; k++) count += !hist_is_zero(&nb->hist[k]);
  int *ids = malloc((size_t)(count + 1) * 2 * sizeof(int));
  js_pair_history *hist = malloc((size_t)(count + 1) * sizeof(js_pair_history));
  if (!ids || !hist) {
    free(ids), free(hist);
    return js_error_set(err, JS_ERR_NOMEM, "out of memory writing a checkpoint");
  }
  long c = 0;
  for (int i = 0; nb->with_history && i < sim->p.n; i++)
    for (int k = nb->row_start[i]; k < nb->row_start[i + 1]; k++) {
      if (hist_is_zero(&nb->hist[k])) continue;
      ids[2 * c] = sim->p.id[i];
      ids[2 * c + 1] = sim->p.id[nb->partner[k]];
      hist[c++] = nb->hist[k];
    }
  js_status st = js_h5_write_ints(f, "pair_ids", ids, count, 2, err);
  if (st == JS_OK) st = js_h5_write_doubles(f, "pair_hist", (const double *)hist, count, HIST_DOUBLES, err);
  free(ids), free(hist);
  return st;
}

static js_status write_walls(hid_t f, const js_sim *sim, js_error *err) {
  js_status st = JS_OK;
  for (int k = 0; st == JS_OK && k < sim->walls.n; k++) {
    const js_wall *w = &sim->walls.w[k];
    char name[64];
    snprintf(name, sizeof name, "wall_%02d", k);
    hid_t g = js_h5_group_create(f, name, err);
    if (g < 0) return JS_ERR_IO;
    double state[13];
    memcpy(state, w->origin, 3 * sizeof(double));
    memcpy(state + 3, w->moved, 3 * sizeof(double));
    memcpy(state + 6, w->velocity, 3 * sizeof(double));
    state[9] = w->t_off;
    state[10] = w->active;
    state[11] = w->work;
    state[12] = 0;
    st = js_h5_write_doubles(g, "state", state, 13, 1, err);
    if (st == JS_OK) st = js_h5_attr_string(g, "name", w->name, err);
    if (st == JS_OK && w->hist)
      st = js_h5_write_doubles(g, "hist", (const double *)w->hist, sim->p.n, HIST_DOUBLES, err);
    H5Gclose(g);
  }
  return st;
}

static js_status write_grains(hid_t f, const js_sim *sim, js_error *err) {
  const js_particles *p = &sim->p;
  long n = p->n;
  js_status st = js_h5_write_ints(f, "id", p->id, n, 1, err);
  if (st == JS_OK) st = js_h5_write_doubles(f, "x", &p->x[0][0], n, 3, err);
  if (st == JS_OK) st = js_h5_write_doubles(f, "v", &p->v[0][0], n, 3, err);
  if (st == JS_OK) st = js_h5_write_doubles(f, "w", &p->w[0][0], n, 3, err);
  if (st == JS_OK) st = js_h5_write_doubles(f, "f", &p->f[0][0], n, 3, err);
  if (st == JS_OK) st = js_h5_write_doubles(f, "t", &p->t[0][0], n, 3, err);
  if (st == JS_OK) st = js_h5_write_doubles(f, "x_ref", &p->x_ref[0][0], n, 3, err);
  if (st == JS_OK) st = js_h5_write_doubles(f, "radius", p->radius, n, 1, err);
  return st;
}

js_status js_checkpoint_write_grains(const char *path, const js_sim *sim, js_error *err) {
  char tmp[2 * JS_PATH_MAX + 8];
  snprintf(tmp, sizeof tmp, "%s.tmp", path);
  hid_t f = js_h5_create_sealable(tmp, err);
  if (f < 0) return JS_ERR_IO;
  js_status st = js_h5_attr_long(f, "n_grains", sim->p.n, err);
  if (st == JS_OK) st = write_grains(f, sim, err);
  if (st == JS_OK) st = write_pairs(f, sim, err);
  if (st == JS_OK) st = write_walls(f, sim, err);
  if (H5Fclose(f) < 0 && st == JS_OK) st = js_error_set(err, JS_ERR_IO, "%s: close failed", tmp);
  if (st == JS_OK) st = js_h5_seal(tmp, err);
  if (st == JS_OK && rename(tmp, path) != 0)
    st = js_error_set(err, JS_ERR_IO, "%s: cannot rename: %s", tmp, strerror(errno));
  if (st != JS_OK) unlink(tmp);
  return st;
}

/* Deletes all but the newest keep checkpoints. */
static void prune(const char *dir, int keep);

js_status js_checkpoint_write_path(const char *path, const js_sim *sim, js_series *const *series,
                                   int n_series, const js_run_progress *progress, js_error *err) {
  char tmp[2 * JS_PATH_MAX + 8];
  snprintf(tmp, sizeof tmp, "%s.tmp", path);
  char *fp = js_config_text(&sim->cfg, JS_KEYS_PHYSICS),
       *fp_prep = js_config_text(&sim->cfg, JS_KEYS_PREPARATION);
  hid_t f = fp && fp_prep ? js_h5_create_sealable(tmp, err) : H5I_INVALID_HID;
  if (f < 0) {
    free(fp), free(fp_prep);
    return fp && fp_prep ? JS_ERR_IO : js_error_set(err, JS_ERR_NOMEM, "out of memory writing a checkpoint");
  }
  js_status st = js_h5_attr_string(f, fingerprint_name(JS_KEYS_PHYSICS), fp, err);
  if (st == JS_OK) st = js_h5_attr_string(f, fingerprint_name(JS_KEYS_PREPARATION), fp_prep, err);
  free(fp), free(fp_prep);
  if (st == JS_OK) st = js_h5_attr_long(f, "step", sim->step, err);
  if (st == JS_OK) st = js_h5_attr_double(f, "dt", sim->dt, err);
  if (st == JS_OK) st = js_h5_attr_double(f, "t_base", sim->t_base, err);
  if (st == JS_OK) st = js_h5_attr_long(f, "step_base", sim->step_base, err);
  if (st == JS_OK) st = js_h5_attr_long(f, "damping_velocity", sim->damping, err);
  if (st == JS_OK) st = js_h5_attr_double(f, "softness", sim->softness, err);
  if (st == JS_OK) st = js_h5_attr_long(f, "n_grains", sim->p.n, err);
  if (st == JS_OK) st = js_h5_attr_long(f, "rebuilds", sim->nb.rebuilds, err);
  if (st == JS_OK) st = js_h5_attr_double(f, "energy0", sim->energy0, err);
  if (st == JS_OK) st = js_h5_attr_double(f, "available", sim->available, err);
  if (st == JS_OK) st = js_h5_attr_double(f, "energy_floor", sim->energy_floor, err);
  if (st == JS_OK) st = js_h5_attr_double(f, "gravity", sim->gravity, err);
  const js_checkpoint_section *section = &progress->section;
  if (st == JS_OK && section->values)
    st = js_h5_write_doubles(f, section->name, section->values, section->n, 1, err);
  if (st == JS_OK) st = js_h5_attr_long(f, "n_snapshots", progress->n_snapshots, err);
  if (st == JS_OK)
    st = js_h5_write_doubles(f, "snapshot_times", progress->snapshot_times, progress->n_snapshots, 1, err);
  if (st == JS_OK)
    st = js_h5_write_doubles(f, "snapshot_walls", progress->snapshot_walls, progress->n_snapshots, 1, err);
  if (st == JS_OK) st = write_grains(f, sim, err);
  if (st == JS_OK) st = write_pairs(f, sim, err);
  if (st == JS_OK) st = write_walls(f, sim, err);
  for (int k = 0; st == JS_OK && k < n_series; k++) st = js_output_series(f, series[k], err);
  if (H5Fclose(f) < 0 && st == JS_OK) st = js_error_set(err, JS_ERR_IO, "%s: close failed", tmp);
  if (st == JS_OK) st = js_h5_seal(tmp, err);
  if (st == JS_OK && rename(tmp, path) != 0)
    st = js_error_set(err, JS_ERR_IO, "%s: cannot rename: %s", tmp, strerror(errno));
  if (st != JS_OK) unlink(tmp);
  return st;
}

js_status js_checkpoint_write(const char *dir, const js_sim *sim, js_series *const *series, int n_series,
                              const js_run_progress *progress, int keep, js_error *err) {
  char path[2 * JS_PATH_MAX];
  snprintf(path, sizeof path, "%s/%s%012ld.h5", dir, PREFIX, sim->step);
  js_status st = js_checkpoint_write_path(path, sim, series, n_series, progress, err);
  if (st == JS_OK) prune(dir, keep);
  return st;
}

/* Checkpoint file names in dir, newest (highest step) first. Returns the count (<= max). */
static int list_checkpoints(const char *dir, char names[][64], int max) {
  DIR *d = opendir(dir);
  if (!d) return 0;
  int n = 0;
  struct dirent *e;
  while ((e = readdir(d)) && n < max) {
    size_t len = strlen(e->d_name);
    if (strncmp(e->d_name, PREFIX, sizeof PREFIX - 1) != 0 || len < 4 || len >= 64 ||
        strcmp(e->d_name + len - 3, ".h5") != 0)
      continue;
    strcpy(names[n++], e->d_name);
  }
  closedir(d);
  /* zero-padded steps: names sort as numbers */
  for (int i = 1; i < n; i++)
    for (int j = i; j > 0 && strcmp(names[j], names[j - 1]) > 0; j--) {
      char t[64];
      strcpy(t, names[j]), strcpy(names[j], names[j - 1]), strcpy(names[j - 1], t);
    }
  return n;
}

enum { MAX_LISTED = 1024 };

static void prune(const char *dir, int keep) {
  char(*names)[64] = malloc(MAX_LISTED * sizeof *names);
  if (!names) return;
  int n = list_checkpoints(dir, names, MAX_LISTED);
  for (int i = keep; i < n; i++) {
    char path[2 * JS_PATH_MAX];
    snprintf(path, sizeof path, "%s/%s", dir, names[i]);
    unlink(path);
  }
  free(names);
}

void js_checkpoint_remove_all(const char *dir) { prune(dir, 0); }

bool js_checkpoint_intact(const char *path) {
  js_error ignored;
  return js_h5_check_seal(path, &ignored) == JS_OK;
}

void js_checkpoint_set_aside(const char *path, const char *why) {
  char to[2 * JS_PATH_MAX + 16];
  snprintf(to, sizeof to, "%s.damaged", path);
  bool moved = rename(path, to) == 0;
  fprintf(stderr, "jetsim: warning: %s%s%s\n", why, moved ? "; set aside as " : "", moved ? to : "");
}

js_status js_checkpoint_newest(const char *dir, bool set_aside, char *path, size_t len, js_error *err) {
  char(*names)[64] = malloc(MAX_LISTED * sizeof *names);
  if (!names) return js_error_set(err, JS_ERR_NOMEM, "out of memory");
  int n = list_checkpoints(dir, names, MAX_LISTED);
  js_status st = js_error_set(err, JS_ERR_IO, "%s: no intact checkpoint to resume from", dir);
  for (int i = 0; i < n; i++) {
    snprintf(path, len, "%s/%s", dir, names[i]);
    if (js_checkpoint_intact(path)) {
      st = JS_OK;
      break;
    }
    if (set_aside) { /* cut by a crash or damaged since: the previous one is tried */
      char why[2 * JS_PATH_MAX + 64];
      snprintf(why, sizeof why, "checkpoint %s is damaged (its bytes do not match its seal)", path);
      js_checkpoint_set_aside(path, why);
    }
  }
  free(names);
  return st;
}

/* index_of_id[id] = the storage index of the grain with that id: the ids must be 0 .. n-1, each
 * once (a damaged file is refused, never indexed past its end). */
static js_status index_grains_by_id(const js_particles *p, int *index_of_id, js_error *err) {
  for (int i = 0; i < p->n; i++) index_of_id[i] = -1;
  for (int i = 0; i < p->n; i++) {
    const int id = p->id[i];
    if (id < 0 || id >= p->n || index_of_id[id] >= 0)
      return js_error_set(err, JS_ERR_IO, "checkpoint: grain id %d at index %d is out of range or repeated",
                          id, i);
    index_of_id[id] = i;
  }
  return JS_OK;
}

/* The pair histories onto sim's built list. other_law: the file was written under another contact
 * law (a shared pile); histories that law kept and this one does not are dropped, not an error. */
static js_status read_pairs(hid_t f, js_sim *sim, bool other_law, js_error *err) {
  long count = js_h5_rows(f, "pair_ids");
  if (count < 0) return js_error_set(err, JS_ERR_IO, "checkpoint: pair histories missing");
  if (count == 0 || (other_law && !sim->nb.with_history)) return JS_OK;
  if (!sim->nb.with_history)
    return js_error_set(err, JS_ERR_IO, "checkpoint: has contact histories this scene does not keep");
  int *ids = malloc((size_t)count * 2 * sizeof(int));
  js_pair_history *hist = malloc((size_t)count * sizeof(js_pair_history));
  int *index_of_id = malloc((size_t)(sim->p.n > 0 ? sim->p.n : 1) * sizeof(int));
  js_status st = (!ids || !hist || !index_of_id) ? js_error_set(err, JS_ERR_NOMEM, "out of memory") : JS_OK;
  if (st == JS_OK) st = js_h5_read_ints(f, "pair_ids", ids, count, 2, err);
  if (st == JS_OK) st = js_h5_read_doubles(f, "pair_hist", (double *)hist, count, HIST_DOUBLES, err);
  if (st == JS_OK) st = index_grains_by_id(&sim->p, index_of_id, err);
  if (st == JS_OK) {
    for (long c = 0; st == JS_OK && c < count; c++) {
      int a = ids[2 * c], b = ids[2 * c + 1];
      if (a < 0 || b < 0 || a >= sim->p.n || b >= sim->p.n) {
        st = js_error_set(err, JS_ERR_IO, "checkpoint: bad grain id in pair histories");
        break;
      }
      /* a record of zeros, some of them -0 (kept by a checkpoint, whose list is rebuilt from the
       * same positions): a new list from the positions now need not hold its pair */
      if (other_law && hist_is_zero_value(&hist[c])) continue;
      bool flipped;
      int k = js_neighbors_find(&sim->nb, index_of_id[a], index_of_id[b], &flipped);
      if (k < 0) {
        st = js_error_set(err, JS_ERR_IO, "checkpoint: pair %d-%d is not in the rebuilt list", a, b);
        break;
      }
      sim->nb.hist[k] = hist[c];
      if (flipped)
        for (int d = 0; d < 3; d++) sim->nb.hist[k].shear[d] = -hist[c].shear[d];
    }
  }
  free(ids), free(hist), free(index_of_id);
  return st;
}

static js_status read_walls(hid_t f, js_sim *sim, js_error *err) {
  js_status st = JS_OK;
  for (int k = 0; st == JS_OK && k < sim->walls.n; k++) {
    js_wall *w = &sim->walls.w[k];
    char name[64];
    snprintf(name, sizeof name, "wall_%02d", k);
    if (H5Lexists(f, name, H5P_DEFAULT) <= 0)
      return js_error_set(err, JS_ERR_IO, "checkpoint: wall '%s' missing", w->name);
    hid_t g = H5Gopen2(f, name, H5P_DEFAULT);
    double state[13];
    st = js_h5_read_doubles(g, "state", state, 13, 1, err);
    if (st == JS_OK) {
      memcpy(w->origin, state, 3 * sizeof(double));
      memcpy(w->moved, state + 3, 3 * sizeof(double));
      memcpy(w->velocity, state + 6, 3 * sizeof(double));
      w->t_off = state[9];
      w->active = state[10] != 0.0;
      w->work = state[11];
    }
    H5Gclose(g);
  }
  return st;
}

/* Each wall's per-grain histories (grains in the file's storage order). other_law: as read_pairs;
 * a wall whose history the file lacks starts without one. */
static js_status read_wall_history(hid_t f, js_sim *sim, bool other_law, js_error *err) {
  js_status st = JS_OK;
  for (int k = 0; st == JS_OK && k < sim->walls.n; k++) {
    js_wall *w = &sim->walls.w[k];
    if (!w->hist) continue;
    char name[64];
    snprintf(name, sizeof name, "wall_%02d", k);
    hid_t g = H5Lexists(f, name, H5P_DEFAULT) > 0 ? H5Gopen2(f, name, H5P_DEFAULT) : H5I_INVALID_HID;
    if (g < 0) return js_error_set(err, JS_ERR_IO, "checkpoint: wall '%s' missing", w->name);
    if (!other_law || H5Lexists(g, "hist", H5P_DEFAULT) > 0)
      st = js_h5_read_doubles(g, "hist", (double *)w->hist, sim->p.n, HIST_DOUBLES, err);
    H5Gclose(g);
  }
  return st;
}

static js_status read_series(hid_t f, js_series *series, js_error *err) {
  if (H5Lexists(f, series->group, H5P_DEFAULT) <= 0) return JS_OK; /* not started yet */
  hid_t g = H5Gopen2(f, series->group, H5P_DEFAULT);
  if (g < 0) return js_error_set(err, JS_ERR_IO, "checkpoint: /%s unreadable", series->group);
  long rows = js_h5_rows(g, series->names[0]);
  js_status st =
      rows < 0 ? js_error_set(err, JS_ERR_IO, "checkpoint: /%s/%s missing", series->group, series->names[0])
               : js_series_reserve(series, rows, err);
  for (int c = 0; st == JS_OK && c < series->n_cols; c++)
    st = js_h5_read_doubles(g, series->names[c], series->col[c], rows, 1, err);
  if (st == JS_OK) series->n = rows;
  H5Gclose(g);
  return st;
}

/* The snapshots so far: their times and the walls each drew (run.xdmf is rewritten from them). */
static js_status read_snapshots(hid_t f, js_run_progress *progress, long n_snap, js_error *err) {
  progress->n_snapshots = (int)n_snap;
  js_status st = js_h5_read_doubles(f, "snapshot_times", progress->snapshot_times, n_snap, 1, err);
  return st == JS_OK ? js_h5_read_doubles(f, "snapshot_walls", progress->snapshot_walls, n_snap, 1, err) : st;
}

js_status js_checkpoint_read(const char *path, const js_config *cfg, js_keys_filter must_match, js_sim *sim,
                             js_series *const *series, int n_series, js_run_progress *progress,
                             js_error *err) {
  memset(sim, 0, sizeof *sim);
  hid_t f = js_h5_open_sealed(path, err);
  if (f < 0) return JS_ERR_IO;
  char *saved = NULL, *fp = js_config_text(cfg, must_match);
  long n = 0, step = 0, rebuilds = 0, n_snap = 0, step_base = 0, damping = 0;
  double dt = 0.0, t_base = 0.0, softness = 1.0;
  js_status st = fp ? js_h5_get_attr_string(f, fingerprint_name(must_match), &saved, err)
                    : js_error_set(err, JS_ERR_NOMEM, "out of memory");
  if (st == JS_OK && strcmp(saved, fp) != 0)
    st = js_error_set(
        err, JS_ERR_INPUT, "%s was written for other scene keys than these (%s)", path,
        must_match == JS_KEYS_PREPARATION
            ? "a prepared state is reused only under the same preparation keys"
            : "only run.time, output.*, numerics.batch and numerics.batch_min_share may change on --resume");
  free(saved), free(fp);
  if (st == JS_OK) st = js_h5_get_attr_long(f, "n_grains", &n, err);
  if (st == JS_OK) st = js_h5_get_attr_long(f, "step", &step, err);
  if (st == JS_OK) st = js_h5_get_attr_double(f, "dt", &dt, err);
  if (st == JS_OK) st = js_h5_get_attr_double(f, "t_base", &t_base, err);
  if (st == JS_OK) st = js_h5_get_attr_long(f, "step_base", &step_base, err);
  if (st == JS_OK) st = js_h5_get_attr_long(f, "damping_velocity", &damping, err);
  if (st == JS_OK) st = js_h5_get_attr_double(f, "softness", &softness, err);
  if (st == JS_OK &&
      !(dt > 0 && isfinite(dt) && isfinite(t_base) && step_base >= 0 && step_base <= step &&
        (damping == JS_DAMPING_PREDICTED || damping == JS_DAMPING_HALF) && softness >= 1 && softness <= 1e6))
    st = js_error_set(err, JS_ERR_IO, "checkpoint: bad time step, time base, damping velocity or softness");
  if (st == JS_OK) st = js_h5_get_attr_long(f, "rebuilds", &rebuilds, err);
  if (st == JS_OK) st = js_h5_get_attr_long(f, "n_snapshots", &n_snap, err);
  if (st == JS_OK && (n_snap < 0 || n_snap > (long)(sizeof progress->snapshot_times / sizeof(double))))
    st = js_error_set(err, JS_ERR_IO, "checkpoint: bad snapshot count");
  if (st == JS_OK) st = js_sim_create_empty(sim, cfg, (int)n, err);
  if (st == JS_OK && softness != 1.0) { /* a settle's softened contacts: their laws, not the scene's */
    st = js_derive_softened(cfg, softness, &sim->d, err);
    sim->softness = softness;
  }
  if (st == JS_OK) {
    js_particles *p = &sim->p;
    p->n = (int)n;
    st = js_h5_read_ints(f, "id", p->id, n, 1, err);
    if (st == JS_OK) st = js_h5_read_doubles(f, "x", &p->x[0][0], n, 3, err);
    if (st == JS_OK) st = js_h5_read_doubles(f, "v", &p->v[0][0], n, 3, err);
    if (st == JS_OK) st = js_h5_read_doubles(f, "w", &p->w[0][0], n, 3, err);
    if (st == JS_OK) st = js_h5_read_doubles(f, "f", &p->f[0][0], n, 3, err);
    if (st == JS_OK) st = js_h5_read_doubles(f, "t", &p->t[0][0], n, 3, err);
    if (st == JS_OK) st = js_h5_read_doubles(f, "x_ref", &p->x_ref[0][0], n, 3, err);
    if (st == JS_OK) st = js_h5_read_doubles(f, "radius", p->radius, n, 1, err);
    for (int i = 0; st == JS_OK && i < p->n; i++) js_particles_set_mass(p, i, cfg->grain.density);
  }
  if (st == JS_OK) st = js_h5_get_attr_double(f, "energy0", &sim->energy0, err);
  if (st == JS_OK) st = js_h5_get_attr_double(f, "available", &sim->available, err);
  if (st == JS_OK) st = js_h5_get_attr_double(f, "energy_floor", &sim->energy_floor, err);
  if (st == JS_OK) st = js_h5_get_attr_double(f, "gravity", &sim->gravity, err);
  const js_checkpoint_section *section = &progress->section;
  if (st == JS_OK && section->values)
    st = js_h5_read_doubles(f, section->name, section->values, section->n, 1, err);
  if (st == JS_OK) st = read_walls(f, sim, err);
  if (st == JS_OK) {
    sim->step = step;
    sim->dt = dt, sim->t_base = t_base, sim->step_base = step_base;
    sim->damping = (js_damping_velocity)damping;
    st = js_neighbors_build_from_ref(&sim->nb, &sim->p, sim->skin, sim->d.r_max, err);
    sim->nb.rebuilds = rebuilds;
  }
  if (st == JS_OK) {
    js_walls_build(&sim->walls, sim->p.x_ref, sim->p.radius, sim->p.n, sim->skin, true);
    st = read_wall_history(f, sim, false, err);
  }
  if (st == JS_OK) st = read_pairs(f, sim, false, err);
  for (int k = 0; st == JS_OK && k < n_series; k++) st = read_series(f, series[k], err);
  if (st == JS_OK) st = read_snapshots(f, progress, n_snap, err);
  H5Fclose(f);
  if (st != JS_OK) js_error_prefix(err, "%s", path);
  return st;
}

js_status js_checkpoint_read_grains(const char *path, const js_config *cfg, const js_step_rule *rule,
                                    js_sim *sim, js_error *err) {
  memset(sim, 0, sizeof *sim);
  hid_t f = js_h5_open_sealed(path, err);
  if (f < 0) return JS_ERR_IO;
  long n = 0;
  js_status st = js_h5_get_attr_long(f, "n_grains", &n, err);
  if (st == JS_OK && (n < 1 || n > INT_MAX))
    st = js_error_set(err, JS_ERR_IO, "checkpoint: bad grain count %ld", n);
  if (st == JS_OK) st = js_sim_create_empty(sim, cfg, (int)n, err);
  if (st == JS_OK && rule) sim->dt = rule->dt, sim->damping = rule->damping;
  js_particles *p = &sim->p;
  if (st == JS_OK) {
    p->n = (int)n;
    st = js_h5_read_ints(f, "id", p->id, n, 1, err);
    if (st == JS_OK) st = js_h5_read_doubles(f, "x", &p->x[0][0], n, 3, err);
    if (st == JS_OK) st = js_h5_read_doubles(f, "v", &p->v[0][0], n, 3, err);
    if (st == JS_OK) st = js_h5_read_doubles(f, "w", &p->w[0][0], n, 3, err);
    if (st == JS_OK) st = js_h5_read_doubles(f, "radius", p->radius, n, 1, err);
    for (int i = 0; st == JS_OK && i < p->n; i++) {
      memcpy(p->x_ref[i], p->x[i], sizeof(js_vec3)); /* the lists are built here, from the positions */
      js_particles_set_mass(p, i, cfg->grain.density);
    }
  }
  if (st == JS_OK) st = js_neighbors_build_from_ref(&sim->nb, p, sim->skin, sim->d.r_max, err);
  if (st == JS_OK) {
    js_walls_build(&sim->walls, p->x_ref, p->radius, p->n, sim->skin, true);
    st = read_wall_history(f, sim, true, err);
  }
  if (st == JS_OK) st = read_pairs(f, sim, true, err);
  H5Fclose(f);
  if (st != JS_OK) js_error_prefix(err, "%s", path);
  return st;
}
