#pragma once
/* FNV-1a, 64 bits (Fowler, Noll, Vo): the names of prepared states (process.c) and the ids of
 * a study's runs (runner/study.c). Not cryptographic; stable across machines and versions. */

#define JS_FNV_START 1469598103934665603ULL

/* The hash of len bytes at data, continuing from h (start with JS_FNV_START). */
static inline unsigned long long js_fnv1a(unsigned long long h, const void *data, unsigned long len) {
  const unsigned char *p = data;
  for (unsigned long i = 0; i < len; i++) h = (h ^ p[i]) * 1099511628211ULL;
  return h;
}
