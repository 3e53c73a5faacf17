"""The planning commands on the bad inputs of issue 18's probe (tests/py/hardening/
cases_planning.py): each case's files are written here, its command is run, and its exit code and
message are the ones the case declares."""

import os
import shlex
import subprocess
import sys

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


def _raw(text):
    """A name or argument of a case with its characters below U+0100 as the bytes of that value
    (so that 'ÿ' in a case stands for the byte 0xFF)."""
    return os.fsdecode(text.encode("latin-1"))


CLI_CASES = [c for c in CASES if c["exit"] is not None]


def run_case(case, folder):
    """Writes the case's files into ``folder`` and runs its command there."""
    for name, text in FILES[case["id"]]().items():
        (folder / _raw(name)).write_bytes(text if isinstance(text, bytes) else text.encode())
    argv = [_raw(a) for a in shlex.split(case["how"])]
    assert argv[0] == "riskplan"
    return subprocess.run([sys.executable, "-m", "riskplan", *argv[1:]], cwd=folder, capture_output=True, timeout=120)


def test_every_case_is_well_formed():
    ids = [c["id"] for c in CASES]
    assert len(set(ids)) == len(ids)
    for c in CASES:
        assert set(c) == {"id", "input", "how", "exit", "message", "test"}, c["id"]
        assert c["exit"] is None or c["id"] in FILES, c["id"]


@pytest.mark.parametrize("case", CLI_CASES, ids=[c["id"] for c in CLI_CASES])
def test_case(case, tmp_path):
    p = run_case(case, tmp_path)
    err = p.stderr.decode("utf-8", errors="replace")
    assert p.returncode == case["exit"], err
    assert case["message"] in err, err
    assert "Traceback" not in err
    lines = [line for line in err.splitlines() if "warning:" not in line]
    assert len(lines) == 1, err  # one line, never the echoed input at length
    assert len(lines[0]) < 1000, lines[0][:300]
