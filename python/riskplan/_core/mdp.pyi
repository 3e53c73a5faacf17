"""
riskplan::mdp: explicit MDPs (CSR arrays shared with NumPy), the risk-sensitive solvers (expected cost and the Koenig-Simmons exponential utility with risk parameter gamma in (0, 1], by topological value iteration with a sound error bracket), policy evaluation, and the options, progress and results of heuristic search (ILAO*, LRTDP) with its budgets and anytime estimates.
"""
from __future__ import annotations
import collections.abc
import numpy
import numpy.typing
import typing
__all__: list[str] = ['BuildProgress', 'CostDistribution', 'DeadEndMode', 'ExplicitMdp', 'MdpSolveResult', 'PolicyEvaluation', 'PreparedMdp', 'RolloutEstimate', 'SearchAlgorithm', 'SearchBudgetExceeded', 'SearchOptions', 'SearchPhase', 'SearchProgress', 'SearchStatus', 'SolveOptions', 'StateLimitExceeded', 'StopReason', 'cost_distribution', 'evaluate_policy', 'max_goal_probability', 'solve_mdp']
class StateLimitExceeded(RuntimeError):
    """
    More states are reachable than a state limit allows, or the explicit model would outgrow its memory or time budget first (a RuntimeError).
    
    Attributes
    ----------
    stopped_by : str
        the budget that stopped the exploration: 'state_limit', 'memory_limit' or 'time_limit' (StopReason names)
    """
    stopped_by: typing.ClassVar[str] = 'state_limit'
class SearchBudgetExceeded(RuntimeError):
    """
    A search without SearchOptions.anytime exceeded its time_limit_s or expansion_limit (a RuntimeError).
    
    Attributes
    ----------
    stopped_by : str
        'time_limit' or 'expansion_limit' (StopReason names)
    lower_bound : float
        a sound lower bound on the optimum at the initial state (criterion units)
    states_expanded : int
        states the search had expanded
    """
    lower_bound: typing.ClassVar[float]
    states_expanded: typing.ClassVar[int] = 0
    stopped_by = None
class StopReason:
    """
    Why a budgeted computation (a search, an explicit solve or build) stopped before it finished; `none` when it completed. The names are the snake_case strings that Solution.stopped_by and the JSON output give.
    
    Members:
    
      none : not stopped: the computation finished
    
      time_limit : its wall-clock limit (time_limit_s)
    
      expansion_limit : a search's expansion limit
    
      sweep_limit : an explicit solve's sweep limit (max_sweeps)
    
      state_limit : a state limit (the explicit model or the search's envelope)
    
      memory_limit : a memory limit
    """
    __members__: typing.ClassVar[dict[str, StopReason]]
    expansion_limit: typing.ClassVar[StopReason]
    memory_limit: typing.ClassVar[StopReason]
    none: typing.ClassVar[StopReason]
    state_limit: typing.ClassVar[StopReason]
    sweep_limit: typing.ClassVar[StopReason]
    time_limit: typing.ClassVar[StopReason]
    @typing.overload
    def __eq__(self, other: StopReason) -> bool:
        ...
    @typing.overload
    def __eq__(self, other: typing.Any) -> bool:
        ...
    def __getstate__(self) -> int:
        ...
    def __hash__(self) -> int:
        ...
    def __index__(self) -> int:
        ...
    def __init__(self, value: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __int__(self) -> int:
        ...
    @typing.overload
    def __ne__(self, other: StopReason) -> bool:
        ...
    @typing.overload
    def __ne__(self, other: typing.Any) -> bool:
        ...
    def __repr__(self) -> str:
        ...
    def __setstate__(self, state: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __str__(self) -> str:
        ...
    @property
    def name(self) -> str:
        ...
    @property
    def value(self) -> int:
        ...
class DeadEndMode:
    """
    How states from which the goal is unreachable are treated.
    
    Members:
    
      penalty : entering such a state costs the finite dead-end penalty D
    
      maxprob : maximise goal probability first, then the risk criterion
    """
    __members__: typing.ClassVar[dict[str, DeadEndMode]]
    maxprob: typing.ClassVar[DeadEndMode]
    penalty: typing.ClassVar[DeadEndMode]
    @typing.overload
    def __eq__(self, other: DeadEndMode) -> bool:
        ...
    @typing.overload
    def __eq__(self, other: typing.Any) -> bool:
        ...
    def __getstate__(self) -> int:
        ...
    def __hash__(self) -> int:
        ...
    def __index__(self) -> int:
        ...
    def __init__(self, value: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __int__(self) -> int:
        ...
    @typing.overload
    def __ne__(self, other: DeadEndMode) -> bool:
        ...
    @typing.overload
    def __ne__(self, other: typing.Any) -> bool:
        ...
    def __repr__(self) -> str:
        ...
    def __setstate__(self, state: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __str__(self) -> str:
        ...
    @property
    def name(self) -> str:
        ...
    @property
    def value(self) -> int:
        ...
class SearchAlgorithm:
    """
    The heuristic search algorithm (SearchOptions.algorithm).
    
    Members:
    
      ilao : improved LAO* (deterministic)
    
      lrtdp : labelled RTDP (outcomes sampled from SearchOptions.seed)
    """
    __members__: typing.ClassVar[dict[str, SearchAlgorithm]]
    ilao: typing.ClassVar[SearchAlgorithm]
    lrtdp: typing.ClassVar[SearchAlgorithm]
    @typing.overload
    def __eq__(self, other: SearchAlgorithm) -> bool:
        ...
    @typing.overload
    def __eq__(self, other: typing.Any) -> bool:
        ...
    def __getstate__(self) -> int:
        ...
    def __hash__(self) -> int:
        ...
    def __index__(self) -> int:
        ...
    def __init__(self, value: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __int__(self) -> int:
        ...
    @typing.overload
    def __ne__(self, other: SearchAlgorithm) -> bool:
        ...
    @typing.overload
    def __ne__(self, other: typing.Any) -> bool:
        ...
    def __repr__(self) -> str:
        ...
    def __setstate__(self, state: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __str__(self) -> str:
        ...
    @property
    def name(self) -> str:
        ...
    @property
    def value(self) -> int:
        ...
class SearchPhase:
    """
    What a running search is doing when it reports (SearchProgress.phase).
    
    Members:
    
      search : growing and verifying the envelope
    
      completion : after an anytime stop: bounding the optimum and completing the incumbent's closure by the lookahead
    
      rollouts : choosing the runs' policy and the Monte Carlo runs
    """
    __members__: typing.ClassVar[dict[str, SearchPhase]]
    completion: typing.ClassVar[SearchPhase]
    rollouts: typing.ClassVar[SearchPhase]
    search: typing.ClassVar[SearchPhase]
    @typing.overload
    def __eq__(self, other: SearchPhase) -> bool:
        ...
    @typing.overload
    def __eq__(self, other: typing.Any) -> bool:
        ...
    def __getstate__(self) -> int:
        ...
    def __hash__(self) -> int:
        ...
    def __index__(self) -> int:
        ...
    def __init__(self, value: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __int__(self) -> int:
        ...
    @typing.overload
    def __ne__(self, other: SearchPhase) -> bool:
        ...
    @typing.overload
    def __ne__(self, other: typing.Any) -> bool:
        ...
    def __repr__(self) -> str:
        ...
    def __setstate__(self, state: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __str__(self) -> str:
        ...
    @property
    def name(self) -> str:
        ...
    @property
    def value(self) -> int:
        ...
class SearchStatus:
    """
    How far a result is established.
    
    Members:
    
      solved : certified within epsilon
    
      bounded : sound bracket with a gap; the policy's figures exact
    
      estimated : upper bound unknown; Monte Carlo estimates of the policy
    
      unevaluated : upper bound unknown, no estimate: only the lower bound
    """
    __members__: typing.ClassVar[dict[str, SearchStatus]]
    bounded: typing.ClassVar[SearchStatus]
    estimated: typing.ClassVar[SearchStatus]
    solved: typing.ClassVar[SearchStatus]
    unevaluated: typing.ClassVar[SearchStatus]
    @typing.overload
    def __eq__(self, other: SearchStatus) -> bool:
        ...
    @typing.overload
    def __eq__(self, other: typing.Any) -> bool:
        ...
    def __getstate__(self) -> int:
        ...
    def __hash__(self) -> int:
        ...
    def __index__(self) -> int:
        ...
    def __init__(self, value: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __int__(self) -> int:
        ...
    @typing.overload
    def __ne__(self, other: SearchStatus) -> bool:
        ...
    @typing.overload
    def __ne__(self, other: typing.Any) -> bool:
        ...
    def __repr__(self) -> str:
        ...
    def __setstate__(self, state: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __str__(self) -> str:
        ...
    @property
    def name(self) -> str:
        ...
    @property
    def value(self) -> int:
        ...
class SolveOptions:
    """
    Options of the risk-sensitive MDP solvers (solve_mdp, evaluate_policy).
    """
    def __init__(self) -> None:
        """
        The defaults: gamma 1 (expected cost), penalty dead ends with D = 1000, epsilon 1e-9.
        """
    def __repr__(self) -> str:
        ...
    def validate(self) -> None:
        """
        Raise ValueError naming a bad field.
        """
    @property
    def dead_end_penalty(self) -> float:
        """
        cost D of entering a dead end (cost units)
        """
    @dead_end_penalty.setter
    def dead_end_penalty(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def dead_ends(self) -> DeadEndMode:
        """
        how dead ends are treated (DeadEndMode)
        """
    @dead_ends.setter
    def dead_ends(self, arg0: DeadEndMode) -> None:
        ...
    @property
    def epsilon(self) -> float:
        """
        bound on the absolute error of reported values (cost units; certainty-equivalent units for gamma < 1)
        """
    @epsilon.setter
    def epsilon(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def find_min_gamma(self) -> bool:
        """
        when infeasible, bisect for the smallest feasible gamma
        """
    @find_min_gamma.setter
    def find_min_gamma(self, arg0: bool) -> None:
        ...
    @property
    def gamma(self) -> float:
        """
        risk parameter in (0, 1]; 1 is expected cost
        """
    @gamma.setter
    def gamma(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def max_sweeps(self) -> int:
        """
        value-iteration sweep limit (StopReason.sweep_limit)
        """
    @max_sweeps.setter
    def max_sweeps(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def time_limit_s(self) -> float:
        """
        wall-clock budget of value iteration in seconds (0: none); the bracket reached so far stays sound
        """
    @time_limit_s.setter
    def time_limit_s(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
class BuildProgress:
    """
    Figures of a running explicit build (Planner.set_build_progress).
    """
    def __repr__(self) -> str:
        ...
    @property
    def elapsed_s(self) -> float:
        """
        wall-clock seconds since the build started
        """
    @property
    def states_built(self) -> int:
        """
        states whose choices are in the model
        """
    @property
    def states_discovered(self) -> int:
        """
        states reached (built, or waiting to be)
        """
    @property
    def transitions(self) -> int:
        """
        transitions so far
        """
class SearchProgress:
    """
    Figures of a running search (SearchOptions.progress).
    """
    def __repr__(self) -> str:
        ...
    @property
    def elapsed_s(self) -> float:
        """
        wall-clock seconds since the search started
        """
    @property
    def lookahead_expansions(self) -> int:
        """
        states the lookahead has expanded since the stop (0 in the search phase)
        """
    @property
    def lower_bound(self) -> float:
        """
        the search's value at the initial state so far: a lower bound on the optimum, except where states valued above the dead-end penalty are dead ends not recognised yet (the result's lower_bound accounts for those)
        """
    @property
    def phase(self) -> SearchPhase:
        """
        what the search is doing (SearchPhase)
        """
    @property
    def runs_done(self) -> int:
        """
        rollouts phase: runs finished so far
        """
    @property
    def runs_requested(self) -> int:
        """
        rollouts phase: SearchOptions.rollouts
        """
    @property
    def states_expanded(self) -> int:
        """
        states expanded so far
        """
    @property
    def states_generated(self) -> int:
        """
        states generated so far
        """
class SearchOptions:
    """
    Options of heuristic search on implicit models.
    """
    def __init__(self) -> None:
        """
        The defaults: ILAO*, 5,000,000 states, epsilon 1e-6, no budget, not anytime.
        """
    def __repr__(self) -> str:
        ...
    def validate(self) -> None:
        """
        Raise ValueError naming a bad field.
        """
    @property
    def algorithm(self) -> SearchAlgorithm:
        """
        ILAO* or LRTDP (SearchAlgorithm)
        """
    @algorithm.setter
    def algorithm(self, arg0: SearchAlgorithm) -> None:
        ...
    @property
    def anytime(self) -> bool:
        """
        at a budget, return the incumbent (True) instead of raising SearchBudgetExceeded
        """
    @anytime.setter
    def anytime(self, arg0: bool) -> None:
        ...
    @property
    def completion_limit(self) -> int:
        """
        states the lookahead may decide to complete the incumbent's closure (0: none)
        """
    @completion_limit.setter
    def completion_limit(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def deep_passes(self) -> bool:
        """
        ILAO*: a pass goes on into the greedy successors of a state whose backup did not raise its value
        """
    @deep_passes.setter
    def deep_passes(self, arg0: bool) -> None:
        ...
    @property
    def epsilon(self) -> float:
        """
        Bellman residual (cost units) of the search phase
        """
    @epsilon.setter
    def epsilon(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def expansion_limit(self) -> int:
        """
        deterministic budget: stop before expanding more states than this (0: none)
        """
    @expansion_limit.setter
    def expansion_limit(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def incumbent_time_limit_s(self) -> float:
        """
        wall-clock budget in seconds of closure completion and rollouts after a stop (0: none)
        """
    @incumbent_time_limit_s.setter
    def incumbent_time_limit_s(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def progress(self) -> collections.abc.Callable[[SearchProgress], None] | None:
        """
        callable(SearchProgress), called about every progress_interval_s seconds of a running search (None: never); an exception it raises aborts the search
        """
    @progress.setter
    def progress(self, arg1: collections.abc.Callable[[SearchProgress], None] | None) -> None:
        ...
    @property
    def progress_interval_s(self) -> float:
        """
        seconds between progress reports, > 0 when progress is set
        """
    @progress_interval_s.setter
    def progress_interval_s(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def replan(self) -> bool:
        """
        at an estimated stop, estimate determinization replanning where the greedy incumbent's nominal path misses the goal
        """
    @replan.setter
    def replan(self, arg0: bool) -> None:
        ...
    @property
    def replan_expansion_limit(self) -> int:
        """
        states one replanning search may expand before the run takes the greedy action
        """
    @replan_expansion_limit.setter
    def replan_expansion_limit(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def replan_likely_ratio(self) -> float:
        """
        in [0, 1]: replanning searches first use only the outcomes at least this likely relative to their action's most likely state-changing outcome, all outcomes where that finds no plan (0: all at once)
        """
    @replan_likely_ratio.setter
    def replan_likely_ratio(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def replan_symmetry(self) -> bool:
        """
        replanning searches keep one state per orbit of interchangeable objects
        """
    @replan_symmetry.setter
    def replan_symmetry(self, arg0: bool) -> None:
        ...
    @property
    def rollout_horizon(self) -> int:
        """
        steps per run (a longer run is truncated)
        """
    @rollout_horizon.setter
    def rollout_horizon(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def rollouts(self) -> int:
        """
        Monte Carlo runs of the incumbent at an anytime stop (0: none)
        """
    @rollouts.setter
    def rollouts(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def seed(self) -> int:
        """
        seed of LRTDP's outcome sampling and of the anytime rollouts
        """
    @seed.setter
    def seed(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def state_limit(self) -> int:
        """
        maximum number of expanded states (StateLimitExceeded beyond)
        """
    @state_limit.setter
    def state_limit(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def time_limit_s(self) -> float:
        """
        wall-clock budget in seconds (0: none)
        """
    @time_limit_s.setter
    def time_limit_s(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def time_spent_s(self) -> float:
        """
        seconds of time_limit_s already spent before the search (a caller's setup), >= 0
        """
    @time_spent_s.setter
    def time_spent_s(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
class RolloutEstimate:
    """
    Monte Carlo figures of an anytime incumbent; intervals are (low, high) at `confidence`.
    """
    def __repr__(self) -> str:
        ...
    @property
    def certainty_equivalent(self) -> float:
        """
        ln mean(exp(lambda C)) / lambda (the expected cost at gamma = 1)
        """
    @property
    def certainty_equivalent_ci(self) -> tuple:
        """
        (low, high) interval of the certainty equivalent
        """
    @property
    def confidence(self) -> float:
        """
        confidence level of the intervals
        """
    @property
    def cost_std(self) -> float:
        """
        sample standard deviation of the run cost
        """
    @property
    def dead_end_runs(self) -> int:
        """
        runs that entered a dead end
        """
    @property
    def expected_cost(self) -> float:
        """
        mean run cost (cost units; D for dead-end and truncated runs included)
        """
    @property
    def expected_cost_ci(self) -> tuple:
        """
        (low, high) Student's t interval of the expected cost
        """
    @property
    def goal_probability(self) -> float:
        """
        share of runs that reached the goal
        """
    @property
    def goal_probability_ci(self) -> tuple:
        """
        (low, high) Wilson score interval of the goal probability
        """
    @property
    def goal_runs(self) -> int:
        """
        runs that reached the goal
        """
    @property
    def greedy_nominal_reaches_goal(self) -> bool:
        """
        whether the greedy incumbent's nominal path (most likely outcomes) reaches the goal
        """
    @property
    def horizon(self) -> int:
        """
        steps per run (SearchOptions.rollout_horizon)
        """
    @property
    def online_expansions(self) -> int:
        """
        states the lookahead expanded (rollouts and nominal path)
        """
    @property
    def policy(self) -> str:
        """
        'greedy' (the incumbent) or 'replan' (determinization replanning)
        """
    @property
    def replan_fallbacks(self) -> int:
        """
        replanning searches whose likely-outcome phase found no plan (the all-outcome one was searched)
        """
    @property
    def replan_joins(self) -> int:
        """
        replanning searches that ended on a state of a plan found before (and follow its rest)
        """
    @property
    def replan_resumes(self) -> int:
        """
        off-plan steps that followed the rest of a plan found earlier instead of searching again
        """
    @property
    def replan_symmetric_skips(self) -> int:
        """
        successors the replanning searches left out as symmetric to a state they had
        """
    @property
    def replans(self) -> int:
        """
        replanning searches run
        """
    @property
    def replans_failed(self) -> int:
        """
        replanning searches that found no plan within SearchOptions.replan_expansion_limit
        """
    @property
    def requested(self) -> int:
        """
        runs asked for (SearchOptions.rollouts)
        """
    @property
    def runs(self) -> int:
        """
        completed runs (0: no estimate)
        """
    @property
    def runs_leaving_envelope(self) -> int:
        """
        runs that visited a state not expanded when the search stopped
        """
    @property
    def seed(self) -> int:
        """
        seed of the runs (SearchOptions.seed)
        """
    @property
    def state_limited(self) -> bool:
        """
        the state limit stopped the on-the-fly expansion (runs so far kept)
        """
    @property
    def time_limited(self) -> bool:
        """
        incumbent_time_limit_s stopped the runs early
        """
    @property
    def truncated_runs(self) -> int:
        """
        runs cut at the horizon
        """
class ExplicitMdp:
    """
    An explicit MDP in CSR form with row groups: choice c of state s is the global choice state_begin[s] + c; its transitions are choice_begin[k] to choice_begin[k + 1] in target, probability and cost. Array properties are read-only NumPy views of the C++ storage (no copy).
    """
    def __init__(self) -> None:
        """
        An empty MDP (no states).
        """
    def __repr__(self) -> str:
        ...
    def to_drn(self, dead_end_penalty: typing.SupportsFloat | typing.SupportsIndex = 1000.0) -> str:
        """
        Storm's explicit DRN text of the MDP.
        
        Parameters
        ----------
        dead_end_penalty : float
            Every state with maximal goal probability 0 gets one choice of this cost to a goal state, so
            that Storm's Rmin=? [F "goal"] equals the penalty-mode expected cost of solve_mdp.
        
        Returns
        -------
        str
            The DRN file's text (one reward model "cost", labels init, goal and deadend).
        """
    def validate(self) -> None:
        """
        Check the structural invariants (sizes, ranges, probabilities summing to 1, goal states without choices); raise ValueError naming the first violation.
        """
    @property
    def choice_begin(self) -> numpy.typing.NDArray[numpy.uint64]:
        """
        (num_choices + 1,) uint64: each choice's first transition
        """
    @property
    def choice_labels(self) -> list[str]:
        """
        one label per choice (optional: may be empty)
        """
    @property
    def cost(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        (num_transitions,) float64 cost of each transition (cost units)
        """
    @property
    def goal(self) -> numpy.typing.NDArray[numpy.uint8]:
        """
        (num_states,) uint8: 1 for goal states (absorbing, no choices)
        """
    @property
    def initial(self) -> int:
        """
        the initial state
        """
    @property
    def num_choices(self) -> int:
        """
        number of choices (state-action pairs)
        """
    @property
    def num_states(self) -> int:
        """
        number of states
        """
    @property
    def num_transitions(self) -> int:
        """
        number of transitions
        """
    @property
    def probability(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        (num_transitions,) float64 probability of each transition
        """
    @property
    def state_begin(self) -> numpy.typing.NDArray[numpy.uint64]:
        """
        (num_states + 1,) uint64: each state's first choice
        """
    @property
    def state_labels(self) -> list[str]:
        """
        one label per state (optional: may be empty)
        """
    @property
    def target(self) -> numpy.typing.NDArray[numpy.uint32]:
        """
        (num_transitions,) successor state of each transition
        """
class MdpSolveResult:
    """
    The result of solve_mdp or max_goal_probability (C++ SolveResult).
    """
    def __repr__(self) -> str:
        ...
    @property
    def certainty_equivalent(self) -> float:
        """
        of the returned policy at the gamma solved
        """
    @property
    def cost_variance(self) -> float:
        """
        of the returned policy (cost units squared)
        """
    @property
    def expected_cost(self) -> float:
        """
        of the returned policy (cost units)
        """
    @property
    def feasible(self) -> bool:
        """
        False when no finite-utility policy exists at this gamma
        """
    @property
    def goal_probability(self) -> float:
        """
        of the returned policy from the initial state
        """
    @property
    def lower_bound(self) -> float:
        """
        sound lower bound at the initial state
        """
    @property
    def message(self) -> str:
        """
        what holds (remarks of the solver), or empty
        """
    @property
    def min_feasible_gamma(self) -> float | None:
        """
        when infeasible: the smallest feasible gamma found, else None
        """
    @property
    def policy(self) -> list[int]:
        """
        local choice index per state, -1 for goal, dead end or none
        """
    @property
    def stopped_by(self) -> StopReason:
        """
        the budget that stopped value iteration before its bracket closed (StopReason.none: it closed)
        """
    @property
    def sweep_seconds(self) -> float:
        """
        time spent in the sweeps (s)
        """
    @property
    def sweep_updates(self) -> int:
        """
        of transition_updates: those of the sweeps
        """
    @property
    def sweeps(self) -> int:
        """
        value-iteration sweeps over SCCs, summed
        """
    @property
    def transition_updates(self) -> int:
        """
        transitions processed by Bellman updates
        """
    @property
    def upper_bound(self) -> float:
        """
        sound upper bound at the initial state (the policy's value)
        """
    @property
    def value(self) -> list[float]:
        """
        objective per state: expected cost (gamma = 1) or certainty equivalent; inf where infinite
        """
    @property
    def value_at_initial(self) -> float:
        """
        the objective at the initial state
        """
class PreparedMdp:
    """
    An explicit MDP analysed once for many solves (a gamma sweep, several epsilons): validation, dead ends, SCCs, block structure and the model renumbered in solve order. solve_mdp(prepared, options) gives the same values and policy as solve_mdp(mdp, options); its transition_updates count only the per-solve work. Keeps the MDP alive; the MDP must not change while it is in use.
    """
    def __init__(self, mdp: ExplicitMdp) -> None:
        """
        Analyse an explicit MDP for many solves.
        
        Parameters
        ----------
        mdp : ExplicitMdp
            The model (kept alive by the PreparedMdp; it must not change while it is in use).
        
        Raises
        ------
        ValueError
            If the model is invalid or has no states.
        """
    def __repr__(self) -> str:
        ...
class PolicyEvaluation:
    """
    Figures of one policy from the initial state (evaluate_policy).
    """
    def __repr__(self) -> str:
        ...
    @property
    def certainty_equivalent(self) -> float:
        """
        ln E[exp(lambda C)] / lambda at gamma; E[C] at gamma = 1; inf if infinite
        """
    @property
    def cost_variance(self) -> float:
        """
        Var[C] (cost units squared)
        """
    @property
    def expected_cost(self) -> float:
        """
        E[C] (cost units), penalties included
        """
    @property
    def goal_probability(self) -> float:
        """
        probability of reaching the goal
        """
class CostDistribution:
    """
    The distribution of a policy's accumulated cost, sorted by value (cost_distribution).
    """
    def __repr__(self) -> str:
        ...
    @property
    def dead_end_probabilities(self) -> list[float]:
        """
        their probabilities
        """
    @property
    def dead_end_probability(self) -> float:
        """
        mass absorbed in dead ends (included in values)
        """
    @property
    def dead_end_values(self) -> list[float]:
        """
        distinct costs accumulated on entering a dead end (the penalty not added), ascending
        """
    @property
    def goal_probabilities(self) -> list[float]:
        """
        their probabilities
        """
    @property
    def goal_values(self) -> list[float]:
        """
        distinct costs of the outcomes that reach the goal, ascending (cost units)
        """
    @property
    def probabilities(self) -> list[float]:
        """
        their probabilities
        """
    @property
    def truncated_mass(self) -> float:
        """
        mass still unabsorbed when the pass stopped
        """
    @property
    def values(self) -> list[float]:
        """
        distinct accumulated costs, ascending (cost units)
        """
def cost_distribution(mdp: ExplicitMdp, policy: collections.abc.Sequence[typing.SupportsInt | typing.SupportsIndex], options: SolveOptions, tail_mass: typing.SupportsFloat | typing.SupportsIndex = 1e-09, max_steps: typing.SupportsInt | typing.SupportsIndex = 1000000) -> CostDistribution:
    """
    The distribution of a policy's accumulated cost (a forward pass from the initial state).
    
    Parameters
    ----------
    mdp : ExplicitMdp
        The model.
    policy : list of int
        One local choice index per state, -1 where none.
    options : SolveOptions
        Dead-end mode and penalty (dead-end outcomes include D in penalty mode).
    tail_mass : float
        Stop when the unabsorbed probability mass is below this.
    max_steps : int
        Stop after this many steps.
    
    Returns
    -------
    CostDistribution
        Costs within 1e-9 (relative; absolute below 1) are merged.
    """
def evaluate_policy(mdp: ExplicitMdp, policy: collections.abc.Sequence[typing.SupportsInt | typing.SupportsIndex], gamma: typing.SupportsFloat | typing.SupportsIndex, options: SolveOptions) -> PolicyEvaluation:
    """
    Evaluate a fixed policy exactly (sparse linear solves per SCC of its Markov chain).
    
    Parameters
    ----------
    mdp : ExplicitMdp
        The model.
    policy : list of int
        One local choice index per state, -1 where none (a non-goal state with -1 is a dead end).
    gamma : float
        Risk parameter in (0, 1] of the certainty equivalent.
    options : SolveOptions
        Dead-end mode and penalty (its gamma is not used).
    
    Returns
    -------
    PolicyEvaluation
    
    Raises
    ------
    ValueError
        If the policy has the wrong size or an out-of-range choice.
    """
def max_goal_probability(mdp: ExplicitMdp, epsilon: typing.SupportsFloat | typing.SupportsIndex = 1e-12) -> MdpSolveResult:
    """
    The maximal goal probability per state and a policy attaining it (interval iteration).
    
    Parameters
    ----------
    mdp : ExplicitMdp
        The model.
    epsilon : float
        Bound on upper - lower at every state.
    
    Returns
    -------
    MdpSolveResult
        `value` holds the lower bounds of the goal probability; the policy figures are of the
        policy with zero penalty.
    """
@typing.overload
def solve_mdp(mdp: ExplicitMdp, options: SolveOptions) -> MdpSolveResult:
    """
    Solve an MDP for the criterion in `options` (topological value iteration with a sound bracket).
    
    Parameters
    ----------
    mdp : ExplicitMdp or PreparedMdp
        The model; a PreparedMdp reuses its per-model analyses (the first solve of a dead-end mode
        builds that mode's structure) and gives the same values and policy.
    options : SolveOptions
        gamma in (0, 1] (1: expected cost, else the exponential utility in log space), dead-end
        mode and penalty, epsilon (absolute, cost units), sweep and time limits.
    
    Returns
    -------
    MdpSolveResult
        Policy, values and bracket; feasible False (with min_feasible_gamma) when no finite-utility
        policy exists at gamma; stopped_by names a limit that stopped value iteration.
    
    Raises
    ------
    ValueError
        For invalid options or model, or an unbounded optimum (a cycle that gains reward forever).
    """
@typing.overload
def solve_mdp(mdp: PreparedMdp, options: SolveOptions) -> MdpSolveResult:
    """
    Solve an MDP for the criterion in `options` (topological value iteration with a sound bracket).
    
    Parameters
    ----------
    mdp : ExplicitMdp or PreparedMdp
        The model; a PreparedMdp reuses its per-model analyses (the first solve of a dead-end mode
        builds that mode's structure) and gives the same values and policy.
    options : SolveOptions
        gamma in (0, 1] (1: expected cost, else the exponential utility in log space), dead-end
        mode and penalty, epsilon (absolute, cost units), sweep and time limits.
    
    Returns
    -------
    MdpSolveResult
        Policy, values and bracket; feasible False (with min_feasible_gamma) when no finite-utility
        policy exists at gamma; stopped_by names a limit that stopped value iteration.
    
    Raises
    ------
    ValueError
        For invalid options or model, or an unbounded optimum (a cycle that gains reward forever).
    """
