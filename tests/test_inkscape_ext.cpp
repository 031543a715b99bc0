// SPDX-License-Identifier: GPL-3.0-or-later
// Tests of the Inkscape extension (inkscape/, version 0.1.0; issue #8).
//
// The effects are run the way Inkscape runs them: `python3 dcurves_ext.py
// --effect=… [--id=ID …] --output=OUT IN.svg` from the extension's folder,
// with Inkscape's own inkex module on PYTHONPATH; the output is checked with
// `dcurves validate`, `dcurves info` and the library's reader:
//   - Render: one preview, covering the canvas, decoding to the canvas size;
//     the curves and everything else of the document unchanged;
//   - Vectorize: curves over each selected image (embedded and linked), ids
//     unique, dcv namespace on the root, original hidden or deleted;
//   - errors: no image selected, the CLI missing, the CLI failing: non-zero
//     exit, a message, no output;
//   - once through the real Inkscape command line (RealInkscape.*): Inkscape
//     1.2 has extension actions only with a GUI, so it runs under xvfb-run.
// Missing python3 + inkex, Inkscape or xvfb-run make the tests skip with a
// message.
#include "testing.h"

#include "base64.h"  // private header of the format module

#include <dcurves/image/image_io.h>
#include <dcurves/format/document.h>
#include <dcurves/format/svg.h>

#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <span>
#include <string>
#include <vector>

namespace {

using namespace dcurves;
namespace dt = dcurves::testing;
namespace fs = std::filesystem;

constexpr double kMm = 96.0 / 25.4;  // canvas px per mm

fs::path ext_dir() { return dt::source_dir() / "inkscape"; }

// Inkscape's Python modules (inkex): $DCURVES_INKEX_DIR, else Debian's place.
fs::path inkex_dir() {
  if (const char* e = std::getenv("DCURVES_INKEX_DIR")) return fs::path(e);
  return "/usr/share/inkscape/extensions";
}

// The first Python interpreter that can import inkex (python3 on PATH, then
// the system one: a pyenv/conda python3 usually lacks lxml); empty when none,
// with the reason in *why.
const std::string& python(std::string* why = nullptr) {
  static std::string found, reason;
  static bool done = false;
  if (!done) {
    done = true;
    reason = "no python3 that can 'import inkex' from " + inkex_dir().string() +
             " (Debian: apt-get install inkscape python3-lxml python3-numpy python3-cssselect)";
    for (std::string candidate : {"python3", "/usr/bin/python3"}) {
      std::string path;
      if (dt::run_command("command -v " + dt::quote(candidate), &path) != 0) continue;
      path.erase(path.find_last_not_of("\r\n") + 1);
      std::string log;
      if (dt::run_command("PYTHONPATH=" + dt::quote(inkex_dir().string()) + " " + dt::quote(path) +
                              " -c 'import inkex'",
                          &log) == 0) {
        found = path;
        break;
      }
      log.erase(log.find_last_not_of("\r\n") + 1);
      reason += "; " + path + ": " + log.substr(log.rfind('\n') + 1);
    }
  }
  if (why) *why = reason;
  return found;
}

#define REQUIRE_INKEX()                                   \
  do {                                                    \
    std::string why_;                                     \
    if (python(&why_).empty()) GTEST_SKIP() << why_;      \
  } while (0)

std::string cli() { return dt::cli_path().string(); }

// Runs the extension script as Inkscape does. `env` adds variables
// (default: DCURVES = the CLI under test, and the CLI backend even where the
// dcurves Python module imports; python/tests/test_inkscape_backend.py
// compares the two backends). Returns the exit status.
int run_ext(const std::string& args, const fs::path& in, const fs::path& out, std::string* log,
            const std::string& env = "") {
  std::string command = "cd " + dt::quote(ext_dir().string()) + " && env PYTHONPATH=" +
                        dt::quote(inkex_dir().string()) + " DCURVES=" + dt::quote(cli()) +
                        " DCURVES_EXT_BACKEND=cli " + env + " " + dt::quote(python()) + " dcurves_ext.py " + args +
                        " --output=" + dt::quote(out.string()) + " " + dt::quote(in.string());
  return dt::run_command(command, log);
}

int count(const std::string& text, const std::string& needle) {
  int n = 0;
  for (std::size_t at = text.find(needle); at != std::string::npos;
       at = text.find(needle, at + needle.size()))
    ++n;
  return n;
}

Document read_or_fail(const fs::path& p) {
  Result<Document> r = read_svg_file(p.string());
  if (!r) {
    ADD_FAILURE() << "read_svg_file(" << p << "): " << r.error().to_string();
    return {};
  }
  return std::move(r).value();
}

void expect_valid(const fs::path& p) {
  std::string log;
  EXPECT_EQ(dt::run_command(dt::quote(cli()) + " validate " + dt::quote(p.string()), &log), 0)
      << log;
}

// `dcurves info --json` without the lines that name the file or the preview.
std::string info_curves(const fs::path& p) {
  std::string log, kept;
  EXPECT_EQ(dt::run_command(dt::quote(cli()) + " info --json " + dt::quote(p.string()), &log), 0)
      << log;
  std::size_t start = 0;
  while (start < log.size()) {
    std::size_t end = log.find('\n', start);
    if (end == std::string::npos) end = log.size();
    std::string line = log.substr(start, end - start);
    if (line.find("\"file\"") == std::string::npos && line.find("\"preview\"") == std::string::npos)
      kept += line + "\n";
    start = end + 1;
  }
  return kept;
}

// Width and height of an encoded image, decoded by OpenImageIO from the
// file `scratch` (written here).
std::array<int, 2> image_size(const std::vector<std::uint8_t>& bytes, const fs::path& scratch) {
  dt::write_text(scratch, std::string(bytes.begin(), bytes.end()));
  auto in = OIIO::ImageInput::open(scratch.string());
  if (!in) return {0, 0};
  return {in->spec().width, in->spec().height};
}

// A small test picture (PNG): dark blue, an orange disc and a green bar.
void write_picture(const fs::path& p, int w, int h) {
  std::vector<unsigned char> px(static_cast<std::size_t>(w) * h * 3);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      unsigned char* c = &px[(static_cast<std::size_t>(y) * w + x) * 3];
      double dx = x + 0.5 - w * 0.35, dy = y + 0.5 - h * 0.5;
      if (dx * dx + dy * dy < (h * 0.3) * (h * 0.3)) {
        c[0] = 240, c[1] = 150, c[2] = 40;
      } else if (x > w * 0.65 && x < w * 0.85 && y > h * 0.15 && y < h * 0.85) {
        c[0] = 60, c[1] = 200, c[2] = 90;
      } else {
        c[0] = 20, c[1] = 30, c[2] = 70;
      }
    }
  auto out = OIIO::ImageOutput::create(p.string());
  ASSERT_TRUE(out);
  ASSERT_TRUE(out->open(p.string(), OIIO::ImageSpec(w, h, 3, OIIO::TypeDesc::UINT8)));
  ASSERT_TRUE(out->write_image(OIIO::TypeDesc::UINT8, px.data()));
  out->close();
}

std::string data_url(const fs::path& png) {
  std::string bytes = dt::read_text(png);
  return "data:image/png;base64," +
         detail::base64_encode(std::span<const std::uint8_t>(
             reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size()));
}

// The start tag around position `at` of the text ("" when at is npos).
// (No std::regex: libstdc++'s recursion overflows on long base64 values.)
std::string tag_around(const std::string& text, std::size_t at) {
  if (at == std::string::npos) return "";
  std::size_t open = text.rfind('<', at), close = text.find('>', at);
  if (open == std::string::npos || close == std::string::npos) return "";
  return text.substr(open, close + 1 - open);
}

// The start tag of the element with this SVG id ("" when absent).
std::string start_tag(const std::string& text, const std::string& id) {
  return tag_around(text, text.find(" id=\"" + id + "\""));
}

// The root's start tag.
std::string root_tag(const std::string& text) { return tag_around(text, text.find("<svg")); }

struct Box {
  double x0, y0, x1, y1;
};

// Tight bounds (sampled finely) of the curves whose id starts with `prefix`.
Box curve_bounds(const Document& doc, const std::string& prefix, int* n) {
  Box b{1e300, 1e300, -1e300, -1e300};
  *n = 0;
  for (const Curve& c : doc.curves) {
    if (c.id.rfind(prefix, 0) != 0) continue;
    ++*n;
    for (std::size_t i = 0; i < c.segment_count(); ++i) {
      auto s = c.segment(i);
      for (int k = 0; k <= 64; ++k) {
        double t = k / 64.0, u = 1 - t;
        Vec2 p = u * u * u * s[0] + 3 * u * u * t * s[1] + 3 * u * t * t * s[2] + t * t * t * s[3];
        b = {std::min(b.x0, p.x), std::min(b.y0, p.y), std::max(b.x1, p.x), std::max(b.y1, p.y)};
      }
    }
  }
  return b;
}

void expect_inside(const Box& b, const Box& rect, const std::string& what) {
  const double tol = 0.01;
  EXPECT_GE(b.x0, rect.x0 - tol) << what;
  EXPECT_GE(b.y0, rect.y0 - tol) << what;
  EXPECT_LE(b.x1, rect.x1 + tol) << what;
  EXPECT_LE(b.y1, rect.y1 + tol) << what;
  // ... and they fill most of it (the picture has edges near its sides).
  EXPECT_GT(b.x1 - b.x0, 0.5 * (rect.x1 - rect.x0)) << what;
  EXPECT_GT(b.y1 - b.y0, 0.5 * (rect.y1 - rect.y0)) << what;
}

// Checks the document's single preview: PNG of the canvas size.
void expect_preview_of_canvas(const fs::path& out) {
  std::string text = dt::read_text(out);
  EXPECT_EQ(count(text, "role=\"preview\""), 1);
  Document doc = read_or_fail(out);
  ASSERT_TRUE(doc.preview.has_value());
  EXPECT_EQ(doc.preview->mime, "image/png");
  fs::path scratch = out.parent_path() / (out.stem().string() + "-preview.png");
  auto size = image_size(doc.preview->data, scratch);
  EXPECT_EQ(size[0], doc.canvas.pixel_width());
  EXPECT_EQ(size[1], doc.canvas.pixel_height());
}

const char* kInkscapeNs =
    "xmlns:inkscape=\"http://www.inkscape.org/namespaces/inkscape\" "
    "xmlns:sodipodi=\"http://sodipodi.sourceforge.net/DTD/sodipodi-0.dtd\" ";

// A sample dressed up as Inkscape saves it: namespaces, a namedview, a second
// layer with ordinary art; `extra` goes right after the root's start tag.
std::string inkscape_sample(const std::string& name, const std::string& extra) {
  std::string text = dt::read_text(dt::source_dir() / "samples" / (name + ".svg"));
  std::size_t svg = text.find("<svg ");
  text.insert(svg + 5, kInkscapeNs);
  std::size_t open_end = text.find('>', svg) + 1;
  text.insert(open_end, "\n  <sodipodi:namedview id=\"namedview1\" pagecolor=\"#ffffff\" "
                        "inkscape:zoom=\"1.5\"/>" + extra);
  std::size_t close = text.rfind("</svg>");
  text.insert(close, "  <g inkscape:groupmode=\"layer\" id=\"layer2\" inkscape:label=\"Notes\">"
                     "<rect id=\"note\" x=\"4\" y=\"4\" width=\"20\" height=\"10\" "
                     "fill=\"#ff0000\"/></g>\n");
  return text;
}

void expect_kept_inkscape_parts(const std::string& out) {
  EXPECT_NE(out.find("inkscape:zoom=\"1.5\""), std::string::npos);
  EXPECT_NE(out.find("id=\"namedview1\""), std::string::npos);
  EXPECT_NE(out.find("inkscape:label=\"Notes\""), std::string::npos);
  EXPECT_NE(start_tag(out, "note").find("fill=\"#ff0000\""), std::string::npos);
  EXPECT_EQ(count(out, "xmlns:dcv="), 1);
}

// ------------------------------------------------------------ (a) Render --

TEST(InkscapeExtRender, InsertsPreviewIntoSampleWithout) {
  REQUIRE_INKEX();
  fs::path dir = dt::temp_dir(), in = dir / "in.svg", out = dir / "out.svg";
  dt::write_text(in, inkscape_sample("soft-shape", ""));
  ASSERT_FALSE(read_or_fail(in).preview.has_value());
  std::string log;
  auto t0 = std::chrono::steady_clock::now();
  ASSERT_EQ(run_ext("--effect=render", in, out, &log), 0) << log;
  std::cout << "[ render ] soft-shape: "
            << std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count()
            << " s\n";
  expect_valid(out);
  EXPECT_EQ(info_curves(out), info_curves(in));
  EXPECT_EQ(read_or_fail(out).curves, read_or_fail(in).curves);
  expect_preview_of_canvas(out);
  std::string text = dt::read_text(out);
  // Inserted as the root's first child, covering the 512x384 canvas.
  std::size_t after_root = text.find('>', text.find("<svg")) + 1;
  std::size_t first_child = text.find_first_not_of(" \t\r\n", after_root);
  ASSERT_EQ(text.compare(first_child, 6, "<image"), 0) << text.substr(after_root, 200);
  std::string image = tag_around(text, first_child + 1);
  for (const char* attr : {"x=\"0\"", "y=\"0\"", "width=\"512\"", "height=\"384\"",
                           "preserveAspectRatio=\"none\"", "dcv:role=\"preview\""})
    EXPECT_NE(image.find(attr), std::string::npos) << attr << " in " << image.substr(0, 300);
  EXPECT_EQ(image.find("transform"), std::string::npos);
  expect_kept_inkscape_parts(text);
  EXPECT_NE(text.find("<!-- soft-shape"), std::string::npos);  // the comment
}

TEST(InkscapeExtRender, ReplacesStalePreviewInTransformedLayer) {
  REQUIRE_INKEX();
  fs::path dir = dt::temp_dir(), in = dir / "in.svg", out = dir / "out.svg";
  fs::path tiny = dir / "tiny.png";
  ASSERT_NO_FATAL_FAILURE(write_picture(tiny, 4, 3));
  // A stale 4x3 preview, locked, in a layer moved by (10.123456789, 20).
  dt::write_text(in, inkscape_sample("portrait",
                                     "\n  <g inkscape:groupmode=\"layer\" id=\"bg\" "
                                     "transform=\"translate(10.123456789,20)\"><image id=\"oldpreview\" "
                                     "sodipodi:insensitive=\"true\" dcv:role=\"preview\" x=\"3\" "
                                     "y=\"3\" width=\"4\" height=\"3\" xlink:href=\"" +
                                         data_url(tiny) + "\"/></g>"));
  Document before = read_or_fail(in);
  ASSERT_TRUE(before.preview.has_value());
  std::string log;
  ASSERT_EQ(run_ext("--effect=render --fast=false", in, out, &log), 0) << log;
  expect_valid(out);
  EXPECT_EQ(info_curves(out), info_curves(in));
  EXPECT_EQ(read_or_fail(out).curves, before.curves);
  expect_preview_of_canvas(out);
  EXPECT_NE(read_or_fail(out).preview, before.preview);
  std::string text = dt::read_text(out);
  // Updated in place: same element (id, lock, layer), the layer's move undone.
  std::string image = start_tag(text, "oldpreview");
  ASSERT_FALSE(image.empty()) << "the preview element was not kept";
  for (const char* attr :
       {"sodipodi:insensitive=\"true\"", "x=\"0\"", "y=\"0\"", "width=\"512\"", "height=\"512\"",
        "transform=\"matrix(1 0 0 1 -10.123456789 -20)\""})
    EXPECT_NE(image.find(attr), std::string::npos) << attr << " in " << image.substr(0, 300);
  // inkex rounds a transform it is asked for to 6 digits; the script must not.
  EXPECT_NE(start_tag(text, "bg").find("transform=\"translate(10.123456789,20)\""),
            std::string::npos)
      << start_tag(text, "bg");
  expect_kept_inkscape_parts(text);
}

// --------------------------------------------------------- (b) Vectorize --

// An Inkscape-like millimetre document (100 x 80 mm, viewBox in mm) with the
// picture twice: embedded in a layer moved by (5, 3), and linked (relative
// href) at the root with a transform and a box of another aspect ratio.
void write_photo_document(const fs::path& dir) {
  ASSERT_NO_FATAL_FAILURE(write_picture(dir / "photo.png", 80, 60));
  dt::write_text(dir / "in.svg",
                 std::string("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
                             "<svg xmlns=\"http://www.w3.org/2000/svg\" "
                             "xmlns:xlink=\"http://www.w3.org/1999/xlink\" ") +
                     kInkscapeNs +
                     "width=\"100mm\" height=\"80mm\" viewBox=\"0 0 100 80\">\n"
                     "  <sodipodi:namedview id=\"namedview1\" inkscape:zoom=\"1.5\"/>\n"
                     "  <g inkscape:groupmode=\"layer\" id=\"layer1\" inkscape:label=\"Photo\" "
                     "transform=\"translate(5,3)\">\n"
                     "    <image id=\"embedded\" x=\"10\" y=\"8\" width=\"64\" height=\"48\" "
                     "xlink:href=\"" +
                     data_url(dir / "photo.png") +
                     "\"/>\n"
                     "  </g>\n"
                     "  <image id=\"linked\" x=\"0\" y=\"0\" width=\"40\" height=\"40\" "
                     "transform=\"translate(50,30)\" xlink:href=\"photo.png\"/>\n"
                     "  <g inkscape:groupmode=\"layer\" id=\"layer2\" inkscape:label=\"Notes\">"
                     "<rect id=\"note\" x=\"4\" y=\"4\" width=\"20\" height=\"10\" "
                     "fill=\"#ff0000\"/></g>\n"
                     "</svg>\n");
}

// Where the two images are on the canvas (px).
const Box kEmbeddedRect{15 * kMm, 11 * kMm, 79 * kMm, 59 * kMm};
// 80x60 fitted into 40x40 (xMidYMid meet): 40x30, 5 mm down.
const Box kLinkedRect{50 * kMm, 35 * kMm, 90 * kMm, 65 * kMm};

TEST(InkscapeExtVectorize, EmbeddedAndLinkedImages) {
  REQUIRE_INKEX();
  fs::path dir = dt::temp_dir(), in = dir / "in.svg", out = dir / "out.svg";
  ASSERT_NO_FATAL_FAILURE(write_photo_document(dir));
  std::string log;
  auto t0 = std::chrono::steady_clock::now();
  ASSERT_EQ(run_ext("--effect=vectorize --id=embedded --id=linked --min_lifetime=2", in, out, &log),
            0)
      << log;
  std::cout << "[ vectorize ] two 80x60 images: "
            << std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count()
            << " s\n";
  expect_valid(out);
  Document doc = read_or_fail(out);
  int n_embedded = 0, n_linked = 0;
  expect_inside(curve_bounds(doc, "embedded-", &n_embedded), kEmbeddedRect, "embedded");
  expect_inside(curve_bounds(doc, "linked-", &n_linked), kLinkedRect, "linked");
  EXPECT_GT(n_embedded, 0);
  EXPECT_GT(n_linked, 0);
  EXPECT_EQ(n_embedded + n_linked, static_cast<int>(doc.curves.size()));
  for (const Curve& c : doc.curves) {
    ASSERT_TRUE(c.lifetime.has_value());
    EXPECT_GE(*c.lifetime, 2.0) << c.id;
  }
  std::string text = dt::read_text(out);
  expect_kept_inkscape_parts(text);
  EXPECT_NE(root_tag(text).find("xmlns:dcv=\"urn:dcurves:diffusion-curves\""), std::string::npos);
  // Default: the originals are hidden, not deleted.
  EXPECT_NE(start_tag(text, "embedded").find("display:none"), std::string::npos);
  EXPECT_NE(start_tag(text, "linked").find("display:none"), std::string::npos);

  // Again on the (hidden) embedded image, deleting it: fresh, unique ids.
  fs::path again = dir / "again.svg";
  ASSERT_EQ(run_ext("--effect=vectorize --id=embedded --original=delete --embed_preview=true", out,
                    again, &log),
            0)
      << log;
  expect_valid(again);
  Document doc2 = read_or_fail(again);
  int n_again = 0;
  expect_inside(curve_bounds(doc2, "embedded-2-", &n_again), kEmbeddedRect, "embedded again");
  EXPECT_GE(n_again, n_embedded);  // no --min_lifetime this time
  EXPECT_FALSE(doc2.preview.has_value());  // the CLI's rendering is no preview
  std::string text2 = dt::read_text(again);
  EXPECT_EQ(start_tag(text2, "embedded"), "");
  EXPECT_EQ(count(text2, "<image"), 2);  // linked + the rendering in the group

  // Render the result: the preview covers the millimetre canvas.
  fs::path rendered = dir / "rendered.svg";
  ASSERT_EQ(run_ext("--effect=render --fast=true", again, rendered, &log), 0) << log;
  expect_valid(rendered);
  expect_preview_of_canvas(rendered);
  std::string text3 = dt::read_text(rendered);
  std::string preview = tag_around(text3, text3.find("dcv:role=\"preview\""));
  EXPECT_NE(preview.find("width=\"100\" height=\"80\""), std::string::npos) << preview.substr(0, 200);
  EXPECT_EQ(read_or_fail(rendered).curves, doc2.curves);
}

// ----------------------------------------------------------------- errors --

TEST(InkscapeExtErrors, ReportedAndDocumentUnchanged) {
  REQUIRE_INKEX();
  fs::path dir = dt::temp_dir(), in = dir / "in.svg", out = dir / "out.svg";
  ASSERT_NO_FATAL_FAILURE(write_photo_document(dir));
  std::string log;

  // Nothing selected, or no image among the selection.
  EXPECT_NE(run_ext("--effect=vectorize", in, out, &log), 0);
  EXPECT_NE(log.find("select one or more bitmap images"), std::string::npos) << log;
  EXPECT_NE(run_ext("--effect=vectorize --id=note", in, out, &log), 0);
  EXPECT_NE(log.find("select one or more bitmap images"), std::string::npos) << log;
  EXPECT_FALSE(fs::exists(out));

  // The CLI missing: the message names what was looked for.
  for (const char* effect : {"--effect=render", "--effect=vectorize --id=embedded"}) {
    EXPECT_NE(run_ext(effect, in, out, &log, "DCURVES=/nonexistent/dcurves-cli"), 0);
    EXPECT_NE(log.find("cannot find the dcurves command-line program '/nonexistent/dcurves-cli'"),
              std::string::npos)
        << log;
    EXPECT_FALSE(fs::exists(out));
  }

  // The CLI failing: its own message is shown. render refuses animations.
  fs::path anim = dt::source_dir() / "samples" / "animation" / "sunrise.svg";
  EXPECT_NE(run_ext("--effect=render", anim, out, &log), 0);
  EXPECT_NE(log.find("dcurves render failed"), std::string::npos) << log;
  EXPECT_NE(log.find("animation"), std::string::npos) << log;
  EXPECT_FALSE(fs::exists(out));
  // Vectorizing into an animation would put curves outside its keyframes.
  std::string animation = dt::read_text(anim);
  animation.insert(animation.rfind("</svg>"),
                   "<image id=\"im\" width=\"8\" height=\"8\" href=\"photo.png\"/>");
  dt::write_text(dir / "animation.svg", animation);
  EXPECT_NE(run_ext("--effect=vectorize --id=im", dir / "animation.svg", out, &log), 0);
  EXPECT_NE(log.find("this document is an animation"), std::string::npos) << log;
  EXPECT_FALSE(fs::exists(out));
  // ... and vectorize refuses a broken bitmap.
  std::string text = dt::read_text(in);
  std::size_t at = text.find("base64,") + 7;
  text.replace(at, text.find('"', at) - at, "AAAAAAAA");
  dt::write_text(dir / "broken.svg", text);
  EXPECT_NE(run_ext("--effect=vectorize --id=embedded --id=linked", dir / "broken.svg", out, &log), 0);
  EXPECT_NE(log.find("dcurves vectorize failed"), std::string::npos) << log;
  EXPECT_FALSE(fs::exists(out));
}

// ----------------------------------------- (c) the real Inkscape command line --

// Inkscape 1.2 registers extensions as actions only with a GUI (headless it
// answers "could not find action"), so this runs under a virtual X server:
//   xvfb-run -a inkscape --batch-process --actions="select-by-id:embedded;
//     org.dcurves.vectorize.noprefs;org.dcurves.render.noprefs;
//     export-filename:OUT;export-do" in.svg
// with the extension installed (symlinks) in a temporary profile
// (INKSCAPE_PROFILE_DIR, HOME and XDG_* temporary too: the user's config is
// not touched); the effects' options and the Python interpreter come from
// that profile's preferences.xml. An extension error would open a modal
// dialog, so the call has a timeout.
TEST(RealInkscape, VectorizeThenRenderThroughActions) {
  REQUIRE_INKEX();
  if (!dt::have_program("inkscape")) GTEST_SKIP() << "inkscape not on PATH";
  if (!dt::have_program("xvfb-run"))
    GTEST_SKIP() << "xvfb-run not on PATH (Debian: xvfb): Inkscape 1.2 runs extensions from the "
                    "command line only with a display";
  fs::path dir = dt::temp_dir(), in = dir / "in.svg", out = dir / "out.svg";
  ASSERT_NO_FATAL_FAILURE(write_photo_document(dir));
  fs::path profile = dir / "profile", home = dir / "home";
  fs::create_directories(profile / "extensions");
  fs::create_directories(home);
  for (const char* f : {"dcurves_ext.py", "dcurves_backend.py", "dcurves_render.inx", "dcurves_vectorize.inx"})
    fs::create_symlink(ext_dir() / f, profile / "extensions" / f);
  dt::write_text(profile / "preferences.xml",
                 "<?xml version=\"1.0\" encoding=\"UTF-8\" standalone=\"no\"?>\n"
                 "<inkscape xmlns:sodipodi=\"http://sodipodi.sourceforge.net/DTD/sodipodi-0.dtd\" "
                 "xmlns:inkscape=\"http://www.inkscape.org/namespaces/inkscape\" version=\"1\">\n"
                 "  <group id=\"extensions\" python-interpreter=\"" + python() + "\"\n"
                 "    org.dcurves.vectorize.min_lifetime=\"3\" "
                 "org.dcurves.vectorize.original=\"delete\"/>\n"
                 "</inkscape>\n");
  std::string command =
      "cd " + dt::quote(dir.string()) + " && timeout -k 5 50 xvfb-run -a env" +
      " HOME=" + dt::quote(home.string()) + " XDG_CONFIG_HOME=" + dt::quote((home / ".config").string()) +
      " XDG_CACHE_HOME=" + dt::quote((home / ".cache").string()) +
      " XDG_DATA_HOME=" + dt::quote((home / ".local/share").string()) +
      " INKSCAPE_PROFILE_DIR=" + dt::quote(profile.string()) + " PYTHONPATH=" +
      dt::quote(inkex_dir().string()) + " DCURVES=" + dt::quote(cli()) + " DCURVES_EXT_BACKEND=cli" +
      " inkscape --batch-process --actions=" +
      dt::quote("select-by-id:embedded;org.dcurves.vectorize.noprefs;org.dcurves.render.noprefs;"
                "export-filename:" + out.string() + ";export-do") +
      " in.svg";
  std::string log;
  auto t0 = std::chrono::steady_clock::now();
  int rc = dt::run_command(command, &log);
  double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::cout << "[ inkscape ] " << seconds << " s\n";
  ASSERT_EQ(rc, 0) << "(124: timed out, e.g. on an extension error dialog)\n" << command << "\n" << log;
  ASSERT_TRUE(fs::exists(out)) << log;
  expect_valid(out);
  Document doc = read_or_fail(out);
  int n = 0;
  expect_inside(curve_bounds(doc, "embedded-", &n), kEmbeddedRect, "embedded (Inkscape)");
  EXPECT_GT(n, 0);
  EXPECT_EQ(n, static_cast<int>(doc.curves.size()));
  for (const Curve& c : doc.curves) {
    ASSERT_TRUE(c.lifetime.has_value());
    EXPECT_GE(*c.lifetime, 3.0) << c.id << ": min_lifetime from the preferences not applied";
  }
  expect_preview_of_canvas(out);
  std::string text = dt::read_text(out);
  EXPECT_EQ(start_tag(text, "embedded"), "");  // original="delete" from the preferences
  EXPECT_NE(start_tag(text, "linked"), "");
  EXPECT_EQ(start_tag(text, "linked").find("display:none"), std::string::npos);
  EXPECT_NE(text.find("inkscape:label=\"Notes\""), std::string::npos);
  EXPECT_LT(seconds, 60.0);
}

}  // namespace
