"""
riskplan::ppddl: reading PPDDL 1.0 (ParseError naming file, line and column), grounding with relevance analysis, and the Planner that solves a grounded task for one gamma or sweeps many gammas into distinct candidate plans.
"""
from __future__ import annotations
import collections.abc
import riskplan._core.mdp
import typing
__all__: list[str] = ['CandidatePlan', 'CostModel', 'Diagnostic', 'GroundOptions', 'GroundProgress', 'GroundStats', 'GroundingBudgetExceeded', 'GroundingSizeExceeded', 'HeuristicKind', 'ParseBudgetExceeded', 'ParseError', 'ParseOptions', 'ParsedTask', 'PlanResult', 'Planner', 'PlannerOptions', 'SolveMethod', 'SweepResult', 'Timings', 'parse_files', 'parse_text', 'sample_gammas']
class ParseError(ValueError):
    """
    PPDDL that cannot be read: a syntax or semantic error, a missing or second domain or problem, or a file that cannot be read (a ValueError). str() is 'file:line:column: reason'.
    
    Attributes
    ----------
    file : str
        the file (or the name given to parse_text)
    line : int
        1-based line
    column : int
        1-based column, in bytes
    reason : str
        the message without the location
    """
    column: typing.ClassVar[int] = 0
    file: typing.ClassVar[str] = ''
    line: typing.ClassVar[int] = 0
    reason: typing.ClassVar[str] = ''
class GroundingBudgetExceeded(RuntimeError):
    """
    Grounding exceeded GroundOptions.time_limit_s or memory_limit_bytes (a RuntimeError); the message names the problem, the stage that was running and the ground actions instantiated so far.
    """
class ParseBudgetExceeded(GroundingBudgetExceeded):
    """
    Reading PPDDL files exceeded ParseOptions.time_limit_s (the grounding or search time limit that Planner.from_files passes on); a GroundingBudgetExceeded. The message names the file being read.
    """
class GroundingSizeExceeded(GroundingBudgetExceeded):
    """
    Grounding would instantiate more than GroundOptions.max_ground_actions ground actions (a GroundingBudgetExceeded); the message names the action schema, the estimate or count and the limit.
    """
class CostModel:
    """
    Where action costs come from (GroundOptions.costs).
    
    Members:
    
      from_file : costs from total-cost or reward effects (unit when none)
    
      unit : every action costs 1
    """
    __members__: typing.ClassVar[dict[str, CostModel]]
    from_file: typing.ClassVar[CostModel]
    unit: typing.ClassVar[CostModel]
    @typing.overload
    def __eq__(self, other: CostModel) -> bool:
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
    def __ne__(self, other: CostModel) -> bool:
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
class HeuristicKind:
    """
    The heuristic of heuristic search (PlannerOptions.heuristic).
    
    Members:
    
      zero : 0 everywhere (admissible)
    
      hmax : h_max (admissible)
    
      lmcut : LM-cut (admissible; the default)
    
      hadd : h_add (not admissible)
    
      ff : the FF relaxed-plan heuristic (not admissible)
    """
    __members__: typing.ClassVar[dict[str, HeuristicKind]]
    ff: typing.ClassVar[HeuristicKind]
    hadd: typing.ClassVar[HeuristicKind]
    hmax: typing.ClassVar[HeuristicKind]
    lmcut: typing.ClassVar[HeuristicKind]
    zero: typing.ClassVar[HeuristicKind]
    @typing.overload
    def __eq__(self, other: HeuristicKind) -> bool:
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
    def __ne__(self, other: HeuristicKind) -> bool:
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
class SolveMethod:
    """
    How a gamma is solved (PlannerOptions.method).
    
    Members:
    
      auto : one gamma: heuristic search unless it cannot be used; several: the explicit MDP when it is small
    
      explicit : always build the explicit MDP (StateLimitExceeded when too large)
    
      search : always heuristic search on the implicit model
    """
    __members__: typing.ClassVar[dict[str, SolveMethod]]
    auto: typing.ClassVar[SolveMethod]
    explicit: typing.ClassVar[SolveMethod]
    search: typing.ClassVar[SolveMethod]
    @typing.overload
    def __eq__(self, other: SolveMethod) -> bool:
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
    def __ne__(self, other: SolveMethod) -> bool:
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
class Diagnostic:
    """
    A non-fatal remark about sloppy PPDDL input that was read anyway.
    """
    def __repr__(self) -> str:
        ...
    def __str__(self) -> str:
        """
        'file:line:column: warning: message'
        """
    @property
    def column(self) -> int:
        """
        1-based column
        """
    @property
    def file(self) -> str:
        """
        the file
        """
    @property
    def line(self) -> int:
        """
        1-based line
        """
    @property
    def message(self) -> str:
        """
        the remark
        """
class ParsedTask:
    """
    A PPDDL domain and problem read from text.
    """
    def __repr__(self) -> str:
        ...
    def write_domain(self) -> str:
        """
        The domain as PPDDL text.
        """
    def write_problem(self) -> str:
        """
        The problem as PPDDL text.
        """
    @property
    def domain_name(self) -> str:
        """
        the domain's name
        """
    @property
    def problem_name(self) -> str:
        """
        the problem's name
        """
    @property
    def warnings(self) -> list[Diagnostic]:
        """
        Diagnostic list of sloppy input read anyway
        """
class GroundProgress:
    """
    Figures of a running grounding (GroundOptions.progress).
    """
    def __repr__(self) -> str:
        ...
    @property
    def elapsed_s(self) -> float:
        """
        wall-clock seconds since grounding started
        """
    @property
    def ground_actions(self) -> int:
        """
        ground actions instantiated so far
        """
    @property
    def stage(self) -> str:
        """
        e.g. 'instantiating the actions'
        """
class ParseOptions:
    """
    Options of reading PPDDL files.
    """
    def __init__(self) -> None:
        """
        The defaults: files up to 256 MiB.
        """
    def __repr__(self) -> str:
        ...
    @property
    def max_file_bytes(self) -> int:
        """
        largest PPDDL file read, in bytes (0: none; default 268435456, 256 MiB); a larger one is a ParseError naming the file
        """
    @max_file_bytes.setter
    def max_file_bytes(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def time_limit_s(self) -> float:
        """
        wall-clock budget of reading in seconds (0: none; Planner.from_files then passes on the grounding or search budget); ParseBudgetExceeded beyond
        """
    @time_limit_s.setter
    def time_limit_s(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
class GroundOptions:
    """
    Options of grounding.
    """
    def __init__(self) -> None:
        """
        The defaults: 2,000,000 states, relevance analysis, costs from the file, at most 20,000,000 ground actions, no time or memory budget.
        """
    def __repr__(self) -> str:
        ...
    def validate(self) -> None:
        """
        Raise ValueError naming a bad field.
        """
    @property
    def costs(self) -> CostModel:
        """
        where action costs come from (CostModel)
        """
    @costs.setter
    def costs(self, arg0: CostModel) -> None:
        ...
    @property
    def max_ground_actions(self) -> int:
        """
        largest number of ground actions (0: none; default 20,000,000), checked before a schema is enumerated and while it is; GroundingSizeExceeded beyond
        """
    @max_ground_actions.setter
    def max_ground_actions(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def memory_limit_bytes(self) -> int:
        """
        memory budget of grounding in bytes (0: none, else at least 1 MiB), checked against an estimate of the ground actions and compiled model; GroundingBudgetExceeded beyond
        """
    @memory_limit_bytes.setter
    def memory_limit_bytes(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def progress(self) -> collections.abc.Callable[[GroundProgress], None] | None:
        """
        callable(GroundProgress), called about every progress_interval_s seconds of a running grounding (None: never); an exception it raises aborts grounding
        """
    @progress.setter
    def progress(self, arg1: collections.abc.Callable[[GroundProgress], None] | None) -> None:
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
    def relevance_analysis(self) -> bool:
        """
        drop atoms nothing reads and actions that then cannot change the state
        """
    @relevance_analysis.setter
    def relevance_analysis(self, arg0: bool) -> None:
        ...
    @property
    def state_limit(self) -> int:
        """
        state limit of explicit builds
        """
    @state_limit.setter
    def state_limit(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def time_limit_s(self) -> float:
        """
        wall-clock budget of grounding in seconds (0: none); GroundingBudgetExceeded beyond
        """
    @time_limit_s.setter
    def time_limit_s(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def time_spent_s(self) -> float:
        """
        seconds of time_limit_s already spent before grounding (reading the files), >= 0
        """
    @time_spent_s.setter
    def time_spent_s(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
class GroundStats:
    """
    What grounding found.
    """
    def __repr__(self) -> str:
        ...
    @property
    def atoms(self) -> int:
        """
        non-constant ground atoms reachable from the initial state
        """
    @property
    def estimated_bytes(self) -> int:
        """
        the final estimate of grounding's memory (bytes; what memory_limit_bytes is checked against)
        """
    @property
    def goal_reward(self) -> float:
        """
        (:goal-reward r), not part of any transition cost
        """
    @property
    def ground_actions(self) -> int:
        """
        ground actions that pass static checks and are reachable
        """
    @property
    def relevant_actions(self) -> int:
        """
        ground actions kept in the model
        """
    @property
    def relevant_atoms(self) -> int:
        """
        atoms kept in the state vector
        """
    @property
    def unit_costs(self) -> bool:
        """
        every action costs 1 (CostModel.unit or no cost in the file)
        """
class PlannerOptions:
    """
    Options of the Planner: grounding, criterion, search, method.
    """
    def __init__(self) -> None:
        """
        The defaults: automatic method, LM-cut, all cores.
        """
    def __repr__(self) -> str:
        ...
    def validate(self) -> None:
        """
        Raise ValueError naming a bad field.
        """
    @property
    def ground(self) -> GroundOptions:
        """
        grounding options (GroundOptions)
        """
    @ground.setter
    def ground(self, arg0: GroundOptions) -> None:
        ...
    @property
    def heuristic(self) -> HeuristicKind:
        """
        heuristic of search (HeuristicKind)
        """
    @heuristic.setter
    def heuristic(self, arg0: HeuristicKind) -> None:
        ...
    @property
    def max_plan_length(self) -> int:
        """
        cap on the nominal action sequence
        """
    @max_plan_length.setter
    def max_plan_length(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def method(self) -> SolveMethod:
        """
        explicit, search or automatic (SolveMethod)
        """
    @method.setter
    def method(self, arg0: SolveMethod) -> None:
        ...
    @property
    def parse(self) -> ParseOptions:
        """
        reading the files (ParseOptions; Planner.from_files)
        """
    @parse.setter
    def parse(self, arg0: ParseOptions) -> None:
        ...
    @property
    def search(self) -> riskplan._core.mdp.SearchOptions:
        """
        heuristic-search options (SearchOptions)
        """
    @search.setter
    def search(self, arg0: riskplan._core.mdp.SearchOptions) -> None:
        ...
    @property
    def solve(self) -> riskplan._core.mdp.SolveOptions:
        """
        criterion options (SolveOptions; gamma is set per call)
        """
    @solve.setter
    def solve(self, arg0: riskplan._core.mdp.SolveOptions) -> None:
        ...
    @property
    def threads(self) -> int:
        """
        threads for sweeps on explicit models (0: all cores)
        """
    @threads.setter
    def threads(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
class Timings:
    """
    Wall-clock seconds spent in each stage.
    """
    def __repr__(self) -> str:
        ...
    @property
    def ground_s(self) -> float:
        """
        grounding (s)
        """
    @property
    def parse_s(self) -> float:
        """
        reading the PPDDL (s)
        """
    @property
    def solve_s(self) -> float:
        """
        solving (s; a sweep's is the wall time of all its solves)
        """
class PlanResult:
    """
    The result of solving one gamma: the policy (as the Markov chain it induces from the initial state), its nominal action sequence and its risk figures.
    """
    def __repr__(self) -> str:
        ...
    @property
    def actions(self) -> int:
        """
        explicit: state-action pairs; search: states expanded
        """
    @property
    def certainty_equivalent(self) -> float:
        """
        ln E[gamma^-C] / -ln gamma (cost units); the expected cost at gamma = 1
        """
    @property
    def chain(self) -> riskplan._core.mdp.ExplicitMdp:
        """
        the policy's Markov chain (ExplicitMdp, one choice per state)
        """
    @property
    def chain_states(self) -> list[int]:
        """
        model state id of each chain state
        """
    @property
    def cost_variance(self) -> float:
        """
        of the policy (cost units squared)
        """
    @property
    def estimate(self) -> riskplan._core.mdp.RolloutEstimate:
        """
        anytime search stops: Monte Carlo figures (runs = 0: none)
        """
    @property
    def expected_cost(self) -> float:
        """
        of the policy (cost units; includes the dead-end penalty in penalty mode)
        """
    @property
    def explicit_model(self) -> bool:
        """
        solved on the explicit MDP (else by search)
        """
    @property
    def feasible(self) -> bool:
        """
        False when no finite-utility policy exists at gamma
        """
    @property
    def gamma(self) -> float:
        """
        the risk parameter solved
        """
    @property
    def goal_probability(self) -> float:
        """
        of the policy from the initial state
        """
    @property
    def lower_bound(self) -> float:
        """
        sound lower bound of the optimal objective at the start
        """
    @property
    def message(self) -> str:
        """
        why infeasible, what holds for a stopped solve, or empty
        """
    @property
    def min_feasible_gamma(self) -> float | None:
        """
        when infeasible and found, else None
        """
    @property
    def plan(self) -> list[str]:
        """
        nominal action sequence (most likely outcomes)
        """
    @property
    def states(self) -> int:
        """
        explicit: reachable states; search: states generated
        """
    @property
    def status(self) -> riskplan._core.mdp.SearchStatus:
        """
        how far the result is established (SearchStatus)
        """
    @property
    def stopped_by(self) -> riskplan._core.mdp.StopReason:
        """
        the budget that stopped the solve (StopReason.none: it completed)
        """
    @property
    def timings(self) -> Timings:
        """
        seconds per stage (Timings)
        """
    @property
    def transitions(self) -> int:
        """
        explicit: transitions; search: transition updates
        """
    @property
    def undetermined_chain_states(self) -> int:
        """
        chain states where the incumbent's action was never determined (0: the chain is complete)
        """
    @property
    def upper_bound(self) -> float:
        """
        sound upper bound (inf when unknown)
        """
class CandidatePlan:
    """
    A distinct policy found by a sweep, with the gamma values that produced it.
    """
    def __repr__(self) -> str:
        ...
    @property
    def certainty_equivalents(self) -> list[float]:
        """
        at each of gammas (cost units)
        """
    @property
    def chain(self) -> riskplan._core.mdp.ExplicitMdp:
        """
        the policy's Markov chain (ExplicitMdp, one choice per state), as PlanResult.chain
        """
    @property
    def cost_variance(self) -> float:
        """
        of the policy (cost units squared)
        """
    @property
    def expected_cost(self) -> float:
        """
        of the policy (cost units)
        """
    @property
    def explicit_model(self) -> bool:
        """
        solved on the explicit MDP (else by search)
        """
    @property
    def gammas(self) -> list[float]:
        """
        the gamma values that gave it, ascending
        """
    @property
    def goal_probability(self) -> float:
        """
        of the policy
        """
    @property
    def id(self) -> str:
        """
        'P1', 'P2', ... in order of expected cost
        """
    @property
    def plan(self) -> list[str]:
        """
        nominal action sequence
        """
    @property
    def policy_states(self) -> int:
        """
        states the policy reaches
        """
class SweepResult:
    """
    The distinct candidate plans of a gamma sweep.
    """
    def __repr__(self) -> str:
        ...
    @property
    def candidates(self) -> list[CandidatePlan]:
        """
        CandidatePlan list, by expected cost
        """
    @property
    def infeasible_gammas(self) -> list[float]:
        """
        gamma values with no finite-utility policy
        """
    @property
    def timings(self) -> Timings:
        """
        seconds per stage; solve_s sums all gammas
        """
class Planner:
    """
    A grounded PPDDL task that answers solve and sweep queries.
    """
    @staticmethod
    def from_files(paths: collections.abc.Sequence[str], options: PlannerOptions = ...) -> Planner:
        """
        Parse and ground PPDDL files (parse time is recorded in setup_timings).
        
        Parameters
        ----------
        paths : list of str
            One domain and one problem between them.
        options : PlannerOptions
            Grounding, criterion, search and method.
        
        Returns
        -------
        Planner
        
        Raises
        ------
        ParseError
            For PPDDL that cannot be read.
        GroundingBudgetExceeded
            When grounding exceeds its time or memory budget.
        """
    def __init__(self, task: ParsedTask, options: PlannerOptions = ...) -> None:
        """
        Ground a parsed task.
        
        Parameters
        ----------
        task : ParsedTask
            The domain and problem.
        options : PlannerOptions
            Grounding, criterion, search and method.
        
        Raises
        ------
        ValueError
            For bad options or models.
        GroundingBudgetExceeded
            When grounding exceeds its time or memory budget.
        """
    def __repr__(self) -> str:
        ...
    def explicit_mdp(self) -> riskplan._core.mdp.ExplicitMdp | None:
        """
        The explicit MDP, built on first use (None when the reachable space exceeds the state limit).
        """
    def set_build_progress(self, progress: collections.abc.Callable[[riskplan._core.mdp.BuildProgress], None] | None, interval_s: typing.SupportsFloat | typing.SupportsIndex = 1.0) -> None:
        """
        Report the progress of explicit builds.
        
        Parameters
        ----------
        progress : callable(BuildProgress) or None
            Called about every interval_s seconds while an explicit model is built; an exception it
            raises aborts the solve. None: no reports.
        interval_s : float
            Seconds between reports, > 0 (ValueError otherwise).
        """
    def set_method(self, method: SolveMethod) -> None:
        """
        Choose how gammas are solved.
        
        Parameters
        ----------
        method : SolveMethod
            explicit, search or automatic
        """
    def set_search_options(self, options: riskplan._core.mdp.SearchOptions) -> None:
        """
        Replace the heuristic-search options.
        
        Parameters
        ----------
        options : SearchOptions
            algorithm, limits, time budget
        """
    def set_solve_options(self, options: riskplan._core.mdp.SolveOptions) -> None:
        """
        Replace the solve options (the grounding is kept).
        
        Parameters
        ----------
        options : SolveOptions
            the criterion (its gamma is set per call)
        
        Raises
        ------
        ValueError
            For bad options.
        """
    def solve(self, gamma: typing.SupportsFloat | typing.SupportsIndex) -> PlanResult:
        """
        Solve one risk parameter.
        
        Parameters
        ----------
        gamma : float
            In (0, 1]; 1 is expected cost.
        
        Returns
        -------
        PlanResult
        
        Raises
        ------
        SearchBudgetExceeded
            When a search without SearchOptions.anytime exceeds its budget.
        StateLimitExceeded
            When the model is too large for the method.
        """
    def sweep(self, gammas: collections.abc.Sequence[typing.SupportsFloat | typing.SupportsIndex]) -> SweepResult:
        """
        Solve every gamma and group equal policies into candidate plans.
        
        Parameters
        ----------
        gammas : list of float
            Each in (0, 1].
        
        Returns
        -------
        SweepResult
        
        Raises
        ------
        SearchBudgetExceeded
            When a search exceeds its budget (candidates need complete policies: anytime does not apply).
        StateLimitExceeded
            When the model is too large for the method.
        """
    @property
    def options(self) -> PlannerOptions:
        """
        the PlannerOptions (a copy)
        """
    @property
    def setup_timings(self) -> Timings:
        """
        parse and ground time (Timings; solve_s is 0)
        """
    @property
    def stats(self) -> GroundStats:
        """
        what grounding found (GroundStats)
        """
    @property
    def task(self) -> ParsedTask:
        """
        the ParsedTask
        """
def parse_files(paths: collections.abc.Sequence[str], options: ParseOptions = ...) -> ParsedTask:
    """
    Read and check one domain and one problem held between PPDDL files.
    
    Parameters
    ----------
    paths : list of str
        The files (a file may hold both, in either order, or only one of them).
    options : ParseOptions
        The file size limit.
    
    Returns
    -------
    ParsedTask
    
    Raises
    ------
    ParseError
        With file, line and column, for syntax and semantic errors, a missing or second domain or
        problem, a problem naming another domain, names that are not UTF-8, and files that cannot
        be read, are not regular files or are over options.max_file_bytes.
    """
def parse_text(text: str, name: str = '<text>') -> ParsedTask:
    """
    Read and check a domain and a problem from one PPDDL text in memory.
    
    Parameters
    ----------
    text : str
        PPDDL holding both the domain and the problem.
    name : str
        The name error locations give for the text.
    
    Returns
    -------
    ParsedTask
    
    Raises
    ------
    ParseError
        As parse_files.
    """
def sample_gammas(n: typing.SupportsInt | typing.SupportsIndex, lo: typing.SupportsFloat | typing.SupportsIndex, hi: typing.SupportsFloat | typing.SupportsIndex, seed: typing.SupportsInt | typing.SupportsIndex) -> list[float]:
    """
    Values uniform in [lo, hi) from a seed (SplitMix64, identical on every platform).
    
    Parameters
    ----------
    n : int
        How many.
    lo, hi : float
        The range.
    seed : int
        The seed.
    
    Returns
    -------
    list of float
    """
