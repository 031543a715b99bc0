// SPDX-License-Identifier: GPL-3.0-or-later
// The SVG attribute values shared by the readers (format/svg_values.h):
// style declarations, lengths and the viewBox.
#include "svg_values.h"

#include <gtest/gtest.h>

namespace dcurves::detail {
namespace {

std::vector<std::pair<std::string, std::string>> decls(std::string_view s) {
  std::vector<std::pair<std::string, std::string>> out;
  for (const StyleDeclaration& d : parse_style(s)) out.emplace_back(d.name, d.value);
  return out;
}

using Decls = std::vector<std::pair<std::string, std::string>>;

TEST(SvgValues, StyleDeclarations) {
  EXPECT_EQ(decls("fill:none;stroke:#ff0000;stroke-width:4"),
            (Decls{{"fill", "none"}, {"stroke", "#ff0000"}, {"stroke-width", "4"}}));
  EXPECT_EQ(decls("  Stroke : red !important ; ;"), (Decls{{"stroke", "red"}}));
  EXPECT_EQ(decls("stroke:/* a; b */blue;fill:url(\"a;b\") red; x: rgb(1,2,3)"),
            (Decls{{"stroke", "blue"}, {"fill", "url(\"a;b\") red"}, {"x", "rgb(1,2,3)"}}));
  EXPECT_EQ(decls("garbage; :1; fill"), Decls{});  // malformed declarations are dropped
  EXPECT_EQ(decls("a:1 /* unterminated"), (Decls{{"a", "1"}}));
}

TEST(SvgValues, Lengths) {
  EXPECT_EQ(*parse_length("12"), 12);
  EXPECT_EQ(*parse_length(" 1in "), 96);
  EXPECT_DOUBLE_EQ(*parse_length("25.4mm"), 96);
  EXPECT_EQ(parse_length("5%").error().code, ErrorCode::Unsupported);
  EXPECT_EQ(parse_length("5 furlongs").error().code, ErrorCode::Parse);
  EXPECT_EQ(parse_length("px").error().code, ErrorCode::Parse);
}

TEST(SvgValues, ViewBox) {
  auto v = parse_view_box(" -1,2 3.5 4 ");
  ASSERT_TRUE(v.ok());
  EXPECT_EQ(v->x, -1);
  EXPECT_EQ(v->y, 2);
  EXPECT_EQ(v->width, 3.5);
  EXPECT_EQ(v->height, 4);
  EXPECT_EQ(parse_view_box("0 0 1").error().code, ErrorCode::Parse);
  EXPECT_EQ(parse_view_box("0 0 1 1 1").error().code, ErrorCode::Parse);
  EXPECT_EQ(parse_view_box("0 0 0 1").error().code, ErrorCode::Invalid);
}

}  // namespace
}  // namespace dcurves::detail
