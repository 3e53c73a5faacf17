"""The C++ module ``riskplan::ppddl`` (library target ``riskplan::ppddl``, headers
``riskplan/ppddl/*.hpp``): reading PPDDL 1.0 (``parse_files``, ``parse_text``; ``ParseError``, a
ValueError naming file, line and column), grounding with relevance analysis (``GroundOptions``,
``GroundStats``; ``GroundingBudgetExceeded``, a RuntimeError, and its ``GroundingSizeExceeded``), and the ``Planner``, which grounds
a task once and solves one ``gamma`` (``PlanResult``) or sweeps many into distinct candidate plans
(``SweepResult``, ``CandidatePlan``; ``sample_gammas``).

A plain re-export of ``riskplan._core.ppddl``; ``riskplan.planning`` (``riskplan.load``,
``riskplan.solve``, ``riskplan.sweep``) is the Python front end on top of it.
"""

from riskplan._core.ppddl import (
    CandidatePlan,
    CostModel,
    Diagnostic,
    GroundOptions,
    GroundProgress,
    GroundStats,
    GroundingBudgetExceeded,
    GroundingSizeExceeded,
    HeuristicKind,
    ParseBudgetExceeded,
    ParseError,
    ParseOptions,
    ParsedTask,
    PlanResult,
    Planner,
    PlannerOptions,
    SolveMethod,
    SweepResult,
    Timings,
    parse_files,
    parse_text,
    sample_gammas,
)

__all__ = [
    "CandidatePlan",
    "CostModel",
    "Diagnostic",
    "GroundOptions",
    "GroundProgress",
    "GroundStats",
    "GroundingBudgetExceeded",
    "GroundingSizeExceeded",
    "HeuristicKind",
    "ParseBudgetExceeded",
    "ParseError",
    "ParseOptions",
    "ParsedTask",
    "PlanResult",
    "Planner",
    "PlannerOptions",
    "SolveMethod",
    "SweepResult",
    "Timings",
    "parse_files",
    "parse_text",
    "sample_gammas",
]
