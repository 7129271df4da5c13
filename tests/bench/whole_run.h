#pragma once
/* The bench's whole-run row (`make bench BENCH_ONLY=whole`): what a user waits for, jetsim's
 * whole process on a scene against LIGGGHTS 3.8 running the same protocol from the same grains. */

/* scene: a process scene (studies/scenes/quick.scene); dir: where the files go. */
void bench_whole_run(const char *scene, const char *dir, int rounds);
