#include "scene.h"

#include <errno.h>
#include <ini.h>
#include <libgen.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "ini_lines.h"
#include "keys.h"
#include "preset.h"

typedef struct {
  js_scene *scene;
  js_ini_file *reader;
  js_error *err;
  int failed;
  unsigned char *seen; /* per key of the table: set already in this file */
} parse_ctx;

static const js_key *lookup(const char *section, const char *name) {
  char full[256];
  if (section[0]) {
    snprintf(full, sizeof full, "%s.%s", section, name);
    const js_key *k = js_key_find(full);
    if (k) return k;
  }
  const js_key *k = js_key_find(name);
  if (!k || !k->alias || strcmp(k->alias, name) != 0) return NULL;
  /* an alias is accepted at the top or in the section of the key it names */
  size_t slen = strlen(section);
  if (slen == 0 || (strncmp(k->name, section, slen) == 0 && k->name[slen] == '.')) return k;
  return NULL;
}

static int on_key(void *user, const char *section, const char *name, const char *value) {
  parse_ctx *ctx = user;
  if (ctx->failed) return 1; /* report only the first error */
  const char *file = ctx->scene->path;
  int line = ctx->reader->line;
  const js_key *key = lookup(section, name);
  if (!key) {
    char full[300], hint[300];
    snprintf(full, sizeof full, "%s%s%s", section, section[0] ? "." : "", name);
    js_key_suggest(full, hint, sizeof hint);
    js_error_set(ctx->err, JS_ERR_INPUT, "%s:%d: unknown key '%s'%s (see `jetsim keys`)", file, line, full,
                 hint);
    ctx->failed = 1;
    return 1;
  }
  size_t n_keys;
  const js_key *table = js_keys(&n_keys);
  size_t idx = (size_t)(key - table);
  if (ctx->seen[idx]) {
    js_error_set(ctx->err, JS_ERR_INPUT, "%s:%d: key '%s' is given twice", file, line, key->name);
    ctx->failed = 1;
    return 1;
  }
  ctx->seen[idx] = 1;
  if (js_key_set(&ctx->scene->cfg, key, value, ctx->err) != JS_OK) {
    js_error_prefix(ctx->err, "%s:%d", file, line);
    ctx->failed = 1;
  }
  return 1;
}

/* A scene path the user gave that names no readable file: bad input (exit 2), with the path as
 * the program resolved it. */
static js_status bad_scene_path(const char *path, const char *why, js_error *err) {
  char resolved[2 * JS_PATH_MAX];
  js_path_as_resolved(path, resolved, sizeof resolved);
  return js_error_set(err, JS_ERR_INPUT, "%s: cannot open scene file: %s (looked for %s)", path, why,
                      resolved);
}

static js_status read_text(const char *path, char **out, js_error *err) {
  struct stat info;
  if (stat(path, &info) != 0) return bad_scene_path(path, strerror(errno), err);
  if (S_ISDIR(info.st_mode)) return bad_scene_path(path, "a directory, not a file", err);
  FILE *f = fopen(path, "rb");
  if (!f) return bad_scene_path(path, strerror(errno), err);
  char *buf = malloc(JS_SCENE_TEXT_MAX + 1);
  if (!buf) {
    fclose(f);
    return js_error_set(err, JS_ERR_NOMEM, "out of memory reading %s", path);
  }
  size_t n = fread(buf, 1, JS_SCENE_TEXT_MAX + 1, f);
  int bad = ferror(f);
  fclose(f);
  if (bad || n > JS_SCENE_TEXT_MAX) {
    free(buf);
    return js_error_set(err, JS_ERR_IO, "%s: %s", path, bad ? "read error" : "scene file larger than 1 MiB");
  }
  buf[n] = '\0';
  *out = buf;
  return JS_OK;
}

js_status js_scene_load(js_scene *scene, const char *path, js_error *err) {
  memset(scene, 0, sizeof *scene);
  js_config_defaults(&scene->cfg);
  if (strlen(path) >= JS_PATH_MAX) return js_error_set(err, JS_ERR_INPUT, "scene path too long");
  strcpy(scene->path, path);
  char dir[JS_PATH_MAX];
  strcpy(dir, path);
  snprintf(scene->cfg.scene_dir, JS_PATH_MAX, "%s", dirname(dir));

  js_status st = read_text(path, &scene->text, err);
  if (st != JS_OK) return st;
  scene->overrides = calloc(1, 1);
  if (!scene->overrides) return js_error_set(err, JS_ERR_NOMEM, "out of memory");

  FILE *f = fopen(path, "r");
  if (!f) return js_error_set(err, JS_ERR_IO, "%s: cannot open scene file", path);
  size_t n_keys;
  js_keys(&n_keys);
  scene->given = calloc(n_keys, 1);
  if (!scene->given) {
    fclose(f);
    return js_error_set(err, JS_ERR_NOMEM, "out of memory");
  }
  js_ini_file reader = {.file = f, .line = 0};
  parse_ctx ctx = {.scene = scene, .reader = &reader, .err = err, .seen = scene->given};
  st = js_ini_parse_file(&reader, on_key, &ctx, &ctx.failed, path, err);
  fclose(f);
  return st;
}

js_status js_scene_set(js_scene *scene, const char *assignment, js_error *err) {
  const char *eq = strchr(assignment, '=');
  if (!eq || eq == assignment)
    return js_error_set(err, JS_ERR_INPUT, "--set '%s': expected key=value", assignment);
  char name[256];
  size_t nlen = (size_t)(eq - assignment);
  if (nlen >= sizeof name) return js_error_set(err, JS_ERR_INPUT, "--set '%s': key too long", assignment);
  memcpy(name, assignment, nlen);
  name[nlen] = '\0';
  const js_key *key = js_key_find(name);
  if (!key) {
    char hint[300];
    js_key_suggest(name, hint, sizeof hint);
    return js_error_set(err, JS_ERR_INPUT, "--set '%s': unknown key '%s'%s (see `jetsim keys`)", assignment,
                        name, hint);
  }
  /* an override given twice is a mistake, whichever was meant (alias and full name alike) */
  for (const char *o = scene->overrides; *o; o = strchr(o, '\n') + 1) {
    size_t len = strlen(key->name);
    if (!strncmp(o, key->name, len) && o[len] == '=')
      return js_error_set(err, JS_ERR_INPUT, "--set '%s': %s is set twice", assignment, key->name);
  }
  js_status st = js_key_set(&scene->cfg, key, eq + 1, err);
  if (st != JS_OK) {
    js_error_prefix(err, "--set %s", assignment);
    return st;
  }
  size_t n_keys;
  scene->given[key - js_keys(&n_keys)] = 1;
  size_t old = strlen(scene->overrides), add = strlen(key->name) + strlen(eq + 1) + 3;
  char *grown = realloc(scene->overrides, old + add);
  if (!grown) return js_error_set(err, JS_ERR_NOMEM, "out of memory");
  scene->overrides = grown;
  snprintf(grown + old, add, "%s=%s\n", key->name, eq + 1);
  return JS_OK;
}

js_status js_scene_validate(const js_scene *scene, js_error *err) {
  const js_config *c = &scene->cfg;
  const char *p = scene->path;
  double rmax = 0.5 * c->grain.diameter * (1 + c->grain.radius_spread);
  if (c->box.enabled)
    for (int d = 0; d < 3; d++)
      if (!(c->box.hi[d] - c->box.lo[d] > 2 * rmax))
        return js_error_set(err, JS_ERR_INPUT, "%s: box.%clo/%chi: the box must be wider than one grain", p,
                            "xyz"[d], "xyz"[d]);
  if (c->plane.enabled) {
    const double *n = c->plane.normal;
    if (!(n[0] * n[0] + n[1] * n[1] + n[2] * n[2] > 0))
      return js_error_set(err, JS_ERR_INPUT, "%s: plane.nx/ny/nz: the normal must not be zero", p);
  }
  if (c->tube.enabled && !(c->tube.diameter > 2 * rmax))
    return js_error_set(err, JS_ERR_INPUT, "%s: tube.diameter: %g m is not wider than one grain (%g m)", p,
                        c->tube.diameter, 2 * rmax);
  if (c->init.mode == JS_INIT_LATTICE || c->init.mode == JS_INIT_DEPOSIT || c->init.mode == JS_INIT_POUR) {
    if (c->init.region == JS_REGION_TUBE && !c->tube.enabled)
      return js_error_set(err, JS_ERR_INPUT, "%s: init.region = tube needs tube.enabled = on", p);
    if (c->init.region == JS_REGION_BOX && !c->box.enabled)
      return js_error_set(err, JS_ERR_INPUT, "%s: init.region = box needs box.enabled = on", p);
    if (c->init.mode != JS_INIT_LATTICE && c->init.region == JS_REGION_TUBE && !c->tube.bottom)
      return js_error_set(err, JS_ERR_INPUT,
                          "%s: init.mode = %s in the tube needs tube.bottom = on (a floor)", p,
                          c->init.mode == JS_INIT_DEPOSIT ? "deposit" : "pour");
    /* the stream's velocities are its own: a random or common velocity added to them could make
     * its grains meet in flight (engine/pour.c) */
    if (c->init.mode == JS_INIT_POUR && (c->init.velocity_sigma != 0 || c->init.velocity_z != 0))
      return js_error_set(err, JS_ERR_INPUT,
                          "%s: init.velocity_sigma and init.velocity_z do not apply to init.mode = pour "
                          "(init.pour_speed sets the stream's speed)",
                          p);
  } else if (c->init.file[0] == '\0') {
    return js_error_set(err, JS_ERR_INPUT, "%s: init.mode = file needs init.file", p);
  }
  if (c->init.history[0] && c->init.mode != JS_INIT_FILE)
    return js_error_set(
        err, JS_ERR_INPUT,
        "%s: init.history needs init.mode = file (the history belongs to the grains of init.file)", p);
  /* the process's needs, here so that `jetsim info` and `jetsweep plan` refuse what `run` would */
  if (c->process.enabled && (!c->tube.enabled || !c->ball.enabled))
    return js_error_set(err, JS_ERR_INPUT, "%s: process.enabled needs tube.enabled and ball.enabled", p);
  if (c->process.enabled && c->process.start == JS_START_RELEASE && c->init.mode != JS_INIT_FILE)
    return js_error_set(err, JS_ERR_INPUT,
                        "%s: process.start = release needs init.mode = file (the pile at release)", p);
  if (c->process.enabled && c->process.share_dir[0] &&
      (c->init.mode == JS_INIT_FILE || c->process.start != JS_START_FILL))
    return js_error_set(err, JS_ERR_INPUT,
                        "%s: settle.share_dir needs a pile the run makes itself (init.mode lattice, deposit "
                        "or pour, and process.start = fill)",
                        p);
  /* run.time is the plain run's length; the process ends by its stages instead */
  if (!c->process.enabled && !(c->output.series_interval <= c->run_time))
    return js_error_set(err, JS_ERR_INPUT, "%s: output.series_interval (%g s) is longer than run.time (%g s)",
                        p, c->output.series_interval, c->run_time);
  return JS_OK;
}

js_status js_scene_open(js_scene *scene, const char *path, const char *const *sets, int n_sets,
                        js_error *err) {
  js_status st = js_scene_load(scene, path, err);
  for (int i = 0; st == JS_OK && i < n_sets; i++) st = js_scene_set(scene, sets[i], err);
  if (st == JS_OK) st = js_preset_apply(&scene->cfg, scene->given, err);
  if (st == JS_OK) st = js_scene_validate(scene, err);
  if (st != JS_OK) js_scene_free(scene);
  return st;
}

void js_scene_free(js_scene *scene) {
  free(scene->text);
  free(scene->overrides);
  free(scene->given);
  scene->text = scene->overrides = NULL;
  scene->given = NULL;
}
