#pragma once
/* The one table of scene keys (key_table.c): name, alias, unit, type, default, range, help. Parsing,
 * validation, `jetsim keys`, the HDF5 key attributes and --help all read this table (keys.c). */

#include <stdbool.h>
#include <stddef.h>

#include "config.h"
#include "error.h"

typedef enum {
  JS_KEY_DOUBLE,
  JS_KEY_INT,
  JS_KEY_LONG,
  JS_KEY_BOOL,
  JS_KEY_ENUM,     /* int field; choices in `choices`, '|' separated, value = index */
  JS_KEY_STRING,   /* char[JS_PATH_MAX] field */
  JS_KEY_MATERIAL, /* double field, or "grain" (stored as NaN) */
} js_key_type;

typedef struct {
  const char *name;  /* "section.key" */
  const char *alias; /* short name, or NULL */
  js_key_type type;
  const char *unit;
  const char *def;      /* default, as it would be written in a scene */
  double lo, hi;        /* allowed range for numbers */
  int lo_open, hi_open; /* 1: bound excluded */
  const char *choices;  /* JS_KEY_ENUM */
  size_t offset;        /* into js_config */
  const char *help;
  unsigned flags; /* JS_KEY_NO_RESULT, JS_KEY_JET_ONLY, JS_KEY_PER_POINT */
} js_key;

/* What a key is to the fingerprints and the shared pile, stated in the key's own row. */
enum {
  /* changes no bit of a result (output.*, run.time, numerics.batch*): in no fingerprint, so a
   * resume may change it */
  JS_KEY_NO_RESULT = 1u << 0,
  /* read only after the preparation (the fall, the jet, the jet's step): not in the prepared
   * state's fingerprint, so runs that differ in it share a prepared state */
  JS_KEY_JET_ONLY = 1u << 1,
  /* not read by the settle of a shared pile (the material, the press, what comes after): points
   * that differ in it start from one shared pile (share.h) */
  JS_KEY_PER_POINT = 1u << 2,
};

/* The table and its length. */
const js_key *js_keys(size_t *n_keys);

/* Finds a key by "section.key" or alias; NULL if unknown. */
const js_key *js_key_find(const char *name);

/* For a name that is no key: the key it most likely misspells, as text for a message
 * ("; did you mean grain.friction?"), or "" when none is close. Close: an edit distance of at
 * most a quarter of the name (at least 1) to a key's name or alias, or to the last part of a
 * key's name ("friction" for grain.friction). */
void js_key_suggest(const char *name, char *buf, size_t len);

/* Parses text into the key's field of cfg, checking type and range. On failure fills err
 * with a message naming the key and the value (no file/line: the caller adds them). */
js_status js_key_set(js_config *cfg, const js_key *key, const char *text, js_error *err);

/* Writes the key's current value in cfg as scene text (round-trip for doubles). */
void js_key_format(const js_config *cfg, const js_key *key, char *buf, size_t len);

typedef enum {
  JS_KEYS_ALL,         /* every key */
  JS_KEYS_PHYSICS,     /* all but run.time, output.* and numerics.batch (which changes no result): what
                        * a resumed run must share */
  JS_KEYS_PREPARATION, /* what fill, settle, press and hold depend on: the physics keys but
                        * process.height, process.cache_dir, fall.*, jet.*, numerics.dt_fraction and
                        * numerics.damping_velocity (the jet's step) */
} js_keys_filter;

/* Whether a key belongs to the filter's set. */
bool js_key_in(const js_key *key, js_keys_filter filter);

/* The keys of the filter's set as "name = value" lines, in table order. Caller frees; NULL
 * if out of memory. */
char *js_config_text(const js_config *cfg, js_keys_filter filter);

/* The FNV-1a hash (hash.h) of js_config_text(cfg, filter) followed by tag: the name of a file
 * made from those keys (a prepared state, a shared pile), with the tag saying by which version
 * and in which format. JS_ERR_NOMEM when the text cannot be made. */
js_status js_config_fingerprint(const js_config *cfg, js_keys_filter filter, const char *tag,
                                unsigned long long *hash, js_error *err);

/* Fills cfg with every key's default. */
void js_config_defaults(js_config *cfg);
