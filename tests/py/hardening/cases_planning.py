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
]
