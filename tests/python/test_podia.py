"""The Python module against the command: the same inputs give the same numbers (the same
bytes, for the sweep's tables), bad input raises ValueError in the command's words, nothing is
printed, the figures are written. Run by ctest (python.podia) with PODIA_EXE set to the
command and PYTHONPATH to build/python."""

import io
import json
import math
import os
import signal
import subprocess
import threading
import time

import numpy as np
import pandas as pd
import pytest

import podia

PODIA = os.environ.get("PODIA_EXE", "podia")
def read_csv(path):
    """Every digit: pandas' default float parser may be one ulp off."""
    return pd.read_csv(path, float_precision="round_trip")


SMALL = {"sweep.mg": [1.5, 2.5], "sweep.fmax": [0.6, 1.4, 3.0], "sweep.initial_states": 2, "t_end": 8}


def command(*args, ok=True):
    p = subprocess.run([PODIA, *args], capture_output=True, text=True)
    if ok:
        assert p.returncode == 0, p.stderr
    return p


def sets(d):
    out = []
    for k, v in d.items():
        out += ["--set", f"{k}={podia.toml_value(v)}"]
    return out


def test_simulate_equals_the_command(tmp_path):
    run = podia.simulate(preset="bounce", t_end=10, mg=1.6)
    command("simulate", "--preset", "bounce", "--set", "t_end=10", "--set", "mg=1.6", "--out", str(tmp_path),
            "--no-images")
    traj = read_csv(tmp_path / "trajectory.csv")
    assert list(traj.columns) == run.columns
    n = run.feet
    assert run.theta.shape == (n, len(traj)) and run.l.shape == (n, len(traj)) and run.fa.shape == (n, len(traj))
    np.testing.assert_array_equal(run.t, traj["t"].to_numpy())
    np.testing.assert_array_equal(run.y, traj["y"].to_numpy())
    np.testing.assert_array_equal(run.W, traj["W"].to_numpy())
    np.testing.assert_array_equal(run.theta[3], traj["theta_3"].to_numpy())
    np.testing.assert_array_equal(run.l, traj[[f"l_{i}" for i in range(n)]].to_numpy().T)  # NaN where detached
    np.testing.assert_array_equal(run.fa[n - 1], traj[f"fa_{n - 1}"].to_numpy())
    ev = read_csv(tmp_path / "events.csv")
    assert len(run.events) == len(ev) > 0
    np.testing.assert_array_equal(run.events["t"].to_numpy(), ev["t"].to_numpy())
    assert run.events["kind"].tolist() == ev["kind"].tolist()
    assert run.events["foot"].tolist() == ev["foot"].tolist()
    doc = json.loads((tmp_path / "run.json").read_text())
    # the file's null (no value) is NaN in Python, as verdict["failure_time"] and the tables' nan
    assert run.measures.keys() == doc["measures"].keys()
    for k, v in doc["measures"].items():
        assert (math.isnan(run.measures[k]) if v is None else run.measures[k] == v), k
    assert run.parameters == doc["parameters"]
    for k in ("status", "failure", "gait"):
        assert run.verdict[k] == doc["status"][k]
    assert run.parameters["mg"] == 1.6


def test_simulate_crawl_default_measures():
    # the crawl preset to t = 10 (windows [8, 10] and [5, 10]; the default switch rule), as
    # `podia simulate --preset crawl --set t_end=10` gives it (Dec 24): a stable crawl
    run = podia.simulate(preset="crawl", t_end=10)
    assert run.measures["mean_p"] == pytest.approx(0.34099883855981433, abs=1e-9)
    assert run.measures["mean_speed"] == pytest.approx(2.255069306090716, abs=1e-9)
    assert run.measures["steps"] == 91
    assert (run.verdict["status"], run.verdict["failure"], run.verdict["gait"]) == ("ok", "none", "crawl")
    assert isinstance(run.events, pd.DataFrame) and list(run.events.columns) == ["t", "foot", "kind"]


def test_sweep_equals_the_command_byte_for_byte(tmp_path):
    s = podia.sweep(preset="phase-mg-fmax", set=SMALL, threads=2)
    command("sweep", "--preset", "phase-mg-fmax", *sets(SMALL), "--out", str(tmp_path), "--quiet", "--no-images")
    assert s.results_csv == (tmp_path / "results.csv").read_text()
    assert s.cells_csv == (tmp_path / "cells.csv").read_text()
    pd.testing.assert_frame_equal(s.results, read_csv(tmp_path / "results.csv"))
    pd.testing.assert_frame_equal(s.cells, read_csv(tmp_path / "cells.csv"))
    doc = json.loads((tmp_path / "sweep.json").read_text())
    assert s.metadata["summary"] == doc["summary"]
    assert s.metadata["limits"] == doc["limits"]
    assert s.metadata["runs"] == doc["runs"] == len(s.results) == 12
    assert s.axes == ["mg", "fmax"] and len(s.cells) == 6


def test_sweep_config_dict_equals_a_config_file(tmp_path):
    config = {"model": {"preset": "crawl", "t_end": 6.0},
              "sweep": {"fmax": {"from": 0.5, "to": 2.0, "steps": 3}, "mg": [1.0, 2.0], "initial_states": 2}}
    s = podia.sweep(config=config, precision="float", isa="scalar", threads=1)
    toml = tmp_path / "sweep.toml"
    toml.write_text(podia.toml_document(config))
    out = tmp_path / "out"
    command("sweep", str(toml), "--precision", "float", "--out", str(out), "--quiet", "--no-images")
    assert s.results_csv == (out / "results.csv").read_text()
    assert s.axes == ["fmax", "mg"]  # the dict's order, as a file's
    assert podia.sweep(config=str(toml), precision="float").results_csv == s.results_csv


def test_threads_chunk_and_isa_do_not_change_results():
    a = podia.sweep(preset="phase-mg-fmax", set=SMALL, threads=1, chunk=3, isa="scalar")
    b = podia.sweep(preset="phase-mg-fmax", set=SMALL, threads=2, chunk=64)
    assert a.results_csv == b.results_csv


def test_bad_keys_and_values_raise_value_error_in_the_commands_words(tmp_path):
    """The command's message, but for its flags, which are said as the call's arguments."""
    with pytest.raises(ValueError) as e:
        podia.simulate(preset="crawl", mg=-1.0)
    msg = str(e.value)
    assert "key 'mg'" in msg and "> 0" in msg
    p = command("simulate", "--preset", "crawl", "--set", "mg=-1.0", "--out", str(tmp_path / "x"), ok=False)
    assert p.returncode == 2 and msg in p.stderr
    with pytest.raises(ValueError, match="rule.bounce_p"):
        podia.sweep(preset="phase-mg-fmax", set={"rule.bounce_p": 2.0})
    with pytest.raises(ValueError, match="no_such_key"):
        podia.simulate(preset="crawl", no_such_key=1)
    with pytest.raises(ValueError, match="nope"):
        podia.sweep(preset="nope")
    with pytest.raises(ValueError, match="precision='half'"):
        podia.sweep(preset="phase-mg-fmax", set=SMALL, precision="half")


def test_nothing_is_printed(capfd):
    podia.simulate(preset="crawl", t_end=2)
    podia.sweep(preset="phase-mg-fmax", set=SMALL)
    with pytest.raises(ValueError):
        podia.simulate(preset="crawl", mg=0)
    out, err = capfd.readouterr()
    assert out == "" and err == ""


def test_keys_is_the_parameter_table():
    k = podia.keys()
    md = command("keys", "--markdown").stdout
    rows = [line.split("|")[1].strip().strip("`") for line in md.splitlines()[2:] if line.startswith("| `")]
    assert k["key"].tolist() == rows
    row = k.set_index("key").loc["model.mg"]
    assert row["range"] == "> 0" and row["table"] == "model" and row["name"] == "mg"


def test_progress_callback_and_its_exception():
    seen = []
    podia.sweep(preset="phase-mg-fmax", set=SMALL, chunk=2, threads=1, progress=lambda d, t: seen.append((d, t)))
    assert seen[-1] == (12, 12) and len(seen) == 6 and [d for d, _ in seen] == sorted(d for d, _ in seen)

    def stop(done, total):
        raise RuntimeError("stop here")

    with pytest.raises(RuntimeError, match="stop here"):
        podia.sweep(preset="phase-mg-fmax", set=SMALL, chunk=2, threads=1, progress=stop)


def test_the_gil_is_released_while_a_sweep_runs():
    ticks, result = [], {}
    # long enough (48 runs to t = 20, about 0.1 s alone) that a loaded machine still shows it
    longer = dict(SMALL, **{"sweep.initial_states": 8, "t_end": 20})
    worker = threading.Thread(target=lambda: result.update(s=podia.sweep(preset="phase-mg-fmax", set=longer, threads=1)))
    worker.start()
    while worker.is_alive():
        ticks.append(time.monotonic())
        time.sleep(0.001)
    worker.join()
    assert len(result["s"].results) == 48
    assert len(ticks) > 5  # the main thread ran Python while the sweep integrated


def test_ctrl_c_interrupts_a_sweep():
    big = {"sweep.initial_states": 50, "t_end": 100}  # minutes of work: only an interruption ends it soon
    timer = threading.Timer(0.5, lambda: os.kill(os.getpid(), signal.SIGINT))
    timer.start()
    with pytest.raises(KeyboardInterrupt):
        podia.sweep(preset="phase-mg-fmax", set=big, threads=1, chunk=4)
    with pytest.raises(KeyboardInterrupt):  # Python's own handler is back: Ctrl-C outside a sweep
        os.kill(os.getpid(), signal.SIGINT)
        time.sleep(1)


def test_plots_write_png_pdf_svg(tmp_path):
    s = podia.sweep(preset="phase-mg-fmax", set=SMALL)
    assert podia.plot.gait_of_cells(s.cells).shape == (6,)
    written = podia.plot.save(podia.plot.phase_map(s), tmp_path / "phase")
    written += podia.plot.save(podia.plot.phase_map(s, kind="fraction", value="p_mean"), tmp_path / "p.svg")
    r = podia.sweep(preset="robust-ic", set={"perturb.runs": 3, "perturb.theta0_std": [0.0, 0.3], "t_end": 5})
    written += podia.plot.save(podia.plot.robustness(r), tmp_path / "robust.pdf")
    podia.plot.run_figure(podia.simulate(preset="crawl", t_end=5), path=tmp_path / "run.png")
    written.append(str(tmp_path / "run.png"))
    magic = {".png": b"\x89PNG", ".pdf": b"%PDF", ".svg": b"<?xml"}
    assert sorted(os.path.basename(p) for p in written) == ["p.svg", "phase.pdf", "phase.png", "phase.svg",
                                                            "robust.pdf", "run.png"]
    for p in written:
        assert open(p, "rb").read(5).startswith(magic[os.path.splitext(p)[1]]), p
    with pytest.raises(ValueError, match="two axes"):
        podia.plot.phase_map(r)


BOUNDARY = {"sweep.initial_states": 4, "sweep.fmax": {"from": 0.2, "to": 3.2, "steps": 7}, "boundary.resolution": 0.05,
            "t_end": 20}


def test_boundary_equals_the_command_byte_for_byte(tmp_path):
    b = podia.boundary(preset="boundary-fmax", set=BOUNDARY, threads=2)
    command("boundary", "--preset", "boundary-fmax", *sets(BOUNDARY), "--out", str(tmp_path), "--quiet")
    for name in ("boundary", "probes", "results"):
        assert getattr(b, name + "_csv") == (tmp_path / f"{name}.csv").read_text(), name
    pd.testing.assert_frame_equal(b.boundary, read_csv(tmp_path / "boundary.csv"))
    doc = json.loads((tmp_path / "boundary.json").read_text())
    assert b.metadata["crossings"] == doc["crossings"]
    assert b.metadata["probe_runs"] == doc["probe_runs"] == b.runs == len(b.results)
    assert b.inner == "fmax" and b.outer is None and b.fits.empty
    assert b.runs < b.grid_runs  # bisection, not the grid
    # the crawl case has a lower stability limit: its estimate lies inside its interval
    lower = b.boundary[b.boundary["kind"] == "lower"].iloc[0]
    assert lower["interval_lo"] <= lower["estimate"] <= lower["interval_hi"]


def test_boundary_over_an_outer_axis_has_line_fits():
    b = podia.boundary(preset="boundary-mg-fmax", set=dict(BOUNDARY, **{"sweep.mg": [1.0, 1.5, 2.0]}))
    assert b.outer == "mg" and set(b.boundary["mg"]) == {1.0, 1.5, 2.0}
    fit = b.fits.set_index("kind")
    assert "upper" in fit.index
    assert fit.loc["upper", "slope_lo"] <= fit.loc["upper", "slope"] <= fit.loc["upper", "slope_hi"]


def test_boundary_bad_input_raises_value_error(tmp_path):
    with pytest.raises(ValueError, match="boundary.level"):
        podia.boundary(preset="boundary-fmax", set={"boundary.level": 1.5})
    with pytest.raises(ValueError, match="give a config or a preset"):
        podia.boundary()
    p = command("boundary", "--preset", "boundary-fmax", "--set", "boundary.level=1.5", "--out", str(tmp_path / "x"),
                ok=False)
    assert p.returncode == 2


def test_the_commands_work_caps_apply_to_the_library():
    huge = {"sweep.initial_states": 1000, "sweep.mg": {"from": 0.5, "to": 3.0, "steps": 1000}, "t_end": 100}
    with pytest.raises(ValueError, match="allow_large=True"):
        podia.sweep(preset="phase-mg-fmax", set=huge)  # refused before any work: this returns at once
    with pytest.raises(ValueError, match="allow_large=True"):
        podia.simulate(preset="crawl", t_end=1e6, dt=1e-4)


def test_counts_over_their_maximum_raise_and_the_next_sweep_still_runs():
    # (threads=100000 once made the next sweep kill the interpreter)
    for threads in (100000, 65537, 1025):
        with pytest.raises(ValueError, match=f"threads={threads}"):
            podia.sweep(preset="phase-mg-fmax", set=SMALL, threads=threads)
    with pytest.raises(ValueError, match="chunk=1048577"):
        podia.sweep(preset="phase-mg-fmax", set=SMALL, chunk=2**20 + 1)
    assert len(podia.sweep(preset="phase-mg-fmax", set=SMALL, threads=1).results) == 12


def test_plot_save_goes_through_a_temporary_and_keeps_the_old_file_on_a_failure(tmp_path):
    fig = podia.plot.run_figure(podia.simulate(preset="crawl", t_end=2))
    target = tmp_path / "run.png"
    target.write_bytes(b"the old figure")
    save = fig.savefig

    def fails_half_way(*args, **kwargs):  # as a full disk would, after some bytes
        save(*args, **kwargs)
        raise OSError(28, "No space left on device")

    fig.savefig = fails_half_way
    with pytest.raises(OSError, match="No space"):
        podia.plot.save(fig, target)
    assert target.read_bytes() == b"the old figure"
    assert os.listdir(tmp_path) == ["run.png"], "a temporary was left"
    fig.savefig = save
    # a link at the final name is replaced by the new file; what it pointed to is untouched
    victim = tmp_path / "victim"
    victim.write_bytes(b"precious")
    os.remove(target)
    target.symlink_to(victim)
    podia.plot.save(fig, target)
    assert victim.read_bytes() == b"precious"
    assert not target.is_symlink() and target.read_bytes().startswith(b"\x89PNG")


def test_keyword_values_are_python_values_and_a_string_is_no_number(tmp_path):
    # a path and a word as Python strings, no TOML quoting by hand
    ground = tmp_path / "g.csv"
    ground.write_text("x,y\n-100,0\n100,0\n")
    flat = podia.simulate(preset="crawl", t_end=2, terrain="profile", profile_file=str(ground))
    level = podia.simulate(preset="crawl", t_end=2)
    assert flat.x[-1] == level.x[-1]  # a level profile is the flat ground, bit for bit
    assert podia.simulate(preset="crawl", t_end=2, switch_rule="step").status == "ok"
    with pytest.raises(ValueError, match="fmax"):
        podia.simulate(preset="crawl", t_end=2, fmax="1")
    assert podia.toml_value("g.csv") == '"g.csv"'
    assert "Boundary" in podia.__all__


def test_a_foots_length_is_nan_only_while_its_swing_ray_finds_no_ground():
    # tau = 0: a foot that detaches reattaches at once, so the crawl has no NaN length; a star
    # thrown high (F_max 2.4) has feet whose rays reach no ground within l_max
    crawl = podia.simulate(preset="crawl", t_end=5)
    assert not np.isnan(crawl.l).any()
    thrown = podia.simulate(preset="crawl", t_end=20, fmax=2.4)
    hanging = np.isnan(thrown.l)
    assert hanging.any()
    assert (thrown.fa[hanging] == 0).all()  # a detached foot exerts no force
