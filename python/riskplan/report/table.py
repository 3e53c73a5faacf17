"""The risk metric table (the paper's Table I extended): one row per plan with its planning figures
(from the plan's info), the simulated metrics of the assessed quantity (from the assessment
document), the collision and failure probabilities with their Wilson intervals, and the selection."""

from __future__ import annotations

import html
from dataclasses import dataclass
from typing import Any, Dict, List, Optional

from riskplan.report.data import ReportData

__all__ = ["Row", "rows", "table_html", "plan_text", "COLUMNS"]


@dataclass(frozen=True)
class Row:
    """One plan's row; None where a figure does not apply or is not in the store."""

    plan_id: str
    label: str
    source: str
    gammas: Optional[str]
    planning_time_s: Optional[float]
    high_level_length: Optional[int]
    low_level_length_m: Optional[float]
    runs: int
    mean: Optional[float]
    variance: Optional[float]
    entropy_bits: Optional[float]
    cvar: Optional[float]
    collision: Optional[Dict[str, Any]]
    failure: Optional[Dict[str, Any]]
    mark: str


#: (header, unit) of each column of :func:`table_html`, in order.
COLUMNS = (("ID", ""), ("plan", ""), ("\u03b3", ""), ("planning time", "s"), ("HL length", "actions"),
           ("LL length", "m"), ("runs", ""), ("mean", "s"), ("variance", "s\u00b2"), ("entropy", "bits"),
           ("CVaR", "s"), ("P(collision)", "Wilson"), ("P(failure)", "Wilson"), ("selection", ""))


def _value(summary: Optional[dict], key: str) -> Optional[float]:
    if not summary:
        return None
    est = summary.get(key)
    return None if not isinstance(est, dict) else est.get("value")


def _gammas(g: List[float]) -> Optional[str]:
    if not g:
        return None
    lo, hi = min(g), max(g)
    return f"{lo:.3f}" if lo == hi else f"{lo:.3f}\u2013{hi:.3f} ({len(g)})"


def _mark(data: ReportData, pid: str) -> str:
    s = data.selection
    if s is None:
        return ""
    marks = []
    if pid == s.get("chosen"):
        marks.append("\u2605 selected")
    elif pid == s.get("runner_up"):
        marks.append("runner-up")
    ranking = s.get("ranking") or []
    if pid in ranking:
        marks.append(f"rank {ranking.index(pid) + 1}")
    if pid in (s.get("pareto_front") or []):
        marks.append("Pareto")
    return ", ".join(marks)


def plan_text(info: Dict[str, Any]) -> str:
    """The plan in one line: a route's name, else its actions without PPDDL's parentheses joined by
    arrows, else its label."""
    if info.get("name"):
        return str(info["name"])
    actions = info.get("actions") or []
    if actions:
        return " \u2192 ".join(str(a).strip("()") for a in actions)
    return str(info.get("label") or "")


def rows(data: ReportData) -> List[Row]:
    """One :class:`Row` per plan, in the store's order."""
    out = []
    for p in data.plans:
        info = p.info
        a = data.plan_assessment(p.plan_id) or {}
        sm = a.get("summary")
        out.append(Row(plan_id=p.plan_id, label=plan_text(info), source=p.source,
                       gammas=_gammas(info.get("gammas") or []), planning_time_s=info.get("planning_time_s"),
                       high_level_length=info.get("high_level_length"),
                       low_level_length_m=info.get("low_level_length_m"), runs=data.counts(p.plan_id)[0],
                       mean=_value(sm, "mean"), variance=_value(sm, "variance"), entropy_bits=_value(sm, "entropy"),
                       cvar=_value(sm, "cvar"), collision=a.get("collision"), failure=a.get("failure"),
                       mark=_mark(data, p.plan_id)))
    return out


def _num(x: Optional[float], digits: int = 4) -> str:
    return "\u2013" if x is None else f"{x:.{digits}g}"


def _prop(p: Optional[Dict[str, Any]]) -> str:
    if not p or p.get("p") is None:
        return "\u2013"
    return f"{p['p']:.3f}<br><span class=ci>[{p['low']:.3f},&nbsp;{p['high']:.3f}]</span>"


def table_html(data: ReportData) -> str:
    """The table as an HTML ``<table>`` (the selected plan's row has the class ``selected``)."""
    alpha = (data.assessment or {}).get("alpha")
    head = []
    for name, unit in COLUMNS:
        if name == "CVaR" and alpha is not None:
            name = f"CVaR<sub>{alpha:g}</sub>"
        else:
            name = html.escape(name)
        head.append(f"<th>{name}" + (f"<br><span class=unit>({html.escape(unit)})</span>" if unit else "") + "</th>")
    body = []
    for r in rows(data):
        cls = ' class="selected"' if r.plan_id == data.chosen else ""
        label = html.escape(r.label)
        if r.source == "route":
            label += " <span class=unit>(hand-written route)</span>"
        cells = [f"<td class=id>{html.escape(r.plan_id)}</td>", f"<td class=plan>{label}</td>",
                 f"<td>{html.escape(r.gammas or chr(0x2013))}</td>", f"<td>{_num(r.planning_time_s, 3)}</td>",
                 f"<td>{'&ndash;' if r.high_level_length is None else r.high_level_length}</td>",
                 f"<td>{_num(r.low_level_length_m)}</td>", f"<td>{r.runs}</td>", f"<td>{_num(r.mean)}</td>",
                 f"<td>{_num(r.variance)}</td>", f"<td>{_num(r.entropy_bits, 3)}</td>", f"<td>{_num(r.cvar)}</td>",
                 f"<td>{_prop(r.collision)}</td>", f"<td>{_prop(r.failure)}</td>", f"<td class=mark>{html.escape(r.mark)}</td>"]
        body.append(f"<tr{cls} data-plan=\"{html.escape(r.plan_id)}\">" + "".join(cells) + "</tr>")
    return ("<table class=metrics><thead><tr>" + "".join(head) + "</tr></thead><tbody>\n" + "\n".join(body)
            + "\n</tbody></table>")
