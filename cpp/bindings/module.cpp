#include "bindings.hpp"

PYBIND11_MODULE(_core, m) {
  m.doc() = "riskplan C++ core: PPDDL reading and grounding, risk-sensitive MDP solvers";
  riskplan::bindings::bind_mdp(m);
  riskplan::bindings::bind_ppddl(m);
  riskplan::bindings::bind_mapping(m);
  riskplan::bindings::bind_motion(m);
}
