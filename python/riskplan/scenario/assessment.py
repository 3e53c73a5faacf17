"""The ``assessment`` section: how the candidate plans' simulated runs are compared and one is
chosen (``riskplan.selection``, docs/selection.md)."""

from __future__ import annotations

from typing import Literal, Optional

from pydantic import Field, model_validator

from riskplan.scenario.base import Bool, Integer, Number, Section, seed_field
from riskplan.scenario.errors import FieldProblem
from riskplan.scenario.simulation import MAX_RUNS

#: The per-run quantities a selection can rank by: costs, smaller is better (``riskplan.simulate.RUN_ARRAYS``).
QUANTITIES = ("exec_time_s", "energy_j", "distance_m", "rms_tracking_error_m", "max_tracking_error_m")


class AssessmentConfig(Section):
    """Metrics and selection: the strategy that picks a plan from its simulated runs, its levels
    and bounds, and the adaptive allocation of further runs to the two contenders."""

    strategy: Literal["lexicographic", "mean_variance", "constrained"] = Field(
        "lexicographic",
        description="how a plan is chosen: 'lexicographic' (failure probability, then CVaR, then mean; a later key "
                    "only where the earlier ones are statistically indistinguishable), 'mean_variance' (least "
                    "mean + k std), 'constrained' (least mean with failure probability and CVaR within bounds); "
                    "riskplan run --strategy overrides it")
    quantity: Literal[QUANTITIES] = Field(  # type: ignore[valid-type]
        "exec_time_s", description="the per-run cost the CVaR, mean and std are of (smaller is better)")
    alpha: Number = Field(
        0.9, gt=0.0, lt=1.0,
        description="level of the value at risk and CVaR (the mean of the worst 1 - alpha of the runs); 0.9 keeps "
                    "10 runs in the tail of 100")
    confidence: Number = Field(0.95, gt=0.0, lt=1.0,
                               description="confidence of every interval and test (a test separates at p < "
                                           "1 - confidence)")
    k: Number = Field(1.0, ge=0.0, description="mean_variance: the score is mean + k std")
    max_failure_probability: Optional[Number] = Field(
        0.05, ge=0.0, le=1.0,
        description="constrained: bound on the failure probability, met when the upper end of its Wilson interval "
                    "is within it (null: no bound)")
    max_cvar_s: Optional[Number] = Field(
        None, gt=0.0,
        description="constrained: bound on the CVaR, in the unit of quantity (s for exec_time_s), met when the upper "
                    "end of its bootstrap interval is within it (null: no bound)")
    adaptive: Bool = Field(False, description="give further runs to the chosen plan and the runner-up until they are "
                                              "separated or budget_runs is spent")
    budget_runs: Integer = Field(200, ge=1, le=MAX_RUNS,
                                 description="adaptive: the most runs added, over all plans")
    batch_runs: Integer = Field(20, ge=1, le=MAX_RUNS, description="adaptive: runs added to each contender per round")
    bin_width_s: Optional[Number] = Field(
        None, gt=0.0, description="bin width of the entropy, in the unit of quantity (null: the Freedman-Diaconis "
                                  "rule, docs/metrics.md)")
    seed: Integer = seed_field("seed of the bootstrap resamples of the intervals and tests")

    @model_validator(mode="after")
    def _batch(self) -> "AssessmentConfig":
        if self.adaptive and 2 * self.batch_runs > self.budget_runs:
            raise FieldProblem(("batch_runs",), self.batch_runs,
                               f"at most half of budget_runs ({self.budget_runs}): each round gives batch_runs to "
                               f"each of the two contenders")
        return self
