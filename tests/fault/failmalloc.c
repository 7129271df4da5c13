/* Allocation-failure injection for the runner's tests, after SQLite's fault.c: preloaded into
 * jetsweep (LD_PRELOAD), it lets the first FAIL_MALLOC_AFTER allocations succeed and fails
 * every later one with ENOMEM, so that each allocation site of a command can be made to fail
 * in turn. Only malloc, calloc and realloc are wrapped (glibc's strdup, stdio and SQLite's
 * default allocator go through them). With FAIL_MALLOC_COUNT=FILE it writes there, at exit,
 * how many allocations the process made: the range a test has to cover. */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>

extern void *__libc_malloc(size_t size);
extern void *__libc_calloc(size_t n, size_t size);
extern void *__libc_realloc(void *p, size_t size);

static long allowed = -2; /* -2: not read yet; -1: no limit */
static long used;

static int may_allocate(void) {
  if (allowed == -2) {
    const char *env = getenv("FAIL_MALLOC_AFTER");
    allowed = env ? atol(env) : -1;
  }
  if (allowed < 0 || used < allowed) return used++, 1;
  errno = ENOMEM;
  return 0;
}

void *malloc(size_t size) { return may_allocate() ? __libc_malloc(size) : NULL; }
void *calloc(size_t n, size_t size) { return may_allocate() ? __libc_calloc(n, size) : NULL; }
void *realloc(void *p, size_t size) { return may_allocate() ? __libc_realloc(p, size) : NULL; }

__attribute__((destructor)) static void report(void) {
  const char *path = getenv("FAIL_MALLOC_COUNT");
  if (!path) return;
  FILE *f = fopen(path, "w");
  if (f) fprintf(f, "%ld\n", used), fclose(f);
}
