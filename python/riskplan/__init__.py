"""riskplan: risk-averse mission planning and simulation-based plan assessment for AUVs.

The planning core reads PPDDL, grounds it (with relevance analysis), and solves it for the
Koenig–Simmons exponential utility with risk parameter ``gamma`` in (0, 1]; a sweep over many
``gamma`` gives the distinct candidate plans, from risk-neutral (``gamma = 1``) to risk-averse.

>>> import riskplan
>>> problem = riskplan.load(["domain.pddl", "problem.pddl"])      # doctest: +SKIP
>>> riskplan.solve(problem, gamma=0.8).plan                        # doctest: +SKIP
>>> for c in riskplan.sweep(problem, samples=100, seed=1).candidates:  # doctest: +SKIP
...     print(c.id, c.expected_cost, " -> ".join(c.plan))
"""

from riskplan._core import GroundingBudgetExceeded, ParseError, SearchBudgetExceeded, StateLimitExceeded
from riskplan.planning import (
    Candidate,
    Estimate,
    Problem,
    Solution,
    Sweep,
    load,
    solve,
    sweep,
)

__all__ = [
    "Candidate",
    "Estimate",
    "ParseError",
    "Problem",
    "Solution",
    "SearchBudgetExceeded",
    "GroundingBudgetExceeded",
    "StateLimitExceeded",
    "Sweep",
    "load",
    "solve",
    "sweep",
]
__version__ = "0.1.0"
