"""Bad inputs and faults of the planning commands (solve, sweep, ground) and what each gives: one
row per case of the docs' hardening table. A plain module: tests/py/hardening/
test_hardening_planning.py runs every case with an exit code through the command line (its input
files are made by that test, named as in ``how``) and asserts ``exit`` and ``message``."""

_T = "tests/py/hardening/test_hardening_planning.py::test_case"

CASES = [
    dict(id="ground-eight-parameters-over-thirty-objects",
         input="a 400-byte domain: one action with eight parameters over thirty objects (30^8 ground actions)",
         how="riskplan solve blow-domain.pddl blow-problem.pddl", exit=5,
         message="action 'big' has 656100000000 bindings",
         test=f"{_T}[ground-eight-parameters-over-thirty-objects]"),
    dict(id="ground-action-limit-while-enumerating",
         input="a problem with more ground actions than `--max-ground-actions` (a static precondition prunes, so "
               "the count is kept while enumerating)",
         how="riskplan ground pairs-domain.pddl pairs-problem.pddl --max-ground-actions 899", exit=5,
         message="brought the ground actions to 900, over the limit of 899",
         test=f"{_T}[ground-action-limit-while-enumerating]"),
    dict(id="ppddl-nesting-100000-deep",
         input="a precondition `(and (and ... ))` nested 100,000 deep",
         how="riskplan solve deep-domain.pddl deep-problem.pddl", exit=4,
         message="deep-domain.pddl:1:", test=f"{_T}[ppddl-nesting-100000-deep]"),
    dict(id="ppddl-dev-zero", input="`/dev/zero` as the domain file", how="riskplan solve /dev/zero tiny-problem.pddl",
         exit=4, message="cannot read file '/dev/zero': a character device, not a PPDDL file",
         test=f"{_T}[ppddl-dev-zero]"),
    dict(id="ppddl-file-over-size-limit", input="a PPDDL file larger than `--max-file-bytes` (default 256 MiB)",
         how="riskplan solve tiny-domain.pddl tiny-problem.pddl --max-file-bytes 50", exit=4,
         message="bytes, over the limit of 50 bytes of a PPDDL file (--max-file-bytes, 0: none)",
         test=f"{_T}[ppddl-file-over-size-limit]"),
    dict(id="ppddl-name-not-utf8", input="bytes that are not UTF-8 (0xFF 0xFE) in a predicate name",
         how="riskplan solve latin-domain.pddl latin-problem.pddl", exit=4,
         message="latin-domain.pddl:1:40: error: byte 0xFF in 'a??' is not valid UTF-8",
         test=f"{_T}[ppddl-name-not-utf8]"),
    dict(id="ppddl-file-name-not-utf8", input="a PPDDL file whose name holds byte 0xFF (shown here as ÿ)",
         how="riskplan solve ÿ.pddl tiny-problem.pddl", exit=4, message="the file name is not valid UTF-8",
         test=f"{_T}[ppddl-file-name-not-utf8]"),
    dict(id="ppddl-5mb-name", input="a domain name of 5 MB (the probe tried 50 MB)",
         how="riskplan solve long-domain.pddl tiny-problem.pddl", exit=4,
         message="x... (5000000 bytes)'", test=f"{_T}[ppddl-5mb-name]"),
    dict(id="costs-all-zero", input="every action's cost written as `(increase (total-cost) 0)`",
         how="riskplan solve --json zero-domain.pddl zero-problem.pddl", exit=0, message="",
         test=f"{_T}[costs-all-zero] (expected_cost 0, not 2)"),
    dict(id="goal-unreachable-solve", input="a goal no action can reach", how="riskplan solve unreachable-domain.pddl "
         "unreachable-problem.pddl", exit=3, message="reaches the goal with probability 0",
         test=f"{_T}[goal-unreachable-solve]"),
    dict(id="goal-unreachable-sweep", input="a goal no action can reach, swept",
         how="riskplan sweep unreachable-domain.pddl unreachable-problem.pddl --gammas 0.5 1", exit=3,
         message="candidate P1 (gamma 0.5-1): the optimal policy reaches the goal with probability 0",
         test=f"{_T}[goal-unreachable-sweep]"),
    dict(id="goal-unreachable-maxprob", input="a goal no action can reach, with `--dead-ends maxprob`",
         how="riskplan solve unreachable-domain.pddl unreachable-problem.pddl --dead-ends maxprob", exit=3,
         message="the goal cannot be reached from the initial state (its maximal probability is 0)",
         test=f"{_T}[goal-unreachable-maxprob]"),
    dict(id="types-circular", input="circular types `(:types a - b b - a)`",
         how="riskplan solve circular-domain.pddl circular-problem.pddl", exit=4,
         message="circular-domain.pddl:1:52: error: circular types: a - b - a", test=f"{_T}[types-circular]"),
    dict(id="epsilon-out-of-range", input="`--epsilon 1e10` (a bracket of any width would be certified)",
         how="riskplan solve tiny-domain.pddl tiny-problem.pddl --epsilon 1e10", exit=2,
         message="argument --epsilon: expected a number in (0, 1], got 1e10", test=f"{_T}[epsilon-out-of-range]"),
    dict(id="time-limit-covers-reading", input="`--time-limit-s 1` on a 15 MB problem (500,000 objects and facts; "
         "the probe: 22-33 s for a limit of 5 s on 50 MB)",
         how="riskplan solve big-domain.pddl big-problem.pddl --time-limit-s 1", exit=5,
         message="stopped at its time limit of 1 s", test=f"{_T}[time-limit-covers-reading] (and under 4 s)"),
    dict(id="ground-time-limit", input="`riskplan ground` of a chain-shaped problem (50,000 objects in a chain of static "
         "`(link ?x ?y)` facts: 2.5e9 bindings to check; without a limit still grounding after 30 s) with "
         "`--time-limit-s 1`", how="riskplan ground chain-domain.pddl chain-problem.pddl --time-limit-s 1", exit=5,
         message="stopped at its time limit of 1 s while instantiating the actions after instantiating",
         test=f"{_T}[ground-time-limit] (and under 4 s)"),
] + [
    dict(id=f"{sig}-sweep-{method}", input=f"{sig.upper()} to `riskplan sweep --method {method}` while it solves (a "
         f"generated model whose sweep takes over 10 s{', signalled in its value iteration' if method == 'explicit' else ''})",
         how=f"kill -{sig[3:].upper()} PID (riskplan sweep reset-domain.pddl reset-problem.pddl --method {method} "
             "--out c.json)", exit=code, message=f"riskplan: {words}",
         test=f"tests/py/hardening/test_hardening_planning.py::test_signal_stops_the_sweep[{sig}-sweep-{method}] "
              "(within 5 s of the signal, no candidates file)")
    for sig, code, words, method in (("sigterm", 143, "terminated", "explicit"), ("sigint", 130, "interrupted", "explicit"),
                                     ("sigterm", 143, "terminated", "search"))
]
