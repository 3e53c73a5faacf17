"""
riskplan's C++ core, one submodule per C++ module: mdp (explicit MDPs, risk-sensitive solvers, heuristic search), ppddl (PPDDL reading, grounding, the planner), mapping (scene, sonar, occupancy map, roadmap, model generation), motion (plan refinement into trajectories). The public modules riskplan.mdp, riskplan.ppddl, riskplan.mapping and riskplan.motion re-export them.
"""
from __future__ import annotations
from . import mdp
from . import ppddl
from . import mapping
from . import motion
__all__: list[str] = ['mapping', 'mdp', 'motion', 'ppddl']
