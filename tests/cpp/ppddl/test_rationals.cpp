// The exact rationals of the outcome distributions (detail::Q): values against an independent
// big-integer computation, and results that do not depend on the representation of a value
// (q_add and q_mul leave small results unreduced).

#include <gtest/gtest.h>

#include <boost/multiprecision/cpp_int.hpp>
#include <cstdint>
#include <random>
#include <stdexcept>
#include <string>

#include "../../../cpp/ppddl/src/ground_internal.hpp"

namespace riskplan::ppddl::detail {
namespace {

using Big = boost::multiprecision::cpp_int;

Big big(__int128 v) {
  const bool neg = v < 0;
  unsigned __int128 u = neg ? static_cast<unsigned __int128>(0) - static_cast<unsigned __int128>(v)
                            : static_cast<unsigned __int128>(v);
  Big b = static_cast<std::uint64_t>(u >> 64);
  b <<= 64;
  b += static_cast<std::uint64_t>(u);
  return neg ? Big(-b) : b;
}

/// a == b as values.
bool equal_value(const Q& a, const Q& b) { return big(a.n) * big(b.d) == big(b.n) * big(a.d); }

/// The double of the lowest terms of n / d, converted as long double quotient (the conversion
/// the exact distributions always made).
double reference_double(const Big& n, const Big& d) {
  const Big g = gcd(n, d);
  const Big rn = n / g, rd = d / g;
  return static_cast<double>(static_cast<long double>(rn) / static_cast<long double>(rd));
}

TEST(ExactRationals, EqualValuesGiveEqualDoublesAndText) {
  const Q third{1, 3};
  for (__int128 k : {__int128{2}, __int128{3} * 7, __int128{1} << 40, (__int128{1} << 70) * 5}) {
    const Q scaled{k, 3 * k};
    EXPECT_EQ(q_to_double(scaled), q_to_double(third));
    EXPECT_EQ(q_str(scaled), "1/3");
  }
  EXPECT_EQ(q_str(Q{6, 8}), "3/4");
  EXPECT_EQ(q_str(Q{0, 7}), "0");
  EXPECT_EQ(q_str(Q{-10, 4}), "-5/2");
}

TEST(ExactRationals, SumsAndProductsMatchBigIntegers) {
  // Random chains of products and sums of branch-like probabilities: small values (left
  // unreduced) and large ones (reduced on the way), against cpp_int.
  std::mt19937_64 rng(7);
  const std::int64_t nums[] = {1, 1, 2, 3, 4, 9, 19, 999983};
  const std::int64_t dens[] = {2, 3, 5, 10, 20, 100, 1000003, 1000000007};
  for (int trial = 0; trial < 400; ++trial) {
    Q q{1, 1};
    Big bn = 1, bd = 1;
    const int steps = 1 + static_cast<int>(rng() % 9);
    for (int s = 0; s < steps; ++s) {
      const std::int64_t den = dens[rng() % std::size(dens)];
      const std::int64_t num = nums[rng() % std::size(nums)] % den;
      const Q p = q_make(num == 0 ? 1 : num, den, "test");
      try {
        if (rng() % 3 == 0) {
          q = q_add(q, p, "test");
          bn = bn * big(p.d) + big(p.n) * bd;
          bd = bd * big(p.d);
        } else {
          q = q_mul(q, p, "test");
          bn *= big(p.n);
          bd *= big(p.d);
        }
      } catch (const std::overflow_error&) {
        // only where the lowest terms do not fit 128 bits
        const Big g = gcd(bn, bd);
        EXPECT_GT(boost::multiprecision::msb(bd / g), 125u);
        break;
      }
      ASSERT_GT(q.d, 0);
      ASSERT_TRUE(big(q.n) * bd == bn * big(q.d)) << q_str(q);
      EXPECT_EQ(q_to_double(q), reference_double(bn, bd)) << q_str(q);
    }
  }
}

TEST(ExactRationals, UnreducedSmallValuesDoNotOverflowWithLargeOnes) {
  // 2^31 / 2^31 is left unreduced by q_mul; times a value whose denominator needs 100 bits, the
  // product is that value (its lowest terms fit, so no overflow).
  const Q one = q_mul(Q{1, __int128{1} << 31}, Q{__int128{1} << 31, 1}, "test");
  EXPECT_TRUE(equal_value(one, Q{1, 1}));
  const Q large{3, (__int128{1} << 100) + 1};
  const Q p = q_mul(one, large, "test");
  EXPECT_TRUE(equal_value(p, large));
  EXPECT_EQ(q_to_double(p), q_to_double(large));
  const Q s = q_add(q_mul(Q{1, 6}, Q{3, 1}, "test"), large, "test");  // 3/6 unreduced + large
  EXPECT_TRUE(big(s.n) * big(large.d) * 2 == (big(large.d) + 2 * big(large.n)) * big(s.d));
  // a product whose lowest terms need more than 128 bits overflows, naming the context
  const Q huge{1, (__int128{1} << 100) + 7};
  try {
    q_mul(huge, huge, "the test action");
    FAIL() << "expected std::overflow_error";
  } catch (const std::overflow_error& e) {
    EXPECT_NE(std::string(e.what()).find("the test action"), std::string::npos);
  }
}

}  // namespace
}  // namespace riskplan::ppddl::detail
