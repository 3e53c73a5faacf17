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
