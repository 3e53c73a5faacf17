// What ground() reports and checks around the grounding itself: its budget errors, the
// validation of its options, and the exact rationals its probabilities are computed in.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>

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

namespace {
std::string grounding_size_message(std::size_t limit, std::size_t estimated, bool up_front, const std::string& action,
                                   const std::string& problem) {
  std::ostringstream os;
  os << "grounding" << (problem.empty() ? "" : " problem " + problem) << " refused: action '" << action << "' ";
  if (up_front) {
    os << "has ";
    if (estimated == std::numeric_limits<std::size_t>::max()) os << "more than " << estimated;
    else os << estimated;
    os << " bindings of its parameters (the product of their types' object counts), every one a ground action";
  } else {
    os << "brought the ground actions to " << estimated;
  }
  os << ", over the limit of " << limit
     << " ground actions; raise the ground action limit (GroundOptions.max_ground_actions, 0 for none) or simplify "
        "the problem";
  return os.str();
}
}  // namespace

GroundingSizeExceeded::GroundingSizeExceeded(std::size_t lim, std::size_t est, bool before, const std::string& act,
                                             std::size_t actions, const std::string& prob)
    : GroundingBudgetExceeded(grounding_size_message(lim, est, before, act, prob), 0.0, actions, prob),
      limit(lim),
      estimated(est),
      up_front(before),
      action(act) {}

void GroundOptions::validate() const {
  if (state_limit == 0) throw std::invalid_argument("GroundOptions.state_limit must be positive");
  if (!(time_limit_s >= 0)) throw std::invalid_argument("GroundOptions.time_limit_s must be >= 0");
  if (!(time_spent_s >= 0) || !std::isfinite(time_spent_s))
    throw std::invalid_argument("GroundOptions.time_spent_s must be finite and >= 0");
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
using U128 = unsigned __int128;

bool fits64(U128 x) { return (x >> 64) == 0; }

int ctz128(U128 x) {
  const auto lo = static_cast<std::uint64_t>(x);
  return lo != 0 ? __builtin_ctzll(lo) : 64 + __builtin_ctzll(static_cast<std::uint64_t>(x >> 64));
}

// Binary (Stein's) gcd: shifts and subtractions, no division (128-bit division is a slow
// library call, and the exact outcome distributions compute one gcd per rational operation).
std::uint64_t gcd64(std::uint64_t a, std::uint64_t b) {
  if (a == 0) return b;
  if (b == 0) return a;
  const int shift = __builtin_ctzll(a | b);
  a >>= __builtin_ctzll(a);
  do {
    b >>= __builtin_ctzll(b);
    if (a > b) std::swap(a, b);
    b -= a;
  } while (b != 0);
  return a << shift;
}

U128 gcd_u128(U128 a, U128 b) {
  if (a == 1 || b == 1) return 1;
  if (fits64(a) && fits64(b)) return gcd64(static_cast<std::uint64_t>(a), static_cast<std::uint64_t>(b));
  if (a == 0) return b;
  if (b == 0) return a;
  const int shift = ctz128(a | b);
  a >>= ctz128(a);
  while (!(fits64(a) && fits64(b))) {  // a odd, b > 0 here
    b >>= ctz128(b);
    if (a > b) std::swap(a, b);
    b -= a;
    if (b == 0) return a << shift;
  }
  return U128{gcd64(static_cast<std::uint64_t>(a), static_cast<std::uint64_t>(b))} << shift;
}

U128 magnitude(__int128 v) { return v < 0 ? U128{0} - static_cast<U128>(v) : static_cast<U128>(v); }

__int128 gcd128(__int128 a, __int128 b) { return static_cast<__int128>(gcd_u128(magnitude(a), magnitude(b))); }

/// x / g where g > 0 divides x, in 64-bit arithmetic where both fit.
__int128 div_exact(__int128 x, __int128 g) {
  if (g == 1) return x;
  const U128 m = magnitude(x);
  if (fits64(m) && fits64(static_cast<U128>(g))) {
    const auto q = static_cast<__int128>(static_cast<std::uint64_t>(m) / static_cast<std::uint64_t>(g));
    return x < 0 ? -q : q;
  }
  return x / g;
}

[[noreturn]] void overflow(const std::string& context) {
  throw std::overflow_error("exact probability arithmetic overflows 128 bits in " + context);
}
/// |v| < 2^63.
bool fits63(__int128 v) { return v < (__int128{1} << 63) && v > -(__int128{1} << 63); }
__int128 mul_checked(__int128 a, __int128 b, const std::string& context) {
  if (fits63(a) && fits63(b)) return a * b;  // |a b| < 2^126: no overflow (the common case)
  __int128 r;
  if (__builtin_mul_overflow(a, b, &r)) overflow(context);
  return r;
}
__int128 add_checked(__int128 a, __int128 b, const std::string& context) {
  __int128 r;
  if (__builtin_add_overflow(a, b, &r)) overflow(context);
  return r;
}
/// |n| and d below 2^63: sums and products of two such values cannot overflow.
bool small(const Q& q) { return fits63(q.n) && fits63(q.d); }
Q normalize(__int128 n, __int128 d) {
  if (d < 0) {
    n = -n;
    d = -d;
  }
  __int128 g = gcd128(n, d);
  if (g > 1) {
    n = div_exact(n, g);
    d = div_exact(d, g);
  }
  if (n == 0) d = 1;
  return Q{n, d};
}
/// a + b in lowest terms.
Q add_reduced(const Q& a, const Q& b, const std::string& context) {
  __int128 g = gcd128(a.d, b.d);
  __int128 d = mul_checked(div_exact(a.d, g), b.d, context);
  __int128 n = add_checked(mul_checked(a.n, div_exact(b.d, g), context), mul_checked(b.n, div_exact(a.d, g), context),
                           context);
  return normalize(n, d);
}
}  // namespace

Q q_make(std::int64_t num, std::int64_t den, const std::string& context) {
  if (den == 0) throw std::invalid_argument("zero denominator in " + context);
  return normalize(num, den);
}
Q q_add(const Q& a, const Q& b, const std::string& context) {
  if (a.n == 0) return b;
  if (b.n == 0) return a;
  if (!small(a) || !small(b)) return add_reduced(normalize(a.n, a.d), normalize(b.n, b.d), context);
  // Small values: no overflow (every product stays below 2^126); a small sum is left unreduced.
  const __int128 g = gcd128(a.d, b.d);
  const __int128 d = div_exact(a.d, g) * b.d;
  const __int128 n = a.n * div_exact(b.d, g) + b.n * div_exact(a.d, g);
  if (fits63(n) && fits63(d)) return Q{n, d};
  return normalize(n, d);
}
Q q_sub(const Q& a, const Q& b, const std::string& context) { return q_add(a, Q{-b.n, b.d}, context); }
Q q_mul(const Q& a, const Q& b, const std::string& context) {
  if (a.n == 0 || b.n == 0) return Q{0, 1};
  if (small(a) && small(b)) {
    // A product of small values is left unreduced when it stays small: no gcd (the exact
    // outcome distributions multiply every entry by each branch probability on its way).
    const __int128 n = a.n * b.n, d = a.d * b.d;
    if (fits63(n) && fits63(d)) return Q{n, d};
  }
  const Q x = normalize(a.n, a.d), y = normalize(b.n, b.d);
  __int128 g1 = gcd128(x.n, y.d), g2 = gcd128(y.n, x.d);
  __int128 n = mul_checked(div_exact(x.n, g1), div_exact(y.n, g2), context);
  __int128 d = mul_checked(div_exact(x.d, g2), div_exact(y.d, g1), context);
  // In lowest terms: x.n / g1 is prime to x.d (so to x.d / g2) and to y.d / g1, and likewise
  // y.n / g2; both denominators are positive.
  return Q{n, d};
}
int q_cmp(const Q& a, const Q& b, const std::string& context) {
  Q diff = q_sub(a, b, context);
  return diff.n < 0 ? -1 : (diff.n > 0 ? 1 : 0);
}
double q_to_double(const Q& a) {
  // Where the numerator and denominator convert to long double exactly (64-bit significand),
  // the quotient is the correctly rounded value, whatever the representation; beyond, the
  // lowest terms are converted, so that equal values give equal doubles.
  constexpr bool exact64 = std::numeric_limits<long double>::digits >= 64;
  if (exact64 && fits63(a.n) && fits63(a.d))  // (int64 to long double is a cheap conversion)
    return static_cast<double>(static_cast<long double>(static_cast<std::int64_t>(a.n)) /
                               static_cast<long double>(static_cast<std::int64_t>(a.d)));
  const Q r = exact64 && fits64(magnitude(a.n)) && fits64(static_cast<U128>(a.d)) ? a : normalize(a.n, a.d);
  return static_cast<double>(static_cast<long double>(r.n) / static_cast<long double>(r.d));
}
std::string q_str(const Q& q) {
  const Q a = normalize(q.n, q.d);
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
