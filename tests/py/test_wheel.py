"""The repaired wheel (scripts/wheel.sh) installed into a fresh virtual environment outside the
source tree runs the main job on the tank field, with its C++ dependencies from inside the wheel.

Runs only with RISKPLAN_TEST_WHEEL=1 (it needs dist/riskplan-*manylinux*.whl, built by
scripts/wheel.sh, and pip access to the package's Python dependencies)."""
import json
import os
import pathlib
import shutil
import subprocess
import sys
import venv

import pytest

REPO = pathlib.Path(__file__).resolve().parents[2]

pytestmark = pytest.mark.skipif(os.environ.get("RISKPLAN_TEST_WHEEL") != "1",
                                reason="set RISKPLAN_TEST_WHEEL=1 after bash scripts/wheel.sh")

# The C++ libraries that must travel inside the wheel rather than come from the system.
BUNDLED = ("liboctomap", "liboctomath", "libdynamicedt3d", "libfcl", "libompl", "libBullet", "libboost")


def clean_env(venv_dir):
    """An environment that sees only the venv: no PYTHONPATH, no other venv, the venv's bin first."""
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "VIRTUAL_ENV", "PYTHONHOME")}
    env["PATH"] = f"{venv_dir / 'bin'}{os.pathsep}{env.get('PATH', '')}"
    env["VIRTUAL_ENV"] = str(venv_dir)
    return env


@pytest.fixture(scope="module")
def installed(tmp_path_factory):
    wheels = sorted((REPO / "dist").glob("riskplan-*manylinux*.whl"))
    if not wheels:
        pytest.fail(f"no repaired wheel in {REPO / 'dist'} (run bash scripts/wheel.sh)")
    work = tmp_path_factory.mktemp("wheel")
    assert REPO not in work.parents
    vdir = work / "venv"
    venv.EnvBuilder(with_pip=True).create(vdir)
    env = clean_env(vdir)
    # The plot extra: the main job draws the report's figures with matplotlib.
    subprocess.run([vdir / "bin" / "python", "-m", "pip", "install", "-q", f"{wheels[-1]}[plot]"], check=True, env=env,
                   cwd=work, timeout=600)
    return work, vdir, env


def test_the_package_is_the_venvs(installed):
    work, vdir, env = installed
    out = subprocess.run([vdir / "bin" / "python", "-c", "import riskplan, riskplan._core as c; "
                          "print(riskplan.__file__); print(c.__file__)"],
                         capture_output=True, text=True, check=True, env=env, cwd=work)
    files = [pathlib.Path(line) for line in out.stdout.split()]
    for f in files:
        assert vdir in f.parents, f
        assert REPO not in f.parents, f


def test_the_cpp_libraries_come_from_the_wheel(installed):
    work, vdir, env = installed
    core = subprocess.run([vdir / "bin" / "python", "-c", "import riskplan._core as c; print(c.__file__)"],
                          capture_output=True, text=True, check=True, env=env, cwd=work).stdout.strip()
    ldd = subprocess.run(["ldd", core], capture_output=True, text=True, check=True).stdout
    resolved = {}
    for line in ldd.splitlines():
        if "=>" in line:
            name, _, rest = line.strip().partition(" => ")
            resolved[name] = rest.split(" (")[0]
    for prefix in BUNDLED:
        found = {n: p for n, p in resolved.items() if n.startswith(prefix)}
        assert found, f"{prefix} not linked ({sorted(resolved)})"
        for n, p in found.items():
            assert vdir in pathlib.Path(p).parents, f"{n} resolves to {p}, outside the wheel"


def test_the_main_job_runs_from_the_wheel(installed):
    work, vdir, env = installed
    scenario = work / "tank_field.yaml"
    shutil.copy(REPO / "scenarios" / "tank_field.yaml", scenario)
    p = subprocess.run([vdir / "bin" / "riskplan", "run", scenario, "--runs", "2", "--workers", "1",
                        "--out", work / "out", "--json"], capture_output=True, text=True, env=env, cwd=work,
                       timeout=1200)
    assert p.returncode == 0, p.stderr
    doc = json.loads(p.stdout)
    ids = [plan["plan_id"] for plan in doc["plans"]]
    assert ids and all(plan["runs"] == 2 for plan in doc["plans"])
    chosen = doc["selection"]["chosen"]
    assert chosen in ids
    assert (work / "out" / "selected" / f"{chosen}.plan.json").is_file()
    assert (work / "out" / "report" / "report.html").is_file()
