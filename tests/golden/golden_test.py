#!/usr/bin/env python3
"""Compare `podia simulate` with the golden values of tests/golden/golden.csv.

    golden_test.py PODIA                       # the ctest test: exit 0 when every value is
                                               # within its tolerance, 1 otherwise
    golden_test.py PODIA --set dt=0.005 --report   # print podia's errors, pass or not
    golden_test.py PODIA --set kp=1.05 --expect-mismatch
                                               # a physics change: exit 0 only when every
                                               # case has values outside their tolerance

The golden values come from tests/golden/reference.py, an integrator that shares no code
with podia (the file's header says how they were made and how the tolerances were chosen).
Needs only the standard library.
"""
import argparse
import csv
import json
import math
import os
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
STATE = ("x", "y", "beta", "W")


def read_golden(path):
    cases, rows = {}, []
    with open(path) as f:
        body = [line for line in f if not line.startswith("#")]
    for r in csv.DictReader(body):
        c = cases.setdefault(r["case"], dict(preset=r["preset"], t_end=r["t_end"]))
        if r["quantity"] == "theta0":
            c["theta0"] = [float(v) for v in r["reference"].split()]
        else:
            rows.append(r)
    return cases, rows


def run_podia(podia, case, sets, out):
    args = [podia, "simulate", "--preset", case["preset"], "--no-images", "--out", out,
            "--set", "theta0=[" + ", ".join(repr(v) for v in case["theta0"]) + "]",
            "--set", "t_end=" + case["t_end"]]
    for s in sets:
        args += ["--set", s]
    p = subprocess.run(args, capture_output=True, text=True, timeout=120)
    if p.returncode != 0:
        raise SystemExit(f"golden: {' '.join(args)} exited {p.returncode}: {p.stderr.strip()}")
    with open(os.path.join(out, "trajectory.csv")) as f:
        traj = [{k: float(v) for k, v in r.items()} for r in csv.DictReader(f)]
    with open(os.path.join(out, "run.json")) as f:
        run = json.load(f)
    return traj, run


def value(traj, run, quantity, t):
    if quantity in STATE:
        hits = [r for r in traj if abs(r["t"] - t) < 1e-9]
        if len(hits) != 1:
            raise SystemExit(f"golden: trajectory.csv has {len(hits)} rows at t = {t}")
        return hits[0][quantity]
    v = run["measures"][quantity]
    return math.nan if v is None else float(v)


def main():
    ap = argparse.ArgumentParser(description="compare podia with the golden values")
    ap.add_argument("podia")
    ap.add_argument("--data", default=os.path.join(HERE, "golden.csv"))
    ap.add_argument("--set", action="append", default=[], help="key=value passed to podia")
    ap.add_argument("--report", action="store_true", help="print every error; exit 0")
    ap.add_argument("--expect-mismatch", action="store_true",
                    help="pass only if every case has a value outside its tolerance")
    a = ap.parse_args()
    cases, rows = read_golden(a.data)
    if not rows or len(cases) < 4:
        raise SystemExit(f"golden: {a.data} holds {len(cases)} cases and {len(rows)} values")
    bad, worst = {}, {}
    with tempfile.TemporaryDirectory(prefix="podia-golden-") as tmp:
        got = {}
        for name, case in cases.items():
            got[name] = run_podia(a.podia, case, a.set, os.path.join(tmp, name))
        for r in rows:
            traj, run = got[r["case"]]
            t = float(r["t"]) if r["t"] else math.nan
            ref, tol = float(r["reference"]), float(r["tolerance"])
            v = value(traj, run, r["quantity"], t)
            err = abs(v - ref)
            ok = err <= tol  # a NaN fails
            key = (r["case"], r["quantity"] if r["quantity"] not in STATE else r["quantity"] + "(t)")
            worst[key] = max(worst.get(key, 0.0), err if not math.isnan(err) else math.inf)
            if not ok:
                bad.setdefault(r["case"], []).append(
                    f"{r['case']} {r['quantity']}{'' if math.isnan(t) else f' at t = {t:g}'}: "
                    f"podia {v!r}, golden {ref!r}, error {err:.3g} > tolerance {tol:.3g}")
    if a.report:
        for (c, q), e in sorted(worst.items()):
            print(f"{c:10s} {q:18s} max error {e:.3e}")
        return 0
    compared = len(rows)
    if a.expect_mismatch:
        missed = [c for c in cases if c not in bad]
        print(f"golden: {compared} values of {len(cases)} cases; with {a.set} "
              f"{sum(len(v) for v in bad.values())} are outside their tolerance")
        if missed:
            print("golden: the change went unnoticed in: " + ", ".join(missed))
            return 1
        return 0
    for lines in bad.values():
        for line in lines:
            print("golden: " + line)
    print(f"golden: {compared} values of {len(cases)} cases, "
          f"{sum(len(v) for v in bad.values())} outside their tolerance")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
