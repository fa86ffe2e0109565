#!/usr/bin/env python3
"""Write tests/golden/golden.csv from reference.py's results and podia's measured errors.

    reference.py CASE --h 1e-5 --json REF/CASE-fine.json     # for every case (minutes each)
    reference.py CASE --h 1e-4 --json REF/CASE-coarse.json   # the reference's own error
    make_golden.py PODIA REF [--out golden.csv]

For every case it runs podia at its default dt (0.01) and at dt/2, takes podia's error
against the reference at each golden value, and sets the tolerance from them (the rule is in
the header it writes). Needs only the standard library (and golden_test.py beside it).
"""
import argparse
import datetime
import json
import math
import os
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import golden_test  # noqa: E402  (the comparison's own reader of podia's outputs)

PRESET = {"walker2": "walker2", "crawl": "crawl", "bounce": "bounce", "wavy-fine": "wavy-fine"}
MEASURES = ("x_displacement", "mean_height", "y_std", "cost_of_transport", "mean_stroke",
            "mean_p", "pull_fraction", "steps", "strokes")
COUNTS = ("steps", "strokes")
SAFETY = 4.0


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("podia")
    ap.add_argument("ref")
    ap.add_argument("--out", default=os.path.join(golden_test.HERE, "golden.csv"))
    ap.add_argument("--dt", type=float, default=0.01)
    a = ap.parse_args()
    rows, notes = [], []
    for name, preset in PRESET.items():
        fine = json.load(open(os.path.join(a.ref, f"{name}-fine.json")))
        coarse = json.load(open(os.path.join(a.ref, f"{name}-coarse.json")))
        case = dict(preset=preset, t_end=repr(fine["t_end"]), theta0=fine["theta0"])
        runs = {}
        with tempfile.TemporaryDirectory() as tmp:
            for k, dt in (("dt", a.dt), ("dt2", a.dt / 2), ("dt4", a.dt / 4)):
                runs[k] = golden_test.run_podia(a.podia, case, [f"dt={dt!r}"], os.path.join(tmp, k))
        want = []  # (quantity, t, reference, reference at 10 h)
        for s, s2 in zip(fine["samples"], coarse["samples"]):
            assert abs(s["t"] - s2["t"]) < 1e-12
            if abs(s["t"] - round(s["t"])) < 1e-9 and s["t"] > 0:
                for q in golden_test.STATE:
                    want.append((q, round(s["t"]), s[q], s2[q]))
        for q in MEASURES:
            want.append((q, None, fine["measures"][q], coarse["measures"][q]))
        for q, t, ref, ref2 in want:
            e = {k: abs(golden_test.value(*runs[k], q, t if t is not None else math.nan) - ref)
                 for k in runs}
            if q in COUNTS:
                tol = 0.0
            else:
                tol = max(SAFETY * max(e["dt"], e["dt2"]), 1e-10 * max(1.0, abs(ref)))
            rows.append((name, preset, case["t_end"], q, "" if t is None else str(t), repr(ref),
                         f"{tol:.3g}", f"{e['dt']:.3g}", f"{e['dt2']:.3g}", f"{e['dt4']:.3g}",
                         f"{abs(ref - ref2):.3g}"))
        c = fine["counts"]
        notes.append(f"#   {name}: t_end {fine['t_end']:g}, {c['detaches']} detaches, "
                     f"{c['attaches']} reattaches, {c['switches']} switches, {c['kinks']} kink "
                     f"crossings, {c['located']} located events")
        rows.append((name, preset, case["t_end"], "theta0", "",
                     " ".join(repr(v) for v in fine["theta0"]), "", "", "", "", ""))
    commit = subprocess.run(["git", "-C", golden_test.HERE, "rev-parse", "--short", "HEAD"],
                            capture_output=True, text=True).stdout.strip()
    version = subprocess.run([a.podia, "--version"], capture_output=True, text=True).stdout.strip()
    head = f"""# Golden values of podia simulate, from an integrator that shares no code with podia.
#
# Made by tests/golden/reference.py (numpy only, written from docs/model.md alone): classical
# RK4 at a fixed step h = 1e-5, every event (detach, reattach, the push/pull switch with
# switch_band = 1e-3, touch) and every kink of Phi located by bisection on the step length to
# 1e-13 in time, samples landing exactly on t = k sample_dt. Commands:
#   tests/golden/reference.py CASE --h 1e-5 --json REF/CASE-fine.json
#   tests/golden/reference.py CASE --h 1e-4 --json REF/CASE-coarse.json
#   tests/golden/make_golden.py build/apps/podia REF
# for CASE in walker2, crawl, bounce, wavy-fine (the presets, each with its start as an
# explicit theta0 and a short t_end). Made {datetime.date.today().isoformat()} at commit {commit}
# (the podia measured: {version}).
{chr(10).join(notes)}
#
# Columns: reference is the value at h = 1e-5 (x, y, beta, W of the body at sample time t;
# the run measures of run.json over the default windows for t_end). err_dt, err_dt2 and
# err_dt4 are podia's errors against it at dt = {a.dt:g}, {a.dt / 2:g} and {a.dt / 4:g};
# ref_err is |reference(h = 1e-5) - reference(h = 1e-4)|: the error of the h = 1e-4 run, about
# 1e4 times the h = 1e-5 run's at fourth order, and far below podia's errors.
# Tolerance: {SAFETY:g} x max(err_dt, err_dt2), floored at 1e-10 x max(1, |reference|); the counts
# (steps, strokes) exactly. podia's scheme is fourth order (docs/model.md §6), so err_dt2 is
# about err_dt / 16 and the tolerance is a few times the error podia makes at its default dt:
# room for a rounding-level change in where podia's steps fall. A 5% change of a model constant
# is far outside: with kp = 1.05 the median error of x, y and W is 800 (bounce) to 1e5 (walker)
# tolerances, and 118 of the 136 values fail (the ctest golden.catches_a_5pct_change); so do
# 112-125 with fmax, l_c, l_o, cx or dtheta moved 5%, and 65 with switch_band 5% wider.
"""
    with open(a.out, "w") as f:
        f.write(head)
        f.write("case,preset,t_end,quantity,t,reference,tolerance,err_dt,err_dt2,err_dt4,ref_err\n")
        for r in rows:
            f.write(",".join(r) + "\n")
    print(f"wrote {a.out}: {len(rows)} rows")


if __name__ == "__main__":
    sys.exit(main())
