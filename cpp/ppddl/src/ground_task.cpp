// ground() on the parser's result.

#include "riskplan/ppddl/ground.hpp"
#include "riskplan/ppddl/parser.hpp"

namespace riskplan::ppddl {

std::unique_ptr<GroundModel> ground(const ParsedTask& task, const GroundOptions& options) {
  return ground(task.domain, task.problem, options);
}

}  // namespace riskplan::ppddl
