"""podia: an ensemble simulator of sea-star locomotion, from Python.

After *Sea star inspired crawling and bouncing* (Heydari, Johnson, Ellers, McHenry, Kanso).
The same driver as the ``podia`` command runs underneath, so the numbers are the command's.

>>> import podia
>>> run = podia.simulate(preset="crawl", t_end=10)
>>> run.verdict["gait"]
'crawl'
>>> s = podia.sweep(preset="phase-mg-fmax", set={"sweep.mg": [1.5], "sweep.initial_states": 2, "t_end": 10})
>>> len(s.results) == s.metadata["runs"]
True
>>> b = podia.boundary(preset="boundary-fmax", set={"t_end": 20})
>>> sorted(set(b.boundary["kind"]))  # doctest: +SKIP
['lower', 'transition', 'upper']

See docs/python.md for every call, and ``podia.plot`` for the figures.
"""

import io as _io
import json as _json
import math as _math
import os as _os
import re as _re

import numpy as _np
import pandas as _pd

from . import _podia

__all__ = ["simulate", "sweep", "boundary", "keys", "measures", "version", "Run", "Sweep", "Boundary", "toml_value",
           "toml_document", "plot"]
__version__ = _podia.version()


def version():
    """The podia version every output records, e.g. ``'0.1.0+e01aa03'``.

    >>> podia.version()  # doctest: +SKIP
    '0.1.0+e01aa03'
    """
    return _podia.version()


def toml_value(v):
    """A Python value as a TOML value, as ``--set key=VALUE`` takes it.

    Numbers keep every digit (``repr``), lists and tuples become arrays, dicts inline tables,
    strings TOML strings: a path or a word is given as it is in Python (``profile_file="g.csv"``,
    ``terrain="wavy"``), and a string where a number is due is refused (``fmax="1"``).

    >>> podia.toml_value([0.5, -0.5])
    '[0.5, -0.5]'
    """
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, (int, _np.integer)):
        return str(int(v))
    if isinstance(v, (float, _np.floating)):
        f = float(v)
        if _math.isnan(f):
            return "nan"
        if _math.isinf(f):
            return "inf" if f > 0 else "-inf"
        return repr(f)
    if isinstance(v, str):
        return _json.dumps(v)  # a TOML basic string (JSON's escapes are TOML's)
    if isinstance(v, dict):
        return "{" + ", ".join(f"{k} = {_quoted(x)}" for k, x in v.items()) + "}"
    if isinstance(v, (list, tuple, _np.ndarray)):
        return "[" + ", ".join(_quoted(x) for x in v) + "]"
    raise TypeError(f"podia: cannot give {type(v).__name__} {v!r} as a TOML value")


def _quoted(v):
    """A value inside an array or inline table: strings are TOML strings there."""
    return _json.dumps(v) if isinstance(v, str) else toml_value(v)


def toml_document(tables):
    """A dict of TOML tables (``{"model": {...}, "sweep": {...}}``) as TOML text, in the dict's
    order (a sweep's axes are taken in the order they are written).

    >>> print(podia.toml_document({"model": {"mg": 2.0}}))
    [model]
    mg = 2.0
    <BLANKLINE>
    """
    lines = []
    for name, table in tables.items():
        if not isinstance(table, dict):
            raise ValueError(f"config: '{name}': must be a table (a dict)")
        lines.append(f"[{name}]")
        lines += [f"{k} = {_quoted(v)}" for k, v in table.items()]
    return "\n".join(lines) + "\n"


# The command's flags in a message, as the Python call's arguments (the same check said in
# the caller's words): --preset 'x' -> preset='x', pass --allow-large -> pass allow_large=True.
_WORDS = [(_re.compile(p), r) for p, r in (
    (r"--allow-large", "allow_large=True"),
    (r"--(preset|backend|precision|isa) '([^']*)'", r"\1='\2'"),
    (r"--(backend|precision|isa) (\w+)", r"\1='\2'"),
    (r"--(threads|chunk) (-?\d+)", r"\1=\2"),
    (r"--set '([^']*)'", r"set entry '\1'"),
)]


def _python_words(message):
    for pattern, repl in _WORDS:
        message = pattern.sub(repl, message)
    return message


def _call(fn, *args):
    """``fn(*args)`` with a ValueError's message in Python's words (same type, same text
    otherwise)."""
    try:
        return fn(*args)
    except ValueError as e:
        words = _python_words(str(e))
        if words == str(e):
            raise
        raise type(e)(words) from None


def _sets(set_, keys_):
    """``--set`` strings from a dict of dotted keys and from keyword arguments."""
    out = []
    for k, v in list((set_ or {}).items()) + list(keys_.items()):
        out.append(f"{k}={toml_value(v)}")
    return out


class Run:
    """One run, as ``podia simulate`` makes it.

    Attributes: ``t, x, y, beta, W`` (numpy arrays, one value a sample); ``theta, l, fa``
    (shaped (N, samples): foot n's angle, length (NaN while detached: with tau = 0 a foot
    reattaches at once, so only while its swing ray finds no ground within l_max) and active force);
    ``attached`` and ``mode`` (shaped (N, samples): whether foot n is attached at each sample, and
    its mode there: 1 pushing, -1 pulling, 0 detached; the state after every event up to and at the
    sample's time); ``events`` (a DataFrame ``t, foot, kind``); ``verdict`` (a dict: ``status``, ``failure``,
    ``failure_time``, ``gait``); ``measures`` (a dict, run.json's ``measures``, with NaN where
    run.json has null: a measure without a value is NaN everywhere in Python);
    ``parameters`` (the resolved parameters, a dict); ``trajectory`` (a DataFrame with
    trajectory.csv's columns); ``json`` (run.json's content, less the wall time and the final
    state).
    """

    def __init__(self, d):
        samples = d["samples"]
        n = d["feet"]
        self.feet = n
        self.columns = list(d["columns"])
        self.samples = samples
        self.t, self.x, self.y, self.beta, self.W = (samples[:, i].copy() for i in range(5))
        self.theta = samples[:, 5:5 + n].T.copy()
        self.l = samples[:, 5 + n:5 + 2 * n].T.copy()
        self.fa = samples[:, 5 + 2 * n:5 + 3 * n].T.copy()
        self.events = _pd.DataFrame({"t": _np.asarray(d["event_t"], dtype=float),
                                     "foot": _np.asarray(d["event_foot"], dtype=_np.int64),
                                     "kind": _pd.Series(d["event_kind"], dtype=object)})
        self.attached, self.mode = _foot_states(n, self.t, self.events)
        self.verdict = {"status": d["status"], "failure": d["failure"],
                        "failure_time": d["failure_time"], "gait": d["gait"]}
        self.status, self.failure, self.gait = d["status"], d["failure"], d["gait"]
        self.failure_time = d["failure_time"]
        # run.json writes a measure with no value (NaN) as null: here it is NaN again, as in
        # verdict["failure_time"] and the sweep's tables, so one test (math.isnan) fits all
        self.measures = {k: _math.nan if v is None else v for k, v in _json.loads(d["measures_json"]).items()}
        self.parameters = _json.loads(d["parameters_json"])
        self.json = _json.loads(d["json"])

    @property
    def trajectory(self):
        """The samples as a DataFrame with trajectory.csv's columns."""
        return _pd.DataFrame(self.samples, columns=self.columns)

    def __repr__(self):
        v = self.verdict
        what = v["gait"] if v["status"] == "ok" else f"{v['failure']} at t = {v['failure_time']:g}"
        return f"<podia.Run {self.feet} feet, {len(self.t)} samples, {len(self.events)} events, {v['status']}: {what}>"


def _foot_states(feet, t, events):
    """(attached, mode) per foot and sample from the events: the state after the last event at
    or before each sample (events at one time apply in their order: detach then attach is a
    reattachment)."""
    attached = _np.zeros((feet, len(t)), dtype=bool)
    mode = _np.zeros((feet, len(t)), dtype=_np.int8)
    kinds = events["kind"].to_numpy()
    times = events["t"].to_numpy()
    feet_of = events["foot"].to_numpy()
    for n in range(feet):
        sel = feet_of == n
        et, ek = times[sel], kinds[sel]
        att, push = _np.zeros(len(et), dtype=bool), _np.zeros(len(et), dtype=bool)
        a, p = False, False
        for i, k in enumerate(ek):
            if k == "attach":
                a = True
            elif k == "detach":
                a = False
            elif k == "push":
                p = True
            elif k == "pull":
                p = False
            att[i], push[i] = a, p
        idx = _np.searchsorted(et, t, side="right") - 1
        have = idx >= 0
        attached[n, have] = att[idx[have]]
        mode[n, have] = _np.where(att[idx[have]], _np.where(push[idx[have]], 1, -1), 0)
    return attached, mode


class Sweep:
    """A finished sweep, as ``podia sweep`` makes it (nothing is written).

    Attributes: ``results`` (one row a run: results.csv's columns), ``cells`` (one row a
    cell: cells.csv's), as DataFrames; ``metadata`` (sweep.json's content, a dict: the
    resolved sweep, ``summary``, ``limits`` of a 2-axis grid, where it ran); ``results_csv``
    and ``cells_csv`` (the tables as the exact text the command writes).
    """

    def __init__(self, d):
        self.results_csv = d["results_csv"]
        self.cells_csv = d["cells_csv"]
        self.results = _pd.read_csv(_io.StringIO(self.results_csv), float_precision="round_trip")  # every digit
        self.cells = _pd.read_csv(_io.StringIO(self.cells_csv), float_precision="round_trip")
        self.metadata = _json.loads(d["metadata_json"])
        self.summary = self.metadata.get("summary", {})
        self.limits = self.metadata.get("limits")
        self.axes = [a["name"] for a in self.metadata.get("axes", [])]

    def to_xarray(self):
        """The sweep as an ``xarray.Dataset`` over its axes: every cells.csv column on the axes
        (``ds.bounce_fraction.plot()``), and every results.csv measure on the axes and ``state``
        (a cell's runs), each with its unit and meaning as attributes (``units``,
        ``long_name``: :func:`measures`). ``ds.to_netcdf(path)`` writes it where netCDF4 or
        h5netcdf is installed. Needs xarray (Debian: python3-xarray).

        >>> ds = s.to_xarray()
        >>> ds.bounce_fraction.sel(mg=1.5).values  # doctest: +SKIP
        """
        try:
            import xarray as _xr  # noqa: F401 (pandas' to_xarray imports it)
        except ImportError as e:
            raise ImportError("podia: Sweep.to_xarray needs xarray (Debian: apt install python3-xarray; "
                              "or pip install xarray)") from e
        axes = list(self.axes)
        if not axes:
            raise ValueError("to_xarray: this sweep has no axes")
        cells = self.cells.drop(columns=["cell"]).set_index(axes).to_xarray()
        runs = self.results.drop(columns=["run", "cell"]).set_index(axes + ["state"]).to_xarray()
        ds = _xr.merge([cells, runs.drop_vars([v for v in runs.data_vars if v in cells.data_vars])])
        info = measures()
        for table, part in (("cells", cells), ("results", runs)):
            rows = info[info["table"] == table].set_index("column")
            for v in part.data_vars:
                if v in rows.index:
                    ds[v].attrs.update(units=rows.loc[v, "unit"], long_name=rows.loc[v, "meaning"])
        keys_ = keys().set_index("key")
        for a in axes:
            k = a if "." in a else f"model.{a}"
            if k in keys_.index:
                ds[a].attrs.update(units=keys_.loc[k, "unit"], long_name=keys_.loc[k, "meaning"])
        ds["state"].attrs.update(long_name="a cell's run (initial state or perturbation draw)")
        ds.attrs.update(podia_version=self.metadata.get("podia_version", ""), preset=self.metadata.get("preset", ""),
                        kind=self.metadata.get("kind", ""))
        return ds

    def __repr__(self):
        s = self.summary
        return (f"<podia.Sweep {len(self.results)} runs in {len(self.cells)} cells: "
                f"{s.get('crawl', 0)} crawl, {s.get('bounce', 0)} bounce, {s.get('failed', 0)} failed>")


class Boundary:
    """A finished boundary search, as ``podia boundary`` makes it (nothing is written).

    Attributes: ``boundary`` (boundary.csv as a DataFrame: one row a crossing of a column:
    ``[outer,] kind, estimate, interval_lo, interval_hi, bracket_lo, bracket_hi, probes, runs,
    note``), ``probes`` (probes.csv: each probe's cell statistics), ``results`` (results.csv:
    the probes' runs), ``fits`` (one row a boundary kind: the least-squares line against the
    outer axis, ``slope, slope_lo, slope_hi, intercept, intercept_lo, intercept_hi, points``,
    95% intervals; empty without an outer axis), ``metadata`` (boundary.json's content),
    ``outer`` and ``inner`` (the axes' names), ``runs`` and ``grid_runs`` (runs integrated, and
    what a grid at the same resolution would take), and the tables as the command's exact text
    (``boundary_csv``, ``probes_csv``, ``results_csv``).
    """

    def __init__(self, d):
        self.boundary_csv = d["boundary_csv"]
        self.probes_csv = d["probes_csv"]
        self.results_csv = d["results_csv"]
        read = lambda text: _pd.read_csv(_io.StringIO(text), float_precision="round_trip")  # noqa: E731
        self.boundary = read(self.boundary_csv)
        self.probes = read(self.probes_csv)
        self.results = read(self.results_csv)
        self.fits = _pd.DataFrame(d["fits"], columns=["kind", "slope", "slope_lo", "slope_hi", "intercept",
                                                      "intercept_lo", "intercept_hi", "points"])
        self.metadata = _json.loads(d["metadata_json"])
        self.outer, self.inner = d["outer"] or None, d["inner"]
        self.runs, self.grid_runs = d["runs"], d["grid_runs"]

    def __repr__(self):
        kinds = ", ".join(sorted(set(self.boundary["kind"]))) if len(self.boundary) else "none"
        return (f"<podia.Boundary {len(self.boundary)} crossings ({kinds}) along {self.inner}"
                f"{' over ' + self.outer if self.outer else ''}; {self.runs} runs (a grid: {self.grid_runs})>")


def simulate(preset="crawl", config=None, set=None, allow_large=False, progress=None, **keys):
    """One run on the scalar reference path, as ``podia simulate --preset PRESET``.

    ``preset``: a run preset (``podia simulate --help`` lists every one) or None; ``config``:
    a TOML file; ``set``: a dict of dotted keys as
    ``--set`` takes them (``{"rule.beta_max": 0.3}``); ``**keys``: model keys
    (``mg=2.0, theta0=[...]``), applied last. Returns a :class:`Run`.
    Raises ValueError naming the key and its range on a bad key or value.

    >>> run = podia.simulate(preset="bounce", t_end=20, fmax=1.35)
    >>> run.theta.shape
    (10, 401)

    ``allow_large``: run even when the estimated steps or memory are over the command's caps
    (``--allow-large``); otherwise such a run raises ValueError before any work.
    ``progress``: called as ``progress(t, t_end)`` about every 0.1 s while the run integrates,
    and once at its end (an exception it raises stops the run and comes out of simulate).
    Ctrl-C stops the run within about 0.1 s with KeyboardInterrupt; the GIL is released
    meanwhile, so other Python threads run.
    """
    return Run(_call(_podia.simulate, preset or "", _os.fspath(config) if config else "", _sets(set, keys),
                     bool(allow_large), progress))


def sweep(config=None, preset=None, set=None, threads=0, precision="double", isa="auto", chunk=64,
          backend="cpu", progress=None, allow_large=False):
    """A whole sweep in this process, as ``podia sweep``: preset < config < set.

    ``config``: a TOML file path, or a dict of its tables (``{"model": {...}, "sweep":
    {"mg": [1.5, 2.0], "fmax": {"from": 0.5, "to": 2.0, "steps": 4}}}``); ``preset``: a sweep
    preset (robust-ic, robust-fmax, phase-mg-fmax, phase-gamma-fmax, phase-gamma-mg); ``set``:
    a dict of dotted keys as ``--set`` (a bare key means ``model.KEY``); ``threads`` (0: every
    core), ``precision`` ("double" or "float"), ``isa`` (auto, scalar, sse2, avx2, avx512),
    ``chunk``, ``backend`` (cpu, cuda, auto) as the command's flags; ``progress``: called as
    ``progress(done, total)`` after every block of runs (an exception it raises stops the
    sweep). The GIL is released while the runs integrate; Ctrl-C stops the sweep with
    KeyboardInterrupt. ``allow_large``: run even over the command's caps on estimated steps
    and memory (``--allow-large``). Returns a :class:`Sweep`. Raises ValueError naming the key
    and its range on a bad key or value (or a sweep over the caps), before any work.

    >>> s = podia.sweep(preset="phase-mg-fmax", set={"sweep.mg": [1.5], "sweep.initial_states": 2})
    >>> s.cells[["mg", "fmax"]].shape
    (16, 2)
    """
    path, text = _config("sweep", config, preset)
    return Sweep(_call(_podia.sweep, preset or "", path, text, _sets(set, {}), int(threads), int(chunk), precision,
                       isa, backend, progress, bool(allow_large)))


def boundary(config=None, preset=None, set=None, threads=0, precision="double", isa="auto", chunk=64,
             backend="cpu", progress=None, allow_large=False):
    """A whole boundary search in this process, as ``podia boundary``: preset < config < set.

    Finds, for every value of the outer axis, where along the inner axis a cell statistic
    crosses a level (the stability limits and the crawl/bounce transition by default), by a
    coarse scan and bisection. ``config``: a TOML file path, or a dict of its tables (a sweep's
    ``model``/``sweep`` tables plus ``boundary``: ``{"resolution": 0.01, "measure": "limits"}``);
    ``preset``: boundary-fmax (one configuration: where does this star stop crawling?),
    boundary-mg-fmax, boundary-gamma-fmax, boundary-gamma-mg; the other arguments as
    :func:`sweep` (``progress(done, total)`` gets ``total = 0``: a search does not know its
    runs in advance). Returns a :class:`Boundary`. Raises ValueError naming the key on a bad
    key or value, and when no column has a crossing in range.

    >>> b = podia.boundary(preset="boundary-fmax", set={"sweep.initial_states": 8})
    >>> b.boundary[["kind", "estimate", "interval_lo", "interval_hi"]]  # doctest: +SKIP
    """
    path, text = _config("boundary", config, preset)
    return Boundary(_call(_podia.boundary, preset or "", path, text, _sets(set, {}), int(threads), int(chunk),
                          precision, isa, backend, progress, bool(allow_large)))


def _config(what, config, preset):
    """(path, text) of a config given as a path or as a dict of TOML tables."""
    if config is None and preset is None:
        raise ValueError(f"{what}: give a config or a preset (or both)")
    if isinstance(config, dict):
        return "", toml_document(config)
    return (_os.fspath(config) if config is not None else ""), ""


def __getattr__(name):
    """``podia.plot`` is imported on first use (matplotlib is slow to import)."""
    if name == "plot":
        import importlib
        return importlib.import_module(".plot", __name__)
    raise AttributeError(f"module 'podia' has no attribute '{name}'")


def measures():
    """Every column of results.csv (one row a run: ``Sweep.results``) and cells.csv (one row a
    cell: ``Sweep.cells``) with its type, unit and meaning, as a DataFrame ``table, column,
    type, unit, meaning`` (what ``podia measures`` prints). Units are model units: L = l_max -
    l_min, T, F = k_p L, rad; ``-`` for none; ``<axes>`` stands for the sweep's axes.

    >>> m = podia.measures().set_index("column")
    >>> m.loc["mean_speed", "unit"]
    'L/T'
    """
    return _pd.DataFrame(_podia.measures(), columns=["table", "column", "type", "unit", "meaning"])


def keys():
    """The parameter table (config/keys.hpp, what ``podia keys`` prints) as a DataFrame:
    ``key, table, name, type, default, range, unit, sweep, meaning``, one row a key.

    >>> k = podia.keys().set_index("key")
    >>> k.loc["model.mg", "range"]
    '> 0'
    """
    return _pd.DataFrame(_podia.keys())
