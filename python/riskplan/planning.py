"""Planning front end: load PPDDL, solve one risk parameter, sweep many into candidate plans."""

from __future__ import annotations

import math
import os
import re
from dataclasses import asdict, dataclass, field
from typing import Callable, Iterable, Optional, Sequence, Union

from riskplan import _core
from riskplan import _frames

#: The solver's default dead-end penalty D (one source of truth: the C++ default).
DEFAULT_DEAD_END_PENALTY: float = _core.mdp.SolveOptions().dead_end_penalty

_DEAD_ENDS = {"penalty": _core.mdp.DeadEndMode.penalty, "maxprob": _core.mdp.DeadEndMode.maxprob}
_METHODS = {"auto": _core.ppddl.SolveMethod.auto, "explicit": _core.ppddl.SolveMethod.explicit, "search": _core.ppddl.SolveMethod.search}
_COSTS = {"file": _core.ppddl.CostModel.from_file, "unit": _core.ppddl.CostModel.unit}
_HEURISTICS = {
    "zero": _core.ppddl.HeuristicKind.zero,
    "hmax": _core.ppddl.HeuristicKind.hmax,
    "lmcut": _core.ppddl.HeuristicKind.lmcut,
    "hadd": _core.ppddl.HeuristicKind.hadd,
    "ff": _core.ppddl.HeuristicKind.ff,
}


def _choice(name: str, value: str, table: dict):
    try:
        return table[value]
    except KeyError:
        raise ValueError(f"{name} must be one of {', '.join(sorted(table))}, got {value!r}") from None


def _timings(t) -> dict:
    return {"parse_s": t.parse_s, "ground_s": t.ground_s, "solve_s": t.solve_s}


@dataclass(frozen=True)
class Estimate:
    """Monte Carlo figures of the policy a stopped search returned: estimated, not certified.

    ``runs`` seeded runs (``seed``; the same seed gives the same numbers) of at most ``horizon``
    steps from the initial state; outside the search's envelope the policy acts greedily on a
    one-step lookahead on the heuristic. Intervals are ``(low, high)`` at ``confidence``: Wilson
    for ``goal_probability``, Student's t (``runs - 1`` degrees of freedom) for ``expected_cost``,
    and for gamma < 1 the t interval of the mean of gamma^-C mapped to the certainty equivalent. Runs truncated at the horizon count
    as not reaching the goal and as entering a dead end there (cost so far + D).
    """

    runs: int
    requested: int
    horizon: int
    seed: int
    confidence: float
    goal_probability: float
    goal_probability_ci: tuple
    expected_cost: float
    expected_cost_ci: tuple
    cost_std: float
    certainty_equivalent: float
    certainty_equivalent_ci: tuple
    goal_runs: int
    dead_end_runs: int
    truncated_runs: int
    runs_leaving_envelope: int
    online_expansions: int
    time_limited: bool
    state_limited: bool
    #: The policy the runs follow: "greedy" (the search's incumbent) or "replan" (determinization
    #: replanning, chosen on separate pilot runs where the greedy incumbent misses the goal).
    policy: str = "greedy"

    def to_dict(self) -> dict:
        d = asdict(self)
        for k in ("goal_probability_ci", "expected_cost_ci", "certainty_equivalent_ci"):
            d[k] = list(d[k])
        return d


#: Solution.status values.
STATUSES = ("solved", "bounded", "estimated", "unevaluated")


@dataclass(frozen=True)
class Solution:
    """The policy for one ``gamma``, summarised by its nominal plan and risk figures.

    ``status`` says how far it is established:

    * ``"solved"`` (``certified`` is True): optimal within ``epsilon``; ``[lower_bound,
      upper_bound]`` brackets the optimum.
    * ``"bounded"``: a solve stopped by its budget (``stopped_by``); the policy was evaluated
      exactly, so ``upper_bound`` is its value and the optimum lies in ``[lower_bound,
      upper_bound]`` (``gap`` apart).
    * ``"estimated"``: a search stopped by its budget whose policy reaches states it never
      expanded; ``upper_bound`` is ``inf``, the exact figures are None, and ``estimate`` holds
      Monte Carlo figures with confidence intervals.
    * ``"unevaluated"``: as ``"estimated"`` without rollouts (``rollouts=0``, or none finished
      within ``incumbent_time_limit_s``): only the lower bound.

    ``lower_bound`` is sound in every case. ``expected_cost`` and ``cost_variance`` are of the
    accumulated cost, which includes the dead-end penalty in ``penalty`` mode;
    ``certainty_equivalent`` is ln E[gamma^-C] / -ln gamma (equal to ``expected_cost`` at
    ``gamma = 1``); these and ``goal_probability`` are exact, or None when only estimated.
    ``stopped_by`` names the budget that stopped the solve, as the snake_case name of
    ``riskplan._core.mdp.StopReason`` (``"time_limit"``, ``"expansion_limit"``, ``"sweep_limit"``,
    ``"state_limit"``, ``"memory_limit"``), or is None when it completed. ``message`` says in
    words what holds. Costs (expected cost, bounds, certainty equivalents; the variance in their
    square) are in the model's cost units: ``cost_unit_s`` seconds each, as the model's files state
    (:attr:`Problem.cost_unit_s`; None when they do not say).
    """

    gamma: float
    feasible: bool
    status: str
    certified: bool
    stopped_by: Optional[str]
    message: str
    min_feasible_gamma: Optional[float]
    method: str
    states: int
    actions: int
    transitions: int
    goal_probability: Optional[float]
    expected_cost: Optional[float]
    cost_variance: Optional[float]
    certainty_equivalent: Optional[float]
    lower_bound: float
    upper_bound: float
    gap: Optional[float]
    estimate: Optional[Estimate]
    plan: tuple
    timings: dict
    cost_unit_s: Optional[float] = None

    def to_dict(self) -> dict:
        d = asdict(self)
        d["plan"] = list(self.plan)
        d["estimate"] = self.estimate.to_dict() if self.estimate is not None else None
        return d

    def __repr__(self) -> str:
        head = (f"Solution(gamma={self.gamma:g}, {self.status}, method {self.method}, {self.states} states"
                + ("" if self.feasible else ", infeasible") + ")")
        body = [f"expected cost {_frames.fmt(self.expected_cost)}, certainty equivalent "
                f"{_frames.fmt(self.certainty_equivalent)}, goal probability {_frames.fmt(self.goal_probability)} "
                f"(cost unit: {cost_unit_label(self.cost_unit_s)})",
                f"bounds [{_frames.fmt(self.lower_bound)}, {_frames.fmt(self.upper_bound)}]"
                + (f", stopped by {self.stopped_by}" if self.stopped_by else ""),
                _frames.clip(f"plan ({len(self.plan)} actions): " + " -> ".join(self.plan))]
        return _frames.lines(head, body)

    def to_dataframe(self):
        """One row of this solution's figures (``pandas.concat`` the rows of several solves): costs
        in the model's cost units, and in seconds (``*_s``, NaN where the model states no unit);
        the timings in seconds. Needs pandas (``pip install riskplan[pandas]``)."""
        unit = self.cost_unit_s
        sec = (lambda v: math.nan if v is None or unit is None else v * unit)  # noqa: E731
        std = None if self.cost_variance is None else math.sqrt(max(self.cost_variance, 0.0))
        row = {"gamma": self.gamma, "feasible": self.feasible, "status": self.status, "certified": self.certified,
               "stopped_by": self.stopped_by, "method": self.method, "states": self.states, "actions": self.actions,
               "transitions": self.transitions, "goal_probability": self.goal_probability,
               "expected_cost": self.expected_cost, "cost_std": std, "certainty_equivalent": self.certainty_equivalent,
               "lower_bound": self.lower_bound, "upper_bound": self.upper_bound, "gap": self.gap,
               "expected_cost_s": sec(self.expected_cost), "cost_std_s": sec(std),
               "certainty_equivalent_s": sec(self.certainty_equivalent), "plan_length": len(self.plan),
               "plan": " -> ".join(self.plan)}
        row.update({k: self.timings.get(k) for k in ("parse_s", "ground_s", "solve_s")})
        return _frames.frame([row], list(row))


@dataclass(frozen=True)
class PredictedCost:
    """The exact distribution of a policy's accumulated cost, as the MDP predicts it
    (``riskplan._core.mdp.cost_distribution`` on the policy's Markov chain), in the model's cost
    units: ``values`` (ascending) with ``probabilities`` of the outcomes that reach the goal;
    ``failure_probability``, the mass that ends in a dead end (never reaching the goal), spread
    over ``failure_values``, the cost accumulated on entering the dead end (without the penalty D
    that the candidate's expected cost adds in ``penalty`` mode), with ``failure_probabilities``;
    and ``tail_mass``, the mass still unabsorbed when the forward pass stopped (below its
    ``tail_mass`` threshold, or at ``max_steps`` steps). The three masses sum to 1."""

    values: tuple
    probabilities: tuple
    failure_probability: float
    failure_values: tuple
    failure_probabilities: tuple
    tail_mass: float

    def to_dict(self) -> dict:
        return {"values": list(self.values), "probabilities": list(self.probabilities),
                "failure_probability": self.failure_probability, "failure_values": list(self.failure_values),
                "failure_probabilities": list(self.failure_probabilities), "tail_mass": self.tail_mass}


#: When sweep() computes a candidate's PredictedCost.
PREDICTED = ("explicit", "always", "never")


def predicted_cost(chain, dead_ends: str = "penalty", dead_end_penalty: float = DEFAULT_DEAD_END_PENALTY,
                   tail_mass: float = 1e-9, max_steps: int = 1_000_000) -> PredictedCost:
    """The :class:`PredictedCost` of a policy's Markov chain (``riskplan._core.mdp.ExplicitMdp``
    with one choice per state and none in its dead ends, as ``PlanResult.chain`` and
    ``CandidatePlan.chain``), by the forward pass of ``riskplan._core.mdp.cost_distribution``,
    which stops when less than ``tail_mass`` is unabsorbed or after ``max_steps`` steps."""
    import numpy as np

    o = _core.mdp.SolveOptions()
    o.dead_ends = _choice("dead_ends", dead_ends, _DEAD_ENDS)
    o.dead_end_penalty = float(dead_end_penalty)
    policy = np.where(np.diff(np.asarray(chain.state_begin)) > 0, 0, -1).tolist()
    d = _core.mdp.cost_distribution(chain, policy, o, float(tail_mass), _count("max_steps", max_steps, positive=True))
    return PredictedCost(values=tuple(d.goal_values), probabilities=tuple(d.goal_probabilities),
                         failure_probability=d.dead_end_probability, failure_values=tuple(d.dead_end_values),
                         failure_probabilities=tuple(d.dead_end_probabilities), tail_mass=d.truncated_mass)


@dataclass(frozen=True)
class Candidate:
    """A distinct policy of a sweep and the ``gammas`` that produced it: its nominal ``plan`` (the
    action names), the figures of its cost in the model's cost units, its certainty equivalent
    at each of its gammas, and its exact cost distribution (``predicted``; None where the sweep
    did not compute it, see :func:`sweep`)."""

    id: str
    gammas: tuple
    plan: tuple
    expected_cost: float
    cost_variance: float
    goal_probability: float
    certainty_equivalents: tuple
    policy_states: int
    predicted: Optional[PredictedCost] = None

    @property
    def schema(self) -> str:
        """The nominal plan as one line, ``a -> b -> c``."""
        return " -> ".join(self.plan)

    def to_dict(self) -> dict:
        """The candidate's entry in candidates.json (docs/formats.md): ``id``, ``gammas``,
        ``actions`` (the plan), ``schema``, ``expected_cost``, ``cost_variance``,
        ``goal_probability``, ``certainty_equivalents``, ``policy_states``, ``predicted`` (an
        object, or None)."""
        return {"id": self.id, "gammas": list(self.gammas), "actions": list(self.plan), "schema": self.schema,
                "expected_cost": self.expected_cost, "cost_variance": self.cost_variance,
                "goal_probability": self.goal_probability, "certainty_equivalents": list(self.certainty_equivalents),
                "policy_states": self.policy_states,
                "predicted": None if self.predicted is None else self.predicted.to_dict()}

    def __repr__(self) -> str:
        std = math.sqrt(max(self.cost_variance, 0.0)) if math.isfinite(self.cost_variance) else math.nan
        return (f"Candidate {self.id}: E[C] {_frames.fmt(self.expected_cost)} (std {_frames.fmt(std)}), goal probability "
                f"{_frames.fmt(self.goal_probability)}, optimal at {len(self.gammas)} gammas in "
                f"{_frames.gamma_range(self.gammas)}, {len(self.plan)} actions\n  "
                + _frames.clip(self.schema))

    def to_dataframe(self):
        """One row per gamma at which this candidate is optimal: ``gamma`` and the
        ``certainty_equivalent`` there (in the model's cost units), ordered by gamma. Needs pandas
        (``pip install riskplan[pandas]``)."""
        rows = sorted(zip(self.gammas, self.certainty_equivalents))
        return _frames.frame(({"gamma": g, "certainty_equivalent": ce} for g, ce in rows),
                             ["gamma", "certainty_equivalent"])


@dataclass(frozen=True)
class Sweep:
    """Candidate plans P1..Pn (ordered by expected cost) over the swept ``gammas``.

    ``settings`` are the sweep's (``gammas`` given, or ``samples``, ``gamma_range`` and ``seed``;
    ``dead_ends``, ``dead_end_penalty``, ``method``, ``epsilon``, ``time_limit_s``, and the
    problem's ``costs`` and ``state_limit``); costs are in units of ``cost_unit_s`` seconds (None:
    not stated by the model's files)."""

    candidates: tuple
    gammas: tuple
    infeasible_gammas: tuple
    timings: dict = field(default_factory=dict)
    settings: dict = field(default_factory=dict)
    cost_unit_s: Optional[float] = None

    def to_dict(self) -> dict:
        return {
            "cost_unit_s": self.cost_unit_s,
            "settings": dict(self.settings),
            "gammas": list(self.gammas),
            "infeasible_gammas": list(self.infeasible_gammas),
            "candidates": [c.to_dict() for c in self.candidates],
            "timings": dict(self.timings),
        }

    def __repr__(self) -> str:
        head = (f"Sweep: {len(self.candidates)} candidate plans over {len(self.gammas)} gammas "
                f"({len(self.infeasible_gammas)} infeasible); costs in {cost_unit_label(self.cost_unit_s)}")
        body = [f"{c.id}: E[C] {_frames.fmt(c.expected_cost)}, goal probability {_frames.fmt(c.goal_probability)}, "
                f"gamma {_frames.gamma_range(c.gammas)}, {len(c.plan)} actions" for c in self.candidates[:8]]
        return _frames.lines(head, body, len(self.candidates) - 8)

    #: The columns of :meth:`to_dataframe`, after the index ``candidate``.
    DATAFRAME_COLUMNS = ("schema", "plan_length", "n_gammas", "gamma_min", "gamma_max", "expected_cost", "cost_std",
                         "goal_probability", "expected_cost_s", "cost_std_s", "policy_states",
                         "predicted_failure_probability")

    def to_dataframe(self):
        """One row per candidate, indexed by its id (P1, P2, ...): the nominal plan (``schema``) and
        its length, how many swept gammas chose it and their range, the expected cost and its
        standard deviation in the model's cost units and in seconds (``*_s``; NaN where the model
        states no unit), the goal probability, the policy's states and the predicted failure
        probability (NaN where not computed). Needs pandas (``pip install riskplan[pandas]``)."""
        unit = self.cost_unit_s
        rows = []
        for c in self.candidates:
            std = math.sqrt(max(c.cost_variance, 0.0)) if math.isfinite(c.cost_variance) else math.nan
            rows.append({"candidate": c.id, "schema": c.schema, "plan_length": len(c.plan), "n_gammas": len(c.gammas),
                         "gamma_min": min(c.gammas), "gamma_max": max(c.gammas), "expected_cost": c.expected_cost,
                         "cost_std": std, "goal_probability": c.goal_probability,
                         "expected_cost_s": math.nan if unit is None else c.expected_cost * unit,
                         "cost_std_s": math.nan if unit is None else std * unit, "policy_states": c.policy_states,
                         "predicted_failure_probability": (math.nan if c.predicted is None
                                                           else c.predicted.failure_probability)})
        return _frames.frame(rows, ("candidate",) + self.DATAFRAME_COLUMNS, index="candidate")


class Problem:
    """A PPDDL domain and problem, parsed and grounded once.

    Use :func:`load` to make one. ``mdp()`` gives the explicit MDP (CSR arrays as read-only
    NumPy views) when its reachable space fits the state limit.
    """

    def __init__(self, planner: "_core.ppddl.Planner", files: Sequence[str], *, costs: str = "file",
                 state_limit: int = 2_000_000):
        self._planner = planner
        self.files = tuple(files)
        self.costs = costs
        self.state_limit = int(state_limit)
        self._cost_unit_s = model_cost_unit_s(self.files) if costs == "file" else None

    @property
    def cost_unit_s(self) -> Optional[float]:
        """Seconds per unit of the model's total-cost, as the header comment of riskplan's model
        files states it (``; cost_unit_s = 60: ...``, docs/formats.md); None for files that do not
        say (the unit is the model's own) and with ``costs="unit"`` (costs count actions)."""
        return self._cost_unit_s

    @property
    def warnings(self) -> list:
        """Remarks about sloppy input that was read anyway, as ``file:line:column: warning: ...``."""
        return [str(w) for w in self._planner.task.warnings]

    @property
    def domain_name(self) -> str:
        return self._planner.task.domain_name

    @property
    def problem_name(self) -> str:
        return self._planner.task.problem_name

    @property
    def stats(self):
        """Grounding statistics (atoms and actions before and after relevance analysis)."""
        return self._planner.stats

    @property
    def planner(self) -> "_core.ppddl.Planner":
        return self._planner

    def mdp(self):
        """The explicit MDP, or None when the reachable space exceeds the state limit."""
        return self._planner.explicit_mdp()

    def write_drn(self, path: Union[str, os.PathLike], dead_end_penalty: float = DEFAULT_DEAD_END_PENALTY) -> None:
        """Write the explicit MDP in Storm's DRN format (dead ends go to the goal at the penalty)."""
        m = self.mdp()
        if m is None:
            raise _core.mdp.StateLimitExceeded(
                f"{self.files[-1]}: the reachable state space exceeds the state limit; no explicit model to export"
            )
        text = m.to_drn(dead_end_penalty)
        tmp = f"{os.fspath(path)}.tmp"
        try:
            with open(tmp, "w", encoding="utf-8") as fh:
                fh.write(text)
            os.replace(tmp, path)  # never leave a half-written file behind
        except BaseException:
            if os.path.exists(tmp):
                os.remove(tmp)  # a failed write (disk full, interrupt) leaves the old file as it was
            raise


def _check_file_name(path) -> None:
    """A file name the C++ reader can take: a str that is valid UTF-8 (a name of other bytes comes
    from the command line with its bytes escaped as surrogates, which cannot cross into C++)."""
    if isinstance(path, bytes):
        path = os.fsdecode(path)
    try:
        path.encode("utf-8")
    except UnicodeEncodeError:
        shown = ascii(path)
        shown = shown if len(shown) <= 200 else shown[:200] + "..."
        raise ValueError(f"cannot read file {shown}: the file name is not valid UTF-8 (rename the file)") from None


#: The largest ``epsilon`` (absolute, in cost units) a solve accepts: beyond one cost unit (one
#: action under unit costs) a "certified" optimum would certify nothing.
MAX_EPSILON = 1.0


def goal_not_reached(goal_probability: Optional[float], dead_ends: str, dead_end_penalty: float) -> Optional[str]:
    """Why a feasible policy whose exact goal probability is 0 is no plan (None when it reaches the
    goal, or its goal probability is not known): under ``"maxprob"`` no policy reaches the goal;
    under ``"penalty"`` none does at a cost below the dead-end penalty."""
    if goal_probability is None or goal_probability > 0.0:
        return None
    if dead_ends == "maxprob":
        return "the goal cannot be reached from the initial state (its maximal probability is 0)"
    return ("the optimal policy reaches the goal with probability 0: the goal cannot be reached from the initial "
            f"state, or every way to it costs more than the dead-end penalty {float(dead_end_penalty):g} "
            "(dead_end_penalty)")


def load(
    files: Union[str, os.PathLike, Iterable[Union[str, os.PathLike]]],
    *,
    costs: str = "file",
    state_limit: int = 2_000_000,
    relevance_analysis: bool = True,
    time_limit_s: float = 0.0,
    memory_limit_bytes: int = 0,
    max_ground_actions: Optional[int] = None,
    max_file_bytes: Optional[int] = None,
    progress: Optional[Callable[[str], None]] = None,
) -> Problem:
    """Read one domain and one problem from PPDDL files and ground them.

    Parameters
    ----------
    files : path or list of paths
        One or more files that hold one domain and one problem between them.
    costs : {"file", "unit"}
        ``"file"``: costs from ``total-cost``/``reward`` effects (every action costs 1 when the
        file gives none); ``"unit"``: every action costs 1.
    state_limit : int
        Largest reachable state space built explicitly; larger models are solved by search.
    relevance_analysis : bool
        Drop atoms and actions that nothing reads (exact; off only for testing).
    time_limit_s : float
        Wall-clock budget of grounding in seconds (0: none).
    memory_limit_bytes : int
        Budget of grounding in bytes (0: none), checked against a running estimate of what the
        ground actions and the compiled model take (``stats.estimated_bytes`` after a
        grounding); at least 1 MiB when set.
    max_ground_actions : int, optional
        Largest number of ground actions (0: none; None: the default of
        ``GroundOptions.max_ground_actions``, 20,000,000),
        checked before an action's bindings are enumerated (the product of its parameters'
        object counts) and while they are.
    max_file_bytes : int, optional
        Largest PPDDL file read, in bytes (0: none; None: the default of
        ``ParseOptions.max_file_bytes``, 256 MiB).
    progress : callable, optional
        Called with one line of text about once a second while grounding runs (the stage and
        the ground actions so far), never for a grounding that ends sooner. An exception it
        raises (KeyboardInterrupt on Ctrl-C) stops grounding.

    Raises
    ------
    riskplan.ParseError
        With ``file``, ``line``, ``column`` and ``reason`` attributes.
    riskplan.GroundingBudgetExceeded
        When grounding takes longer than ``time_limit_s`` or its estimate exceeds
        ``memory_limit_bytes`` (the message names the problem and the stage), or would make
        more than ``max_ground_actions`` ground actions (``GroundingSizeExceeded``, naming the
        action, the estimate and the limit).
    ValueError
        For files whose cost-unit comments disagree (:attr:`Problem.cost_unit_s`).

    The keyword arguments are named as the C++ ``GroundOptions`` fields they set.
    """
    if isinstance(files, (str, os.PathLike)):
        files = [files]
    paths = [os.fspath(f) for f in files]
    if not paths:
        raise ValueError("load: at least one PPDDL file is required")
    for p in paths:
        _check_file_name(p)
    options = _core.ppddl.PlannerOptions()
    if max_file_bytes is not None:
        options.parse.max_file_bytes = _count("max_file_bytes", max_file_bytes)
    g = _core.ppddl.GroundOptions()
    g.costs = _choice("costs", costs, _COSTS)
    g.state_limit = _count("state_limit", state_limit, positive=True)
    g.relevance_analysis = bool(relevance_analysis)
    if not (float(time_limit_s) >= 0.0):
        raise ValueError(f"time_limit_s must be >= 0 seconds (0: none), got {time_limit_s}")
    g.time_limit_s = float(time_limit_s)
    g.memory_limit_bytes = _count("memory_limit_bytes", memory_limit_bytes)
    if max_ground_actions is not None:
        g.max_ground_actions = _count("max_ground_actions", max_ground_actions)
    if progress is not None:
        g.progress = _ground_progress(progress)
    options.ground = g
    return Problem(_core.ppddl.Planner.from_files(paths, options), paths, costs=costs, state_limit=state_limit)


#: The line of a riskplan model file's header comment that states its cost unit
#: (``riskplan::mapping::GeneratedModel::header``).
_COST_UNIT_LINE = re.compile(r"^;+\s*cost_unit_s\s*=\s*([0-9][0-9.eE+-]*)\s*:")


def _stated_cost_unit(path: str) -> Optional[float]:
    """The cost unit a PPDDL file's leading comment lines state, or None."""
    try:
        with open(path, encoding="utf-8", errors="replace") as f:
            for line in f:
                line = line.strip()
                if not line:
                    continue
                if not line.startswith(";"):
                    return None
                m = _COST_UNIT_LINE.match(line)
                if m:
                    try:
                        v = float(m.group(1))
                    except ValueError:
                        return None
                    return v if math.isfinite(v) and v > 0 else None
    except OSError:
        return None
    return None


def cost_unit_label(cost_unit_s: Optional[float]) -> str:
    """A cost unit in words for tables and figures: "s", "min", "h", "x 30 s" (units of 30 s), or
    "cost units of the model" when the model's files state none."""
    if cost_unit_s is None:
        return "cost units of the model"
    return {1.0: "s", 60.0: "min", 3600.0: "h"}.get(cost_unit_s, f"x {cost_unit_s:g} s")


def model_cost_unit_s(files: Sequence[Union[str, os.PathLike]]) -> Optional[float]:
    """Seconds per unit of total-cost as the PPDDL files' header comments state it (riskplan's
    model files begin with ``; cost_unit_s = 60: ...``); None when none states it.

    Raises ValueError naming the files when they state different units."""
    stated = {}
    for f in files:
        v = _stated_cost_unit(os.fspath(f))
        if v is not None:
            stated[os.fspath(f)] = v
    if len(set(stated.values())) > 1:
        raise ValueError("the model's files state different cost units: " +
                         ", ".join(f"{k} cost_unit_s = {v:g}" for k, v in stated.items()))
    return next(iter(stated.values()), None)


#: The ranges of the C++ integer types the keyword arguments end in (64-bit Linux).
_SIZE_MAX = 2**64 - 1
_UINT64_MAX = 2**64 - 1


def _count(name: str, value, positive: bool = False, maximum: int = _SIZE_MAX) -> int:
    """``value`` as a C++ unsigned integer (std::size_t unless ``maximum`` says otherwise)."""
    lo = 1 if positive else 0
    try:
        ok = not isinstance(value, bool) and int(value) == value and lo <= int(value) <= maximum
    except (TypeError, ValueError, OverflowError):
        ok = False
    if not ok:
        raise ValueError(f"{name} must be an integer in [{lo}, {maximum}], got {value!r}")
    return int(value)


def _ground_progress(progress: Callable[[str], None]):
    """A GroundOptions.progress callback that passes one line per report to ``progress``."""
    def report(p) -> None:
        progress(f"grounding: {p.stage}, {p.ground_actions} ground actions after {p.elapsed_s:.1f} s")
    return report


def _build_progress(progress: Callable[[str], None]):
    """A Planner.set_build_progress callback that passes one line per report to ``progress``."""
    def report(p) -> None:
        progress(f"explicit model: {p.states_built} states built ({p.states_discovered} reached), "
                 f"{p.transitions} transitions after {p.elapsed_s:.1f} s")
    return report


def _search_progress(progress: Callable[[str], None]):
    """A SearchOptions.progress callback that passes one line per report to ``progress``."""
    def report(p) -> None:
        if p.phase == _core.mdp.SearchPhase.completion:
            progress(f"after the stop: completing the incumbent's closure, the lookahead has expanded "
                     f"{p.lookahead_expansions} states after {p.elapsed_s:.1f} s")
        elif p.phase == _core.mdp.SearchPhase.rollouts:
            progress(f"rollouts: {p.runs_done} of {p.runs_requested} runs done, the lookahead has expanded "
                     f"{p.lookahead_expansions} states after {p.elapsed_s:.1f} s")
        else:
            progress(f"search: {p.states_expanded} states expanded ({p.states_generated} generated), "
                     f"lower bound {p.lower_bound:.6g} after {p.elapsed_s:.1f} s")
    return report


def _configure(problem: Problem, dead_ends: str, dead_end_penalty: float, method: str, epsilon: float,
               time_limit_s: float = 0.0, anytime: Optional[dict] = None,
               progress: Optional[Callable[[str], None]] = None) -> None:
    if not (float(time_limit_s) >= 0.0):
        raise ValueError(f"time_limit_s must be >= 0 seconds (0: none), got {time_limit_s}")
    if not (math.isfinite(float(dead_end_penalty)) and float(dead_end_penalty) >= 0.0):
        raise ValueError(f"dead_end_penalty must be a finite number >= 0, got {dead_end_penalty}")
    if not (0.0 < float(epsilon) <= MAX_EPSILON):
        raise ValueError(f"epsilon must be a number in (0, {MAX_EPSILON:g}], got {epsilon}")
    so = _core.mdp.SearchOptions()
    so.time_limit_s = float(time_limit_s)
    if progress is not None:
        so.progress = _search_progress(progress)
    problem.planner.set_build_progress(None if progress is None else _build_progress(progress))
    if anytime is not None:  # solve(): see its docstring
        so.anytime = bool(anytime["anytime"])
        so.expansion_limit = _count("expansion_limit", anytime["expansion_limit"])
        so.rollouts = _count("rollouts", anytime["rollouts"])
        so.rollout_horizon = _count("rollout_horizon", anytime["rollout_horizon"], positive=True)
        so.seed = _count("seed", anytime["seed"], maximum=_UINT64_MAX)
        limit = anytime["incumbent_time_limit_s"]
        limit = float(time_limit_s) if limit is None else float(limit)
        if not (limit >= 0.0):
            raise ValueError(f"incumbent_time_limit_s must be >= 0 seconds (0: none), got {anytime['incumbent_time_limit_s']}")
        so.incumbent_time_limit_s = limit
        ratio = float(anytime["replan_likely_ratio"])
        if not (0.0 <= ratio <= 1.0):
            raise ValueError(f"replan_likely_ratio must lie in [0, 1], got {anytime['replan_likely_ratio']}")
        so.replan_likely_ratio = ratio
        spent = float(anytime.get("time_spent_s", 0.0))
        if not (math.isfinite(spent) and spent >= 0.0):
            raise ValueError(f"time_spent_s must be a finite number of seconds >= 0, got {anytime['time_spent_s']}")
        so.time_spent_s = spent
    problem.planner.set_search_options(so)
    o = _core.mdp.SolveOptions()
    o.dead_ends = _choice("dead_ends", dead_ends, _DEAD_ENDS)
    o.dead_end_penalty = float(dead_end_penalty)
    o.epsilon = float(epsilon)
    o.time_limit_s = float(time_limit_s)  # explicit solves: stop with the sound bracket so far
    problem.planner.set_solve_options(o)
    problem.planner.set_method(_choice("method", method, _METHODS))


def _as_problem(problem) -> Problem:
    return problem if isinstance(problem, Problem) else load(problem)


def _exact(x: float) -> Optional[float]:
    return None if math.isnan(x) else x


def _estimate(e) -> Optional[Estimate]:
    if e.runs == 0:
        return None
    return Estimate(
        runs=e.runs, requested=e.requested, horizon=e.horizon, seed=e.seed, confidence=e.confidence,
        goal_probability=e.goal_probability, goal_probability_ci=tuple(e.goal_probability_ci),
        expected_cost=e.expected_cost, expected_cost_ci=tuple(e.expected_cost_ci), cost_std=e.cost_std,
        certainty_equivalent=e.certainty_equivalent, certainty_equivalent_ci=tuple(e.certainty_equivalent_ci),
        goal_runs=e.goal_runs, dead_end_runs=e.dead_end_runs, truncated_runs=e.truncated_runs,
        runs_leaving_envelope=e.runs_leaving_envelope, online_expansions=e.online_expansions,
        time_limited=e.time_limited, state_limited=e.state_limited, policy=e.policy,
    )


def _solution(r, cost_unit_s: Optional[float] = None) -> Solution:
    status = r.status.name
    gap = r.upper_bound - r.lower_bound if r.feasible and math.isfinite(r.upper_bound) and math.isfinite(r.lower_bound) else None
    return Solution(
        gamma=r.gamma,
        feasible=r.feasible,
        status=status,
        certified=status == "solved",
        stopped_by=None if r.stopped_by == _core.mdp.StopReason.none else r.stopped_by.name,
        message=r.message,
        min_feasible_gamma=r.min_feasible_gamma,
        method="explicit" if r.explicit_model else "search",
        states=r.states,
        actions=r.actions,
        transitions=r.transitions,
        goal_probability=_exact(r.goal_probability),
        expected_cost=_exact(r.expected_cost),
        cost_variance=_exact(r.cost_variance),
        certainty_equivalent=_exact(r.certainty_equivalent),
        lower_bound=r.lower_bound,
        upper_bound=r.upper_bound,
        gap=gap,
        estimate=_estimate(r.estimate),
        plan=tuple(r.plan),
        timings=_timings(r.timings),
        cost_unit_s=cost_unit_s,
    )


def solve(
    problem,
    gamma: float = 1.0,
    *,
    dead_ends: str = "penalty",
    dead_end_penalty: float = DEFAULT_DEAD_END_PENALTY,
    method: str = "auto",
    epsilon: float = 1e-9,
    time_limit_s: float = 0.0,
    anytime: bool = True,
    expansion_limit: int = 0,
    rollouts: int = 1000,
    rollout_horizon: int = 1000,
    seed: int = 0,
    incumbent_time_limit_s: Optional[float] = None,
    replan_likely_ratio: float = 0.5,
    time_spent_s: float = 0.0,
    progress: Optional[Callable[[str], None]] = None,
) -> Solution:
    """Solve for one risk parameter ``gamma`` in (0, 1] (1: minimum expected cost).

    ``problem`` is a :class:`Problem` or what :func:`load` accepts. ``method`` is ``"auto"``
    (heuristic search for one gamma; the explicit MDP where search cannot be used or is
    exhausted), ``"explicit"`` or ``"search"``.

    The keyword arguments are named as the C++ option fields they set (``SolveOptions``,
    ``SearchOptions``).

    Budgets: ``time_limit_s`` (seconds, 0: none) bounds grounding, a search and an explicit solve's
    value iteration; ``expansion_limit`` (states, 0: none) bounds a search deterministically.
    A solve stopped by its budget returns the best policy found so far, with what is known about
    it (see :class:`Solution`): an explicit solve its sound bracket (``status="bounded"``); a
    search its incumbent, the greedy policy on its current values, with the sound lower bound,
    an exact upper bound when the policy's reachable states are all expanded or can be completed
    by a one-step lookahead (``"bounded"``), and otherwise only estimates (``"estimated"``):
    ``rollouts`` seeded runs (``seed``) of at most ``rollout_horizon`` steps, in ``estimate``. What
    follows a search's stop (completing the policy, the rollouts) takes at most
    ``incumbent_time_limit_s`` seconds (None: the same as ``time_limit_s``; 0: no limit, and then
    the same seed gives the same numbers on any machine). With ``anytime=False`` a stopped search
    raises :class:`riskplan.SearchBudgetExceeded` instead, with its ``lower_bound``,
    ``states_expanded`` and ``stopped_by`` (as :class:`Solution`'s). A budget that runs out during
    grounding raises :class:`riskplan.GroundingBudgetExceeded`: there is no policy.
    ``time_spent_s`` (>= 0) is time already spent against a search's ``time_limit_s`` (the
    command line passes the seconds its :func:`load` took, so that one limit covers reading,
    grounding and the search).
    Where the incumbent's nominal path misses the goal, the runs follow determinization replanning
    (``estimate.policy == "replan"``), which plans first with the outcomes at least
    ``replan_likely_ratio`` (in [0, 1]) times as likely as their action's most likely one that changes
    the state, and with all outcomes where that finds no plan (0: all outcomes at once).

    ``progress``: called with one line of text about once a second while a search runs (states
    expanded, its value at the initial state so far) or an explicit model is built (states and transitions
    so far); an exception it raises, such as the KeyboardInterrupt of Ctrl-C, stops the solve and
    propagates. (Grounding reports through :func:`load`'s ``progress``.) Without ``progress``, a
    signal's Python handler still runs within milliseconds on the main thread (Ctrl-C raises
    KeyboardInterrupt in the middle of a value iteration or a search).
    """
    p = _as_problem(problem)
    g = float(gamma)
    if not (0.0 < g <= 1.0):
        raise ValueError(f"gamma must lie in (0, 1], got {gamma}")
    _configure(p, dead_ends, dead_end_penalty, method, epsilon, time_limit_s,
               anytime={"anytime": anytime, "expansion_limit": expansion_limit, "rollouts": rollouts,
                        "rollout_horizon": rollout_horizon, "seed": seed,
                        "incumbent_time_limit_s": incumbent_time_limit_s, "replan_likely_ratio": replan_likely_ratio,
                        "time_spent_s": time_spent_s},
               progress=progress)
    return _solution(p.planner.solve(g), p.cost_unit_s)


def sweep(
    problem,
    gammas: Optional[Sequence[float]] = None,
    *,
    samples: Optional[int] = None,
    gamma_range: tuple = (0.4, 1.0),
    seed: int = 0,
    dead_ends: str = "penalty",
    dead_end_penalty: float = DEFAULT_DEAD_END_PENALTY,
    method: str = "auto",
    epsilon: float = 1e-9,
    time_limit_s: float = 0.0,
    predicted: str = "explicit",
    progress: Optional[Callable[[str], None]] = None,
) -> Sweep:
    """Solve many ``gamma`` and group equal policies into candidate plans.

    Give either an explicit list ``gammas`` or ``samples`` values drawn uniformly in
    ``gamma_range = (lo, hi)`` from ``seed`` (the paper: 100 samples in [0.4, 1)). Candidates
    need complete policies, so a search stopped by ``time_limit_s`` raises
    :class:`riskplan.SearchBudgetExceeded` here (no anytime incumbents). ``progress``: as for
    :func:`solve`, for each gamma's search and the explicit model's build.

    ``predicted`` says which candidates get their exact cost distribution
    (:class:`PredictedCost`, from the policy's chain the sweep already holds: no second solve):
    ``"explicit"`` (default) those solved on the explicit MDP (a search-based sweep of a large
    model leaves it None: the forward pass grows with the distinct costs a policy accumulates),
    ``"always"`` every one, ``"never"`` none.
    """
    if (gammas is None) == (samples is None):
        raise ValueError("sweep: give either gammas or samples, not both and not neither")
    given = gammas is not None
    if gammas is None:
        lo, hi = (float(v) for v in gamma_range)
        if not (0.0 < lo < hi <= 1.0):
            raise ValueError(f"gamma_range must be (lo, hi) with 0 < lo < hi <= 1, got {tuple(gamma_range)}")
        samples = _count("samples", samples, positive=True)
        seed = _count("seed", seed, maximum=_UINT64_MAX)
        gammas = _core.ppddl.sample_gammas(samples, lo, hi, seed)
    gammas = [float(g) for g in gammas]
    if not gammas:
        raise ValueError("sweep: the list of gammas is empty")
    for g in gammas:
        if not (0.0 < g <= 1.0):
            raise ValueError(f"every gamma must lie in (0, 1], got {g}")
    _choice("predicted", predicted, {k: k for k in PREDICTED})
    p = _as_problem(problem)
    _configure(p, dead_ends, dead_end_penalty, method, epsilon, time_limit_s, progress=progress)
    settings = {"gammas": gammas if given else None, "samples": None if given else samples,
                "gamma_range": None if given else [lo, hi], "seed": None if given else seed,
                "dead_ends": dead_ends, "dead_end_penalty": float(dead_end_penalty), "method": method,
                "epsilon": float(epsilon), "costs": p.costs, "state_limit": p.state_limit,
                "time_limit_s": float(time_limit_s)}
    r = p.planner.sweep(gammas)

    def predict(c) -> Optional[PredictedCost]:
        if predicted == "never" or (predicted == "explicit" and not c.explicit_model):
            return None
        return predicted_cost(c.chain, dead_ends, dead_end_penalty)

    candidates = tuple(
        Candidate(
            id=c.id,
            gammas=tuple(c.gammas),
            plan=tuple(c.plan),
            expected_cost=c.expected_cost,
            cost_variance=c.cost_variance,
            goal_probability=c.goal_probability,
            certainty_equivalents=tuple(c.certainty_equivalents),
            policy_states=c.policy_states,
            predicted=predict(c),
        )
        for c in r.candidates
    )
    return Sweep(
        candidates=candidates,
        gammas=tuple(sorted(gammas)),
        infeasible_gammas=tuple(r.infeasible_gammas),
        timings=_timings(r.timings),
        settings=settings,
        cost_unit_s=p.cost_unit_s,
    )
