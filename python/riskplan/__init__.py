"""riskplan: risk-averse mission planning and simulation-based plan assessment for AUVs.

The planning core reads PPDDL, grounds it (with relevance analysis), and solves it for the
Koenig–Simmons exponential utility with risk parameter ``gamma`` in (0, 1]; a sweep over many
``gamma`` gives the distinct candidate plans, from risk-neutral (``gamma = 1``) to risk-averse.

The C++ core is the extension ``riskplan._core``, one submodule per C++ module; the public
modules below re-export them (their classes, functions, enums and exceptions, documented and
typed in the shipped stubs):

- ``riskplan.mdp``: explicit MDPs, the risk-sensitive solvers, heuristic search's options and
  results, ``StateLimitExceeded`` and ``SearchBudgetExceeded``;
- ``riskplan.ppddl``: reading PPDDL (``ParseError``), grounding (``GroundingBudgetExceeded``) and
  the ``Planner`` (solve one gamma, sweep many);
- ``riskplan.mapping``: the true scene, the sonar and surveys, the OctoMap occupancy map, the
  roadmap and PPDDL model generation (``MeshError``, ``FileError``, ``ArtifactError``, ...);
- ``riskplan.motion``: refinement of plans into trajectories (``Refiner``, ``Trajectory``);
- ``riskplan.sim``: simulation of trajectories in the true scene (``Simulator``, ``SimConfig``,
  Monte Carlo results).

The pipeline on top of them: ``riskplan.planning`` (``load``, ``solve``, ``sweep``, re-exported
here), ``riskplan.model`` (map and model from a scenario), ``riskplan.refine``,
``riskplan.scenario`` and the command line ``riskplan.cli``.

>>> import riskplan
>>> problem = riskplan.load(["domain.pddl", "problem.pddl"])      # doctest: +SKIP
>>> riskplan.solve(problem, gamma=0.8).plan                        # doctest: +SKIP
>>> for c in riskplan.sweep(problem, samples=100, seed=1).candidates:  # doctest: +SKIP
...     print(c.id, c.expected_cost, " -> ".join(c.plan))
"""

from riskplan import mapping, mdp, motion, ppddl, sim
from riskplan.mdp import SearchBudgetExceeded, StateLimitExceeded
from riskplan.ppddl import GroundingBudgetExceeded, ParseError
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
    "mapping",
    "mdp",
    "motion",
    "ppddl",
    "sim",
    "solve",
    "sweep",
]
__version__ = "0.1.0"
