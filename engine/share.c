#include "share.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "keys.h"
#include "version.h"

bool js_share_point_key(const char *name) {
  const js_key *key = js_key_find(name);
  return key && (key->flags & JS_KEY_PER_POINT);
}

js_status js_share_open_base(const js_scene *scene, js_scene *base, js_error *err) {
  size_t len = strlen(scene->overrides);
  char *copy = malloc(len + 1);
  const char **sets = malloc((len / 2 + 1) * sizeof *sets);
  if (!copy || !sets) return free(copy), free(sets), js_error_set(err, JS_ERR_NOMEM, "out of memory");
  memcpy(copy, scene->overrides, len + 1);
  int n = 0;
  char *save = NULL;
  for (char *line = strtok_r(copy, "\n", &save); line; line = strtok_r(NULL, "\n", &save)) {
    char name[256];
    snprintf(name, sizeof name, "%.*s", (int)strcspn(line, "="), line);
    if (!js_share_point_key(name)) sets[n++] = line;
  }
  js_status st = js_scene_open(base, scene->path, sets, n, err);
  free(copy), free(sets);
  if (st != JS_OK) return st;
  js_config *c = &base->cfg;
  c->process.share_dir[0] = c->process.cache_dir[0] = '\0';
  c->output.checkpoint_interval = c->output.checkpoint_wall = c->output.snapshot_interval = 0.0;
  return JS_OK;
}

js_status js_share_pile_path(const js_scene *scene, const js_config *base, char *path, size_t len,
                             js_error *err) {
  char tag[96];
  snprintf(tag, sizeof tag, "jetsim %s, shared pile as a checkpoint with contact histories\n", JS_VERSION);
  unsigned long long h;
  js_status st = js_config_fingerprint(base, JS_KEYS_PREPARATION, tag, &h, err);
  if (st == JS_OK &&
      (size_t)snprintf(path, len, "%s/settled-%016llx.h5", scene->cfg.process.share_dir, h) >= len)
    st = js_error_set(err, JS_ERR_INPUT, "settle.share_dir: path too long");
  return st;
}
