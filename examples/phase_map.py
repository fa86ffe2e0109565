"""A small (mg, F_max) sweep at gamma = 50 and its phase map (the paper's Fig. 6, coarse):
which cells crawl, bounce or fail, and the share of bouncing runs.

    PYTHONPATH=build/python /usr/bin/python3 examples/phase_map.py [--mg 6] [--fmax 8] [--states 4] [--t-end 100]
"""
import argparse

import podia
import podia.plot

parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
parser.add_argument("--mg", type=int, default=6, help="mg values in [0.5, 3]")
parser.add_argument("--fmax", type=int, default=8, help="F_max values in [0.2, 3.2]")
parser.add_argument("--states", type=int, default=4, help="initial states a cell")
parser.add_argument("--t-end", type=float, default=100.0)
parser.add_argument("--out", default="out/phase_map", help="folder of the figures")
args = parser.parse_args()

s = podia.sweep(preset="phase-mg-fmax",
                set={"sweep.mg": {"from": 0.5, "to": 3.0, "steps": args.mg},
                     "sweep.fmax": {"from": 0.2, "to": 3.2, "steps": args.fmax},
                     "sweep.initial_states": args.states, "t_end": args.t_end},
                progress=lambda done, total: print(f"\r{done}/{total} runs", end="", flush=True))
print()
print(s)
print(s.cells[["mg", "fmax", "fail_fraction", "crawl_fraction", "bounce_fraction"]].to_string(index=False))
written = podia.plot.save(podia.plot.phase_map(s), f"{args.out}/phase_gait")
written += podia.plot.save(podia.plot.phase_map(s, kind="fraction", value="bounce_fraction"), f"{args.out}/phase_bounce")
print("wrote", ", ".join(written))
