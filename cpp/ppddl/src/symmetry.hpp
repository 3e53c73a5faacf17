#pragma once
// Interchangeable objects of a task (symmetry.cpp).

#include <string>
#include <vector>

#include "riskplan/ppddl/ast.hpp"

namespace riskplan::ppddl::detail {

/// Classes (two or more members, each sorted as the problem declares them) of problem objects
/// that any permutation within a class maps the task onto itself: one declared type, named
/// nowhere in the domain (not a constant, not in an action) nor in the goal, in no initial fact
/// with another candidate of its type, and with the same initial facts (and fluent values) as
/// the others once the object itself is written "*". Sufficient, not necessary: symmetries
/// these rules do not see are not found.
std::vector<std::vector<std::string>> interchangeable_objects(const Domain& domain, const Problem& problem);

}  // namespace riskplan::ppddl::detail
