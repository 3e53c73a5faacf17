"""Faults, each a test (issue 18): a full disk (RLIMIT_FSIZE in the child; Python ignores
SIGXFSZ, so writes fail with EFBIG as on a full disk) and a read-only folder (the child is root without
CAP_DAC_OVERRIDE, CAP_DAC_READ_SEARCH and CAP_FOWNER, dropped from its capability bounding set, so
a folder of mode 0555 stops it as it would any user) for every output folder and the store, and
SIGTERM / SIGINT to every long-running command. Each case is a row of cases_faults.py, whose exit
code and message the test asserts."""

import ctypes
import json
import os
import pathlib
import resource
import shutil
import signal
import sqlite3
import subprocess
import sys
import threading
import time

import pytest

from cases_faults import CASES
from test_simulate import GAP

CASE = {c["id"]: c for c in CASES}
TANK_FIELD = pathlib.Path(__file__).resolve().parents[3] / "scenarios" / "planning" / "tank_field"


# --- helpers ---------------------------------------------------------------------------------------


def cli(*args, preexec=None, timeout=300):
    return subprocess.run([sys.executable, "-m", "riskplan", *map(str, args)], capture_output=True, text=True,
                          timeout=timeout, preexec_fn=preexec)


def full_disk(limit_bytes):
    """preexec_fn: no file of the child may grow past ``limit_bytes`` (as under ``ulimit -f``).
    SIGXFSZ has its default here; the Python interpreter ignores it at start-up, so that write()
    fails with EFBIG, as on a full disk."""
    def apply():
        signal.signal(signal.SIGXFSZ, signal.SIG_DFL)
        resource.setrlimit(resource.RLIMIT_FSIZE, (limit_bytes, limit_bytes))
    return apply


_LIBC = ctypes.CDLL(None, use_errno=True)
_PR_CAPBSET_DROP = 24
_DAC_CAPS = (1, 2, 3)  # CAP_DAC_OVERRIDE, CAP_DAC_READ_SEARCH, CAP_FOWNER


def without_dac_override():
    """preexec_fn: the child (root) loses the capabilities that let root write where the mode bits
    say no; they are dropped from the bounding set, so the exec does not give them back."""
    for cap in _DAC_CAPS:
        if _LIBC.prctl(_PR_CAPBSET_DROP, cap, 0, 0, 0) != 0:
            raise OSError(ctypes.get_errno(), "prctl(PR_CAPBSET_DROP)")


def snapshot(folder):
    """Every file under ``folder`` (hidden ones too) by its relative path, with its bytes."""
    out = {}
    for root, dirs, files in os.walk(folder):
        for f in files:
            p = os.path.join(root, f)
            with open(p, "rb") as fh:
                out[os.path.relpath(p, folder)] = fh.read()
    return out


def leftovers(folder):
    """Temporary files or staging folders anywhere under ``folder``."""
    bad = []
    for root, dirs, files in os.walk(folder):
        bad += [os.path.join(root, n) for n in dirs + files if ".tmp" in n or n.startswith(".staging-")]
    return bad


def check(case_id, p):
    c = CASE[case_id]
    assert p.returncode == c["exit"], (case_id, p.returncode, p.stderr[-2000:])
    assert c["message"] in p.stderr, (case_id, p.stderr[-2000:])
    assert "Traceback" not in p.stderr, p.stderr


def count_runs(db):
    con = sqlite3.connect(f"file:{db}?mode=ro", uri=True, timeout=5.0)
    try:
        return con.execute("SELECT COUNT(*), COUNT(DISTINCT experiment_id || ':' || plan_id || ':' || run_index) "
                           "FROM runs").fetchone()
    except sqlite3.OperationalError:  # no table yet
        return (0, 0)
    finally:
        con.close()


@pytest.fixture(scope="module")
def made(tmp_path_factory):
    """The gap scenario with its map, model, candidates and refinement, made once (tests copy it)."""
    d = tmp_path_factory.mktemp("faults")
    (d / "gap.yaml").write_text(GAP)
    (d / "map").mkdir()
    for args in (("map", "gap.yaml", "--out", "map/map.ot"),
                 ("model", "gap.yaml", "--map", "map/map.ot", "--out-dir", "model"),
                 ("sweep", "model/domain.pddl", "model/problem.pddl", "--samples", "20", "--out", "cands.json"),
                 ("refine", "gap.yaml", "--candidates", "cands.json", "--out-dir", "refine")):
        p = subprocess.run([sys.executable, "-m", "riskplan", *args], cwd=d, capture_output=True, text=True, timeout=300)
        assert p.returncode == 0, (args, p.stderr)
    return d


@pytest.fixture
def work(made, tmp_path):
    w = tmp_path / "w"
    shutil.copytree(made, w)
    return w


# --- full disk -------------------------------------------------------------------------------------


def test_refine_on_a_full_disk_keeps_the_old_set(work):
    before = snapshot(work / "refine")
    traj = len(before[os.path.join("trajectories", "P1.json")])
    p = cli("refine", work / "gap.yaml", "--candidates", work / "cands.json", "--out-dir", work / "refine",
            preexec=full_disk(traj // 2))
    check("refine-full-disk", p)
    assert "P1.json" in p.stderr  # the file that could not be written
    assert snapshot(work / "refine") == before and leftovers(work) == []


def test_model_on_a_full_disk_keeps_the_old_set(work):
    """A model of another setting (other PPDDL files) over the old model, on a disk that holds the
    new PPDDL files but not the new roadmap.json: the old model stays whole."""
    (work / "other.yaml").write_text(GAP + "model:\n  inspection_success_probability: 0.8\n")
    args = ("model", work / "other.yaml", "--map", work / "map" / "map.ot")
    assert cli(*args, "--out-dir", work / "scratch").returncode == 0
    new = {k: len(v) for k, v in snapshot(work / "scratch").items()}
    before = snapshot(work / "model")
    assert new["domain.pddl"] != len(before["domain.pddl"]) or snapshot(work / "scratch")["domain.pddl"] != before["domain.pddl"]
    limit = max(new["domain.pddl"], new["problem.pddl"]) + 1
    assert new["roadmap.json"] > limit, new  # the PPDDL files are written, roadmap.json fails
    p = cli(*args, "--out-dir", work / "model", preexec=full_disk(limit))
    check("model-full-disk", p)
    assert "roadmap.json" in p.stderr
    assert snapshot(work / "model") == before and leftovers(work) == []


def test_map_on_a_full_disk_leaves_no_file(work):
    out = work / "new"
    out.mkdir()
    p = cli("map", work / "gap.yaml", "--out", out / "map.ot", preexec=full_disk(4096))
    check("map-full-disk", p)
    assert snapshot(out) == {} and leftovers(work) == []
    # And over an old map: the old pair stays.
    before = snapshot(work / "map")
    p = cli("map", work / "gap.yaml", "--out", work / "map" / "map.ot", preexec=full_disk(4096))
    check("map-full-disk", p)
    assert snapshot(work / "map") == before and leftovers(work) == []


def test_a_full_disk_for_the_store_keeps_the_stored_runs(work):
    out = work / "run"
    p = cli("run", work / "gap.yaml", "--runs", 20, "--workers", 1, "--out", out, "--quiet")
    assert p.returncode == 0, p.stderr
    db = out / "riskplan.db"
    first = count_runs(db)
    assert first[0] == first[1] > 0
    # The other stages are up to date and write nothing; the store may grow by a few pages only.
    limit = os.path.getsize(db) + 16384
    p = cli("run", work / "gap.yaml", "--runs", 4000, "--workers", 1, "--out", out, "--quiet", preexec=full_disk(limit))
    check("store-full-disk", p)
    assert str(db) in p.stderr
    n, distinct = count_runs(db)
    assert n == distinct and n >= first[0]  # the earlier runs are there, each once
    assert leftovers(out) == []
    # With room again, the run completes from what is stored.
    p = cli("run", work / "gap.yaml", "--runs", 40, "--workers", 1, "--out", out, "--quiet")
    assert p.returncode == 0, p.stderr
    assert count_runs(db)[1] >= 2 * 40


# --- read-only -------------------------------------------------------------------------------------


def test_read_only_output_folders(work):
    for case, folder, args in (
            ("refine-read-only-out", work / "refine",
             ("refine", work / "gap.yaml", "--candidates", work / "cands.json", "--out-dir", work / "refine")),
            ("model-read-only-out", work / "model",
             ("model", work / "gap.yaml", "--map", work / "map" / "map.ot", "--out-dir", work / "model")),
            ("map-read-only-out", work / "map", ("map", work / "gap.yaml", "--out", work / "map" / "map.ot"))):
        before = snapshot(folder)
        os.chmod(folder, 0o555)
        try:
            p = cli(*args, preexec=without_dac_override)
        finally:
            os.chmod(folder, 0o755)
        check(case, p)
        assert str(folder) in p.stderr, p.stderr
        assert snapshot(folder) == before and leftovers(work) == []


def test_a_read_only_store_is_bad_input_and_is_kept(work):
    out = work / "run"
    p = cli("run", work / "gap.yaml", "--runs", 10, "--workers", 1, "--out", out, "--quiet")
    assert p.returncode == 0, p.stderr
    ro = work / "ro"
    ro.mkdir()
    db = ro / "riskplan.db"
    shutil.copy(out / "riskplan.db", db)  # a checkpointed copy: no -wal beside it
    before = db.read_bytes()
    os.chmod(db, 0o444)
    os.chmod(ro, 0o555)
    try:
        p = cli("run", work / "gap.yaml", "--runs", 20, "--workers", 1, "--out", out, "--db", db, "--quiet",
                preexec=without_dac_override)
    finally:
        os.chmod(ro, 0o755)
        os.chmod(db, 0o644)
    check("store-read-only", p)
    assert db.read_bytes() == before and sorted(os.listdir(ro)) == ["riskplan.db"]


# --- what a stage leaves ----------------------------------------------------------------------------


def test_refine_writes_the_trajectories_anew(work):
    stale = work / "refine" / "trajectories" / "P9.json"
    shutil.copy(work / "refine" / "trajectories" / "P1.json", stale)
    p = cli("refine", work / "gap.yaml", "--candidates", work / "cands.json", "--out-dir", work / "refine", "--json")
    check("refine-stale-trajectories", p)
    doc = json.loads(p.stdout)
    listed = sorted(os.path.basename(x["trajectory"]) for x in doc["plans"] if x["ok"])
    assert sorted(os.listdir(work / "refine" / "trajectories")) == listed and "P9.json" not in listed
    assert leftovers(work) == []


def test_refine_without_candidates_is_infeasible(work):
    doc = json.loads((work / "cands.json").read_text())
    doc["candidates"] = []
    (work / "none.json").write_text(json.dumps(doc))
    p = cli("refine", work / "gap.yaml", "--candidates", work / "none.json", "--out-dir", work / "empty")
    check("refine-no-candidates", p)
    assert "none.json" in p.stderr
    # refine.json is still written, with no plan (as when none could be refined), and no trajectory
    assert json.loads((work / "empty" / "refine.json").read_text())["plans"] == []
    assert os.listdir(work / "empty" / "trajectories") == []


def test_a_model_folder_without_its_marker_is_refused(work):
    """What a commit cut short leaves: the new files without model.json. refine refuses the folder."""
    os.unlink(work / "model" / "model.json")
    p = cli("refine", work / "gap.yaml", "--model-dir", work / "model", "--out-dir", work / "r2")
    check("model-killed-in-commit", p)
    assert not (work / "r2" / "refine.json").exists()


# --- signals ---------------------------------------------------------------------------------------


def default_signals():
    """preexec_fn: SIGINT and SIGTERM as a shell's foreground job has them (a runner started with &
    ignores SIGINT, and the child would inherit that); a session of its own (killpg)."""
    signal.signal(signal.SIGINT, signal.SIG_DFL)
    signal.signal(signal.SIGTERM, signal.SIG_DFL)
    os.setsid()


class Child:
    """A riskplan command with its stderr read line by line in a thread."""

    def __init__(self, args, cwd):
        self.p = subprocess.Popen([sys.executable, "-m", "riskplan", *map(str, args)], cwd=cwd,
                                  stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True,
                                  preexec_fn=default_signals)
        self.lines = []
        self.reader = threading.Thread(target=lambda: self.lines.extend(iter(self.p.stderr.readline, "")), daemon=True)
        self.reader.start()

    def wait_for(self, cond, timeout=120):
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline and self.p.poll() is None:
            if cond():
                return True
            time.sleep(0.02)
        return False

    def finish(self, timeout=120):
        try:
            self.p.wait(timeout)
        finally:
            if self.p.poll() is None:
                os.killpg(self.p.pid, signal.SIGKILL)
                self.p.wait(30)
        self.reader.join(10)
        return self.p.returncode, "".join(self.lines)


def _survey_scenario(work):
    """gap.yaml with a survey of a few seconds (20 Hz pings), to be signalled during."""
    text = GAP.replace("ping_rate_hz: 1.0", "ping_rate_hz: 20.0")
    (work / "slow.yaml").write_text(text)
    return "slow.yaml"


#: per command: the arguments (in the work folder), when it is busy, and the outputs that must not exist after
SIGNALLED = {
    "map": (lambda w: ("map", _survey_scenario(w), "--out", "new.ot"), None, ("new.ot", "new.json")),
    "model": (lambda w: ("model", _survey_scenario(w), "--out-dir", "newmodel"), None, ("newmodel",)),
    "sweep": (lambda w: ("sweep", TANK_FIELD / "domain.pddl", TANK_FIELD / "problem.pddl", "--method", "search",
                         "--samples", 100000, "--out", "c2.json"), 3.0, ("c2.json",)),  # no progress line: 3 s in
    "refine": (lambda w: ("refine", _survey_scenario(w), "--out-dir", "newrefine"), None, ("newrefine/refine.json",)),
    "simulate": (lambda w: ("simulate", "gap.yaml", "--trajectory", "refine/trajectories/P1.json", "--runs", 1000000,
                            "--out", "runs.csv"), "runs,", ("runs.csv",)),
    "run": (lambda w: ("run", "gap.yaml", "--runs", 100000, "--workers", 1, "--out", "newrun"), "db", ()),
}


@pytest.mark.parametrize("cmd", list(SIGNALLED))
def test_sigterm_ends_the_command_cleanly(work, cmd):
    make_args, busy, absent = SIGNALLED[cmd]
    child = Child(make_args(work), work)
    if busy == "db":
        db = work / "newrun" / "riskplan.db"
        ready = lambda: db.exists() and count_runs(db)[0] > 0  # noqa: E731
    elif isinstance(busy, float):
        t0 = time.monotonic()
        ready = lambda: time.monotonic() - t0 > busy  # noqa: E731
    else:
        ready = lambda: any((busy or "") in line for line in child.lines)  # noqa: E731
    caught = child.wait_for(ready)
    assert caught, f"{cmd} finished or said nothing before it could be signalled: {''.join(child.lines)[-2000:]}"
    child.p.send_signal(signal.SIGTERM)
    code, err = child.finish()
    p = subprocess.CompletedProcess(child.p.args, code, "", err)
    check(f"sigterm-{cmd}", p)
    for rel in absent:
        assert not (work / rel).exists() or snapshot(work / rel) == {}, (cmd, rel, os.listdir(work))
    assert leftovers(work) == [], leftovers(work)
    if cmd == "run":
        n, distinct = count_runs(work / "newrun" / "riskplan.db")
        assert n == distinct > 0


def group_members(pgid):
    out = []
    for d in os.listdir("/proc"):
        if d.isdigit():
            try:
                with open(f"/proc/{d}/stat") as f:
                    fields = f.read().rsplit(")", 1)[1].split()
            except OSError:
                continue
            if int(fields[2]) == pgid and fields[0] != "Z":
                out.append(int(d))
    return out


@pytest.mark.parametrize("sig", ["INT", "TERM", "TERM-main"])
def test_sigint_and_sigterm_to_run_keep_the_store_and_leave_no_worker(work, sig):
    """The whole process group signalled, as a terminal's Ctrl-C or a service manager's stop does (or,
    TERM-main, the main process alone, as `kill PID`): the main process stores what finished and
    stops its local workers; none is left behind."""
    child = Child(("run", "gap.yaml", "--runs", 100000, "--workers", 2, "--out", "grp"), work)
    db = work / "grp" / "riskplan.db"
    assert child.wait_for(lambda: db.exists() and count_runs(db)[0] > 0), "".join(child.lines)[-2000:]
    if sig == "TERM-main":
        child.p.send_signal(signal.SIGTERM)
    else:
        os.killpg(child.p.pid, getattr(signal, f"SIG{sig}"))
    code, err = child.finish()
    case = {"INT": "sigint-run", "TERM": "sigterm-run-group", "TERM-main": "sigterm-run-main"}[sig]
    check(case, subprocess.CompletedProcess([], code, "", err))
    n, distinct = count_runs(db)
    assert n == distinct > 0
    deadline = time.monotonic() + 20
    while group_members(child.p.pid) and time.monotonic() < deadline:
        time.sleep(0.1)
    assert group_members(child.p.pid) == [], "worker processes are still running"
