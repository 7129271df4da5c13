#pragma once
/* Running another program (gnuplot): fork/exec with an argv, never a shell. */

/* Runs argv[0] (searched in PATH) with argv and waits; returns its exit status, or -1 when it
 * could not be started or was killed. */
int js_run_program(char *const argv[]);
