"""Selection of a plan from its simulated runs (riskplan.selection, docs/selection.md).

Runs are built so that each strategy's answer is known by hand: constant or two-valued times
whose CVaR, mean and std are exact, failure flags whose McNemar or Fisher p-value is computed here
from the binomial and hypergeometric formulas, and Bernoulli plans drawn from per-run seeds for
the adaptive allocation.
"""

import json
import math

import numpy as np
import pytest

from riskplan import selection as S
from riskplan.scenario import AssessmentConfig


def sample(times, failed=None, collided=None, start=0, **quantities):
    t = np.asarray(times, dtype=float)
    f = np.zeros(t.size, bool) if failed is None else np.asarray(failed, bool)
    c = f.copy() if collided is None else np.asarray(collided, bool)
    return S.PlanSample(exec_time_s=t, collided=c, failed=f, run_index=np.arange(start, start + t.size),
                        quantities=quantities)


def two_valued(low, high, n_high, n=100):
    """n runs: n - n_high at ``low``, then n_high at ``high``."""
    return np.r_[np.full(n - n_high, float(low)), np.full(n_high, float(high))]


def mcnemar_p(only_a: int, only_b: int) -> float:
    n, k = only_a + only_b, min(only_a, only_b)
    return min(1.0, 2.0 * sum(math.comb(n, i) for i in range(k + 1)) / 2.0 ** n)


def fisher_p(ka: int, na: int, kb: int, nb: int) -> float:
    """Two-sided Fisher exact p: the tables with the margins fixed, as likely as or less than this one."""
    k, n = ka + kb, na + nb

    def pr(x):
        return math.comb(na, x) * math.comb(nb, k - x) / math.comb(n, k)

    p0 = pr(ka)
    return sum(pr(x) for x in range(max(0, k - nb), min(k, na) + 1) if pr(x) <= p0 * (1 + 1e-7))


# --- PlanSample ----------------------------------------------------------------------------------


def test_plan_sample_checks_its_arrays():
    with pytest.raises(ValueError, match="failed has 2 values, expected one per run \\(3\\)"):
        S.PlanSample(exec_time_s=[1.0, 2.0, 3.0], collided=[0, 0, 0], failed=[0, 0])
    with pytest.raises(ValueError, match="collided must be booleans"):
        S.PlanSample(exec_time_s=[1.0], collided=[2], failed=[0])
    with pytest.raises(ValueError, match="exec_time_s must be finite; run 1 has nan"):
        S.PlanSample(exec_time_s=[1.0, math.nan], collided=[0, 0], failed=[0, 0])
    with pytest.raises(ValueError, match="run_index must be distinct integers >= 0"):
        S.PlanSample(exec_time_s=[1.0, 2.0], collided=[0, 0], failed=[0, 0], run_index=[3, 3])
    a = sample([1.0, 2.0], energy_j=[5.0, 6.0])
    with pytest.raises(ValueError, match="run index 1 is already in the sample"):
        a.extend(sample([3.0], start=1, energy_j=[7.0]))
    with pytest.raises(ValueError, match="expected \\['energy_j'\\]"):
        a.extend(sample([3.0], start=2))
    b = a.extend(sample([3.0], start=2, energy_j=[7.0]))
    assert b.run_index.tolist() == [0, 1, 2] and b.values("energy_j").tolist() == [5.0, 6.0, 7.0]
    with pytest.raises(ValueError, match="no quantity 'distance_m'; it has exec_time_s, energy_j"):
        b.values("distance_m")


# --- lexicographic -------------------------------------------------------------------------------


def test_failure_probability_decides_first_by_mcnemar():
    times = two_valued(100, 101, 50)
    risky = np.zeros(100, bool)
    risky[:30] = True          # 30 failures; the safe plan fails on 2 of them and on 1 other run
    safe = np.zeros(100, bool)
    safe[[0, 1, 99]] = True
    sel = S.select({"fast": sample(times - 50, risky), "safe": sample(times, safe)})
    assert (sel.chosen, sel.runner_up, sel.separated) == ("safe", "fast", True)
    assert (sel.key, sel.test) == ("failure_probability", "mcnemar-exact")
    assert sel.p_value == pytest.approx(mcnemar_p(1, 28), rel=1e-9)  # discordant pairs: safe-only 1, fast-only 28
    assert sel.comparisons[0].paired_runs == 100
    assert "separated from the runner-up fast on failure_probability" in sel.reason
    assert sel.plans["fast"].failure.p == 0.3 and sel.plans["safe"].failure.k == 3


def test_unpaired_runs_use_fishers_exact_test():
    fa, fb = np.zeros(50, bool), np.zeros(60, bool)
    fa[:1], fb[:9] = True, True
    sel = S.select({"a": sample(np.full(50, 10.0), fa), "b": sample(np.full(60, 10.0), fb, start=1000)})
    c = sel.comparisons[0]
    assert (c.key, c.test, c.paired_runs) == ("failure_probability", "fisher-exact", 0)
    assert c.p_value == pytest.approx(fisher_p(1, 50, 9, 60), rel=1e-9)
    assert sel.separated == (c.p_value < 0.05) and sel.chosen == "a"


def test_cvar_decides_when_failures_are_indistinguishable():
    # steady: 100 s always (CVaR_0.9 = mean = 100); gambler: 80 s, but 150 s on 20 runs (mean 94,
    # CVaR_0.9 150). No failures: the CVaR decides against the lower mean.
    sel = S.select({"gambler": sample(two_valued(80, 150, 20)), "steady": sample(np.full(100, 100.0))})
    assert sel.plans["gambler"].cvar == pytest.approx(150.0) and sel.plans["gambler"].mean == pytest.approx(94.0)
    assert sel.plans["steady"].cvar == 100.0 and sel.plans["steady"].std == 0.0
    assert (sel.chosen, sel.separated, sel.key) == ("steady", True, "cvar")
    assert sel.interval.high < 0.0 and sel.test == "paired-bootstrap"
    assert [c.key for c in sel.comparisons] == ["failure_probability", "cvar"]
    assert sel.comparisons[0].p_value == 1.0  # no discordant pair


def test_mean_decides_when_the_tails_are_the_same():
    # The same 10 slowest runs (200 s) in both plans: CVaR_0.9 = 200 for both and not separated;
    # the other 90 runs take 50 s in one plan and 60 s in the other, so the mean decides.
    a, b = sample(two_valued(50, 200, 10)), sample(two_valued(60, 200, 10))
    sel = S.select({"b": b, "a": a})
    assert sel.plans["a"].cvar == pytest.approx(200.0) and sel.plans["b"].cvar == pytest.approx(200.0)
    assert (sel.chosen, sel.runner_up, sel.separated, sel.key) == ("a", "b", True, "mean")
    cvar = sel.comparisons[1]
    assert cvar.key == "cvar" and not cvar.separated and cvar.interval.low <= 0.0 <= cvar.interval.high
    assert sel.interval.high < 0.0 and sel.interval.low >= -10.0  # per run a - b is -10 or 0
    assert sel.plans["a"].mean == pytest.approx(65.0) and sel.plans["b"].mean == pytest.approx(74.0)


def test_identical_plans_are_never_separated():
    t = np.linspace(90.0, 110.0, 40)
    sel = S.select({"P1": sample(t), "P2": sample(t)})
    assert (sel.chosen, sel.runner_up, sel.separated, sel.key) == ("P1", "P2", False, "mean")
    assert sel.interval.low == sel.interval.high == 0.0
    assert "not separated from the runner-up P2" in sel.reason and "point estimates" in sel.reason
    assert sel.ranking == ["P1", "P2"] and sel.pareto_front == ["P1", "P2"]


def test_a_plan_without_completed_runs_is_ranked_last_and_never_chosen():
    # Lexicographic: it is still the runner-up, separated on its failures (6 discordant pairs: p = 1/32).
    plans = {"broken": sample(np.full(6, 1.0), np.ones(6, bool)), "ok": sample(np.full(6, 50.0))}
    sel = S.select(plans)
    assert (sel.chosen, sel.runner_up, sel.ranking) == ("ok", "broken", ["ok", "broken"])
    assert sel.separated and sel.key == "failure_probability" and sel.p_value == pytest.approx(1 / 32)
    assert sel.plans["broken"].cvar is None and sel.plans["broken"].mean is None
    mv = S.select(plans, strategy="mean_variance")
    assert (mv.chosen, mv.runner_up, mv.ranking) == ("ok", None, ["ok", "broken"])
    assert "the only plan with a completed run" in mv.reason
    none = S.select({"x": sample([1.0, 2.0], [True, True]), "y": sample([1.0], [True])})
    assert none.chosen is None and "no plan completed a run" in none.reason and none.ranking == ["x", "y"]


# --- mean-variance, constrained, Pareto ----------------------------------------------------------


def test_mean_variance_scores_mean_plus_k_std():
    gambler, steady = sample(two_valued(80, 150, 20)), sample(np.full(100, 100.0))
    std = float(np.std(two_valued(80, 150, 20), ddof=1))  # 28.14...
    sel = S.select({"gambler": gambler, "steady": steady}, strategy="mean_variance")
    assert sel.plans["gambler"].score == pytest.approx(94.0 + std)
    assert (sel.chosen, sel.key, sel.separated) == ("steady", "score", True)
    sel0 = S.select({"gambler": gambler, "steady": steady}, AssessmentConfig(k=0.0), strategy="mean_variance")
    assert sel0.chosen == "gambler" and sel0.plans["gambler"].score == pytest.approx(94.0)
    assert sel0.strategy == "mean_variance" and sel0.settings["strategy"] == "mean_variance"


def test_constrained_uses_the_upper_confidence_bounds():
    # 0 failures in 100: Wilson upper bound z^2 / (n + z^2) = 0.036 <= 0.05; 2 in 100: 0.070 > 0.05.
    f2 = np.zeros(100, bool)
    f2[:2] = True
    plans = {"quick": sample(np.full(100, 50.0), f2), "sure": sample(np.full(100, 60.0))}
    sel = S.select(plans, strategy="constrained")
    z2 = 1.959963984540054 ** 2
    assert sel.plans["sure"].failure.ci.high == pytest.approx(z2 / (100 + z2))
    assert sel.plans["quick"].failure.ci.high > 0.05
    assert (sel.chosen, sel.runner_up, sel.feasible) == ("sure", None, ["sure"])
    assert sel.ranking == ["sure", "quick"]
    looser = S.select(plans, AssessmentConfig(max_failure_probability=0.1), strategy="constrained")
    assert (looser.chosen, looser.runner_up, looser.separated, looser.key) == ("quick", "sure", True, "mean")
    capped = S.select(plans, AssessmentConfig(max_failure_probability=None, max_cvar_s=55.0), strategy="constrained")
    assert capped.chosen == "quick" and capped.feasible == ["quick"]


def test_constrained_with_no_feasible_plan_picks_nothing():
    f = np.zeros(20, bool)
    f[:5] = True
    sel = S.select({"a": sample(np.full(20, 10.0), f), "b": sample(np.full(20, 20.0), f)},
                   AssessmentConfig(max_cvar_s=5.0), strategy="constrained")
    assert sel.chosen is None and sel.runner_up is None and not sel.separated and sel.feasible == []
    assert sel.reason.startswith("no plan meets the bounds, none chosen: a: failure probability upper bound")
    assert "CVaR upper bound 10 > 5" in sel.reason and sel.ranking == ["a", "b"]


def test_pareto_front_of_the_point_estimates():
    f10 = np.zeros(100, bool)
    f10[:10] = True
    plans = {"fast_risky": sample(np.full(100, 50.0), f10), "slow_safe": sample(np.full(100, 90.0)),
             "dominated": sample(np.full(100, 95.0)), "middle": sample(two_valued(60, 100, 10))}
    sel = S.select(plans)
    assert sel.pareto_front == ["fast_risky", "slow_safe", "middle"]
    # fast_risky's 10 failures separate it (McNemar); middle's CVaR (100 against slow_safe's 90) rests
    # on its 10 slowest runs, too few to separate, so the mean (64 against 90) decides for middle.
    assert (sel.chosen, sel.runner_up, sel.key, sel.separated) == ("middle", "slow_safe", "mean", True)
    assert not sel.comparisons[1].separated and sel.comparisons[1].key == "cvar"
    assert sel.ranking == ["middle", "slow_safe", "dominated", "fast_risky"]


def test_strategy_and_input_errors():
    with pytest.raises(ValueError, match="strategy must be one of lexicographic, mean_variance, constrained"):
        S.select({"a": sample([1.0])}, strategy="best")
    with pytest.raises(ValueError, match="no plans to choose from"):
        S.select({})
    with pytest.raises(ValueError, match="plan 'a' has no runs"):
        S.select({"a": sample([])})
    with pytest.raises(ValueError, match="no quantity 'energy_j'"):
        S.select({"a": sample([1.0])}, AssessmentConfig(quantity="energy_j"))


def test_selection_json_is_strict_and_complete():
    sel = S.select({"P1": sample(np.full(10, 5.0)), "P2": sample(np.full(10, 6.0))})
    d = json.loads(sel.to_json(), parse_constant=lambda c: pytest.fail(f"non-strict JSON constant {c}"))
    assert {"strategy", "settings", "chosen", "runner_up", "separated", "key", "test", "p_value", "interval",
            "reason", "ranking", "pareto_front", "feasible", "plans", "comparisons"} <= set(d)
    assert d["plans"]["P1"]["failure"]["ci"]["method"] == "wilson" and d["settings"]["alpha"] == 0.9
    assert d["interval"] == {"low": -1.0, "high": -1.0, "confidence": 0.95, "method": "paired-bootstrap"}


def test_same_runs_same_selection_and_the_seed_moves_the_intervals():
    rng = np.random.default_rng(7)
    plans = {"a": sample(rng.normal(100, 10, 60)), "b": sample(rng.normal(102, 10, 60))}
    one, two = S.select(plans), S.select(plans)
    assert one.to_json() == two.to_json()
    other = S.select(plans, AssessmentConfig(seed=2))
    assert other.plans["a"].mean_ci != one.plans["a"].mean_ci


# --- adaptive allocation -------------------------------------------------------------------------


def bernoulli(p_fail: float, seed: int):
    """A plan whose run i fails w.p. p_fail, drawn from (seed, i); its time is that of run i (the same
    in every plan, as common random numbers give)."""
    def runs(start: int, n: int) -> S.PlanSample:
        idx = np.arange(start, start + n)
        u = np.array([np.random.default_rng([seed, int(i)]).random() for i in idx])
        t = np.array([100.0 + np.random.default_rng([0, int(i)]).exponential(5.0) for i in idx])
        return S.PlanSample(exec_time_s=t, collided=u < p_fail, failed=u < p_fail, run_index=idx)
    return runs


def _allocate(plans, budget, batch, n0=10):
    counts = {k: n0 for k in plans}

    def more(pid, n):
        s = plans[pid](counts[pid], n)
        counts[pid] += n
        return s

    return S.allocate({k: f(0, n0) for k, f in plans.items()}, more, budget_runs=budget, batch_runs=batch)


def test_allocation_separates_a_safe_plan_from_a_risky_one():
    plans = {"risky": bernoulli(0.3, 1), "safe": bernoulli(0.02, 2)}
    a = _allocate(plans, budget=400, batch=10)
    assert a.stopped == "separated" and a.selection.separated and a.selection.chosen == "safe"
    assert a.selection.key == "failure_probability" and a.selection.p_value < 0.05
    assert 0 < sum(a.added.values()) < 400 and a.added["risky"] == a.added["safe"]  # paired rounds
    assert a.samples["safe"].n == 10 + a.added["safe"] and a.rounds == a.added["safe"] // 10
    again = _allocate(plans, budget=400, batch=10)
    assert again.to_json() == a.to_json()  # deterministic given the callback


def test_allocation_of_identical_plans_stops_at_the_budget():
    plans = {"P1": bernoulli(0.1, 5), "P2": bernoulli(0.1, 5)}
    a = _allocate(plans, budget=95, batch=20)
    assert a.stopped == "budget" and not a.selection.separated
    assert a.added == {"P1": 48, "P2": 47}  # two full rounds (80 runs), then the 15 left: 8 and 7
    assert a.rounds == 3 and a.samples["P1"].n == 58


def test_allocation_checks_the_callback_and_its_arguments():
    plans = {"a": sample(np.full(10, 1.0)), "b": sample(np.full(10, 1.0))}
    with pytest.raises(ValueError, match="sample_more\\('a', 5\\) must return a PlanSample of 5 runs, got 4 runs"):
        S.allocate(plans, lambda pid, n: sample(np.ones(4), start=100), budget_runs=10, batch_runs=5)
    with pytest.raises(ValueError, match="budget_runs must be an integer >= 1, got 0"):
        S.allocate(plans, lambda pid, n: None, budget_runs=0)
    separated = {"a": sample(np.full(10, 1.0)), "b": sample(np.full(10, 2.0))}
    done = S.allocate(separated, lambda pid, n: pytest.fail("no run is needed"), budget_runs=10, batch_runs=5)
    assert (done.stopped, done.rounds, done.added) == ("separated", 0, {"a": 0, "b": 0})


def test_plan_sample_from_a_simulation_result():
    from riskplan.simulate import RUN_ARRAYS, Simulation

    outcome = np.array(["completed", "collision", "timeout", "completed"])
    arrays = {k: np.arange(4, dtype=float) + i for i, k in enumerate(RUN_ARRAYS)}
    sim = Simulation(scenario="s", trajectory="t.json", plan_id="P1", duration_s=10.0, length_m=5.0, runs=4, seed=1,
                     workers=1, fixes=[], outcome=outcome, collided=np.array([False, True, False, False]),
                     arrays=arrays, min_clearance_object=[""] * 4, incidents=[], simulated_s=1.0, wall_s=1.0,
                     real_time_factor=1.0)
    s = S.PlanSample.from_simulation(sim)
    assert s.failed.tolist() == [False, True, True, False] and s.collided.tolist() == [False, True, False, False]
    assert s.exec_time_s.tolist() == [0.0, 1.0, 2.0, 3.0] and s.run_index.tolist() == [0, 1, 2, 3]
    assert set(s.quantities) == set(RUN_ARRAYS) - {"exec_time_s"}
    assert s.values("energy_j").tolist() == arrays["energy_j"].tolist()


# --- on real simulated runs ----------------------------------------------------------------------


@pytest.fixture(scope="module")
def flown(tmp_path_factory):
    """Two 20 m straight trajectories past a tank (test_simulate's scenario): 'clear' 2 m from its
    surface, 'graze' 0.1 m from it, flown by the simulator with the same seed (common random numbers)."""
    from test_simulate import MINI, straight
    from riskplan import scenario

    d = tmp_path_factory.mktemp("flown")
    s = scenario.loads(MINI)
    straight(d / "clear.json", (10.0, -3.0, -15.0), (-10.0, -3.0, -15.0), s)
    straight(d / "graze.json", (10.0, -1.1, -15.0), (-10.0, -1.1, -15.0), s)
    return s, d


def _fly(flown, pid, runs):
    from riskplan import simulate

    s, d = flown
    return simulate.simulate(s, d / f"{pid}.json", runs=runs, seed=3, workers=1)


def test_selection_on_simulated_runs_separates_by_mcnemar(flown):
    sims = {k: _fly(flown, k, 12) for k in ("clear", "graze")}
    sel = S.select({k: S.PlanSample.from_simulation(r) for k, r in sims.items()})
    f = {k: r.outcome != "completed" for k, r in sims.items()}
    only_graze, only_clear = int(np.sum(f["graze"] & ~f["clear"])), int(np.sum(f["clear"] & ~f["graze"]))
    assert only_graze >= 6 and only_clear == 0  # the grazing trajectory hits the tank on most runs
    assert (sel.chosen, sel.separated, sel.key, sel.test) == ("clear", True, "failure_probability", "mcnemar-exact")
    assert sel.p_value == pytest.approx(mcnemar_p(only_clear, only_graze))
    # A collided run ends early: its time is not the mission's, so only completed runs count for the times.
    assert sims["graze"].exec_time_s[f["graze"]].max() < sims["clear"].exec_time_s.min()
    assert sel.plans["graze"].completed == 12 - int(f["graze"].sum())


def test_allocation_on_simulated_runs(flown):
    def more(pid, n):
        have = counts[pid]
        full = S.PlanSample.from_simulation(_fly(flown, pid, have + n))  # run i does not depend on the count
        counts[pid] += n
        keep = slice(have, have + n)
        return S.PlanSample(exec_time_s=full.exec_time_s[keep], collided=full.collided[keep], failed=full.failed[keep],
                            run_index=full.run_index[keep], quantities={k: v[keep] for k, v in full.quantities.items()})

    counts = {"clear": 2, "graze": 2}
    start = {k: S.PlanSample.from_simulation(_fly(flown, k, 2)) for k in counts}
    a = S.allocate(start, more, budget_runs=40, batch_runs=4)
    assert a.stopped == "separated" and a.selection.chosen == "clear" and a.added["clear"] == a.added["graze"]
    assert sum(a.added.values()) < 40
    # The runs allocate gathered are those of one simulation of as many runs.
    n = a.samples["graze"].n
    np.testing.assert_array_equal(a.samples["graze"].exec_time_s, _fly(flown, "graze", n).exec_time_s)
