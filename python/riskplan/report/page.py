"""The report as one self-contained HTML page (figures inline as base64 PNG, CSS inline, no external
URL) and as PNG files."""

from __future__ import annotations

import base64
import html
import io
import os
from dataclasses import dataclass
from typing import Callable, List, Optional, Union

from riskplan._io import atomic_write_bytes
from riskplan.report import figures as _fig
from riskplan.report.data import ReportData
from riskplan.report.table import table_html

__all__ = ["FIGURES", "FigureSpec", "RenderedFigure", "render", "render_html", "write_html", "write_figures"]

PathLike = Union[str, os.PathLike]
DPI = 110


@dataclass(frozen=True)
class FigureSpec:
    """One figure of the report: ``name`` (its file is ``<name>.png``), heading, caption, and the
    function that draws it (``riskplan.report.figures``)."""

    name: str
    title: str
    caption: str
    draw: Callable


FIGURES = (
    FigureSpec("exec_time", "Execution time per plan",
               "Execution time of the completed simulated runs of each plan (violins, or box plots with few runs; "
               "bar: quartiles, dot: median; diamond: the trajectory's nominal duration). Under each plan: its "
               "collided and failed (not completed) runs of all its runs. As the paper's Fig. 2.", _fig.plot_exec_time),
    FigureSpec("map", "Top view",
               "The occupancy map sliced at the mission depth, the true structures' footprints, every plan's planned "
               "path (candidates solid, hand-written routes dashed, the selected plan thick) and flown paths of "
               "stored runs.", _fig.plot_map),
    FigureSpec("gamma", "Risk parameter \u03b3 \u2192 plan",
               "The candidate plan the planner returned at each swept \u03b3.", _fig.plot_gamma),
    FigureSpec("predicted", "Predicted against simulated execution time",
               "Per candidate, the MDP's execution-time distribution (dashed) and the simulated one (solid), both as "
               "the probability of completing the mission within t.", _fig.plot_predicted),
    FigureSpec("calibration", "Calibration of the failure probability",
               "Each plan's predicted failure probability against the frequency of failed and collided runs, with "
               "Wilson intervals.", _fig.plot_calibration),
    FigureSpec("edge_calibration", "Calibration of the roadmap edges",
               "Each roadmap edge's predicted collision probability against the frequency simulated by "
               "'riskplan calibrate' (blue: the prediction lies within the interval).", _fig.plot_edge_calibration),
)


@dataclass(frozen=True)
class RenderedFigure:
    """A drawn figure: its spec and its PNG bytes, or ``png`` None and the ``note`` saying why not."""

    spec: FigureSpec
    png: Optional[bytes]
    note: Optional[str]


def _png(fig) -> bytes:
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=DPI, bbox_inches="tight", pad_inches=0.08)
    return buf.getvalue()


def render(data: ReportData) -> List[RenderedFigure]:
    """Every figure of :data:`FIGURES`, drawn; one whose data are missing has a note instead."""
    try:
        import matplotlib  # noqa: F401
    except ImportError as e:
        raise RuntimeError("the report needs matplotlib: pip install 'riskplan[plot]' (or pip install matplotlib)") from e
    out = []
    for spec in FIGURES:
        try:
            out.append(RenderedFigure(spec, _png(spec.draw(data)), None))
        except _fig.MissingData as e:
            out.append(RenderedFigure(spec, None, str(e)))
    return out


_CSS = """
body{font-family:"DejaVu Sans",Helvetica,Arial,sans-serif;max-width:1400px;margin:2em auto;padding:0 1em;color:#222;
line-height:1.4}
h1{font-size:1.6em;margin-bottom:.2em}h2{font-size:1.2em;margin-top:1.8em;border-bottom:1px solid #ccc}
.meta{color:#555;font-size:.9em}.meta code{font-size:.95em}
table.metrics{border-collapse:collapse;font-size:.85em;margin:.6em 0}
table.metrics th,table.metrics td{border-bottom:1px solid #ddd;padding:.3em .5em;text-align:right;vertical-align:top}
table.metrics th{border-bottom:2px solid #444;background:#f4f4f4}
table.metrics td.id,table.metrics td.plan,table.metrics th:nth-child(-n+2){text-align:left}
table.metrics td.plan{min-width:14em;max-width:30em;font-size:.85em;color:#333}
table.metrics td{white-space:nowrap}table.metrics td.plan,table.metrics td.mark{white-space:normal}
table.metrics td.mark{min-width:6em;text-align:left}
.scroll{overflow-x:auto}
table.metrics tr.selected{background:#fff4c2;font-weight:bold}
.unit,.ci{color:#666;font-weight:normal;font-size:.9em}
figure{margin:1.2em 0}figure img{max-width:100%;border:1px solid #eee}
figcaption{font-size:.88em;color:#444;max-width:60em}
.notes li{color:#8a4b00}
table.stages td{padding:.1em .8em;text-align:right}table.stages td:first-child{text-align:left}
"""

# Marks the body with the number of images that loaded, for a headless browser to check.
_SCRIPT = """
window.addEventListener('load', function () {
  var imgs = Array.prototype.slice.call(document.images);
  document.body.setAttribute('data-images', String(imgs.length));
  document.body.setAttribute('data-images-loaded',
    String(imgs.filter(function (i) { return i.complete && i.naturalWidth > 0; }).length));
});
"""


def _e(x) -> str:
    return html.escape(str(x))


def _header(data: ReportData) -> str:
    e = data.experiment
    cfg = data.config
    runs = cfg.get("runs")
    lines = [f"<h1>Plan assessment: {_e(e.name)}</h1>",
             "<p class=meta>"
             f"experiment {e.id} of <code>{_e(data.db_path)}</code>, created {_e(e.created_utc)}, riskplan "
             f"{_e(e.code_version)}; seed {e.seed}"
             + (f", {runs} runs per plan asked" if runs is not None else "")
             + (f"; quantity <code>{_e(cfg['quantity'])}</code>" if cfg.get("quantity") else "")
             + f"<br>scenario <code>{_e(cfg.get('scenario_path') or e.scenario_path)}</code></p>"]
    s = data.selection
    if s is not None:
        sep = s.get("separated")
        lines.append("<p><b>Selected plan: " + _e(s.get("chosen")) + "</b>"
                     + (f" (strategy {_e(s['strategy'])})" if s.get("strategy") else "")
                     + (f"; runner-up {_e(s['runner_up'])}" if s.get("runner_up") else "")
                     + ("" if sep is None else f"; statistically separated from it: {'yes' if sep else 'no'}")
                     + "</p>" + (f"<p class=meta>Reason: {_e(s['reason'])}</p>" if s.get("reason") else ""))
    return "\n".join(lines)


def _stages(data: ReportData) -> str:
    st = data.stages
    if not st:
        return ""
    rows = "".join(f"<tr><td>{_e(k)}</td><td>{float(v.get('seconds', 0.0)):.2f} s</td>"
                   f"<td>{'skipped (inputs unchanged)' if v.get('skipped') else ''}</td></tr>"
                   for k, v in st.items() if isinstance(v, dict))
    return f"<h2>Stages</h2><table class=stages>{rows}</table>"


def _assessment_line(data: ReportData) -> str:
    a = data.assessment
    if a is None:
        return ""
    return (f"<p class=meta>Metrics of <code>{_e(a.get('quantity'))}</code> over the completed runs: mean; sample "
            f"variance (divisor n &minus; 1); entropy of the binned distribution in bits (Freedman&ndash;Diaconis "
            f"bins, docs/metrics.md); CVaR of the upper tail at &alpha; = {_e(a.get('alpha'))}. Probabilities over all "
            f"runs with {float(a.get('confidence', 0.95)):.0%} Wilson intervals.</p>")


def render_html(data: ReportData, rendered: Optional[List[RenderedFigure]] = None) -> str:
    """The page as text (``rendered``: figures from :func:`render`, drawn now when None)."""
    rendered = render(data) if rendered is None else rendered
    parts = ["<!DOCTYPE html>", "<html lang=en><head><meta charset=utf-8>",
             f"<title>riskplan report: {_e(data.experiment.name)}</title>", f"<style>{_CSS}</style>",
             f"<script>{_SCRIPT}</script></head><body>", _header(data), "<h2>Risk metrics per plan</h2>",
             _assessment_line(data), f"<div class=scroll>{table_html(data)}</div>"]
    for r in rendered:
        if r.png is None:
            continue
        b64 = base64.b64encode(r.png).decode("ascii")
        parts.append(f"<h2>{_e(r.spec.title)}</h2><figure id=\"fig-{r.spec.name}\"><img alt=\"{_e(r.spec.title)}\" "
                     f"src=\"data:image/png;base64,{b64}\"><figcaption>{_e(r.spec.caption)}</figcaption></figure>")
    notes = list(data.notes) + [r.note for r in rendered if r.note]
    if notes:
        parts.append("<h2>Notes</h2><ul class=notes>" + "".join(f"<li>{_e(n)}</li>" for n in notes) + "</ul>")
    parts.append(_stages(data))
    parts.append("</body></html>\n")
    return "\n".join(p for p in parts if p)


def _write(path: str, payload: bytes) -> None:
    try:
        atomic_write_bytes(path, payload)
    except OSError as e:  # name the file asked for, not the temporary one
        raise OSError(e.errno, f"cannot write {path}: {e.strerror or e}") from e


def write_html(data: ReportData, path: PathLike, rendered: Optional[List[RenderedFigure]] = None) -> str:
    """Write the self-contained page to ``path`` (atomically; its folder is created) and return the path."""
    path = os.fspath(path)
    folder = os.path.dirname(os.path.abspath(path))
    os.makedirs(folder, exist_ok=True)
    _write(path, render_html(data, rendered).encode("utf-8"))
    return path


def write_figures(data: ReportData, folder: PathLike, rendered: Optional[List[RenderedFigure]] = None) -> List[str]:
    """Write every figure that can be drawn to ``folder/<name>.png`` (the folder is created); returns the paths."""
    folder = os.fspath(folder)
    os.makedirs(folder, exist_ok=True)
    out = []
    for r in render(data) if rendered is None else rendered:
        if r.png is not None:
            p = os.path.join(folder, f"{r.spec.name}.png")
            _write(p, r.png)
            out.append(p)
    return out
