// Bindings of riskplan::mdp: explicit MDPs (arrays shared with NumPy), solve options and results.
#include <pybind11/functional.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <sstream>

#include "bindings.hpp"
#include "riskplan/mdp/build.hpp"
#include "riskplan/mdp/drn.hpp"
#include "riskplan/mdp/evaluate.hpp"
#include "riskplan/mdp/explicit_mdp.hpp"
#include "riskplan/mdp/search.hpp"
#include "riskplan/mdp/solve.hpp"
#include "riskplan/mdp/stop.hpp"

namespace py = pybind11;

namespace riskplan::bindings {
namespace {

/// A read-only NumPy view of a vector owned by @p owner (no copy; keeps the owner alive).
template <typename T>
py::array_t<T> view(const std::vector<T>& v, py::handle owner) {
  py::array_t<T> a({static_cast<py::ssize_t>(v.size())}, {static_cast<py::ssize_t>(sizeof(T))}, v.data(), owner);
  py::detail::array_proxy(a.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
  return a;
}

}  // namespace

void bind_mdp(py::module_& m) {
  using namespace riskplan::mdp;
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

  // StateLimitExceeded(RuntimeError) and SearchBudgetExceeded(RuntimeError) carry the budget that
  // stopped them as .stopped_by (StopReason's snake_case name); SearchBudgetExceeded also its
  // .lower_bound and .states_expanded.
  static py::exception<StateLimitExceeded> state_limit_exceeded(m, "StateLimitExceeded", PyExc_RuntimeError);
  static py::exception<SearchBudgetExceeded> search_budget_exceeded(m, "SearchBudgetExceeded", PyExc_RuntimeError);
  state_limit_exceeded.attr("stopped_by") = std::string(to_string(StopReason::StateLimit));  // raised from Python
  search_budget_exceeded.attr("stopped_by") = py::none();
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

  py::enum_<DeadEndMode>(m, "DeadEndMode", "How states from which the goal is unreachable are treated.")
      .value("penalty", DeadEndMode::Penalty, "entering such a state costs the finite dead-end penalty D")
      .value("maxprob", DeadEndMode::MaxProb, "maximise goal probability first, then the risk criterion");

  py::class_<SolveOptions>(m, "SolveOptions", "Options of the risk-sensitive MDP solvers.")
      .def(py::init<>())
      .def_readwrite("gamma", &SolveOptions::gamma, "risk parameter in (0, 1]; 1 is expected cost")
      .def_readwrite("dead_ends", &SolveOptions::dead_ends)
      .def_readwrite("dead_end_penalty", &SolveOptions::dead_end_penalty, "cost D of entering a dead end")
      .def_readwrite("epsilon", &SolveOptions::epsilon, "bound on the absolute error of reported values")
      .def_readwrite("max_sweeps", &SolveOptions::max_sweeps)
      .def_readwrite("time_limit_s", &SolveOptions::time_limit_s)
      .def_readwrite("find_min_gamma", &SolveOptions::find_min_gamma)
      .def("validate", &SolveOptions::validate);

  py::enum_<SearchAlgorithm>(m, "SearchAlgorithm")
      .value("ilao", SearchAlgorithm::ILao)
      .value("lrtdp", SearchAlgorithm::Lrtdp);

  py::enum_<SearchPhase>(m, "SearchPhase", "What a running search is doing when it reports (SearchProgress.phase).")
      .value("search", SearchPhase::Search, "growing and verifying the envelope")
      .value("completion", SearchPhase::Completion,
             "after an anytime stop: bounding the optimum and completing the incumbent's closure by the lookahead")
      .value("rollouts", SearchPhase::Rollouts, "choosing the runs' policy and the Monte Carlo runs");

  py::class_<BuildProgress>(m, "BuildProgress", "Figures of a running explicit build (Planner.set_build_progress).")
      .def_readonly("elapsed_s", &BuildProgress::elapsed_s)
      .def_readonly("states_built", &BuildProgress::states_built)
      .def_readonly("states_discovered", &BuildProgress::states_discovered)
      .def_readonly("transitions", &BuildProgress::transitions);

  py::class_<SearchProgress>(m, "SearchProgress", "Figures of a running search (SearchOptions.progress).")
      .def_readonly("phase", &SearchProgress::phase)
      .def_readonly("lookahead_expansions", &SearchProgress::lookahead_expansions,
                    "states the lookahead has expanded since the stop (0 in the search phase)")
      .def_readonly("runs_done", &SearchProgress::runs_done, "rollouts phase: runs finished so far")
      .def_readonly("runs_requested", &SearchProgress::runs_requested, "rollouts phase: SearchOptions.rollouts")
      .def_readonly("elapsed_s", &SearchProgress::elapsed_s)
      .def_readonly("states_expanded", &SearchProgress::states_expanded)
      .def_readonly("states_generated", &SearchProgress::states_generated)
      .def_readonly("lower_bound", &SearchProgress::lower_bound,
                    "the search's value at the initial state so far: a lower bound on the optimum, except where "
                    "states valued above the dead-end penalty are dead ends not recognised yet (the result's "
                    "lower_bound accounts for those)");

  py::class_<SearchOptions>(m, "SearchOptions", "Options of heuristic search on implicit models.")
      .def(py::init<>())
      .def_readwrite("progress", &SearchOptions::progress,
                     "callable(SearchProgress), called about every progress_interval_s seconds of a running "
                     "search (None: never); an exception it raises aborts the search")
      .def_readwrite("progress_interval_s", &SearchOptions::progress_interval_s)
      .def_readwrite("algorithm", &SearchOptions::algorithm)
      .def_readwrite("state_limit", &SearchOptions::state_limit)
      .def_readwrite("seed", &SearchOptions::seed)
      .def_readwrite("epsilon", &SearchOptions::epsilon)
      .def_readwrite("time_limit_s", &SearchOptions::time_limit_s, "wall-clock budget in seconds (0: none)")
      .def_readwrite("deep_passes", &SearchOptions::deep_passes)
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
      .def("validate", &SearchOptions::validate);

  py::enum_<SearchStatus>(m, "SearchStatus", "How far a result is established.")
      .value("solved", SearchStatus::Solved, "certified within epsilon")
      .value("bounded", SearchStatus::Bounded, "sound bracket with a gap; the policy's figures exact")
      .value("estimated", SearchStatus::Estimated, "upper bound unknown; Monte Carlo estimates of the policy")
      .value("unevaluated", SearchStatus::Unevaluated, "upper bound unknown, no estimate: only the lower bound");

  auto ci = [](const ConfidenceInterval& c) { return py::make_tuple(c.low, c.high); };
  py::class_<RolloutEstimate>(m, "RolloutEstimate",
                              "Monte Carlo figures of an anytime incumbent; intervals are (low, high) at `confidence`.")
      .def_readonly("runs", &RolloutEstimate::runs)
      .def_readonly("requested", &RolloutEstimate::requested)
      .def_readonly("horizon", &RolloutEstimate::horizon)
      .def_readonly("seed", &RolloutEstimate::seed)
      .def_readonly("confidence", &RolloutEstimate::confidence)
      .def_readonly("goal_runs", &RolloutEstimate::goal_runs)
      .def_readonly("dead_end_runs", &RolloutEstimate::dead_end_runs)
      .def_readonly("truncated_runs", &RolloutEstimate::truncated_runs)
      .def_readonly("runs_leaving_envelope", &RolloutEstimate::runs_leaving_envelope)
      .def_readonly("online_expansions", &RolloutEstimate::online_expansions)
      .def_readonly("time_limited", &RolloutEstimate::time_limited)
      .def_readonly("state_limited", &RolloutEstimate::state_limited)
      .def_readonly("policy", &RolloutEstimate::policy, "'greedy' (the incumbent) or 'replan' (determinization replanning)")
      .def_readonly("greedy_nominal_reaches_goal", &RolloutEstimate::greedy_nominal_reaches_goal)
      .def_readonly("replans", &RolloutEstimate::replans)
      .def_readonly("replans_failed", &RolloutEstimate::replans_failed)
      .def_readonly("replan_joins", &RolloutEstimate::replan_joins,
                    "replanning searches that ended on a state of a plan found before (and follow its rest)")
      .def_readonly("replan_symmetric_skips", &RolloutEstimate::replan_symmetric_skips,
                    "successors the replanning searches left out as symmetric to a state they had")
      .def_readonly("replan_fallbacks", &RolloutEstimate::replan_fallbacks,
                    "replanning searches whose likely-outcome phase found no plan (the all-outcome one was searched)")
      .def_readonly("replan_resumes", &RolloutEstimate::replan_resumes,
                    "off-plan steps that followed the rest of a plan found earlier instead of searching again")
      .def_readonly("goal_probability", &RolloutEstimate::goal_probability)
      .def_property_readonly("goal_probability_ci", [ci](const RolloutEstimate& e) { return ci(e.goal_probability_ci); })
      .def_readonly("expected_cost", &RolloutEstimate::expected_cost)
      .def_property_readonly("expected_cost_ci", [ci](const RolloutEstimate& e) { return ci(e.expected_cost_ci); })
      .def_readonly("cost_std", &RolloutEstimate::cost_std)
      .def_readonly("certainty_equivalent", &RolloutEstimate::certainty_equivalent)
      .def_property_readonly("certainty_equivalent_ci",
                             [ci](const RolloutEstimate& e) { return ci(e.certainty_equivalent_ci); });

  py::class_<ExplicitMdp>(m, "ExplicitMdp",
                          "An explicit MDP in CSR form with row groups. Array properties are read-only NumPy "
                          "views of the C++ storage (no copy).")
      .def(py::init<>())
      .def_property_readonly("num_states", py::overload_cast<>(&ExplicitMdp::num_states, py::const_))
      .def_property_readonly("num_choices", py::overload_cast<>(&ExplicitMdp::num_choices, py::const_))
      .def_property_readonly("num_transitions", &ExplicitMdp::num_transitions)
      .def_readonly("initial", &ExplicitMdp::initial)
      .def_property_readonly("state_begin", [](py::object self) { return view(self.cast<const ExplicitMdp&>().state_begin, self); })
      .def_property_readonly("choice_begin", [](py::object self) { return view(self.cast<const ExplicitMdp&>().choice_begin, self); })
      .def_property_readonly("target", [](py::object self) { return view(self.cast<const ExplicitMdp&>().target, self); })
      .def_property_readonly("probability", [](py::object self) { return view(self.cast<const ExplicitMdp&>().probability, self); })
      .def_property_readonly("cost", [](py::object self) { return view(self.cast<const ExplicitMdp&>().cost, self); })
      .def_property_readonly("goal", [](py::object self) { return view(self.cast<const ExplicitMdp&>().goal, self); })
      .def_readonly("choice_labels", &ExplicitMdp::choice_labels)
      .def_readonly("state_labels", &ExplicitMdp::state_labels)
      .def("validate", &ExplicitMdp::validate)
      .def("to_drn", [](const ExplicitMdp& mdp, double dead_end_penalty) {
             std::ostringstream os;
             DrnOptions o;
             o.dead_end_penalty = dead_end_penalty;
             write_drn(mdp, os, o);
             return os.str();
           }, py::arg("dead_end_penalty") = 1000.0,
           "Storm's explicit DRN text; dead ends lead to the goal at the penalty cost");

  py::class_<SolveResult>(m, "MdpSolveResult")
      .def_readonly("feasible", &SolveResult::feasible)
      .def_readonly("message", &SolveResult::message)
      .def_readonly("stopped_by", &SolveResult::stopped_by,
                    "the budget that stopped value iteration before its bracket closed (StopReason.none: it closed)")
      .def_readonly("policy", &SolveResult::policy)
      .def_readonly("value", &SolveResult::value)
      .def_readonly("value_at_initial", &SolveResult::value_at_initial)
      .def_readonly("lower_bound", &SolveResult::lower_bound)
      .def_readonly("upper_bound", &SolveResult::upper_bound)
      .def_readonly("goal_probability", &SolveResult::goal_probability)
      .def_readonly("expected_cost", &SolveResult::expected_cost)
      .def_readonly("cost_variance", &SolveResult::cost_variance)
      .def_readonly("certainty_equivalent", &SolveResult::certainty_equivalent)
      .def_readonly("min_feasible_gamma", &SolveResult::min_feasible_gamma)
      .def_readonly("sweeps", &SolveResult::sweeps)
      .def_readonly("transition_updates", &SolveResult::transition_updates)
      .def_readonly("sweep_updates", &SolveResult::sweep_updates)
      .def_readonly("sweep_seconds", &SolveResult::sweep_seconds);

  m.def("solve_mdp", static_cast<SolveResult (*)(const ExplicitMdp&, const SolveOptions&)>(&solve), py::arg("mdp"), py::arg("options"), py::call_guard<py::gil_scoped_release>(),
        "Solve an explicit MDP for the criterion in `options` (topological value iteration).");
  py::class_<PreparedMdp>(m, "PreparedMdp",
                          "An explicit MDP analysed once for many solves (a gamma sweep, several epsilons): "
                          "validation, dead ends, SCCs, block structure and the model renumbered in solve order. "
                          "solve_mdp(prepared, options) gives the same values and policy as solve_mdp(mdp, options); "
                          "its transition_updates count only the per-solve work. Keeps the MDP alive; the MDP must "
                          "not change while it is in use.")
      .def(py::init<const ExplicitMdp&>(), py::arg("mdp"), py::keep_alive<1, 2>(), py::call_guard<py::gil_scoped_release>());
  m.def(
      "solve_mdp", [](const PreparedMdp& pm, const SolveOptions& o) { return solve(pm, o); }, py::arg("mdp"),
      py::arg("options"), py::call_guard<py::gil_scoped_release>(),
      "Solve a prepared MDP (PreparedMdp): the per-model analyses are reused; the first solve of a dead-end mode "
      "builds that mode's structure.");
  m.def("max_goal_probability", &max_goal_probability, py::arg("mdp"), py::arg("epsilon") = 1e-12,
        py::call_guard<py::gil_scoped_release>());

  py::class_<PolicyEvaluation>(m, "PolicyEvaluation")
      .def_readonly("goal_probability", &PolicyEvaluation::goal_probability)
      .def_readonly("expected_cost", &PolicyEvaluation::expected_cost)
      .def_readonly("cost_variance", &PolicyEvaluation::cost_variance)
      .def_readonly("certainty_equivalent", &PolicyEvaluation::certainty_equivalent);
  m.def("evaluate_policy", &evaluate_policy, py::arg("mdp"), py::arg("policy"), py::arg("gamma"), py::arg("options"),
        py::call_guard<py::gil_scoped_release>());

  py::class_<CostDistribution>(m, "CostDistribution")
      .def_readonly("values", &CostDistribution::values)
      .def_readonly("probabilities", &CostDistribution::probabilities)
      .def_readonly("dead_end_probability", &CostDistribution::dead_end_probability)
      .def_readonly("truncated_mass", &CostDistribution::truncated_mass);
  m.def("cost_distribution", &cost_distribution, py::arg("mdp"), py::arg("policy"), py::arg("options"),
        py::arg("tail_mass") = 1e-9, py::arg("max_steps") = 1'000'000, py::call_guard<py::gil_scoped_release>());
}

}  // namespace riskplan::bindings
