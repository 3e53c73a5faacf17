"""A small script on riskplan's public API, type-checked by test_bindings (mypy, no errors
expected) and run by it: the shipped stubs must describe what the extension really does.

Usage: python typed_example.py DOMAIN PROBLEM
"""

import sys
from typing import List, Optional, Tuple

import numpy as np
import numpy.typing as npt

import riskplan
import riskplan.mapping
import riskplan.mdp
import riskplan.motion
import riskplan.ppddl


def plan(files: List[str]) -> Tuple[float, List[str]]:
    planner: riskplan.ppddl.Planner = riskplan.ppddl.Planner.from_files(files)
    result: riskplan.ppddl.PlanResult = planner.solve(0.8)
    stats: riskplan.ppddl.GroundStats = planner.stats
    assert stats.relevant_actions > 0
    mdp: Optional[riskplan.mdp.ExplicitMdp] = planner.explicit_mdp()
    if mdp is not None:
        options = riskplan.mdp.SolveOptions()
        options.gamma = 0.8
        prepared = riskplan.mdp.PreparedMdp(mdp)
        exact: riskplan.mdp.MdpSolveResult = riskplan.mdp.solve_mdp(prepared, options)
        assert abs(exact.value_at_initial - result.certainty_equivalent) < 1e-6
        assert exact.stopped_by == riskplan.mdp.StopReason.none
    sweep: riskplan.ppddl.SweepResult = planner.sweep(riskplan.ppddl.sample_gammas(5, 0.4, 1.0, 1))
    candidate: riskplan.ppddl.CandidatePlan = sweep.candidates[0]
    return candidate.expected_cost, list(candidate.plan)


def scene_and_map() -> int:
    scene = riskplan.mapping.Scene()
    scene.add_box((10.0, 0.0, -5.0), (2.0, 2.0, 2.0), yaw_rad=0.3, object="block")
    scene.add_seafloor(-10.0)
    hits = scene.raycast(np.array([[0.0, 0.0, -5.0]]), np.array([[1.0, 0.0, 0.0]]), 50.0)
    distance: npt.NDArray[np.float64] = hits["distance"]
    assert 7.0 < float(distance[0]) < 9.0
    occupancy = riskplan.mapping.OccupancyMap(resolution_m=0.5)
    occupancy.insert_ping((0.25, 0.25, -4.75), np.array([[8.25, 0.25, -4.75]]), max_range_m=20.0)
    bounds = occupancy.bounds
    assert bounds is None
    return occupancy.num_occupied


def timing() -> float:
    options = riskplan.motion.TimingOptions(cruise_speed_mps=0.5)
    return options.clearance_speed(10.0)


def main(argv: List[str]) -> None:
    cost, actions = plan(argv[1:3])
    print(f"expected cost {cost:.3f}: {' '.join(actions)}")
    print(f"occupied voxels {scene_and_map()}, cruise {timing():.2f} m/s")
    try:
        riskplan.ppddl.parse_text("(define (domain broken)", name="broken.pddl")
    except riskplan.ParseError as e:
        print(f"ParseError at {e.file}:{e.line}")


if __name__ == "__main__":
    main(sys.argv)
