"""Reports of an experiment (``riskplan report DB``; docs/report.md): the execution-time plots per
plan (the paper's Fig. 2), a top-down map with the occupancy slice, the true structures and every
plan's planned and flown paths, the gamma -> plan chart, predicted against simulated execution
time, the calibration plots, and the risk metric table, as one self-contained HTML page and as PNG
files.

>>> from riskplan import report
>>> data = report.load("out/tank_field/riskplan.db")            # doctest: +SKIP
>>> report.write_html(data, "out/tank_field/report/report.html")  # doctest: +SKIP
>>> report.write_figures(data, "out/tank_field/report")           # doctest: +SKIP

Figures use matplotlib's object-oriented API only (the caller's backend is untouched); each
``plot_*`` function takes an optional Axes ``ax`` and returns the Figure.
"""

from __future__ import annotations

import os
from dataclasses import dataclass
from typing import List, Optional, Union

from riskplan.report.data import MapSlice, ReportData, ReportError, load, mission_depth
from riskplan.report.figures import (MissingData, plan_colors, plot_calibration, plot_edge_calibration,
                                     plot_exec_time, plot_gamma, plot_map, plot_predicted, predicted_failure,
                                     predicted_means)
from riskplan.report.page import FIGURES, RenderedFigure, render, render_html, write_figures, write_html
from riskplan.report.table import Row, rows, table_html

__all__ = ["load", "ReportData", "ReportError", "MapSlice", "mission_depth", "MissingData", "plan_colors",
           "plot_exec_time", "plot_map", "plot_gamma", "plot_predicted", "plot_calibration", "plot_edge_calibration",
           "predicted_failure", "predicted_means", "FIGURES", "RenderedFigure", "render", "render_html", "write_html",
           "write_figures", "Row", "rows", "table_html", "write_report", "Written"]


@dataclass(frozen=True)
class Written:
    """What :func:`write_report` wrote: the page, the figure files, and the notes on the page (the
    pieces missing from the store or the artifacts, and the figures left out for them)."""

    html: str
    figures: List[str]
    notes: List[str]


def write_report(data: ReportData, out_dir: Optional[Union[str, os.PathLike]] = None,
                 html_path: Optional[Union[str, os.PathLike]] = None) -> Written:
    """Draw the figures once and write the page and the PNG files: the page to ``html_path``
    (default ``out_dir/report.html``), the figures to ``out_dir`` (none without ``out_dir``)."""
    if html_path is not None:
        page = os.fspath(html_path)
    elif out_dir is not None:
        page = os.path.join(os.fspath(out_dir), "report.html")
    else:
        raise ValueError("write_report: give out_dir or html_path")
    rendered = render(data)
    write_html(data, page, rendered)
    figs = write_figures(data, out_dir, rendered) if out_dir is not None else []
    return Written(page, figs, list(data.notes) + [r.note for r in rendered if r.note])
