// What ground() reports and checks around the grounding itself: its budget errors, the
// validation of its options, and the exact rationals its probabilities are computed in.

#include <algorithm>
#include <sstream>
#include <stdexcept>
#include <string>

#include "ground_internal.hpp"
#include "riskplan/ppddl/ground.hpp"

namespace riskplan::ppddl {

namespace {
std::string grounding_budget_message(double limit, std::size_t actions, const std::string& problem,
                                     const std::string& stage) {
  std::ostringstream os;
  os << "grounding" << (problem.empty() ? "" : " problem " + problem) << " stopped at its time limit of " << limit
     << " s" << (stage.empty() ? "" : " while " + stage) << " after instantiating " << actions
     << " ground actions; raise the time limit (GroundOptions.time_limit_s, or the search time limit that the planner "
        "passes on) or simplify the problem";
  return os.str();
}
}  // namespace

GroundingBudgetExceeded::GroundingBudgetExceeded(double limit, std::size_t actions)
    : GroundingBudgetExceeded(limit, actions, "", "") {}

GroundingBudgetExceeded::GroundingBudgetExceeded(double limit, std::size_t actions, const std::string& prob,
                                                 const std::string& stage)
    : GroundingBudgetExceeded(grounding_budget_message(limit, actions, prob, stage), limit, actions, prob) {}

GroundingBudgetExceeded::GroundingBudgetExceeded(const std::string& message, double limit, std::size_t actions,
                                                 const std::string& prob)
    : std::runtime_error(message), limit_s(limit), ground_actions(actions), problem(prob) {}

namespace {
std::string grounding_memory_message(std::size_t limit, std::size_t estimated, std::size_t actions,
                                     const std::string& problem, const std::string& stage) {
  std::ostringstream os;
  os << "grounding" << (problem.empty() ? "" : " problem " + problem) << " stopped at its memory limit of " << limit
     << " bytes" << (stage.empty() ? "" : " while " + stage) << ": the ground actions and compiled model were estimated at "
     << estimated << " bytes after instantiating " << actions
     << " ground actions; raise the memory limit (GroundOptions.memory_limit_bytes, 0 for none) or simplify the problem";
  return os.str();
}
}  // namespace

GroundingMemoryExceeded::GroundingMemoryExceeded(std::size_t limit, std::size_t estimated, std::size_t actions,
                                                 const std::string& prob, const std::string& stage_name)
    : GroundingBudgetExceeded(grounding_memory_message(limit, estimated, actions, prob, stage_name), 0.0, actions, prob),
      limit_bytes(limit),
      estimated_bytes(estimated),
      stage(stage_name) {}

void GroundOptions::validate() const {
  if (state_limit == 0) throw std::invalid_argument("GroundOptions.state_limit must be positive");
  if (!(time_limit_s >= 0)) throw std::invalid_argument("GroundOptions.time_limit_s must be >= 0");
  if (progress && !(progress_interval_s > 0))
    throw std::invalid_argument("GroundOptions.progress_interval_s must be > 0 when progress is set");
  if (memory_limit_bytes != 0 && memory_limit_bytes < (std::size_t{1} << 20))
    throw std::invalid_argument("GroundOptions.memory_limit_bytes must be 0 (none) or at least 1 MiB (1048576 bytes)");
  if (costs != CostModel::FromFile && costs != CostModel::Unit)
    throw std::invalid_argument("GroundOptions.costs is not a valid CostModel");
}

// ---------------------------------------------------------------------------------------------
// Exact rationals
// ---------------------------------------------------------------------------------------------
namespace detail {
namespace {
__int128 gcd128(__int128 a, __int128 b) {
  if (a < 0) a = -a;
  if (b < 0) b = -b;
  while (b != 0) {
    __int128 t = a % b;
    a = b;
    b = t;
  }
  return a;
}
[[noreturn]] void overflow(const std::string& context) {
  throw std::overflow_error("exact probability arithmetic overflows 128 bits in " + context);
}
__int128 mul_checked(__int128 a, __int128 b, const std::string& context) {
  __int128 r;
  if (__builtin_mul_overflow(a, b, &r)) overflow(context);
  return r;
}
__int128 add_checked(__int128 a, __int128 b, const std::string& context) {
  __int128 r;
  if (__builtin_add_overflow(a, b, &r)) overflow(context);
  return r;
}
Q normalize(__int128 n, __int128 d) {
  if (d < 0) {
    n = -n;
    d = -d;
  }
  __int128 g = gcd128(n, d);
  if (g > 1) {
    n /= g;
    d /= g;
  }
  if (n == 0) d = 1;
  return Q{n, d};
}
}  // namespace

Q q_make(std::int64_t num, std::int64_t den, const std::string& context) {
  if (den == 0) throw std::invalid_argument("zero denominator in " + context);
  return normalize(num, den);
}
Q q_add(const Q& a, const Q& b, const std::string& context) {
  if (a.n == 0) return b;
  if (b.n == 0) return a;
  __int128 g = gcd128(a.d, b.d);
  __int128 d = mul_checked(a.d / g, b.d, context);
  __int128 n = add_checked(mul_checked(a.n, b.d / g, context), mul_checked(b.n, a.d / g, context), context);
  return normalize(n, d);
}
Q q_sub(const Q& a, const Q& b, const std::string& context) { return q_add(a, Q{-b.n, b.d}, context); }
Q q_mul(const Q& a, const Q& b, const std::string& context) {
  if (a.n == 0 || b.n == 0) return Q{0, 1};
  __int128 g1 = gcd128(a.n, b.d), g2 = gcd128(b.n, a.d);
  __int128 n = mul_checked(a.n / g1, b.n / g2, context);
  __int128 d = mul_checked(a.d / g2, b.d / g1, context);
  return normalize(n, d);
}
int q_cmp(const Q& a, const Q& b, const std::string& context) {
  Q diff = q_sub(a, b, context);
  return diff.n < 0 ? -1 : (diff.n > 0 ? 1 : 0);
}
double q_to_double(const Q& a) {
  return static_cast<double>(static_cast<long double>(a.n) / static_cast<long double>(a.d));
}
std::string q_str(const Q& a) {
  auto s128 = [](__int128 v) {
    if (v == 0) return std::string("0");
    bool neg = v < 0;
    unsigned __int128 u = neg ? static_cast<unsigned __int128>(-(v + 1)) + 1 : static_cast<unsigned __int128>(v);
    std::string out;
    while (u > 0) {
      out.push_back(static_cast<char>('0' + static_cast<int>(u % 10)));
      u /= 10;
    }
    if (neg) out.push_back('-');
    std::reverse(out.begin(), out.end());
    return out;
  };
  return a.d == 1 ? s128(a.n) : s128(a.n) + "/" + s128(a.d);
}
}  // namespace detail

}  // namespace riskplan::ppddl
