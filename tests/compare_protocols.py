#!/usr/bin/python3
"""Compares the protocols of a study point by point (doc/time-to-result.md prices each default
that changed this way). A protocol is the set of values of the keys named by --protocol; a point
is the set of values of the keys named by --point; the runs of a point differ in init.seed.

Usage: compare_protocols.py DB STUDY[,STUDY...] --protocol KEY[,KEY...] --point KEY[,KEY...] [--reference N]

The runs of several studies are compared as one (a key a study leaves out has its default there,
shown as "").

Prints markdown: per point and protocol the seeds' V_jet, mean and 95 % CI (Student's t), the
paired difference from the reference protocol (the first by default) with its 95 % CI, the
stored compression at release (mean overlap, elastic energy per grain, ball load), the packing
fraction, and the steps of the preparation and of the jet (from each run's run.h5); then per
protocol beta of V_jet = beta sqrt(k_n/m*) through the origin, its 95 % CI and R^2.
Needs Debian's python3-h5py for the steps (without it those columns are left out)."""
import argparse
import math
import sqlite3
import statistics

try:
    import h5py
except ImportError:
    h5py = None

# two-sided 95 % quantiles of Student's t for 1..30 degrees of freedom
T95 = [12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306, 2.262, 2.228, 2.201, 2.179, 2.160,
       2.145, 2.131, 2.120, 2.110, 2.101, 2.093, 2.086, 2.080, 2.074, 2.069, 2.064, 2.060, 2.056,
       2.052, 2.048, 2.045, 2.042]


def t95(dof):
    return T95[dof - 1] if 1 <= dof <= len(T95) else 1.96


def mean_ci(values):
    """Mean and the half-width of its 95 % CI (NaN for fewer than two values)."""
    m = statistics.fmean(values)
    if len(values) < 2:
        return m, float("nan")
    return m, t95(len(values) - 1) * statistics.stdev(values) / math.sqrt(len(values))


def stage_steps(artifact):
    """(preparation steps, jet steps) of a run from its run.h5, or None."""
    if h5py is None or not artifact:
        return None
    try:
        with h5py.File(artifact, "r") as f:
            prep = sum(float(f.attrs[f"cost_{s}_steps"]) for s in ("settle", "press", "hold", "fall"))
            return prep, float(f.attrs["cost_jet_steps"])
    except (OSError, KeyError):
        return None


def load(db, study, protocol_keys, point_keys):
    con = sqlite3.connect(f"file:{db}?mode=ro", uri=True)
    rows = con.execute(
        "SELECT r.id, r.artifact, r.wall_s, x.v_jet_early, x.omega_n, x.release_overlap_mean,"
        " x.release_elastic_per_grain, x.release_ball_load, x.settle_packing_fraction, x.jet_formed"
        " FROM runs r JOIN studies s ON s.id = r.study_id JOIN results x ON x.run_id = r.id"
        " WHERE s.name = ? AND r.status = 'done'", (study,)).fetchall() if "," not in study else \
        [row for name in study.split(",") for row in con.execute(
            "SELECT r.id, r.artifact, r.wall_s, x.v_jet_early, x.omega_n, x.release_overlap_mean,"
            " x.release_elastic_per_grain, x.release_ball_load, x.settle_packing_fraction, x.jet_formed"
            " FROM runs r JOIN studies s ON s.id = r.study_id JOIN results x ON x.run_id = r.id"
            " WHERE s.name = ? AND r.status = 'done'", (name,)).fetchall()]
    runs = []
    for rid, artifact, wall, v, omega, ov, el, load_w, phi, jet in rows:
        params = dict(con.execute("SELECT key, value_text FROM params WHERE run_id = ?", (rid,)))
        runs.append(dict(protocol=tuple(params.get(k, "") for k in protocol_keys),
                         point=tuple(params.get(k, "") for k in point_keys),
                         seed=params.get("init.seed", ""), v=v if jet else None, omega=omega,
                         overlap=ov, elastic=el, load=load_w, phi=phi, wall=wall,
                         steps=stage_steps(artifact)))
    return runs


def fmt(x, digits=3):
    return "–" if x is None or (isinstance(x, float) and math.isnan(x)) else f"{x:.{digits}g}"


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("db")
    ap.add_argument("study")
    ap.add_argument("--protocol", required=True)
    ap.add_argument("--point", required=True)
    ap.add_argument("--reference", type=int, default=0, help="index of the reference protocol")
    a = ap.parse_args()
    pkeys, qkeys = a.protocol.split(","), a.point.split(",")
    runs = load(a.db, a.study, pkeys, qkeys)
    protocols = sorted({r["protocol"] for r in runs})
    points = sorted({r["point"] for r in runs}, key=lambda p: [float(v) if v else 0 for v in p])
    ref = protocols[a.reference]
    print("protocols (" + ", ".join(pkeys) + "):")
    for i, p in enumerate(protocols):
        print(f"- P{i}: " + ", ".join(p) + (" (reference)" if p == ref else ""))
    print()
    print("| " + ", ".join(qkeys) + " | protocol | V_jet per seed (m/s) | mean ± 95 % CI | paired − reference"
          " | overlap at release (D) | elastic per grain (J) | ball load (W) | packing fraction"
          " | steps: preparation / jet | wall per run (s) |")
    print("|" + "---|" * 11)
    for q in points:
        by_seed = {}
        for r in runs:
            if r["point"] == q and r["protocol"] == ref:
                by_seed[r["seed"]] = r["v"]
        for i, p in enumerate(protocols):
            sel = sorted((r for r in runs if r["point"] == q and r["protocol"] == p), key=lambda r: r["seed"])
            if not sel:
                continue
            vs = [r["v"] for r in sel if r["v"] is not None]
            m, ci = mean_ci(vs) if vs else (float("nan"), float("nan"))
            diffs = [r["v"] - by_seed[r["seed"]] for r in sel
                     if r["v"] is not None and by_seed.get(r["seed"]) is not None]
            paired = "ref" if p == ref else (
                "%+.3f ± %.3f (%+.1f %%)" % (*mean_ci(diffs), 100 * statistics.fmean(diffs) /
                                            statistics.fmean([by_seed[r["seed"]] for r in sel
                                                              if by_seed.get(r["seed"]) is not None]))
                if len(diffs) >= 2 else "–")
            rng = lambda key, d=3: "%s–%s" % (fmt(min(r[key] for r in sel), d), fmt(max(r[key] for r in sel), d))
            steps = [r["steps"] for r in sel if r["steps"]]
            st = "%.0f / %.0f" % (statistics.fmean(s[0] for s in steps), statistics.fmean(s[1] for s in steps)) \
                if steps else "–"
            seeds = ", ".join(fmt(r["v"], 4) if r["v"] is not None else "no jet" for r in sel)
            print(f"| {', '.join(q)} | P{i} | {seeds} | {m:.3f} ± {ci:.3f} | {paired} | {rng('overlap', 3)} |"
                  f" {rng('elastic', 3)} | {rng('load', 3)} | {rng('phi', 4)} | {st} |"
                  f" {statistics.fmean(r['wall'] for r in sel):.0f} |")
    print()
    print("| protocol | runs | beta (µm) | 95 % CI (µm) | R² |")
    print("|---|---|---|---|---|")
    for i, p in enumerate(protocols):
        pts = [(r["omega"], r["v"]) for r in runs if r["protocol"] == p and r["v"] is not None]
        sxx = sum(w * w for w, _ in pts)
        beta = sum(w * v for w, v in pts) / sxx
        res = [v - beta * w for w, v in pts]
        se = math.sqrt(sum(e * e for e in res) / (len(pts) - 1) / sxx)
        vbar = statistics.fmean(v for _, v in pts)
        r2 = 1 - sum(e * e for e in res) / sum((v - vbar) ** 2 for _, v in pts)
        h = t95(len(pts) - 1) * se
        print(f"| P{i} | {len(pts)} | {1e6 * beta:.3f} | {1e6 * (beta - h):.3f}–{1e6 * (beta + h):.3f} | {r2:.3f} |")


if __name__ == "__main__":
    main()
