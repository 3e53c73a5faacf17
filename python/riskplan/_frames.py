"""pandas for the result types' ``to_dataframe()`` (an optional dependency: ``pip install riskplan[pandas]``)."""

from __future__ import annotations

import math
from typing import Any, Iterable, List, Optional, Sequence


def pandas() -> Any:
    """The pandas module, or an ImportError that says how to install it."""
    try:
        import pandas as pd
    except ImportError as e:
        raise ImportError("to_dataframe() needs pandas, an optional dependency of riskplan: "
                          "pip install 'riskplan[pandas]' (or pip install pandas)") from e
    return pd


def frame(rows: Iterable[dict], columns: Sequence[str], index: Optional[str] = None) -> Any:
    """A DataFrame of ``rows`` with exactly ``columns`` in this order (also when there are no rows),
    indexed by the column ``index`` when given."""
    pd = pandas()
    df = pd.DataFrame(list(rows), columns=list(columns))
    return df.set_index(index) if index is not None else df


def fmt(v: Optional[float], spec: str = ".4g") -> str:
    """A number for a repr: ``-`` for None or NaN."""
    if v is None or (isinstance(v, float) and math.isnan(v)):
        return "-"
    return format(v, spec)


def gamma_range(gammas: Sequence[float]) -> str:
    return f"{min(gammas):.2f}-{max(gammas):.2f}" if gammas else "-"


def clip(text: str, width: int = 72) -> str:
    """One line of at most ``width`` characters (an ellipsis where it is cut)."""
    return text if len(text) <= width else text[: width - 3] + "..."


def lines(head: str, body: List[str], more: int = 0) -> str:
    """A multi-line repr: the head, the body lines indented, and how many were left out."""
    out = [head] + ["  " + b for b in body]
    if more > 0:
        out.append(f"  ... and {more} more")
    return "\n".join(out)
