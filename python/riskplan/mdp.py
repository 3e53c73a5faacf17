"""The C++ module ``riskplan::mdp`` (library target ``riskplan::mdp``, headers
``riskplan/mdp/*.hpp``): explicit MDPs in CSR form with their arrays shared with NumPy
(``ExplicitMdp``), the risk-sensitive solvers for the expected cost and the Koenig–Simmons
exponential utility with risk parameter ``gamma`` in (0, 1] (``solve_mdp``, ``PreparedMdp``,
``max_goal_probability``), exact policy evaluation (``evaluate_policy``, ``cost_distribution``),
and the options, progress reports, statuses and Monte Carlo estimates of heuristic search
(``SearchOptions``, ``SearchProgress``, ``SearchStatus``, ``RolloutEstimate``). Budgets stop a
computation with a ``StopReason``; ``StateLimitExceeded`` and ``SearchBudgetExceeded`` are
RuntimeErrors carrying it as ``stopped_by``.

A plain re-export of ``riskplan._core.mdp``.
"""

from riskplan._core.mdp import (
    BuildProgress,
    CostDistribution,
    DeadEndMode,
    ExplicitMdp,
    MdpSolveResult,
    PolicyEvaluation,
    PreparedMdp,
    RolloutEstimate,
    SearchAlgorithm,
    SearchBudgetExceeded,
    SearchOptions,
    SearchPhase,
    SearchProgress,
    SearchStatus,
    SolveOptions,
    StateLimitExceeded,
    StopReason,
    cost_distribution,
    evaluate_policy,
    max_goal_probability,
    solve_mdp,
)

__all__ = [
    "BuildProgress",
    "CostDistribution",
    "DeadEndMode",
    "ExplicitMdp",
    "MdpSolveResult",
    "PolicyEvaluation",
    "PreparedMdp",
    "RolloutEstimate",
    "SearchAlgorithm",
    "SearchBudgetExceeded",
    "SearchOptions",
    "SearchPhase",
    "SearchProgress",
    "SearchStatus",
    "SolveOptions",
    "StateLimitExceeded",
    "StopReason",
    "cost_distribution",
    "evaluate_policy",
    "max_goal_probability",
    "solve_mdp",
]
