// SPDX-License-Identifier: GPL-3.0-or-later
// Colours and the stops grammar of dcv:left, dcv:right and dcv:blur
// (format/svg_color.h), and base64 (format/base64.h).
#include "base64.h"
#include "svg_color.h"

#include <gtest/gtest.h>

namespace dcurves::detail {
namespace {

Rgb color(std::string_view s) {
  std::size_t pos = 0;
  auto r = parse_color(s, pos);
  EXPECT_TRUE(r.ok()) << s << ": " << (r.ok() ? "" : r.error().message);
  EXPECT_EQ(pos, s.size()) << s;
  return r.ok() ? *r : Rgb(-1);
}

Error color_error(std::string_view s) {
  std::size_t pos = 0;
  auto r = parse_color(s, pos);
  EXPECT_FALSE(r.ok()) << s;
  return r.ok() ? Error{} : r.error();
}

TEST(SvgColor, Hex) {
  EXPECT_EQ(color("#ff8000"), Rgb(1, 128 / 255.0, 0));
  EXPECT_EQ(color("#FF8000"), Rgb(1, 128 / 255.0, 0));
  EXPECT_EQ(color("#f80"), Rgb(1, 136 / 255.0, 0));
}

TEST(SvgColor, ColorSrgb) {
  EXPECT_EQ(color("color(srgb 0.5 0.25 1)"), Rgb(0.5, 0.25, 1));
  EXPECT_EQ(color("color( srgb  .5\t0 1e-1 )"), Rgb(0.5, 0, 0.1));
}

TEST(SvgColor, Rgb) {
  EXPECT_EQ(color("rgb(255,0,51)"), Rgb(1, 0, 0.2));
  EXPECT_EQ(color("rgb( 255 , 0 , 51 )"), Rgb(1, 0, 0.2));
  EXPECT_EQ(color("rgb(100%, 50%, 0%)"), Rgb(1, 0.5, 0));
}

TEST(SvgColor, SyntaxErrors) {
  struct Case {
    const char* s;
    const char* message;
  } cases[] = {
      {"#ff00", "expected 3 or 6 hexadecimal digits after '#' at character 1"},
      {"#ff00001", "expected 3 or 6 hexadecimal digits after '#' at character 1"},
      {"#ff000g", "expected 3 or 6 hexadecimal digits after '#' at character 1"},
      {"red", "expected a colour (#rgb, #rrggbb, color(srgb r g b) or rgb(r, g, b)) at character 0"},
      {"color(display-p3 1 0 0)", "expected 'srgb' (the only colour space of color()) at character 6"},
      {"color(srgb 1 0)", "expected whitespace at character 14"},
      {"color(srgb 1 0 0", "expected ')' at character 16"},
      {"color(srgb 1,0,0)", "expected whitespace at character 12"},
      {"rgb(1 2 3)", "expected ',' at character 6"},
      {"rgb(1,2,)", "expected a number at character 8"},
  };
  for (const auto& c : cases) {
    Error e = color_error(c.s);
    EXPECT_EQ(e.code, ErrorCode::Parse) << c.s;
    EXPECT_EQ(e.message, c.message) << c.s;
  }
}

TEST(SvgColor, OutOfRangeIsInvalid) {
  struct Case {
    const char* s;
    const char* message;
  } cases[] = {
      {"color(srgb 1.5 0 0)", "color(srgb) component 1.5 is outside [0,1]"},
      {"color(srgb 0 -0.1 0)", "color(srgb) component -0.1 is outside [0,1]"},
      {"rgb(256,0,0)", "rgb() component 256 is outside [0,255]"},
      {"rgb(0,-1,0)", "rgb() component -1 is outside [0,255]"},
      {"rgb(0,0,101%)", "rgb() component 101% is outside [0%,100%]"},
      {"rgb(0,0.5,0)", "rgb() component 0.5 is not an integer"},
  };
  for (const auto& c : cases) {
    Error e = color_error(c.s);
    EXPECT_EQ(e.code, ErrorCode::Invalid) << c.s;
    EXPECT_EQ(e.message, c.message) << c.s;
  }
}

TEST(SvgStops, Grammar) {
  auto r = parse_color_stops(" 0 #ff0000 ; 0.5\tcolor(srgb 0 1 0);1  rgb(0,0,255) ; ", 100);
  ASSERT_TRUE(r.ok()) << r.error().message;
  ASSERT_EQ(r->size(), 3u);
  EXPECT_EQ((*r)[0], (ColorStop{0, {1, 0, 0}}));
  EXPECT_EQ((*r)[1], (ColorStop{0.5, {0, 1, 0}}));
  EXPECT_EQ((*r)[2], (ColorStop{1, {0, 0, 1}}));
  auto one = parse_color_stops("0.25 #000", 100);
  ASSERT_TRUE(one.ok());
  EXPECT_EQ(one->size(), 1u);
}

TEST(SvgStops, EqualPositionsAreAStep) {
  auto r = parse_color_stops("0 #000;0.5 #000;0.5 #fff;1 #fff", 100);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r->size(), 4u);
}

TEST(SvgStops, SyntaxErrors) {
  struct Case {
    const char* s;
    const char* message;
  } cases[] = {
      {"", "expected a stop position (a number) at character 0"},
      {"0#ff0000", "expected whitespace after the stop position at character 1"},
      {"0 #ff0000 1 #00ff00", "expected ';' at character 10"},
      {"0 #ff0000;;", "expected a stop position (a number) at character 10"},
      {"x #ff0000", "expected a stop position (a number) at character 0"},
      {"0 ", "expected a colour (#rgb, #rrggbb, color(srgb r g b) or rgb(r, g, b)) at character 2"},
      {"1e999 #fff", "expected a stop position (a number) at character 0"},
  };
  for (const auto& c : cases) {
    auto r = parse_color_stops(c.s, 100);
    ASSERT_FALSE(r.ok()) << c.s;
    EXPECT_EQ(r.error().code, ErrorCode::Parse) << c.s;
    EXPECT_EQ(r.error().message, c.message) << c.s;
  }
}

TEST(SvgStops, NotSortedIsInvalid) {
  auto r = parse_color_stops("0.5 #000;0.25 #fff", 100);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, ErrorCode::Invalid);
  EXPECT_EQ(r.error().message, "stops not sorted: position 0.25 after 0.5");
}

TEST(SvgStops, PositionOutsideUnitIntervalIsInvalid) {
  for (const char* s : {"1.5 #000", "-0.1 #000", "0 #000;1.0001 #fff"}) {
    auto r = parse_color_stops(s, 100);
    ASSERT_FALSE(r.ok()) << s;
    EXPECT_EQ(r.error().code, ErrorCode::Invalid) << s;
    EXPECT_NE(r.error().message.find("is outside [0,1]"), std::string::npos) << s;
  }
}

TEST(SvgStops, Limit) {
  auto r = parse_color_stops("0 #000;0.5 #000;1 #000", 2);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, ErrorCode::Limit);
  EXPECT_TRUE(parse_color_stops("0 #000;1 #000", 2).ok());
}

TEST(SvgStops, Blur) {
  auto r = parse_blur_stops("0 0; 0.5 2.5 ;1 1e1", 100);
  ASSERT_TRUE(r.ok());
  ASSERT_EQ(r->size(), 3u);
  EXPECT_EQ((*r)[1], (BlurStop{0.5, 2.5}));
  EXPECT_EQ((*r)[2], (BlurStop{1, 10}));
  auto neg = parse_blur_stops("0 -1", 100);
  ASSERT_FALSE(neg.ok());
  EXPECT_EQ(neg.error().code, ErrorCode::Invalid);
  EXPECT_EQ(neg.error().message, "blur sigma -1 is negative");
  auto bad = parse_blur_stops("0 #fff", 100);
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.error().message, "expected a blur sigma (a number) at character 2");
}

std::string written(const Rgb& c, int precision = 6) {
  std::string s;
  append_color(s, c, precision);
  return s;
}

TEST(SvgColorWrite, HexWhenEightBit) {
  EXPECT_EQ(written({1, 0, 128 / 255.0}), "#ff0080");
  EXPECT_EQ(written({1 / 255.0, 254 / 255.0, 0.2}), "#01fe33");
}

TEST(SvgColorWrite, ColorSrgbOtherwise) {
  EXPECT_EQ(written({0.5, 0, 1}), "color(srgb 0.5 0 1)");
  EXPECT_EQ(written({0.123456789, 0, 1}), "color(srgb 0.123457 0 1)");
}

TEST(SvgColorWrite, ChoiceIsStableUnderRoundTrip) {
  // 0.2000001 writes as 0.2 at 6 digits, which reads back as 51/255: so it is
  // written as hex from the start, and stays hex.
  EXPECT_EQ(written({0.2000001, 0, 0}), "#330000");
  for (double v : {0.1, 0.3333333, 0.5, 0.50196, 0.501961, 0.0039215}) {
    std::string s = written({v, v, v});
    std::size_t pos = 0;
    auto back = parse_color(s, pos);
    ASSERT_TRUE(back.ok()) << s;
    EXPECT_EQ(written(*back), s) << v;
  }
}

TEST(SvgColorWrite, HexRounds) {
  EXPECT_EQ(hex_color({0.5, 0.5, 0.5}), "#808080");
  EXPECT_EQ(hex_color({1.2, -0.1, 0.999}), "#ff00ff");
}

TEST(Base64, RoundTrip) {
  std::vector<std::uint8_t> all;
  for (int i = 0; i < 256; ++i) all.push_back(std::uint8_t(i));
  for (std::size_t n : {0u, 1u, 2u, 3u, 4u, 5u, 256u}) {
    std::vector<std::uint8_t> v(all.begin(), all.begin() + n);
    std::string e = base64_encode(v);
    EXPECT_EQ(e.size() % 4, 0u);
    auto d = base64_decode(e);
    ASSERT_TRUE(d.has_value()) << e;
    EXPECT_EQ(*d, v);
  }
}

TEST(Base64, KnownVectors) {
  auto enc = [](std::string_view s) {
    return base64_encode({reinterpret_cast<const std::uint8_t*>(s.data()), s.size()});
  };
  EXPECT_EQ(enc("f"), "Zg==");
  EXPECT_EQ(enc("fo"), "Zm8=");
  EXPECT_EQ(enc("foo"), "Zm9v");
  EXPECT_EQ(enc("foobar"), "Zm9vYmFy");
  auto d = base64_decode(" Zm9v\nYmE=\n");
  ASSERT_TRUE(d);
  EXPECT_EQ(std::string(d->begin(), d->end()), "fooba");
  auto unpadded = base64_decode("Zm8");
  ASSERT_TRUE(unpadded);
  EXPECT_EQ(std::string(unpadded->begin(), unpadded->end()), "fo");
}

TEST(Base64, Errors) {
  EXPECT_FALSE(base64_decode("Zm9v!"));
  EXPECT_FALSE(base64_decode("Z"));
  EXPECT_FALSE(base64_decode("Zg=a"));
  EXPECT_FALSE(base64_decode("Zg="));
  EXPECT_FALSE(base64_decode("Zm9v="));
}

}  // namespace
}  // namespace dcurves::detail
