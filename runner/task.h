#pragma once
/* The body of one Slurm array task (runner/task.c). */

/* Runs the engine for the run of this task's index in manifest; returns the exit status. */
int sw_task_main(const char *manifest);
