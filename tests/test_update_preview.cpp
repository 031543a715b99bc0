// SPDX-License-Identifier: GPL-3.0-or-later
// In-place preview refresh (spec §10): set_svg_preview() and
// `dcurves render IN --update-preview`.
#include <dcurves/format/io.h>
#include <dcurves/format/svg.h>
#include <dcurves/image/image_io.h>
#include <dcurves/raster/render.h>

#include "testing.h"

#include <gtest/gtest.h>

#include <filesystem>

namespace dcurves {
namespace {

namespace fs = std::filesystem;
using testing::quote;

// An editor's file: a comment, Inkscape attributes, metadata, a layer.
const char* kEdited = R"(<?xml version="1.0" encoding="UTF-8"?>
<!-- drawn by hand -->
<svg xmlns="http://www.w3.org/2000/svg" xmlns:d="urn:dcurves:diffusion-curves"
     xmlns:inkscape="http://www.inkscape.org/namespaces/inkscape"
     d:version="1.0" width="40" height="20" viewBox="10 5 40 20" inkscape:version="1.2.2">
  <metadata><title>kept</title></metadata>
  <g inkscape:groupmode="layer" inkscape:label="Curves">
    <path d="M 30,0 L 30,30" d:left="0 #0000ff" d:right="0 #ff0000" stroke="#800080"/>
  </g>
</svg>
)";

Preview png_of(float r, float g, float b, int w = 8, int h = 4) {
  Image img;
  img.width = w;
  img.height = h;
  img.rgb.assign(std::size_t(w) * h * 3, 0.f);
  for (std::size_t k = 0; k < img.rgb.size(); k += 3) img.rgb[k] = r, img.rgb[k + 1] = g, img.rgb[k + 2] = b;
  auto bytes = encode_png(img);
  EXPECT_TRUE(bytes);
  return Preview{"image/png", *bytes};
}

TEST(SetSvgPreview, InsertsAPreviewAndKeepsEverythingElse) {
  const Preview p = png_of(1, 0, 0);
  auto out = set_svg_preview(kEdited, p);
  ASSERT_TRUE(out) << out.error().to_string();
  for (const char* kept : {"<!-- drawn by hand -->", "<?xml version=\"1.0\" encoding=\"UTF-8\"?>",
                           "inkscape:label=\"Curves\"", "<title>kept</title>", "inkscape:version=\"1.2.2\"",
                           "stroke=\"#800080\""})
    EXPECT_NE(out->find(kept), std::string::npos) << kept << "\n" << *out;
  // Over the viewBox, as the root's first child, with the file's prefix.
  EXPECT_NE(out->find("<image d:role=\"preview\" x=\"10\" y=\"5\" width=\"40\" height=\"20\""),
            std::string::npos)
      << *out;
  EXPECT_LT(out->find("<image"), out->find("<metadata>"));
  auto before = read_svg(kEdited);
  auto after = read_svg(*out);
  ASSERT_TRUE(before && after) << (after ? "" : after.error().to_string());
  ASSERT_TRUE(after->preview.has_value());
  EXPECT_EQ(after->preview->data, p.data);
  after->preview.reset();
  EXPECT_EQ(*after, *before);  // the same curves and canvas
}

TEST(SetSvgPreview, ReplacesTheExistingPreview) {
  auto once = set_svg_preview(kEdited, png_of(1, 0, 0));
  ASSERT_TRUE(once);
  const Preview blue = png_of(0, 0, 1);
  auto twice = set_svg_preview(*once, blue);
  ASSERT_TRUE(twice);
  std::size_t n = 0;
  for (std::size_t at = twice->find("role=\"preview\""); at != std::string::npos;
       at = twice->find("role=\"preview\"", at + 1))
    ++n;
  EXPECT_EQ(n, 1u);
  auto doc = read_svg(*twice);
  ASSERT_TRUE(doc && doc->preview);
  EXPECT_EQ(doc->preview->data, blue.data);
  EXPECT_EQ(twice->size(), once->size() - once->find("</svg>") + twice->find("</svg>"));
}

// Found by fuzz_svg_preview: the prefix "xlink" bound to another URI must
// not be declared twice (invalid XML); a free prefix is used instead.
TEST(SetSvgPreview, PrefixTakenByAnotherUri) {
  const std::string text =
      "<svg xmlns='http://www.w3.org/2000/svg' xmlns:xlink='urn:not-xlink'"
      " xmlns:dcv='urn:other' width='4' height='4'/>";
  auto out = set_svg_preview(text, png_of(0, 1, 0));
  ASSERT_TRUE(out) << out.error().to_string();
  EXPECT_NE(out->find("xmlns:xlink1=\"http://www.w3.org/1999/xlink\""), std::string::npos) << *out;
  EXPECT_NE(out->find("xmlns:dcv1=\"urn:dcurves:diffusion-curves\""), std::string::npos) << *out;
  EXPECT_NE(out->find("<image dcv1:role=\"preview\""), std::string::npos) << *out;
  auto again = set_svg_preview(*out, png_of(0, 1, 0));
  ASSERT_TRUE(again);
  EXPECT_EQ(*again, *out);  // idempotent
  // An undeclared prefix in use is not bound either (it would change the
  // meaning of those attributes).
  auto undeclared = set_svg_preview(
      "<svg xmlns='http://www.w3.org/2000/svg' width='4' height='4'><path dcv:left='x'/></svg>",
      png_of(0, 1, 0));
  ASSERT_TRUE(undeclared);
  EXPECT_NE(undeclared->find("<image dcv1:role=\"preview\""), std::string::npos) << *undeclared;
  // The rest of the text is kept byte for byte (single quotes too).
  EXPECT_NE(undeclared->find("<path dcv:left='x'/></svg>"), std::string::npos) << *undeclared;
  // Reserved (xml...) and malformed prefixes bound to our URI are not used.
  for (const char* decl : {"xmlns:xml='urn:dcurves:diffusion-curves'", "xmlns:8dcv='urn:dcurves:diffusion-curves'"}) {
    auto r = set_svg_preview(std::string("<svg xmlns='http://www.w3.org/2000/svg' ") + decl + "/>", png_of(0, 1, 0));
    ASSERT_TRUE(r) << decl;
    EXPECT_NE(r->find("<image dcv:role=\"preview\""), std::string::npos) << *r;
  }
}

TEST(SetSvgPreview, Errors) {
  auto bad = set_svg_preview("<svg xmlns='http://www.w3.org/2000/svg'>\n<g>", png_of(1, 1, 1));
  ASSERT_FALSE(bad);
  EXPECT_EQ(bad.error().code, ErrorCode::Parse);
  EXPECT_EQ(bad.error().line, 2);
  auto html = set_svg_preview("<html/>", png_of(1, 1, 1));
  ASSERT_FALSE(html);
  EXPECT_EQ(html.error().code, ErrorCode::Invalid);
  auto once = set_svg_preview(kEdited, png_of(1, 0, 0));
  std::string two = *once;
  const std::size_t img = two.find("<image");
  const std::size_t end = two.find("/>", img) + 2;
  two.insert(end, two.substr(img, end - img));
  auto dup = set_svg_preview(two, png_of(1, 0, 0));
  ASSERT_FALSE(dup);
  EXPECT_EQ(dup.error().code, ErrorCode::Invalid);
  // Found by fuzz_svg_preview: an attribute given twice is not XML.
  auto twice = set_svg_preview(
      "<svg xmlns='http://www.w3.org/2000/svg' xmlns:dcv='urn:a' xmlns:dcv='urn:dcurves:diffusion-curves'/>",
      png_of(1, 0, 0));
  ASSERT_FALSE(twice);
  EXPECT_EQ(twice.error().code, ErrorCode::Parse);
  EXPECT_FALSE(set_svg_preview(kEdited, Preview{"image/gif", {1, 2, 3}}));
  EXPECT_FALSE(set_svg_preview(kEdited, Preview{"image/png", {}}));
}

std::string cli() { return quote(testing::cli_path().string()); }

TEST(UpdatePreviewCli, RewritesTheFileInPlace) {
  const fs::path dir = testing::temp_dir();
  const fs::path f = dir / "edited.svg";
  testing::write_text(f, kEdited);
  std::string log;
  ASSERT_EQ(testing::run_command(cli() + " render " + quote(f.string()) + " --update-preview", &log), 0) << log;
  const std::string text = testing::read_text(f);
  EXPECT_NE(text.find("<!-- drawn by hand -->"), std::string::npos);
  EXPECT_NE(text.find("inkscape:label=\"Curves\""), std::string::npos);
  auto doc = read_svg(text);
  ASSERT_TRUE(doc && doc->preview) << (doc ? "no preview" : doc.error().to_string());
  auto img = decode_image(doc->preview->data.data(), doc->preview->data.size());
  ASSERT_TRUE(img);
  EXPECT_EQ(img->width, 40);  // the canvas size (never upscaled)
  EXPECT_EQ(img->height, 20);
  // The render's colours: left of x = 30 red (right side), right of it blue.
  EXPECT_GT(img->pixel(10, 5)[0], 0.9f);
  EXPECT_GT(img->pixel(10, 35)[2], 0.9f);
  // No temporary file is left beside it.
  int files = 0;
  for (const auto& e : fs::directory_iterator(dir)) files += e.is_regular_file();
  EXPECT_EQ(files, 1);
}

TEST(UpdatePreviewCli, FailureLeavesTheOriginal) {
  const fs::path dir = testing::temp_dir();
  struct Case {
    std::string name, text, expect;
  };
  const Case cases[] = {
      {"bad.svg", std::string(kEdited).replace(std::string(kEdited).find("#0000ff"), 7, "#zz"), "hexadecimal"},
      {"broken.svg", "<svg xmlns='http://www.w3.org/2000/svg'>", "XML"},
  };
  for (const Case& c : cases) {
    const fs::path f = dir / c.name;
    testing::write_text(f, c.text);
    std::string log;
    EXPECT_EQ(testing::run_command(cli() + " render " + quote(f.string()) + " --update-preview", &log), 1)
        << log;
    EXPECT_NE(log.find(c.expect), std::string::npos) << log;
    EXPECT_EQ(testing::read_text(f), c.text) << c.name;
  }
  std::string log;
  testing::write_text(dir / "old.xml", "<x/>");
  EXPECT_EQ(testing::run_command(cli() + " render " + quote((dir / "old.xml").string()) + " --update-preview", &log), 1);
  EXPECT_NE(log.find("needs an .svg or .svgz input"), std::string::npos) << log;
  EXPECT_EQ(testing::run_command(cli() + " render " + quote((dir / "old.xml").string()), &log), 1);
  EXPECT_NE(log.find("--update-preview"), std::string::npos) << log;
  int files = 0;
  for (const auto& e : fs::directory_iterator(dir)) files += e.is_regular_file();
  EXPECT_EQ(files, 3);  // no temporary files
}

}  // namespace
}  // namespace dcurves
