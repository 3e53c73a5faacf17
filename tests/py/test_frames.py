"""The result types' ``to_dataframe()`` and ``repr``: one row per candidate, gamma, run, edge or
plan, each value the object's own field (or the runs CSV's, written by separate code), units in the
column names; a repr of a few lines without arrays; a clear ImportError without pandas."""

import io
import math
import sys

import numpy as np
import pytest

import riskplan
from riskplan import calibrate, planning, selection, simulate
from riskplan.pipeline import run as pipeline_run

pd = pytest.importorskip("pandas")


@pytest.fixture(scope="module")
def tank_sweep(tank_field):
    return riskplan.sweep(tank_field, samples=40, gamma_range=(0.4, 1.0), seed=2)


@pytest.fixture(scope="module")
def small(small_pipeline):
    """The small pipeline's scenario, result, a sweep of its model (costs in minutes), a simulation
    of the selected plan with histories, and an edge calibration."""
    sc, result = small_pipeline
    out = result.out_dir
    sweep = riskplan.sweep([f"{out}/model/domain.pddl", f"{out}/model/problem.pddl"], samples=20, seed=4)
    from riskplan import report

    data = report.load(result.db)
    chosen = next(p for p in data.plans if p.plan_id == result.selection["chosen"])
    sim = simulate.simulate(sc, chosen.trajectory_path, runs=5, seed=3, workers=1, history_runs=[0, 1])
    cal = calibrate.calibrate(sc, f"{out}/model", runs=3, seed=5)
    return {"scenario": sc, "result": result, "sweep": sweep, "sim": sim, "cal": cal, "data": data,
            "trajectory": chosen.trajectory_path}


def short_repr(obj, max_lines=12):
    text = repr(obj)
    lines = text.splitlines()
    assert 1 <= len(lines) <= max_lines, text
    assert "array(" not in text and "[[" not in text, text
    return text


def test_sweep_frame_has_one_row_per_candidate(tank_sweep):
    df = tank_sweep.to_dataframe()
    assert list(df.index) == [c.id for c in tank_sweep.candidates] and df.index.name == "candidate"
    assert tuple(df.columns) == planning.Sweep.DATAFRAME_COLUMNS
    for c in tank_sweep.candidates:
        row = df.loc[c.id]
        assert row["schema"] == " -> ".join(c.plan) and row["plan_length"] == len(c.plan)
        assert row["n_gammas"] == len(c.gammas)
        assert (row["gamma_min"], row["gamma_max"]) == (min(c.gammas), max(c.gammas))
        assert row["expected_cost"] == c.expected_cost and row["goal_probability"] == c.goal_probability
        assert row["cost_std"] == pytest.approx(math.sqrt(c.cost_variance))
        assert row["policy_states"] == c.policy_states
    # The shipped example states no cost unit: no seconds.
    assert tank_sweep.cost_unit_s is None and df["expected_cost_s"].isna().all()
    assert df["n_gammas"].sum() + len(tank_sweep.infeasible_gammas) == len(tank_sweep.gammas)


def test_sweep_frame_converts_to_seconds_where_the_model_states_its_unit(small):
    sweep = small["sweep"]
    assert sweep.cost_unit_s == 60.0  # riskplan's models count minutes
    df = sweep.to_dataframe()
    assert np.allclose(df["expected_cost_s"], [c.expected_cost * 60.0 for c in sweep.candidates])
    assert np.allclose(df["cost_std_s"], [math.sqrt(c.cost_variance) * 60.0 for c in sweep.candidates])


def test_candidate_frame_has_one_row_per_gamma(tank_sweep):
    c = max(tank_sweep.candidates, key=lambda c: len(c.gammas))
    df = c.to_dataframe()
    assert list(df.columns) == ["gamma", "certainty_equivalent"] and len(df) == len(c.gammas)
    assert df["gamma"].is_monotonic_increasing
    assert dict(zip(df["gamma"], df["certainty_equivalent"])) == dict(zip(c.gammas, c.certainty_equivalents))


def test_solution_frame_is_one_row_of_its_figures(tank_field):
    sol = riskplan.solve(tank_field, gamma=0.8)
    df = sol.to_dataframe()
    assert len(df) == 1
    row = df.iloc[0]
    for k in ("gamma", "status", "method", "states", "goal_probability", "expected_cost", "certainty_equivalent",
              "lower_bound", "upper_bound"):
        assert row[k] == getattr(sol, k), k
    assert row["cost_std"] == pytest.approx(math.sqrt(sol.cost_variance))
    assert row["plan_length"] == len(sol.plan) and row["solve_s"] == sol.timings["solve_s"]
    assert math.isnan(row["expected_cost_s"])  # no unit stated
    text = short_repr(sol)
    assert "gamma=0.8" in text and sol.status in text


def test_simulation_frame_is_the_runs_csv(small):
    sim = small["sim"]
    df = sim.to_dataframe()
    csv = pd.read_csv(io.StringIO(simulate.runs_csv(sim)), index_col="run", keep_default_na=False,
                      na_values={c: [""] for c in simulate.RUN_ARRAYS})
    assert list(df.index) == list(range(sim.runs)) and list(df.columns) == list(csv.columns)
    assert list(df["outcome"]) == list(csv["outcome"]) == [str(o) for o in sim.outcome]
    assert list(df["collided"]) == [str(v).lower() == "true" for v in csv["collided"]]
    for k in simulate.RUN_ARRAYS:
        assert np.allclose(df[k].to_numpy(float), csv[k].to_numpy(float), equal_nan=True), k
        assert np.array_equal(df[k].to_numpy(), sim.arrays[k]), k
    assert (df["seed"] == sim.seed).all()
    text = short_repr(sim)
    assert f"{sim.runs} runs (seed {sim.seed})" in text and sim.plan_id in text


def test_calibration_frame_has_one_row_per_edge(small):
    cal = small["cal"]
    df = cal.to_dataframe()
    assert list(df.index) == [e.edge for e in cal.edges] and tuple(df.columns) == calibrate.CalibrationFile.DATAFRAME_COLUMNS
    for e in cal.edges:
        row = df.loc[e.edge]
        for k in ("a", "b", "length_m", "predicted", "runs", "collisions", "observed", "within", "mean_exec_time_s"):
            assert row[k] == getattr(e, k), k
        assert (row["interval_low"], row["interval_high"]) == tuple(e.interval)
    assert df["within"].sum() == cal.summary.within
    text = short_repr(cal)
    assert str(cal) == text and f"{cal.summary.flown} of {cal.summary.edges} roadmap edges" in text


def test_pipeline_frame_has_one_row_per_plan(small):
    result = small["result"]
    df = result.to_dataframe()
    plans = pipeline_run.result_dict(result)["plans"]  # the `riskplan run --json` entries
    assert list(df.index) == [p["plan_id"] for p in plans]
    assert tuple(df.columns) == pipeline_run.PipelineResult.DATAFRAME_COLUMNS
    for p in plans:
        row = df.loc[p["plan_id"]]
        for k in ("source", "selected", "runs", "mean_s", "variance_s2", "cvar_s", "low_level_length_m"):
            assert row[k] == p[k], k
        assert row["std_s"] == pytest.approx(math.sqrt(p["variance_s2"]))
        for name in ("failure", "collision"):
            assert [row[f"{name}_{k}"] for k in ("k", "p", "low", "high")] == [p[name][k] for k in ("k", "p", "low", "high")]
    assert list(df.index[df["selected"]]) == [result.selection["chosen"]]
    text = short_repr(result)
    assert f"{len(plans)} plans" in text and f"selected {result.selection['chosen']}" in text


def samples(seed):
    rng = np.random.default_rng(seed)
    out = {}
    for pid, mean, p_fail in (("A", 500.0, 0.0), ("B", 520.0, 0.1), ("C", 505.0, 0.4)):
        t = rng.normal(mean, 5.0, 40)
        out[pid] = selection.PlanSample(exec_time_s=t, collided=np.zeros(40, bool), failed=rng.random(40) < p_fail)
    return out


def test_selection_frame_has_one_row_per_plan_in_ranking_order():
    sel = selection.select(samples(11))
    df = sel.to_dataframe()
    assert list(df.index) == sel.ranking and list(df["rank"]) == list(range(1, len(sel.ranking) + 1))
    assert list(df.index[df["chosen"]]) == [sel.chosen]
    assert set(df.index[df["pareto"]]) == set(sel.pareto_front)
    for pid, k in sel.plans.items():
        row = df.loc[pid]
        assert (row["runs"], row["completed"], row["failure_p"], row["failure_high"]) == (
            k.n, k.completed, k.failure.p, k.failure.ci.high)
        assert (row["cvar_exec_time_s"], row["cvar_exec_time_s_low"], row["mean_exec_time_s"]) == (
            k.cvar, k.cvar_ci.low, k.mean)
    text = short_repr(sel)
    assert text.startswith(f"Selection (lexicographic): {sel.chosen} over {sel.runner_up}")


def test_without_pandas_the_error_says_how_to_install_it(tank_sweep, monkeypatch):
    monkeypatch.setitem(sys.modules, "pandas", None)  # import pandas now raises ImportError
    with pytest.raises(ImportError, match=r"pip install 'riskplan\[pandas\]'"):
        tank_sweep.to_dataframe()
    with pytest.raises(ImportError, match=r"riskplan\[pandas\]"):
        selection.select(samples(1)).to_dataframe()


def test_sweep_repr_is_a_few_lines(tank_sweep):
    text = short_repr(tank_sweep)
    assert text.splitlines()[0].startswith(f"Sweep: {len(tank_sweep.candidates)} candidate plans over "
                                           f"{len(tank_sweep.gammas)} gammas")
    c = tank_sweep.candidates[0]
    assert short_repr(c).startswith(f"Candidate {c.id}: E[C] {c.expected_cost:.4g}")
