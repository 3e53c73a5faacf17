import os
import pathlib

import pytest

REPO = pathlib.Path(__file__).resolve().parents[2]


@pytest.fixture(scope="session")
def repo() -> pathlib.Path:
    return REPO


@pytest.fixture(scope="session")
def data_dir() -> pathlib.Path:
    """The test data shipped in the repository (``data/``; RISKPLAN_DATA_DIR overrides it)."""
    p = pathlib.Path(os.environ.get("RISKPLAN_DATA_DIR", REPO / "data"))
    if not p.is_dir():
        pytest.fail(f"test data not found at {p} (the repository's data/ folder)")
    return p


@pytest.fixture(scope="session")
def tank_field(repo) -> list:
    d = repo / "scenarios" / "planning" / "tank_field"
    return [str(d / "domain.pddl"), str(d / "problem.pddl")]


# Two tanks with a gap between them and one hand-written route round them: the whole pipeline in a
# few seconds (tests/py/test_frames.py, test_plots.py).
SMALL_SCENARIO = """\
schema_version: 2
name: small_gap
scene:
  seafloor_z: -20.0
  objects:
    - {name: north_tank, kind: cylinder, pose: [0.0, 3.0, -16.0, 0.0], inspectable: true,
       dimensions: {radius: 1.0, height: 8.0}}
    - {name: south_tank, kind: cylinder, pose: [0.0, -3.0, -16.0, 0.0], dimensions: {radius: 1.0, height: 8.0}}
mission:
  start: [12.0, 0.0, -15.0, 3.14159]
  goal: [-12.0, 0.0, -15.0]
  targets:
    - {name: look, object: north_tank, pattern: {kind: station, position: [4.0, 3.0, -15.0]}}
sonar:
  beams: 128
  elevation_rays: 2
  mount: {offset: [0.2, 0.0, 0.0], pitch_deg: 60.0}
  survey: {kind: lawnmower, bounds: [-16.0, -8.0, 16.0, 8.0], spacing: 4.0, depths: [-6.0], speed_mps: 0.6}
  ping_rate_hz: 1.0
map:
  bounds: [-18.0, -10.0, -20.5, 18.0, 10.0, 0.0]
roadmap:
  critical_clearance_m: 2.0
motion:
  unknown_space: free
sweep:
  samples: 20
environment:
  current: {mean_mps: [0.03, 0.0, 0.0], sigma_mps: 0.05, correlation_time_s: 20.0}
  navigation: {fixes_at_inspections: true, heading_bias_sigma_rad: 0.05, random_walk_m_per_sqrt_m: 0.2}
simulation:
  runs: 6
  seed: 5
  controller: {governor_lag_start_m: 0.0}
routes:
  - id: H1
    name: round the north tank
    legs:
      - {inspect: look}
      - {point: [0.0, 7.0, -15.0], speed_mps: 0.5}
"""


@pytest.fixture(scope="session")
def small_pipeline(tmp_path_factory):
    """``riskplan.pipeline.run.run`` on SMALL_SCENARIO (6 runs per plan, 1 worker): the scenario
    file and the PipelineResult."""
    from riskplan.pipeline import run

    d = tmp_path_factory.mktemp("small_pipeline")
    sc = d / "small_gap.yaml"
    sc.write_text(SMALL_SCENARIO)
    return sc, run.run(sc, run.RunOptions(workers=1, out=d / "out"))
