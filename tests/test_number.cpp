// SPDX-License-Identifier: GPL-3.0-or-later
// Locale-independent number grammar (SVG/CSS) and deterministic formatting.
#include "number.h"

#include <gtest/gtest.h>

#include <clocale>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <random>

using namespace dcurves::detail;

namespace {
// Parses numbers one after another, the way path data is read.
std::vector<double> scan(std::string_view s) {
  std::vector<double> out;
  std::size_t pos = 0;
  skip_space(s, pos);
  double v;
  while (parse_number(s, pos, v)) {
    out.push_back(v);
    skip_comma_space(s, pos);
  }
  return out;
}
}  // namespace

TEST(ParseNumber, CompactForms) {
  EXPECT_EQ(scan(".5.5"), (std::vector<double>{0.5, 0.5}));
  EXPECT_EQ(scan("1-2"), (std::vector<double>{1, -2}));
  EXPECT_EQ(scan("1e-3 1E+2,+4"), (std::vector<double>{1e-3, 100, 4}));
  EXPECT_EQ(scan("-.5e1"), (std::vector<double>{-5}));
  EXPECT_EQ(scan("10."), (std::vector<double>{10}));
}

TEST(ParseNumber, ExponentNeedsDigits) {
  std::string_view s = "1em";
  std::size_t pos = 0;
  double v;
  ASSERT_TRUE(parse_number(s, pos, v));
  EXPECT_EQ(v, 1);
  EXPECT_EQ(pos, 1u);
}

TEST(ParseNumber, RejectsNonNumbers) {
  for (std::string_view s : {"", ".", "-", "+.", "e5", "nan", "inf", "0x10"}) {
    std::size_t pos = 0;
    double v;
    bool ok = parse_number(s, pos, v);
    // "0x10" parses the leading 0 only.
    if (s == "0x10") {
      EXPECT_TRUE(ok);
      EXPECT_EQ(pos, 1u);
    } else {
      EXPECT_FALSE(ok) << s;
      EXPECT_EQ(pos, 0u) << s;
    }
  }
}

TEST(ParseNumber, RejectsOverflowAcceptsUnderflow) {
  std::size_t pos = 0;
  double v = 7;
  EXPECT_FALSE(parse_number("1e999", pos, v));
  EXPECT_EQ(v, 7);
  pos = 0;
  EXPECT_TRUE(parse_number("1e-999", pos, v));
  EXPECT_EQ(v, 0);
}

TEST(ParseNumber, FullString) {
  EXPECT_EQ(parse_number_full("  42.5\n"), 42.5);
  EXPECT_FALSE(parse_number_full("42px").has_value());
  EXPECT_FALSE(parse_number_full("").has_value());
}

TEST(ParseNumber, IgnoresLocale) {
  const char* old = std::setlocale(LC_NUMERIC, nullptr);
  std::string saved = old ? old : "C";
  if (!std::setlocale(LC_NUMERIC, "de_DE.UTF-8")) GTEST_SKIP() << "de_DE locale not installed";
  EXPECT_EQ(parse_number_full("1.25"), 1.25);
  EXPECT_EQ(format_number(1.25, 4), "1.25");
  std::setlocale(LC_NUMERIC, saved.c_str());
}

TEST(FormatNumber, TrimsAndRounds) {
  EXPECT_EQ(format_number(1.5, 4), "1.5");
  EXPECT_EQ(format_number(2.0, 4), "2");
  EXPECT_EQ(format_number(-0.00001, 4), "0");
  EXPECT_EQ(format_number(-0.0, 4), "0");
  EXPECT_EQ(format_number(0.123456789, 6), "0.123457");
  EXPECT_EQ(format_number(1234567.0, 2), "1234567");
  EXPECT_EQ(format_number(-3.25, 1), "-3.2");  // round-half-even on the exact binary value
}

TEST(FormatNumber, ParseOfFormatIsAFixedPoint) {
  for (double v : {0.1, 1.0 / 3, 123.456789, -7.000049, 1e-7, 511.99995}) {
    std::string a = format_number(v, 4);
    std::string b = format_number(*parse_number_full(a), 4);
    EXPECT_EQ(a, b) << v;
  }
}

TEST(FormatNumber, HugeValuesStayParseable) {
  for (double v : {3.8e75, -1.7976931348623157e308, 1e300}) {
    std::string t = format_number(v, 4);
    auto back = parse_number_full(t);
    ASSERT_TRUE(back.has_value()) << t.substr(0, 40);
    EXPECT_EQ(*back, v);
  }
}

// The exact form reads back as the same double, for every kind of value.
TEST(FormatShortest, ReadsBackExactly) {
  const double denorm_min = std::numeric_limits<double>::denorm_min();
  const double values[] = {0.00004, 1.0000001, 1.0000002, 1.0 / 3, 2.0 / 3 * 100, 1e7 / 3,
                           0.1 + 0.2, 4e-5, 1e-6, 9.999999999999999e-7, 1e21, 9.999999999999998e20,
                           1e-300, 1.7976931348623157e308, -1.7976931348623157e308,
                           std::numeric_limits<double>::min(), denorm_min, 3 * denorm_min,
                           -denorm_min, 123456789.123456789, -0.5, 65536, 0.1234567890123456789};
  for (double v : values) {
    const std::string t = format_shortest(v);
    auto back = parse_number_full(t);
    ASSERT_TRUE(back.has_value()) << t;
    EXPECT_EQ(*back, v) << t;
    EXPECT_EQ(format_number(v, kExact), t);
    EXPECT_EQ(format_shortest(*back), t);  // a fixed point
  }
  // Random bit patterns: every finite double.
  std::mt19937_64 rng(7);
  for (int n = 0; n < 100000; ++n) {
    const std::uint64_t bits = rng();
    double v;
    std::memcpy(&v, &bits, sizeof v);
    if (!std::isfinite(v)) continue;
    const std::string t = format_shortest(v);
    auto back = parse_number_full(t);
    ASSERT_TRUE(back.has_value()) << t;
    ASSERT_EQ(*back, v) << t;
  }
}

// Values read from short decimal text are written as that text: positional
// in [1e-6, 2^53), an exponent outside; zero of either sign is "0".
TEST(FormatShortest, OrdinaryValuesKeepTheirText) {
  for (const char* t : {"0", "20", "26.6667", "0.5", "7.25", "-3.25", "65536", "0.00004", "0.000001",
                        "10000000", "9007199254740991", "1.2345678901234568e+20", "1e+16", "5e-07", "1e-300", "5e-324",
                        "0.3333333333333333", "26.666666666666668"})
    EXPECT_EQ(format_shortest(*parse_number_full(t)), t);
  EXPECT_EQ(format_shortest(-0.0), "0");
  // The values of the issue: rounding to 4 or 6 decimals lost them.
  EXPECT_EQ(format_number(0.00004, 4), "0");
  EXPECT_EQ(format_number(1.0000001, 6), format_number(1.0000002, 6));
  EXPECT_NE(format_shortest(1.0000001), format_shortest(1.0000002));
}

// Underflow below the smallest denormal still reads as 0; denormals are kept.
TEST(ParseNumber, KeepsDenormals) {
  EXPECT_EQ(parse_number_full("5e-324"), std::numeric_limits<double>::denorm_min());
  EXPECT_EQ(parse_number_full("1e-310"), 1e-310);
  EXPECT_EQ(parse_number_full("1e-400"), 0.0);
}
