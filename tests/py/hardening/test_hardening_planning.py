"""The planning commands on the bad inputs of issue 18's probe (tests/py/hardening/
cases_planning.py): each case's files are written here, its command is run, and its exit code and
message are the ones the case declares."""

import json
import os
import shlex
import signal
import subprocess
import sys
import time

import pytest

from cases_planning import CASES

BLOW_DOMAIN = """(define (domain blow) (:requirements :typing)
 (:types o) (:predicates (p ?a ?b ?c ?d ?e ?f ?g ?h - o) (done))
 (:action big :parameters (?a ?b ?c ?d ?e ?f ?g ?h - o)
  :precondition (not (done)) :effect (p ?a ?b ?c ?d ?e ?f ?g ?h)))
"""


def _objects(n):
    return " ".join(f"o{i}" for i in range(n))


def _pairs():
    links = " ".join(f"(link o{i} o{j})" for i in range(10) for j in range(10) if i != j)
    return {"pairs-domain.pddl": """(define (domain pairs) (:requirements :typing) (:types o)
 (:predicates (link ?a ?b - o) (seen ?a ?b ?c - o) (done))
 (:action go :parameters (?a ?b ?c - o) :precondition (link ?a ?b) :effect (seen ?a ?b ?c)))
""", "pairs-problem.pddl": f"(define (problem pp) (:domain pairs) (:objects {_objects(10)} - o) (:init {links}) "
                          "(:goal (done)))\n"}


#: Per case id: the files its command reads (name -> text or bytes).
FILES = {
    "ground-eight-parameters-over-thirty-objects": lambda: {
        "blow-domain.pddl": BLOW_DOMAIN,
        "blow-problem.pddl": f"(define (problem bp) (:domain blow) (:objects {_objects(30)} - o) (:init) "
                             "(:goal (done)))\n"},
    "ground-action-limit-while-enumerating": _pairs,
    "ppddl-nesting-100000-deep": lambda: {
        "deep-domain.pddl": "(define (domain dd) (:predicates (g)) (:action s :parameters () :precondition "
                            + "(and " * 100_000 + "(g)" + ")" * 100_000 + " :effect (g)))\n",
        "deep-problem.pddl": "(define (problem dp) (:domain dd) (:init) (:goal (g)))\n"},
}

TINY_DOMAIN = "(define (domain t) (:predicates (g)) (:action s :parameters () :effect (g)))\n"
TINY_PROBLEM = "(define (problem tp) (:domain t) (:init) (:goal (g)))\n"
FILES.update({
    "ppddl-dev-zero": lambda: {"tiny-problem.pddl": TINY_PROBLEM},
    "ppddl-file-over-size-limit": lambda: {"tiny-domain.pddl": TINY_DOMAIN, "tiny-problem.pddl": TINY_PROBLEM},
    "ppddl-name-not-utf8": lambda: {
        "latin-domain.pddl": b"(define (domain nu) (:predicates (g) (a\xff\xfe)) (:action s :parameters () "
                             b":precondition (a\xff\xfe) :effect (g)))\n",
        "latin-problem.pddl": b"(define (problem nup) (:domain nu) (:init (a\xff\xfe)) (:goal (g)))\n"},
    "ppddl-file-name-not-utf8": lambda: {"\xff.pddl": TINY_DOMAIN, "tiny-problem.pddl": TINY_PROBLEM},
    "ppddl-5mb-name": lambda: {"long-domain.pddl": "(define (domain " + "x" * 5_000_000 + ") (:predicates (g)))\n",
                               "tiny-problem.pddl": TINY_PROBLEM},
})

ZERO_DOMAIN = """(define (domain z) (:requirements :action-costs)
 (:predicates (a) (b) (g)) (:functions (total-cost))
 (:action s1 :parameters () :precondition (a) :effect (and (b) (not (a)) (increase (total-cost) 0)))
 (:action s2 :parameters () :precondition (b) :effect (and (g) (increase (total-cost) 0))))
"""
UNREACHABLE = {"unreachable-domain.pddl": "(define (domain u) (:predicates (a) (g)) (:action s :parameters () "
                                          ":precondition (a) :effect (not (a))))\n",
               "unreachable-problem.pddl": "(define (problem up) (:domain u) (:init (a)) (:goal (g)))\n"}
FILES.update({
    "costs-all-zero": lambda: {"zero-domain.pddl": ZERO_DOMAIN, "zero-problem.pddl":
                               "(define (problem zp) (:domain z) (:init (a)) (:goal (g)) (:metric minimize (total-cost)))"},
    "goal-unreachable-solve": lambda: UNREACHABLE,
    "goal-unreachable-sweep": lambda: UNREACHABLE,
    "goal-unreachable-maxprob": lambda: UNREACHABLE,
    "types-circular": lambda: {
        "circular-domain.pddl": "(define (domain c) (:requirements :typing) (:types a - b b - a) (:predicates (g) "
                                "(at ?x - a)) (:action s :parameters (?x - a) :precondition (at ?x) :effect (g)))\n",
        "circular-problem.pddl": "(define (problem cp) (:domain c) (:objects x - a) (:init (at x)) (:goal (g)))\n"},
    "epsilon-out-of-range": lambda: {"tiny-domain.pddl": TINY_DOMAIN, "tiny-problem.pddl": TINY_PROBLEM},
})


def _chain(n, name):
    """n objects in a chain of static (link) facts: a `go` action over two of them checks n^2
    bindings against those facts (500,000 objects: reading and checking alone take several
    seconds)."""
    objects = " ".join(f"o{i}" for i in range(n))
    links = "\n".join(f"  (link o{i} o{i + 1})" for i in range(n - 1))
    return {f"{name}-domain.pddl": """(define (domain %s) (:requirements :typing) (:types o)
 (:predicates (at ?x - o) (link ?x ?y - o) (g))
 (:action go :parameters (?x ?y - o) :precondition (and (at ?x) (link ?x ?y)) :effect (and (not (at ?x)) (at ?y)))
 (:action fin :parameters () :precondition (at o%d) :effect (g)))
""" % (name, n - 1), f"{name}-problem.pddl": f"(define (problem {name}p) (:domain {name}) (:objects {objects} - o)\n"
                                              f" (:init (at o0)\n{links})\n (:goal (g)))\n"}


FILES["time-limit-covers-reading"] = lambda: _chain(500_000, "big")
FILES["ground-time-limit"] = lambda: _chain(50_000, "chain")
TIMED = ("time-limit-covers-reading", "ground-time-limit")  # a limit of 1 s: well within 4 s, Python's start included


def _reset(k=13):
    """k atoms set one at a time, each action failing with a probability that resets all of them
    (distinct per action, so that no symmetry folds the 2^k states): every gamma below about
    0.96 is infeasible and bisected for the smallest feasible one, which makes the 100-gamma
    sweep's explicit value iteration take over 10 s (k = 12: 11 s, 14: 58 s)."""
    resets = " ".join(f"(not (b{i}))" for i in range(k))
    acts = "\n".join(f" (:action set{i} :parameters () :precondition (not (b{i})) :effect (probabilistic "
                     f"{0.85 + 0.005 * i:.3f} (b{i}) {0.15 - 0.005 * i:.3f} (and {resets})))" for i in range(k))
    atoms = " ".join(f"(b{i})" for i in range(k))
    return {"reset-domain.pddl": "(define (domain reset) (:requirements :negative-preconditions :probabilistic-effects)"
                                 f"\n (:predicates {atoms})\n{acts})\n",
            "reset-problem.pddl": f"(define (problem resetp) (:domain reset) (:init) (:goal (and {atoms})))\n"}


SIGNAL_CASES = [c for c in CASES if c["how"].startswith("kill ")]
for _c in SIGNAL_CASES:
    FILES[_c["id"]] = _reset


def _raw(text):
    """A name or argument of a case with its characters below U+0100 as the bytes of that value
    (so that 'ÿ' in a case stands for the byte 0xFF)."""
    return os.fsdecode(text.encode("latin-1"))


CLI_CASES = [c for c in CASES if c["exit"] is not None and c not in SIGNAL_CASES]


def run_case(case, folder):
    """Writes the case's files into ``folder`` and runs its command there."""
    files = FILES[case["id"]]()
    for name, text in files.items():
        (folder / _raw(name)).write_bytes(text if isinstance(text, bytes) else text.encode())
    argv = [_raw(a) for a in shlex.split(case["how"])]
    assert argv[0] == "riskplan"
    t0 = time.monotonic()
    p = subprocess.run([sys.executable, "-m", "riskplan", *argv[1:]], cwd=folder, capture_output=True, timeout=120)
    p.seconds = time.monotonic() - t0  # of the command, Python's start included
    return p


def test_every_case_is_well_formed():
    ids = [c["id"] for c in CASES]
    assert len(set(ids)) == len(ids)
    for c in CASES:
        assert set(c) == {"id", "input", "how", "exit", "message", "test"}, c["id"]
        assert c["exit"] is None or c["id"] in FILES, c["id"]


@pytest.mark.parametrize("case", CLI_CASES, ids=[c["id"] for c in CLI_CASES])
def test_case(case, tmp_path):
    p = run_case(case, tmp_path)
    if case["id"] in TIMED:  # the limit and Python's start, well within 4 x the limit
        assert p.seconds < 4.0, p.seconds
    err = p.stderr.decode("utf-8", errors="replace")
    assert p.returncode == case["exit"], err
    assert case["message"] in err, err
    assert "Traceback" not in err
    if case["exit"] == 0:
        return
    lines = [line for line in err.splitlines() if "warning:" not in line]
    assert len(lines) == 1, err  # one line, never the echoed input at length
    assert len(lines[0]) < 1000, lines[0][:300]


def test_zero_costs_are_zero(tmp_path):
    # the analytic value: two steps of cost 0 (unit costs gave 2)
    case = next(c for c in CASES if c["id"] == "costs-all-zero")
    d = json.loads(run_case(case, tmp_path).stdout)
    assert d["expected_cost"] == 0 and d["goal_probability"] == 1 and len(d["plan"]) == 2


def test_unreachable_goal_json_says_infeasible(tmp_path):
    case = next(c for c in CASES if c["id"] == "goal-unreachable-solve")
    case = dict(case, how=case["how"] + " --json")
    p = run_case(case, tmp_path)
    d = json.loads(p.stdout)
    assert p.returncode == 3 and d["feasible"] is False and d["goal_probability"] == 0
    assert "probability 0" in d["message"] and "--dead-end-penalty" in d["message"]


def test_epsilon_out_of_range_is_refused_by_the_library_too(tmp_path):
    import riskplan

    (tmp_path / "d.pddl").write_text(TINY_DOMAIN)
    (tmp_path / "p.pddl").write_text(TINY_PROBLEM)
    problem = riskplan.load([tmp_path / "d.pddl", tmp_path / "p.pddl"])
    for bad in (1e10, 1.5, 0.0, float("nan"), float("inf")):
        with pytest.raises(ValueError, match=r"epsilon must be a number in \(0, 1\]"):
            riskplan.solve(problem, 1.0, epsilon=bad)
    assert riskplan.solve(problem, 1.0, epsilon=1.0).certified


def _default_signals():
    """preexec_fn: SIGINT and SIGTERM at their defaults, as for a shell's foreground job (a test
    runner started with & ignores SIGINT, and the child would inherit that)."""
    signal.signal(signal.SIGINT, signal.SIG_DFL)
    signal.signal(signal.SIGTERM, signal.SIG_DFL)


@pytest.mark.parametrize("case", SIGNAL_CASES, ids=[c["id"] for c in SIGNAL_CASES])
def test_signal_stops_the_sweep(case, tmp_path):
    """The signal reaches a sweep in the middle of its solves (before, an explicit sweep noticed it
    only when every gamma was solved): the exit code and line of the case, within 5 s of the
    signal, and no candidates file."""
    for name, text in FILES[case["id"]]().items():
        (tmp_path / name).write_text(text)
    command = case["how"].split("(", 1)[1].rstrip(")")
    argv = shlex.split(command)
    assert argv[0] == "riskplan"
    sig = signal.SIGTERM if case["id"].startswith("sigterm") else signal.SIGINT
    p = subprocess.Popen([sys.executable, "-m", "riskplan", *argv[1:]], cwd=tmp_path, stdout=subprocess.DEVNULL,
                         stderr=subprocess.PIPE, preexec_fn=_default_signals, bufsize=0)  # unbuffered: see communicate
    try:
        # The note on the default gammas comes once the signal handlers are in place, just before
        # reading; then the model is small enough to read, ground and build within a second.
        first = p.stderr.readline().decode()
        assert "note: neither --gammas nor --samples given" in first, first
        time.sleep(1.5)
        assert p.poll() is None, "the sweep ended before the signal: the model is too small for this test"
        p.send_signal(sig)
        t0 = time.monotonic()
        err = first + p.communicate(timeout=60)[1].decode()
        seconds = time.monotonic() - t0
    finally:
        if p.poll() is None:
            p.kill()
            p.wait(30)
    assert p.returncode == case["exit"], err
    assert case["message"] in err, err
    assert "Traceback" not in err, err
    assert seconds < 5.0, seconds
    assert not (tmp_path / "c.json").exists()
