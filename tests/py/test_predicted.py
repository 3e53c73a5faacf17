"""The MDP-predicted cost distribution of each candidate (planning.sweep, candidates.json).

The model, by hand: from ``a`` the vehicle either takes the safe way (cost 20, straight to the
goal) or goes to ``b`` (cost 1) and tries (cost 2): w.p. 0.6 it is done, w.p. 0.3 it is back at
``a``, w.p. 0.1 it breaks down (a dead end: no action applies). The trying policy's attempts N
are geometric: it reaches the goal at cost 3n w.p. 0.6 * 0.3^(n-1) and breaks down having spent
3n w.p. 0.1 * 0.3^(n-1); so the failure probability is 0.1 / 0.7 = 1/7, and with the dead-end
penalty D its expected cost is 3 / 0.7 + D / 7 (the safe way: 20 for sure).
"""

import json
import math

import numpy as np
import pytest

import riskplan
from riskplan import artifacts, planning

DOMAIN = """(define (domain tryhard)
  (:requirements :probabilistic-effects :negative-preconditions :fluents)
  (:predicates (at-a) (at-b) (broken) (done))
  (:functions (total-cost))
  (:action safe :precondition (at-a) :effect (and (not (at-a)) (done) (increase (total-cost) 20)))
  (:action go :precondition (at-a) :effect (and (not (at-a)) (at-b) (increase (total-cost) 1)))
  (:action try :precondition (at-b)
    :effect (and (increase (total-cost) 2)
                 (probabilistic 0.6 (and (not (at-b)) (done))
                                0.3 (and (not (at-b)) (at-a))
                                0.1 (and (not (at-b)) (broken))))))
"""
PROBLEM = """(define (problem tryhard-1) (:domain tryhard) (:init (at-a)) (:goal (done))
  (:metric minimize (total-cost)))
"""
D = 10.0  # small enough that trying is the risk-neutral choice: 3/0.7 + 10/7 = 5.71 < 20


@pytest.fixture()
def files(tmp_path):
    d, p = tmp_path / "domain.pddl", tmp_path / "problem.pddl"
    d.write_text(DOMAIN)
    p.write_text(PROBLEM)
    return [str(d), str(p)]


def _sweep(files, **kw):
    return planning.sweep(planning.load(files), [0.05, 0.5, 1.0], dead_end_penalty=D, **kw)


def _moments(pr: planning.PredictedCost, penalty: float):
    v, p = np.array(pr.values), np.array(pr.probabilities)
    fv, fp = np.array(pr.failure_values) + penalty, np.array(pr.failure_probabilities)
    mean = (v * p).sum() + (fv * fp).sum()
    return mean, (v * v * p).sum() + (fv * fv * fp).sum() - mean * mean


def test_the_trying_plan_has_the_analytic_distribution(files):
    r = _sweep(files)
    assert [c.plan[:1] for c in r.candidates] == [("(go)",), ("(safe)",)]
    tries, safe = r.candidates
    pr = tries.predicted
    n = np.arange(1, len(pr.values) + 1)
    # After n attempts 0.3^n is unabsorbed; the pass stops at the first n with 0.3^n <= 1e-9: 18.
    assert len(pr.values) == 18 and pr.tail_mass == pytest.approx(0.3 ** 18, rel=1e-9)
    np.testing.assert_allclose(pr.values, 3.0 * n, rtol=0, atol=1e-12)
    np.testing.assert_allclose(pr.probabilities, 0.6 * 0.3 ** (n - 1), rtol=1e-12, atol=0)
    np.testing.assert_allclose(pr.failure_values, 3.0 * n, rtol=0, atol=1e-12)
    np.testing.assert_allclose(pr.failure_probabilities, 0.1 * 0.3 ** (n - 1), rtol=1e-12, atol=0)
    assert pr.failure_probability == pytest.approx(1 / 7, abs=1e-9)
    assert sum(pr.probabilities) + pr.failure_probability + pr.tail_mass == pytest.approx(1.0, abs=1e-14)
    assert pr.failure_probability == pytest.approx(1.0 - tries.goal_probability, abs=1e-9)
    assert safe.predicted == planning.PredictedCost((20.0,), (1.0,), 0.0, (), (), 0.0)


def test_mean_and_variance_are_the_candidates_exact_figures(files):
    # The forward pass against the exact policy evaluation (linear solves), and the closed form.
    tries = _sweep(files).candidates[0]
    assert tries.expected_cost == pytest.approx(3 / 0.7 + D / 7, rel=1e-12)
    mean, var = _moments(tries.predicted, D)
    assert mean == pytest.approx(tries.expected_cost, rel=1e-8)
    assert var == pytest.approx(tries.cost_variance, rel=1e-6)


def test_maxprob_mode_adds_no_penalty(files):
    r = planning.sweep(planning.load(files), [1.0], dead_ends="maxprob")
    c = r.candidates[0]
    assert c.plan == ("(safe)",)  # MaxProb: the sure way first
    assert c.predicted.values == (20.0,) and c.predicted.failure_probability == 0.0


def test_when_the_distribution_is_computed(files):
    explicit = _sweep(files, method="explicit")
    assert all(c.predicted is not None for c in explicit.candidates)
    assert all(c.predicted is None for c in _sweep(files, predicted="never").candidates)
    searched = _sweep(files, method="search")
    assert [c.predicted for c in searched.candidates] == [None] * len(searched.candidates)
    always = _sweep(files, method="search", predicted="always")
    assert [c.predicted for c in always.candidates] == [c.predicted for c in explicit.candidates]
    with pytest.raises(ValueError, match="predicted must be one of always, explicit, never"):
        _sweep(files, predicted="sometimes")


def test_tank_field_candidates_match_their_moments(tank_field):
    r = planning.sweep(planning.load(tank_field), samples=30, seed=3)
    assert len(r.candidates) >= 2
    for c in r.candidates:
        assert c.predicted is not None and c.predicted.failure_probability == 0.0
        mean, var = _moments(c.predicted, 0.0)
        assert mean == pytest.approx(c.expected_cost, rel=1e-8), c.id
        assert var == pytest.approx(c.cost_variance, rel=1e-6), c.id


def test_candidates_json_carries_it_and_reads_version_1(files, tmp_path):
    p = planning.load(files)
    r = planning.sweep(p, [0.05, 1.0], dead_end_penalty=D)
    path = tmp_path / "candidates.json"
    artifacts.write(path, artifacts.candidates_file(p, r, tmp_path))
    data = json.loads(path.read_text())
    assert data["version"] == 2
    pred = data["candidates"][0]["predicted"]
    assert set(pred) == {"values", "probabilities", "failure_probability", "failure_values", "failure_probabilities",
                         "tail_mass"}
    doc = artifacts.read(path, artifacts.CandidatesFile)
    assert tuple(doc.candidates[0].predicted.values) == r.candidates[0].predicted.values
    old = {**data, "version": 1, "candidates": [{k: v for k, v in c.items() if k != "predicted"}
                                                for c in data["candidates"]]}
    path.write_text(json.dumps(old))
    assert [c.predicted for c in artifacts.read(path, artifacts.CandidatesFile).candidates] == [None, None]


@pytest.mark.parametrize("edit, expected", [
    (lambda p: {**p, "probabilities": p["probabilities"][:-1]},
     "candidates[0].predicted.probabilities: expected 18 probabilities (one per entry of values), got 17"),
    (lambda p: {**p, "tail_mass": 0.01}, "candidates[0].predicted.tail_mass: expected probabilities, "
                                         "failure_probability and tail_mass to sum to 1"),
    (lambda p: {**p, "values": p["values"][::-1]}, "candidates[0].predicted.values: expected distinct values in "
                                                   "ascending order"),
    (lambda p: {**p, "failure_probability": 0.5}, "candidates[0].predicted.failure_probability: expected the sum "
                                                  "of failure_probabilities"),
])
def test_a_bad_predicted_object_is_named(files, tmp_path, edit, expected):
    p = planning.load(files)
    r = planning.sweep(p, [1.0], dead_end_penalty=D)
    path = tmp_path / "candidates.json"
    artifacts.write(path, artifacts.candidates_file(p, r, tmp_path))
    data = json.loads(path.read_text())
    assert len(data["candidates"][0]["predicted"]["values"]) == 18
    data["candidates"][0]["predicted"] = edit(data["candidates"][0]["predicted"])
    path.write_text(json.dumps(data))
    with pytest.raises(ValueError) as e:
        artifacts.read(path, artifacts.CandidatesFile)
    assert f"{path}: {expected}" in str(e.value)


def test_predicted_cost_of_a_solved_chain(files):
    # The same function on the chain of one solve (PlanResult.chain): the candidate's distribution.
    p = planning.load(files)
    planning.solve(p, 1.0, dead_end_penalty=D, method="explicit")
    chain = p.planner.solve(1.0).chain
    pr = planning.predicted_cost(chain, "penalty", D)
    assert pr == _sweep(files).candidates[0].predicted
    assert math.isclose(pr.failure_probability, 1 / 7, abs_tol=1e-9)
