// SPDX-License-Identifier: GPL-3.0-or-later
// The portable floating-point <charconv> (include/dcurves/core/charconv.h),
// which the browser build uses, against GCC's std::to_chars/from_chars: the
// same text for the same value, the same value for the same text.
#include <dcurves/core/charconv.h>

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <string>
#include <vector>

namespace {

namespace portable = dcurves::portable;

std::string std_text(double v) {
  char b[512];
  auto r = std::to_chars(b, b + sizeof b, v);
  return std::string(b, r.ptr);
}
std::string our_text(double v) {
  char b[512];
  auto r = portable::to_chars(b, b + sizeof b, v);
  EXPECT_EQ(r.ec, std::errc());
  return std::string(b, r.ptr);
}

// Doubles of every magnitude: random bit patterns (finite), random short
// decimals, integers around 2^53, powers of ten and the edges.
std::vector<double> samples() {
  std::mt19937_64 rng(20261218);
  std::vector<double> v = {0.0, -0.0, 1.0, -1.0, 0.1, 0.5, 1e-6, 9.999999e-7, 1e21, 1e22, 1e23, 123456789.0,
                           0x1p53, 0x1p53 + 2, 0x1p52 + 0.5, 5e-324, 2.2250738585072014e-308,
                           std::numeric_limits<double>::max(), 1.7976931348623157e308, 0.3, 2.0 / 3.0, 100000.0,
                           1e5 + 1, 65536, 1e-5, 0.0001, 1234.5678};
  for (int i = 0; i < 20000; ++i) {
    const double d = std::bit_cast<double>(rng());
    if (std::isfinite(d)) v.push_back(d);
  }
  std::uniform_int_distribution<int> digits(1, 17), ex(-30, 30);
  for (int i = 0; i < 20000; ++i) {
    const std::string s = std::to_string(rng() % 100000000000000000ULL).substr(0, digits(rng)) + "e" + std::to_string(ex(rng));
    v.push_back(std::strtod(s.c_str(), nullptr));
  }
  for (int e = -320; e <= 308; ++e) v.push_back(std::pow(10.0, e));
  return v;
}

TEST(Charconv, ShortestMatchesStd) {
  for (double v : samples()) ASSERT_EQ(our_text(v), std_text(v)) << "value bits " << std::bit_cast<std::uint64_t>(v);
}

TEST(Charconv, ShortestFixedAndScientificMatchStd) {
  for (double v : samples()) {
    for (auto fmt : {std::chars_format::fixed, std::chars_format::scientific}) {
      char a[512], b[512];
      auto ra = std::to_chars(a, a + sizeof a, v, fmt);
      auto rb = portable::to_chars(b, b + sizeof b, v, fmt);
      ASSERT_EQ(std::string(b, rb.ptr), std::string(a, ra.ptr)) << "fmt " << int(fmt) << " bits "
                                                                 << std::bit_cast<std::uint64_t>(v);
    }
  }
}

TEST(Charconv, FixedPrecisionMatchesStd) {
  std::mt19937_64 rng(7);
  for (double v : samples()) {
    if (std::abs(v) > 1e30) continue;
    const int p = int(rng() % 12);
    char a[512], b[512];
    auto ra = std::to_chars(a, a + sizeof a, v, std::chars_format::fixed, p);
    auto rb = portable::to_chars(b, b + sizeof b, v, std::chars_format::fixed, p);
    ASSERT_EQ(std::string(b, rb.ptr), std::string(a, ra.ptr)) << p;
  }
}

TEST(Charconv, FloatShortestMatchesStd) {
  std::mt19937 rng(3);
  for (int i = 0; i < 50000; ++i) {
    const float f = std::bit_cast<float>(std::uint32_t(rng()));
    if (!std::isfinite(f)) continue;
    char a[64], b[64];
    auto ra = std::to_chars(a, a + sizeof a, f);
    auto rb = portable::to_chars(b, b + sizeof b, f);
    ASSERT_EQ(std::string(b, rb.ptr), std::string(a, ra.ptr));
  }
}

TEST(Charconv, FromCharsMatchesStd) {
  std::vector<std::string> texts = {"0", "-0", "1", "0.5", ".5", "5.", "1e10", "1E-5", "-2.5e+3", "1e", "1e+",
                                    "12abc", "0.000000000000000000000000001", "179769313486231570000000000000000000"
                                    "00000000000000000000000000000000000000000000000000000000000000000000000000000000"
                                    "00000000000000000000000000000000000000000000000000000000000000000000000000000000"
                                    "00000000000000000000000000000000000000000000000000000000000000000000000000000000"
                                    "0000000000000000000000000000000000000000000000000000000000",
                                    "1e400", "-1e400", "4.9e-324", "2.4703282292062327e-324", "1e-400"};
  for (double v : samples()) texts.push_back(std_text(v));
  for (const std::string& t : texts) {
    double a = -7, b = -7;
    const auto ra = std::from_chars(t.data(), t.data() + t.size(), a, std::chars_format::general);
    const auto rb = portable::from_chars(t.data(), t.data() + t.size(), b);
    ASSERT_EQ(rb.ptr - t.data(), ra.ptr - t.data()) << t;
    ASSERT_EQ(rb.ec, ra.ec) << t;
    if (ra.ec == std::errc()) {
      ASSERT_EQ(std::bit_cast<std::uint64_t>(b), std::bit_cast<std::uint64_t>(a)) << t;
    }
  }
}

TEST(Charconv, InvalidAndTooSmallBuffers) {
  double v = 3;
  const std::string t = "+1";
  EXPECT_EQ(portable::from_chars(t.data(), t.data() + t.size(), v).ec, std::errc::invalid_argument);
  EXPECT_EQ(v, 3);
  char b[3];
  EXPECT_EQ(portable::to_chars(b, b + sizeof b, 0.125).ec, std::errc::value_too_large);
}

}  // namespace
