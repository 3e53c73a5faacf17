import os
import pathlib

import pytest

REPO = pathlib.Path(__file__).resolve().parents[2]


@pytest.fixture(scope="session")
def repo() -> pathlib.Path:
    return REPO


@pytest.fixture(scope="session")
def shared_data() -> pathlib.Path:
    """The shared test data (../shared/data beside the repository, or RISKPLAN_SHARED_DATA_DIR)."""
    p = pathlib.Path(os.environ.get("RISKPLAN_SHARED_DATA_DIR", REPO.parent / "shared" / "data"))
    if not p.is_dir():
        pytest.fail(f"shared test data not found at {p}")
    return p


@pytest.fixture(scope="session")
def tank_field(repo) -> list:
    d = repo / "scenarios" / "planning" / "tank_field"
    return [str(d / "domain.pddl"), str(d / "problem.pddl")]
