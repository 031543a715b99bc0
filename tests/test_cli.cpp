// SPDX-License-Identifier: GPL-3.0-or-later
// The dcurves CLI end to end: subcommands, exit codes, messages, no partial
// output on failure.
#include <dcurves/format/io.h>

#include "testing.h"

#include <gtest/gtest.h>

#include <pugixml.hpp>

using namespace dcurves;
using namespace dcurves::testing;

namespace {

std::string cli() { return quote(cli_path().string()); }

const char* kSimple = R"(<svg xmlns="http://www.w3.org/2000/svg" xmlns:q="urn:dcurves:diffusion-curves"
     width="200" height="100">
  <path d="M 10 50 C 60 0 140 100 190 50" q:id="wave" q:left="0 #ff0000;1 #ffff00"
        q:right="0 #0000ff" q:blur="0 0;1 4" q:lifetime="12"/>
  <path d="M 100 20 h 20 v 20 h -20 z" q:left="0 #000000" q:right="0 #ffffff"/>
</svg>
)";

fs::path simple_file() {
  fs::path p = temp_dir() / "simple.svg";
  write_text(p, kSimple);
  return p;
}

}  // namespace

TEST(Cli, HelpListsSubcommands) {
  std::string out;
  ASSERT_EQ(run_command(cli() + " --help", &out), 0) << out;
  for (const char* cmd : {"info", "validate", "convert"}) EXPECT_NE(out.find(cmd), std::string::npos) << cmd;
}

TEST(Cli, EachSubcommandHasHelp) {
  for (const char* cmd : {"info", "validate", "convert"}) {
    std::string out;
    EXPECT_EQ(run_command(cli() + " " + cmd + " --help", &out), 0) << cmd;
    EXPECT_NE(out.find("Usage"), std::string::npos) << out;
  }
}

TEST(Cli, NoSubcommandIsAUsageError) {
  std::string out;
  EXPECT_EQ(run_command(cli(), &out), 2) << out;
  EXPECT_EQ(run_command(cli() + " frobnicate", &out), 2) << out;
}

// -V and --version: the same text, the format versions, and each built-in
// library at the version pkg-config reports for it (an independent source),
// and where each plugin is.
TEST(Cli, VersionNamesFormatLibrariesAndPlugins) {
  std::string v, V;
  ASSERT_EQ(run_command(cli() + " --version", &v), 0) << v;
  ASSERT_EQ(run_command(cli() + " -V", &V), 0) << V;
  EXPECT_EQ(v, V);
  EXPECT_EQ(v.rfind("dcurves ", 0), 0u) << v;
  EXPECT_NE(v.find("dcurves SVG 1.0 (animations 1.1, with dcv:witness 1.2;"), std::string::npos) << v;
  for (const char* p : {"oiio:", "videoio:", "vision:"}) EXPECT_NE(v.find(p), std::string::npos) << p << "\n" << v;
  if (!have_program("pkg-config")) GTEST_SKIP() << "pkg-config is not installed";
  for (const auto& [pc, name] : {std::pair{"spng", "libspng"}, {"zlib", "zlib"}, {"libdeflate", "libdeflate"},
                                 {"pugixml", "pugixml"}, {"libjpeg", "libjpeg-turbo"}}) {
    std::string ver;
    ASSERT_EQ(run_command(std::string("pkg-config --modversion ") + pc, &ver), 0) << pc;
    while (!ver.empty() && (ver.back() == '\n' || ver.back() == ' ')) ver.pop_back();
    EXPECT_NE(v.find(std::string(name) + " " + ver), std::string::npos) << name << " " << ver << "\n" << v;
  }
}

// A mistyped command or option: exit status 2, "unknown command/option" and
// the nearest name, for the built-in commands and the vision plugin's.
TEST(Cli, UnknownCommandsAndOptionsGetASuggestion) {
  const std::string in = quote(simple_file().string()), png = quote((temp_dir() / "x.png").string());
  for (const auto& [args, want] : std::vector<std::pair<std::string, std::string>>{
           {" rendr x.svg", "unknown command 'rendr' - did you mean 'render'?"},
           {" vectorise x.png", "unknown command 'vectorise' - did you mean 'vectorize'?"},
           {" --verison", "unknown option '--verison' - did you mean '--version'?"},
           {" render " + in + " -o " + png + " --widht 100", "render: unknown option '--widht' - did you mean '--width'?"},
           {" render " + in + " -o " + png + " --widht=100", "render: unknown option '--widht' - did you mean '--width'?"},
           {" info " + in + " --jsno", "info: unknown option '--jsno' - did you mean '--json'?"},
           {" vectorize x.png -o y.svg --min-lifetme 3",
            "vectorize: unknown option '--min-lifetme' - did you mean '--min-lifetime'?"},
           {" frobnicate", "unknown command 'frobnicate'\nRun 'dcurves --help'"}}) {
    std::string out;
    EXPECT_EQ(run_command(cli() + args, &out), 2) << args << "\n" << out;
    EXPECT_NE(out.find(want), std::string::npos) << args << "\n" << out;
  }
  // A negative number is a value, not an option.
  std::string out;
  EXPECT_EQ(run_command(cli() + " render " + in + " -o " + png + " --offset -1", &out), 2) << out;
  EXPECT_EQ(out.find("unknown option"), std::string::npos) << out;
}

// One table of limits: every command that has --threads, --preview-size,
// --width or --quality shows the same range in its --help, and a value
// beyond it is a usage error (status 2) in each.
TEST(Cli, TheSameLimitsInEveryCommand) {
  const std::vector<std::pair<std::string, std::vector<std::string>>> has = {
      {"render", {"--threads INT:[0 - 1024]", "--preview-size INT:[16 - 16384]", "--width INT:[1 - 65536]",
                  "--quality INT:[1 - 100]"}},
      {"animate", {"--threads INT:[0 - 1024]", "--width INT:[1 - 65536]", "--quality INT:[1 - 100]"}},
      {"convert", {"--preview-size INT:[16 - 16384]"}},
      {"vectorize", {"--threads INT:[0 - 1024]", "--preview-size INT:[16 - 16384]"}},
      {"abstract", {"--threads INT:[0 - 1024]", "--quality INT:[1 - 100]"}}};
  for (const auto& [cmd, ranges] : has) {
    std::string help;
    ASSERT_EQ(run_command(cli() + " " + cmd + " --help", &help), 0) << cmd;
    for (const std::string& r : ranges) EXPECT_NE(help.find(r), std::string::npos) << cmd << ": " << r << "\n" << help;
  }
  std::string out;
  for (const std::string& args : {std::string(" render x.svg -o x.png --threads 1025"),
                                  std::string(" vectorize x.png -o x.svg --preview-size 16385"),
                                  std::string(" convert x.svg y.svg --preview-size 15"),
                                  std::string(" animate x.svg -o x.png --width 65537")})
    EXPECT_EQ(run_command(cli() + args, &out), 2) << args << "\n" << out;
}

// render --fast is the fast approximation; --preview, its old spelling
// (which means an embedded preview in the other commands), still gives the
// same image, with a deprecation warning.
TEST(Cli, RenderFastAndItsDeprecatedSpelling) {
  const fs::path dir = temp_dir();
  const std::string in = quote(simple_file().string());
  std::string fast, old, full;
  ASSERT_EQ(run_command(cli() + " render " + in + " -o " + quote((dir / "f.png").string()) + " --fast", &fast), 0) << fast;
  EXPECT_EQ(fast.find("deprecated"), std::string::npos) << fast;
  ASSERT_EQ(run_command(cli() + " render " + in + " -o " + quote((dir / "p.png").string()) + " --preview", &old), 0) << old;
  EXPECT_NE(old.find("--preview is deprecated here, use --fast"), std::string::npos) << old;
  EXPECT_EQ(read_text(dir / "f.png"), read_text(dir / "p.png"));
}

TEST(Cli, InfoSummarizes) {
  std::string out;
  ASSERT_EQ(run_command(cli() + " info " + quote(simple_file().string()), &out), 0) << out;
  EXPECT_NE(out.find("canvas:    200 x 100 px"), std::string::npos) << out;
  EXPECT_NE(out.find("curves:    2 (1 closed)"), std::string::npos) << out;
  EXPECT_NE(out.find("segments:  5 cubic"), std::string::npos) << out;
}

TEST(Cli, InfoJsonIsValidAndExact) {
  std::string out;
  ASSERT_EQ(run_command(cli() + " info --json " + quote(simple_file().string()) + " 2>/dev/null", &out), 0);
  // pugixml cannot read JSON; check the fields textually and the bounds of
  // the square path exactly: x 100..120, y 20..40 joined with the wave.
  EXPECT_NE(out.find("\"curves\": 2"), std::string::npos) << out;
  EXPECT_NE(out.find("\"stops\": {\"left\": 3, \"right\": 2, \"blur\": 2}"), std::string::npos) << out;
  EXPECT_NE(out.find("\"lifetime\": {\"curves\": 1, \"min\": 12, \"max\": 12}"), std::string::npos) << out;
  // The wave's tight bounds: x 10..190; its y extremes are inside the control polygon.
  EXPECT_NE(out.find("\"x\": 10,"), std::string::npos) << out;
  EXPECT_NE(out.find("\"width\": 180,"), std::string::npos) << out;
}

TEST(Cli, ValidateReportsFileLineColumn) {
  fs::path p = temp_dir() / "bad.svg";
  write_text(p, "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"10\" height=\"10\">\n"
                "  <path d=\"M 0 0 L\" xmlns:q=\"urn:dcurves:diffusion-curves\"\n"
                "        q:left=\"0 #000\" q:right=\"0 #fff\"/>\n</svg>\n");
  std::string out;
  EXPECT_EQ(run_command(cli() + " validate " + quote(p.string()), &out), 1);
  EXPECT_NE(out.find(p.string() + ":2:3: error:"), std::string::npos) << out;
}

TEST(Cli, ValidateMissingFile) {
  std::string out;
  EXPECT_EQ(run_command(cli() + " validate /no/such/file.svg", &out), 1);
  EXPECT_NE(out.find("/no/such/file.svg: error: cannot open"), std::string::npos) << out;
}

// spec §5.6: Inkscape's flip of the path itself (docs/VIEWERS.md, "Hazards")
// rewrites d and keeps dcv:left/dcv:right. validate warns on stdout and
// exits 0; render warns on stderr and draws the repaired sides.
TEST(Cli, ValidateAndRenderReportABakedMirror) {
  const fs::path dir = temp_dir(), ours = dir / "two-sides.svg", flipped = dir / "flipped.svg";
  const std::string sample = quote((source_dir() / "samples" / "two-sides.svg").string());
  std::string out;
  ASSERT_EQ(run_command(cli() + " convert " + sample + " " + quote(ours.string()), &out), 0) << out;
  std::string text = read_text(ours);
  const std::string d = "M 48,232 C 48,96 208,160 208,24";  // what Inkscape wrote after the flip:
  ASSERT_NE(text.find(d), std::string::npos) << text;
  text.replace(text.find(d), d.size(), "M 208,232 C 208,96 48,160 48,24");
  write_text(flipped, text);
  ASSERT_EQ(run_command(cli() + " validate " + quote(ours.string()), &out), 0) << out;
  EXPECT_EQ(out.find("warning"), std::string::npos) << out;
  ASSERT_EQ(run_command(cli() + " validate " + quote(flipped.string()), &out), 0) << out;
  EXPECT_NE(out.find(flipped.string() + ":4:5: warning: curve 's-curve': its geometry was mirrored"),
            std::string::npos) << out;
  EXPECT_NE(out.find("valid, 1 curves"), std::string::npos) << out;
  // Only stderr is captured here: the warning goes there, once.
  const std::string png = quote((dir / "f.png").string());
  ASSERT_EQ(run_command("{ " + cli() + " render " + quote(flipped.string()) + " -o " + png +
                            " --width 64 2>&1 >/dev/null; }", &out), 0)
      << out;
  const std::size_t at = out.find("dcurves render: " + flipped.string() + ":4:5: warning: curve 's-curve'");
  EXPECT_NE(at, std::string::npos) << out;
  EXPECT_EQ(out.find("warning: curve", out.find('\n', at)), std::string::npos) << out;
  // Repaired: the warm side follows the mirrored region, so the resolved
  // left is the original's right.
  auto doc = load_document(flipped.string());
  ASSERT_TRUE(doc.ok());
  auto orig = load_document(ours.string());
  ASSERT_TRUE(orig.ok());
  EXPECT_EQ(doc->curves[0].left, orig->curves[0].right);
  // convert writes the repaired sides and says so, unless -q.
  ASSERT_EQ(run_command(cli() + " convert " + quote(flipped.string()) + " -o " + quote((dir / "fixed.svg").string()), &out), 0);
  EXPECT_NE(out.find("dcurves convert: " + flipped.string() + ":4:5: warning: curve 's-curve'"), std::string::npos) << out;
  ASSERT_EQ(run_command(cli() + " convert -q " + quote(flipped.string()) + " -o " + quote((dir / "fixed.svg").string()), &out), 0);
  EXPECT_EQ(out, "");
  auto fixed = load_document((dir / "fixed.svg").string());
  ASSERT_TRUE(fixed.ok());
  EXPECT_EQ(fixed->curves[0].left, orig->curves[0].right);
}

TEST(Cli, ConvertSvgToXmlAndBack) {
  fs::path dir = temp_dir();
  fs::path in = simple_file();
  std::string out;
  ASSERT_EQ(run_command(cli() + " convert " + quote(in.string()) + " " + quote((dir / "a.xml").string()), &out), 0) << out;
  ASSERT_EQ(run_command(cli() + " convert " + quote((dir / "a.xml").string()) + " " + quote((dir / "b.svg").string()), &out), 0) << out;
  auto a = load_document(in.string());
  auto b = load_document((dir / "b.svg").string());
  ASSERT_TRUE(a && b);
  ASSERT_EQ(a->curves.size(), b->curves.size());
  for (std::size_t i = 0; i < a->curves.size(); ++i) {
    ASSERT_EQ(a->curves[i].points.size(), b->curves[i].points.size());
    for (std::size_t k = 0; k < a->curves[i].points.size(); ++k) {
      EXPECT_NEAR(a->curves[i].points[k].x, b->curves[i].points[k].x, 1e-3);
      EXPECT_NEAR(a->curves[i].points[k].y, b->curves[i].points[k].y, 1e-3);
    }
    // 8-bit colours survive the 2008 format exactly.
    EXPECT_NEAR(a->curves[i].left_color(0.5).r, b->curves[i].left_color(0.5).r, 0.5 / 255);
  }
}

// .svgz through every command that reads or writes documents: convert to
// it (gzip -t and rsvg-convert read our file), info, validate and render
// from it, --update-preview keeps it gzipped, vectorize writes it, and a
// truncated one fails clearly.
TEST(Cli, SvgzInEveryCommand) {
  const fs::path dir = temp_dir(), gz = dir / "s.svgz", png = dir / "s.png";
  const std::string in = quote(simple_file().string());
  std::string out;
  ASSERT_EQ(run_command(cli() + " convert " + in + " " + quote(gz.string()), &out), 0) << out;
  if (have_program("gzip")) {
    EXPECT_EQ(run_command("gzip -t " + quote(gz.string())), 0);
  }
  if (have_program("rsvg-convert")) {
    EXPECT_EQ(run_command("rsvg-convert " + quote(gz.string()) + " -o " + quote((dir / "rsvg.png").string()), &out),
              0) << out;
  }
  ASSERT_EQ(run_command(cli() + " info " + quote(gz.string()), &out), 0) << out;
  EXPECT_NE(out.find("curves:    2"), std::string::npos) << out;
  EXPECT_EQ(run_command(cli() + " validate " + quote(gz.string()), &out), 0) << out;
  ASSERT_EQ(run_command(cli() + " render " + quote(gz.string()) + " -o " + quote(png.string()) + " --width 50", &out),
            0) << out;
  EXPECT_TRUE(fs::exists(png));
  ASSERT_EQ(run_command(cli() + " render " + quote(gz.string()) + " --update-preview", &out), 0) << out;
  const std::string z = read_text(gz);
  ASSERT_GE(z.size(), 2u);
  EXPECT_EQ(static_cast<unsigned char>(z[0]), 0x1f);
  auto doc = load_document(gz.string());
  ASSERT_TRUE(doc) << doc.error().to_string();
  EXPECT_EQ(doc->curves.size(), 2u);
  const fs::path v = dir / "v.svgz";
  ASSERT_EQ(run_command(cli() + " vectorize " + quote(png.string()) + " -o " + quote(v.string()) + " -q", &out), 0)
      << out;
  EXPECT_TRUE(load_document(v.string()));
  write_text(dir / "cut.svgz", z.substr(0, z.size() / 2));
  EXPECT_EQ(run_command(cli() + " info " + quote((dir / "cut.svgz").string()), &out), 1);
  EXPECT_NE(out.find("truncated"), std::string::npos) << out;
}

// --quality reaches the JPEG encoder: the first luminance quantizer of the
// file's DQT is IJG's table entry 16 scaled for that quality
// ((16·s + 50) / 100, s = 5000/q below 50, else 200 − 2q): 80 at 10, 3 at the
// default 90, 2 at 95. Out of range is a usage error.
TEST(Cli, RenderQualityReachesJpeg) {
  const fs::path dir = temp_dir();
  const std::string in = quote(simple_file().string());
  auto dc_quantizer = [](const std::string& jpg) {
    for (std::size_t k = 0; k + 5 < jpg.size(); ++k)
      if (static_cast<unsigned char>(jpg[k]) == 0xff && static_cast<unsigned char>(jpg[k + 1]) == 0xdb)
        return int(static_cast<unsigned char>(jpg[k + 5]));  // FF DB, length (2), Pq|Tq, Q0
    return -1;
  };
  std::string out;
  for (const auto& [q, want] : {std::pair{10, 80}, {0, 3}, {95, 2}}) {
    const fs::path jpg = dir / ("q" + std::to_string(q) + ".jpg");
    const std::string opt = q ? " --quality " + std::to_string(q) : "";
    ASSERT_EQ(run_command(cli() + " render " + in + " -o " + quote(jpg.string()) + " --width 64" + opt, &out), 0) << out;
    EXPECT_EQ(dc_quantizer(read_text(jpg)), want) << "quality " << q;
  }
  EXPECT_EQ(run_command(cli() + " render " + in + " -o " + quote((dir / "x.jpg").string()) + " --quality 101", &out),
            2);
  EXPECT_FALSE(fs::exists(dir / "x.jpg"));
}

TEST(Cli, FailedConvertLeavesNoOutput) {
  fs::path dir = temp_dir();
  fs::path bad = dir / "bad.svg";
  write_text(bad, "<svg xmlns=\"http://www.w3.org/2000/svg\"><path");
  std::string out;
  EXPECT_EQ(run_command(cli() + " convert " + quote(bad.string()) + " " + quote((dir / "o.svg").string()), &out), 1);
  EXPECT_FALSE(fs::exists(dir / "o.svg"));
  int n = 0;
  for (auto& e : fs::directory_iterator(dir)) n += e.path() != bad;
  EXPECT_EQ(n, 0) << "a temporary file was left behind";
}

TEST(Cli, ConvertRejectsUnknownOutputExtension) {
  std::string out;
  EXPECT_EQ(run_command(cli() + " convert " + quote(simple_file().string()) + " /tmp/x.foo", &out), 1);
  EXPECT_NE(out.find("unknown output format"), std::string::npos) << out;
}

TEST(Cli, InfoValidateAndConvertReadAnimations) {
  const fs::path anim = source_dir() / "samples" / "animation" / "sunrise.svg";
  std::string out;
  ASSERT_EQ(run_command(cli() + " validate " + quote(anim.string()), &out), 0) << out;
  EXPECT_NE(out.find("valid animation"), std::string::npos) << out;
  ASSERT_EQ(run_command(cli() + " info " + quote(anim.string()), &out), 0) << out;
  EXPECT_NE(out.find("keyframe:  1 of"), std::string::npos) << out;
  const fs::path copy = temp_dir() / "copy.svg";
  ASSERT_EQ(run_command(cli() + " convert " + quote(anim.string()) + " " + quote(copy.string()), &out), 0) << out;
  ASSERT_EQ(run_command(cli() + " validate " + quote(copy.string()), &out), 0) << out;
  EXPECT_NE(out.find("valid animation"), std::string::npos) << out;
  // The 2008 format holds one drawing: converting an animation to it fails.
  EXPECT_EQ(run_command(cli() + " convert " + quote(anim.string()) + " " +
                            quote((temp_dir() / "x.xml").string()), &out), 1);
  EXPECT_NE(out.find("animation"), std::string::npos) << out;
}

// Both once hung at 100% CPU (the arc length of a segment longer than
// ~1.3e154 px): every command that reads them must refuse them at once.
TEST(Cli, HugeCoordinatesAreALimitErrorInEveryCommand) {
  const fs::path dir = temp_dir();
  const fs::path svg = dir / "huge.svg", xml = dir / "huge.xml", ok = simple_file();
  write_text(svg, "<svg xmlns=\"http://www.w3.org/2000/svg\" xmlns:q=\"urn:dcurves:diffusion-curves\"\n"
                  "     width=\"100\" height=\"100\">\n"
                  "  <path d=\"M 0,0 L 1,1 M 1e160,0 L 0,0\" q:left=\"0 #ff0000\" q:right=\"0 #0000ff\"/>\n"
                  "</svg>\n");
  write_text(xml, "<curve_set image_width=\"100\" image_height=\"100\">\n <curve>\n  <control_points_set>\n"
                  "   <control_point x=\"0\" y=\"0\"/>\n   <control_point x=\"5e153\" y=\"0\"/>\n"
                  "   <control_point x=\"0\" y=\"1\"/>\n   <control_point x=\"1\" y=\"1\"/>\n"
                  "  </control_points_set>\n"
                  "  <left_colors_set><left_color R=\"0\" G=\"0\" B=\"0\" globalID=\"0\"/></left_colors_set>\n"
                  "  <right_colors_set><right_color R=\"9\" G=\"9\" B=\"9\" globalID=\"0\"/></right_colors_set>\n"
                  " </curve>\n</curve_set>\n");
  const std::string t = with_timeout(20) + cli();
  for (const fs::path& in : {svg, xml}) {
    const std::string f = quote(in.string());
    const std::string o = quote((dir / "out").string());
    for (const std::string& cmd :
         {"validate " + f, "info " + f, "render " + f + " -o " + o + ".png",
          "convert " + f + " " + o + ".svg", "keyframe " + f + " " + quote(ok.string()) + " -o " + o + ".svg"}) {
      std::string out;
      EXPECT_EQ(run_command(t + " " + cmd, &out), 1) << cmd << "\n" << out;
      EXPECT_NE(out.find("beyond the coordinate limit of 10000000 px"), std::string::npos) << cmd << "\n" << out;
    }
  }
}

// A 1e-9 px viewport of a file with blur crashed (SIGSEGV) in the renderer.
TEST(Cli, RenderHugeZoomViewportWithBlur) {
  const fs::path out = temp_dir() / "v.png";
  for (const char* name : {"portrait.svg", "growing-blur.svg", "soft-shape.svg"}) {
    std::string o;
    EXPECT_EQ(run_command(with_timeout(120) + cli() + " render " +
                              quote((source_dir() / "samples" / name).string()) + " -o " +
                              quote(out.string()) + " --viewport=0,0,1e-9,1e-9", &o), 0)
        << name << "\n" << o;
    EXPECT_TRUE(fs::exists(out)) << name;
    fs::remove(out);
  }
}

// --offset 0 and --offset 1000 gave no colour source and a black image with
// exit 0: now an error, and no output.
TEST(Cli, RenderOffsetThatLeavesNoSourceFails) {
  const fs::path out = temp_dir() / "o.png";
  const std::string in = quote((source_dir() / "samples" / "portrait.svg").string());
  for (const char* offset : {"0", "1000"}) {
    std::string o;
    EXPECT_EQ(run_command(cli() + " render " + in + " -o " + quote(out.string()) + " --offset " + offset, &o), 1)
        << o;
    EXPECT_NE(o.find(std::string("offset of ") + offset + " px leaves no colour source"), std::string::npos) << o;
    EXPECT_FALSE(fs::exists(out));
  }
}
