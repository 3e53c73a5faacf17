"""The C++ module ``riskplan::motion`` (library target ``riskplan::motion``, headers
``riskplan/motion/*.hpp``): refinement of a plan's actions (``ActionSpec``: moves, helical and
station inspections, ``HelixSpec``) into one trajectory on the occupancy map (``Refiner`` with
``RefineOptions``: FCL collision checks, OMPL planners; ``TimingOptions``: the clearance speed law
and limits), the results (``RefinedPlan``, ``RefinedAction``) and the sampled ``Trajectory`` with
its JSON file.

A plain re-export of ``riskplan._core.motion``; ``riskplan.refine`` refines a scenario's candidate
plans with it.
"""

from riskplan._core.motion import (
    ActionSpec,
    HelixSpec,
    RefineOptions,
    RefinedAction,
    RefinedPlan,
    Refiner,
    TimingOptions,
    Trajectory,
)

__all__ = [
    "ActionSpec",
    "HelixSpec",
    "RefineOptions",
    "RefinedAction",
    "RefinedPlan",
    "Refiner",
    "TimingOptions",
    "Trajectory",
]
