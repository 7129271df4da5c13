#include "study.h"

#include <ctype.h>
#include <errno.h>
#include <ini.h>
#include <libgen.h>
#include <math.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "jetsim.h"

typedef struct {
  sw_study *study;
  js_ini_file *rd;
  js_error *err;
  int failed;
} ctx;

static int fail(ctx *c, const char *fmt, const char *a, const char *b) {
  char msg[1200];
  snprintf(msg, sizeof msg, fmt, a, b);
  js_error_set(c->err, JS_ERR_INPUT, "%s:%d: %.900s", c->study->path, c->rd->line, msg);
  c->failed = 1;
  return 1;
}

/* A number in its shortest round-trip text form (so that 1e8 and 100000000 give the same id,
 * and 0.005 stays 0.005). */
static int canonical_number(const char *text, char out[64]) {
  char *end;
  errno = 0;
  double v = strtod(text, &end);
  while (*end == ' ' || *end == '\t') end++;
  if (end == text || *end || errno == ERANGE || !isfinite(v)) return 0;
  char full[64];
  snprintf(full, sizeof full, "%.17g", v);
  bool exponent = strchr(full, 'e') != NULL; /* keep the notation: 1500 stays 1500, not 1.5e+03 */
  for (int digits = 1; digits <= 17; digits++) {
    snprintf(out, 64, "%.*g", digits, v);
    if (strtod(out, NULL) == v && (exponent || !strchr(out, 'e'))) return 1;
  }
  snprintf(out, 64, "%s", full);
  return 1;
}

/* Splits a value list: `a, b, c`, `linspace(a, b, n)` or `logspace(a, b, n)`. */
static int parse_values(ctx *c, const char *key, const char *text, sw_axis *axis) {
  axis->values = malloc(SW_MAX_VALUES * sizeof *axis->values);
  if (!axis->values) return fail(c, "out of memory%s%s", "", "");
  axis->n = 0;
  while (isspace((unsigned char)*text)) text++;
  int log = !strncmp(text, "logspace(", 9), lin = !strncmp(text, "linspace(", 9);
  if (log || lin) {
    const js_key *k = js_key_find(key);
    const bool whole = k && (k->type == JS_KEY_INT || k->type == JS_KEY_LONG);
    double a, b;
    int n;
    char tail;
    if (sscanf(text + 9, " %lf , %lf , %d ) %c", &a, &b, &n, &tail) != 3 || n < 1 || n > SW_MAX_VALUES)
      return fail(c, "key '%s': expected %s(a, b, n) with 1 <= n <= 1024", key,
                  log ? "logspace" : "linspace");
    if (log && !(a > 0 && b > 0)) return fail(c, "key '%s': logspace needs a, b > 0%s", key, "");
    for (int i = 0; i < n; i++) {
      double f = n == 1 ? 0.0 : (double)i / (n - 1);
      double v = log ? exp(log10(a) * M_LN10 * (1 - f) + log10(b) * M_LN10 * f) : a + (b - a) * f;
      if (i == 0) v = a; /* both ends are exact */
      if (i == n - 1) v = b;
      if (whole && fabs(v - round(v)) <= 1e-9 * fmax(1.0, fabs(v)))
        v = round(v); /* a whole-number key: 15.000000000000002 is 15 */
      snprintf(axis->values[axis->n++], 64, "%.17g", v);
    }
    return 0;
  }
  char buf[SW_TEXT];
  snprintf(buf, sizeof buf, "%s", text);
  if (!strncmp(buf, "list(", 5)) {
    char *close = strrchr(buf, ')');
    if (!close) return fail(c, "key '%s': list( without ')'%s", key, "");
    *close = '\0';
    memmove(buf, buf + 5, strlen(buf + 5) + 1);
  }
  for (char *tok = strtok(buf, ","); tok; tok = strtok(NULL, ",")) {
    while (isspace((unsigned char)*tok)) tok++;
    char *e = tok + strlen(tok);
    while (e > tok && isspace((unsigned char)e[-1])) *--e = '\0';
    if (!*tok) return fail(c, "key '%s': empty value in the list%s", key, "");
    if (axis->n == SW_MAX_VALUES) return fail(c, "key '%s': more than 1024 values%s", key, "");
    char num[64];
    if (canonical_number(tok, num))
      strcpy(axis->values[axis->n++], num);
    else
      snprintf(axis->values[axis->n++], 64, "%s", tok);
  }
  if (axis->n == 0) return fail(c, "key '%s': no values%s", key, "");
  return 0;
}

/* Whether positions i and j of the study's axis a (of a zip group: of every axis of its group)
 * hold the same values: one point made twice. */
static bool same_values(const sw_study *s, int a, int i, int j) {
  for (int b = 0; b < s->n_axes; b++) {
    bool member = b == a || (s->axes[a].group[0] && !strcmp(s->axes[a].group, s->axes[b].group));
    if (member && strcmp(s->axes[b].values[i], s->axes[b].values[j]) != 0) return false;
  }
  return true;
}

/* No axis lists one value twice (numbers are canonical: 1000 and 1e3 are one value), and no zip
 * group one combination twice: each would make the same point twice. */
static js_status check_distinct(const sw_study *s, js_error *err) {
  for (int a = 0; a < s->n_axes; a++)
    for (int i = 0; i < s->axes[a].n; i++)
      for (int j = 0; j < i; j++)
        if (same_values(s, a, i, j))
          return js_error_set(err, JS_ERR_INPUT, "%s: key '%s': the value %s is listed twice%s%s%s", s->path,
                              s->axes[a].key, s->axes[a].values[i], s->axes[a].group[0] ? " in [zip." : "",
                              s->axes[a].group,
                              s->axes[a].group[0] ? "] with the same values of its other keys" : "");
  return JS_OK;
}

/* Resolves a scene key or alias; checks every value with the engine's own table. */
static int scene_key(ctx *c, const char *name, char full[128]) {
  const js_key *k = js_key_find(name);
  if (!k) {
    char hint[300];
    js_key_suggest(name, hint, sizeof hint);
    return fail(c, "unknown scene key '%s'%s (see `jetsim keys`)", name, hint);
  }
  snprintf(full, 128, "%s", k->name);
  return 0;
}

static int check_value(ctx *c, const char *key, const char *value) {
  js_config cfg;
  js_config_defaults(&cfg);
  js_error e;
  if (js_key_set(&cfg, js_key_find(key), value, &e) != JS_OK) return fail(c, "%s%s", e.msg, "");
  return 0;
}

static int on_key(void *user, const char *section, const char *name, const char *value) {
  ctx *c = user;
  if (c->failed) return 1;
  sw_study *s = c->study;
  if (!strcmp(section, "study")) {
    if ((!strcmp(name, "name") && s->name[0]) || (!strcmp(name, "scene") && s->scene[0]))
      return fail(c, "key 'study.%s' given twice%s", name, "");
    if (!strcmp(name, "name"))
      snprintf(s->name, sizeof s->name, "%s", value);
    else if (!strcmp(name, "scene")) {
      s->scene_line = c->rd->line;
      char dir[SW_TEXT];
      snprintf(dir, sizeof dir, "%s", s->path);
      if (value[0] == '/')
        snprintf(s->scene, sizeof s->scene, "%s", value);
      else
        snprintf(s->scene, sizeof s->scene, "%s/%s", dirname(dir), value);
    } else if (!strcmp(name, "replicates")) {
      char *end;
      long r = strtol(value, &end, 10);
      if (*end || r < 1 || r > 1000)
        return fail(c, "key 'study.replicates': '%s' is not 1..1000%s", value, "");
      s->replicates = (int)r;
    } else
      return fail(c, "unknown key 'study.%s'%s", name, "");
    return 1;
  }
  if (!strcmp(section, "fit")) {
    if (strcmp(name, "beta") != 0) return fail(c, "unknown key 'fit.%s'%s", name, "");
    if (!strcmp(value, "on"))
      s->fit_beta = true;
    else if (!strcmp(value, "off"))
      s->fit_beta = false;
    else
      return fail(c, "key 'fit.beta': '%s' is not on/off%s", value, "");
    return 1;
  }
  char full[128];
  if (!strcmp(section, "fixed")) {
    if (scene_key(c, name, full) || check_value(c, full, value)) return 1;
    for (int f = 0; f < s->n_fixed; f++)
      if (!strcmp(s->fixed[f][0], full)) return fail(c, "key '%s' is fixed twice%s", full, "");
    if (s->n_fixed == SW_MAX_AXES) return fail(c, "too many [fixed] keys%s%s", "", "");
    snprintf(s->fixed[s->n_fixed][0], 128, "%s", full);
    char num[64];
    snprintf(s->fixed[s->n_fixed][1], 128, "%s", canonical_number(value, num) ? num : value);
    s->n_fixed++;
    return 1;
  }
  if (!strcmp(section, "reference")) {
    if (scene_key(c, name, full)) return 1;
    char num[64];
    const char *v = canonical_number(value, num) ? num : value;
    for (int a = 0; a < s->n_axes; a++)
      if (s->axes[a].vary && !strcmp(s->axes[a].key, full)) {
        for (int k = 0; k < s->axes[a].n; k++)
          if (!strcmp(s->axes[a].values[k], v)) return s->axes[a].reference = k, 1;
        return fail(c, "[reference] %s = %s: not one of its [vary] values", full, value);
      }
    return fail(c, "[reference] %s: not a [vary] key above%s", full, "");
  }
  int zip = !strncmp(section, "zip.", 4) && section[4], vary = !strcmp(section, "vary");
  if (strcmp(section, "sweep") != 0 && !zip && !vary) return fail(c, "unknown section [%s]%s", section, "");
  if (scene_key(c, name, full)) return 1;
  if (s->n_axes == SW_MAX_AXES) return fail(c, "too many swept keys%s%s", "", "");
  for (int a = 0; a < s->n_axes; a++)
    if (!strcmp(s->axes[a].key, full)) return fail(c, "key '%s' is swept twice%s", full, "");
  sw_axis *axis = &s->axes[s->n_axes];
  memset(axis, 0, sizeof *axis);
  snprintf(axis->key, sizeof axis->key, "%s", full);
  snprintf(axis->group, sizeof axis->group, "%s", zip ? section + 4 : "");
  axis->vary = vary;
  s->n_axes++;
  if (parse_values(c, full, value, axis)) return 1;
  for (int v = 0; v < axis->n; v++)
    if (check_value(c, full, axis->values[v])) return 1;
  return 1;
}

static js_status load(sw_study *study, const char *path, js_error *err) {
  memset(study, 0, sizeof *study);
  study->replicates = 1;
  study->fit_beta = true;
  snprintf(study->path, sizeof study->path, "%s", path);
  struct stat sb;
  /* a path the user gave that names no study file is bad input (exit 2), not an I/O failure */
  if (stat(path, &sb) != 0)
    return js_error_set(err, JS_ERR_INPUT, "%s: cannot open the study file: %s", path, strerror(errno));
  if (!S_ISREG(sb.st_mode))
    return js_error_set(err, JS_ERR_INPUT, "%s: not a study file (a directory?)", path);
  FILE *f = fopen(path, "r");
  if (!f) return js_error_set(err, JS_ERR_IO, "%s: cannot open study file: %s", path, strerror(errno));
  js_ini_file rd = {.file = f};
  ctx c = {study, &rd, err, 0};
  js_status st = js_ini_parse_file(&rd, on_key, &c, &c.failed, path, err);
  fclose(f);
  if (st != JS_OK) return st;
  if (!study->name[0]) return js_error_set(err, JS_ERR_INPUT, "%s: [study] name is missing", path);
  for (const char *p = study->name; *p; p++)
    if (!isalnum((unsigned char)*p) && *p != '-' && *p != '_')
      return js_error_set(err, JS_ERR_INPUT, "%s: study.name '%s': use letters, digits, '-' and '_'", path,
                          study->name);
  if (!study->scene[0]) return js_error_set(err, JS_ERR_INPUT, "%s: [study] scene is missing", path);
  for (int a = 0; a < study->n_axes; a++)
    for (int f = 0; f < study->n_fixed; f++)
      if (!strcmp(study->axes[a].key, study->fixed[f][0]))
        return js_error_set(err, JS_ERR_INPUT, "%s: key '%s' is both fixed and swept", path,
                            study->axes[a].key);
  /* a zip group's keys advance together: equal lengths */
  js_status distinct = JS_OK;
  for (int a = 0; a < study->n_axes; a++)
    for (int b = a + 1; b < study->n_axes; b++)
      if (study->axes[a].group[0] && !strcmp(study->axes[a].group, study->axes[b].group) &&
          study->axes[a].n != study->axes[b].n)
        return js_error_set(err, JS_ERR_INPUT, "%s: [zip.%s]: '%s' has %d values, '%s' %d", path,
                            study->axes[a].group, study->axes[a].key, study->axes[a].n, study->axes[b].key,
                            study->axes[b].n);
  distinct = check_distinct(study, err);
  return distinct;
}

/* Loads the study; on failure frees what was allocated (the axes' values). */
js_status sw_study_load(sw_study *study, const char *path, js_error *err) {
  js_status st = load(study, path, err);
  if (st != JS_OK) sw_study_free(study);
  return st;
}

void sw_study_free(sw_study *study) {
  for (int a = 0; a < study->n_axes; a++) free(study->axes[a].values);
  study->n_axes = 0;
}

typedef struct {
  char key[128];
  const char *value;
} kv;

static int cmp_kv(const void *a, const void *b) { return strcmp(((const kv *)a)->key, ((const kv *)b)->key); }

static js_status read_all(const char *path, char **out, long *len, js_error *err) {
  FILE *f = fopen(path, "rb");
  /* the scene a study names: a missing one is bad input (exit 2) */
  if (!f) return js_error_set(err, JS_ERR_INPUT, "%s: cannot open the scene file: %s", path, strerror(errno));
  struct stat st;
  /* a directory opens too, and its "size" is no file's (found by fuzzing: scene = scenes/) */
  if (fstat(fileno(f), &st) != 0 || !S_ISREG(st.st_mode)) {
    fclose(f);
    return js_error_set(err, JS_ERR_INPUT, "%s: the scene is not a regular file", path);
  }
  *len = (long)st.st_size;
  *out = malloc((size_t)*len + 1);
  if (!*out || fread(*out, 1, (size_t)*len, f) != (size_t)*len) {
    fclose(f);
    free(*out);
    return js_error_set(err, JS_ERR_IO, "%s: cannot read scene file", path);
  }
  fclose(f);
  return JS_OK;
}

/* The study's dimensions: each grid axis, and each zip group once (its first axis stands for
 * it); the [vary] keys are one more, the base point and then each other value alone. */
typedef struct {
  int axis[SW_MAX_AXES], n; /* the axis standing for each dimension */
  int n_vary;               /* the [vary] values beyond the base ones */
  bool has_vary;
} dimensions;

static dimensions dimensions_of(const sw_study *study) {
  dimensions dims = {.n = 0};
  for (int a = 0; a < study->n_axes; a++) {
    if (study->axes[a].vary) {
      dims.n_vary += study->axes[a].n - 1;
      dims.has_vary = true;
      continue;
    }
    int first = 1;
    for (int b = 0; b < a && study->axes[a].group[0]; b++)
      if (!strcmp(study->axes[a].group, study->axes[b].group)) first = 0;
    if (first) dims.axis[dims.n++] = a;
  }
  return dims;
}

/* The key = value items of point p (the fixed keys, each axis at its index, the replicate's seed
 * into seed), into items; returns their count. *replicate: the point's. */
static int point_items(const sw_study *study, const dimensions *dims, long p, kv *items, char seed[32],
                       int *replicate) {
  /* mixed-radix counter over the dimensions, replicates last (fastest) */
  long rest = p;
  int index[SW_MAX_AXES] = {0};
  *replicate = (int)(rest % study->replicates);
  rest /= study->replicates;
  int vary_entry = dims->has_vary ? (int)(rest % (1 + dims->n_vary)) : 0; /* 0: the base */
  if (dims->has_vary) rest /= 1 + dims->n_vary;
  for (int d = dims->n - 1; d >= 0; d--) {
    int n = study->axes[dims->axis[d]].n;
    index[d] = (int)(rest % n);
    rest /= n;
  }
  int k = 0;
  for (int f = 0; f < study->n_fixed; f++) {
    snprintf(items[k].key, 128, "%s", study->fixed[f][0]);
    items[k++].value = study->fixed[f][1];
  }
  for (int a = 0, seen = 0; a < study->n_axes; a++) {
    if (study->axes[a].vary) {
      int n = study->axes[a].n - 1,
          value = vary_entry > seen && vary_entry <= seen + n ? vary_entry - seen : 0;
      seen += n;
      snprintf(items[k].key, 128, "%s", study->axes[a].key);
      items[k++].value = study->axes[a].values[value];
      continue;
    }
    int d = 0;
    for (; d < dims->n; d++)
      if (dims->axis[d] == a ||
          (study->axes[a].group[0] && !strcmp(study->axes[dims->axis[d]].group, study->axes[a].group)))
        break;
    snprintf(items[k].key, 128, "%s", study->axes[a].key);
    items[k++].value = study->axes[a].values[index[d]];
  }
  /* replicates: a seed derived from the point, unless the study sets init.seed itself */
  bool has_seed = false;
  for (int i = 0; i < k; i++) has_seed |= !strcmp(items[i].key, "init.seed");
  if (study->replicates > 1 && !has_seed) {
    unsigned long long h = JS_FNV_START;
    for (int i = 0; i < k; i++) {
      h = js_fnv1a(h, items[i].key, (unsigned long)strlen(items[i].key));
      h = js_fnv1a(h, items[i].value, (unsigned long)strlen(items[i].value));
    }
    snprintf(seed, 32, "%llu", (h + (unsigned long long)*replicate) % 4294967296ULL);
    snprintf(items[k].key, 128, "init.seed");
    items[k++].value = seed;
  }
  return k;
}

/* The point's canonical text ("key=value" lines, keys sorted; malloc'd), or NULL when out of
 * memory. Sorts items. */
static char *canonical_text(kv *items, int k) {
  qsort(items, (size_t)k, sizeof items[0], cmp_kv);
  size_t cap = 64;
  for (int i = 0; i < k; i++) cap += strlen(items[i].key) + strlen(items[i].value) + 2;
  char *text = malloc(cap), *w = text;
  if (!text) return NULL;
  *w = '\0';
  for (int i = 0; i < k; i++) w += sprintf(w, "%s=%s\n", items[i].key, items[i].value);
  return text;
}

js_status sw_study_expand(const sw_study *study, sw_point **points, int *n_points, js_error *err) {
  const dimensions dims = dimensions_of(study);
  enum { MAX_POINTS = 100000 };
  long total = study->replicates * (dims.has_vary ? 1 + dims.n_vary : 1);
  for (int d = 0; d < dims.n && total <= MAX_POINTS; d++) total *= study->axes[dims.axis[d]].n;
  /* stops multiplying past the bound: 7 axes of 1,024 values would overflow a long */
  if (total > MAX_POINTS) return js_error_set(err, JS_ERR_INPUT, "%s: more than 100,000 points", study->path);
  char *scene_text = NULL;
  long scene_len = 0;
  js_status st = read_all(study->scene, &scene_text, &scene_len, err);
  if (st != JS_OK) {
    js_error_prefix(err, "%s:%d: study.scene", study->path, study->scene_line);
    return st;
  }
  unsigned long long scene_hash = js_fnv1a(JS_FNV_START, scene_text, (unsigned long)scene_len);
  free(scene_text);
  sw_point *pts = calloc((size_t)total, sizeof *pts);
  if (!pts) return js_error_set(err, JS_ERR_NOMEM, "out of memory");
  for (long p = 0; p < total; p++) {
    kv items[2 * SW_MAX_AXES];
    char seed[32];
    int replicate;
    int k = point_items(study, &dims, p, items, seed, &replicate);
    char *text = canonical_text(items, k);
    if (!text) {
      sw_points_free(pts, (int)p);
      return js_error_set(err, JS_ERR_NOMEM, "out of memory");
    }
    pts[p].canonical = text;
    pts[p].replicate = replicate;
    unsigned long long h = js_fnv1a(JS_FNV_START, text, (unsigned long)strlen(text));
    h = js_fnv1a(h, &replicate, sizeof replicate);
    h = js_fnv1a(h, &scene_hash, sizeof scene_hash);
    char point_hash[17];
    snprintf(point_hash, sizeof point_hash, "%016llx", h);
    sw_run_id(point_hash, study->name, pts[p].id);
  }
  *points = pts;
  *n_points = (int)total;
  return JS_OK;
}

void sw_run_id(const char *point_hash, const char *study, char id[17]) {
  unsigned long long h = js_fnv1a(JS_FNV_START, point_hash, (unsigned long)strlen(point_hash));
  h = js_fnv1a(h, "\n", 1);
  h = js_fnv1a(h, study, (unsigned long)strlen(study));
  snprintf(id, 17, "%016llx", h);
}

void sw_points_free(sw_point *points, int n_points) {
  for (int i = 0; i < n_points; i++) free(points[i].canonical);
  free(points);
}

js_status sw_study_check_points(const sw_study *s, const sw_point *points, int n, js_error *err) {
  for (int k = 0; k < n; k++) {
    if (k > 0 && points[k].replicate != 0) continue; /* a replicate has its point's keys */
    const char *sets[SW_MAX_AXES * 2 + 8];
    char *text = strdup(points[k].canonical);
    if (!text) return js_error_set(err, JS_ERR_NOMEM, "out of memory checking the points of %s", s->path);
    int n_sets = 0;
    for (char *line = strtok(text, "\n"); line && n_sets < (int)(sizeof sets / sizeof sets[0]);
         line = strtok(NULL, "\n"))
      sets[n_sets++] = line;
    js_scene scene;
    js_error e = {0};
    js_status opened = js_scene_open(&scene, s->scene, sets, n_sets, &e);
    free(text);
    if (opened != JS_OK) {
      char one_line[2048];
      snprintf(one_line, sizeof one_line, "%s", points[k].canonical);
      for (char *p = one_line; *p; p++)
        if (*p == '\n') *p = p[1] ? ' ' : '\0';
      return js_error_set(err, e.status, "%s: point %s (%s): %s", s->path, points[k].id, one_line, e.msg);
    }
    js_scene_free(&scene);
  }
  return JS_OK;
}
