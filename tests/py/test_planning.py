"""The Python planning surface: load / solve / sweep, results, NumPy views, errors.

Expected values are derived by hand from the shipped tank-field problem
(scenarios/planning/tank_field): costs in minutes; inspections cost 1.5 and succeed w.p. 0.9
(retried); the three routes from the large tank to the small tank are
  A  the quad passage: two edges of 1.0 with a 0.15 chance of a 5-minute recovery each,
  B  around the quad:  two edges of 1.8 with a 0.05 chance of a 5-minute recovery each,
  C  tank pair -> platform -> clone: 1.2 + 1.6 + 1.6 + 1.2, no risk.
"""

import math

import numpy as np
import pytest
from scipy.optimize import brentq, linprog

import riskplan

INSPECT = 1.5 / 0.9          # expected cost of one inspection with retries
PREFIX = 2.0 + 2 * INSPECT   # start -> large tank, and both inspections


def route_ce(route: str, lam: float) -> float:
    """Certainty equivalent of a route's transit part under exponential utility with rate lam."""
    def edge(t, p, d):
        return t + (math.log1p(p * math.expm1(lam * d)) / lam if p else 0.0)

    if route == "A":
        return 2 * edge(1.0, 0.15, 5.0)
    if route == "B":
        return 2 * edge(1.8, 0.05, 5.0)
    return 1.2 + 1.6 + 1.6 + 1.2


def inspection_ce(lam: float) -> float:
    # U = e^{1.5 lam} (0.9 + 0.1 U)  =>  U = 0.9 e^{1.5 lam} / (1 - 0.1 e^{1.5 lam})
    e = math.exp(1.5 * lam)
    return math.log(0.9 * e / (1 - 0.1 * e)) / lam


def uses(plan, waypoint: str) -> bool:
    return any(waypoint in a for a in plan)


@pytest.fixture(scope="module")
def problem(tank_field):
    return riskplan.load(tank_field)


def test_risk_neutral_optimum_is_the_quad_passage(problem):
    r = riskplan.solve(problem, 1.0)
    assert r.feasible and r.method == "search"  # auto: one gamma is searched
    assert r.goal_probability == pytest.approx(1.0, abs=1e-12)
    assert r.expected_cost == pytest.approx(PREFIX + 2 * 1.75, abs=1e-7)
    assert r.certainty_equivalent == pytest.approx(r.expected_cost, abs=1e-7)
    assert r.lower_bound <= r.expected_cost + 1e-9 <= r.upper_bound + 2e-9
    assert uses(r.plan, "quad-passage") and r.plan[-1].startswith("(inspect")
    # Var: two independent Bernoulli(0.15) delays of 5, two geometric(0.9) inspections of 1.5.
    var = 2 * 0.15 * 0.85 * 25 + 2 * 1.5**2 * 0.1 / 0.9**2
    assert r.cost_variance == pytest.approx(var, rel=1e-6)


@pytest.mark.parametrize("gamma", [0.9, 0.7, 0.5, 0.3])
def test_certainty_equivalent_matches_closed_form(problem, gamma):
    lam = -math.log(gamma)
    best = min("ABC", key=lambda k: route_ce(k, lam))
    r = riskplan.solve(problem, gamma)
    expect = 2.0 + 2 * inspection_ce(lam) + route_ce(best, lam)
    assert r.certainty_equivalent == pytest.approx(expect, abs=1e-6)
    assert uses(r.plan, {"A": "quad-passage", "B": "quad-around", "C": "tank-clone"}[best])


def test_infeasible_gamma_reports_the_smallest_feasible_gamma(problem):
    # An inspection retry loop has finite utility only if 0.1 e^{1.5 lam} < 1: gamma > 10^(-2/3).
    r = riskplan.solve(problem, 0.1)
    assert not r.feasible
    assert r.message
    assert r.min_feasible_gamma == pytest.approx(10 ** (-2 / 3), abs=1e-5)
    assert riskplan.solve(problem, 0.22).feasible


def test_sweep_finds_the_three_routes_with_ordered_gamma_ranges(problem):
    s = riskplan.sweep(problem, samples=100, gamma_range=(0.4, 1.0), seed=1)
    assert len(s.gammas) == 100 and all(0.4 <= g < 1.0 for g in s.gammas)
    assert [c.id for c in s.candidates] == [f"P{i + 1}" for i in range(len(s.candidates))]
    assert sum(len(c.gammas) for c in s.candidates) + len(s.infeasible_gammas) == 100
    routes = {}
    for c in s.candidates:
        key = "A" if uses(c.plan, "quad-passage") else "B" if uses(c.plan, "quad-around") else "C"
        routes[key] = c
    assert set(routes) == {"A", "B", "C"}
    assert routes["A"].id == "P1"  # lowest expected cost
    costs = [c.expected_cost for c in s.candidates]
    assert costs == sorted(costs)
    assert routes["B"].expected_cost == pytest.approx(PREFIX + 2 * (1.8 + 0.25), abs=1e-7)
    assert routes["C"].expected_cost == pytest.approx(PREFIX + 5.6, abs=1e-7)
    # Policy switches where the routes' certainty equivalents cross (closed form, root-found).
    g_ab = math.exp(-brentq(lambda l: route_ce("A", l) - route_ce("B", l), 1e-6, 1.0))
    g_bc = math.exp(-brentq(lambda l: route_ce("B", l) - route_ce("C", l), 1e-6, 1.0))
    assert min(routes["A"].gammas) > g_ab > max(routes["B"].gammas)
    assert min(routes["B"].gammas) > g_bc > max(routes["C"].gammas)
    for c in s.candidates:
        for g, ce in zip(c.gammas, c.certainty_equivalents):
            assert ce >= c.expected_cost - 1e-9  # risk aversion: CE >= E[C]


def test_sweep_is_reproducible_and_seed_dependent(problem):
    a = riskplan.sweep(problem, samples=20, seed=5)
    b = riskplan.sweep(problem, samples=20, seed=5)
    c = riskplan.sweep(problem, samples=20, seed=6)
    assert a.gammas == b.gammas and a.to_dict()["candidates"] == b.to_dict()["candidates"]
    assert a.gammas != c.gammas


def test_sweep_argument_errors(problem):
    with pytest.raises(ValueError, match="either gammas or samples"):
        riskplan.sweep(problem)
    with pytest.raises(ValueError, match=r"\(0, 1\]"):
        riskplan.sweep(problem, [0.5, 1.5])
    with pytest.raises(ValueError):
        riskplan.sweep(problem, samples=10, gamma_range=(0.0, 1.0))
    with pytest.raises(ValueError, match="dead_ends"):
        riskplan.solve(problem, 1.0, dead_ends="ignore")


def test_mdp_arrays_are_read_only_views(problem):
    m = problem.mdp()
    assert m is not None
    n, k, t = m.num_states, m.num_choices, m.num_transitions
    assert m.state_begin.shape == (n + 1,) and m.choice_begin.shape == (k + 1,)
    assert m.target.shape == m.probability.shape == m.cost.shape == (t,)
    assert m.goal.shape == (n,)
    assert m.state_begin[-1] == k and m.choice_begin[-1] == t
    assert not m.probability.flags.writeable
    assert np.shares_memory(m.probability, m.probability)  # same buffer each time: no copy
    assert m.probability.ctypes.data == m.probability.ctypes.data
    sums = np.add.reduceat(m.probability, m.choice_begin[:-1].astype(np.int64))
    np.testing.assert_allclose(sums, 1.0, atol=1e-12)
    assert len(m.choice_labels) == k


def _exp_utility_lp(m, gamma):
    """max sum U  s.t.  U(s) <= sum_s' P e^{lam c} U(s') per choice, U(goal) = 1 (HiGHS)."""
    lam = -math.log(gamma)
    n = m.num_states
    rows, rhs = [], []
    sb, cb = m.state_begin, m.choice_begin
    for s in range(n):
        for k in range(sb[s], sb[s + 1]):
            row = np.zeros(n)
            row[s] += 1.0
            const = 0.0
            for j in range(cb[k], cb[k + 1]):
                w = m.probability[j] * math.exp(lam * m.cost[j])
                if m.goal[m.target[j]]:
                    const += w
                else:
                    row[m.target[j]] -= w
            rows.append(row)
            rhs.append(const)
    bounds = [(1.0, 1.0) if m.goal[s] else (0, None) for s in range(n)]
    return linprog(-np.ones(n), A_ub=np.array(rows), b_ub=np.array(rhs), bounds=bounds, method="highs")


def test_exponential_utility_agrees_with_an_lp_oracle(problem):
    m = problem.mdp()
    for gamma in (0.8, 0.5):
        lp = _exp_utility_lp(m, gamma)
        assert lp.status == 0
        ce_lp = math.log(lp.x[m.initial]) / -math.log(gamma)
        assert riskplan.solve(problem, gamma).certainty_equivalent == pytest.approx(ce_lp, abs=1e-6)
    assert _exp_utility_lp(m, 0.1).status == 3  # unbounded exactly where the solver says infeasible


def test_solve_mdp_options_and_kernel_counters(problem):
    m = problem.mdp()
    o = riskplan._core.mdp.SolveOptions()
    o.gamma = 0.8
    r = riskplan._core.mdp.solve_mdp(m, o)
    assert r.feasible and 0 < r.sweep_updates < r.transition_updates and r.sweep_seconds >= 0
    o.time_limit_s = -1.0
    with pytest.raises(ValueError, match="time_limit_s"):
        riskplan._core.mdp.solve_mdp(m, o)
    o.time_limit_s = 60.0  # generous: the same result
    assert riskplan._core.mdp.solve_mdp(m, o).value_at_initial == r.value_at_initial


def test_prepared_mdp_solves_like_the_plain_model(problem):
    # The prepared form (renumbered model, cached blocks) must give the same values and policy as
    # the plain solve at every gamma and in both dead-end modes, counting only per-solve work.
    m = problem.mdp()
    pm = riskplan._core.mdp.PreparedMdp(m)
    for mode in (riskplan._core.mdp.DeadEndMode.penalty, riskplan._core.mdp.DeadEndMode.maxprob):
        for gamma in (1.0, 0.9, 0.6):
            o = riskplan._core.mdp.SolveOptions()
            o.gamma = gamma
            o.dead_ends = mode
            a, b = riskplan._core.mdp.solve_mdp(m, o), riskplan._core.mdp.solve_mdp(pm, o)
            assert b.feasible == a.feasible
            assert list(b.policy) == list(a.policy)
            assert np.array_equal(np.asarray(b.value), np.asarray(a.value))
            assert (b.lower_bound, b.upper_bound) == (a.lower_bound, a.upper_bound)
            assert b.certainty_equivalent == a.certainty_equivalent
            assert 0 < b.transition_updates <= a.transition_updates


def test_prepared_mdp_keeps_its_model_alive(tmp_path):
    # The prepared model references the MDP: dropping every Python name of the MDP (and of the
    # problem that owns it) must not free it while the prepared model is in use.
    d, p = tmp_path / "d.pddl", tmp_path / "p.pddl"
    d.write_text(RETRY_DOMAIN)
    p.write_text(RETRY_PROBLEM)
    prob = riskplan.load([d, p])
    o = riskplan._core.mdp.SolveOptions()
    expected = riskplan._core.mdp.solve_mdp(prob.mdp(), o).value_at_initial
    pm = riskplan._core.mdp.PreparedMdp(prob.mdp())
    del prob
    import gc
    gc.collect()
    assert riskplan._core.mdp.solve_mdp(pm, o).value_at_initial == expected == pytest.approx(4.0)


RETRY_DOMAIN = """(define (domain retry)
  (:requirements :probabilistic-effects :negative-preconditions)
  (:predicates (at-a) (at-b) (done))
  (:action go :precondition (at-a) :effect (and (not (at-a)) (at-b)))
  (:action try :precondition (at-b)
    :effect (probabilistic 1/2 (and (not (at-b)) (done)) 1/2 (and (not (at-b)) (at-a)))))
"""
RETRY_PROBLEM = """(define (problem retry-1) (:domain retry) (:init (at-a)) (:goal (done)))
"""


def test_time_limit_reaches_the_explicit_solver(tmp_path):
    # A two-state retry cycle (unit costs; back to the start w.p. 1/2 every two steps):
    # U = e^{2 lam} / 2 / (1 - e^{2 lam} / 2), finite iff gamma > 2^(-1/2). At gamma = 0.3 the
    # uncapped solve proves infeasibility; with a time limit already over at the first check
    # (every 8th sweep) the explicit solve is "undecided" instead.
    d, pr = tmp_path / "d.pddl", tmp_path / "p.pddl"
    d.write_text(RETRY_DOMAIN)
    pr.write_text(RETRY_PROBLEM)
    lam = -math.log(0.9)
    e = math.exp(2 * lam) / 2
    p = riskplan.load([d, pr])  # the explicit model is built once, by the first solve
    assert riskplan.solve(p, 0.9, method="explicit").certainty_equivalent == pytest.approx(
        math.log(e / (1 - e)) / lam, rel=1e-9)
    proven = riskplan.solve(p, 0.3, method="explicit")
    assert not proven.feasible and "infeasible" in proven.message
    assert proven.min_feasible_gamma == pytest.approx(2 ** -0.5, abs=1e-5)
    assert proven.status == "solved" and proven.certified  # infeasibility is proven
    stopped = riskplan.solve(p, 0.3, method="explicit", time_limit_s=1e-9)
    assert not stopped.feasible and stopped.stopped_by == "time_limit"
    assert "time_limit_s" in stopped.message and "undecided" in stopped.message
    assert stopped.status == "unevaluated" and not stopped.certified
    assert stopped.to_dict()["stopped_by"] == "time_limit" and proven.to_dict()["stopped_by"] is None


def test_search_sees_dead_ends_the_heuristic_cannot(data_dir):
    # Exploding blocksworld p04: states from which the goal is unreachable although the delete
    # relaxation still reaches it. The penalty semantics value them at D (the explicit solver
    # fixes every such state at D); the search used to expand them and value them at D plus the
    # cost of the steps they can still take, a lower bound of 410.8 above the optimum 408.
    d = data_dir / "ippc" / "ippc2006-ex-blocksworld"
    files = [d / "domain.pddl", d / "p04.pddl"] if (d / "domain.pddl").exists() else [d / "p04.pddl"]
    ex = riskplan.solve(riskplan.load(files), 1.0, method="explicit")
    se = riskplan.solve(riskplan.load(files), 1.0, method="search")
    assert ex.expected_cost == pytest.approx(408.0, abs=1e-6)
    assert se.lower_bound <= ex.upper_bound + 1e-6
    assert se.upper_bound >= ex.lower_bound - 1e-6
    assert se.expected_cost == pytest.approx(ex.expected_cost, abs=1e-6)
    assert se.goal_probability == pytest.approx(ex.goal_probability, abs=1e-9)


def test_radius_one_region_is_proven_infinite_and_avoided(data_dir, tmp_path):
    # ippc2006 blocksworld p01 at gamma = 0.9: pick-tower fails (no change) w.p. 9/10 and
    # put-tower-on-block drops the tower w.p. 9/10, so e^lambda = 10/9 makes about half of the
    # 103k-state SCC a region of spectral radius exactly 1 (infinite utility; value iteration
    # grows only linearly there). The solver proves it infinite and avoids it. Independent
    # check: without the three tower actions (5,551 states, nothing near the boundary) the
    # optimum can only be higher, and here it is the same value: the brackets overlap.
    d = data_dir / "ippc" / "ippc2006-blocksworld"
    text = (d / "domain.pddl").read_text()
    no_tower = tmp_path / "domain_no_tower.pddl"
    no_tower.write_text(text[:text.index("(:action pick-tower")] + ")\n")
    full = riskplan.solve(riskplan.load([d / "domain.pddl", d / "p01.pddl"]), 0.9, method="explicit",
                          epsilon=1e-6, time_limit_s=120)
    less = riskplan.solve(riskplan.load([no_tower, d / "p01.pddl"]), 0.9, method="explicit", epsilon=1e-6)
    assert full.feasible and less.feasible, (full.message, less.message)
    assert "time_limit_s" not in full.message
    assert (full.states, less.states) == (103120, 5551)
    assert full.upper_bound - full.lower_bound <= 1e-6 and less.upper_bound - less.lower_bound <= 1e-6
    assert full.lower_bound <= less.upper_bound + 1e-12  # fewer actions: no lower optimum
    assert full.upper_bound >= less.lower_bound - 1e-12  # the same optimum


def test_parse_error_names_file_line_and_column(tmp_path):
    bad = tmp_path / "bad.pddl"
    bad.write_text("(define (domain d)\n  (:predicates (p))\n  (:action a :effect (and (q))))\n")
    prob = tmp_path / "prob.pddl"
    prob.write_text("(define (problem x) (:domain d) (:init) (:goal (p)))\n")
    with pytest.raises(riskplan.ParseError) as e:
        riskplan.load([bad, prob])
    assert e.value.file.endswith("bad.pddl")
    assert e.value.line == 3
    assert e.value.column > 0
    assert "q" in e.value.reason


def test_missing_file_is_a_clear_error(tmp_path):
    with pytest.raises((riskplan.ParseError, OSError)) as e:
        riskplan.load([tmp_path / "nope.pddl"])
    assert "nope.pddl" in str(e.value)


def test_state_limit_falls_back_to_search(tank_field):
    small = riskplan.load(tank_field, state_limit=3)
    assert small.mdp() is None
    r = riskplan.solve(small, 1.0)
    assert r.method == "search"
    assert r.expected_cost == pytest.approx(PREFIX + 3.5, abs=1e-5)
    with pytest.raises(riskplan.StateLimitExceeded):
        riskplan.solve(small, 1.0, method="explicit")


def test_unit_costs_count_actions(tank_field):
    r = riskplan.solve(riskplan.load(tank_field, costs="unit"), 1.0)
    # 3 moves + 2 inspections of 1/0.9 expected tries each
    assert r.expected_cost == pytest.approx(3 + 2 / 0.9, abs=1e-7)


def _seed_problem(data_dir, name):
    d = data_dir / "seed-ppddl" / name
    return riskplan.load([d / "SonarAUVDomain.pddl", d / "SonarAUVProblem.pddl"])


def test_search_progress_reaches_python_and_changes_nothing(data_dir):
    # Reports from the C++ search (GIL taken for the callback) with their figures; the search is
    # the same as without them. The interval is far below one heuristic evaluation: every check reports.
    quiet = _seed_problem(data_dir, "40states")
    expected = riskplan.solve(quiet, 1.0, method="search")
    p = _seed_problem(data_dir, "40states")
    riskplan.solve(p, 1.0, method="search")  # configures the planner
    reports, lines = [], []
    so = riskplan._core.mdp.SearchOptions()
    fmt = riskplan.planning._search_progress(lines.append)
    so.progress = lambda r: (reports.append((r.states_expanded, r.states_generated, r.lower_bound)), fmt(r))
    so.progress_interval_s = 1e-12
    p.planner.set_search_options(so)
    got = p.planner.solve(1.0)
    assert got.expected_cost == expected.expected_cost and list(got.plan) == list(expected.plan)
    assert len(reports) > 10 and len(lines) == len(reports)
    assert all(0 <= lb <= expected.expected_cost * (1 + 1e-12) and g >= e for e, g, lb in reports)
    assert [e for e, _, _ in reports] == sorted(e for e, _, _ in reports)
    assert lines[-1].startswith(f"search: {reports[-1][0]} states expanded ({reports[-1][1]} generated), lower bound ")


def test_progress_after_an_anytime_stop_reports_the_lookahead_and_the_runs(data_dir):
    # After the stop the lookahead completes the incumbent's closure, then 30 runs go: both report,
    # in that order, with their own lines, and the result is the one without reports.
    def stopped(progress=None):
        so = riskplan._core.mdp.SearchOptions()
        so.anytime, so.expansion_limit, so.rollouts, so.rollout_horizon, so.seed = True, 8, 30, 500, 3
        if progress is not None:
            so.progress, so.progress_interval_s = progress, 1e-12
        p = _seed_problem(data_dir, "40states")
        riskplan.solve(p, 1.0, method="search")  # configures the planner
        p.planner.set_search_options(so)
        return p.planner.solve(1.0)

    expected = stopped()
    phases, lines = [], []
    fmt = riskplan.planning._search_progress(lines.append)
    got = stopped(lambda r: (phases.append((r.phase, r.runs_done)), fmt(r)))
    assert got.estimate.runs == expected.estimate.runs == 30
    assert got.estimate.expected_cost == expected.estimate.expected_cost
    ph = riskplan._core.mdp.SearchPhase
    order = [ph.search, ph.completion, ph.rollouts]
    assert [order.index(x) for x, _ in phases] == sorted(order.index(x) for x, _ in phases)
    assert {x for x, _ in phases} == set(order)
    assert phases[-1] == (ph.rollouts, 29)
    assert any(s.startswith("after the stop: completing the incumbent's closure, the lookahead has expanded ")
               for s in lines)
    assert lines[-1].startswith("rollouts: 29 of 30 runs done, the lookahead has expanded "), lines[-1]


def test_build_and_ground_progress_reach_python(data_dir):
    # The explicit build and grounding report through Python callables (GIL taken) and change
    # nothing; one report per check at this interval (the build checks every 64 states).
    d = data_dir / "seed-ppddl" / "20states"
    files = [d / "SonarAUVDomain.pddl", d / "SonarAUVProblem.pddl"]
    expected = riskplan.solve(riskplan.load(files), 1.0, method="explicit")
    lines = []
    p = riskplan.load(files, progress=lines.append)  # at 1 s intervals: no report for this one
    assert riskplan.solve(p, 1.0, method="explicit", progress=lines.append).expected_cost == expected.expected_cost
    assert lines == []
    fresh = riskplan._core.ppddl.Planner.from_files([str(f) for f in files])
    fresh.set_method(riskplan._core.ppddl.SolveMethod.explicit)
    reports, lines = [], []
    fmt = riskplan.planning._build_progress(lines.append)
    fresh.set_build_progress(lambda b: (reports.append((b.states_built, b.states_discovered, b.transitions)), fmt(b)),
                             1e-12)
    got = fresh.solve(1.0)
    assert got.expected_cost == expected.expected_cost
    n = fresh.explicit_mdp().num_states
    assert [b for b, _, _ in reports] == list(range(0, n, 64))
    assert all(r >= b for b, r, _ in reports) and [t for _, _, t in reports] == sorted(t for _, _, t in reports)
    assert lines[-1].startswith(f"explicit model: {reports[-1][0]} states built ({reports[-1][1]} reached), ")
    g = riskplan._core.ppddl.GroundOptions()
    stages = []
    g.progress = lambda r: stages.append((r.stage, r.ground_actions))
    g.progress_interval_s = 1e-12
    o = riskplan._core.ppddl.PlannerOptions()
    o.ground = g
    riskplan._core.ppddl.Planner.from_files([str(f) for f in files], o)
    assert stages and stages[0][0] == "instantiating the actions"
    assert [a for _, a in stages] == sorted(a for _, a in stages)


def test_grounding_memory_limit(data_dir):
    d = data_dir / "ippc" / "ippc2008-rectangle-tireworld"
    files = [str(d / "domain.pddl"), str(d / "p13-x30-y30-h8-v8-u100-s13.pddl")]  # ~160 MB estimated
    o = riskplan._core.ppddl.PlannerOptions()
    g = riskplan._core.ppddl.GroundOptions()
    assert g.memory_limit_bytes == 0
    g.memory_limit_bytes = 4 << 20
    o.ground = g
    with pytest.raises(riskplan.GroundingBudgetExceeded, match="memory limit of 4194304 bytes"):
        riskplan._core.ppddl.Planner.from_files(files, o)
    g.memory_limit_bytes = 1000
    o.ground = g
    with pytest.raises(ValueError, match="memory_limit_bytes"):
        riskplan._core.ppddl.Planner.from_files(files, o)


def test_an_exception_in_the_progress_callback_stops_the_search(data_dir):
    class Stop(Exception):
        pass

    def stop(_):
        raise Stop("enough")

    p = _seed_problem(data_dir, "40states")
    riskplan.solve(p, 1.0, method="search")
    so = riskplan._core.mdp.SearchOptions()
    so.progress = stop
    so.progress_interval_s = 1e-12
    p.planner.set_search_options(so)
    with pytest.raises(Stop, match="enough"):
        p.planner.solve(1.0)
