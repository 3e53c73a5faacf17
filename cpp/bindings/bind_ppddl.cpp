// Bindings of riskplan::ppddl: parsing, grounding and the planner front end (solve, sweep).
#include <pybind11/functional.h>
#include <pybind11/stl.h>

#include <fstream>
#include <sstream>

#include "bindings.hpp"
#include "riskplan/mdp/drn.hpp"
#include "riskplan/ppddl/ground.hpp"
#include "riskplan/ppddl/parser.hpp"
#include "riskplan/ppddl/planner.hpp"
#include "riskplan/ppddl/writer.hpp"

namespace py = pybind11;

namespace riskplan::bindings {

void bind_ppddl(py::module_& m) {
  using namespace riskplan::ppddl;

  // ParseError(ValueError) with .file, .line, .column, .reason attributes.
  static py::exception<ParseError> parse_error(m, "ParseError", PyExc_ValueError);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const ParseError& e) {
      py::object err = py::reinterpret_borrow<py::object>(parse_error.ptr())(e.what());
      err.attr("file") = e.location().file;
      err.attr("line") = e.location().line;
      err.attr("column") = e.location().column;
      err.attr("reason") = e.message();
      PyErr_SetObject(parse_error.ptr(), err.ptr());
    }
  });

  // Grounding that exceeds GroundOptions.time_limit_s (a RuntimeError, like SearchBudgetExceeded).
  py::register_exception<GroundingBudgetExceeded>(m, "GroundingBudgetExceeded", PyExc_RuntimeError);

  py::class_<Diagnostic>(m, "Diagnostic")
      .def_property_readonly("file", [](const Diagnostic& d) { return d.location.file; })
      .def_property_readonly("line", [](const Diagnostic& d) { return d.location.line; })
      .def_property_readonly("column", [](const Diagnostic& d) { return d.location.column; })
      .def_readonly("message", &Diagnostic::message)
      .def("__str__", &Diagnostic::str);

  py::class_<ParsedTask>(m, "ParsedTask", "A PPDDL domain and problem read from text.")
      .def_property_readonly("domain_name", [](const ParsedTask& t) { return t.domain.name; })
      .def_property_readonly("problem_name", [](const ParsedTask& t) { return t.problem.name; })
      .def_readonly("warnings", &ParsedTask::warnings)
      .def("write_domain", [](const ParsedTask& t) { return write_domain(t.domain); }, "the domain as PPDDL text")
      .def("write_problem", [](const ParsedTask& t) { return write_problem(t.problem); }, "the problem as PPDDL text");

  m.def("parse_files", &parse_files, py::arg("paths"), py::call_guard<py::gil_scoped_release>(),
        "Read one domain and one problem from one or more PPDDL files.");
  m.def("parse_text", [](const std::string& text, const std::string& name) {
    return parse_sources({Source{name, text}});
  }, py::arg("text"), py::arg("name") = "<text>", "Read a domain and a problem from one PPDDL text.");

  py::enum_<CostModel>(m, "CostModel")
      .value("from_file", CostModel::FromFile, "costs from total-cost or reward effects (unit when none)")
      .value("unit", CostModel::Unit, "every action costs 1");
  py::enum_<HeuristicKind>(m, "HeuristicKind")
      .value("zero", HeuristicKind::Zero)
      .value("hmax", HeuristicKind::HMax)
      .value("lmcut", HeuristicKind::LmCut)
      .value("hadd", HeuristicKind::HAdd)
      .value("ff", HeuristicKind::FF);
  py::enum_<SolveMethod>(m, "SolveMethod")
      .value("auto", SolveMethod::Auto)
      .value("explicit", SolveMethod::Explicit)
      .value("search", SolveMethod::Search);

  py::class_<GroundProgress>(m, "GroundProgress", "Figures of a running grounding (GroundOptions.progress).")
      .def_readonly("elapsed_s", &GroundProgress::elapsed_s)
      .def_readonly("stage", &GroundProgress::stage)
      .def_readonly("ground_actions", &GroundProgress::ground_actions);

  py::class_<GroundOptions>(m, "GroundOptions")
      .def(py::init<>())
      .def_readwrite("progress", &GroundOptions::progress,
                     "callable(GroundProgress), called about every progress_interval_s seconds of a running "
                     "grounding (None: never); an exception it raises aborts grounding")
      .def_readwrite("progress_interval_s", &GroundOptions::progress_interval_s)
      .def_readwrite("state_limit", &GroundOptions::state_limit)
      .def_readwrite("relevance_analysis", &GroundOptions::relevance_analysis)
      .def_readwrite("costs", &GroundOptions::costs)
      .def_readwrite("time_limit_s", &GroundOptions::time_limit_s,
                     "wall-clock budget of grounding in seconds (0: none); GroundingBudgetExceeded beyond")
      .def_readwrite("memory_limit_bytes", &GroundOptions::memory_limit_bytes,
                     "memory budget of grounding in bytes (0: none, else at least 1 MiB), checked against an "
                     "estimate of the ground actions and compiled model; GroundingBudgetExceeded beyond");

  py::class_<GroundStats>(m, "GroundStats")
      .def_readonly("atoms", &GroundStats::atoms)
      .def_readonly("relevant_atoms", &GroundStats::relevant_atoms)
      .def_readonly("ground_actions", &GroundStats::ground_actions)
      .def_readonly("relevant_actions", &GroundStats::relevant_actions)
      .def_readonly("unit_costs", &GroundStats::unit_costs)
      .def_readonly("goal_reward", &GroundStats::goal_reward)
      .def_readonly("estimated_bytes", &GroundStats::estimated_bytes);

  py::class_<PlannerOptions>(m, "PlannerOptions")
      .def(py::init<>())
      .def_readwrite("ground", &PlannerOptions::ground)
      .def_readwrite("solve", &PlannerOptions::solve)
      .def_readwrite("search", &PlannerOptions::search)
      .def_readwrite("method", &PlannerOptions::method)
      .def_readwrite("heuristic", &PlannerOptions::heuristic)
      .def_readwrite("max_plan_length", &PlannerOptions::max_plan_length)
      .def_readwrite("threads", &PlannerOptions::threads, "threads for sweeps on explicit models (0: all cores)")
      .def("validate", &PlannerOptions::validate);

  py::class_<Timings>(m, "Timings")
      .def_readonly("parse_s", &Timings::parse_s)
      .def_readonly("ground_s", &Timings::ground_s)
      .def_readonly("solve_s", &Timings::solve_s);

  py::class_<PlanResult>(m, "PlanResult")
      .def_readonly("gamma", &PlanResult::gamma)
      .def_readonly("feasible", &PlanResult::feasible)
      .def_readonly("status", &PlanResult::status)
      .def_readonly("stopped_by", &PlanResult::stopped_by,
                    "the budget that stopped the solve (StopReason.none: it completed)")
      .def_readonly("message", &PlanResult::message)
      .def_readonly("min_feasible_gamma", &PlanResult::min_feasible_gamma)
      .def_readonly("explicit_model", &PlanResult::explicit_model)
      .def_readonly("states", &PlanResult::states)
      .def_readonly("actions", &PlanResult::actions)
      .def_readonly("transitions", &PlanResult::transitions)
      .def_readonly("goal_probability", &PlanResult::goal_probability)
      .def_readonly("expected_cost", &PlanResult::expected_cost)
      .def_readonly("cost_variance", &PlanResult::cost_variance)
      .def_readonly("certainty_equivalent", &PlanResult::certainty_equivalent)
      .def_readonly("lower_bound", &PlanResult::lower_bound)
      .def_readonly("upper_bound", &PlanResult::upper_bound)
      .def_readonly("estimate", &PlanResult::estimate)
      .def_readonly("undetermined_chain_states", &PlanResult::undetermined_chain_states)
      .def_readonly("plan", &PlanResult::plan)
      .def_readonly("chain", &PlanResult::chain)
      .def_readonly("chain_states", &PlanResult::chain_states)
      .def_readonly("timings", &PlanResult::timings);

  py::class_<CandidatePlan>(m, "CandidatePlan")
      .def_readonly("id", &CandidatePlan::id)
      .def_readonly("gammas", &CandidatePlan::gammas)
      .def_readonly("certainty_equivalents", &CandidatePlan::certainty_equivalents)
      .def_readonly("plan", &CandidatePlan::plan)
      .def_readonly("goal_probability", &CandidatePlan::goal_probability)
      .def_readonly("expected_cost", &CandidatePlan::expected_cost)
      .def_readonly("cost_variance", &CandidatePlan::cost_variance)
      .def_readonly("policy_states", &CandidatePlan::policy_states);

  py::class_<SweepResult>(m, "SweepResult")
      .def_readonly("candidates", &SweepResult::candidates)
      .def_readonly("infeasible_gammas", &SweepResult::infeasible_gammas)
      .def_readonly("timings", &SweepResult::timings);

  m.def("sample_gammas", &sample_gammas, py::arg("n"), py::arg("lo"), py::arg("hi"), py::arg("seed"),
        "n values uniform in [lo, hi) from seed (SplitMix64, identical on every platform).");

  py::class_<Planner>(m, "Planner", "A grounded PPDDL task that answers solve and sweep queries.")
      .def(py::init([](const ParsedTask& task, const PlannerOptions& options) { return Planner(task, options); }),
           py::arg("task"), py::arg("options") = PlannerOptions{}, py::call_guard<py::gil_scoped_release>())
      .def_static("from_files", &Planner::from_files, py::arg("paths"), py::arg("options") = PlannerOptions{},
                  py::call_guard<py::gil_scoped_release>())
      .def("solve", &Planner::solve, py::arg("gamma"), py::call_guard<py::gil_scoped_release>())
      .def("sweep", &Planner::sweep, py::arg("gammas"), py::call_guard<py::gil_scoped_release>())
      .def("set_solve_options", &Planner::set_solve_options, py::arg("options"))
      .def("set_method", &Planner::set_method, py::arg("method"))
      .def("set_search_options", &Planner::set_search_options, py::arg("options"))
      .def("set_build_progress", &Planner::set_build_progress, py::arg("progress"), py::arg("interval_s") = 1.0,
           "callable(BuildProgress) (None: none), called about every interval_s seconds while an explicit model "
           "is built; an exception it raises aborts the solve")
      .def_property_readonly("task", &Planner::task, py::return_value_policy::reference_internal)
      .def_property_readonly("options", &Planner::options)
      .def_property_readonly("stats", [](Planner& p) { return p.model().stats(); })
      .def_property_readonly("setup_timings", &Planner::setup_timings)
      .def("explicit_mdp", [](Planner& p) -> py::object {
             const mdp::ExplicitMdp* m = nullptr;
             {
               py::gil_scoped_release release;
               m = p.explicit_mdp();
             }
             if (!m) return py::none();
             return py::cast(m, py::return_value_policy::reference_internal, py::cast(&p));
           },
           "The explicit MDP (None when the reachable space exceeds the state limit).");
}

}  // namespace riskplan::bindings
