// The extension riskplan._core: one submodule per C++ module (riskplan._core.mdp, .ppddl, .mapping,
// .motion, .sim), registered in two phases (see bindings.hpp), and the helpers the binding files share.
#include <cmath>
#include <cstdio>

#include "bindings.hpp"

namespace riskplan::bindings {

std::string fields_repr(py::handle self) {
  const py::handle type = py::type::handle_of(self);
  std::string out = type.attr("__name__").cast<std::string>() + "(";
  bool first = true;
  const py::object property = py::module_::import("builtins").attr("property");
  for (auto item : type.attr("__dict__").cast<py::dict>()) {
    const auto name = item.first.cast<std::string>();
    if (name.rfind('_', 0) == 0 || !py::isinstance(item.second, property) || item.second.attr("fset").is_none()) continue;
    out += (first ? "" : ", ") + name + "=" + py::repr(self.attr(name.c_str())).cast<std::string>();
    first = false;
  }
  return out + ")";
}

std::string numpy_doc(const std::string& summary, std::initializer_list<Param> params, const std::string& returns,
                      const std::string& raises) {
  std::string out = summary + "\n\nParameters\n----------\n";
  for (const Param& p : params)
    out += std::string(p.name) + (*p.type ? std::string(" : ") + p.type : "") + "\n    " + p.text + "\n";
  if (!returns.empty()) out += "\nReturns\n-------\n" + returns + "\n";
  if (!raises.empty()) out += "\nRaises\n------\n" + raises + "\n";
  out.pop_back();
  return out;
}

std::string num(double x, int digits) {
  if (std::isnan(x)) return "nan";
  if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*g", digits, x);
  return buf;
}

std::string quoted(const std::string& s) { return py::repr(py::str(s)).cast<std::string>(); }

void set_doc(py::handle type, const char* doc) { type.attr("__doc__") = doc; }

}  // namespace riskplan::bindings

PYBIND11_MODULE(_core, m) {
  namespace b = riskplan::bindings;
  namespace py = pybind11;
  m.doc() =
      "riskplan's C++ core, one submodule per C++ module: mdp (explicit MDPs, risk-sensitive solvers, heuristic "
      "search), ppddl (PPDDL reading, grounding, the planner), mapping (scene, sonar, occupancy map, roadmap, model "
      "generation), motion (plan refinement into trajectories), sim (Monte Carlo simulation of trajectories in the "
      "true scene). The public modules riskplan.mdp, riskplan.ppddl, riskplan.mapping, riskplan.motion and riskplan.sim "
      "re-export them.";
  py::module_ mdp = m.def_submodule(
      "mdp",
      "riskplan::mdp: explicit MDPs (CSR arrays shared with NumPy), the risk-sensitive solvers (expected cost and "
      "the Koenig-Simmons exponential utility with risk parameter gamma in (0, 1], by topological value iteration "
      "with a sound error bracket), policy evaluation, and the options, progress and results of heuristic search "
      "(ILAO*, LRTDP) with its budgets and anytime estimates.");
  py::module_ ppddl = m.def_submodule(
      "ppddl",
      "riskplan::ppddl: reading PPDDL 1.0 (ParseError naming file, line and column), grounding with relevance "
      "analysis, and the Planner that solves a grounded task for one gamma or sweeps many gammas into distinct "
      "candidate plans.");
  py::module_ mapping = m.def_submodule(
      "mapping",
      "riskplan::mapping: the true scene (primitives, meshes, seafloor; ray casting), the simulated multibeam "
      "sonar and surveys, the OctoMap occupancy map, the roadmap of a mission on the map (waypoints, edges with "
      "clearance, travel time and collision probability; roadmap.json), and PPDDL model generation from it. "
      "World frame, metres, seconds, radians, z up.");
  py::module_ motion = m.def_submodule(
      "motion",
      "riskplan::motion: refinement of a plan's actions into a trajectory on the occupancy map (FCL collision "
      "checks, OMPL planners, helical and station inspections, time parameterization by the clearance speed law); "
      "trajectory JSON files.");
  py::module_ sim = m.def_submodule(
      "sim",
      "riskplan::sim: simulation of a refined trajectory in the true scene: a double-precision Bullet rigid body with "
      "Fossen hydrodynamics (added mass, Coriolis, damping, restoring), eight thrusters, a cascaded controller on the "
      "estimated state, dead-reckoning error, an Ornstein-Uhlenbeck current, per-run object perturbation and FCL "
      "collision monitoring; Monte Carlo on a thread pool with results identical for any thread count. World frame "
      "x east, y north, z up; body frame x forward, y left, z up; SI units.");
  // Submodules are importable by name (import riskplan._core.mdp), as the stubs describe them.
  py::dict modules = py::module_::import("sys").attr("modules");
  for (const py::module_* sub : {&mdp, &ppddl, &mapping, &motion, &sim}) modules[sub->attr("__name__")] = *sub;

  b::declare_mdp(mdp);
  b::declare_ppddl(ppddl);
  b::declare_mapping(mapping);
  b::declare_motion(motion);
  b::declare_sim(sim);
  b::define_mdp(mdp);
  b::define_ppddl(ppddl);
  b::define_mapping(mapping);
  b::define_motion(motion);
  b::define_sim(sim);
}
