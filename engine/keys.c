#include "keys.h"

#include <ctype.h>
#include <stdint.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "hash.h"

/* Levenshtein distance between a and b, ignoring case; names longer than 63 count as far. */
static size_t edit_distance(const char *a, const char *b) {
  size_t la = strlen(a), lb = strlen(b);
  if (la > 63 || lb > 63) return SIZE_MAX;
  size_t row[64];
  for (size_t j = 0; j <= lb; j++) row[j] = j;
  for (size_t i = 1; i <= la; i++) {
    size_t diagonal = row[0];
    row[0] = i;
    for (size_t j = 1; j <= lb; j++) {
      size_t above = row[j];
      size_t change = diagonal + (tolower((unsigned char)a[i - 1]) != tolower((unsigned char)b[j - 1]));
      size_t best = above + 1 < row[j - 1] + 1 ? above + 1 : row[j - 1] + 1;
      row[j] = change < best ? change : best;
      diagonal = above;
    }
  }
  return row[lb];
}

void js_key_suggest(const char *name, char *buf, size_t len) {
  size_t limit = strlen(name) / 4 > 1 ? strlen(name) / 4 : 1, best = SIZE_MAX;
  const char *found = NULL;
  size_t n_keys;
  const js_key *keys = js_keys(&n_keys);
  for (size_t i = 0; i < n_keys; i++) {
    const char *last = strrchr(keys[i].name, '.');
    const char *forms[] = {keys[i].name, keys[i].alias, last ? last + 1 : NULL};
    for (int f = 0; f < 3; f++) {
      if (!forms[f]) continue;
      size_t d = edit_distance(name, forms[f]);
      if (d <= limit && d < best) best = d, found = keys[i].name;
    }
  }
  snprintf(buf, len, "%s%s%s", found ? "; did you mean " : "", found ? found : "", found ? "?" : "");
}

static js_status range_error(const js_key *key, const char *text, js_error *err) {
  char lo[32], hi[32];
  snprintf(lo, sizeof lo, "%g", key->lo);
  snprintf(hi, sizeof hi, "%g", key->hi);
  return js_error_set(err, JS_ERR_INPUT, "key '%s': value '%s' is outside %s%s, %s%s", key->name, text,
                      key->lo_open ? "(" : "[", lo, hi, key->hi_open ? ")" : "]");
}

static int in_range(const js_key *key, double v) {
  if (key->lo_open ? !(v > key->lo) : !(v >= key->lo)) return 0;
  if (key->hi_open ? !(v < key->hi) : !(v <= key->hi)) return 0;
  return 1;
}

/* strtod over the whole text; rejects empty text, trailing garbage, NaN and hexadecimal
 * (strtod reads "0x10" as 16, which no scene means). */
static int parse_double(const char *text, double *out) {
  const char *s = text;
  while (*s == ' ' || *s == '\t') s++;
  if (*s == '+' || *s == '-') s++;
  if (s[0] == '0' && (s[1] == 'x' || s[1] == 'X')) return 0;
  char *end;
  errno = 0;
  double v = strtod(text, &end);
  if (end == text || errno == ERANGE) return 0;
  while (*end == ' ' || *end == '\t') end++;
  if (*end != '\0' || isnan(v)) return 0;
  *out = v;
  return 1;
}

js_status js_key_set(js_config *cfg, const js_key *key, const char *text, js_error *err) {
  char *field = (char *)cfg + key->offset;
  double v;
  switch (key->type) {
  case JS_KEY_MATERIAL:
    if (strcasecmp(text, "grain") == 0) {
      *(double *)field = NAN;
      return JS_OK;
    }
    /* fall through */
  case JS_KEY_DOUBLE:
    if (!parse_double(text, &v))
      return js_error_set(err, JS_ERR_INPUT, "key '%s': '%s' is not a number (unit %s)", key->name, text,
                          key->unit);
    if (!in_range(key, v)) return range_error(key, text, err);
    *(double *)field = v;
    return JS_OK;
  case JS_KEY_INT:
  case JS_KEY_LONG:
    if (!parse_double(text, &v) || v != floor(v))
      return js_error_set(err, JS_ERR_INPUT, "key '%s': '%s' is not a whole number", key->name, text);
    if (!in_range(key, v)) return range_error(key, text, err);
    if (key->type == JS_KEY_INT)
      *(int *)field = (int)v;
    else
      *(long *)field = (long)v;
    return JS_OK;
  case JS_KEY_BOOL:
    if (!strcasecmp(text, "on") || !strcasecmp(text, "true") || !strcasecmp(text, "yes") ||
        !strcmp(text, "1"))
      *(bool *)field = true;
    else if (!strcasecmp(text, "off") || !strcasecmp(text, "false") || !strcasecmp(text, "no") ||
             !strcmp(text, "0"))
      *(bool *)field = false;
    else
      return js_error_set(err, JS_ERR_INPUT, "key '%s': '%s' is not on/off", key->name, text);
    return JS_OK;
  case JS_KEY_ENUM: {
    const char *c = key->choices;
    size_t len = strlen(text);
    for (int idx = 0; *c; idx++) {
      const char *bar = strchr(c, '|');
      size_t clen = bar ? (size_t)(bar - c) : strlen(c);
      if (clen == len && strncasecmp(c, text, len) == 0) {
        *(int *)field = idx;
        return JS_OK;
      }
      if (!bar) break;
      c = bar + 1;
    }
    return js_error_set(err, JS_ERR_INPUT, "key '%s': '%s' is not one of %s", key->name, text, key->choices);
  }
  case JS_KEY_STRING:
    if (strlen(text) >= JS_PATH_MAX)
      return js_error_set(err, JS_ERR_INPUT, "key '%s': value too long", key->name);
    strcpy(field, text);
    return JS_OK;
  }
  return js_error_set(err, JS_ERR_INPUT, "key '%s': unsupported type", key->name);
}

void js_key_format(const js_config *cfg, const js_key *key, char *buf, size_t len) {
  const char *field = (const char *)cfg + key->offset;
  switch (key->type) {
  case JS_KEY_MATERIAL:
    if (isnan(*(const double *)field)) {
      snprintf(buf, len, "grain");
      return;
    }
    /* fall through */
  case JS_KEY_DOUBLE:
    snprintf(buf, len, "%.17g", *(const double *)field);
    return;
  case JS_KEY_INT:
    snprintf(buf, len, "%d", *(const int *)field);
    return;
  case JS_KEY_LONG:
    snprintf(buf, len, "%ld", *(const long *)field);
    return;
  case JS_KEY_BOOL:
    snprintf(buf, len, "%s", *(const bool *)field ? "on" : "off");
    return;
  case JS_KEY_ENUM: {
    int idx = *(const int *)field;
    const char *c = key->choices;
    for (int i = 0; i < idx && c; i++) {
      c = strchr(c, '|');
      if (c) c++;
    }
    const char *bar = c ? strchr(c, '|') : NULL;
    snprintf(buf, len, "%.*s", c ? (int)(bar ? (size_t)(bar - c) : strlen(c)) : 1, c ? c : "?");
    return;
  }
  case JS_KEY_STRING:
    snprintf(buf, len, "%s", field);
    return;
  }
}

void js_config_defaults(js_config *cfg) {
  memset(cfg, 0, sizeof *cfg);
  size_t n_keys;
  const js_key *keys = js_keys(&n_keys);
  for (size_t i = 0; i < n_keys; i++) {
    js_error err;
    js_status st = js_key_set(cfg, &keys[i], keys[i].def, &err);
    (void)st; /* the table's defaults are checked by tests/test_scene.c */
  }
}

bool js_key_in(const js_key *key, js_keys_filter filter) {
  if (filter == JS_KEYS_ALL) return true;
  if (key->flags & JS_KEY_NO_RESULT) return false;
  return filter == JS_KEYS_PHYSICS || !(key->flags & JS_KEY_JET_ONLY);
}

char *js_config_text(const js_config *cfg, js_keys_filter filter) {
  size_t n_keys;
  const js_key *keys = js_keys(&n_keys);
  size_t cap = n_keys * 96 + 64, len = 0;
  char *text = malloc(cap);
  if (!text) return NULL;
  text[0] = '\0';
  for (size_t i = 0; i < n_keys; i++) {
    const char *name = keys[i].name;
    if (!js_key_in(&keys[i], filter)) continue;
    char value[JS_PATH_MAX + 32];
    js_key_format(cfg, &keys[i], value, sizeof value);
    size_t need = strlen(name) + strlen(value) + 5;
    if (len + need >= cap) {
      cap = 2 * (len + need);
      char *grown = realloc(text, cap);
      if (!grown) return free(text), NULL;
      text = grown;
    }
    len += (size_t)snprintf(text + len, cap - len, "%s = %s\n", name, value);
  }
  return text;
}

static double inherit(double wall, double grain) { return isnan(wall) ? grain : wall; }

js_material js_config_wall_material(const js_config *cfg) {
  const js_material *g = &cfg->grain.mat, *w = &cfg->wall;
  js_material m = {
      .youngs_modulus = inherit(w->youngs_modulus, g->youngs_modulus),
      .poisson_ratio = inherit(w->poisson_ratio, g->poisson_ratio),
      .restitution = inherit(w->restitution, g->restitution),
      .friction = inherit(w->friction, g->friction),
      .rolling_friction = inherit(w->rolling_friction, g->rolling_friction),
      .cohesion = inherit(w->cohesion, g->cohesion),
  };
  return m;
}

js_material js_config_ball_material(const js_config *cfg) {
  js_material m = js_config_wall_material(cfg);
  m.friction = inherit(cfg->ball.friction, cfg->grain.mat.friction);
  m.rolling_friction = inherit(cfg->ball.rolling_friction, cfg->grain.mat.rolling_friction);
  return m;
}

js_status js_config_fingerprint(const js_config *cfg, js_keys_filter filter, const char *tag,
                                unsigned long long *hash, js_error *err) {
  char *keys = js_config_text(cfg, filter);
  if (!keys) return js_error_set(err, JS_ERR_NOMEM, "out of memory");
  /* FNV-1a runs on: the text and the tag hash as their concatenation does */
  *hash =
      js_fnv1a(js_fnv1a(JS_FNV_START, keys, (unsigned long)strlen(keys)), tag, (unsigned long)strlen(tag));
  free(keys);
  return JS_OK;
}
