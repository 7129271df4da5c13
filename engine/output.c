#include "output.h"

#include "dump.h"

#include <errno.h>
#include <math.h>
#include <omp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "keys.h"
#include "result_table.h"
#include "wall_mesh.h"
#include "version.h"

js_status js_make_dirs(const char *path, js_error *err) {
  char buf[2 * JS_PATH_MAX];
  if (snprintf(buf, sizeof buf, "%s", path) >= (int)sizeof buf)
    return js_error_set(err, JS_ERR_INPUT, "%s: path too long", path);
  for (char *p = buf + 1; *p; p++)
    if (*p == '/') {
      *p = '\0';
      if (mkdir(buf, 0777) != 0 && errno != EEXIST)
        return js_error_set(err, JS_ERR_IO, "%s: cannot create directory: %s", buf, strerror(errno));
      *p = '/';
    }
  if (mkdir(buf, 0777) != 0 && errno != EEXIST)
    return js_error_set(err, JS_ERR_IO, "%s: cannot create directory: %s", buf, strerror(errno));
  return JS_OK;
}

/* The unit of a result the database keeps, or an error naming it when it is not in the table
 * (a bug: every name here is the engine's own). */
static const js_result_field *result_field(const char *attr, js_result_type type, js_error *err) {
  const js_result_field *rf = js_result_field_find(attr);
  if (!rf || (rf->type == JS_RESULT_TEXT) != (type == JS_RESULT_TEXT)) {
    js_error_set(err, JS_ERR_IO, "run.h5: %s is not a %s result of the result table (engine/result_table.c)",
                 attr, type == JS_RESULT_TEXT ? "text" : "numeric");
    return NULL;
  }
  return rf;
}

static js_status write_unit(hid_t file, const char *name, const char *unit, js_error *err) {
  hid_t g = H5Lexists(file, "units", H5P_DEFAULT) > 0 ? H5Gopen2(file, "units", H5P_DEFAULT)
                                                      : js_h5_group_create(file, "units", err);
  if (g < 0) return js_error_set(err, JS_ERR_IO, "HDF5: cannot open the group units");
  js_status st = js_h5_attr_string(g, name, unit, err);
  H5Gclose(g);
  return st;
}

js_status js_output_attr_with_unit(hid_t file, const char *name, double value, const char *unit,
                                   js_error *err) {
  js_status st = js_h5_attr_double(file, name, value, err);
  return st == JS_OK ? write_unit(file, name, unit, err) : st;
}

js_status js_output_result(hid_t file, const char *attr, double value, js_error *err) {
  const js_result_field *rf = result_field(attr, JS_RESULT_REAL, err);
  if (!rf) return JS_ERR_IO;
  /* an integer that has no value in this run stays a NaN double (NULL in the database) */
  js_status st = rf->type == JS_RESULT_INTEGER && isfinite(value)
                     ? js_h5_attr_long(file, attr, lround(value), err)
                     : js_h5_attr_double(file, attr, value, err);
  return st == JS_OK ? write_unit(file, attr, rf->unit, err) : st;
}

js_status js_output_result_text(hid_t file, const char *attr, const char *value, js_error *err) {
  const js_result_field *rf = result_field(attr, JS_RESULT_TEXT, err);
  if (!rf) return JS_ERR_IO;
  js_status st = js_h5_attr_string(file, attr, value, err);
  return st == JS_OK ? write_unit(file, attr, rf->unit, err) : st;
}

typedef struct {
  const char *name, *unit;
  double value;
} derived_row;

/* The derived quantities, in the order `jetsim info` prints them. Returns the count. */
static int derived_rows(const js_sim *sim, derived_row *rows) {
  const js_derived *d = &sim->d;
  const js_contact_pair *pp = &d->pp_mean, *pw = &d->pw_mean;
  int n = 0;
#define ROW(nm, un, v) rows[n++] = (derived_row){nm, un, v}
  ROW("kn_pp", "N/m", pp->kn);
  ROW("kn_pw", "N/m", pw->kn);
  ROW("kt_pp", "N/m", pp->kt);
  ROW("kt_pw", "N/m", pw->kt);
  ROW("gamma_n_pp", "kg/s", pp->gamma_n);
  ROW("gamma_n_pw", "kg/s", pw->gamma_n);
  ROW("gamma_t_pp", "kg/s", pp->gamma_t);
  ROW("m_star_pp", "kg", pp->m_star);
  ROW("m_star_pw", "kg", pw->m_star);
  ROW("r_star_pp", "m", pp->r_star);
  ROW("e_star_pp", "Pa", d->grain_grain.e_star);
  ROW("e_star_pw", "Pa", d->grain_wall.e_star);
  ROW("omega_n", "1/s", sqrt(pp->kn / pp->m_star));
  ROW("t_contact_pp", "s", pp->t_contact);
  ROW("t_contact_pw", "s", pw->t_contact);
  ROW("t_contact", "s", d->t_contact);
  ROW("dt", "s", sim->dt);
  ROW("dt_over_t_contact", "1", sim->dt / d->t_contact);
  ROW("dt_preparation", "s", d->dt_preparation);
  ROW("dt_preparation_over_t_contact", "1", d->dt_preparation / d->t_contact);
  ROW("t_rayleigh", "s", d->t_rayleigh);
  ROW("dt_over_t_rayleigh", "1", sim->dt / d->t_rayleigh);
  ROW("k_cohesion_pp", "N/m", pp->k_cohesion);
  ROW("n_grains", "1", sim->p.n);
  ROW("skin", "m", sim->skin);
  ROW("effect_tangential", "0/1", sim->eff.tangential);
  ROW("effect_rolling", "0/1", sim->eff.rolling);
  ROW("effect_cohesion", "0/1/2", sim->eff.cohesion);
  ROW("effect_gravity", "0/1", sim->cfg.gravity > 0.0);
  ROW("n_walls", "1", sim->walls.n);
#undef ROW
  return n;
}

void js_output_info(FILE *out, const js_sim *sim) {
  derived_row rows[64];
  int n = derived_rows(sim, rows);
  for (int i = 0; i < n; i++)
    fprintf(out, "%-20s = %.10g  # %s\n", rows[i].name, rows[i].value, rows[i].unit);
  for (int k = 0; k < sim->walls.n; k++) fprintf(out, "%-20s = %s\n", "wall", sim->walls.w[k].name);
}

js_status js_output_keys(hid_t file, const js_scene *scene, const js_sim *sim, js_error *err) {
  hid_t g = js_h5_group_create(file, "keys", err);
  if (g < 0) return JS_ERR_IO;
  size_t n_keys;
  const js_key *keys = js_keys(&n_keys);
  js_status st = JS_OK;
  for (size_t i = 0; st == JS_OK && i < n_keys; i++) {
    const char *field = (const char *)&sim->cfg + keys[i].offset;
    const js_key_type type = keys[i].type;
    if (type == JS_KEY_DOUBLE || type == JS_KEY_MATERIAL) {
      st = js_h5_attr_double(g, keys[i].name, *(const double *)field, err);
    } else if (type == JS_KEY_INT) {
      st = js_h5_attr_long(g, keys[i].name, *(const int *)field, err);
    } else if (type == JS_KEY_LONG) {
      st = js_h5_attr_long(g, keys[i].name, *(const long *)field, err);
    } else { /* bools, enums and strings as their scene text */
      char value[JS_PATH_MAX + 32];
      js_key_format(&sim->cfg, &keys[i], value, sizeof value);
      st = js_h5_attr_string(g, keys[i].name, value, err);
    }
  }
  H5Gclose(g);
  derived_row rows[64];
  int n = derived_rows(sim, rows);
  for (int i = 0; st == JS_OK && i < n; i++) /* those the database keeps with the result table's unit */
    st = js_result_field_find(rows[i].name)
             ? js_output_result(file, rows[i].name, rows[i].value, err)
             : js_output_attr_with_unit(file, rows[i].name, rows[i].value, rows[i].unit, err);
  if (st == JS_OK) st = js_h5_attr_string(file, "scene_file", scene->path, err);
  if (st == JS_OK) st = js_h5_attr_string(file, "scene_text", scene->text ? scene->text : "", err);
  if (st == JS_OK) st = js_h5_attr_string(file, "overrides", scene->overrides ? scene->overrides : "", err);
  if (st == JS_OK) st = js_h5_attr_string(file, "jetsim_version", JS_VERSION, err);
  return st;
}

js_status js_output_series(hid_t file, const js_series *series, js_error *err) {
  hid_t g = js_h5_group_create(file, series->group, err);
  if (g < 0) return JS_ERR_IO;
  js_status st = JS_OK;
  for (int c = 0; st == JS_OK && c < series->n_cols; c++) {
    st = js_h5_write_doubles(g, series->names[c], series->col[c], series->n, 1, err);
    if (st == JS_OK) {
      hid_t set = H5Dopen2(g, series->names[c], H5P_DEFAULT);
      st = js_h5_attr_string(set, "unit", series->units[c], err);
      H5Dclose(set);
    }
  }
  H5Gclose(g);
  return st;
}

js_status js_output_state(hid_t loc, const js_sim *sim, js_error *err) {
  const js_particles *p = &sim->p;
  int n = p->n;
  double *x = malloc((size_t)n * 3 * sizeof(double)), *v = malloc((size_t)n * 3 * sizeof(double));
  double *w = malloc((size_t)n * 3 * sizeof(double)), *r = malloc((size_t)n * sizeof(double));
  int *ids = malloc((size_t)n * sizeof(int));
  js_status st = JS_OK;
  if (!x || !v || !w || !r || !ids) st = js_error_set(err, JS_ERR_NOMEM, "out of memory");
  for (int i = 0; st == JS_OK && i < n; i++) {
    int k = p->id[i];
    memcpy(x + 3 * k, p->x[i], sizeof(js_vec3));
    memcpy(v + 3 * k, p->v[i], sizeof(js_vec3));
    memcpy(w + 3 * k, p->w[i], sizeof(js_vec3));
    r[k] = p->radius[i];
    ids[k] = k;
  }
  if (st == JS_OK) st = js_h5_write_doubles(loc, "position", x, n, 3, err);
  if (st == JS_OK) st = js_h5_write_doubles(loc, "velocity", v, n, 3, err);
  if (st == JS_OK) st = js_h5_write_doubles(loc, "omega", w, n, 3, err);
  if (st == JS_OK) st = js_h5_write_doubles(loc, "radius", r, n, 1, err);
  if (st == JS_OK) st = js_h5_write_ints(loc, "id", ids, n, 1, err);
  if (st == JS_OK) st = js_h5_attr_double(loc, "time", js_sim_time(sim), err);
  if (st == JS_OK) st = js_h5_attr_long(loc, "step", sim->step, err);
  free(x), free(v), free(w), free(r), free(ids);
  return st;
}

/* Writes path via path.tmp + rename, so that a reader never sees a partial file. */
static js_status finish_atomic(const char *tmp, const char *path, js_error *err) {
  if (rename(tmp, path) != 0)
    return js_error_set(err, JS_ERR_IO, "%s: cannot rename to %s: %s", tmp, path, strerror(errno));
  return JS_OK;
}

/* The active tube and ball as surface meshes in the group walls/<name> (points, quads) of a
 * snapshot file: what run.xdmf draws beside the grains at that time. */
static js_status write_wall_meshes(hid_t f, const js_sim *sim, js_error *err) {
  hid_t g = H5I_INVALID_HID;
  js_status st = JS_OK;
  double points[JS_MESH_MAX_POINTS][3];
  int quads[JS_MESH_MAX_QUADS][4];
  for (int k = 0; st == JS_OK && k < sim->walls.n; k++) {
    const js_wall *w = &sim->walls.w[k];
    int n_points, n_quads;
    if (!w->active || !js_wall_mesh(w, points, &n_points, quads, &n_quads)) continue;
    if (g < 0 && (g = js_h5_group_create(f, "walls", err)) < 0) return JS_ERR_IO;
    hid_t m = js_h5_group_create(g, w->name, err);
    if (m < 0) st = JS_ERR_IO;
    if (st == JS_OK) st = js_h5_write_doubles(m, "points", &points[0][0], n_points, 3, err);
    if (st == JS_OK) st = js_h5_write_ints(m, "quads", &quads[0][0], n_quads, 4, err);
    if (m >= 0) H5Gclose(m);
  }
  if (g >= 0) H5Gclose(g);
  return st;
}

/* One frame's walls as grids of quads: those of the sim drawn in that frame (bit k of drawn: wall
 * k, whose mesh its snapshot file holds under walls/<name>). */
static void xdmf_walls(FILE *f, const char *h5, const js_sim *sim, unsigned drawn) {
  for (int k = 0; k < sim->walls.n; k++) {
    int np, nq;
    if (!(drawn & (1u << k)) || !js_wall_mesh_size(&sim->walls.w[k], &np, &nq)) continue;
    const char *name = sim->walls.w[k].name;
    fprintf(f,
            "    <Grid Name=\"%s\" GridType=\"Uniform\">\n"
            "     <Topology TopologyType=\"Quadrilateral\" NumberOfElements=\"%d\"><DataItem "
            "Dimensions=\"%d 4\" NumberType=\"Int\" Format=\"HDF\">%s:/walls/%s/quads</DataItem></Topology>\n"
            "     <Geometry GeometryType=\"XYZ\"><DataItem Dimensions=\"%d 3\" NumberType=\"Float\" "
            "Precision=\"8\" Format=\"HDF\">%s:/walls/%s/points</DataItem></Geometry>\n    </Grid>\n",
            name, nq, nq, h5, name, np, h5, name);
  }
}

/* The walls write_wall_meshes draws now, bit k for wall k. */
static unsigned walls_drawn(const js_sim *sim) {
  unsigned drawn = 0;
  for (int k = 0; k < sim->walls.n; k++) {
    int np, nq;
    if (sim->walls.w[k].active && js_wall_mesh_size(&sim->walls.w[k], &np, &nq)) drawn |= 1u << k;
  }
  return drawn;
}

static js_status write_xdmf(const char *dir, const js_sim *sim, int count, const double *times,
                            const double *walls, const js_snapshot_clock *clock, js_error *err) {
  char path[2 * JS_PATH_MAX], tmp[2 * JS_PATH_MAX + 8];
  snprintf(path, sizeof path, "%s/run.xdmf", dir);
  snprintf(tmp, sizeof tmp, "%s.tmp", path);
  FILE *f = fopen(tmp, "w");
  if (!f) return js_error_set(err, JS_ERR_IO, "%s: cannot write", tmp);
  int n = sim->p.n;
  const double origin = clock->origin;
  fprintf(f,
          "<?xml version=\"1.0\" ?>\n<Xdmf Version=\"3.0\">\n <Domain>\n"
          "  <Grid Name=\"run\" GridType=\"Collection\" CollectionType=\"Temporal\">\n"
          "   <Information Name=\"time\" Value=\"%s\"/>\n",
          clock->meaning);
  for (int k = 0; k < count; k++) {
    char h5[64];
    snprintf(h5, sizeof h5, "snapshots/snap_%06d.h5", k);
    fprintf(f,
            "   <Grid Name=\"t%d\" GridType=\"Collection\" CollectionType=\"Spatial\">\n    <Time "
            "Value=\"%.9g\"/>\n",
            k, times[k] - origin);
    fprintf(f, "    <Grid Name=\"grains\" GridType=\"Uniform\">\n");
    fprintf(f, "    <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"%d\"/>\n", n);
    fprintf(f,
            "    <Geometry GeometryType=\"XYZ\"><DataItem Dimensions=\"%d 3\" NumberType=\"Float\" "
            "Precision=\"8\" Format=\"HDF\">%s:/position</DataItem></Geometry>\n",
            n, h5);
    static const char *vec[] = {"velocity", "omega"};
    for (int a = 0; a < 2; a++)
      fprintf(f,
              "    <Attribute Name=\"%s\" AttributeType=\"Vector\" Center=\"Node\"><DataItem "
              "Dimensions=\"%d 3\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">%s:/%s"
              "</DataItem></Attribute>\n",
              vec[a], n, h5, vec[a]);
    fprintf(f,
            "    <Attribute Name=\"radius\" AttributeType=\"Scalar\" Center=\"Node\"><DataItem "
            "Dimensions=\"%d\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">%s:/radius"
            "</DataItem></Attribute>\n",
            n, h5);
    fprintf(f,
            "    <Attribute Name=\"id\" AttributeType=\"Scalar\" Center=\"Node\"><DataItem "
            "Dimensions=\"%d\" NumberType=\"Int\" Format=\"HDF\">%s:/id</DataItem></Attribute>\n",
            n, h5);
    fprintf(f, "    </Grid>\n");
    xdmf_walls(f, h5, sim, (unsigned)walls[k]);
    fprintf(f, "   </Grid>\n");
  }
  fprintf(f, "  </Grid>\n </Domain>\n</Xdmf>\n");
  if (fclose(f) != 0) return js_error_set(err, JS_ERR_IO, "%s: write failed", tmp);
  return finish_atomic(tmp, path, err);
}

js_status js_output_snapshot(const char *dir, const js_sim *sim, int index, const double *times,
                             double *walls, const js_snapshot_clock *clock, js_error *err) {
  char sdir[2 * JS_PATH_MAX], path[3 * JS_PATH_MAX], tmp[3 * JS_PATH_MAX + 8];
  snprintf(sdir, sizeof sdir, "%s/snapshots", dir);
  if (mkdir(sdir, 0777) != 0 && errno != EEXIST)
    return js_error_set(err, JS_ERR_IO, "%s: cannot create: %s", sdir, strerror(errno));
  snprintf(path, sizeof path, "%s/snap_%06d.h5", sdir, index);
  snprintf(tmp, sizeof tmp, "%s.tmp", path);
  hid_t f = js_h5_create(tmp, err);
  if (f < 0) return JS_ERR_IO;
  js_status st = js_output_state(f, sim, err);
  if (st == JS_OK) st = write_wall_meshes(f, sim, err);
  if (H5Fclose(f) < 0 && st == JS_OK) st = js_error_set(err, JS_ERR_IO, "%s: close failed", tmp);
  if (st == JS_OK) st = finish_atomic(tmp, path, err);
  walls[index] = (double)walls_drawn(sim);
  if (st == JS_OK) st = write_xdmf(dir, sim, index + 1, times, walls, clock, err);
  /* the same frame for OVITO (dump.h): one file per frame, which a resume rewrites like the rest */
  snprintf(path, sizeof path, "%s/snap_%06d.dump", sdir, index);
  if (st == JS_OK) st = js_dump_write(path, sim, err);
  return st;
}

js_status js_output_run(const char *dir, const js_scene *scene, const js_sim *sim,
                        const js_output_contents *contents, js_error *err) {
  char path[2 * JS_PATH_MAX], tmp[2 * JS_PATH_MAX + 8];
  snprintf(path, sizeof path, "%s/run.h5", dir);
  snprintf(tmp, sizeof tmp, "%s.tmp", path);
  hid_t f = js_h5_create(tmp, err);
  if (f < 0) return JS_ERR_IO;
  js_status st = js_output_keys(f, scene, sim, err);
  for (int k = 0; st == JS_OK && k < contents->n_series; k++)
    st = js_output_series(f, contents->series[k], err);
  if (st == JS_OK && contents->extra) st = contents->extra(f, contents->extra_ctx, err);
  if (st == JS_OK) {
    hid_t g = js_h5_group_create(f, "final", err);
    st = g < 0 ? JS_ERR_IO : js_output_state(g, sim, err);
    if (g >= 0) H5Gclose(g);
  }
  if (st == JS_OK) st = js_output_result(f, "steps", (double)sim->step, err);
  if (st == JS_OK) st = js_output_attr_with_unit(f, "t_end", js_sim_time(sim), "s", err);
  if (st == JS_OK) st = js_h5_attr_long(f, "n_snapshots", contents->n_snapshots, err);
  if (st == JS_OK) st = write_unit(f, "n_snapshots", "snapshots", err);
  if (st == JS_OK) st = js_h5_attr_long(f, "list_rebuilds", sim->nb.rebuilds, err);
  if (st == JS_OK) st = write_unit(f, "list_rebuilds", "neighbour list builds", err);
  if (st == JS_OK) st = js_output_attr_with_unit(f, "wall_seconds", contents->wall_s, "s", err);
  /* how the run shared the machine: what its wall time depends on (doc/benchmarks.md) */
  if (st == JS_OK) st = js_h5_attr_long(f, "threads", omp_get_max_threads(), err);
  if (st == JS_OK) st = write_unit(f, "threads", "OpenMP threads", err);
  const char *policy = getenv("OMP_WAIT_POLICY");
  if (st == JS_OK) st = js_h5_attr_string(f, "omp_wait_policy", policy ? policy : "unset", err);
  if (st == JS_OK) st = js_h5_attr_string(f, "status", "complete", err);
  if (H5Fclose(f) < 0 && st == JS_OK) st = js_error_set(err, JS_ERR_IO, "%s: close failed", tmp);
  if (st == JS_OK)
    st = finish_atomic(tmp, path, err);
  else
    unlink(tmp);
  return st;
}
