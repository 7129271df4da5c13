#pragma once
/* The engine's version: in run.h5 (jetsim_version), `jetsim --version`, and the fingerprint of
 * a prepared state in process.cache_dir (a state written by another version is not reused).
 * 0.2.0: the overlap press, the stored compression and the early-V_jet rule (the process
 * state in checkpoints grew). 0.3.0: the fall ends at rest, the ball starts clear of every
 * grain, each stage's cost is recorded (the process state grew again). 0.4.0: run ids with
 * the study's name, database schema 5, RFC 4180 CSV (the engine's arithmetic unchanged).
 * 0.4.1: threads wait passively; run.h5 records threads and wait policy (arithmetic unchanged).
 * 0.5.0: CDT rolling torque without its part along the normal, the forces re-evaluated after the
 * release's -V0, no spring advance at a run's first evaluation; output.release_state and
 * process.start = release. 0.6.0: a smooth ball, the servo through the fall, press.hold_max_time.
 * 0.6.1: fall.max_time (a fall still moving ends there; the process state grew). 0.6.2:
 * init.mode = pour; the process's ball is absent from t = 0 (not only from the first step).
 * 0.6.3: jetsweep lists points by their values (the engine's arithmetic unchanged). 0.7.0:
 * settle.share_dir, one settled pile per geometry and seed for a study's points (a new key:
 * checkpoints of 0.6.x do not resume). 0.8.0: grain-grain contacts in vector batches,
 * numerics.batch (the same bits; the key is not part of a checkpoint's fingerprint, so
 * checkpoints of 0.7.0 resume). 0.9.0: the preparation's own time step and damping velocity
 * (numerics.preparation_*), the ball starting 0.05 D above the pile, shared piles with their contact
 * histories, sealed checkpoints (checkpoints of 0.8.0 do not resume: new keys, and no seal). */
#define JS_VERSION "0.11.0"
