#pragma once
// Shared declarations of the riskplan._core binding files (one per C++ module).
#include <pybind11/pybind11.h>

namespace riskplan::bindings {
void bind_mdp(pybind11::module_& m);
void bind_ppddl(pybind11::module_& m);
void bind_mapping(pybind11::module_& m);
void bind_motion(pybind11::module_& m);
}  // namespace riskplan::bindings
