// Bindings of riskplan::mdp into riskplan._core.mdp: explicit MDPs (arrays shared with NumPy), the
// solvers' options and results, heuristic search's options, progress and estimates, and the
// budget exceptions.
#include <pybind11/functional.h>
#include <pybind11/stl.h>

#include <limits>
#include <sstream>

#include "bindings.hpp"
#include "riskplan/mdp/build.hpp"
#include "riskplan/mdp/drn.hpp"
#include "riskplan/mdp/evaluate.hpp"
#include "riskplan/mdp/explicit_mdp.hpp"
#include "riskplan/mdp/search.hpp"
#include "riskplan/mdp/solve.hpp"
#include "riskplan/mdp/stop.hpp"

namespace riskplan::bindings {
namespace {

using namespace riskplan::mdp;

template <typename T>
py::array_t<T> vector_view(const std::vector<T>& v, py::handle owner) {
  return readonly_view<T>({static_cast<py::ssize_t>(v.size())}, v.data(), owner);
}

py::tuple interval(const ConfidenceInterval& c) { return py::make_tuple(c.low, c.high); }

void declare_exceptions(py::module_& m) {
  // Both carry the budget that stopped them as .stopped_by (StopReason's snake_case name);
  // SearchBudgetExceeded also .lower_bound and .states_expanded.
  static py::exception<StateLimitExceeded> state_limit_exceeded(m, "StateLimitExceeded", PyExc_RuntimeError);
  static py::exception<SearchBudgetExceeded> search_budget_exceeded(m, "SearchBudgetExceeded", PyExc_RuntimeError);
  set_doc(state_limit_exceeded,
          "More states are reachable than a state limit allows, or the explicit model would outgrow its memory or "
          "time budget first (a RuntimeError).\n\nAttributes\n----------\nstopped_by : str\n    the budget that "
          "stopped the exploration: 'state_limit', 'memory_limit' or 'time_limit' (StopReason names)");
  set_doc(search_budget_exceeded,
          "A search without SearchOptions.anytime exceeded its time_limit_s or expansion_limit (a RuntimeError).\n\n"
          "Attributes\n----------\nstopped_by : str\n    'time_limit' or 'expansion_limit' (StopReason names)\n"
          "lower_bound : float\n    a sound lower bound on the optimum at the initial state (criterion units)\n"
          "states_expanded : int\n    states the search had expanded");
  state_limit_exceeded.attr("stopped_by") = std::string(to_string(StopReason::StateLimit));  // raised from Python
  search_budget_exceeded.attr("stopped_by") = py::none();
  search_budget_exceeded.attr("lower_bound") = -std::numeric_limits<double>::infinity();  // trivially sound
  search_budget_exceeded.attr("states_expanded") = 0;
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const SearchBudgetExceeded& e) {
      py::object err = py::reinterpret_borrow<py::object>(search_budget_exceeded.ptr())(e.what());
      err.attr("stopped_by") = std::string(to_string(e.stopped_by));
      err.attr("lower_bound") = e.lower_bound;
      err.attr("states_expanded") = e.states_expanded;
      PyErr_SetObject(search_budget_exceeded.ptr(), err.ptr());
    } catch (const StateLimitExceeded& e) {
      py::object err = py::reinterpret_borrow<py::object>(state_limit_exceeded.ptr())(e.what());
      err.attr("stopped_by") = std::string(to_string(e.stopped_by()));
      PyErr_SetObject(state_limit_exceeded.ptr(), err.ptr());
    }
  });
}

void declare_enums(py::module_& m) {
  py::enum_<StopReason> stop_reason(m, "StopReason",
                                    "Why a budgeted computation (a search, an explicit solve or build) stopped before it "
                                    "finished; `none` when it completed. The names are the snake_case strings that "
                                    "Solution.stopped_by and the JSON output give.");
  auto stop_value = [&](StopReason r, const char* doc) { stop_reason.value(std::string(to_string(r)).c_str(), r, doc); };
  stop_value(StopReason::None, "not stopped: the computation finished");
  stop_value(StopReason::TimeLimit, "its wall-clock limit (time_limit_s)");
  stop_value(StopReason::ExpansionLimit, "a search's expansion limit");
  stop_value(StopReason::SweepLimit, "an explicit solve's sweep limit (max_sweeps)");
  stop_value(StopReason::StateLimit, "a state limit (the explicit model or the search's envelope)");
  stop_value(StopReason::MemoryLimit, "a memory limit");

  py::enum_<DeadEndMode>(m, "DeadEndMode", "How states from which the goal is unreachable are treated.")
      .value("penalty", DeadEndMode::Penalty, "entering such a state costs the finite dead-end penalty D")
      .value("maxprob", DeadEndMode::MaxProb, "maximise goal probability first, then the risk criterion");
  py::enum_<SearchAlgorithm>(m, "SearchAlgorithm", "The heuristic search algorithm (SearchOptions.algorithm).")
      .value("ilao", SearchAlgorithm::ILao, "improved LAO* (deterministic)")
      .value("lrtdp", SearchAlgorithm::Lrtdp, "labelled RTDP (outcomes sampled from SearchOptions.seed)");
  py::enum_<SearchPhase>(m, "SearchPhase", "What a running search is doing when it reports (SearchProgress.phase).")
      .value("search", SearchPhase::Search, "growing and verifying the envelope")
      .value("completion", SearchPhase::Completion,
             "after an anytime stop: bounding the optimum and completing the incumbent's closure by the lookahead")
      .value("rollouts", SearchPhase::Rollouts, "choosing the runs' policy and the Monte Carlo runs");
  py::enum_<SearchStatus>(m, "SearchStatus", "How far a result is established.")
      .value("solved", SearchStatus::Solved, "certified within epsilon")
      .value("bounded", SearchStatus::Bounded, "sound bracket with a gap; the policy's figures exact")
      .value("estimated", SearchStatus::Estimated, "upper bound unknown; Monte Carlo estimates of the policy")
      .value("unevaluated", SearchStatus::Unevaluated, "upper bound unknown, no estimate: only the lower bound");
}

void declare_classes(py::module_& m) {
  py::class_<SolveOptions>(m, "SolveOptions", "Options of the risk-sensitive MDP solvers (solve_mdp, evaluate_policy).");
  py::class_<BuildProgress>(m, "BuildProgress", "Figures of a running explicit build (Planner.set_build_progress).");
  py::class_<SearchProgress>(m, "SearchProgress", "Figures of a running search (SearchOptions.progress).");
  py::class_<SearchOptions>(m, "SearchOptions", "Options of heuristic search on implicit models.");
  py::class_<RolloutEstimate>(m, "RolloutEstimate",
                              "Monte Carlo figures of an anytime incumbent; intervals are (low, high) at `confidence`.");
  py::class_<ExplicitMdp>(m, "ExplicitMdp",
                          "An explicit MDP in CSR form with row groups: choice c of state s is the global choice "
                          "state_begin[s] + c; its transitions are choice_begin[k] to choice_begin[k + 1] in target, "
                          "probability and cost. Array properties are read-only NumPy views of the C++ storage (no "
                          "copy).");
  py::class_<SolveResult>(m, "MdpSolveResult", "The result of solve_mdp or max_goal_probability (C++ SolveResult).");
  py::class_<PreparedMdp>(m, "PreparedMdp",
                          "An explicit MDP analysed once for many solves (a gamma sweep, several epsilons): "
                          "validation, dead ends, SCCs, block structure and the model renumbered in solve order. "
                          "solve_mdp(prepared, options) gives the same values and policy as solve_mdp(mdp, options); "
                          "its transition_updates count only the per-solve work. Keeps the MDP alive; the MDP must "
                          "not change while it is in use.");
  py::class_<PolicyEvaluation>(m, "PolicyEvaluation", "Figures of one policy from the initial state (evaluate_policy).");
  py::class_<CostDistribution>(m, "CostDistribution",
                               "The distribution of a policy's accumulated cost, sorted by value (cost_distribution).");
}

void define_progress(py::module_& m) {
  registered<BuildProgress>(m, "BuildProgress")
      .def_readonly("elapsed_s", &BuildProgress::elapsed_s, "wall-clock seconds since the build started")
      .def_readonly("states_built", &BuildProgress::states_built, "states whose choices are in the model")
      .def_readonly("states_discovered", &BuildProgress::states_discovered, "states reached (built, or waiting to be)")
      .def_readonly("transitions", &BuildProgress::transitions, "transitions so far")
      .def("__repr__", [](const BuildProgress& p) {
        return "<BuildProgress elapsed_s=" + num(p.elapsed_s, 4) + " states_built=" + std::to_string(p.states_built) +
               " states_discovered=" + std::to_string(p.states_discovered) + " transitions=" +
               std::to_string(p.transitions) + ">";
      });

  registered<SearchProgress>(m, "SearchProgress")
      .def_readonly("phase", &SearchProgress::phase, "what the search is doing (SearchPhase)")
      .def_readonly("lookahead_expansions", &SearchProgress::lookahead_expansions,
                    "states the lookahead has expanded since the stop (0 in the search phase)")
      .def_readonly("runs_done", &SearchProgress::runs_done, "rollouts phase: runs finished so far")
      .def_readonly("runs_requested", &SearchProgress::runs_requested, "rollouts phase: SearchOptions.rollouts")
      .def_readonly("elapsed_s", &SearchProgress::elapsed_s, "wall-clock seconds since the search started")
      .def_readonly("states_expanded", &SearchProgress::states_expanded, "states expanded so far")
      .def_readonly("states_generated", &SearchProgress::states_generated, "states generated so far")
      .def_readonly("lower_bound", &SearchProgress::lower_bound,
                    "the search's value at the initial state so far: a lower bound on the optimum, except where "
                    "states valued above the dead-end penalty are dead ends not recognised yet (the result's "
                    "lower_bound accounts for those)")
      .def("__repr__", [](const SearchProgress& p) {
        return "<SearchProgress phase=" + py::str(py::cast(p.phase).attr("name")).cast<std::string>() +
               " elapsed_s=" + num(p.elapsed_s, 4) + " states_expanded=" + std::to_string(p.states_expanded) +
               " lower_bound=" + num(p.lower_bound) + ">";
      });
}

void define_options(py::module_& m) {
  registered<SolveOptions>(m, "SolveOptions")
      .def(py::init<>(), "The defaults: gamma 1 (expected cost), penalty dead ends with D = 1000, epsilon 1e-9.")
      .def_readwrite("gamma", &SolveOptions::gamma, "risk parameter in (0, 1]; 1 is expected cost")
      .def_readwrite("dead_ends", &SolveOptions::dead_ends, "how dead ends are treated (DeadEndMode)")
      .def_readwrite("dead_end_penalty", &SolveOptions::dead_end_penalty, "cost D of entering a dead end (cost units)")
      .def_readwrite("epsilon", &SolveOptions::epsilon,
                     "bound on the absolute error of reported values (cost units; certainty-equivalent units for "
                     "gamma < 1)")
      .def_readwrite("max_sweeps", &SolveOptions::max_sweeps, "value-iteration sweep limit (StopReason.sweep_limit)")
      .def_readwrite("time_limit_s", &SolveOptions::time_limit_s,
                     "wall-clock budget of value iteration in seconds (0: none); the bracket reached so far stays sound")
      .def_readwrite("find_min_gamma", &SolveOptions::find_min_gamma,
                     "when infeasible, bisect for the smallest feasible gamma")
      .def("validate", &SolveOptions::validate, "Raise ValueError naming a bad field.")
      .def("__repr__", [](py::object self) { return fields_repr(self); });

  registered<SearchOptions>(m, "SearchOptions")
      .def(py::init<>(), "The defaults: ILAO*, 5,000,000 states, epsilon 1e-6, no budget, not anytime.")
      .def_property("progress", &progress_get<SearchOptions, SearchProgress>, &progress_set<SearchOptions, SearchProgress>,
                    "callable(SearchProgress), called about every progress_interval_s seconds of a running "
                    "search (None: never); an exception it raises aborts the search")
      .def_readwrite("progress_interval_s", &SearchOptions::progress_interval_s,
                     "seconds between progress reports, > 0 when progress is set")
      .def_readwrite("algorithm", &SearchOptions::algorithm, "ILAO* or LRTDP (SearchAlgorithm)")
      .def_readwrite("state_limit", &SearchOptions::state_limit,
                     "maximum number of expanded states (StateLimitExceeded beyond)")
      .def_readwrite("seed", &SearchOptions::seed, "seed of LRTDP's outcome sampling and of the anytime rollouts")
      .def_readwrite("epsilon", &SearchOptions::epsilon, "Bellman residual (cost units) of the search phase")
      .def_readwrite("time_limit_s", &SearchOptions::time_limit_s, "wall-clock budget in seconds (0: none)")
      .def_readwrite("time_spent_s", &SearchOptions::time_spent_s,
                     "seconds of time_limit_s already spent before the search (a caller's setup), >= 0")
      .def_readwrite("deep_passes", &SearchOptions::deep_passes,
                     "ILAO*: a pass goes on into the greedy successors of a state whose backup did not raise its value")
      .def_readwrite("expansion_limit", &SearchOptions::expansion_limit,
                     "deterministic budget: stop before expanding more states than this (0: none)")
      .def_readwrite("anytime", &SearchOptions::anytime,
                     "at a budget, return the incumbent (True) instead of raising SearchBudgetExceeded")
      .def_readwrite("rollouts", &SearchOptions::rollouts, "Monte Carlo runs of the incumbent at an anytime stop (0: none)")
      .def_readwrite("rollout_horizon", &SearchOptions::rollout_horizon, "steps per run (a longer run is truncated)")
      .def_readwrite("completion_limit", &SearchOptions::completion_limit,
                     "states the lookahead may decide to complete the incumbent's closure (0: none)")
      .def_readwrite("incumbent_time_limit_s", &SearchOptions::incumbent_time_limit_s,
                     "wall-clock budget in seconds of closure completion and rollouts after a stop (0: none)")
      .def_readwrite("replan", &SearchOptions::replan,
                     "at an estimated stop, estimate determinization replanning where the greedy incumbent's nominal path misses the goal")
      .def_readwrite("replan_expansion_limit", &SearchOptions::replan_expansion_limit,
                     "states one replanning search may expand before the run takes the greedy action")
      .def_readwrite("replan_symmetry", &SearchOptions::replan_symmetry,
                     "replanning searches keep one state per orbit of interchangeable objects")
      .def_readwrite("replan_likely_ratio", &SearchOptions::replan_likely_ratio,
                     "in [0, 1]: replanning searches first use only the outcomes at least this likely relative to their "
                     "action's most likely state-changing outcome, all outcomes where that finds no plan (0: all at once)")
      .def("validate", &SearchOptions::validate, "Raise ValueError naming a bad field.")
      .def("__repr__", [](py::object self) { return fields_repr(self); });
}

void define_results(py::module_& m) {
  registered<RolloutEstimate>(m, "RolloutEstimate")
      .def_readonly("runs", &RolloutEstimate::runs, "completed runs (0: no estimate)")
      .def_readonly("requested", &RolloutEstimate::requested, "runs asked for (SearchOptions.rollouts)")
      .def_readonly("horizon", &RolloutEstimate::horizon, "steps per run (SearchOptions.rollout_horizon)")
      .def_readonly("seed", &RolloutEstimate::seed, "seed of the runs (SearchOptions.seed)")
      .def_readonly("confidence", &RolloutEstimate::confidence, "confidence level of the intervals")
      .def_readonly("goal_runs", &RolloutEstimate::goal_runs, "runs that reached the goal")
      .def_readonly("dead_end_runs", &RolloutEstimate::dead_end_runs, "runs that entered a dead end")
      .def_readonly("truncated_runs", &RolloutEstimate::truncated_runs, "runs cut at the horizon")
      .def_readonly("runs_leaving_envelope", &RolloutEstimate::runs_leaving_envelope,
                    "runs that visited a state not expanded when the search stopped")
      .def_readonly("online_expansions", &RolloutEstimate::online_expansions,
                    "states the lookahead expanded (rollouts and nominal path)")
      .def_readonly("time_limited", &RolloutEstimate::time_limited, "incumbent_time_limit_s stopped the runs early")
      .def_readonly("state_limited", &RolloutEstimate::state_limited,
                    "the state limit stopped the on-the-fly expansion (runs so far kept)")
      .def_readonly("policy", &RolloutEstimate::policy, "'greedy' (the incumbent) or 'replan' (determinization replanning)")
      .def_readonly("greedy_nominal_reaches_goal", &RolloutEstimate::greedy_nominal_reaches_goal,
                    "whether the greedy incumbent's nominal path (most likely outcomes) reaches the goal")
      .def_readonly("replans", &RolloutEstimate::replans, "replanning searches run")
      .def_readonly("replans_failed", &RolloutEstimate::replans_failed,
                    "replanning searches that found no plan within SearchOptions.replan_expansion_limit")
      .def_readonly("replan_joins", &RolloutEstimate::replan_joins,
                    "replanning searches that ended on a state of a plan found before (and follow its rest)")
      .def_readonly("replan_symmetric_skips", &RolloutEstimate::replan_symmetric_skips,
                    "successors the replanning searches left out as symmetric to a state they had")
      .def_readonly("replan_fallbacks", &RolloutEstimate::replan_fallbacks,
                    "replanning searches whose likely-outcome phase found no plan (the all-outcome one was searched)")
      .def_readonly("replan_resumes", &RolloutEstimate::replan_resumes,
                    "off-plan steps that followed the rest of a plan found earlier instead of searching again")
      .def_readonly("goal_probability", &RolloutEstimate::goal_probability, "share of runs that reached the goal")
      .def_property_readonly("goal_probability_ci", [](const RolloutEstimate& e) { return interval(e.goal_probability_ci); },
                             "(low, high) Wilson score interval of the goal probability")
      .def_readonly("expected_cost", &RolloutEstimate::expected_cost,
                    "mean run cost (cost units; D for dead-end and truncated runs included)")
      .def_property_readonly("expected_cost_ci", [](const RolloutEstimate& e) { return interval(e.expected_cost_ci); },
                             "(low, high) Student's t interval of the expected cost")
      .def_readonly("cost_std", &RolloutEstimate::cost_std, "sample standard deviation of the run cost")
      .def_readonly("certainty_equivalent", &RolloutEstimate::certainty_equivalent,
                    "ln mean(exp(lambda C)) / lambda (the expected cost at gamma = 1)")
      .def_property_readonly("certainty_equivalent_ci",
                             [](const RolloutEstimate& e) { return interval(e.certainty_equivalent_ci); },
                             "(low, high) interval of the certainty equivalent")
      .def("__repr__", [](const RolloutEstimate& e) {
        return "<RolloutEstimate policy=" + quoted(e.policy) + " runs=" + std::to_string(e.runs) + "/" +
               std::to_string(e.requested) + " goal_probability=" + num(e.goal_probability, 4) +
               " expected_cost=" + num(e.expected_cost) + " certainty_equivalent=" + num(e.certainty_equivalent) + ">";
      });

  registered<SolveResult>(m, "MdpSolveResult")
      .def_readonly("feasible", &SolveResult::feasible, "False when no finite-utility policy exists at this gamma")
      .def_readonly("message", &SolveResult::message, "what holds (remarks of the solver), or empty")
      .def_readonly("stopped_by", &SolveResult::stopped_by,
                    "the budget that stopped value iteration before its bracket closed (StopReason.none: it closed)")
      .def_readonly("policy", &SolveResult::policy, "local choice index per state, -1 for goal, dead end or none")
      .def_readonly("value", &SolveResult::value,
                    "objective per state: expected cost (gamma = 1) or certainty equivalent; inf where infinite")
      .def_readonly("value_at_initial", &SolveResult::value_at_initial, "the objective at the initial state")
      .def_readonly("lower_bound", &SolveResult::lower_bound, "sound lower bound at the initial state")
      .def_readonly("upper_bound", &SolveResult::upper_bound, "sound upper bound at the initial state (the policy's value)")
      .def_readonly("goal_probability", &SolveResult::goal_probability, "of the returned policy from the initial state")
      .def_readonly("expected_cost", &SolveResult::expected_cost, "of the returned policy (cost units)")
      .def_readonly("cost_variance", &SolveResult::cost_variance, "of the returned policy (cost units squared)")
      .def_readonly("certainty_equivalent", &SolveResult::certainty_equivalent, "of the returned policy at the gamma solved")
      .def_readonly("min_feasible_gamma", &SolveResult::min_feasible_gamma,
                    "when infeasible: the smallest feasible gamma found, else None")
      .def_readonly("sweeps", &SolveResult::sweeps, "value-iteration sweeps over SCCs, summed")
      .def_readonly("transition_updates", &SolveResult::transition_updates, "transitions processed by Bellman updates")
      .def_readonly("sweep_updates", &SolveResult::sweep_updates, "of transition_updates: those of the sweeps")
      .def_readonly("sweep_seconds", &SolveResult::sweep_seconds, "time spent in the sweeps (s)")
      .def("__repr__", [](const SolveResult& r) {
        return std::string("<MdpSolveResult feasible=") + boolean(r.feasible) + " value_at_initial=" +
               num(r.value_at_initial) + " bracket=[" + num(r.lower_bound) + ", " + num(r.upper_bound) +
               "] goal_probability=" + num(r.goal_probability, 4) + " sweeps=" + std::to_string(r.sweeps) +
               " stopped_by=" + std::string(to_string(r.stopped_by)) + ">";
      });

  registered<PolicyEvaluation>(m, "PolicyEvaluation")
      .def_readonly("goal_probability", &PolicyEvaluation::goal_probability, "probability of reaching the goal")
      .def_readonly("expected_cost", &PolicyEvaluation::expected_cost, "E[C] (cost units), penalties included")
      .def_readonly("cost_variance", &PolicyEvaluation::cost_variance, "Var[C] (cost units squared)")
      .def_readonly("certainty_equivalent", &PolicyEvaluation::certainty_equivalent,
                    "ln E[exp(lambda C)] / lambda at gamma; E[C] at gamma = 1; inf if infinite")
      .def("__repr__", [](const PolicyEvaluation& e) {
        return "<PolicyEvaluation goal_probability=" + num(e.goal_probability, 4) + " expected_cost=" +
               num(e.expected_cost) + " certainty_equivalent=" + num(e.certainty_equivalent) + ">";
      });

  registered<CostDistribution>(m, "CostDistribution")
      .def_readonly("values", &CostDistribution::values, "distinct accumulated costs, ascending (cost units)")
      .def_readonly("probabilities", &CostDistribution::probabilities, "their probabilities")
      .def_readonly("dead_end_probability", &CostDistribution::dead_end_probability,
                    "mass absorbed in dead ends (included in values)")
      .def_readonly("truncated_mass", &CostDistribution::truncated_mass, "mass still unabsorbed when the pass stopped")
      .def_readonly("goal_values", &CostDistribution::goal_values,
                    "distinct costs of the outcomes that reach the goal, ascending (cost units)")
      .def_readonly("goal_probabilities", &CostDistribution::goal_probabilities, "their probabilities")
      .def_readonly("dead_end_values", &CostDistribution::dead_end_values,
                    "distinct costs accumulated on entering a dead end (the penalty not added), ascending")
      .def_readonly("dead_end_probabilities", &CostDistribution::dead_end_probabilities, "their probabilities")
      .def("__repr__", [](const CostDistribution& d) {
        return "<CostDistribution values=" + std::to_string(d.values.size()) + " dead_end_probability=" +
               num(d.dead_end_probability, 4) + " truncated_mass=" + num(d.truncated_mass, 3) + ">";
      });
}

void define_explicit_mdp(py::module_& m) {
  registered<ExplicitMdp>(m, "ExplicitMdp")
      .def(py::init<>(), "An empty MDP (no states).")
      .def_property_readonly("num_states", py::overload_cast<>(&ExplicitMdp::num_states, py::const_), "number of states")
      .def_property_readonly("num_choices", py::overload_cast<>(&ExplicitMdp::num_choices, py::const_),
                             "number of choices (state-action pairs)")
      .def_property_readonly("num_transitions", &ExplicitMdp::num_transitions, "number of transitions")
      .def_readonly("initial", &ExplicitMdp::initial, "the initial state")
      .def_property_readonly("state_begin", [](py::object self) { return vector_view(self.cast<const ExplicitMdp&>().state_begin, self); },
                             "(num_states + 1,) uint64: each state's first choice")
      .def_property_readonly("choice_begin", [](py::object self) { return vector_view(self.cast<const ExplicitMdp&>().choice_begin, self); },
                             "(num_choices + 1,) uint64: each choice's first transition")
      .def_property_readonly("target", [](py::object self) { return vector_view(self.cast<const ExplicitMdp&>().target, self); },
                             "(num_transitions,) successor state of each transition")
      .def_property_readonly("probability", [](py::object self) { return vector_view(self.cast<const ExplicitMdp&>().probability, self); },
                             "(num_transitions,) float64 probability of each transition")
      .def_property_readonly("cost", [](py::object self) { return vector_view(self.cast<const ExplicitMdp&>().cost, self); },
                             "(num_transitions,) float64 cost of each transition (cost units)")
      .def_property_readonly("goal", [](py::object self) { return vector_view(self.cast<const ExplicitMdp&>().goal, self); },
                             "(num_states,) uint8: 1 for goal states (absorbing, no choices)")
      .def_readonly("choice_labels", &ExplicitMdp::choice_labels, "one label per choice (optional: may be empty)")
      .def_readonly("state_labels", &ExplicitMdp::state_labels, "one label per state (optional: may be empty)")
      .def("validate", &ExplicitMdp::validate,
           "Check the structural invariants (sizes, ranges, probabilities summing to 1, goal states without "
           "choices); raise ValueError naming the first violation.")
      .def("to_drn", [](const ExplicitMdp& mdp, double dead_end_penalty) {
             std::ostringstream os;
             DrnOptions o;
             o.dead_end_penalty = dead_end_penalty;
             write_drn(mdp, os, o);
             return os.str();
           }, py::arg("dead_end_penalty") = 1000.0,
           R"doc(Storm's explicit DRN text of the MDP.

Parameters
----------
dead_end_penalty : float
    Every state with maximal goal probability 0 gets one choice of this cost to a goal state, so
    that Storm's Rmin=? [F "goal"] equals the penalty-mode expected cost of solve_mdp.

Returns
-------
str
    The DRN file's text (one reward model "cost", labels init, goal and deadend).)doc")
      .def("__repr__", [](const ExplicitMdp& mdp) {
        return "<ExplicitMdp states=" + std::to_string(mdp.num_states()) + " choices=" + std::to_string(mdp.num_choices()) +
               " transitions=" + std::to_string(mdp.num_transitions()) + " initial=" + std::to_string(mdp.initial) + ">";
      });

  registered<PreparedMdp>(m, "PreparedMdp")
      .def(py::init<const ExplicitMdp&>(), py::arg("mdp"), py::keep_alive<1, 2>(), py::call_guard<py::gil_scoped_release>(),
           R"doc(Analyse an explicit MDP for many solves.

Parameters
----------
mdp : ExplicitMdp
    The model (kept alive by the PreparedMdp; it must not change while it is in use).

Raises
------
ValueError
    If the model is invalid or has no states.)doc")
      .def("__repr__", [](const PreparedMdp& pm) {
        const ExplicitMdp& mdp = pm.model();
        return "<PreparedMdp states=" + std::to_string(mdp.num_states()) + " transitions=" +
               std::to_string(mdp.num_transitions()) + ">";
      });
}

constexpr const char* kSolveDoc = R"doc(Solve an MDP for the criterion in `options` (topological value iteration with a sound bracket).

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
    For invalid options or model, or an unbounded optimum (a cycle that gains reward forever).)doc";

void define_functions(py::module_& m) {
  // Pending signal handlers run during the solve (Ctrl-C raises KeyboardInterrupt in it).
  m.def("solve_mdp", [](const ExplicitMdp& mdp, SolveOptions o) {
          o.interrupt = main_thread_signal_check();
          py::gil_scoped_release release;
          return solve(mdp, o);
        }, py::arg("mdp"), py::arg("options"), kSolveDoc);
  m.def("solve_mdp", [](const PreparedMdp& pm, SolveOptions o) {
          o.interrupt = main_thread_signal_check();
          py::gil_scoped_release release;
          return solve(pm, o);
        }, py::arg("mdp"), py::arg("options"), kSolveDoc);
  m.def("max_goal_probability", &max_goal_probability, py::arg("mdp"), py::arg("epsilon") = 1e-12,
        py::call_guard<py::gil_scoped_release>(),
        R"doc(The maximal goal probability per state and a policy attaining it (interval iteration).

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
    policy with zero penalty.)doc");
  m.def("evaluate_policy", &evaluate_policy, py::arg("mdp"), py::arg("policy"), py::arg("gamma"), py::arg("options"),
        py::call_guard<py::gil_scoped_release>(),
        R"doc(Evaluate a fixed policy exactly (sparse linear solves per SCC of its Markov chain).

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
    If the policy has the wrong size or an out-of-range choice.)doc");
  m.def("cost_distribution", &cost_distribution, py::arg("mdp"), py::arg("policy"), py::arg("options"),
        py::arg("tail_mass") = 1e-9, py::arg("max_steps") = 1'000'000, py::call_guard<py::gil_scoped_release>(),
        R"doc(The distribution of a policy's accumulated cost (a forward pass from the initial state).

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
    Costs within 1e-9 (relative; absolute below 1) are merged.)doc");
}

}  // namespace

void declare_mdp(py::module_& m) {
  declare_exceptions(m);
  declare_enums(m);
  declare_classes(m);
}

void define_mdp(py::module_& m) {
  define_progress(m);
  define_options(m);
  define_results(m);
  define_explicit_mdp(m);
  define_functions(m);
}

}  // namespace riskplan::bindings
