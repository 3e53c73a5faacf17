"""The report's figures, drawn with matplotlib's object-oriented API (``matplotlib.figure.Figure``;
never ``pyplot`` or ``matplotlib.use``, so the caller's backend is left as it is).

Every ``plot_*`` function takes the :class:`~riskplan.report.data.ReportData` and an optional
matplotlib Axes ``ax`` to draw into (a new Figure when None) and returns the Figure. A function
whose data are missing raises :class:`MissingData` with the note the page shows instead.
"""

from __future__ import annotations

import math
from typing import Any, Dict, List, Optional, Tuple

import numpy as np

from riskplan.report.data import ReportData

__all__ = ["MissingData", "plan_colors", "plot_exec_time", "plot_map", "plot_gamma", "plot_predicted",
           "plot_calibration", "plot_edge_calibration", "VIOLIN_MIN_RUNS", "exec_counts_label", "predicted_failure", "predicted_means"]

#: Fewer completed runs than this draw a box plot instead of a violin (a kernel estimate of a few
#: points shows the kernel more than the data).
VIOLIN_MIN_RUNS = 20
#: The flown paths on the map: thin and dark, over the planned paths' colours.
FLOWN_COLOR, FLOWN_LW = "#111111", 0.7

_CANDIDATE_COLORS = ("#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#17becf", "#bcbd22", "#e377c2")
_ROUTE_COLORS = ("#8c564b", "#7f7f7f", "#4b0082", "#006400", "#b8860b", "#2f4f4f")
_LEGEND = 8.5  # legend font size (pt)


class MissingData(LookupError):
    """A figure cannot be drawn: its data are not in the store or the artifacts (the message says what)."""


def _new(ax, figsize: Tuple[float, float]):
    """The Axes to draw into and its Figure: ``ax``, or a new Figure with one Axes."""
    if ax is not None:
        return ax.figure, ax
    from matplotlib.figure import Figure

    fig = Figure(figsize=figsize, dpi=110, layout="constrained")
    return fig, fig.add_subplot()


def _style(ax) -> None:
    """Readable sizes at the report's width (the title 11 pt, labels 10 pt, ticks 9 pt) and a light grid."""
    ax.title.set_fontsize(11)
    ax.xaxis.label.set_fontsize(10)
    ax.yaxis.label.set_fontsize(10)
    ax.tick_params(labelsize=9)
    ax.grid(alpha=0.3, lw=0.6)


def plan_colors(data: ReportData) -> Dict[str, str]:
    """One colour per plan, the same in every figure: candidates from one palette, routes from another."""
    out: Dict[str, str] = {}
    nc = nr = 0
    for p in data.plans:
        if p.source == "route":
            out[p.plan_id] = _ROUTE_COLORS[nr % len(_ROUTE_COLORS)]
            nr += 1
        else:
            out[p.plan_id] = _CANDIDATE_COLORS[nc % len(_CANDIDATE_COLORS)]
            nc += 1
    return out


def _tick_labels(ax, data: ReportData, ids: List[str], extra: Optional[List[str]] = None) -> None:
    """Mark the selected plan's tick label (bold, with a star) and the runner-up's (italic);
    ``extra``: a second line under each label."""
    labels = [(f"{pid} \u2605" if pid == data.chosen else pid) + (f"\n{extra[i]}" if extra else "")
              for i, pid in enumerate(ids)]
    ax.set_xticks(range(len(ids)), labels)
    for t, pid in zip(ax.get_xticklabels(), ids):
        if pid == data.chosen:
            t.set_fontweight("bold")
        elif pid == data.runner_up:
            t.set_fontstyle("italic")


# --- execution time per plan (the paper's Fig. 2) ------------------------------------------------


def exec_counts_label(n: int, collided: int, failed: int) -> str:
    """The lines under a plan in :func:`plot_exec_time`: its collided and failed runs of all ``n``."""
    return f"{collided} coll.\n{failed} fail. / {n}"


def plot_exec_time(data: ReportData, ax=None):
    """Execution time of the completed runs per plan: violins with the median and quartiles when
    every plan has at least :data:`VIOLIN_MIN_RUNS` completed runs, box plots for all otherwise (one
    kind per figure, so plans compare at a glance), the nominal duration of the plan's trajectory
    (diamond), and under each plan its collided and failed (not completed) runs out of all its runs
    (:func:`exec_counts_label`)."""
    ids = [pid for pid in data.plan_ids if data.counts(pid)[0] > 0]
    if not ids:
        raise MissingData("no runs in the store: the execution-time plot is left out")
    fig, ax = _new(ax, (max(6.0, 1.2 + 1.1 * len(ids)), 4.8))
    colors = plan_colors(data)
    times = [data.completed_times(pid) for pid in ids]
    violins = all(t.size >= VIOLIN_MIN_RUNS for t in times)
    for i, (pid, t) in enumerate(zip(ids, times)):
        if t.size == 0:
            continue
        if violins and float(np.ptp(t)) > 0.0:  # a constant sample has no density to draw
            v = ax.violinplot([t], positions=[i], widths=0.8, showextrema=False)
            for body in v["bodies"]:
                body.set_facecolor(colors[pid])
                body.set_edgecolor("0.2")
                body.set_alpha(0.55)
            q1, med, q3 = np.percentile(t, [25, 50, 75])
            ax.vlines(i, q1, q3, color="0.15", lw=4)
            ax.scatter([i], [med], color="white", edgecolor="0.15", s=22, zorder=3)
        else:
            b = ax.boxplot([t], positions=[i], widths=0.5, patch_artist=True, showfliers=True,
                           medianprops={"color": "0.1"})
            for box in b["boxes"]:
                box.set_facecolor(colors[pid])
                box.set_alpha(0.6)
    nominal = [(i, data.plan(pid).info.get("duration_s")) for i, pid in enumerate(ids)]
    nominal = [(i, d) for i, d in nominal if d is not None]
    if nominal:
        ax.scatter([i for i, _ in nominal], [d for _, d in nominal], marker="D", s=26, color="black", zorder=4,
                   label="nominal duration of the trajectory")
        ax.legend(loc="best", fontsize=_LEGEND)
    _tick_labels(ax, data, ids, [exec_counts_label(*data.counts(pid)) for pid in ids])
    ax.set_xlim(-0.6, len(ids) - 0.4)
    ax.set_xlabel("plan (\u2605 selected); under each: collided and failed runs of all its runs")
    ax.set_ylabel("execution time of completed runs (s)")
    ax.set_title("Simulated execution time per plan")
    _style(ax)
    return fig


# --- the top-down map ----------------------------------------------------------------------------


def _footprint(ax, q, **kw) -> None:
    """The horizontal footprint of one primitive (a scene Primitive) as a patch."""
    from matplotlib.patches import Circle, Polygon, Rectangle

    if q.kind == "box":
        hx, hy = q.half_extents[0], q.half_extents[1]
        c, s = math.cos(q.yaw), math.sin(q.yaw)
        corners = [(q.center[0] + c * x - s * y, q.center[1] + s * x + c * y)
                   for x, y in ((-hx, -hy), (hx, -hy), (hx, hy), (-hx, hy))]
        ax.add_patch(Polygon(corners, closed=True, **kw))
    elif q.kind == "sphere" or (q.kind == "cylinder" and abs(q.axis[2]) > 0.999):
        ax.add_patch(Circle((q.center[0], q.center[1]), q.radius, **kw))
    elif q.kind in ("cylinder", "capsule"):
        # A horizontal (or tilted) round part: the rectangle its axis sweeps, widened by the radius.
        if q.kind == "capsule":
            a, b = q.p0, q.p1
        else:
            h = q.height / 2
            a = tuple(q.center[i] - h * q.axis[i] for i in range(3))
            b = tuple(q.center[i] + h * q.axis[i] for i in range(3))
        dx, dy = b[0] - a[0], b[1] - a[1]
        L = math.hypot(dx, dy)
        ux, uy = (dx / L, dy / L) if L > 0 else (1.0, 0.0)
        nx, ny = -uy * q.radius, ux * q.radius
        ex, ey = (ux * q.radius, uy * q.radius) if q.kind == "capsule" else (0.0, 0.0)
        corners = [(a[0] - ex + nx, a[1] - ey + ny), (b[0] + ex + nx, b[1] + ey + ny),
                   (b[0] + ex - nx, b[1] + ey - ny), (a[0] - ex - nx, a[1] - ey - ny)]
        ax.add_patch(Polygon(corners, closed=True, **kw))
    else:  # a mesh: its bounding box
        lo, hi = q.aabb()
        ax.add_patch(Rectangle((lo[0], lo[1]), hi[0] - lo[0], hi[1] - lo[1], **kw))


def _flown_plans(data: ReportData) -> List[str]:
    """The plans whose flown histories are drawn: the selected one's when it has some, else all."""
    if data.chosen and data.histories.get(data.chosen):
        return [data.chosen]
    return [pid for pid in data.plan_ids if data.histories.get(pid)]


def _extent(data: ReportData, margin_m: float = 5.0) -> Optional[Tuple[float, float, float, float]]:
    """(x0, y0, x1, y1) around the planned paths and the structures, ``margin_m`` wider; None without either."""
    pts = [p[:, :2] for p in data.paths.values()]
    for q in data.primitives or []:
        lo, hi = q.aabb()
        pts.append(np.array([[lo[0], lo[1]], [hi[0], hi[1]]]))
    if not pts:
        return None
    xy = np.concatenate(pts)
    lo, hi = xy.min(axis=0) - margin_m, xy.max(axis=0) + margin_m
    return float(lo[0]), float(lo[1]), float(hi[0]), float(hi[1])


def plot_map(data: ReportData, ax=None, max_flown: int = 5):
    """Top-down map: the occupancy slice of the map at the mission depth (grey: occupied, light:
    unknown, white: free), the true structures' footprints (red outlines), every plan's planned
    path (candidates solid, routes dashed; the selected one thick with a dark halo), and the flown
    paths of up to ``max_flown`` stored runs (thin lines) of the selected plan (of every plan with
    histories when it has none)."""
    if not data.paths and data.map_slice is None and not data.primitives:
        raise MissingData("no planned path, map or scenario could be read: the map is left out")
    from matplotlib.colors import ListedColormap
    import matplotlib.patheffects as pe
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch

    box = _extent(data)
    aspect = 1.0 if box is None else (box[3] - box[1]) / max(box[2] - box[0], 1e-9)
    # About 5.5 in of the width for the map, the rest for the legend; the height follows the map's aspect.
    own = ax is None
    fig, ax = _new(ax, (8.6, min(10.0, max(4.0, 5.5 * aspect + 1.0))))
    colors = plan_colors(data)
    handles: List[Any] = []
    m = data.map_slice
    if m is not None:
        cmap = ListedColormap(["#e6e6e6", "#ffffff", "#4d4d4d"])
        ax.pcolormesh(m.x_edges, m.y_edges, m.state, cmap=cmap, vmin=-0.5, vmax=2.5, shading="flat",
                      rasterized=True, zorder=0)
        handles += [Patch(facecolor="#4d4d4d", label="occupied (sonar map)"),
                    Patch(facecolor="#e6e6e6", edgecolor="0.7", label="unknown")]
    for q in data.primitives or []:
        _footprint(ax, q, facecolor="none", edgecolor="#c0392b", lw=1.0, zorder=1)
    if data.primitives:
        handles.append(Patch(facecolor="none", edgecolor="#c0392b", label="true structures (footprints)"))
    for pid in data.plan_ids:
        path = data.paths.get(pid)
        if path is None:
            continue
        route = data.plan(pid).source == "route"
        chosen = pid == data.chosen
        kw = dict(color=colors[pid], lw=3.0 if chosen else 1.4, ls="--" if route else "-", zorder=4 if chosen else 3)
        if chosen:
            kw["path_effects"] = [pe.Stroke(linewidth=5.0, foreground="0.1"), pe.Normal()]
        ax.plot(path[:, 0], path[:, 1], **kw)
        handles.append(Line2D([], [], color=colors[pid], lw=kw["lw"], ls=kw["ls"],
                              label=f"{pid}{' (selected)' if chosen else ''}{' route' if route else ''}"))
    flown = 0
    for pid in _flown_plans(data):
        for run, h in sorted(data.histories[pid].items())[:max_flown]:
            pos = np.asarray(h.get("position_m", []), dtype=float)
            if pos.ndim != 2 or pos.shape[0] == 0:
                continue
            ax.plot(pos[:, 0], pos[:, 1], color=FLOWN_COLOR, lw=FLOWN_LW, alpha=0.8, zorder=5)
            flown += 1
    if flown:
        handles.append(Line2D([], [], color=FLOWN_COLOR, lw=FLOWN_LW,
                              label=f"flown paths ({flown} runs of {', '.join(_flown_plans(data))})"))
    if data.paths:
        start = next(iter(data.paths.values()))[0]
        ax.plot(start[0], start[1], marker="o", color="black", ms=7, zorder=6, ls="none")
        handles.append(Line2D([], [], marker="o", color="black", ls="none", label="start"))
    if box is not None:
        ax.set_xlim(box[0], box[2])
        ax.set_ylim(box[1], box[3])
    ax.set_aspect("equal", adjustable="box")
    ax.set_xlabel("x east (m)")
    ax.set_ylabel("y north (m)")
    ax.set_title("Top view: planned and flown paths" + (f" over the map at z = {m.z_m:.2f} m" if m is not None else ""))
    if own:  # beside the map (the report saves with a tight bounding box, which takes the legend in)
        ax.legend(handles=handles, loc="upper left", bbox_to_anchor=(1.02, 1.0), borderaxespad=0.0,
                  fontsize=_LEGEND)
    else:
        ax.legend(handles=handles, loc="best", fontsize=_LEGEND)
    _style(ax)
    return fig


# --- gamma -> plan -------------------------------------------------------------------------------


def plot_gamma(data: ReportData, ax=None):
    """Which candidate each swept gamma produced: one row per candidate, a mark at each of its gammas."""
    cands = [p for p in data.plans if p.info.get("gammas")]
    if not cands:
        raise MissingData("no plan records swept gammas: the gamma -> plan chart is left out")
    fig, ax = _new(ax, (7.5, 1.4 + 0.45 * len(cands)))
    colors = plan_colors(data)
    for i, p in enumerate(cands):
        g = np.asarray(p.info["gammas"], dtype=float)
        ax.scatter(g, np.full(g.size, i), marker="|", s=160, lw=1.6, color=colors[p.plan_id])
        ax.annotate(f"{g.size} \u03b3 values", (1.0, i), xycoords=("axes fraction", "data"), xytext=(4, 0),
                    textcoords="offset points", va="center", fontsize=8, color="0.3")
    ax.set_yticks(range(len(cands)), [f"{p.plan_id} \u2605" if p.plan_id == data.chosen else p.plan_id for p in cands])
    ax.set_ylim(-0.6, len(cands) - 0.4)
    ax.invert_yaxis()
    ax.set_xlabel("risk parameter \u03b3 (1: risk-neutral; smaller: more risk-averse)")
    ax.set_ylabel("candidate plan")
    ax.set_title("Candidate plan optimal at each swept \u03b3")
    _style(ax)
    return fig


# --- predicted against simulated -----------------------------------------------------------------


def _step(ax, x, y, **kw) -> None:
    ax.step(np.concatenate([[x[0]], x]), np.concatenate([[0.0], y]), where="post", **kw)


def _predicted_curves(ax, data: ReportData, pid: str, color: str, label: Optional[str]) -> Tuple[float, float]:
    """Draw one candidate's predicted (dashed) and simulated (solid) curves of :func:`plot_predicted`;
    returns the x range they need (every run, and the predicted mass up to 99.9 %)."""
    left, right = np.inf, -np.inf
    pred = data.plan(pid).info["predicted"]
    v = np.asarray(pred["values_s"], dtype=float)
    pr = np.asarray(pred["probabilities"], dtype=float)
    order = np.argsort(v)
    if v.size:
        cdf = np.cumsum(pr[order])
        _step(ax, v[order], cdf, color=color, ls="--", lw=1.4)
        k = min(int(np.searchsorted(cdf, 0.999 * cdf[-1])), v.size - 1)
        left, right = v[order][0], v[order][k]
    t = np.sort(data.completed_times(pid))
    n = data.counts(pid)[0]
    if t.size:
        left, right = min(left, t[0]), max(right, t[-1])
        _step(ax, t, np.arange(1, t.size + 1) / n, color=color, ls="-", lw=1.6, label=label)
    else:
        ax.plot([], [], color=color, label=f"{label or pid} (no completed run)")
    return float(left), float(right)


def predicted_means(data: ReportData, pid: str) -> Tuple[Optional[float], Optional[float]]:
    """(predicted, simulated) mean execution time (s) of the completed missions: the mean of the
    predicted goal-reaching mass, and the mean of the completed runs (None where there is none)."""
    pred = data.plan(pid).info.get("predicted") or {}
    v = np.asarray(pred.get("values_s", []), dtype=float)
    pr = np.asarray(pred.get("probabilities", []), dtype=float)
    t = data.completed_times(pid)
    return (float(v @ pr / pr.sum()) if pr.size and pr.sum() > 0 else None,
            float(np.mean(t)) if t.size else None)


def _predicted_legend(ax, handles, loc: str) -> None:
    from matplotlib.lines import Line2D

    handles = list(handles) + [Line2D([], [], color="0.3", ls="--", label="predicted (MDP)"),
                               Line2D([], [], color="0.3", ls="-", label="simulated")]
    ax.legend(handles=handles, loc=loc, fontsize=_LEGEND)


def plot_predicted(data: ReportData, ax=None):
    """Per planner candidate, the execution time as the MDP predicts it (``info.predicted``,
    dashed) and as simulated (solid), both as P(completed and T <= t): the predicted CDF of the
    goal-reaching mass, and the empirical CDF of the completed runs scaled by their fraction of all
    runs, so each curve ends at its success probability. In a new Figure, one panel per candidate
    side by side (shared axes) with both means; drawn into ``ax``, the candidates overlaid."""
    ids = [p.plan_id for p in data.plans if p.info.get("predicted") and data.counts(p.plan_id)[0] > 0]
    if not ids:
        raise MissingData("no candidate has a predicted distribution (info.predicted) and runs: the "
                          "predicted-against-simulated plot is left out")
    colors = plan_colors(data)
    ylabel = "P(mission completed and T \u2264 t)"
    if ax is not None:
        ranges = [_predicted_curves(ax, data, pid, colors[pid], pid) for pid in ids]
        axes = [ax]
        _predicted_legend(ax, ax.get_legend_handles_labels()[0], "lower right")
        ax.set_title("Predicted (MDP) against simulated execution time")
        ax.set_ylabel(ylabel)
        fig = ax.figure
    else:
        from matplotlib.figure import Figure

        cols = min(3, len(ids))
        rows = -(-len(ids) // cols)
        fig = Figure(figsize=(3.6 * cols + 0.8, 3.1 * rows + 0.6), dpi=110, layout="constrained")
        grid = fig.subplots(rows, cols, sharex=True, sharey=True, squeeze=False)
        axes = [grid[i // cols][i % cols] for i in range(len(ids))]
        for extra in grid.flat[len(ids):]:
            extra.set_visible(False)
        ranges = []
        for a, pid in zip(axes, ids):
            ranges.append(_predicted_curves(a, data, pid, colors[pid], None))
            mp, ms = predicted_means(data, pid)
            a.text(0.97, 0.04, "mean of completed missions\nMDP " + ("\u2013" if mp is None else f"{mp:.1f} s")
                   + ", simulated " + ("\u2013" if ms is None else f"{ms:.1f} s"), transform=a.transAxes, ha="right",
                   va="bottom", fontsize=8, bbox={"facecolor": "white", "alpha": 0.9, "edgecolor": "0.8"})
            a.set_title(f"{pid} \u2605 (selected)" if pid == data.chosen else pid)
        _predicted_legend(axes[0], [], "center right")
        for r in range(rows):
            grid[r][0].set_ylabel(ylabel if r == 0 else "")
        fig.suptitle("Predicted (MDP) against simulated execution time per candidate", fontsize=11)
    left = min(r[0] for r in ranges)
    right = max(r[1] for r in ranges)
    for a in axes:
        if right > left:
            a.set_xlim(left - 0.03 * (right - left), right + 0.03 * (right - left))
        a.set_ylim(0.0, 1.04)
        a.set_xlabel("execution time t (s)")
        _style(a)
    return fig


# --- calibration ---------------------------------------------------------------------------------


def predicted_failure(info: dict) -> Optional[float]:
    """The plan's predicted failure probability: ``predicted.failure_probability``, else
    1 - ``goal_probability``; None for a plan without a model prediction (a route)."""
    pred = info.get("predicted")
    if pred and pred.get("failure_probability") is not None:
        return float(pred["failure_probability"])
    if info.get("goal_probability") is not None:
        return 1.0 - float(info["goal_probability"])
    return None


def plot_calibration(data: ReportData, ax=None):
    """Predicted failure probability of each plan (:func:`predicted_failure`) against the observed
    frequency of failed runs (filled circles, with their Wilson intervals) and of collided runs
    (crosses), from the assessment document. The diagonal is perfect calibration."""
    if data.assessment is None:
        raise MissingData("no assessment document: the calibration plot is left out")
    pts = []
    for p in data.plans:
        a = data.plan_assessment(p.plan_id)
        x = predicted_failure(p.info)
        if a is None or x is None:
            continue
        pts.append((p.plan_id, x, a.get("failure"), a.get("collision")))
    if not pts:
        raise MissingData("no assessed plan has a predicted failure probability: the calibration plot is left out")
    fig, ax = _new(ax, (6.2, 5.4))
    colors = plan_colors(data)
    conf = data.assessment.get("confidence", 0.95)
    top = 0.05
    names: Dict[Tuple[float, float], List[str]] = {}
    for pid, x, fail, coll in pts:
        for prop, failed in ((fail, True), (coll, False)):
            if not prop or prop.get("p") is None:
                continue
            y, lo, hi = prop["p"], prop["low"], prop["high"]
            top = max(top, x, hi)
            # Failures as filled circles with their interval; collisions as crosses on top (often the same runs).
            ax.errorbar([x], [y], yerr=[[y - lo], [hi - y]] if failed else None, fmt="o" if failed else "x",
                        ms=8 if failed else 7, mew=1.0 if failed else 1.8, color=colors[pid] if failed else "0.1",
                        capsize=3, lw=1.0, zorder=3 if failed else 4)
        spot = (round(x, 6), round((fail or coll or {}).get("p", 0.0), 6))
        names.setdefault(spot, []).append(pid)
    for (x, y), pids in names.items():  # plans at the same point share one label
        ax.annotate(", ".join(pids), (x, y), xytext=(7, 4), textcoords="offset points", fontsize=8)
    ax.plot([0, top * 1.05], [0, top * 1.05], "k--", lw=0.8, zorder=1)
    ax.set_xlim(-0.02 * top, 1.05 * top)
    ax.set_ylim(-0.02 * top, 1.05 * top)
    from matplotlib.lines import Line2D

    ax.legend(handles=[Line2D([], [], marker="o", color="0.3", ls="none", label="failed runs (not completed), with "
                              "interval"),
                       Line2D([], [], marker="x", color="0.1", mew=1.8, ls="none", label="collided runs"),
                       Line2D([], [], color="k", ls="--", lw=0.8, label="perfect calibration")], loc="upper left",
              fontsize=_LEGEND)
    if data.collision_model == "recovery":
        ax.text(0.97, 0.03, "model.collision = recovery: in the model a collision\ncosts recovery time, it does not "
                "end the mission,\nso the predicted failures leave collisions out", transform=ax.transAxes,
                ha="right", va="bottom", fontsize=8, color="0.3",
                bbox={"facecolor": "white", "alpha": 0.9, "edgecolor": "0.8"})
    ax.set_xlabel("predicted failure probability (MDP)")
    ax.set_ylabel(f"observed frequency ({conf:.0%} Wilson interval)")
    ax.set_title("Calibration: predicted against simulated failure")
    _style(ax)
    return fig


def plot_edge_calibration(data: ReportData, ax=None):
    """The edge reliability diagram of the calibration the experiment names (``riskplan calibrate``'s
    output), as ``riskplan.plots.plot_reliability`` draws it."""
    if data.calibration is None:
        raise MissingData("the experiment names no calibration (calibration_json): the edge reliability diagram "
                          "is left out")
    from riskplan.plots import draw_reliability

    fig, ax = _new(ax, (6.2, 5.4))
    draw_reliability(ax, data.calibration)
    _style(ax)
    return fig
