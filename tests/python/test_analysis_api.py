"""What an afternoon of analysis uses (issue 33): per-sample foot states, the measures table
(the same as `podia measures`), the sweep as an xarray Dataset, a run's figure over a time
window, a phase map of a one-value axis drawn as it is, errors in Python's words, and the type
stubs. Run by ctest (python.podia) with PODIA_EXE and PYTHONPATH set."""

import ast
import os
import subprocess
from pathlib import Path

import numpy as np
import pytest

import podia

PODIA = os.environ.get("PODIA_EXE", "podia")
SMALL = {"sweep.mg": [1.5, 2.5], "sweep.fmax": [0.6, 1.4, 3.0], "sweep.initial_states": 2, "t_end": 8}


@pytest.fixture(scope="module")
def small():
    return podia.sweep(preset="phase-mg-fmax", set=SMALL)


def test_attached_and_mode_follow_the_samples():
    # tau > 0: a foot stays detached a while, and trajectory.csv's l is NaN exactly then
    run = podia.simulate(preset="crawl", t_end=20, tau=0.5)
    n, samples = run.feet, len(run.t)
    assert run.attached.shape == (n, samples) and run.attached.dtype == bool
    assert run.mode.shape == (n, samples)
    np.testing.assert_array_equal(~run.attached, np.isnan(run.l))  # from the events vs. from the samples
    assert 0 < run.attached.mean() < 1
    assert set(np.unique(run.mode[run.attached])) == {-1, 1}  # both push and pull occur
    assert (run.mode[~run.attached] == 0).all()
    assert (run.fa[~run.attached] == 0).all()  # a detached foot exerts no active force
    # tau = 0 (the presets): a foot reattaches at once, so every sample has it attached
    crawl = podia.simulate(preset="crawl", t_end=5)
    assert crawl.attached.all() and not np.isnan(crawl.l).any()


def test_measures_name_every_column_of_the_tables_like_the_command(small):
    m = podia.measures()
    assert list(m.columns) == ["table", "column", "type", "unit", "meaning"]
    assert (m["unit"].str.len() > 0).all() and (m["meaning"].str.len() > 0).all()

    def expect(table):
        cols = m[m["table"] == table]["column"].tolist()
        i = cols.index("<axes>")
        return cols[:i] + small.axes + cols[i + 1:]

    assert expect("results") == list(small.results.columns)
    assert expect("cells") == list(small.cells.columns)
    units = m.set_index(["table", "column"])["unit"]
    assert units["results", "mean_speed"] == "L/T" and units["results", "failure_time"] == "T"
    assert units["cells", "speed_mean"] == "L/T" and units["results", "gait"] == "-"
    out = subprocess.run([PODIA, "measures"], capture_output=True, text=True, check=True).stdout
    rows = [line.split()[:2] for line in out.splitlines()[1:] if line.startswith(("results", "cells"))]
    assert rows == m[["table", "column"]].values.tolist()
    md = subprocess.run([PODIA, "measures", "--markdown"], capture_output=True, text=True, check=True).stdout
    assert md.count("\n") == len(m) + 2 and "| results | `mean_speed` | number | L/T |" in md


def test_to_xarray_puts_cells_and_runs_on_the_axes(small):
    xr = pytest.importorskip("xarray")
    ds = small.to_xarray()
    assert isinstance(ds, xr.Dataset)
    assert ds["bounce_fraction"].dims == ("mg", "fmax")
    assert ds["mean_p"].dims == ("mg", "fmax", "state")
    np.testing.assert_array_equal(ds["mg"].values, [1.5, 2.5])
    np.testing.assert_array_equal(ds["fmax"].values, [0.6, 1.4, 3.0])
    for _, c in small.cells.iterrows():
        got = ds["fail_fraction"].sel(mg=c["mg"], fmax=c["fmax"]).item()
        assert got == c["fail_fraction"]
    for _, r in small.results.iterrows():
        got = ds["x_displacement"].sel(mg=r["mg"], fmax=r["fmax"], state=r["state"]).item()
        assert got == r["x_displacement"] or (np.isnan(got) and np.isnan(r["x_displacement"]))
        assert ds["gait"].sel(mg=r["mg"], fmax=r["fmax"], state=r["state"]).item() == r["gait"]
    assert ds["mean_speed"].attrs["units"] == "L/T" and ds["speed_mean"].attrs["units"] == "L/T"
    assert ds["fmax"].attrs["units"] == podia.keys().set_index("key").loc["model.fmax", "unit"]
    assert ds.attrs["podia_version"] == podia.version()


def test_run_figure_takes_a_time_window():
    pytest.importorskip("matplotlib")
    import podia.plot
    run = podia.simulate(preset="crawl", t_end=10)
    fig = podia.plot.run_figure(run, window=(2, 4))
    axes = fig.axes
    tilt = axes[1]  # beta against t
    assert tilt.get_xlim() == (2.0, 4.0)
    t = tilt.lines[0].get_xdata()
    assert t.min() >= 2 and t.max() <= 4 and len(t) == ((run.t >= 2) & (run.t <= 4)).sum()
    path = axes[0].lines[0].get_xdata()
    assert len(path) == len(t)
    ev = axes[5].lines
    assert all(((l.get_xdata() >= 2) & (l.get_xdata() <= 4)).all() for l in ev)
    with pytest.raises(ValueError, match="a < b"):
        podia.plot.run_figure(run, window=(4, 2))
    with pytest.raises(ValueError, match="no samples"):
        podia.plot.run_figure(run, window=(50, 60))


def test_phase_map_of_a_one_value_axis_draws_what_is_there():
    pytest.importorskip("matplotlib")
    import podia.plot
    s = podia.sweep(preset="phase-mg-fmax", set={"sweep.mg": [1.5], "sweep.fmax": [0.6, 1.4, 3.0],
                                                 "sweep.initial_states": 2, "t_end": 8})
    for kind in ("gait", "fraction"):
        fig = podia.plot.phase_map(s, kind=kind)
        ax = fig.axes[0]
        assert list(ax.get_xticks()) == [0] and ax.get_xticklabels()[0].get_text() == "1.5"
        assert "one value" in ax.get_xlabel()
        assert ax.get_xlim() == (-0.5, 0.5)  # the one cell, no range made up around 1.5
        legend = ax.get_legend()
        drawn = {l.get_label() for l in ax.lines if np.isfinite(np.asarray(l.get_ydata(), float)).any()}
        if legend is not None:
            assert {t.get_text() for t in legend.get_texts()} <= drawn


def test_errors_speak_python():
    with pytest.raises(ValueError) as e:
        podia.simulate(preset="crawll")
    msg = str(e.value)
    assert "preset='crawll'" in msg and "did you mean 'crawl'" in msg and "--preset" not in msg
    with pytest.raises(ValueError) as e:
        podia.sweep(preset="phase-mg-fmax", set=SMALL, backend="gpu")
    assert "backend='gpu'" in str(e.value) and "--" not in str(e.value)
    with pytest.raises(ValueError, match="fmax"):
        podia.simulate(preset="crawl", fmax="1")  # a string where a number is due


def test_type_stubs_ship_with_the_module():
    here = Path(podia.__file__).parent
    assert (here / "py.typed").exists()
    stub = ast.parse((here / "__init__.pyi").read_text())
    names = {n.name for n in stub.body if isinstance(n, (ast.FunctionDef, ast.ClassDef))}
    names |= {a.asname or a.name for n in stub.body if isinstance(n, ast.ImportFrom) for a in n.names}
    assert set(podia.__all__) <= names, set(podia.__all__) - names
    run = next(n for n in stub.body if isinstance(n, ast.ClassDef) and n.name == "Run")
    fields = {n.target.id for n in run.body if isinstance(n, ast.AnnAssign)}
    assert {"t", "theta", "l", "attached", "mode", "events", "verdict"} <= fields
    assert set(vars(podia.simulate(preset="crawl", t_end=2))) <= fields
    ast.parse((here / "plot.pyi").read_text())


def test_simulate_reports_progress_and_a_raising_callback_stops_it():
    seen = []
    run = podia.simulate(preset="crawl", t_end=200, progress=lambda t, t_end: seen.append((t, t_end)))
    assert seen and seen[-1] == (200.0, 200.0) and all(e == 200.0 for _, e in seen)
    assert [t for t, _ in seen] == sorted(t for t, _ in seen)
    assert run.t[-1] == 200.0

    def stop(t, t_end):
        raise RuntimeError("enough at t = %g" % t)

    with pytest.raises(RuntimeError, match="enough"):
        podia.simulate(preset="crawl", t_end=1e5, allow_large=True, progress=stop)


def test_ctrl_c_interrupts_a_simulate_within_a_second():
    import signal
    import threading
    import time
    sent = []
    timer = threading.Timer(0.5, lambda: (sent.append(time.monotonic()), os.kill(os.getpid(), signal.SIGINT)))
    timer.start()
    with pytest.raises(KeyboardInterrupt):
        podia.simulate(preset="crawl", t_end=1e5, allow_large=True)  # minutes of work
    assert sent and time.monotonic() - sent[0] < 1.0
    run = podia.simulate(preset="crawl", t_end=5)  # the next one runs as before
    assert run.verdict["gait"] == "crawl"
    with pytest.raises(KeyboardInterrupt):  # and Python's own handler is in place
        os.kill(os.getpid(), signal.SIGINT)
        time.sleep(1)


def test_a_measure_without_a_value_is_nan_in_the_run_as_in_its_verdict():
    ok = podia.simulate(preset="crawl", t_end=5)
    assert ok.json["measures"]["failure_time"] is None  # run.json's null
    assert np.isnan(ok.measures["failure_time"]) and np.isnan(ok.verdict["failure_time"])
    assert not any(v is None for v in ok.measures.values())
