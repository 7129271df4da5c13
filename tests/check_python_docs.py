#!/usr/bin/env python3
"""Every ```python block of doc/jetsweep.md runs: against a database made from results/schema.sql
with a study 'mine' of three densities and two seeds, exported by the jetsweep under test. The
blocks' paths /tmp/mine.csv and results/results.db are replaced by that export and database.

usage: tests/check_python_docs.py JETSWEEP results/schema.sql doc/jetsweep.md"""
import os
import re
import sqlite3
import subprocess
import sys
import tempfile


def python_blocks(path):
    blocks, current = [], None
    with open(path, encoding="utf-8") as f:
        for line in f:
            if current is None and line.strip() == "```python":
                current = []
            elif current is not None and line.startswith("```"):
                blocks.append("".join(current))
                current = None
            elif current is not None:
                current.append(line)
    if current is not None:
        raise SystemExit(f"{path}: a python block is never closed")
    return blocks


def make_database(path, schema):
    db = sqlite3.connect(path)
    with open(schema, encoding="utf-8") as f:
        text = f.read()
    db.executescript(text)
    # the version the schema's first line states, as jetsweep stamps it
    version = re.search(r"schema version (\d+)", text)
    if not version:
        raise SystemExit(f"{schema}: no 'schema version N' on its first lines")
    db.execute(f"PRAGMA user_version = {int(version.group(1))}")
    db.execute("INSERT INTO studies(id, name, file, scene, created) VALUES (1, 'mine', 'f', 'c', 0)")
    for k, (rho, seed) in enumerate([(r, s) for r in (1000, 2500, 6000) for s in (1, 2)]):
        run = f"{k:016x}"
        db.execute("INSERT INTO runs(id, study_id, point, replicate, status, wall_s) VALUES (?, 1, ?, 0, 'done', 9)",
                   (run, f"grain.density={rho}\ninit.seed={seed}"))
        db.execute("INSERT INTO results(run_id, v_jet_early, t_v_jet_early, omega_n, jet_formed) "
                   "VALUES (?, ?, 1e-3, ?, 1)", (run, 2.0 / rho ** 0.5 * 30, 3e5 / rho ** 0.5))
    db.execute("INSERT INTO fits(study_id, kind, beta, beta_se, r2, n, fitted, beta_ci95, no_jet) "
               "VALUES (1, 'origin', 3e-6, 1e-7, 0.95, 6, 0, 2e-7, 0)")
    db.commit()
    db.close()


def main(argv):
    if len(argv) != 4:
        raise SystemExit(__doc__)
    jetsweep, schema, doc = argv[1:]
    blocks = python_blocks(doc)
    if not blocks:
        raise SystemExit(f"{doc}: no python block")
    with tempfile.TemporaryDirectory(prefix="jetsim-pydoc-") as tmp:
        db, csv = os.path.join(tmp, "r.db"), os.path.join(tmp, "mine.csv")
        make_database(db, schema)
        subprocess.run([jetsweep, "export", "mine", "--db", db, "--csv", csv], check=True)
        for n, block in enumerate(blocks, 1):
            code = block.replace("/tmp/mine.csv", csv).replace("results/results.db", db)
            out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
            if out.returncode != 0 or not out.stdout:
                raise SystemExit(f"{doc}: python block {n} fails:\n{out.stderr}{out.stdout}")
            print(out.stdout, end="")
    print(f"check-python-docs: ok ({len(blocks)} blocks)")


if __name__ == "__main__":
    main(sys.argv)
