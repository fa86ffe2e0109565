"""The crawl / bounce comparison of the paper's Fig. 4-5: the same ten-foot star and start
(seed 14) at F_max = 1 (crawls) and F_max = 1.35 (bounces): height, tilt and foot angles
against time, and the order parameter p.

    PYTHONPATH=build/python /usr/bin/python3 examples/crawl_bounce.py [--t-end 100] [--out out/crawl_bounce]
"""
import argparse

from matplotlib.figure import Figure

import podia
import podia.plot

parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
parser.add_argument("--t-end", type=float, default=100.0)
parser.add_argument("--out", default="out/crawl_bounce", help="path without suffix: writes .png, .pdf, .svg")
args = parser.parse_args()

runs = {name: podia.simulate(preset=name, t_end=args.t_end) for name in ("crawl", "bounce")}
fig = Figure(figsize=(11, 7), layout="constrained")
axes = fig.subplots(3, 2, sharex=True)
for col, (name, run) in enumerate(runs.items()):
    axes[0, col].plot(run.t, run.y, color="#1f3b5a")
    fmax = run.parameters["fmax"]  # one number, or one per foot
    fmax = fmax[0] if isinstance(fmax, list) else fmax
    axes[0, col].set_title(f"{name}: F_max = {fmax:g}, p = {run.measures['mean_p']:.2f}, {run.verdict['gait']}")
    axes[1, col].plot(run.t, run.beta, color="#1f3b5a")
    for n in range(run.feet):
        axes[2, col].plot(run.t, run.theta[n], lw=0.6)
    axes[2, col].set_xlabel("t")
axes[0, 0].set_ylabel("height y")
axes[1, 0].set_ylabel("tilt beta")
axes[2, 0].set_ylabel("foot angles theta_n")
paths = podia.plot.save(fig, args.out)
for name, run in runs.items():
    print(f"{name}: {run.verdict['status']} {run.verdict['gait']}, mean p {run.measures['mean_p']:.3f}, "
          f"speed {run.measures['mean_speed']:.3f}")
print("wrote", ", ".join(paths))
