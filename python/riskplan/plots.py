"""Figures of planning results (matplotlib, optional: ``pip install riskplan[plot]``)."""

from __future__ import annotations

import io
import math
import os
from typing import Optional, Union

from riskplan._io import atomic_write_bytes
from riskplan.planning import Sweep, cost_unit_label


def _pyplot():
    try:
        import matplotlib
    except ImportError as e:  # the one optional dependency of the figures
        raise RuntimeError("plotting needs matplotlib: pip install 'riskplan[plot]' (or pip install matplotlib)") from e
    matplotlib.use("Agg")  # files only, no display needed
    import matplotlib.pyplot as plt

    return plt


def plot_sweep(sweep: Sweep, path: Optional[Union[str, os.PathLike]] = None, title: Optional[str] = None,
               cost_unit: Optional[str] = None):
    """The candidate plans of a gamma sweep: each candidate's certainty equivalent at the gammas
    for which it is optimal (left; at gamma = 1 it is the expected cost, and a risk-averse
    candidate takes over where the curve switches), and each candidate's expected cost with one
    standard deviation of the cost, and its goal probability (right).

    ``cost_unit`` labels the cost axes (e.g. "min"; default: from ``sweep.cost_unit_s``, or "cost
    units of the model" when the model's files state none).

    Returns the matplotlib Figure; with ``path`` it is also written there (PNG, SVG or PDF by the
    file's extension), atomically (``riskplan._io``), so that a failed write leaves an earlier
    figure as it was.
    """
    plt = _pyplot()
    if cost_unit is None:
        cost_unit = cost_unit_label(sweep.cost_unit_s)
    fig, (ax, bx) = plt.subplots(1, 2, figsize=(11, 4.2), gridspec_kw={"width_ratios": [3, 2]})
    colors = plt.rcParams["axes.prop_cycle"].by_key()["color"]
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
    fig.suptitle(title or f"{len(ids)} candidate plans over {len(sweep.gammas)} gammas")
    fig.tight_layout()
    if path is not None:
        path = os.fspath(path)
        ext = os.path.splitext(path)[1].lstrip(".").lower()
        buf = io.BytesIO()
        fig.savefig(buf, format=ext or None, dpi=120)  # the format from the extension (PNG without one)
        try:
            atomic_write_bytes(path, buf.getvalue())
        except OSError as e:  # name the file the user asked for, not the temporary one
            raise OSError(e.errno, f"cannot write the figure {path}: {e.strerror or e}") from e
    return fig
