"""The whole pipeline (``riskplan run``): map -> model -> gamma sweep -> refinement (candidates and
hand-written routes) -> Monte Carlo simulation -> metrics -> selection -> report, each stage reading
the previous stage's artifact; the experiment store (:mod:`riskplan.pipeline.store`) and the
executors that run batches of simulations (:mod:`riskplan.pipeline.executors`). See docs/pipeline.md.
"""


class NoPlanError(RuntimeError):
    """No candidate and no route could be refined into a trajectory: nothing to simulate. The
    message gives the plans' reasons (from refine.json and routes.json)."""
