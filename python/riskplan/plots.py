"""Figures of planning and simulation results (matplotlib, optional: ``pip install riskplan[plot]``).

Drawn with matplotlib's object-oriented API (``matplotlib.figure.Figure``; never ``pyplot`` or
``matplotlib.use``), so the caller's backend is left as it is. Every ``plot_*`` function takes an
optional ``ax`` to draw into (a new Figure when None) and returns the Figure; in a script that
wants a window, pass Axes from ``matplotlib.pyplot.subplots`` and call ``pyplot.show()``.
"""

from __future__ import annotations

import io
import math
import os
from typing import Optional, Sequence, Tuple, Union

from riskplan._io import atomic_write_bytes
from riskplan.planning import Sweep, cost_unit_label

__all__ = ["plot_sweep", "plot_runs", "plot_reliability", "draw_reliability", "check_figure_path"]


def _formats() -> Sequence[str]:
    """The file suffixes matplotlib can write (without the dot), or () without matplotlib."""
    try:
        from matplotlib.backend_bases import FigureCanvasBase
    except ImportError:
        return ()
    return sorted(FigureCanvasBase.get_supported_filetypes())


def check_figure_path(path: Union[str, os.PathLike]) -> str:
    """``path`` as a figure file name, or a ValueError that says what is wrong with it: a folder, or
    a suffix matplotlib cannot write (no suffix writes PNG)."""
    from riskplan.scenario.errors import shorten

    p = os.fsdecode(os.fspath(path))
    formats = _formats()
    expected = "a figure file name ending in " + (", ".join("." + f for f in formats) if formats else
                                                  ".png, .svg or .pdf")
    if os.path.isdir(p) or p.endswith(("/", os.sep)):
        raise ValueError(f"expected {expected}, got the folder {shorten(p)!r}")
    ext = os.path.splitext(p)[1].lstrip(".").lower()
    if ext and formats and ext not in formats:
        raise ValueError(f"expected {expected} (matplotlib's formats), got {shorten(p)!r}")
    return p


def _figure(figsize: Tuple[float, float], panels: int, width_ratios: Sequence[float]):
    """A new Figure with ``panels`` Axes side by side (no pyplot: the backend stays the caller's)."""
    try:
        from matplotlib.figure import Figure
    except ImportError as e:  # the one optional dependency of the figures
        raise RuntimeError("plotting needs matplotlib: pip install 'riskplan[plot]' (or pip install matplotlib)") from e
    fig = Figure(figsize=figsize, layout="tight")
    axes = fig.subplots(1, panels, gridspec_kw={"width_ratios": list(width_ratios)}, squeeze=False)[0]
    return fig, list(axes)


def _panels(ax, figsize: Tuple[float, float], width_ratios: Sequence[float]):
    """The Figure and the Axes of a two-panel plot: a new Figure when ``ax`` is None; one Axes (the
    first panel only, the second left out: None); or a pair of Axes (both panels, each where the
    caller put it)."""
    if ax is None:
        fig, (a, b) = _figure(figsize, 2, width_ratios)
        return fig, a, b, True
    if isinstance(ax, (list, tuple)):
        if len(ax) != 2:
            raise ValueError(f"ax: expected one matplotlib Axes or a pair of them, got a sequence of {len(ax)}")
        return ax[0].figure, ax[0], ax[1], False
    return ax.figure, ax, None, False


def _colors():
    from matplotlib import rcParams

    return rcParams["axes.prop_cycle"].by_key()["color"]


def plot_sweep(sweep: Sweep, path: Optional[Union[str, os.PathLike]] = None, title: Optional[str] = None,
               cost_unit: Optional[str] = None, ax=None):
    """The candidate plans of a gamma sweep: each candidate's certainty equivalent at the gammas
    for which it is optimal (left; at gamma = 1 it is the expected cost, and a risk-averse
    candidate takes over where the curve switches), and each candidate's expected cost with one
    standard deviation of the cost, and its goal probability (right).

    ``cost_unit`` labels the cost axes (e.g. "min"; default: from ``sweep.cost_unit_s``, or "cost
    units of the model" when the model's files state none).

    ``ax``: None (a new Figure with both panels), one matplotlib Axes (the left panel only) or a
    pair of Axes (both panels). Returns the Figure (``ax``'s when given); with ``path`` it is also
    written there (PNG, SVG or PDF by the file's extension), atomically (``riskplan._io``), so that
    a failed write leaves an earlier figure as it was.
    """
    if cost_unit is None:
        cost_unit = cost_unit_label(sweep.cost_unit_s)
    fig, ax, bx, own = _panels(ax, (11, 4.2), (3, 2))
    colors = _colors()
    for i, c in enumerate(sweep.candidates):
        pts = sorted(zip(c.gammas, c.certainty_equivalents))
        ax.plot([g for g, _ in pts], [ce for _, ce in pts], "o", ms=4, color=colors[i % len(colors)],
                label=f"{c.id}: E[C] {c.expected_cost:.4g} {cost_unit}, gamma {min(c.gammas):.2f}-{max(c.gammas):.2f}")
    for g in sweep.infeasible_gammas:
        ax.axvline(g, color="0.8", lw=0.8, zorder=0)
    ax.set_xlabel("risk parameter gamma (1: risk-neutral)")
    ax.set_ylabel(f"certainty equivalent of the optimal plan ({cost_unit})")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8, loc="best")
    if sweep.infeasible_gammas:
        ax.set_title(f"{len(sweep.infeasible_gammas)} gammas without a finite-utility policy (grey)", fontsize=9)
    ids = [c.id for c in sweep.candidates]
    if bx is not None:
        _sweep_bars(bx, sweep, ids, colors, cost_unit)
    if own:
        fig.suptitle(title or f"{len(ids)} candidate plans over {len(sweep.gammas)} gammas")
    elif title:
        ax.set_title(title)
    _save(fig, path)
    return fig


def _sweep_bars(bx, sweep: Sweep, ids, colors, cost_unit: str) -> None:
    """The right panel of :func:`plot_sweep`: expected cost with one standard deviation, goal probability."""
    means = [c.expected_cost for c in sweep.candidates]
    stds = [math.sqrt(max(c.cost_variance, 0.0)) if math.isfinite(c.cost_variance) else 0.0 for c in sweep.candidates]
    x = list(range(len(ids)))
    bx.bar(x, means, yerr=stds, capsize=4, color=[colors[i % len(colors)] for i in x], alpha=0.8)
    bx.set_xticks(x, ids)
    bx.set_ylabel(f"expected cost ({cost_unit}; bars: one standard deviation)")
    px = bx.twinx()
    px.plot(x, [c.goal_probability for c in sweep.candidates], "k^--", ms=6, lw=1)
    px.set_ylabel("goal probability (triangles)")
    px.set_ylim(0, 1.05)


def _save(fig, path: Optional[Union[str, os.PathLike]]) -> None:
    """Write ``fig`` to ``path`` (format from the extension, PNG without one) atomically."""
    if path is None:
        return
    path = check_figure_path(path)
    ext = os.path.splitext(path)[1].lstrip(".").lower()
    formats = fig.canvas.get_supported_filetypes()
    if ext and ext not in formats:
        raise ValueError(f"cannot write the figure {path}: the extension .{ext} is not a figure format "
                         f"(expected one of {', '.join('.' + f for f in sorted(formats))})")
    buf = io.BytesIO()
    fig.savefig(buf, format=ext or None, dpi=120)
    try:
        atomic_write_bytes(path, buf.getvalue())
    except OSError as e:  # name the file the user asked for, not the temporary one
        raise OSError(e.errno, f"cannot write the figure {path}: {e.strerror or e}") from e


def plot_runs(sim, trajectory, path: Optional[Union[str, os.PathLike]] = None, scenario=None, title: Optional[str] = None,
              ax=None):
    """Simulated runs of one trajectory (``riskplan.simulate.Simulation`` with histories): the
    kept runs' true paths over the reference in a top view, with the scene's objects as their
    bounding circles when ``scenario`` is given (left), and each run's clearance over time with
    the warning distance (right). ``ax``: None (a new Figure), one Axes (the top view only) or a
    pair (both panels). Returns the Figure (``ax``'s when given); with ``path`` it is written there
    atomically."""
    fig, ax, bx, own = _panels(ax, (12, 5), (1, 1))
    ref = trajectory.position
    ax.plot(ref[:, 0], ref[:, 1], "k--", lw=1.2, label=f"reference {trajectory.plan_id}", zorder=3)
    if scenario is not None:
        from matplotlib.patches import Circle

        from riskplan.scenario import object_bounding_circles

        for name, (cx, cy, r) in object_bounding_circles(scenario).items():
            ax.add_patch(Circle((cx, cy), r, color="0.75", alpha=0.5, zorder=1))
            ax.annotate(name, (cx, cy), fontsize=6, ha="center", color="0.3")
    colors = _colors()
    for j, (run, h) in enumerate(sorted(sim.histories.items())):
        pos = h.position_m
        ax.plot(pos[:, 0], pos[:, 1], "-", lw=0.9, color=colors[j % len(colors)], label=f"run {run}: {sim.outcome[run]}",
                zorder=2)
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel("x east (m)")
    ax.set_ylabel("y north (m)")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7, loc="best")
    if bx is not None:
        _clearances(bx, sim, colors)
    heading = title or (f"{sim.plan_id}: {len(sim.histories)} of {sim.runs} runs (seed {sim.seed}); "
                        f"{int(sim.collided.sum())} collided")
    if own:
        fig.suptitle(heading)
    else:
        ax.set_title(heading, fontsize=9)
    _save(fig, path)
    return fig


def _clearances(bx, sim, colors) -> None:
    """The right panel of :func:`plot_runs`: each kept run's clearance over time, the warning distance."""
    for j, (run, h) in enumerate(sorted(sim.histories.items())):
        bx.plot(h.t_s, h.clearance_m, "-", lw=0.9, color=colors[j % len(colors)], label=f"run {run}")
    warning = getattr(sim, "warning_distance_m", None)
    if warning:
        bx.axhline(warning, color="tab:orange", lw=0.8, ls=":", label=f"warning {warning:g} m")
    bx.axhline(0.0, color="tab:red", lw=0.8)
    bx.set_xlabel("time (s)")
    bx.set_ylabel("clearance of the hull (m)")
    bx.set_ylim(bottom=min(0.0, bx.get_ylim()[0]))
    bx.grid(alpha=0.3)
    bx.legend(fontsize=7, loc="best")


def plot_reliability(doc, path: Optional[Union[str, os.PathLike]] = None, title: Optional[str] = None, ax=None):
    """The reliability diagram of a calibration (``riskplan.calibrate.CalibrationFile``): each
    edge's predicted collision probability against the simulated frequency with its Wilson
    interval; points on the diagonal are calibrated, above it the model underestimates the risk.
    ``ax``: the Axes to draw into (None: a new Figure). Returns the Figure (``ax``'s when given);
    with ``path`` it is written there atomically."""
    if ax is None:
        fig, (ax,) = _figure((6, 5.5), 1, (1,))
    else:
        fig = ax.figure
    draw_reliability(ax, doc, title)
    _save(fig, path)
    return fig


def draw_reliability(ax, doc, title: Optional[str] = None) -> None:
    """Draw the reliability diagram of :func:`plot_reliability` into the matplotlib Axes ``ax``
    (no pyplot: the report draws into its own ``matplotlib.figure.Figure``)."""
    flown = [e for e in doc.edges if e.observed is not None]
    xs = [e.predicted for e in flown]
    ys = [e.observed for e in flown]
    lo = [e.observed - e.interval[0] for e in flown]
    hi = [e.interval[1] - e.observed for e in flown]
    cols = ["tab:blue" if e.within else "tab:red" for e in flown]
    ax.errorbar(xs, ys, yerr=[lo, hi], fmt="none", ecolor="0.6", lw=0.8, zorder=1)
    ax.scatter(xs, ys, c=cols, s=18, zorder=2)
    top = max([0.05] + xs + [e.interval[1] for e in flown])
    ax.plot([0, top], [0, top], "k--", lw=0.8)
    ax.set_xlim(-0.02 * top, 1.05 * top)
    ax.set_ylim(-0.02 * top, 1.05 * top)
    ax.set_xlabel("predicted collision probability (roadmap)")
    ax.set_ylabel(f"simulated frequency ({doc.runs} runs; {doc.confidence:.0%} Wilson interval)")
    ax.grid(alpha=0.3)
    sm = doc.summary
    ax.set_title(title or f"{doc.scenario}: {sm.within} of {sm.flown} edges within the interval (red: outside)",
                 fontsize=9)
