"""``riskplan.report`` and ``riskplan report DB``: a store written through ``Store``'s API from a real
small campaign (the default scenario with a coarse sonar: survey, model, gamma sweep and refinement
by ``riskplan.refine``, one hand-written route refined by the same refiner, Monte Carlo runs by
``riskplan.simulate``, the MDP's predicted cost distribution by exact policy evaluation, the
assessment by ``riskplan.metrics``, an edge calibration by ``riskplan.calibrate``), the page opened
in headless Chromium (every figure loaded, every plan in the table), the figures' content against
the store, missing pieces as notes, and bad stores as one-line errors (exit 4)."""

import dataclasses
import json
import os
import re
import shutil
import subprocess
import sys

import numpy as np
import pytest

from riskplan import _core, calibrate, cli, metrics, planning, refine, report, scenario, simulate
from riskplan.pipeline.store import RUN_COLUMNS, PlanRecord, Store, StoreError

SEED = 7
RUNS = {"P1": 24, "P2": 6, "P3": 6, "H1": 6}  # P1 gets enough completed runs for a violin
HISTORY_RUNS = [0, 1, 2]
ALPHA = 0.9
# A hand-written route from the start to the goal, south of the structures (world frame, m).
ROUTE = [(20.0, 0.0, -13.0), (10.0, -8.0, -13.0), (-10.0, -8.0, -13.0), (-26.0, -8.0, -14.0), (-26.0, 0.0, -14.0)]


def run_cli(*args, check=True):
    p = subprocess.run([sys.executable, "-m", "riskplan", *map(str, args)], capture_output=True, text=True, timeout=300)
    if check and p.returncode != 0:
        raise AssertionError(f"riskplan {' '.join(map(str, args))}: exit {p.returncode}: {p.stderr}")
    return p


def one_error(p, code):
    assert p.returncode == code, (p.returncode, p.stdout, p.stderr)
    lines = p.stderr.strip().splitlines()
    assert len(lines) == 1 and "Traceback" not in p.stderr, p.stderr
    return lines[0]


# --- the campaign ----------------------------------------------------------------------------------


def _predicted(problem, cand, cost_unit_s):
    """The candidate's cost distribution by exact policy evaluation of the policy solved at its first gamma."""
    mdp = problem.mdp()
    o = _core.mdp.SolveOptions()
    o.gamma = cand["gammas"][0]
    o.dead_ends = _core.mdp.DeadEndMode.penalty
    o.dead_end_penalty = planning.DEFAULT_DEAD_END_PENALTY
    r = _core.mdp.solve_mdp(mdp, o)
    assert r.expected_cost == pytest.approx(cand["expected_cost"], rel=1e-6)  # the same policy as the sweep's
    d = _core.mdp.cost_distribution(mdp, r.policy, o)
    return {"values_s": [v * cost_unit_s for v in d.values], "probabilities": list(d.probabilities),
            "failure_probability": d.dead_end_probability, "tail_mass": d.truncated_mass}


def _route_trajectory(s, occupancy, path):
    spec = [_core.motion.ActionSpec.move(f"route-{i}", a, b) for i, (a, b) in enumerate(zip(ROUTE, ROUTE[1:]))]
    r = _core.motion.Refiner(occupancy, refine.refine_options(s)).refine_plan("H1", spec)
    assert r.ok, r.reason
    r.trajectory.save(str(path))
    return r.trajectory


def _runs_rows(sim):
    rows = {c: list(sim.arrays[c]) for c in simulate.RUN_ARRAYS}
    rows.update(run_index=list(range(sim.runs)), seed=[sim.seed] * sim.runs, outcome=list(sim.outcome),
                collided=list(sim.collided), min_clearance_object=list(sim.min_clearance_object))
    assert set(rows) == set(RUN_COLUMNS)
    return rows


def _assessment(sims):
    plans = {}
    for pid, sim in sims.items():
        ok = sim.outcome == "completed"
        t = sim.exec_time_s[ok]
        sm = metrics.summarize(t, quantity="exec_time_s", unit="s", alpha=ALPHA, seed=SEED, n_resamples=200)
        coll = metrics.proportion(sim.collided)
        fail = metrics.proportion(~ok)
        prop = lambda p: {"k": p.k, "n": p.n, "p": p.p, "low": p.ci.low, "high": p.ci.high}  # noqa: E731
        plans[pid] = {"runs": sim.runs, "summary": json.loads(sm.to_json()), "collision": prop(coll),
                      "failure": prop(fail), "summaries": {"exec_time_s": json.loads(sm.to_json())}}
    return {"quantity": "exec_time_s", "alpha": ALPHA, "confidence": 0.95, "plans": plans}


def _selection(assessment):
    """Lexicographic order (failure probability, then CVaR, then mean), computed from the assessment."""
    key = lambda pid: (assessment["plans"][pid]["failure"]["p"], assessment["plans"][pid]["summary"]["cvar"]["value"],  # noqa: E731
                       assessment["plans"][pid]["summary"]["mean"]["value"])
    ranking = sorted(assessment["plans"], key=key)
    return {"chosen": ranking[0], "runner_up": ranking[1], "separated": None, "test": None,
            "reason": "lowest failure probability, then CVaR, then mean", "strategy": "lexicographic",
            "ranking": ranking, "pareto_front": ranking[:1]}


@pytest.fixture(scope="module")
def campaign(repo, tmp_path_factory):
    work = tmp_path_factory.mktemp("report")
    d = scenario.load(repo / "scenarios" / "tank_field.yaml").to_dict()
    d["sonar"].update({"beams": 128, "elevation_rays": 2, "ping_rate_hz": 0.5})
    sc = work / "coarse.yaml"
    scenario.dump(scenario.from_dict(d, source=str(sc), base_dir=str(work)), sc)
    s = scenario.load(sc)
    out = work / "out"
    ref = refine.refine(s, None, out)
    cands = json.loads((out / "candidates.json").read_text())
    problem = planning.load([str(out / "model" / "domain.pddl"), str(out / "model" / "problem.pddl")])
    unit = cands["cost_unit_s"]
    occupancy = _core.mapping.OccupancyMap.load(str(out / "map.ot"))
    route_path = out / "routes" / "trajectories" / "H1.json"
    route_path.parent.mkdir(parents=True)
    route = _route_trajectory(s, occupancy, route_path)
    calib = calibrate.calibrate(s, out / "model", runs=2, seed=SEED, folder=out)
    calibrate.write(out / "edge_probabilities.json", calib)

    plans, sims = [], {}
    solve_s = cands["timings"]["solve_s"]
    by_id = {c["id"]: c for c in cands["candidates"]}
    for p in ref["plans"]:
        c = by_id[p["id"]]
        sd = unit * np.sqrt(c["cost_variance"])
        info = {"label": c["schema"], "name": None, "gammas": c["gammas"], "actions": c["actions"],
                "planning_time_s": solve_s * len(c["gammas"]) / len(cands["gammas"]),
                "high_level_length": len(c["actions"]), "low_level_length_m": p["low_level_length_m"],
                "duration_s": p["duration_s"], "expected_cost_s": unit * c["expected_cost"],
                "cost_variance_s2": sd * sd, "goal_probability": c["goal_probability"],
                "predicted": _predicted(problem, c, unit), "fix_actions": [], "refine_status": "ok"}
        plans.append(PlanRecord(p["id"], "planner", str(out / p["trajectory"]), "0" * 64, info))
    plans.append(PlanRecord("H1", "route", str(route_path), "1" * 64, {
        "label": "south route", "name": "south route", "gammas": [], "actions": [], "planning_time_s": None,
        "high_level_length": None, "low_level_length_m": float(np.sum(np.linalg.norm(np.diff(route.position, axis=0),
                                                                                     axis=1))),
        "duration_s": float(route.duration_s), "expected_cost_s": None, "cost_variance_s2": None,
        "goal_probability": None, "predicted": None, "fix_actions": [], "refine_status": "ok"}))
    for p in plans:
        sims[p.plan_id] = simulate.simulate(s, p.trajectory_path, runs=RUNS[p.plan_id], seed=SEED,
                                            history_runs=HISTORY_RUNS)
    assessment = _assessment(sims)
    selection = _selection(assessment)
    db_path = out / "riskplan.db"
    config = {"scenario_path": str(sc), "out_dir": str(out), "map_path": str(out / "map.ot"),
              "candidates_json": str(out / "candidates.json"), "refine_json": str(out / "refine.json"),
              "routes_json": None, "calibration_json": str(out / "edge_probabilities.json"), "runs": 6, "seed": SEED,
              "history_runs": HISTORY_RUNS, "quantity": "exec_time_s"}
    with Store(db_path) as db:
        old = db.experiment(key="an older experiment", seed=SEED, name="older", scenario_path=str(sc), config={})
        e = db.experiment(key="coarse", seed=SEED, name="tank_field", scenario_path=str(sc), config=config)
        for p in plans:
            db.put_plan(e, p)
            db.add_runs(e, p.plan_id, _runs_rows(sims[p.plan_id]))
            for i, h in sims[p.plan_id].histories.items():
                # One sample per second of the 100 Hz history: enough for a top view.
                db.put_history(e, p.plan_id, i, {"t_s": h.t_s[::100].tolist(), "position_m": h.position_m[::100].tolist()})
        db.put_document(e, "assessment", assessment)
        db.put_document(e, "selection", selection)
        db.put_document(e, "stages", {"map": {"seconds": ref["timings"]["map_s"], "skipped": False},
                                      "refine": {"seconds": ref["timings"]["refine_s"], "skipped": True}})
    return {"work": work, "out": out, "db": db_path, "experiment": e, "older": old, "sims": sims, "plans": plans,
            "assessment": assessment, "selection": selection, "scenario": s, "calibration": calib}


@pytest.fixture(scope="module")
def data(campaign):
    return report.load(campaign["db"])


# --- headless Chromium -----------------------------------------------------------------------------


def _chromium():
    for name in ("chromium", "chromium-browser"):
        path = shutil.which(name)
        if path:
            return path
    if os.environ.get("RISKPLAN_TEST_SH") == "1":
        pytest.fail("chromium is missing, but scripts/test.sh installs it (Debian package 'chromium')")
    pytest.skip("headless Chromium not installed (Debian package 'chromium'; scripts/test.sh installs it)")


def _dump_dom(page, tmp_path):
    p = subprocess.run([_chromium(), "--headless", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage",
                        f"--user-data-dir={tmp_path / 'chromium-profile'}", "--virtual-time-budget=10000",
                        "--dump-dom", page.as_uri()], capture_output=True, text=True, timeout=120)
    assert p.returncode == 0, p.stderr[-2000:]
    return p.stdout


def test_page_loads_every_figure_in_chromium(campaign, data, tmp_path):
    page = tmp_path / "report.html"
    rendered = report.render(data)
    report.write_html(data, page, rendered)
    drawn = [r for r in rendered if r.png is not None]
    # Every figure can be drawn from this campaign: it has runs, paths, map, gammas, predictions, calibration.
    assert [r.spec.name for r in drawn] == [f.name for f in report.FIGURES], [r.note for r in rendered]
    text = page.read_text()
    assert not re.search(r"""(src|href)\s*=\s*["']?(https?:|//)""", text), "the page must not load anything"
    dom = _dump_dom(page, tmp_path)
    body = re.search(r"<body([^>]*)>", dom).group(1)
    total = int(re.search(r'data-images="(\d+)"', body).group(1))
    loaded = int(re.search(r'data-images-loaded="(\d+)"', body).group(1))
    assert total == loaded == len(drawn), body
    # The table lists every plan, the selected one marked.
    assert re.findall(r'<tr[^>]*data-plan="([^"]+)"', dom) == [p.plan_id for p in campaign["plans"]]
    chosen = campaign["selection"]["chosen"]
    assert re.search(rf'<tr class="selected" data-plan="{chosen}">', dom)


def test_figures_are_png_files_with_the_pages_pixels(data, tmp_path):
    files = report.write_figures(data, tmp_path / "figs")
    assert [os.path.basename(f) for f in files] == [f"{f.name}.png" for f in report.FIGURES]
    for f in files:
        with open(f, "rb") as fh:
            assert fh.read(8) == b"\x89PNG\r\n\x1a\n", f


# --- what the report reads -------------------------------------------------------------------------


def test_load_reads_the_latest_experiment_by_default(campaign, data):
    assert data.experiment.id == campaign["experiment"] and data.experiment.id > campaign["older"]
    assert data.plan_ids == ["P1", "P2", "P3", "H1"]
    for pid, sim in campaign["sims"].items():
        np.testing.assert_array_equal(data.runs[pid]["exec_time_s"], sim.exec_time_s)
        assert sorted(data.histories[pid]) == HISTORY_RUNS
    older = report.load(campaign["db"], experiment=campaign["older"])
    assert older.plans == [] and older.notes and older.map_slice is None


def test_table_metrics_are_the_assessments(campaign, data):
    rows = {r.plan_id: r for r in report.rows(data)}
    for pid, sim in campaign["sims"].items():
        t = sim.exec_time_s[sim.outcome == "completed"]
        r = rows[pid]
        assert r.runs == sim.runs
        assert r.mean == pytest.approx(np.mean(t)) and r.variance == pytest.approx(np.var(t, ddof=1))
        assert r.cvar == pytest.approx(metrics.var_cvar(t, ALPHA)[1])
        assert r.collision["k"] == int(sim.collided.sum())
    assert rows[campaign["selection"]["chosen"]].mark.startswith("\u2605 selected")
    assert rows["H1"].planning_time_s is None and rows["H1"].gammas is None
    assert rows["P1"].high_level_length == len(data.plan("P1").info["actions"])


def test_exec_time_annotates_collisions_and_failures(campaign, data):
    from matplotlib.figure import Figure

    fig = Figure()
    ax = fig.add_subplot()
    assert report.plot_exec_time(data, ax=ax) is fig
    labels = [t.get_text().split("\n") for t in ax.get_xticklabels()]
    expected = []
    for p in campaign["plans"]:
        sim = campaign["sims"][p.plan_id]
        star = " \u2605" if p.plan_id == data.chosen else ""
        expected.append([p.plan_id + star, f"{int(sim.collided.sum())} coll.",
                         f"{int(np.sum(sim.outcome != 'completed'))} fail. / {sim.runs}"])
    assert labels == expected
    # Some plans have fewer than VIOLIN_MIN_RUNS completed runs: box plots for every plan.
    assert not [c for c in ax.collections if c.__class__.__name__ in ("PolyCollection", "FillBetweenPolyCollection")]
    assert len(ax.patches) == len(campaign["plans"])


def test_exec_time_violins_when_every_plan_has_enough_runs(campaign, data):
    from matplotlib.figure import Figure

    only_p1 = dataclasses.replace(data, plans=[data.plan("P1")])
    assert only_p1.completed_times("P1").size >= report.figures.VIOLIN_MIN_RUNS
    fig = Figure()
    ax = fig.add_subplot()
    report.plot_exec_time(only_p1, ax=ax)
    bodies = [c for c in ax.collections if c.__class__.__name__ in ("PolyCollection", "FillBetweenPolyCollection")]
    assert len(bodies) == 1 and not ax.patches
    t = only_p1.completed_times("P1")
    # The violin spans the completed runs' range (a kernel estimate cut at the extremes).
    ys = bodies[0].get_paths()[0].vertices[:, 1]
    assert ys.min() == pytest.approx(t.min()) and ys.max() == pytest.approx(t.max())


def test_map_slice_is_at_the_mission_depth_and_shows_the_structures(campaign, data):
    m = data.map_slice
    assert m is not None
    z = np.median(data.paths[data.chosen][:, 2])
    voxel = _core.mapping.OccupancyMap.load(m.path).resolution
    assert abs(m.z_m - z) <= voxel / 2 + 1e-9  # the voxel layer that holds the mission depth
    ij = np.argwhere(m.state == 2)
    assert ij.shape[0] > 20, "the slice must cut through some structure"
    centres = [((m.x_edges[i] + m.x_edges[i + 1]) / 2, (m.y_edges[j] + m.y_edges[j + 1]) / 2, m.z_m) for j, i in ij]
    prims = scenario.scene_spec(campaign["scenario"])
    near = [min(q.signed_distance(c) for q in prims) <= 1.0 for c in centres]
    # Occupied voxels of the sonar map lie on the true structures (within two voxels): same frame, same slice.
    assert np.mean(near) >= 0.9, np.mean(near)


def test_map_draws_every_planned_path_and_the_flown_runs(campaign, data):
    from matplotlib.figure import Figure

    fig = Figure()
    ax = fig.add_subplot()
    report.plot_map(data, ax=ax)
    lines = ax.get_lines()
    for p in campaign["plans"]:
        path = data.paths[p.plan_id]
        assert any(len(ln.get_xdata()) == len(path) and np.allclose(ln.get_xdata(), path[:, 0]) for ln in lines), p
    dashed = [ln for ln in lines if ln.get_linestyle() == "--"]
    assert len(dashed) == 1 and np.allclose(dashed[0].get_xdata(), data.paths["H1"][:, 0])  # the one route
    flown = [ln for ln in lines if ln.get_color() == report.figures.FLOWN_COLOR]
    assert len(flown) == len(HISTORY_RUNS)  # the selected plan's histories


def test_gamma_chart_puts_every_swept_gamma_on_its_candidate(data):
    from matplotlib.figure import Figure

    fig = Figure()
    ax = fig.add_subplot()
    report.plot_gamma(data, ax=ax)
    got = sorted(x for c in ax.collections for x in c.get_offsets()[:, 0])
    want = sorted(g for p in data.plans for g in p.info["gammas"])
    assert got == pytest.approx(want)


def test_predicted_curves_end_at_the_success_probabilities(campaign, data):
    from matplotlib.figure import Figure

    fig = Figure()
    ax = fig.add_subplot()
    report.plot_predicted(data, ax=ax)
    solid = {ln.get_label(): ln for ln in ax.get_lines() if ln.get_linestyle() == "-" and ln.get_label() in RUNS}
    assert sorted(solid) == ["P1", "P2", "P3"]  # candidates only: the route has no prediction
    for pid, ln in solid.items():
        sim = campaign["sims"][pid]
        assert ln.get_ydata()[-1] == pytest.approx(np.mean(sim.outcome == "completed"))
    dashed = [ln for ln in ax.get_lines() if ln.get_linestyle() == "--" and len(ln.get_ydata())]
    for ln, p in zip(dashed, campaign["plans"]):
        pred = p.info["predicted"]
        assert ln.get_ydata()[-1] == pytest.approx(sum(pred["probabilities"]))


def test_predicted_panels_one_per_candidate_with_both_means(campaign, data):
    fig = report.plot_predicted(data)
    panels = [a for a in fig.axes if a.get_visible()]
    assert [a.get_title().split()[0] for a in panels] == ["P1", "P2", "P3"]
    for a, pid in zip(panels, ["P1", "P2", "P3"]):
        pred = data.plan(pid).info["predicted"]
        v, pr = np.asarray(pred["values_s"]), np.asarray(pred["probabilities"])
        sim = campaign["sims"][pid]
        (text,) = a.texts
        assert f"MDP {np.sum(v * pr) / np.sum(pr):.1f} s" in text.get_text()
        assert f"simulated {np.mean(sim.exec_time_s[sim.outcome == 'completed']):.1f} s" in text.get_text()


def test_calibration_points_are_the_assessments_proportions(campaign, data):
    from matplotlib.figure import Figure

    fig = Figure()
    ax = fig.add_subplot()
    report.plot_calibration(data, ax=ax)
    # One filled circle (failures) and one cross (collisions) per candidate; routes have no prediction.
    points = [(ln.get_marker(), ln.get_xdata()[0], ln.get_ydata()[0]) for ln in ax.get_lines()
              if ln.get_marker() in ("o", "x") and len(ln.get_xdata()) == 1]
    want = []
    for pid in ("P1", "P2", "P3"):
        x = 1.0 - data.plan(pid).info["goal_probability"] if data.plan(pid).info["predicted"] is None else \
            data.plan(pid).info["predicted"]["failure_probability"]
        a = campaign["assessment"]["plans"][pid]
        want += [("o", x, a["failure"]["p"]), ("x", x, a["collision"]["p"])]
    assert [m for m, _, _ in sorted(points)] == [m for m, _, _ in sorted(want)]
    assert np.allclose([xy for _, *xy in sorted(points)], [xy for _, *xy in sorted(want)])
    # The tank field's model counts collisions as recoveries: the plot says why its x leaves them out.
    assert data.collision_model == "recovery" and any("recovery" in t.get_text() for t in ax.texts)


def test_the_users_backend_is_left_alone(campaign):
    """The report draws into its own Figures: a backend the user chose stays chosen (in a fresh
    process, where nothing else has touched matplotlib; tests/py/test_plots.py checks every plot
    function in this one)."""
    code = ("import matplotlib; matplotlib.use('svg'); from riskplan import report; "
            f"report.render(report.load({str(campaign['db'])!r})); print(matplotlib.get_backend())")
    p = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert p.returncode == 0, p.stderr
    assert p.stdout.strip() == "svg"


# --- missing pieces --------------------------------------------------------------------------------


def test_missing_pieces_leave_notes_not_errors(campaign, tmp_path):
    """A store with plans and runs only: no documents, histories, predictions, map or calibration, and
    one trajectory file gone."""
    db_path = tmp_path / "bare.db"
    gone = tmp_path / "gone.json"
    with Store(db_path) as db:
        e = db.experiment(key="bare", seed=SEED, name="bare", scenario_path=str(tmp_path / "no-such.yaml"),
                          config={"map_path": str(tmp_path / "no-map.ot")})
        for p in campaign["plans"][:2]:
            info = dict(p.info, predicted=None)
            path = str(gone) if p.plan_id == "P2" else p.trajectory_path
            db.put_plan(e, PlanRecord(p.plan_id, p.source, path, p.trajectory_sha256, info))
            db.add_runs(e, p.plan_id, _runs_rows(campaign["sims"][p.plan_id]))
    d = report.load(db_path)
    notes = " | ".join(d.notes)
    for what in ("no assessment document", "no selection document", "gone.json", "no-such.yaml", "no-map.ot"):
        assert what in notes, notes
    rendered = report.render(d)
    drawn = {r.spec.name for r in rendered if r.png is not None}
    assert drawn == {"exec_time", "map", "gamma"}, [r.note for r in rendered]
    page = report.write_html(d, tmp_path / "bare.html", rendered)
    text = open(page).read()
    for r in rendered:
        if r.note:
            assert r.note in text.replace("&#x27;", "'").replace("&quot;", '"')
    assert text.count("<tr data-plan=") == 2


# --- the command -----------------------------------------------------------------------------------


def test_cli_report_writes_the_page_and_figures_beside_the_store(campaign, tmp_path):
    db = tmp_path / "copy" / "riskplan.db"
    db.parent.mkdir()
    shutil.copy(campaign["db"], db)
    p = run_cli("report", db)
    page = db.parent / "report" / "report.html"
    assert str(page) in p.stdout and page.is_file()
    assert sorted(os.listdir(page.parent)) == sorted(["report.html"] + [f"{f.name}.png" for f in report.FIGURES])
    html = tmp_path / "only.html"
    j = json.loads(run_cli("report", db, "--html", html, "--experiment", campaign["experiment"], "--json").stdout)
    assert j["html"] == str(html) and j["figures"] == [] and j["experiment"] == campaign["experiment"]
    assert html.is_file()


def test_cli_report_bad_stores_are_bad_input(campaign, tmp_path):
    missing = tmp_path / "none.db"
    assert str(missing) in one_error(run_cli("report", missing, check=False), cli.EXIT_BAD_INPUT)
    junk = tmp_path / "junk.db"
    junk.write_text("not a database\n" * 100)
    line = one_error(run_cli("report", junk, check=False), cli.EXIT_BAD_INPUT)
    assert str(junk) in line and "riskplan store" in line
    empty = tmp_path / "empty.db"
    Store(empty).close()
    line = one_error(run_cli("report", empty, check=False), cli.EXIT_BAD_INPUT)
    assert str(empty) in line and "no experiment" in line
    line = one_error(run_cli("report", campaign["db"], "--experiment", "999", check=False), cli.EXIT_BAD_INPUT)
    assert str(campaign["db"]) in line and "no experiment 999" in line


def test_load_errors_name_the_file(tmp_path):
    with pytest.raises(StoreError, match="a folder"):
        report.load(tmp_path)
    (tmp_path / "zero.db").write_bytes(b"")
    with pytest.raises(StoreError, match=re.escape(str(tmp_path / "zero.db"))):
        report.load(tmp_path / "zero.db")
