#!/usr/bin/python3
"""The table doc/fig3.md gives for a study: one row per point (the values of the key it sweeps),
the seeds' V_jet, their mean and 95 % CI (Student's t), sd/mean, when the maximum came, the
compression stored at release, the settled packing fraction, presses stopped at the overlap limit
and holds ended at their time, V_jet / sqrt(k_n/m*), and the wall time of a run (its stages).

Usage: study_table.py DB STUDY KEY    (KEY: the swept key, e.g. grain.friction)
Needs Debian's python3-h5py (the packing fraction and the wall time are read from each run.h5)."""
import math
import sqlite3
import statistics
import sys

import h5py

T95 = [12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306, 2.262, 2.228]


def main():
    db, study, key = sys.argv[1:4]
    con = sqlite3.connect(f"file:{db}?mode=ro", uri=True)
    rows = con.execute(
        "SELECT r.id, r.artifact, x.v_jet_early, x.t_v_jet_early, x.omega_n, x.release_overlap_mean,"
        " x.release_ball_load, x.press_end_reason, x.hold_end_reason, x.jet_formed, r.status"
        " FROM runs r JOIN studies s ON s.id = r.study_id LEFT JOIN results x ON x.run_id = r.id"
        " WHERE s.name = ?", (study,)).fetchall()
    points = {}
    for rid, art, v, tv, om, ov, load, pe, he, jet, status in rows:
        params = dict(con.execute("SELECT key, value_text FROM params WHERE run_id = ?", (rid,)))
        value = float(params.get(key, "nan"))
        r = dict(seed=int(params.get("init.seed", 0)), status=status, v=v if jet else None, tv=tv, om=om,
                 ov=ov, load=load, limit=pe == 2, hold=he == 2)
        if status == "done" and art:
            with h5py.File(art, "r") as f:
                r["phi"] = float(f.attrs["settle_packing_fraction"])
                r["wall"] = sum(float(f.attrs[f"cost_{s}_wall_s"]) for s in
                                ("fill", "settle", "press", "hold", "fall", "jet") if f"cost_{s}_wall_s" in f.attrs)
        points.setdefault(value, []).append(r)
    print(f"| {key} | runs done | V_jet per seed (m/s) | mean ± 95 % CI | sd/mean | t of the maximum (ms) "
          "| mean overlap at release (D) | ball load at release (W) | settled packing fraction "
          "| limit / hold at max time | V_jet / sqrt(k_n/m*) | wall per run (s) |")
    print("|" + "---|" * 12)
    for value in sorted(points):
        rs = sorted(points[value], key=lambda r: r["seed"])
        done = [r for r in rs if r["status"] == "done"]
        vs = [r["v"] for r in done if r["v"] is not None]
        mean = statistics.fmean(vs) if vs else float("nan")
        ci = T95[len(vs) - 2] * statistics.stdev(vs) / math.sqrt(len(vs)) if len(vs) >= 2 else float("nan")
        sd = 100 * statistics.stdev(vs) / mean if len(vs) >= 2 else float("nan")
        rng = lambda k, fmt: (fmt % min(r[k] for r in done)) + ("" if fmt % min(r[k] for r in done) ==
                                                               fmt % max(r[k] for r in done)
                                                               else "–" + fmt % max(r[k] for r in done))
        beta = statistics.fmean(r["v"] / r["om"] for r in done if r["v"] is not None)
        print(f"| {value:g} | {len(done)}/{len(rs)} | "
              + ", ".join("%.3f" % r["v"] if r["v"] is not None else "no jet" for r in done)
              + f" | {mean:.3f} ± {ci:.3f} | {sd:.1f} % | "
              + "%.1f–%.1f" % (1e3 * min(r["tv"] for r in done if r["v"]), 1e3 * max(r["tv"] for r in done if r["v"]))
              + f" | {rng('ov', '%.5f')} | {rng('load', '%.0f')} | {rng('phi', '%.3f')} | "
              f"{sum(r['limit'] for r in done)} / {sum(r['hold'] for r in done)} | {1e6 * beta:.2f} µm | "
              f"{rng('wall', '%.0f')} |")


if __name__ == "__main__":
    main()
