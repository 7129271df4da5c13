#pragma once
/* Starting another program: fork and exec with an argv, never a shell. The one place where
 * jetsim's tools and jetsweep start children (gnuplot, the engine, the Slurm commands). */

#include <stdbool.h>
#include <sys/resource.h>
#include <sys/types.h>

typedef struct {
  char *const *argv;    /* NULL-terminated; argv[0] is the program */
  char *const *env;     /* extra "KEY=VALUE" entries, NULL-terminated, or NULL */
  int out_fd;           /* the child's stdout and stderr, or -1 to keep the parent's */
  bool search_path;     /* look argv[0] up in PATH (execvp) instead of taking it as a path */
  bool die_with_parent; /* SIGTERM to the child when the parent dies (Linux PR_SET_PDEATHSIG) */
} js_child;

/* Forks and execs. In the child every descriptor but 0, 1, 2 is closed, SIGINT and SIGTERM
 * are back to their defaults (an ignored signal stays ignored across exec), and a child that
 * cannot exec writes one line on its stderr and exits 127. Returns the child's pid, or -1
 * when fork fails (errno says why). */
pid_t js_spawn(const js_child *child);

/* Waits for pid (retrying on EINTR); returns its exit status, 128 + the signal that ended it,
 * or -1 when it cannot be waited for. ru (may be NULL) receives its resource usage. */
int js_wait(pid_t pid, struct rusage *ru);

/* Runs argv[0] (searched in PATH) and waits; returns its exit status, or -1 when it could not
 * be started or was ended by a signal. */
int js_run_program(char *const argv[]);

/* Makes this program's OpenMP threads wait passively: when OMP_WAIT_POLICY is not set, sets it
 * to passive and executes /proc/self/exe again with argv (libgomp reads the variable only when
 * it is loaded). Returns without effect when the variable is set (by the user, or by this call
 * before the exec) or when the exec fails. Why: see spawn.c. */
void js_exec_waiting_passively(char **argv);
