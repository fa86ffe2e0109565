#!/bin/bash
# The (mg, F_max) boundaries of `podia boundary --preset boundary-mg-fmax` against a grid of the
# same resolution (F_max 0.2..3.2 in steps of 0.01, 16 starts a cell) over a strip of 10 of its
# 100 mg columns (every 11th), computed once by `podia sweep`. Prints, per boundary kind, on how
# many columns the search's estimate lies within its interval of the grid's crossing, or within
# 2 grid steps, and both commands' runs per CPU-second (user + system time, so a shared machine
# does not move it much).
# usage: bench/boundary_strip.sh PODIA OUT_DIR   (OUT_DIR/boundary is reused if it is there)
set -euo pipefail
podia=${1:?podia binary}; out=${2:?output folder}
mkdir -p "$out"
if [ ! -f "$out/boundary/results.csv" ]; then
  /usr/bin/time -f "%U %S %e" -o "$out/boundary.time" "$podia" boundary --preset boundary-mg-fmax --out "$out/boundary" --quiet --no-images
fi
mgs=$(python3 -c "print(','.join('%.17g' % (0.5 + 2.5 * i / 99) for i in range(0, 100, 11)))")
if [ ! -f "$out/grid/results.csv" ]; then
  /usr/bin/time -f "%U %S %e" -o "$out/grid.time" "$podia" sweep --preset phase-mg-fmax --set "sweep.mg=[$mgs]" \
    --set 'sweep.fmax={from=0.2,to=3.2,steps=301}' --set sweep.initial_states=16 --out "$out/grid" --quiet --no-images
fi
python3 - "$out" <<'PY'
import csv, json, math, sys
out = sys.argv[1]
cells = list(csv.DictReader(open(f"{out}/grid/cells.csv")))
res = list(csv.DictReader(open(f"{out}/grid/results.csv")))
# per column: fine-grid fail fraction and bounce fraction among stable runs
cols = {}
for c in cells:
    mg, f = float(c["mg"]), float(c["fmax"])
    cols.setdefault(mg, []).append((f, float(c["fail_fraction"]), c))
stable = {}
for r in res:
    key = (float(r["mg"]), float(r["fmax"]))
    s, b = stable.get(key, (0, 0))
    stable[key] = (s + (r["status"] == "ok"), b + (r["gait"] == "bounce"))
def crossings(xs, ys, rising):
    out = []
    for i in range(len(xs) - 1):
        a, b = ys[i], ys[i + 1]
        if a is None or b is None or (a >= 0.5) == (b >= 0.5) or (b >= 0.5) != rising: continue
        out.append(xs[i] + (0.5 - a) / (b - a) * (xs[i + 1] - xs[i]))
    return out
def smooth(ys, w=2):
    o = []
    for i in range(len(ys)):
        v = [y for y in ys[max(0, i - w):i + w + 1] if y is not None]
        o.append(sum(v) / len(v) if v else None)
    return o
bnd = list(csv.DictReader(open(f"{out}/boundary/boundary.csv")))
tally = {}
for mg, rows in cols.items():
    rows.sort()
    xs = [f for f, _, _ in rows]
    fail = [ff for _, ff, _ in rows]
    bounce = []
    for f in xs:
        s, b = stable[(mg, f)]
        bounce.append(b / s if s else None)
    for kind, ys, rising in (("lower", fail, False), ("upper", fail, True),
                             ("transition", bounce, True), ("transition_back", bounce, False)):
        mine = [b for b in bnd if abs(float(b["mg"]) - mg) < 1e-12 and b["kind"] == kind]
        ref = crossings(xs, smooth(ys), rising)
        for b in mine:
            est, lo, hi = float(b["estimate"]), float(b["interval_lo"]), float(b["interval_hi"])
            t = tally.setdefault(kind, [0, 0, []])
            t[1] += 1
            if not ref:
                t[2].append((mg, est, None)); continue
            r = min(ref, key=lambda x: abs(x - est))
            ok = lo <= r <= hi or abs(r - est) <= 0.02 + 1e-9
            t[0] += ok
            if not ok: t[2].append((round(mg, 3), round(est, 3), round(r, 3)))
for kind, (ok, n, bad) in tally.items():
    print(f"{kind:16s} {ok}/{n} columns within the interval or 2 steps of the grid's (smoothed +-2 cells) crossing; misses (mg, est, grid): {bad}")
bj = json.load(open(f"{out}/boundary/boundary.json"))
def cpu(name):
    u, s, e = map(float, open(f"{out}/{name}.time").read().split()[-3:])
    return u + s, e
try:
    bc, be = cpu("boundary"); gc, ge = cpu("grid")
    gr = len(res)
    print(f"boundary: {bj['probe_runs']} runs, {bj['rounds']} rounds, {bj['run_ratio']:.1f}x fewer than its grid ({bj['grid_runs']}); "
          f"{bj['probe_runs']/bc:.0f} runs per CPU-s ({bc:.1f} CPU-s, {be:.1f} s wall)")
    print(f"grid strip: {gr} runs, {gr/gc:.0f} runs per CPU-s ({gc:.1f} CPU-s, {ge:.1f} s wall); ratio {bj['probe_runs']/bc/(gr/gc):.2f}")
except FileNotFoundError:
    pass
PY
