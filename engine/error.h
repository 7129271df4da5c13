#pragma once
/* Status codes and the caller-owned error record every fallible engine function fills.
 * The numeric values are the process exit statuses `jetsim` promises (README.md). */

#include <stddef.h>

typedef enum {
  JS_OK = 0,
  JS_ERR_INPUT = 2,   /* bad scene, bad key, bad value, bad command line */
  JS_ERR_NUMERIC = 3, /* a numerical guard stopped the run */
  JS_ERR_IO = 4,      /* a file could not be read or written */
  JS_ERR_NOMEM = 5,   /* an allocation failed */
} js_status;

typedef struct {
  js_status status;
  char msg[1024];
} js_error;

/* Sets err (if not NULL) to status with a printf-style message; returns status so that
 * callers can write `return js_error_set(err, JS_ERR_INPUT, "...")`. */
js_status js_error_set(js_error *err, js_status status, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));

/* Prepends "prefix: " to an already set message (e.g. a file name). */
void js_error_prefix(js_error *err, const char *fmt, ...) __attribute__((format(printf, 2, 3)));

/* path as the program resolves it, for a message (the working directory before a relative one). */
void js_path_as_resolved(const char *path, char *out, size_t len);

/* JS_ASSERT(c): an invariant the code relies on, checked in the debug build (-DJS_DEBUG, as
 * `make asan` builds the tests) and compiled away otherwise. A failure is a bug in jetsim,
 * never bad input (input is refused with a status): it names the condition, file and line,
 * and aborts. */
#ifdef JS_DEBUG
#define JS_ASSERT(c) ((c) ? (void)0 : js_assert_fail(#c, __FILE__, __LINE__))
#else
#define JS_ASSERT(c) ((void)0)
#endif
_Noreturn void js_assert_fail(const char *condition, const char *file, int line);

/* 64-byte aligned, zero-filled allocation (hot arrays); NULL on failure. Free with free(). */
void *js_alloc(size_t n_bytes);
