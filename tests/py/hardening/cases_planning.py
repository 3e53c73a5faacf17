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
]
