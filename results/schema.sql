-- jetsweep's results database (results/results.db), schema version 8 (PRAGMA user_version;
-- runner/db.c migrates older files).
-- Written only by jetsweep (one writer, WAL); engines never open it.

CREATE TABLE studies (
  id INTEGER PRIMARY KEY,
  name TEXT NOT NULL UNIQUE,
  file TEXT NOT NULL,           -- the study file
  scene TEXT NOT NULL,          -- the scene file it uses
  created REAL NOT NULL         -- unix time
);

CREATE TABLE runs (
  id TEXT PRIMARY KEY,          -- hash of the study's name and of the canonical point, replicate, scene bytes
  study_id INTEGER NOT NULL REFERENCES studies(id),
  point TEXT NOT NULL,          -- canonical overrides, "key=value" lines, keys sorted
  replicate INTEGER NOT NULL,
  status TEXT NOT NULL CHECK (status IN ('pending', 'running', 'done', 'failed', 'interrupted')),
  attempts INTEGER NOT NULL DEFAULT 0,
  pid INTEGER, host TEXT, lease_start REAL,   -- the lease of a running run: runner pid, its start
                                              -- time (clock ticks since boot), its host
  heartbeat REAL,               -- unix time the leasing runner last said it is alive
  backend TEXT NOT NULL DEFAULT 'local' CHECK (backend IN ('local', 'slurm')),
  slurm_job INTEGER, slurm_task INTEGER,      -- the Slurm array job and task running it
  started REAL, finished REAL, wall_s REAL, cpu_s REAL,
  exit_code INTEGER,
  failure TEXT CHECK (failure IS NULL OR failure IN ('input', 'numerical', 'io', 'crash', 'timeout', 'artifact')),
  error TEXT,                   -- the engine's last stderr lines
  artifact TEXT,                -- results/<study>/<run id>/run.h5
  engine_version TEXT
);
CREATE INDEX runs_by_study ON runs(study_id, status);

CREATE TABLE params (           -- every override of a run, typed for SQL
  run_id TEXT NOT NULL REFERENCES runs(id),
  key TEXT NOT NULL,
  value_real REAL,              -- the number, or NULL for text
  value_text TEXT NOT NULL,
  PRIMARY KEY (run_id, key)
);

-- BEGIN results (generated from engine/result_table.c)
-- One row per done run; its columns are the rows of engine/result_table.c, in their order
-- (this block is generated: tests/check-schema.sh --update). Each column, the run.h5
-- attribute it is read from and its unit (D: grain diameters; W: the pile's weight):
--   v_jet_early                m/s
--   t_v_jet_early              s after release
--   kn                         from kn_pp, N/m
--   m_star                     from m_star_pp, kg
--   omega_n                    1/s
--   n_grains                   1
--   steps                      steps
--   e_kin_peak                 J
--   t_e_kin_peak               s after release
--   jet_formed                 1: a jet stood clear (jet.clear, jet.min_grains) within jet.window, 0: none
--   press_overlap_mean         from press_end_overlap_mean, D
--   press_overlap_max          from press_end_overlap_max, D
--   press_elastic_per_grain    from press_end_elastic_per_grain, J
--   press_ball_load            from press_end_ball_load, W (pile weights)
--   release_overlap_mean       D
--   release_overlap_max        D
--   release_elastic_per_grain  J
--   release_ball_load          W (pile weights)
--   press_end_reason           1: its target, 2: press.overlap_limit
--   hold_end_reason            1: the pile at rest, 2: press.hold_max_time
--   fall_end_reason            0: no fall, 1: the pile at rest, 2: fall.max_time, 3: the whole fall
--   settle_packing_fraction    1
--   press_end                  target or overlap_limit
--   hold_end                   at_rest or hold_max_time
--   fall_end                   no_fall, at_rest, fall_max_time or whole_fall
--   jet_width                  D: the radius holding 80 % of the upper half of the jet, at the early V_jet
--   jet_spread                 degrees: the RMS angle of the jet grains' velocities from +z, at the early V_jet
--   jet_tip_grains             grains within 2 D below the tip, at the early V_jet
CREATE TABLE results (
  run_id TEXT PRIMARY KEY REFERENCES runs(id),
  v_jet_early REAL,
  t_v_jet_early REAL,
  kn REAL,
  m_star REAL,
  omega_n REAL,
  n_grains INTEGER,
  steps INTEGER,
  e_kin_peak REAL,
  t_e_kin_peak REAL,
  jet_formed INTEGER,
  press_overlap_mean REAL,
  press_overlap_max REAL,
  press_elastic_per_grain REAL,
  press_ball_load REAL,
  release_overlap_mean REAL,
  release_overlap_max REAL,
  release_elastic_per_grain REAL,
  release_ball_load REAL,
  press_end_reason INTEGER,
  hold_end_reason INTEGER,
  fall_end_reason INTEGER,
  settle_packing_fraction REAL,
  press_end TEXT,
  hold_end TEXT,
  fall_end TEXT,
  jet_width REAL,
  jet_spread REAL,
  jet_tip_grains INTEGER
);
-- END results
-- press_end_reason: what ended the press, 1 its target, 2 press.overlap_limit (a grain caught at
-- the ball); hold_end_reason: what ended the hold, 1 the pile at rest, 2 press.hold_max_time with
-- the overlap kept and the pile creeping; fall_end_reason: what ended the fall, 1 the pile at rest,
-- 2 fall.max_time with the pile still moving, 3 its full duration, 0 no fall;
-- press_end, hold_end, fall_end: the same reasons as words (target, overlap_limit; at_rest,
-- hold_max_time; no_fall, at_rest, fall_max_time, whole_fall); NULL where the number has no word;
-- settle_packing_fraction: the settled pile's solid fraction between 2 D above the floor and 2 D
-- below the surface. (Not inside the CREATE: SQLite's DROP COLUMN, which the
-- tests use to make older files, leaves a comment between two columns broken.)

CREATE TABLE fits (             -- V_jet = beta sqrt(k_n/m*) (+ intercept for 'linear')
  study_id INTEGER NOT NULL REFERENCES studies(id),
  kind TEXT NOT NULL CHECK (kind IN ('origin', 'linear')),
  beta REAL, beta_se REAL, intercept REAL, intercept_se REAL, r2 REAL, n INTEGER,
  fitted REAL NOT NULL,
  beta_ci95 REAL,               -- half-width of beta's 95 % confidence interval (Student's t, n - 1)
  no_jet INTEGER,               -- done runs that formed no jet, left out of the fit
  PRIMARY KEY (study_id, kind)
);

-- one row per run: its study, status, parameters (as text), V_jet and whether a jet formed,
-- and the compression stored at release
CREATE VIEW run_view AS
  SELECT s.name AS study, r.id AS run, r.status, r.replicate, r.point, r.attempts, r.failure,
         x.v_jet_early, x.t_v_jet_early, x.omega_n, x.kn, x.m_star, r.wall_s, r.artifact,
         x.jet_formed, x.release_overlap_mean, x.release_ball_load
  FROM runs r JOIN studies s ON s.id = r.study_id LEFT JOIN results x ON x.run_id = r.id;

-- one row per fit
CREATE VIEW fit_view AS
  SELECT s.name AS study, f.kind, f.beta, f.beta_se, f.intercept, f.intercept_se, f.r2, f.n, f.fitted,
         f.beta_ci95, f.no_jet
  FROM fits f JOIN studies s ON s.id = f.study_id;
