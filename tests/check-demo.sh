#!/usr/bin/env bash
# make check-demo: make demo's study runs whole and shows what it exists for, V_jet on one line
# through the origin in sqrt(k_n/m*): every run done with a jet, and the fit's R^2 at least 0.9.
# (What the demo costs is measured, not tested: doc/jetsweep.md.)
set -euo pipefail
cd "$(dirname "$0")/.."
bin=${1:-bin}
bash tests/demo.sh "$bin" > results/check-demo.log 2>&1 ||
  { tail -20 results/check-demo.log >&2; echo "check-demo: make demo failed (results/check-demo.log)" >&2; exit 1; }
python3 - results/demo.db <<'PY'
import sqlite3, sys
db = sqlite3.connect(sys.argv[1])
runs, done, jets = db.execute(
    "SELECT count(*), sum(status = 'done'), sum(jet_formed = 1) FROM run_view WHERE study = 'quick'").fetchone()
r2, n = db.execute("SELECT r2, n FROM fit_view WHERE study = 'quick' AND kind = 'origin'").fetchone()
print(f"check-demo: {done}/{runs} runs done, {jets} with a jet; beta through the origin R^2 = {r2:.3f} over {n} runs")
if not (runs == 9 and done == runs and jets == runs):
    sys.exit("check-demo: every run of the demo must be done with a jet")
if not r2 >= 0.9:
    sys.exit(f"check-demo: the demo's fit through the origin has R^2 = {r2:.3f}, under 0.9")
PY
