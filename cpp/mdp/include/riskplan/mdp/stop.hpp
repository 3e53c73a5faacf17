#pragma once
/// @file
/// Why a budgeted computation (an explicit solve, a heuristic search, grounding) stopped before
/// it finished. Results carry it as a value, so callers never read it out of message text.

#include <string_view>

namespace riskplan::mdp {

/// The budget that stopped a computation; None when it ran to completion.
enum class StopReason {
  None = 0,        ///< not stopped: the computation finished
  TimeLimit,       ///< its wall-clock limit (time_limit_s)
  ExpansionLimit,  ///< a search's expansion limit
  SweepLimit,      ///< an explicit solve's sweep limit (max_sweeps)
  StateLimit,      ///< a state limit (the explicit model or the search's envelope)
  MemoryLimit,     ///< a memory limit
};

/// The reason's snake_case name ("none", "time_limit", "expansion_limit", "sweep_limit",
/// "state_limit", "memory_limit"): the text of `stopped_by` in JSON and in Python.
constexpr std::string_view to_string(StopReason r) noexcept {
  switch (r) {
    case StopReason::None: return "none";
    case StopReason::TimeLimit: return "time_limit";
    case StopReason::ExpansionLimit: return "expansion_limit";
    case StopReason::SweepLimit: return "sweep_limit";
    case StopReason::StateLimit: return "state_limit";
    case StopReason::MemoryLimit: return "memory_limit";
  }
  return "none";
}

}  // namespace riskplan::mdp
