"""The Python surface of anytime solves: a search stopped by its budget returns its incumbent as a
Solution whose status says what is certified and what is estimated (the C++ tests check the
numbers; these check how they reach Python and JSON)."""

import json
import math

import pytest

import riskplan


@pytest.fixture(scope="module")
def blocksworld_p07(data_dir):
    """ippc2006 blocksworld p07: a search does not finish in seconds."""
    bw = data_dir / "ippc" / "ippc2006-blocksworld"
    return [str(bw / "domain.pddl"), str(bw / "p07.pddl")]


def stopped(files, **kw):
    args = dict(method="search", expansion_limit=30, rollouts=40, rollout_horizon=300, seed=5)
    args.update(kw)
    return riskplan.solve(riskplan.load(files), 1.0, **args)


def test_a_stopped_search_returns_its_incumbent(blocksworld_p07):
    r = stopped(blocksworld_p07)
    assert r.feasible and not r.certified
    assert r.status in ("bounded", "estimated")
    assert r.stopped_by == "expansion_limit"
    assert r.actions == 30  # states expanded by the search
    assert r.lower_bound > 0 and r.plan
    e = r.estimate
    assert isinstance(e, riskplan.Estimate)
    assert e.runs == 40 and e.requested == 40 and e.horizon == 300 and e.seed == 5
    assert e.goal_probability_ci[0] <= e.goal_probability <= e.goal_probability_ci[1]
    assert e.expected_cost_ci[0] <= e.expected_cost <= e.expected_cost_ci[1]
    assert e.goal_runs + e.dead_end_runs + e.truncated_runs == e.runs
    if r.status == "estimated":
        assert math.isinf(r.upper_bound) and r.gap is None
        assert r.goal_probability is None and r.expected_cost is None and r.certainty_equivalent is None
        assert "not bounded" in r.message and "estimated by 40 rollouts" in r.message
    else:
        assert r.gap == pytest.approx(r.upper_bound - r.lower_bound) and r.gap >= 0
        assert r.expected_cost is not None and "bounded with gap" in r.message
    # JSON: the new fields are there and plain values.
    d = json.loads(json.dumps(r.to_dict()))
    assert d["status"] == r.status and d["certified"] is False and d["stopped_by"] == "expansion_limit"
    assert d["estimate"]["runs"] == 40 and len(d["estimate"]["expected_cost_ci"]) == 2


@pytest.mark.parametrize("runs", [2, 3, 7, 40])
def test_expected_cost_interval_is_students_t(blocksworld_p07, runs):
    # A few runs (ippc schedule problems give 1-5 in the corpus) need the t quantile: with 3 runs
    # the normal 1.96 is 2.2 times too narrow. Checked against SciPy's quantile.
    from scipy import stats

    e = stopped(blocksworld_p07, rollouts=runs).estimate
    assert e.runs == runs and e.cost_std > 0
    half = stats.t.ppf(0.975, runs - 1) * e.cost_std / math.sqrt(runs)
    assert e.expected_cost_ci[0] == pytest.approx(e.expected_cost - half, rel=1e-12)
    assert e.expected_cost_ci[1] == pytest.approx(e.expected_cost + half, rel=1e-12)


def test_same_seed_same_numbers(blocksworld_p07):
    a, b, c = stopped(blocksworld_p07), stopped(blocksworld_p07), stopped(blocksworld_p07, seed=6)
    assert a.estimate == b.estimate and a.message == b.message and a.plan == b.plan
    assert c.lower_bound == a.lower_bound  # the search does not depend on the rollout seed
    assert c.estimate.seed == 6


def test_without_anytime_the_stop_raises(blocksworld_p07):
    with pytest.raises(riskplan.SearchBudgetExceeded, match="expansion limit of 30") as e:
        stopped(blocksworld_p07, anytime=False)
    # The exception carries what stopped the search and its sound lower bound as values.
    assert e.value.stopped_by == "expansion_limit"
    assert e.value.states_expanded == 30
    assert e.value.lower_bound == stopped(blocksworld_p07, rollouts=0).lower_bound > 0


def test_stop_reasons_are_an_enum_named_as_stopped_by():
    sr = riskplan._core.mdp.StopReason
    assert "stopped" in sr.__doc__ and "none" in sr.__doc__
    assert [r.name for r in sr.__members__.values()] == [
        "none", "time_limit", "expansion_limit", "sweep_limit", "state_limit", "memory_limit"]
    assert int(sr.none) == 0
    # Raised from Python, StateLimitExceeded has the class's default reason.
    assert riskplan.StateLimitExceeded("x").stopped_by == "state_limit"


def test_an_explicit_solve_result_carries_its_stop_reason(data_dir):
    files = [str(data_dir / "seed-ppddl" / "20states" / f) for f in ("SonarAUVDomain.pddl", "SonarAUVProblem.pddl")]
    m = riskplan.load(files).mdp()
    o = riskplan._core.mdp.SolveOptions()
    full = riskplan._core.mdp.solve_mdp(m, o)
    assert full.stopped_by == riskplan._core.mdp.StopReason.none
    o.max_sweeps = 64  # the paper's 20states problem needs more: a sound bracket around the optimum
    r = riskplan._core.mdp.solve_mdp(m, o)
    assert r.stopped_by == riskplan._core.mdp.StopReason.sweep_limit
    assert r.lower_bound <= full.value_at_initial <= r.upper_bound


def test_no_rollouts_leaves_only_the_lower_bound_or_a_bound(blocksworld_p07):
    r = stopped(blocksworld_p07, rollouts=0)
    assert r.estimate is None
    assert r.status in ("bounded", "unevaluated")
    if r.status == "unevaluated":
        assert "no rollouts" in r.message and math.isinf(r.upper_bound)


def test_a_completed_solve_is_certified(tank_field):
    r = riskplan.solve(tank_field, 0.9, method="search", expansion_limit=100_000)
    assert r.status == "solved" and r.certified and r.stopped_by is None and r.estimate is None
    assert r.gap == pytest.approx(0.0, abs=1e-6)
    assert r.lower_bound <= r.certainty_equivalent <= r.upper_bound + 1e-9


@pytest.mark.parametrize("kw, field", [
    ({"rollouts": -1}, "rollouts"),
    ({"rollout_horizon": 0}, "rollout_horizon"),
    ({"expansion_limit": 2.5}, "expansion_limit"),
    ({"seed": -3}, "seed"),
    ({"seed": 2**64}, "seed"),
    ({"incumbent_time_limit_s": -1.0}, "incumbent_time_limit_s"),
])
def test_bad_anytime_options_are_rejected(tank_field, kw, field):
    with pytest.raises(ValueError, match=field):
        riskplan.solve(tank_field, 1.0, **kw)


def test_corpus_classes_cover_every_row_status():
    from riskplan import bench

    statuses = ["solved", "bounded", "estimated", "unevaluated", "over budget", "over memory budget",
                "over state limit", "rejected", "rejected (invalid file)", "no finite-cost policy"]
    rows = [{"class": bench._corpus_class(s)} for s in statuses]
    counts = bench.corpus_counts(rows)
    assert list(counts) == list(bench.CORPUS_CLASSES)
    assert counts == {"solved": 1, "bounded": 1, "estimated": 1, "over budget": 4, "rejected": 2, "infeasible": 1}


def test_a_grounding_budget_raises_naming_the_problem(data_dir):
    files = [str(data_dir / "seed-ppddl" / "50states" / f) for f in ("SonarAUVDomain.pddl", "SonarAUVProblem.pddl")]
    with pytest.raises(riskplan.GroundingBudgetExceeded, match="SonarAUVProblem.pddl"):
        riskplan.load(files, time_limit_s=1e-9)
    with pytest.raises(ValueError, match="time_limit_s"):
        riskplan.load(files, time_limit_s=-1)
    assert riskplan.load(files, time_limit_s=600).stats.relevant_actions > 0  # a budget not used up


def test_the_estimate_names_the_policy_its_runs_follow(blocksworld_p07):
    # Stopped after 30 expansions, the greedy incumbent's nominal path does not reach the goal
    # (it loops on the lower bounds' plateau); the determinization replanner reaches it always
    # (its runs are long-tailed: one of these 40 takes more than 300 steps, all end by 1000).
    r = stopped(blocksworld_p07, rollout_horizon=1000)
    assert r.status == "estimated" and not r.certified
    assert r.estimate.policy == "replan"
    assert r.estimate.to_dict()["policy"] == "replan"
    assert r.estimate.goal_probability == 1.0
    assert "the runs follow the determinization replanner" in r.message


def test_replan_likely_ratio_is_an_option_checked_by_name():
    so = riskplan._core.mdp.SearchOptions()
    assert so.replan_likely_ratio == 0.5  # the likely outcomes first, by default
    so.replan_likely_ratio = 0.0
    so.validate()
    so.replan_likely_ratio = 1.5
    with pytest.raises(ValueError, match="replan_likely_ratio must lie in \\[0, 1\\]"):
        so.validate()
