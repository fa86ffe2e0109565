"""podia.plot: matplotlib figures of a sweep and of a run.

Every function returns a ``matplotlib.figure.Figure`` (shown inline in Jupyter) and, given
``path``, also writes it: the suffix picks the format (``.png``, ``.pdf``, ``.svg``), and a path
without a suffix writes every format in ``formats``. pyplot is not used, so no display is needed.

>>> s = podia.sweep(preset="phase-mg-fmax", set={"sweep.initial_states": 2, "t_end": 10})
>>> podia.plot.phase_map(s, path="phase.pdf")  # doctest: +SKIP
"""

import os as _os
import tempfile as _tempfile

import numpy as _np
from matplotlib.colors import ListedColormap as _ListedColormap
from matplotlib.figure import Figure as _Figure

__all__ = ["phase_map", "robustness", "run_figure", "save", "gait_of_cells", "GAITS"]

#: The categories of ``phase_map(kind="gait")``, in the order of their colours.
GAITS = ("unstable", "crawl", "bounce")
_GAIT_COLOURS = ("#9e9e9e", "#3b75af", "#ef8636")


def save(fig, path, formats=("png", "pdf", "svg"), dpi=150):
    """Writes ``fig`` to ``path``; a path without a suffix gets one file per format. Returns
    the paths written. Each file is written as podia writes its own: under a new hidden
    temporary beside it (``.NAME.*.podia.tmp``), fsynced, then renamed over ``path``, so a
    failure leaves the old file whole and a link at the temporary's name is never followed.

    >>> podia.plot.save(fig, "out/run", formats=("png", "svg"))  # doctest: +SKIP
    ['out/run.png', 'out/run.svg']
    """
    path = _os.fspath(path)
    root, ext = _os.path.splitext(path)
    paths = [path] if ext else [f"{root}.{f}" for f in formats]
    for p in paths:
        folder = _os.path.dirname(p)
        if folder:
            _os.makedirs(folder, exist_ok=True)
        # mkstemp: O_CREAT | O_EXCL, a fresh name (nothing planted there is opened)
        fd, tmp = _tempfile.mkstemp(
            prefix="." + _os.path.basename(p) + ".", suffix=".podia.tmp", dir=folder or "."
        )
        try:
            with _os.fdopen(fd, "wb") as f:
                umask = _os.umask(0)
                _os.umask(umask)
                _os.fchmod(f.fileno(), 0o666 & ~umask)  # as an ordinary new file (mkstemp makes 0600)
                fig.savefig(f, dpi=dpi, format=_os.path.splitext(p)[1][1:])
                f.flush()
                _os.fsync(f.fileno())
            _os.replace(tmp, p)
        except BaseException:
            if _os.path.lexists(tmp):
                _os.unlink(tmp)
            raise
    return paths


def _grid(sweep, column):
    """A cells column as a (len(b), len(a)) array over the two axes (a across, b up)."""
    if len(sweep.axes) != 2:
        raise ValueError(f"phase map: needs a sweep over two axes (this one has {len(sweep.axes)})")
    a, b = sweep.axes
    cells = sweep.cells
    av, bv = _np.unique(cells[a].to_numpy()), _np.unique(cells[b].to_numpy())
    grid = _np.full((len(bv), len(av)), _np.nan)
    ia, ib = _np.searchsorted(av, cells[a].to_numpy()), _np.searchsorted(bv, cells[b].to_numpy())
    grid[ib, ia] = column(cells)
    return a, b, av, bv, grid


def _edges(v):
    """Cell edges around sorted centres (half-way between; one step beyond the ends). An axis
    with one value has no step to take: its edges are -0.5 and 0.5 around position 0 (see
    :func:`_one_value_axis`), not a range made up around the value."""
    if len(v) == 1:
        return _np.array([-0.5, 0.5])
    mid = (v[1:] + v[:-1]) / 2
    return _np.concatenate([[2 * v[0] - mid[0]], mid, [2 * v[-1] - mid[-1]]])


def _one_value_axis(axis, name, values):
    """An axis of one value drawn as what it is: one tick at the value, no range around it."""
    if len(values) != 1:
        return False
    axis.set_ticks([0])
    axis.set_ticklabels([f"{values[0]:g}"])
    axis.set_label_text(f"{name} (one value)")
    return True


def gait_of_cells(cells, fail_threshold=0.5):
    """Each cell's category as an index into GAITS: unstable when at least ``fail_threshold``
    of its runs failed, else the more frequent of crawl and bounce."""
    fail = cells["fail_fraction"].to_numpy()
    bounce = cells["bounce_fraction"].to_numpy() > cells["crawl_fraction"].to_numpy()
    return _np.where(fail >= fail_threshold, 0, _np.where(bounce, 2, 1))


def phase_map(sweep, kind="gait", value="bounce_fraction", limits=True, ax=None, path=None, formats=("png", "pdf", "svg")):
    """The phase map of a two-axis sweep (a :class:`podia.Sweep`).

    ``kind="gait"``: each cell coloured unstable / crawl / bounce (:func:`gait_of_cells`);
    ``kind="fraction"``: the cells column ``value`` (``bounce_fraction``, ``fail_fraction``,
    ``p_mean``, ``speed_mean``, ...) as a colour map. ``limits`` draws sweep.json's stability
    limits (lower, upper, boundary) over it.

    >>> fig = podia.plot.phase_map(s, kind="fraction", value="p_mean", path="phase_p.svg")  # doctest: +SKIP
    """
    fig = ax.figure if ax is not None else _Figure(figsize=(6, 4.5), layout="constrained")
    ax = ax if ax is not None else fig.add_subplot()
    if kind == "gait":
        a, b, av, bv, grid = _grid(sweep, gait_of_cells)
        mesh = ax.pcolormesh(_edges(av), _edges(bv), grid, cmap=_ListedColormap(_GAIT_COLOURS), vmin=-0.5, vmax=2.5)
        bar = fig.colorbar(mesh, ax=ax, ticks=[0, 1, 2])
        bar.ax.set_yticklabels(GAITS)
    elif kind == "fraction":
        if value not in sweep.cells.columns:
            raise ValueError(f"phase map: no cells column '{value}' (have {', '.join(sweep.cells.columns)})")
        a, b, av, bv, grid = _grid(sweep, lambda c: c[value].to_numpy())
        frac = value.endswith("_fraction")
        mesh = ax.pcolormesh(_edges(av), _edges(bv), grid, cmap="viridis",
                             vmin=0 if frac else None, vmax=1 if frac else None)
        fig.colorbar(mesh, ax=ax, label=value)
    else:
        raise ValueError(f"phase map: kind '{kind}': must be gait or fraction")
    one_a = _one_value_axis(ax.xaxis, a, av)
    one_b = _one_value_axis(ax.yaxis, b, bv)
    lim = sweep.limits
    if limits and lim and not one_b:  # a limit is a value along b: none to draw on a one-value b
        for name, style in (("lower", "k--"), ("upper", "k-"), ("boundary", "w:")):
            curve = lim.get(name) or {}
            x = _np.asarray(curve.get("along", []), dtype=float)
            y = _np.asarray([_np.nan if v is None else v for v in curve.get("value", [])], dtype=float)
            if one_a:
                x = _np.zeros_like(x)
            ok = _np.isfinite(x) & _np.isfinite(y)
            if ok.sum() >= 2:
                ax.plot(x[ok], y[ok], style, lw=1.5, label=name)
            elif ok.sum() == 1:  # one point: a marker, so that the legend names what is drawn
                ax.plot(x[ok], y[ok], style[0] + "o", ms=6, label=name)
        if ax.get_legend_handles_labels()[0]:
            ax.legend(loc="upper left", fontsize="small")
    if not one_a:
        ax.set_xlabel(a)
    if not one_b:
        ax.set_ylabel(b)
    ax.set_title(f"{len(sweep.results)} runs, {len(sweep.cells)} cells")
    if path is not None:
        save(fig, path, formats)
    return fig


def robustness(sweep, path=None, formats=("png", "pdf", "svg")):
    """The Monte Carlo robustness figure of a perturbation sweep (robust-ic, robust-fmax):
    failure rate, p, x-displacement and mean height against the noise level; runs as dots
    (failed runs grey), the mean +- std of the successful runs as a band.

    >>> s = podia.sweep(preset="robust-ic", set={"perturb.runs": 4, "t_end": 10})
    >>> fig = podia.plot.robustness(s, path="robustness.png")  # doctest: +SKIP
    """
    if len(sweep.axes) != 1:
        raise ValueError("robustness: needs a sweep over one noise level (a [perturb] sweep)")
    level = sweep.axes[0]
    r = sweep.results
    x = r[level].to_numpy()
    ok = (r["status"] == "ok").to_numpy()
    levels = _np.unique(x)
    fig = _Figure(figsize=(9, 6.5), layout="constrained")
    axes = fig.subplots(2, 2, sharex=True)
    rate = [1 - ok[x == v].mean() for v in levels]
    axes[0, 0].plot(levels, rate, "o-", color="#c0392b")
    axes[0, 0].set_ylim(-0.05, 1.05)
    axes[0, 0].set_ylabel("failure rate")
    width = (levels.max() - levels.min()) / max(len(levels), 1) * 0.15 if len(levels) > 1 else 0.01
    jitter = _np.random.default_rng(0).uniform(-width, width, len(x))
    for ax, col in zip((axes[0, 1], axes[1, 0], axes[1, 1]), ("mean_p", "x_displacement", "mean_height")):
        y = r[col].to_numpy(dtype=float)
        ax.scatter(x[~ok] + jitter[~ok], y[~ok], s=6, color="#b0b0b0")
        ax.scatter(x[ok] + jitter[ok], y[ok], s=6, color="#3b75af")
        mean = _np.array([_np.nanmean(y[(x == v) & ok]) if ((x == v) & ok).any() else _np.nan for v in levels])
        std = _np.array([_np.nanstd(y[(x == v) & ok]) if ((x == v) & ok).sum() > 1 else 0.0 for v in levels])
        ax.plot(levels, mean, "-", color="#1f3b5a")
        ax.fill_between(levels, mean - std, mean + std, color="#3b75af", alpha=0.25)
        ax.set_ylabel(col)
    for ax in axes[1]:
        ax.set_xlabel(level)
    if path is not None:
        save(fig, path, formats)
    return fig


def run_figure(run, path=None, formats=("png", "pdf", "svg"), window=None):
    """The figure of one run (a :class:`podia.Run`): the body's path, the tilt, the foot
    angles, lengths and active forces against time, the events as ticks. ``window=(a, b)``:
    only the samples and events with a <= t <= b (the path too), on a time axis from a to b.

    >>> fig = podia.plot.run_figure(podia.simulate(preset="crawl", t_end=20), path="run.pdf")  # doctest: +SKIP
    """
    t = run.t
    keep = _np.ones(len(t), dtype=bool)
    ev = run.events
    if window is not None:
        a, b = (float(w) for w in window)
        if not a < b:
            raise ValueError(f"run_figure: window=({a:g}, {b:g}) must have a < b")
        keep = (t >= a) & (t <= b)
        if not keep.any():
            raise ValueError(f"run_figure: no samples in window=({a:g}, {b:g}) (the run has t = {t[0]:g} .. {t[-1]:g})")
        ev = ev[(ev["t"] >= a) & (ev["t"] <= b)]
    t = t[keep]
    fig = _Figure(figsize=(10, 8), layout="constrained")
    axes = fig.subplots(3, 2)
    axes[0, 0].plot(run.x[keep], run.y[keep], color="#1f3b5a")
    axes[0, 0].set_xlabel("x")
    axes[0, 0].set_ylabel("y")
    axes[0, 0].set_title("path of the body")
    axes[0, 1].plot(t, run.beta[keep], color="#1f3b5a")
    axes[0, 1].set_ylabel("beta (rad)")
    for ax, data, name in ((axes[1, 0], run.theta, "theta (rad)"), (axes[1, 1], run.l, "l"),
                           (axes[2, 0], run.fa, "fa")):
        for n in range(run.feet):
            ax.plot(t, data[n][keep], lw=0.7)
        ax.set_ylabel(name)
    kinds = sorted(ev["kind"].unique()) if len(ev) else []
    for i, k in enumerate(kinds):
        e = ev[ev["kind"] == k]
        axes[2, 1].plot(e["t"], e["foot"] + 0.15 * (i - len(kinds) / 2), "|", ms=5, label=k)
    axes[2, 1].set_ylabel("foot")
    if kinds:
        axes[2, 1].legend(loc="upper right", fontsize="x-small", ncol=len(kinds))
    for ax in (axes[0, 1], axes[1, 0], axes[1, 1], axes[2, 0], axes[2, 1]):
        ax.set_xlabel("t")
        if window is not None:
            ax.set_xlim(a, b)
    v = run.verdict
    fig.suptitle(f"{run.feet} feet: {v['status']}, {v['gait'] if v['status'] == 'ok' else v['failure']}")
    if path is not None:
        save(fig, path, formats)
    return fig
