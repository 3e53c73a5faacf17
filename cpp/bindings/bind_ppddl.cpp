// Bindings of riskplan::ppddl into riskplan._core.ppddl: parsing, grounding and the planner front end
// (solve, sweep), with ParseError and GroundingBudgetExceeded.
#include <pybind11/functional.h>
#include <pybind11/stl.h>
#include <pybind11/typing.h>

#include "bindings.hpp"
#include "riskplan/ppddl/ground.hpp"
#include "riskplan/ppddl/parser.hpp"
#include "riskplan/ppddl/planner.hpp"
#include "riskplan/ppddl/writer.hpp"

namespace riskplan::bindings {
namespace {

using namespace riskplan::ppddl;

void declare_exceptions(py::module_& m) {
  // ParseError(ValueError) with .file, .line, .column, .reason attributes.
  static py::exception<ParseError> parse_error(m, "ParseError", PyExc_ValueError);
  set_doc(parse_error,
          "PPDDL that cannot be read: a syntax or semantic error, a missing or second domain or problem, or a file "
          "that cannot be read (a ValueError). str() is 'file:line:column: reason'.\n\nAttributes\n----------\n"
          "file : str\n    the file (or the name given to parse_text)\nline : int\n    1-based line\n"
          "column : int\n    1-based column, in bytes\nreason : str\n    the message without the location");
  // Class-level defaults: what an instance raised from Python has, and what the stubs type.
  for (const char* name : {"file", "reason"}) parse_error.attr(name) = "";
  for (const char* name : {"line", "column"}) parse_error.attr(name) = 0;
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
  // Grounding that exceeds GroundOptions.time_limit_s or memory_limit_bytes (a RuntimeError, like
  // SearchBudgetExceeded).
  auto grounding = py::register_exception<GroundingBudgetExceeded>(m, "GroundingBudgetExceeded", PyExc_RuntimeError);
  set_doc(grounding,
          "Grounding exceeded GroundOptions.time_limit_s or memory_limit_bytes (a RuntimeError); the message names "
          "the problem, the stage that was running and the ground actions instantiated so far.");
  // Reading over its time limit: a GroundingBudgetExceeded in Python (the same budget, which
  // Planner.from_files gives reading and grounding together), so that its handlers take it.
  auto reading = py::register_exception<ParseBudgetExceeded>(m, "ParseBudgetExceeded", grounding.ptr());
  set_doc(reading,
          "Reading PPDDL files exceeded ParseOptions.time_limit_s (the grounding or search time limit that "
          "Planner.from_files passes on); a GroundingBudgetExceeded. The message names the file being read.");
  // Registered after its base, so that its translator is tried first.
  auto size = py::register_exception<GroundingSizeExceeded>(m, "GroundingSizeExceeded", grounding.ptr());
  set_doc(size,
          "Grounding would instantiate more than GroundOptions.max_ground_actions ground actions (a "
          "GroundingBudgetExceeded); the message names the action schema, the estimate or count and the limit.");
}

void declare_enums(py::module_& m) {
  py::enum_<CostModel>(m, "CostModel", "Where action costs come from (GroundOptions.costs).")
      .value("from_file", CostModel::FromFile, "costs from total-cost or reward effects (unit when none)")
      .value("unit", CostModel::Unit, "every action costs 1");
  py::enum_<HeuristicKind>(m, "HeuristicKind", "The heuristic of heuristic search (PlannerOptions.heuristic).")
      .value("zero", HeuristicKind::Zero, "0 everywhere (admissible)")
      .value("hmax", HeuristicKind::HMax, "h_max (admissible)")
      .value("lmcut", HeuristicKind::LmCut, "LM-cut (admissible; the default)")
      .value("hadd", HeuristicKind::HAdd, "h_add (not admissible)")
      .value("ff", HeuristicKind::FF, "the FF relaxed-plan heuristic (not admissible)");
  py::enum_<SolveMethod>(m, "SolveMethod", "How a gamma is solved (PlannerOptions.method).")
      .value("auto", SolveMethod::Auto,
             "one gamma: heuristic search unless it cannot be used; several: the explicit MDP when it is small")
      .value("explicit", SolveMethod::Explicit, "always build the explicit MDP (StateLimitExceeded when too large)")
      .value("search", SolveMethod::Search, "always heuristic search on the implicit model");
}

void declare_classes(py::module_& m) {
  py::class_<Diagnostic>(m, "Diagnostic", "A non-fatal remark about sloppy PPDDL input that was read anyway.");
  py::class_<ParsedTask>(m, "ParsedTask", "A PPDDL domain and problem read from text.");
  py::class_<GroundProgress>(m, "GroundProgress", "Figures of a running grounding (GroundOptions.progress).");
  py::class_<ParseOptions>(m, "ParseOptions", "Options of reading PPDDL files.");
  py::class_<GroundOptions>(m, "GroundOptions", "Options of grounding.");
  py::class_<GroundStats>(m, "GroundStats", "What grounding found.");
  py::class_<PlannerOptions>(m, "PlannerOptions", "Options of the Planner: grounding, criterion, search, method.");
  py::class_<Timings>(m, "Timings", "Wall-clock seconds spent in each stage.");
  py::class_<PlanResult>(m, "PlanResult",
                         "The result of solving one gamma: the policy (as the Markov chain it induces from the initial "
                         "state), its nominal action sequence and its risk figures.");
  py::class_<CandidatePlan>(m, "CandidatePlan", "A distinct policy found by a sweep, with the gamma values that produced it.");
  py::class_<SweepResult>(m, "SweepResult", "The distinct candidate plans of a gamma sweep.");
  py::class_<Planner>(m, "Planner", "A grounded PPDDL task that answers solve and sweep queries.");
}

void define_task(py::module_& m) {
  registered<Diagnostic>(m, "Diagnostic")
      .def_property_readonly("file", [](const Diagnostic& d) { return d.location.file; }, "the file")
      .def_property_readonly("line", [](const Diagnostic& d) { return d.location.line; }, "1-based line")
      .def_property_readonly("column", [](const Diagnostic& d) { return d.location.column; }, "1-based column")
      .def_readonly("message", &Diagnostic::message, "the remark")
      .def("__str__", &Diagnostic::str, "'file:line:column: warning: message'")
      .def("__repr__", [](const Diagnostic& d) { return "<Diagnostic " + quoted(d.str()) + ">"; });

  registered<ParsedTask>(m, "ParsedTask")
      .def_property_readonly("domain_name", [](const ParsedTask& t) { return t.domain.name; }, "the domain's name")
      .def_property_readonly("problem_name", [](const ParsedTask& t) { return t.problem.name; }, "the problem's name")
      .def_readonly("warnings", &ParsedTask::warnings, "Diagnostic list of sloppy input read anyway")
      .def("write_domain", [](const ParsedTask& t) { return write_domain(t.domain); }, "The domain as PPDDL text.")
      .def("write_problem", [](const ParsedTask& t) { return write_problem(t.problem); }, "The problem as PPDDL text.")
      .def("__repr__", [](const ParsedTask& t) {
        return "<ParsedTask domain=" + quoted(t.domain.name) + " problem=" + quoted(t.problem.name) +
               " warnings=" + std::to_string(t.warnings.size()) + ">";
      });

  registered<ParseOptions>(m, "ParseOptions")
      .def(py::init<>(), "The defaults: files up to 256 MiB.")
      .def_readwrite("max_file_bytes", &ParseOptions::max_file_bytes,
                     "largest PPDDL file read, in bytes (0: none; default 268435456, 256 MiB); a larger one is a "
                     "ParseError naming the file")
      .def_readwrite("time_limit_s", &ParseOptions::time_limit_s,
                     "wall-clock budget of reading in seconds (0: none; Planner.from_files then passes on the "
                     "grounding or search budget); ParseBudgetExceeded beyond")
      .def("__repr__", [](py::object self) { return fields_repr(self); });

  m.def("parse_files", &parse_files, py::arg("paths"), py::arg_v("options", ParseOptions{}, "ParseOptions()"),
        py::call_guard<py::gil_scoped_release>(),
        R"doc(Read and check one domain and one problem held between PPDDL files.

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
    be read, are not regular files or are over options.max_file_bytes.)doc");
  m.def("parse_text", [](const std::string& text, const std::string& name) {
    return parse_sources({Source{name, text}});
  }, py::arg("text"), py::arg("name") = "<text>",
        R"doc(Read and check a domain and a problem from one PPDDL text in memory.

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
    As parse_files.)doc");
}

void define_grounding(py::module_& m) {
  registered<GroundProgress>(m, "GroundProgress")
      .def_readonly("elapsed_s", &GroundProgress::elapsed_s, "wall-clock seconds since grounding started")
      .def_readonly("stage", &GroundProgress::stage, "e.g. 'instantiating the actions'")
      .def_readonly("ground_actions", &GroundProgress::ground_actions, "ground actions instantiated so far")
      .def("__repr__", [](const GroundProgress& p) {
        return "<GroundProgress stage=" + quoted(p.stage) + " elapsed_s=" + num(p.elapsed_s, 4) +
               " ground_actions=" + std::to_string(p.ground_actions) + ">";
      });

  registered<GroundOptions>(m, "GroundOptions")
      .def(py::init<>(), "The defaults: 2,000,000 states, relevance analysis, costs from the file, at most "
                         "20,000,000 ground actions, no time or memory budget.")
      .def_property("progress", &progress_get<GroundOptions, GroundProgress>, &progress_set<GroundOptions, GroundProgress>,
                    "callable(GroundProgress), called about every progress_interval_s seconds of a running "
                    "grounding (None: never); an exception it raises aborts grounding")
      .def_readwrite("progress_interval_s", &GroundOptions::progress_interval_s,
                     "seconds between progress reports, > 0 when progress is set")
      .def_readwrite("state_limit", &GroundOptions::state_limit, "state limit of explicit builds")
      .def_readwrite("relevance_analysis", &GroundOptions::relevance_analysis,
                     "drop atoms nothing reads and actions that then cannot change the state")
      .def_readwrite("costs", &GroundOptions::costs, "where action costs come from (CostModel)")
      .def_readwrite("time_limit_s", &GroundOptions::time_limit_s,
                     "wall-clock budget of grounding in seconds (0: none); GroundingBudgetExceeded beyond")
      .def_readwrite("time_spent_s", &GroundOptions::time_spent_s,
                     "seconds of time_limit_s already spent before grounding (reading the files), >= 0")
      .def_readwrite("memory_limit_bytes", &GroundOptions::memory_limit_bytes,
                     "memory budget of grounding in bytes (0: none, else at least 1 MiB), checked against an "
                     "estimate of the ground actions and compiled model; GroundingBudgetExceeded beyond")
      .def_readwrite("max_ground_actions", &GroundOptions::max_ground_actions,
                     "largest number of ground actions (0: none; default 20,000,000), checked "
                     "before a schema is enumerated and while it is; GroundingSizeExceeded beyond")
      .def("validate", &GroundOptions::validate, "Raise ValueError naming a bad field.")
      .def("__repr__", [](py::object self) { return fields_repr(self); });

  registered<GroundStats>(m, "GroundStats")
      .def_readonly("atoms", &GroundStats::atoms, "non-constant ground atoms reachable from the initial state")
      .def_readonly("relevant_atoms", &GroundStats::relevant_atoms, "atoms kept in the state vector")
      .def_readonly("ground_actions", &GroundStats::ground_actions,
                    "ground actions that pass static checks and are reachable")
      .def_readonly("relevant_actions", &GroundStats::relevant_actions, "ground actions kept in the model")
      .def_readonly("unit_costs", &GroundStats::unit_costs, "every action costs 1 (CostModel.unit or no cost in the file)")
      .def_readonly("goal_reward", &GroundStats::goal_reward, "(:goal-reward r), not part of any transition cost")
      .def_readonly("estimated_bytes", &GroundStats::estimated_bytes,
                    "the final estimate of grounding's memory (bytes; what memory_limit_bytes is checked against)")
      .def("__repr__", [](const GroundStats& s) {
        return "<GroundStats atoms=" + std::to_string(s.atoms) + " relevant_atoms=" + std::to_string(s.relevant_atoms) +
               " ground_actions=" + std::to_string(s.ground_actions) + " relevant_actions=" +
               std::to_string(s.relevant_actions) + " estimated_bytes=" + std::to_string(s.estimated_bytes) + ">";
      });
}

void define_results(py::module_& m) {
  registered<PlannerOptions>(m, "PlannerOptions")
      .def(py::init<>(), "The defaults: automatic method, LM-cut, all cores.")
      .def_readwrite("parse", &PlannerOptions::parse, "reading the files (ParseOptions; Planner.from_files)")
      .def_readwrite("ground", &PlannerOptions::ground, "grounding options (GroundOptions)")
      .def_readwrite("solve", &PlannerOptions::solve, "criterion options (SolveOptions; gamma is set per call)")
      .def_readwrite("search", &PlannerOptions::search, "heuristic-search options (SearchOptions)")
      .def_readwrite("method", &PlannerOptions::method, "explicit, search or automatic (SolveMethod)")
      .def_readwrite("heuristic", &PlannerOptions::heuristic, "heuristic of search (HeuristicKind)")
      .def_readwrite("max_plan_length", &PlannerOptions::max_plan_length, "cap on the nominal action sequence")
      .def_readwrite("threads", &PlannerOptions::threads, "threads for sweeps on explicit models (0: all cores)")
      .def("validate", &PlannerOptions::validate, "Raise ValueError naming a bad field.")
      .def("__repr__", [](py::object self) { return fields_repr(self); });

  registered<Timings>(m, "Timings")
      .def_readonly("parse_s", &Timings::parse_s, "reading the PPDDL (s)")
      .def_readonly("ground_s", &Timings::ground_s, "grounding (s)")
      .def_readonly("solve_s", &Timings::solve_s, "solving (s; a sweep's is the wall time of all its solves)")
      .def("__repr__", [](const Timings& t) {
        return "<Timings parse_s=" + num(t.parse_s, 4) + " ground_s=" + num(t.ground_s, 4) + " solve_s=" +
               num(t.solve_s, 4) + ">";
      });

  registered<PlanResult>(m, "PlanResult")
      .def_readonly("gamma", &PlanResult::gamma, "the risk parameter solved")
      .def_readonly("feasible", &PlanResult::feasible, "False when no finite-utility policy exists at gamma")
      .def_readonly("status", &PlanResult::status, "how far the result is established (SearchStatus)")
      .def_readonly("stopped_by", &PlanResult::stopped_by,
                    "the budget that stopped the solve (StopReason.none: it completed)")
      .def_readonly("message", &PlanResult::message, "why infeasible, what holds for a stopped solve, or empty")
      .def_readonly("min_feasible_gamma", &PlanResult::min_feasible_gamma, "when infeasible and found, else None")
      .def_readonly("explicit_model", &PlanResult::explicit_model, "solved on the explicit MDP (else by search)")
      .def_readonly("states", &PlanResult::states, "explicit: reachable states; search: states generated")
      .def_readonly("actions", &PlanResult::actions, "explicit: state-action pairs; search: states expanded")
      .def_readonly("transitions", &PlanResult::transitions, "explicit: transitions; search: transition updates")
      .def_readonly("goal_probability", &PlanResult::goal_probability, "of the policy from the initial state")
      .def_readonly("expected_cost", &PlanResult::expected_cost,
                    "of the policy (cost units; includes the dead-end penalty in penalty mode)")
      .def_readonly("cost_variance", &PlanResult::cost_variance, "of the policy (cost units squared)")
      .def_readonly("certainty_equivalent", &PlanResult::certainty_equivalent,
                    "ln E[gamma^-C] / -ln gamma (cost units); the expected cost at gamma = 1")
      .def_readonly("lower_bound", &PlanResult::lower_bound, "sound lower bound of the optimal objective at the start")
      .def_readonly("upper_bound", &PlanResult::upper_bound, "sound upper bound (inf when unknown)")
      .def_readonly("estimate", &PlanResult::estimate, "anytime search stops: Monte Carlo figures (runs = 0: none)")
      .def_readonly("undetermined_chain_states", &PlanResult::undetermined_chain_states,
                    "chain states where the incumbent's action was never determined (0: the chain is complete)")
      .def_readonly("plan", &PlanResult::plan, "nominal action sequence (most likely outcomes)")
      .def_readonly("chain", &PlanResult::chain, "the policy's Markov chain (ExplicitMdp, one choice per state)")
      .def_readonly("chain_states", &PlanResult::chain_states, "model state id of each chain state")
      .def_readonly("timings", &PlanResult::timings, "seconds per stage (Timings)")
      .def("__repr__", [](const PlanResult& r) {
        return "<PlanResult gamma=" + num(r.gamma, 4) + " status=" + to_string(r.status) + " feasible=" +
               boolean(r.feasible) + " expected_cost=" + num(r.expected_cost) + " certainty_equivalent=" +
               num(r.certainty_equivalent) + " goal_probability=" + num(r.goal_probability, 4) + " plan_length=" +
               std::to_string(r.plan.size()) + " solve_s=" + num(r.timings.solve_s, 4) + ">";
      });

  registered<CandidatePlan>(m, "CandidatePlan")
      .def_readonly("id", &CandidatePlan::id, "'P1', 'P2', ... in order of expected cost")
      .def_readonly("gammas", &CandidatePlan::gammas, "the gamma values that gave it, ascending")
      .def_readonly("certainty_equivalents", &CandidatePlan::certainty_equivalents, "at each of gammas (cost units)")
      .def_readonly("plan", &CandidatePlan::plan, "nominal action sequence")
      .def_readonly("goal_probability", &CandidatePlan::goal_probability, "of the policy")
      .def_readonly("expected_cost", &CandidatePlan::expected_cost, "of the policy (cost units)")
      .def_readonly("cost_variance", &CandidatePlan::cost_variance, "of the policy (cost units squared)")
      .def_readonly("policy_states", &CandidatePlan::policy_states, "states the policy reaches")
      .def_readonly("chain", &CandidatePlan::chain,
                    "the policy's Markov chain (ExplicitMdp, one choice per state), as PlanResult.chain")
      .def_readonly("explicit_model", &CandidatePlan::explicit_model, "solved on the explicit MDP (else by search)")
      .def("__repr__", [](const CandidatePlan& c) {
        std::string gammas = c.gammas.empty() ? "[]" : "[" + num(c.gammas.front(), 4) + ", " + num(c.gammas.back(), 4) + "]";
        return "<CandidatePlan id=" + quoted(c.id) + " gammas=" + gammas + " (" + std::to_string(c.gammas.size()) +
               ") expected_cost=" + num(c.expected_cost) + " goal_probability=" + num(c.goal_probability, 4) +
               " plan_length=" + std::to_string(c.plan.size()) + ">";
      });

  registered<SweepResult>(m, "SweepResult")
      .def_readonly("candidates", &SweepResult::candidates, "CandidatePlan list, by expected cost")
      .def_readonly("infeasible_gammas", &SweepResult::infeasible_gammas, "gamma values with no finite-utility policy")
      .def_readonly("timings", &SweepResult::timings, "seconds per stage; solve_s sums all gammas")
      .def("__repr__", [](const SweepResult& s) {
        return "<SweepResult candidates=" + std::to_string(s.candidates.size()) + " infeasible_gammas=" +
               std::to_string(s.infeasible_gammas.size()) + " solve_s=" + num(s.timings.solve_s, 4) + ">";
      });

  m.def("sample_gammas", &sample_gammas, py::arg("n"), py::arg("lo"), py::arg("hi"), py::arg("seed"),
        R"doc(Values uniform in [lo, hi) from a seed (SplitMix64, identical on every platform).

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
list of float)doc");
}

/// For one call of Planner.solve or sweep: pending signal handlers run every few milliseconds
/// of the solve (Ctrl-C raises KeyboardInterrupt in it), on the main thread.
struct Interruptible {
  Planner& p;
  explicit Interruptible(Planner& planner) : p(planner) { p.set_interrupt(main_thread_signal_check()); }
  ~Interruptible() { p.set_interrupt(nullptr); }
  Interruptible(const Interruptible&) = delete;
  Interruptible& operator=(const Interruptible&) = delete;
};

void define_planner(py::module_& m) {
  registered<Planner>(m, "Planner")
      .def(py::init([](const ParsedTask& task, const PlannerOptions& options) { return Planner(task, options); }),
           py::arg("task"), py::arg_v("options", PlannerOptions{}, "PlannerOptions()"),
           py::call_guard<py::gil_scoped_release>(),
           R"doc(Ground a parsed task.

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
    When grounding exceeds its time or memory budget.)doc")
      .def_static("from_files", &Planner::from_files, py::arg("paths"), py::arg_v("options", PlannerOptions{}, "PlannerOptions()"),
                  py::call_guard<py::gil_scoped_release>(),
                  R"doc(Parse and ground PPDDL files (parse time is recorded in setup_timings).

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
    When grounding exceeds its time or memory budget.)doc")
      .def("solve", [](Planner& p, double gamma) {
             Interruptible guard(p);
             py::gil_scoped_release release;
             return p.solve(gamma);
           }, py::arg("gamma"),
           R"doc(Solve one risk parameter.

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
    When the model is too large for the method.)doc")
      .def("sweep", [](Planner& p, const std::vector<double>& gammas) {
             Interruptible guard(p);
             py::gil_scoped_release release;
             return p.sweep(gammas);
           }, py::arg("gammas"),
           R"doc(Solve every gamma and group equal policies into candidate plans.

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
    When the model is too large for the method.)doc")
      .def("set_solve_options", &Planner::set_solve_options, py::arg("options"),
           numpy_doc("Replace the solve options (the grounding is kept).",
                     {{"options", "SolveOptions", "the criterion (its gamma is set per call)"}}, "",
                     "ValueError\n    For bad options.").c_str())
      .def("set_method", &Planner::set_method, py::arg("method"), numpy_doc("Choose how gammas are solved.", {{"method", "SolveMethod", "explicit, search or automatic"}}).c_str())
      .def("set_search_options", &Planner::set_search_options, py::arg("options"),
           numpy_doc("Replace the heuristic-search options.",
                     {{"options", "SearchOptions", "algorithm, limits, time budget"}}).c_str())
      .def("set_build_progress", [](Planner& p, const std::optional<Callback<mdp::BuildProgress>>& progress, double interval_s) {
             p.set_build_progress(progress ? *progress : nullptr, interval_s);
           }, py::arg("progress"), py::arg("interval_s") = 1.0,
           R"doc(Report the progress of explicit builds.

Parameters
----------
progress : callable(BuildProgress) or None
    Called about every interval_s seconds while an explicit model is built; an exception it
    raises aborts the solve. None: no reports.
interval_s : float
    Seconds between reports, > 0 (ValueError otherwise).)doc")
      .def_property_readonly("task", &Planner::task, py::return_value_policy::reference_internal, "the ParsedTask")
      .def_property_readonly("options", &Planner::options, "the PlannerOptions (a copy)")
      .def_property_readonly("stats", [](Planner& p) { return p.model().stats(); }, "what grounding found (GroundStats)")
      .def_property_readonly("setup_timings", &Planner::setup_timings, "parse and ground time (Timings; solve_s is 0)")
      .def("explicit_mdp", [](py::object self) -> py::typing::Optional<mdp::ExplicitMdp> {
             Planner& p = self.cast<Planner&>();
             const mdp::ExplicitMdp* mdp = nullptr;
             {
               py::gil_scoped_release release;
               mdp = p.explicit_mdp();
             }
             return py::cast(mdp, py::return_value_policy::reference_internal, self);
           },
           "The explicit MDP, built on first use (None when the reachable space exceeds the state limit).")
      .def("__repr__", [](Planner& p) {
        const GroundStats& s = p.model().stats();
        return "<Planner domain=" + quoted(p.task().domain.name) + " problem=" + quoted(p.task().problem.name) +
               " relevant_atoms=" + std::to_string(s.relevant_atoms) + " relevant_actions=" +
               std::to_string(s.relevant_actions) + ">";
      });
}

}  // namespace

void declare_ppddl(py::module_& m) {
  declare_exceptions(m);
  declare_enums(m);
  declare_classes(m);
}

void define_ppddl(py::module_& m) {
  define_task(m);
  define_grounding(m);
  define_results(m);
  define_planner(m);
}

}  // namespace riskplan::bindings
