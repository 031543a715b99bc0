// SPDX-License-Identifier: GPL-3.0-or-later
// Integration with real SVG programs (spec/format.md, "Preview and fallback";
// results recorded in docs/VIEWERS.md):
//  - every sample in samples/ (and a 2008 peer file converted by the CLI) is
//    rendered by rsvg-convert and, where installed, by Inkscape; the PNG must
//    show the fallback strokes where our reader puts the curves, in the
//    colour the format prescribes (mean of the two sides at the middle), and
//    must not be filled (fill="none" on the fallback group);
//  - Inkscape round trips (plain save, a move, a horizontal flip) must keep
//    our data readable: same curves, ids and stops, geometry moved exactly as
//    the edit says, sides swapped by the mirror.
// Programs that are not installed skip with a message (CI may lack Inkscape;
// headless Chromium is only used when `chromium` is on PATH).
#include "testing.h"

#include <dcurves/image/image_io.h>
#include <dcurves/format/document.h>
#include <dcurves/format/geometry.h>
#include <dcurves/format/svg.h>

#include <OpenImageIO/imageio.h>
#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <functional>
#include <numbers>
#include <ostream>
#include <optional>
#include <string>
#include <unistd.h>
#include <vector>

namespace {

using namespace dcurves;
namespace dt = dcurves::testing;
namespace fs = std::filesystem;

// The hand-drawn samples (samples/README.md).
const std::vector<std::string> kSamples = {"soft-shape", "two-sides", "growing-blur", "crossing",
                                           "portrait"};

fs::path sample_path(const std::string& name) {
  return dt::source_dir() / "samples" / (name + ".svg");
}

// ---------------------------------------------------------------- images --

struct Image {
  int width = 0;
  int height = 0;
  std::vector<float> rgba;  // unassociated (straight) alpha, row-major, y down
  float at(int x, int y, int c) const {
    return rgba[(static_cast<std::size_t>(y) * width + x) * 4 + c];
  }
};

// Reads any image OpenImageIO knows as straight-alpha RGBA floats.
std::optional<Image> read_image(const fs::path& path, std::string* error) {
  OIIO::ImageSpec config;
  config.attribute("oiio:UnassociatedAlpha", 1);  // PNG stores straight alpha
  auto in = OIIO::ImageInput::open(path.string(), &config);
  if (!in) {
    *error = "cannot open " + path.string() + ": " + OIIO::geterror();
    return std::nullopt;
  }
  const OIIO::ImageSpec& spec = in->spec();
  const int nch = spec.nchannels;
  std::vector<float> raw(static_cast<std::size_t>(spec.width) * spec.height * nch);
  if (!in->read_image(0, 0, 0, nch, OIIO::TypeDesc::FLOAT, raw.data())) {
    *error = "cannot read " + path.string() + ": " + in->geterror();
    return std::nullopt;
  }
  in->close();
  Image img;
  img.width = spec.width;
  img.height = spec.height;
  img.rgba.resize(static_cast<std::size_t>(img.width) * img.height * 4);
  const int alpha = spec.alpha_channel;
  for (std::size_t p = 0; p < static_cast<std::size_t>(img.width) * img.height; ++p) {
    const float* s = &raw[p * nch];
    float* d = &img.rgba[p * 4];
    if (nch >= 3) {
      d[0] = s[0], d[1] = s[1], d[2] = s[2];
    } else {
      d[0] = d[1] = d[2] = s[0];
    }
    d[3] = alpha >= 0 ? s[alpha] : 1.0f;
  }
  return img;
}

// ------------------------------------------------------------ curve samples --

Vec2 point_at(const Curve& c, const ArcLength& al, double s) {
  CurveParam p = al.param(s);
  return bezier_point(c.segment(p.segment), p.t);
}

std::vector<Vec2> sample_curve(const Curve& c, int n) {
  ArcLength al(c);
  std::vector<Vec2> out;
  for (int k = 0; k <= n; ++k) out.push_back(point_at(c, al, static_cast<double>(k) / n));
  return out;
}

// The fallback stroke colour the format prescribes: the mean of the left and
// right colours at the curve's middle (arc-length fraction 0.5).
Rgb stroke_colour(const Curve& c) { return (c.left_color(0.5) + c.right_color(0.5)) * 0.5; }

double luminance(const Rgb& c) { return 0.2126 * c.r + 0.7152 * c.g + 0.0722 * c.b; }

// Signed area of the polygon through the samples, in y-down canvas
// coordinates: positive means clockwise on screen (interior on the right).
double signed_area(const std::vector<Vec2>& pts) {
  double a = 0;
  for (std::size_t i = 0; i + 1 < pts.size(); ++i)
    a += pts[i].x * pts[i + 1].y - pts[i + 1].x * pts[i].y;
  return a / 2;
}

bool inside(const Image& img, Vec2 p) {
  return p.x >= 0 && p.y >= 0 && p.x < img.width && p.y < img.height;
}

// Largest alpha in the (2r+1)^2 pixels around the pixel that contains p.
float max_alpha_near(const Image& img, Vec2 p, int r) {
  const int cx = static_cast<int>(std::floor(p.x)), cy = static_cast<int>(std::floor(p.y));
  float best = 0;
  for (int y = std::max(0, cy - r); y <= std::min(img.height - 1, cy + r); ++y)
    for (int x = std::max(0, cx - r); x <= std::min(img.width - 1, cx + r); ++x)
      best = std::max(best, img.at(x, y, 3));
  return best;
}

// True when a mostly covered pixel near p has colour `want` (8-bit rounding,
// anti-aliasing of straight alpha and the writer's rounding are tolerated).
bool colour_near(const Image& img, Vec2 p, int r, const Rgb& want) {
  const int cx = static_cast<int>(std::floor(p.x)), cy = static_cast<int>(std::floor(p.y));
  for (int y = std::max(0, cy - r); y <= std::min(img.height - 1, cy + r); ++y)
    for (int x = std::max(0, cx - r); x <= std::min(img.width - 1, cx + r); ++x) {
      if (img.at(x, y, 3) < 0.4f) continue;
      double d = 0;
      for (int c = 0; c < 3; ++c) d = std::max(d, std::abs(img.at(x, y, c) - want[c]));
      if (d <= 0.035) return true;
    }
  return false;
}

// The checks every viewer's rendering must pass. `min_colour_fraction` is the
// fraction of curves whose stroke colour must be found (overlaps in dense
// peer files can hide a few).
void check_rendering(const Image& img, const Document& doc, const std::string& what,
                     double min_colour_fraction = 1.0) {
  SCOPED_TRACE(what);
  ASSERT_EQ(img.width, doc.canvas.pixel_width());
  ASSERT_EQ(img.height, doc.canvas.pixel_height());
  const double pixels = static_cast<double>(img.width) * img.height;

  std::size_t ink = 0;
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x)
      if (img.at(x, y, 3) > 0.05f) ++ink;

  // Arc length inside the canvas (from samples one pixel or less apart).
  double length_inside = 0;
  std::size_t on_curve = 0, on_curve_hits = 0, coloured = 0, colour_tested = 0;
  for (const Curve& c : doc.curves) {
    ArcLength al(c);
    const int n = std::max(8, static_cast<int>(std::ceil(al.total())));
    std::vector<Vec2> pts = sample_curve(c, n);
    for (std::size_t k = 0; k < pts.size(); ++k) {
      if (!inside(img, pts[k])) continue;
      if (k > 0) length_inside += glm::length(pts[k] - pts[k - 1]);
      ++on_curve;
      if (max_alpha_near(img, pts[k], 1) > 0.05f) ++on_curve_hits;
    }
    // Stroke colour: look around the middle half of the curve.
    bool tested = false, found = false;
    for (int k = n / 4; k <= 3 * n / 4 && !found; ++k) {
      if (!inside(img, pts[k])) continue;
      tested = true;
      found = colour_near(img, pts[k], 2, stroke_colour(c));
    }
    if (tested) {
      ++colour_tested;
      if (found) ++coloured;
      else if (min_colour_fraction >= 1.0)
        ADD_FAILURE() << "stroke colour of curve " << c.id << " not found in the rendering";
    }
  }

  if (doc.preview) {
    // The preview image covers the canvas; strokes sit on top of it.
    EXPECT_GT(ink, 0.9 * pixels) << "preview not shown";
  } else {
    EXPECT_GE(static_cast<double>(ink), 0.3 * length_inside)
        << "too few visible pixels: " << ink << " for " << length_inside << " px of curves";
    EXPECT_LE(static_cast<double>(ink), 0.25 * pixels)
        << "rendering looks filled (fill=\"none\" ignored?): " << ink << " of " << pixels;
  }
  ASSERT_GT(on_curve, 0u) << "no curve inside the canvas";
  EXPECT_GE(static_cast<double>(on_curve_hits), 0.95 * static_cast<double>(on_curve))
      << "strokes not where the reader puts the curves: " << on_curve_hits << " of " << on_curve;
  if (colour_tested > 0) {
    EXPECT_GE(static_cast<double>(coloured), min_colour_fraction * colour_tested)
        << coloured << " of " << colour_tested << " stroke colours found";
  }
}

// -------------------------------------------------------------- programs --

// Environment for GUI programs run headless: a private HOME (Inkscape writes
// preferences and caches there) and no display.
std::string headless_env(const fs::path& home) {
  fs::create_directories(home);
  return "env -u DISPLAY -u WAYLAND_DISPLAY HOME=" + dt::quote(home.string()) +
         " XDG_CONFIG_HOME=" + dt::quote((home / ".config").string()) +
         " XDG_CACHE_HOME=" + dt::quote((home / ".cache").string()) +
         " XDG_DATA_HOME=" + dt::quote((home / ".local/share").string()) + " ";
}

std::string timeout_prefix() { return dt::have_program("timeout") ? "timeout 300 " : ""; }

Document read_or_fail(const fs::path& p) {
  Result<Document> r = read_svg_file(p.string());
  if (!r) {
    ADD_FAILURE() << "read_svg_file(" << p << "): " << r.error().to_string();
    return {};
  }
  return std::move(r).value();
}

// The 2008 peer file converted by the CLI, once per process. Empty path and
// *skip set when the peer folder is absent.
fs::path converted_peer_file(std::string* skip, std::string* failure) {
  static fs::path cached;
  static std::string cached_skip, cached_failure;
  static bool done = false;
  if (!done) {
    done = true;
    fs::path peer = dt::peer_samples_dir();
    if (peer.empty() || !fs::exists(peer / "zephyr.xml")) {
      cached_skip = "peer samples (../shared/peer-samples/orzan2008) absent; set "
                    "DCURVES_PEER_SAMPLES to run this test";
    } else if (!fs::exists(dt::cli_path())) {
      cached_skip = "dcurves CLI not built at " + dt::cli_path().string();
    } else {
      fs::path dir = fs::temp_directory_path() / ("dcurves-viewers-" + std::to_string(::getpid()));
      fs::create_directories(dir);
      fs::path out = dir / "zephyr.svg";
      std::string log;
      int rc = dt::run_command(dt::quote(dt::cli_path().string()) + " convert " +
                                   dt::quote((peer / "zephyr.xml").string()) + " " +
                                   dt::quote(out.string()),
                               &log);
      if (rc != 0 || !fs::exists(out))
        cached_failure = "dcurves convert zephyr.xml failed (exit " + std::to_string(rc) +
                         "): " + log;
      else
        cached = out;
    }
  }
  *skip = cached_skip;
  *failure = cached_failure;
  return cached;
}

#define DCURVES_PEER_FILE_OR_RETURN(var)          \
  std::string skip_, failure_;                    \
  fs::path var = converted_peer_file(&skip_, &failure_); \
  if (!skip_.empty()) GTEST_SKIP() << skip_;      \
  ASSERT_TRUE(failure_.empty()) << failure_

// ---------------------------------------------------------------- samples --
// The samples themselves: readable, valid, and drawn with the sides the
// README promises (checked by geometry, independently of any viewer).

TEST(Samples, ReadAndValidate) {
  for (const std::string& name : kSamples) {
    SCOPED_TRACE(name);
    Document doc = read_or_fail(sample_path(name));
    EXPECT_FALSE(doc.curves.empty());
    Status st = validate(doc);
    EXPECT_TRUE(st.ok()) << (st.ok() ? "" : st.error().to_string());
    EXPECT_EQ(doc.space, DiffusionSpace::Srgb);
    EXPECT_FALSE(doc.preview.has_value());
  }
}

std::vector<std::string> ids(const Document& d) {
  std::vector<std::string> r;
  for (const Curve& c : d.curves) r.push_back(c.id);
  return r;
}

TEST(Samples, SoftShapeIsLightInside) {
  Document doc = read_or_fail(sample_path("soft-shape"));
  ASSERT_EQ(doc.curves.size(), 1u);
  const Curve& c = doc.curves[0];
  EXPECT_EQ(c.id, "blob");
  EXPECT_TRUE(c.closed);
  EXPECT_EQ(doc.canvas.width, 512);
  EXPECT_EQ(doc.canvas.height, 384);
  // rotate(-20 256 192) of the start point (256,82).
  const double a = -20.0 * std::numbers::pi / 180.0;
  EXPECT_NEAR(c.points.front().x, 256 - (-110) * std::sin(a), 1e-6);
  EXPECT_NEAR(c.points.front().y, 192 + (-110) * std::cos(a), 1e-6);
  // Clockwise on screen: interior on the right, which must be the light side.
  EXPECT_GT(signed_area(sample_curve(c, 256)), 0);
  for (double s : {0.0, 0.2, 0.5, 0.8, 1.0})
    EXPECT_GT(luminance(c.right_color(s)), luminance(c.left_color(s)) + 0.5) << s;
  EXPECT_NEAR(c.blur_sigma(0.5), 6, 1e-9);
  EXPECT_NEAR(c.blur_sigma(0.0), 2, 1e-9);
}

TEST(Samples, TwoSidesWarmLeftCoolRight) {
  Document doc = read_or_fail(sample_path("two-sides"));
  ASSERT_EQ(doc.curves.size(), 1u);
  const Curve& c = doc.curves[0];
  EXPECT_FALSE(c.closed);
  // Drawn upwards from (48,232): tangent (0,-1), left normal (ty,-tx) = (-1,0),
  // i.e. the left side starts towards the canvas's left edge.
  EXPECT_NEAR(c.points.front().x, 48, 1e-9);
  EXPECT_NEAR(c.points.front().y, 232, 1e-9);
  EXPECT_LT(c.points[1].y, c.points[0].y);
  for (double s : {0.0, 0.5, 1.0}) {
    EXPECT_GT(c.left_color(s).r, c.left_color(s).b) << "left not warm at " << s;
    EXPECT_GT(c.right_color(s).b, c.right_color(s).r) << "right not cool at " << s;
  }
}

TEST(Samples, GrowingBlur) {
  Document doc = read_or_fail(sample_path("growing-blur"));
  ASSERT_EQ(doc.curves.size(), 1u);
  const Curve& c = doc.curves[0];
  EXPECT_EQ(c.segment_count(), 4u);  // four quadratics, degree-elevated
  EXPECT_NEAR(c.points.back().x, 480, 1e-9);
  EXPECT_NEAR(c.blur_sigma(0), 0, 1e-12);
  EXPECT_NEAR(c.blur_sigma(0.5), 6, 1e-9);
  EXPECT_NEAR(c.blur_sigma(1), 12, 1e-9);
}

TEST(Samples, CrossingTransformsAndLifetimes) {
  Document doc = read_or_fail(sample_path("crossing"));
  EXPECT_EQ(ids(doc), (std::vector<std::string>{"a", "b"}));
  ASSERT_EQ(doc.curves.size(), 2u);
  const double lo = 128 - 96 / std::sqrt(2.0), hi = 128 + 96 / std::sqrt(2.0);
  // translate(128 128) rotate(45): a runs top-left to bottom-right, b top-right
  // to bottom-left (rotate is clockwise on the y-down screen).
  EXPECT_NEAR(doc.curves[0].points.front().x, lo, 1e-6);
  EXPECT_NEAR(doc.curves[0].points.front().y, lo, 1e-6);
  EXPECT_NEAR(doc.curves[0].points.back().x, hi, 1e-6);
  EXPECT_NEAR(doc.curves[0].points.back().y, hi, 1e-6);
  EXPECT_NEAR(doc.curves[1].points.front().x, hi, 1e-6);
  EXPECT_NEAR(doc.curves[1].points.front().y, lo, 1e-6);
  EXPECT_NEAR(doc.curves[1].points.back().x, lo, 1e-6);
  EXPECT_NEAR(doc.curves[1].points.back().y, hi, 1e-6);
  // Lines become cubics with inner points at 1/3 and 2/3.
  ASSERT_EQ(doc.curves[0].points.size(), 4u);
  EXPECT_NEAR(doc.curves[0].points[1].x, lo + (hi - lo) / 3, 1e-6);
  ASSERT_TRUE(doc.curves[0].lifetime && doc.curves[1].lifetime);
  EXPECT_EQ(*doc.curves[0].lifetime, 40);
  EXPECT_EQ(*doc.curves[1].lifetime, 13);
}

TEST(Samples, PortraitSidesAndSubpaths) {
  Document doc = read_or_fail(sample_path("portrait"));
  EXPECT_EQ(ids(doc), (std::vector<std::string>{"face", "eyes", "eyes.2", "nose", "mouth"}));
  ASSERT_EQ(doc.curves.size(), 5u);
  const Curve& face = doc.curves[0];
  EXPECT_TRUE(face.closed);
  EXPECT_GT(signed_area(sample_curve(face, 256)), 0);  // clockwise: skin (light) on the right
  EXPECT_GT(luminance(face.right_color(0.3)), luminance(face.left_color(0.3)));
  for (int e : {1, 2}) {
    const Curve& eye = doc.curves[e];
    SCOPED_TRACE(eye.id);
    EXPECT_TRUE(eye.closed);
    EXPECT_LT(signed_area(sample_curve(eye, 64)), 0);  // counter-clockwise: iris on the left
    EXPECT_LT(luminance(eye.left_color(0.5)), luminance(eye.right_color(0.5)));
    // Eye centres at (196,220) and (316,220) after translate(256 220).
    Vec2 centre{0, 0};
    std::vector<Vec2> pts = sample_curve(eye, 64);
    for (std::size_t k = 0; k + 1 < pts.size(); ++k) centre += pts[k];
    centre /= static_cast<double>(pts.size() - 1);
    EXPECT_NEAR(centre.x, e == 1 ? 196 : 316, 1e-3);
    EXPECT_NEAR(centre.y, 220, 1e-3);
  }
}

// ----------------------------------------------------------- rsvg-convert --

class RsvgSample : public ::testing::TestWithParam<std::string> {};

void render_rsvg_and_check(const fs::path& svg, const Document& doc, const std::string& what,
                           double min_colour_fraction) {
  if (!dt::have_program("rsvg-convert")) GTEST_SKIP() << "rsvg-convert not on PATH";
  fs::path png = dt::temp_dir() / "rsvg.png";
  std::string log;
  int rc = dt::run_command(timeout_prefix() + "rsvg-convert -f png -o " + dt::quote(png.string()) +
                               " " + dt::quote(svg.string()),
                           &log);
  ASSERT_EQ(rc, 0) << log;
  std::string err;
  std::optional<Image> img = read_image(png, &err);
  ASSERT_TRUE(img) << err;
  check_rendering(*img, doc, what, min_colour_fraction);
}

TEST_P(RsvgSample, RendersFallbackStrokes) {
  fs::path svg = sample_path(GetParam());
  Document doc = read_or_fail(svg);
  ASSERT_FALSE(doc.curves.empty());
  render_rsvg_and_check(svg, doc, "rsvg-convert " + GetParam(), 1.0);
}

INSTANTIATE_TEST_SUITE_P(Samples, RsvgSample, ::testing::ValuesIn(kSamples),
                         [](const auto& info) {
                           std::string n = info.param;
                           std::replace(n.begin(), n.end(), '-', '_');
                           return n;
                         });

TEST(Rsvg, RendersConvertedPeerFile) {
  DCURVES_PEER_FILE_OR_RETURN(svg);
  Document doc = read_or_fail(svg);
  ASSERT_FALSE(doc.curves.empty());
  render_rsvg_and_check(svg, doc, "rsvg-convert zephyr (converted)", 0.9);
}

// --------------------------------------------------------------- Inkscape --

bool have_inkscape() { return dt::have_program("inkscape"); }

// Runs inkscape headless on `in` with extra arguments; output in `out`.
void run_inkscape(const fs::path& in, const fs::path& out, const std::string& args) {
  fs::path home = dt::temp_dir() / "home";
  std::string log;
  int rc = dt::run_command(timeout_prefix() + headless_env(home) + "inkscape " + args +
                               " --export-filename=" + dt::quote(out.string()) + " " +
                               dt::quote(in.string()),
                           &log);
  ASSERT_EQ(rc, 0) << log;
  ASSERT_TRUE(fs::exists(out)) << "inkscape wrote nothing: " << log;
}

void render_inkscape_and_check(const fs::path& svg, const Document& doc, const std::string& what,
                               double min_colour_fraction) {
  fs::path png = dt::temp_dir() / "inkscape.png";
  ASSERT_NO_FATAL_FAILURE(run_inkscape(svg, png, "--export-type=png"));
  std::string err;
  std::optional<Image> img = read_image(png, &err);
  ASSERT_TRUE(img) << err;
  check_rendering(*img, doc, what, min_colour_fraction);
}

class InkscapePng : public ::testing::TestWithParam<std::string> {};

TEST_P(InkscapePng, RendersFallbackStrokes) {
  if (!have_inkscape()) GTEST_SKIP() << "inkscape not on PATH (install it to run this test)";
  fs::path svg = sample_path(GetParam());
  Document doc = read_or_fail(svg);
  ASSERT_FALSE(doc.curves.empty());
  render_inkscape_and_check(svg, doc, "inkscape " + GetParam(), 1.0);
}

// Inkscape takes a fraction of a second to seconds per call: two samples.
INSTANTIATE_TEST_SUITE_P(Samples, InkscapePng, ::testing::Values("soft-shape", "portrait"),
                         [](const auto& info) {
                           std::string n = info.param;
                           std::replace(n.begin(), n.end(), '-', '_');
                           return n;
                         });

TEST(Inkscape, RendersConvertedPeerFile) {
  if (!have_inkscape()) GTEST_SKIP() << "inkscape not on PATH (install it to run this test)";
  DCURVES_PEER_FILE_OR_RETURN(svg);
  Document doc = read_or_fail(svg);
  ASSERT_FALSE(doc.curves.empty());
  render_inkscape_and_check(svg, doc, "inkscape zephyr (converted)", 0.9);
}

// An Inkscape edit and what it must do to our resolved data.
struct InkscapeEdit {
  std::string name;
  std::string sample;
  std::string args;                    // inkscape arguments besides in/out
  std::function<Vec2(Vec2)> map;       // the edit's effect on canvas points
  bool mirror = false;                 // the edit mirrors: sides swap
  bool ours = false;                   // give Inkscape the sample as our writer writes it
};

std::vector<InkscapeEdit> inkscape_edits() {
  return {
      // Inkscape SVG (sodipodi:namedview, inkscape: namespaces, new ids).
      {"save_soft_shape", "soft-shape", "--export-type=svg", [](Vec2 p) { return p; }, false},
      // Plain SVG: Inkscape's namespaces stripped, ours must survive.
      {"plain_soft_shape", "soft-shape", "--export-type=svg --export-plain-svg",
       [](Vec2 p) { return p; }, false},
      // A move: Inkscape rewrites every `d` (relative commands, implicit
      // repeats, commas), rewrites the nested group's transform and adds one
      // on the top group.
      {"move_portrait", "portrait",
       "--actions='select-all:all;transform-translate:10,5' --export-type=svg",
       [](Vec2 p) { return p + Vec2(10, 5); }, false},
      // A move of the path itself: Inkscape bakes the path's rotate() and the
      // move into `d`, rewriting the four arcs as rotated-ellipse arcs
      // (radii swapped, x-axis-rotation 70) with ~8 significant digits.
      {"move_soft_shape_path", "soft-shape",
       "--actions='select-by-element:path;transform-translate:10,5' --export-type=svg",
       [](Vec2 p) { return p + Vec2(10, 5); }, false},
      // A horizontal flip about the drawing's centre x = 128: a mirror
      // transform, so the reader must swap left and right.
      {"flip_two_sides", "two-sides",
       "--actions='select-all:all;object-flip-horizontal' --export-type=svg",
       [](Vec2 p) { return Vec2(256 - p.x, p.y); }, true},
      // A flip of the path itself bakes the mirror into `d` and keeps our
      // sides (docs/VIEWERS.md "Hazards"); our writer's dcv:witness lets the
      // reader swap them back (spec §5.6).
      {"flip_two_sides_path", "two-sides",
       "--actions='select-by-element:path;object-flip-horizontal' --export-type=svg",
       [](Vec2 p) { return Vec2(256 - p.x, p.y); }, true, true},
  };
}

void PrintTo(const InkscapeEdit& e, std::ostream* os) { *os << e.name; }

class InkscapeRoundTrip : public ::testing::TestWithParam<InkscapeEdit> {};

void expect_stops_eq(const std::vector<ColorStop>& got, const std::vector<ColorStop>& want,
                     const std::string& what) {
  ASSERT_EQ(got.size(), want.size()) << what;
  for (std::size_t i = 0; i < got.size(); ++i) {
    EXPECT_NEAR(got[i].pos, want[i].pos, 1e-6) << what << " stop " << i;
    for (int c = 0; c < 3; ++c)
      EXPECT_NEAR(got[i].color[c], want[i].color[c], 1e-6) << what << " stop " << i;
  }
}

TEST_P(InkscapeRoundTrip, KeepsOurData) {
  if (!have_inkscape()) GTEST_SKIP() << "inkscape not on PATH (install it to run this test)";
  const InkscapeEdit& edit = GetParam();
  fs::path in = sample_path(edit.sample);
  Document before = read_or_fail(in);
  ASSERT_FALSE(before.curves.empty());
  if (edit.ours) {
    // Beside the test's folder: temp_dir() empties that on every call.
    in = dt::temp_dir().parent_path() / (edit.name + "-ours.svg");
    dt::write_text(in, write_svg(before));
  }
  fs::path out = dt::temp_dir() / "inkscape.svg";
  ASSERT_NO_FATAL_FAILURE(run_inkscape(in, out, edit.args));
  Result<Document> r = read_svg_file(out.string());
  ASSERT_TRUE(r) << r.error().to_string() << "\n--- inkscape output ---\n" << dt::read_text(out);
  const Document& after = *r;

  EXPECT_EQ(after.canvas, before.canvas);
  EXPECT_EQ(after.space, before.space);
  ASSERT_EQ(ids(after), ids(before));
  for (std::size_t i = 0; i < before.curves.size(); ++i) {
    const Curve& b = before.curves[i];
    const Curve& a = after.curves[i];
    SCOPED_TRACE("curve " + b.id);
    EXPECT_EQ(a.closed, b.closed);
    EXPECT_EQ(a.lifetime, b.lifetime);
    expect_stops_eq(a.left, edit.mirror ? b.right : b.left, "left");
    expect_stops_eq(a.right, edit.mirror ? b.left : b.right, "right");
    ASSERT_EQ(a.blur.size(), b.blur.size());
    for (std::size_t k = 0; k < a.blur.size(); ++k) {
      EXPECT_NEAR(a.blur[k].pos, b.blur[k].pos, 1e-6);
      EXPECT_NEAR(a.blur[k].sigma, b.blur[k].sigma, 1e-6);  // isometries keep sigma
    }
    // Geometry compared by arc length, so that a different split into
    // segments would still compare equal (the edits are isometries).
    ArcLength la(a), lb(b);
    EXPECT_NEAR(la.total(), lb.total(), 1e-3);
    double worst = 0;
    for (int k = 0; k <= 200; ++k) {
      const double s = k / 200.0;
      worst = std::max(worst, glm::length(point_at(a, la, s) - edit.map(point_at(b, lb, s))));
    }
    EXPECT_LE(worst, 1e-3) << "geometry moved by up to " << worst << " px";
  }
}

INSTANTIATE_TEST_SUITE_P(Edits, InkscapeRoundTrip, ::testing::ValuesIn(inkscape_edits()),
                         [](const auto& info) { return info.param.name; });

// --------------------------------------------------------------- Chromium --

TEST(Chromium, RendersSoftShape) {
  std::string browser;
  for (const char* b : {"chromium", "chromium-browser"})
    if (dt::have_program(b)) browser = b;
  if (browser.empty()) GTEST_SKIP() << "headless Chromium not on PATH";
  fs::path svg = sample_path("soft-shape");
  Document doc = read_or_fail(svg);
  fs::path dir = dt::temp_dir();
  fs::path png = dir / "chromium.png";
  std::string log;
  int rc = dt::run_command(
      timeout_prefix() + headless_env(dir / "home") + browser +
          " --headless --no-sandbox --disable-gpu --hide-scrollbars"
          " --default-background-color=00000000 --window-size=" +
          std::to_string(doc.canvas.pixel_width()) + "," +
          std::to_string(doc.canvas.pixel_height()) + " --screenshot=" + dt::quote(png.string()) +
          " " + dt::quote("file://" + fs::absolute(svg).string()),
      &log);
  ASSERT_EQ(rc, 0) << log;
  std::string err;
  std::optional<Image> img = read_image(png, &err);
  ASSERT_TRUE(img) << err;
  check_rendering(*img, doc, "chromium soft-shape", 1.0);
}

}  // namespace

// --------------------------------------------------------------- preview --

// `convert --preview` embeds our render under the strokes (spec §10): a viewer
// that knows nothing of the extension then shows the picture itself. rsvg's
// rendering of such a file must match our own render but for the 1-px strokes.
TEST(Rsvg, ShowsTheEmbeddedPreview) {
  if (!dt::have_program("rsvg-convert")) GTEST_SKIP() << "rsvg-convert not on PATH";
  const fs::path dir = dt::temp_dir();
  const fs::path in = sample_path("soft-shape");
  const std::string cli = dt::quote(dt::cli_path().string());
  std::string out;
  ASSERT_EQ(dt::run_command(cli + " convert --preview " + dt::quote(in.string()) + " " +
                                dt::quote((dir / "p.svg").string()), &out), 0) << out;
  ASSERT_EQ(dt::run_command(cli + " render " + dt::quote(in.string()) + " -o " +
                                dt::quote((dir / "ours.png").string()), &out), 0) << out;
  ASSERT_EQ(dt::run_command(timeout_prefix() + "rsvg-convert -f png -o " +
                                dt::quote((dir / "rsvg.png").string()) + " " +
                                dt::quote((dir / "p.svg").string()), &out), 0) << out;
  Document doc = read_or_fail(dir / "p.svg");
  ASSERT_TRUE(doc.preview.has_value());
  EXPECT_EQ(doc.preview->mime, "image/png");
  std::string err;
  auto ours = read_image(dir / "ours.png", &err);
  ASSERT_TRUE(ours) << err;
  auto theirs = read_image(dir / "rsvg.png", &err);
  ASSERT_TRUE(theirs) << err;
  ASSERT_EQ(ours->width, theirs->width);
  ASSERT_EQ(ours->height, theirs->height);
  // Fraction of pixels within 4/255 of ours in every channel (strokes and
  // rsvg's image resampling account for the rest).
  std::size_t close = 0, n = static_cast<std::size_t>(ours->width) * ours->height;
  for (int y = 0; y < ours->height; ++y)
    for (int x = 0; x < ours->width; ++x) {
      bool ok = true;
      for (int c = 0; c < 3; ++c) ok &= std::fabs(ours->at(x, y, c) - theirs->at(x, y, c)) <= 4.f / 255;
      close += ok;
    }
  EXPECT_GT(static_cast<double>(close) / n, 0.95) << "rsvg's view of the preview differs from our render";
  // Writing again keeps the preview byte for byte (round trip).
  ASSERT_EQ(dt::run_command(cli + " convert " + dt::quote((dir / "p.svg").string()) + " " +
                                dt::quote((dir / "q.svg").string()), &out), 0) << out;
  EXPECT_EQ(dt::read_text(dir / "p.svg"), dt::read_text(dir / "q.svg"));
}
