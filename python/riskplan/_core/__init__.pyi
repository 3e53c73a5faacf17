"""
riskplan's C++ core, one submodule per C++ module: mdp (explicit MDPs, risk-sensitive solvers, heuristic search), ppddl (PPDDL reading, grounding, the planner), mapping (scene, sonar, occupancy map, roadmap, model generation), motion (plan refinement into trajectories), sim (Monte Carlo simulation of trajectories in the true scene). The public modules riskplan.mdp, riskplan.ppddl, riskplan.mapping, riskplan.motion and riskplan.sim re-export them.
"""
from __future__ import annotations
from . import mdp
from . import ppddl
from . import mapping
from . import motion
from . import sim
__all__: list[str] = ['mapping', 'mdp', 'motion', 'ppddl', 'sim']
