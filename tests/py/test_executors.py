"""The Monte Carlo executors and the store under them: the same seed gives bitwise the same stored
runs with LocalExecutor(1), LocalExecutor(2) and Dask on a real LocalCluster, equal to
``simulate.simulate`` of the same trajectory; a campaign killed with SIGKILL resumes to exactly
the uninterrupted campaign; a kill inside a transaction leaves a readable store; Ctrl-C and worker
errors keep the finished batches; bad store files and plan updates."""

import json
import os
import signal
import sqlite3
import subprocess
import sys
import textwrap
import time

import numpy as np
import pytest

from riskplan import _core, artifacts, scenario, simulate
from riskplan.pipeline import executors as ex
from riskplan.pipeline.store import RUN_COLUMNS, RUN_REAL, PlanRecord, Store, StoreError

from test_simulate import GAP, straight

SEED = 5


@pytest.fixture(scope="module")
def gap(tmp_path_factory):
    """The two-tank scenario of test_simulate, its refined candidate P1 (one inspection: a
    position fix) and a hand-made straight line S1 between the tanks (no refine.json: no fixes)."""
    d = tmp_path_factory.mktemp("exec")
    sc = d / "gap.yaml"
    sc.write_text(GAP)
    p = subprocess.run([sys.executable, "-m", "riskplan", "refine", str(sc), "--out-dir", str(d / "refine")],
                       capture_output=True, text=True, timeout=120)
    assert p.returncode == 0, p.stderr
    s = scenario.load(sc)
    s1 = d / "S1.json"
    straight(s1, (12.0, 0.0, -15.0), (-12.0, 0.0, -15.0), s)
    plans = []
    for pid, path in (("P1", d / "refine" / "trajectories" / "P1.json"), ("S1", s1)):
        t = _core.motion.Trajectory.load(str(path))
        plans.append((pid, str(path), simulate.fix_actions(s, simulate.trajectory_model(str(path), t))))
    assert plans[0][2] == [1] and plans[1][2] == []
    return {"dir": d, "scenario": str(sc), "plans": plans}


def new_store(path, case, plans=None):
    st = Store(path)
    e = st.experiment(key="k", seed=SEED, name="gap", scenario_path=case["scenario"])
    for pid, traj, fixes in plans or case["plans"]:
        st.put_plan(e, PlanRecord(pid, "planner", traj, artifacts.sha256(traj), {"fix_actions": list(fixes)}))
    return st, e


def reference(case, runs, history_runs=()):
    """Each plan simulated by ``simulate.simulate`` (the C++ thread pool), the independent result."""
    return {pid: simulate.simulate(case["scenario"], traj, runs=runs, seed=SEED, workers=2, history_runs=history_runs)
            for pid, traj, _ in case["plans"]}


def assert_runs_equal(stored, sim):
    assert list(stored["run_index"]) == list(range(sim.runs))
    assert list(stored["seed"]) == [SEED] * sim.runs
    assert list(stored["outcome"]) == list(sim.outcome)
    assert np.array_equal(stored["collided"], sim.collided)
    for c in RUN_REAL:
        assert np.array_equal(stored[c], sim.arrays[c], equal_nan=True), c
    assert list(stored["min_clearance_object"]) == sim.min_clearance_object


def all_runs(st, e, plans):
    return {pid: st.runs(e, pid) for pid, _, _ in plans}


# --- the same runs on every executor -------------------------------------------------------------


@pytest.fixture(scope="module")
def dask_cluster():
    distributed = pytest.importorskip("distributed")
    cluster = distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None)
    yield cluster
    cluster.close()


def test_same_seed_same_runs_on_every_executor_and_as_simulate(gap, dask_cluster, tmp_path):
    runs, keep = 13, (2, 11)
    ref = reference(gap, runs, keep)
    executors = {"local1": ex.LocalExecutor(1), "local2": ex.LocalExecutor(2),
                 "dask": ex.DaskExecutor(dask_cluster.scheduler_address)}
    for name, exe in executors.items():
        st, e = new_store(tmp_path / f"{name}.db", gap)
        seen = []
        with st:
            r = ex.run_campaign(st, e, gap["plans"], runs, SEED, exe, batch_runs=4, history_runs=keep,
                                progress=lambda d, t: seen.append((d, t)))
            # 2 plans x ceil(13 / 4) batches, every run stored once, progress ends at the total.
            assert (r.stored_runs, r.total_runs, r.submitted_batches, r.stored_batches) == (26, 26, 8, 8), name
            assert seen[0] == (0, 26) and seen[-1] == (26, 26) and len(seen) == 9, seen
            assert r.histories == 4 and r.runs_per_s > 0
            for pid, stored in all_runs(st, e, gap["plans"]).items():
                assert_runs_equal(stored, ref[pid])
                hist = st.histories(e, pid)
                assert sorted(hist) == list(keep), name
                for i in keep:
                    h = ref[pid].histories[i]
                    assert np.array_equal(np.array(hist[i]["t_s"]), h.t_s)
                    assert np.array_equal(np.array(hist[i]["position_m"]), h.position_m)
                    assert np.array_equal(np.array(hist[i]["reference_m"]), h.reference_position_m)
            assert not exe.started  # run_campaign closed the executor it started


def test_extend_adds_only_the_missing_runs_and_late_histories(gap, tmp_path):
    ref = reference(gap, 9, (7,))
    st, e = new_store(tmp_path / "x.db", gap)
    with st, ex.LocalExecutor(1) as exe:
        ex.run_campaign(st, e, gap["plans"], 5, SEED, exe, batch_runs=3)
        r = ex.extend(st, e, ["P1"], 9, exe, batch_runs=3, history_runs=(1, 7))
        assert exe.started  # an executor started by the caller stays open
        assert (r.skipped_runs, r.stored_runs, r.total_runs) == (5, 4, 9)
        # run 1 was stored without a history: a history-only batch adds it, and run 7 comes with its batch
        assert r.histories == 2 and sorted(st.histories(e, "P1")) == [1, 7]
        assert_runs_equal(st.runs(e, "P1"), ref["P1"])
        assert st.done_runs(e, "S1") == set(range(5))
        assert np.array_equal(np.array(st.histories(e, "P1")[7]["position_m"]), ref["P1"].histories[7].position_m)
        again = ex.extend(st, e, ["P1", "S1"], 5, exe)
        assert (again.stored_runs, again.submitted_batches, again.total_runs) == (0, 0, 10)


# --- resume after SIGKILL ------------------------------------------------------------------------

CHILD = textwrap.dedent("""\
    import json, sys, time
    from riskplan.pipeline import executors as ex
    from riskplan.pipeline.store import Store

    def main():
        db, plans, runs, seed = sys.argv[1], json.loads(sys.argv[2]), int(sys.argv[3]), int(sys.argv[4])
        def slow(done, total):  # leaves time to kill the campaign between and during batches
            time.sleep(0.15)
        with Store(db) as st:
            e = st.experiments()[0].id
            ex.run_campaign(st, e, plans, runs, seed, ex.LocalExecutor(2), batch_runs=3, progress=slow)
        print("finished")

    if __name__ == "__main__":
        main()
    """)


def count_runs(db):
    con = sqlite3.connect(f"file:{db}?mode=ro", uri=True, timeout=5.0)
    try:
        return {pid: n for pid, n in con.execute("SELECT plan_id, COUNT(*) FROM runs GROUP BY plan_id")}
    except sqlite3.OperationalError:  # the tables are not there yet
        return {}
    finally:
        con.close()


def test_sigkill_then_resume_gives_exactly_the_uninterrupted_campaign(gap, tmp_path):
    runs = 24
    db = tmp_path / "killed.db"
    new_store(db, gap)[0].close()
    script = tmp_path / "child.py"
    script.write_text(CHILD)
    p = subprocess.Popen([sys.executable, str(script), str(db), json.dumps(gap["plans"]), str(runs), str(SEED)],
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, start_new_session=True)
    try:
        deadline = time.monotonic() + 120
        while sum(count_runs(db).values()) < 9 and p.poll() is None and time.monotonic() < deadline:
            time.sleep(0.02)
        assert p.poll() is None, p.communicate()
        os.killpg(p.pid, signal.SIGKILL)  # the campaign and its worker processes
        p.wait(30)
    finally:
        if p.poll() is None:
            os.killpg(p.pid, signal.SIGKILL)
            p.wait(30)
    before = count_runs(db)
    assert 9 <= sum(before.values()) < 2 * runs, before
    assert all(n % 3 == 0 for n in before.values()), before  # whole batches only
    st, e = new_store(db, gap)  # the same plans again: their runs are kept
    with st:
        r = ex.run_campaign(st, e, gap["plans"], runs, SEED, ex.LocalExecutor(1), batch_runs=5)
        assert r.skipped_runs == sum(before.values()) and r.stored_runs == 2 * runs - r.skipped_runs
        resumed = all_runs(st, e, gap["plans"])
        n = st._db.execute("SELECT COUNT(*), COUNT(DISTINCT plan_id || ':' || run_index) FROM runs").fetchone()
        assert n == (2 * runs, 2 * runs)
    ref_st, ref_e = new_store(tmp_path / "reference.db", gap)
    with ref_st:
        ex.run_campaign(ref_st, ref_e, gap["plans"], runs, SEED, ex.LocalExecutor(1), batch_runs=24)
        uninterrupted = all_runs(ref_st, ref_e, gap["plans"])
    for pid in resumed:
        for c in RUN_COLUMNS:
            assert np.array_equal(resumed[pid][c], uninterrupted[pid][c]), (pid, c)


IN_TRANSACTION = textwrap.dedent("""\
    import sys, time
    from riskplan.pipeline.store import RUN_COLUMNS, RUN_REAL, Store

    db, plan = sys.argv[1], sys.argv[2]
    n = 60000
    rows = {c: [0.5] * n for c in RUN_REAL}
    rows.update(run_index=list(range(1000, 1000 + n)), seed=[5] * n, outcome=["completed"] * n,
                collided=[False] * n, min_clearance_object=["tank"] * n)
    st = Store(db)
    st._db.execute("PRAGMA cache_size = 8")  # spill the transaction's pages into the WAL early
    calls = [0]
    def inside():  # well inside the INSERTs: say so, then wait for the kill
        calls[0] += 1
        if calls[0] == 1000:  # about 20000 rows in (of 60000)
            print("inside", flush=True)
            time.sleep(120)
        return 0
    st._db.set_progress_handler(inside, 1000)
    st.add_runs(st.experiments()[0].id, plan, rows)
    print("committed", flush=True)
    """)


def test_a_kill_inside_a_transaction_leaves_a_readable_store(gap, tmp_path):
    db = tmp_path / "tx.db"
    st, e = new_store(db, gap)
    with st:
        ex.run_campaign(st, e, gap["plans"][:1], 4, SEED, ex.LocalExecutor(1))
        before = st.runs(e, "P1")
    script = tmp_path / "tx.py"
    script.write_text(IN_TRANSACTION)
    p = subprocess.Popen([sys.executable, str(script), str(db), "P1"], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                         text=True)
    try:
        assert p.stdout.readline().strip() == "inside", p.stderr.read() if p.poll() is not None else ""
        assert os.path.getsize(str(db) + "-wal") > 0  # the open transaction has written pages
        p.send_signal(signal.SIGKILL)
        p.wait(30)
    finally:
        if p.poll() is None:
            p.kill()
            p.wait(30)
    with Store(db, create=False) as st:
        assert st._db.execute("PRAGMA integrity_check").fetchone() == ("ok",)
        after = st.runs(e, "P1")
        assert st.done_runs(e, "P1") == {0, 1, 2, 3}
        for c in RUN_COLUMNS:
            assert np.array_equal(after[c], before[c]), c


# --- Ctrl-C and worker errors --------------------------------------------------------------------


def test_ctrl_c_stores_the_finished_batches_and_resume_completes(gap, tmp_path):
    ref = reference(gap, 12)
    st, e = new_store(tmp_path / "int.db", gap)
    calls = []

    def interrupt(done, total):
        calls.append(done)
        if len(calls) == 3:  # after the second stored batch
            raise KeyboardInterrupt

    with st:
        exe = ex.LocalExecutor(2)
        with pytest.raises(KeyboardInterrupt):
            ex.run_campaign(st, e, gap["plans"], 12, SEED, exe, batch_runs=2, progress=interrupt)
        assert not exe.started
        stored = {pid: st.done_runs(e, pid) for pid, _, _ in gap["plans"]}
        n = sum(len(v) for v in stored.values())
        # the two stored before the interrupt, and any that had finished in the meantime
        assert n >= 4 and n % 2 == 0 and n < 24, stored
        r = ex.run_campaign(st, e, gap["plans"], 12, SEED, ex.LocalExecutor(1), batch_runs=5)
        assert r.skipped_runs == n and r.total_runs == 24
        for pid, stored_runs in all_runs(st, e, gap["plans"]).items():
            assert_runs_equal(stored_runs, ref[pid])


SIGINT_CHILD = textwrap.dedent("""\
    import json, sys, time
    from riskplan.pipeline import executors as ex
    from riskplan.pipeline.store import Store

    def main():
        db, plans, runs, seed = sys.argv[1], json.loads(sys.argv[2]), int(sys.argv[3]), int(sys.argv[4])
        with Store(db) as st:
            e = st.experiments()[0].id
            try:
                ex.run_campaign(st, e, plans, runs, seed, ex.LocalExecutor(2), batch_runs=2,
                                progress=lambda d, t: time.sleep(0.1))
            except KeyboardInterrupt:
                print("interrupted", sum(len(st.done_runs(e, p[0])) for p in plans), flush=True)
                return 130
        return 0

    if __name__ == "__main__":
        sys.exit(main())
    """)


EARLY_SIGINT_CHILD = textwrap.dedent("""\
    import os, signal, sys, time
    from riskplan.pipeline import executors as ex

    if __name__ == "__main__":
        e = ex.LocalExecutor(2)
        e.start()
        for _ in range(2):  # work for both workers, as a campaign's first batches would be
            e._pool.submit(int)
        time.sleep(0.3)  # the workers have started Python and are importing riskplan (about a second)
        try:  # Ctrl-C while the workers are still importing riskplan
            os.killpg(os.getpgid(0), signal.SIGINT)
            time.sleep(10)
        except KeyboardInterrupt:
            pass
        e.close()
        print("closed", flush=True)
    """)


def test_sigint_while_the_workers_start_kills_none_of_them(tmp_path):
    """The workers ignore SIGINT from their first instruction, not only once their initializer has
    run: a Ctrl-C to the process group while they import leaves no traceback and a pool that closes."""
    script = tmp_path / "early.py"
    script.write_text(EARLY_SIGINT_CHILD)
    p = subprocess.run([sys.executable, str(script)], capture_output=True, text=True, timeout=120,
                       start_new_session=True, preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    assert p.returncode == 0 and p.stdout.split() == ["closed"], (p.stdout, p.stderr)
    assert "Traceback" not in p.stderr and "KeyboardInterrupt" not in p.stderr, p.stderr


def test_sigint_to_the_process_group_stops_the_campaign_and_its_workers(gap, tmp_path):
    """Ctrl-C on a terminal signals the whole process group: the workers ignore it, the campaign
    stores what finished and re-raises, and no worker process is left behind."""
    db = tmp_path / "sigint.db"
    new_store(db, gap)[0].close()
    script = tmp_path / "sigint.py"
    script.write_text(SIGINT_CHILD)
    p = subprocess.Popen([sys.executable, str(script), str(db), json.dumps(gap["plans"]), "200", str(SEED)],
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, start_new_session=True,
                         preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    try:
        deadline = time.monotonic() + 120
        while sum(count_runs(db).values()) < 4 and p.poll() is None and time.monotonic() < deadline:
            time.sleep(0.02)
        assert p.poll() is None, p.communicate()
        os.killpg(p.pid, signal.SIGINT)
        out, err = p.communicate(timeout=60)
    finally:
        if p.poll() is None:
            os.killpg(p.pid, signal.SIGKILL)
            p.wait(30)
    assert p.returncode == 130, (out, err)
    assert "Traceback" not in err, err
    stored = count_runs(db)
    assert out.split() == ["interrupted", str(sum(stored.values()))] and sum(stored.values()) < 400, (out, stored)
    assert all(n % 2 == 0 for n in stored.values()), stored
    deadline = time.monotonic() + 20
    while group_members(p.pid) and time.monotonic() < deadline:
        time.sleep(0.1)
    assert group_members(p.pid) == [], "worker processes of the interrupted campaign are still running"


def group_members(pgid):
    """The live (not zombie) processes of a process group, from /proc."""
    out = []
    for d in os.listdir("/proc"):
        if not d.isdigit():
            continue
        try:
            with open(f"/proc/{d}/stat") as f:
                fields = f.read().rsplit(")", 1)[1].split()
        except OSError:  # gone meanwhile
            continue
        if int(fields[2]) == pgid and fields[0] != "Z":
            out.append(int(d))
    return out


def test_a_worker_error_names_the_plan_and_run_and_keeps_finished_batches(gap, tmp_path):
    (p1, t1, f1), (_, t2, _) = gap["plans"]
    bad = [(p1, t1, f1), ("BAD", t2, [7])]  # S1 has one action: a fix after action 7 is out of range
    st, e = new_store(tmp_path / "err.db", gap, bad)
    with st:
        with pytest.raises(ex.RunError) as ei:
            ex.run_campaign(st, e, bad, 6, SEED, ex.LocalExecutor(1), batch_runs=3)
        assert ei.value.plan_id == "BAD" and ei.value.run_index == 0
        assert str(ei.value).startswith("plan BAD run 0: ValueError: ") and "fix" in str(ei.value), str(ei.value)
        assert st.done_runs(e, "P1") == {0, 1, 2} and st.done_runs(e, "BAD") == set()


CUBE = "".join(f"v {x} {y} {z}\n" for x in (0, 1) for y in (0, 1) for z in (0, 1)) + "f 1 2 4\nf 1 4 3\nf 5 6 8\nf 5 8 7\n"


def test_a_mesh_the_worker_cannot_reach_is_a_run_error_naming_it(gap, tmp_path):
    """The scenario travels as text and its meshes by path: a worker that cannot read the mesh
    (here: deleted after the plans were stored) names the plan, the run and the file."""
    folder = tmp_path / "meshed"
    folder.mkdir()
    (folder / "block.obj").write_text(CUBE)
    sc = folder / "gap.yaml"
    sc.write_text(GAP.replace(
        "\nmission:", "\n    - {name: block, kind: mesh, pose: [0.0, 8.0, -19.0, 0.0], dimensions: {path: block.obj}}"
                      "\nmission:"))
    scenario.load(sc)  # a valid scenario while the mesh is there
    case = dict(gap, scenario=str(sc))
    st, e = new_store(tmp_path / "mesh.db", case, gap["plans"][1:])
    (folder / "block.obj").unlink()
    with st:
        with pytest.raises(ex.RunError) as ei:
            ex.run_campaign(st, e, gap["plans"][1:], 3, SEED, ex.LocalExecutor(1))
        msg = str(ei.value)
        assert msg.startswith("plan S1 run 0: ScenarioError: ") and str(folder / "block.obj") in msg, msg
        assert st.done_runs(e, "S1") == set()


def test_campaign_input_errors(gap, tmp_path):
    st, e = new_store(tmp_path / "in.db", gap)
    with st:
        with pytest.raises(StoreError, match="has seed 5, the campaign asked for 6"):
            ex.run_campaign(st, e, gap["plans"], 2, 6, ex.LocalExecutor(1))
        with pytest.raises(StoreError, match="no plan 'P9'"):
            ex.run_campaign(st, e, [("P9", gap["plans"][0][1], [])], 2, SEED, ex.LocalExecutor(1))
        moved = tmp_path / "P1.json"
        text = (gap["dir"] / "S1.json").read_text()
        moved.write_text(text)
        with pytest.raises(StoreError, match=r"plan 'P1' was stored with trajectory sha256 .*P1.json has"):
            ex.run_campaign(st, e, [("P1", str(moved), [])], 2, SEED, ex.LocalExecutor(1))
        with pytest.raises(ValueError, match="batch_runs must be >= 1"):
            ex.run_campaign(st, e, gap["plans"], 2, SEED, ex.LocalExecutor(1), batch_runs=0)
        assert st.done_runs(e, "P1") == set()
    with pytest.raises(ValueError, match="workers must be >= 1"):
        ex.LocalExecutor(0)
    with pytest.raises(ValueError, match="unknown executor 'ray'"):
        ex.make_executor("ray")
    with pytest.raises(ValueError, match="--scheduler needs --executor dask"):
        ex.make_executor("local", 2, "tcp://127.0.0.1:8786")


def test_an_unreachable_scheduler_is_an_executor_error_naming_it():
    pytest.importorskip("distributed")
    exe = ex.DaskExecutor("tcp://127.0.0.1:9", timeout_s=1.0)  # the discard port: nothing listens
    with pytest.raises(ex.ExecutorError, match=r"cannot reach the Dask scheduler tcp://127\.0\.0\.1:9"):
        exe.start()
    assert not exe.started


def test_without_dask_riskplan_imports_and_the_dask_executor_says_how_to_install():
    code = textwrap.dedent("""\
        import sys
        sys.modules["distributed"] = None  # as if dask.distributed were not installed
        import riskplan.pipeline.executors as ex
        ex.make_executor("local", 2)
        try:
            ex.make_executor("dask", 2)
        except ex.ExecutorError as e:
            print(e)
        """)
    p = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60)
    assert p.returncode == 0, p.stderr
    assert "pip install riskplan[dask]" in p.stdout, p.stdout


# --- the store -----------------------------------------------------------------------------------


def test_bad_store_files_name_the_file(tmp_path):
    text = tmp_path / "notes.db"
    text.write_text("not a database at all, just some text that is long enough to be a header" * 3)
    with pytest.raises(StoreError, match=r"notes\.db: not a riskplan store"):
        Store(text)
    other = tmp_path / "other.db"
    con = sqlite3.connect(other)
    con.execute("CREATE TABLE t (x)")
    con.commit()
    con.close()
    with pytest.raises(StoreError, match=r"other\.db: an SQLite file, but not a riskplan store"):
        Store(other)
    for key, value, fragment in (("format", "someone.else", "format 'someone.else', expected 'riskplan.store'"),
                                 ("version", "99", "riskplan.store version 99, this riskplan reads version 1")):
        path = tmp_path / f"{key}.db"
        Store(path).close()
        con = sqlite3.connect(path)
        con.execute("UPDATE meta SET value = ? WHERE key = ?", (value, key))
        con.commit()
        con.close()
        with pytest.raises(StoreError) as ei:
            Store(path)
        assert str(ei.value).startswith(str(path)) and fragment in str(ei.value), str(ei.value)
    with pytest.raises(StoreError, match=r"missing\.db: no such store file"):
        Store(tmp_path / "missing.db", create=False)


def rows_of(indices, value=1.0):
    n = len(indices)
    rows = {c: [value] * n for c in RUN_REAL}
    rows.update(run_index=list(indices), seed=[SEED] * n, outcome=["completed"] * n, collided=[False] * n,
                min_clearance_object=["tank"] * n)
    return rows


def test_a_plan_stored_with_another_trajectory_loses_its_runs(tmp_path):
    with Store(tmp_path / "p.db") as st:
        e = st.experiment(key="k", seed=SEED, name="x", scenario_path="s.yaml")
        assert st.put_plan(e, PlanRecord("P1", "planner", "a.json", "a" * 64)) is False
        st.add_runs(e, "P1", rows_of([0, 1]), histories={1: {"t_s": [0.0], "position_m": [[0.0, 0.0, 0.0]]}})
        assert st.put_plan(e, PlanRecord("P1", "planner", "a.json", "a" * 64, {"label": "again"})) is True
        assert st.done_runs(e, "P1") == {0, 1} and list(st.histories(e, "P1")) == [1]
        assert st.put_plan(e, PlanRecord("P1", "planner", "a.json", "b" * 64)) is False
        assert st.done_runs(e, "P1") == set() and st.histories(e, "P1") == {}
        assert st.plan(e, "P1").trajectory_sha256 == "b" * 64


def test_add_runs_of_a_stored_index_fails_atomically(tmp_path):
    with Store(tmp_path / "a.db") as st:
        e = st.experiment(key="k", seed=SEED, name="x", scenario_path="s.yaml")
        st.put_plan(e, PlanRecord("P1", "planner", "a.json", "a" * 64))
        st.add_runs(e, "P1", rows_of([3]))
        with pytest.raises(StoreError, match="plan 'P1': a run of this batch is stored already"):
            st.add_runs(e, "P1", rows_of([5, 6, 3], 2.0), histories={5: {"t_s": [0.0], "position_m": [[0, 0, 0]]}})
        assert st.done_runs(e, "P1") == {3} and st.histories(e, "P1") == {}
        assert st.runs(e, "P1")["exec_time_s"].tolist() == [1.0]
        with pytest.raises(StoreError, match="a history without 'position_m'"):
            st.add_runs(e, "P1", rows_of([7]), histories={7: {"t_s": [0.0]}})
        assert st.done_runs(e, "P1") == {3}


def test_python_m_riskplan_does_not_run_again_in_a_spawned_worker():
    """A 'spawn' worker of `python -m riskplan run` imports riskplan.__main__ as __mp_main__: that
    import must not start the command line (it would run the campaign again in every worker)."""
    code = ("import runpy, sys; sys.argv = ['riskplan', '--version']; "
            "runpy.run_module('riskplan.__main__', run_name='__mp_main__'); print('imported only')")
    p = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60)
    assert p.returncode == 0 and p.stdout.strip() == "imported only", (p.returncode, p.stdout, p.stderr)


# --- a Dask worker killed mid-task ---------------------------------------------------------------


def _kill_a_busy_worker(client, killed, stop):
    """(A thread.) SIGKILL the worker process of the first batch seen running, once its batch has
    run a while; record the worker, its pid, the batch's key and the key's scheduler state then."""
    pids = client.run(os.getpid)  # worker address -> process id
    while not stop.is_set():
        busy = {w: keys for w, keys in client.processing().items() if keys}
        if busy:
            w = sorted(busy)[0]
            key = list(busy[w])[0]
            time.sleep(0.2)  # inside run_batch, well after its start
            state = client.run_on_scheduler(lambda dask_scheduler: dask_scheduler.tasks[key].state
                                            if key in dask_scheduler.tasks else None)
            os.kill(pids[w], signal.SIGKILL)
            killed.update(worker=w, pid=pids[w], key=key, state=state)
            return
        time.sleep(0.01)


def test_a_dask_worker_killed_mid_task_has_its_task_rerun_without_duplicates(gap, tmp_path):
    """SIGKILL of the worker process running a batch (on a real LocalCluster of processes): the
    scheduler re-runs the batch on another worker, the campaign finishes, and the store holds every
    run exactly once, bit for bit equal to a local run."""
    import threading

    distributed = pytest.importorskip("distributed")
    runs, batch = 240, 120  # batches of a second or more: long enough to be caught running
    ref_st, ref_e = new_store(tmp_path / "reference.db", gap)
    with ref_st:
        ex.run_campaign(ref_st, ref_e, gap["plans"], runs, SEED, ex.LocalExecutor(1), batch_runs=runs)
        uninterrupted = all_runs(ref_st, ref_e, gap["plans"])
    cluster = distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None)
    killed, stop = {}, threading.Event()
    try:
        with distributed.Client(cluster) as client:
            killer = threading.Thread(target=_kill_a_busy_worker, args=(client, killed, stop), daemon=True)
            killer.start()
            st, e = new_store(tmp_path / "dask.db", gap)
            with st:
                r = ex.run_campaign(st, e, gap["plans"], runs, SEED, ex.DaskExecutor(cluster.scheduler_address),
                                    batch_runs=batch)
                stop.set()
                killer.join(30)
                # The batch was still running when its worker died (not finished and held in memory).
                assert killed.get("state") == "processing", killed
                assert (r.submitted_batches, r.stored_batches, r.stored_runs) == (4, 4, 2 * runs)
                n = st._db.execute("SELECT COUNT(*), COUNT(DISTINCT plan_id || ':' || run_index) FROM runs").fetchone()
                assert n == (2 * runs, 2 * runs)
                resumed = all_runs(st, e, gap["plans"])
            # The nanny replaced the killed worker process.
            assert killed["pid"] not in client.run(os.getpid).values()
    finally:
        stop.set()
        cluster.close()
    for pid in resumed:
        for c in RUN_COLUMNS:
            assert np.array_equal(resumed[pid][c], uninterrupted[pid][c]), (pid, c)
