// SPDX-License-Identifier: GPL-3.0-or-later
// The CLI's file conventions, through the real binary: `-` for standard
// input and output (with --format), batches (-o FOLDER/, -o 'out/{name}.png',
// errors per file, --jobs), the rsvg-convert short forms, --dpi (size and
// the resolution stored in PNG and JPEG) and --background (checked against
// rsvg-convert, an independent SVG colour parser).
#include <dcurves/format/io.h>
#include <dcurves/image/image_io.h>

#include "testing.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>

using namespace dcurves;
using namespace dcurves::testing;

namespace {

std::string cli() { return quote(cli_path().string()); }

// A blurred wave and a closed square (2 curves, 1 closed).
const char* kSimple = R"(<svg xmlns="http://www.w3.org/2000/svg" xmlns:q="urn:dcurves:diffusion-curves" width="200" height="100">
  <path d="M 12 60 C 70 5 130 95 188 40" q:left="0 #e03010;1 #f0e020" q:right="0 #1030c0" q:blur="0 1;1 3"/>
  <path d="M 40 20 h 24 v 24 h -24 z" q:left="0 #101010" q:right="0 #f0f0f0"/>
</svg>
)";

const char* kOther = R"(<svg xmlns="http://www.w3.org/2000/svg" xmlns:q="urn:dcurves:diffusion-curves"
     width="120" height="80">
  <path d="M 10 10 L 110 70" q:left="0 #00ff00" q:right="0 #ff00ff"/>
</svg>
)";

std::string bytes(const fs::path& p) { return read_text(p); }

// Runs `command` whose standard output goes to `file` (run_command sends
// the command's stderr where its stdout goes: the subshell keeps it apart).
int run_to_file(const std::string& command, const fs::path& file, std::string* err) {
  return run_command("(" + command + " > " + quote(file.string()) + ")", err);
}

// The value of a big-endian 32-bit field.
std::uint32_t be32(const std::string& s, std::size_t at) {
  return std::uint32_t(std::uint8_t(s[at])) << 24 | std::uint32_t(std::uint8_t(s[at + 1])) << 16 |
         std::uint32_t(std::uint8_t(s[at + 2])) << 8 | std::uint32_t(std::uint8_t(s[at + 3]));
}

// The data of the first PNG chunk of `type`, or "" if none.
std::string png_chunk(const std::string& png, const char* type) {
  for (std::size_t at = 8; at + 12 <= png.size();) {
    const std::uint32_t n = be32(png, at);
    if (png.compare(at + 4, 4, type) == 0) return png.substr(at + 8, n);
    at += 12 + n;
  }
  return "";
}

}  // namespace

// `-` as input and output gives the very bytes of the named files.
TEST(CliFiles, RenderStdinToStdout) {
  const fs::path dir = temp_dir();
  write_text(dir / "a.svg", kSimple);
  std::string out;
  ASSERT_EQ(run_command(cli() + " render " + quote((dir / "a.svg").string()) + " -o " + quote((dir / "file.png").string()), &out), 0) << out;
  ASSERT_EQ(run_to_file("cat " + quote((dir / "a.svg").string()) + " | " + cli() + " render - --format png -o -",
                        dir / "pipe.png", &out), 0) << out;
  EXPECT_EQ(bytes(dir / "file.png"), bytes(dir / "pipe.png"));
  // JPEG through the pipe too, from a gzipped input (sniffed by magic).
  ASSERT_EQ(run_command(cli() + " convert " + quote((dir / "a.svg").string()) + " " + quote((dir / "a.svgz").string()), &out), 0) << out;
  ASSERT_EQ(run_to_file(cli() + " render - -f jpg -o - < " + quote((dir / "a.svgz").string()), dir / "pipe.jpg", &out), 0)
      << out;
  ASSERT_EQ(run_command(cli() + " render " + quote((dir / "a.svg").string()) + " -o " + quote((dir / "file.jpg").string()), &out), 0) << out;
  EXPECT_EQ(bytes(dir / "file.jpg"), bytes(dir / "pipe.jpg"));
}

// A failed command writes nothing to stdout; -o - needs --format; a
// binary format is refused on a terminal (not testable here) and the
// format must agree with a named output's extension.
TEST(CliFiles, StdoutGetsNothingOnFailure) {
  const fs::path dir = temp_dir();
  write_text(dir / "bad.svg", "<svg xmlns='http://www.w3.org/2000/svg' width='10' height='10'>\n<path d='M 0 0 L'");
  std::string out, err;
  EXPECT_EQ(run_to_file(cli() + " render - --format png -o - < " + quote((dir / "bad.svg").string()), dir / "out.png", &err), 1);
  EXPECT_TRUE(bytes(dir / "out.png").empty());
  // The error names standard input, not a temporary file.
  EXPECT_NE(err.find("dcurves render: -:2:"), std::string::npos) << err;
  EXPECT_EQ(err.find("/tmp"), std::string::npos) << err;
  EXPECT_EQ(run_command(cli() + " render " + quote((dir / "bad.svg").string()) + " -o -", &out), 1);
  EXPECT_NE(out.find("needs --format"), std::string::npos) << out;
  write_text(dir / "a.svg", kSimple);
  EXPECT_EQ(run_command(cli() + " render " + quote((dir / "a.svg").string()) + " --format jpg -o " +
                            quote((dir / "x.png").string()), &out), 1);
  EXPECT_NE(out.find("--format jpg disagrees with the output's extension .png"), std::string::npos) << out;
  EXPECT_FALSE(fs::exists(dir / "x.png"));
  // Standard input read twice in one command.
  EXPECT_EQ(run_command(cli() + " render - - -o " + quote((dir / "o/").string()) + " < /dev/null", &out), 1);
  EXPECT_NE(out.find("more than once"), std::string::npos) << out;
}

// Documents through pipes: convert, info and validate read -, and the 2008
// XML is told from our SVG by its root element.
TEST(CliFiles, DocumentsThroughPipes) {
  const fs::path dir = temp_dir();
  write_text(dir / "a.svg", kSimple);
  std::string out;
  ASSERT_EQ(run_command(cli() + " convert " + quote((dir / "a.svg").string()) + " " + quote((dir / "a.xml").string()), &out), 0) << out;
  ASSERT_EQ(run_to_file(cli() + " convert - -o - --format svg < " + quote((dir / "a.xml").string()), dir / "pipe.svg", &out), 0)
      << out;
  ASSERT_EQ(run_command(cli() + " convert " + quote((dir / "a.xml").string()) + " -o " + quote((dir / "file.svg").string()), &out), 0) << out;
  EXPECT_EQ(bytes(dir / "pipe.svg"), bytes(dir / "file.svg"));
  ASSERT_EQ(run_command("cat " + quote((dir / "a.xml").string()) + " | " + cli() + " info -", &out), 0) << out;
  EXPECT_NE(out.find("file:      -\n"), std::string::npos) << out;
  EXPECT_NE(out.find("curves:    2 (1 closed)"), std::string::npos) << out;
  ASSERT_EQ(run_command("cat " + quote((dir / "a.svg").string()) + " | " + cli() + " validate -", &out), 0) << out;
  EXPECT_EQ(out, "-: valid, 2 curves\n");
  EXPECT_EQ(run_command(cli() + " validate - < /dev/null", &out), 1);
  EXPECT_NE(out.find("standard input (-) is empty"), std::string::npos) << out;
}

// A batch: one output per input in a folder, the same bytes as one render
// each; a bad file is reported by name, the others are still written, and
// the exit status is 1.
TEST(CliFiles, RenderBatchIntoAFolder) {
  const fs::path dir = temp_dir();
  write_text(dir / "a.svg", kSimple);
  write_text(dir / "b.svg", kOther);
  write_text(dir / "c.svg", "<svg xmlns='http://www.w3.org/2000/svg' width='10'/>");
  std::string out;
  for (const char* n : {"a", "b"})
    ASSERT_EQ(run_command(cli() + " render " + quote((dir / (std::string(n) + ".svg")).string()) + " -o " +
                              quote((dir / (std::string(n) + "-one.png")).string()), &out), 0) << out;
  EXPECT_EQ(run_command(cli() + " render " + quote((dir / "a.svg").string()) + " " + quote((dir / "c.svg").string()) +
                            " " + quote((dir / "b.svg").string()) + " -o " + quote((dir / "out").string() + "/"), &out), 1);
  EXPECT_NE(out.find("c.svg"), std::string::npos) << out;
  EXPECT_NE(out.find("dcurves render: 1 of 3 files failed"), std::string::npos) << out;
  EXPECT_EQ(bytes(dir / "out/a.png"), bytes(dir / "a-one.png"));
  EXPECT_EQ(bytes(dir / "out/b.png"), bytes(dir / "b-one.png"));
  EXPECT_FALSE(fs::exists(dir / "out/c.png"));
  // --jobs 2: the same files.
  ASSERT_EQ(run_command(cli() + " render -j 2 " + quote((dir / "a.svg").string()) + " " + quote((dir / "b.svg").string()) +
                            " -o " + quote((dir / "par").string() + "/"), &out), 0) << out;
  EXPECT_EQ(bytes(dir / "par/a.png"), bytes(dir / "a-one.png"));
  EXPECT_EQ(bytes(dir / "par/b.png"), bytes(dir / "b-one.png"));
}

// Patterns: {name}, {index}, {ext}, {dir}; clashes and a plain file name for
// several inputs are refused before anything is written.
TEST(CliFiles, BatchPatternsAndTheirErrors) {
  const fs::path dir = temp_dir();
  fs::create_directories(dir / "x");
  fs::create_directories(dir / "y");
  write_text(dir / "x/a.svg", kSimple);
  write_text(dir / "y/a.svg", kOther);
  std::string out;
  ASSERT_EQ(run_command(cli() + " render " + quote((dir / "x/a.svg").string()) + " " + quote((dir / "y/a.svg").string()) +
                            " -o " + quote((dir / "p/{index}-{name}.{ext}.jpg").string()), &out), 0) << out;
  EXPECT_TRUE(fs::exists(dir / "p/1-a.svg.jpg"));
  EXPECT_TRUE(fs::exists(dir / "p/2-a.svg.jpg"));
  ASSERT_EQ(run_command(cli() + " render " + quote((dir / "x/a.svg").string()) + " " + quote((dir / "y/a.svg").string()) +
                            " -o '{dir}/{name}.png'", &out), 0) << out;
  EXPECT_TRUE(fs::exists(dir / "x/a.png"));
  EXPECT_TRUE(fs::exists(dir / "y/a.png"));
  // Two inputs, one output name.
  EXPECT_EQ(run_command(cli() + " render " + quote((dir / "x/a.svg").string()) + " " + quote((dir / "y/a.svg").string()) +
                            " -o " + quote((dir / "q").string() + "/"), &out), 1);
  EXPECT_NE(out.find("two inputs would write the same output"), std::string::npos) << out;
  EXPECT_TRUE(fs::is_empty(dir / "q"));
  EXPECT_EQ(run_command(cli() + " render " + quote((dir / "x/a.svg").string()) + " " + quote((dir / "y/a.svg").string()) +
                            " -o " + quote((dir / "one.png").string()), &out), 1);
  EXPECT_NE(out.find("2 input files need -o FOLDER/ or a pattern with {name}"), std::string::npos) << out;
  EXPECT_FALSE(fs::exists(dir / "one.png"));
}

// convert: the positional IN OUT form and -o give the same file; a folder
// batch; info --json of several files is one JSON array, with an error
// object for a file that fails (parsed by Python's json module).
TEST(CliFiles, ConvertAndInfoBatches) {
  const fs::path dir = temp_dir();
  write_text(dir / "a.svg", kSimple);
  write_text(dir / "b.svg", kOther);
  std::string out;
  ASSERT_EQ(run_command(cli() + " convert " + quote((dir / "a.svg").string()) + " " + quote((dir / "p.xml").string()), &out), 0) << out;
  ASSERT_EQ(run_command(cli() + " convert " + quote((dir / "a.svg").string()) + " -o " + quote((dir / "o.xml").string()), &out), 0) << out;
  EXPECT_EQ(bytes(dir / "p.xml"), bytes(dir / "o.xml"));
  ASSERT_EQ(run_command(cli() + " convert " + quote((dir / "a.svg").string()) + " " + quote((dir / "b.svg").string()) +
                            " --format xml -o " + quote((dir / "xml").string() + "/"), &out), 0) << out;
  EXPECT_EQ(bytes(dir / "xml/a.xml"), bytes(dir / "p.xml"));
  EXPECT_TRUE(fs::exists(dir / "xml/b.xml"));
  EXPECT_EQ(run_command(cli() + " convert " + quote((dir / "a.svg").string()) + " " + quote((dir / "b.svg").string()) +
                            " " + quote((dir / "c.svg").string()), &out), 1);
  EXPECT_NE(out.find("several inputs need -o"), std::string::npos) << out;
  ASSERT_EQ(run_to_file(cli() + " info --json " + quote((dir / "a.svg").string()) + " " +
                            quote((dir / "missing.svg").string()) + " " + quote((dir / "b.svg").string()),
                        dir / "info.json", &out), 1);
  const std::string py =
      "import json,sys; a=json.load(open(sys.argv[1])); "
      "assert isinstance(a, list) and len(a) == 3, a; "
      "assert a[0]['curves'] == 2 and a[2]['curves'] == 1, a; "
      "assert 'error' in a[1] and a[1]['file'].endswith('missing.svg'), a; print('ok')";
  ASSERT_EQ(run_command("/usr/bin/python3 -c " + quote(py) + " " + quote((dir / "info.json").string()), &out), 0) << out;
}

// rsvg-convert's short forms: -w, -z and -d; -H is the height (-h stays help).
TEST(CliFiles, ShortFormsMatchTheLongOnes) {
  const fs::path dir = temp_dir();
  write_text(dir / "a.svg", kSimple);
  const std::string in = quote((dir / "a.svg").string());
  std::string out;
  const std::pair<std::string, std::string> pairs[] = {
      {"-w 150", "--width 150"}, {"-H 30", "--height 30"}, {"-z 0.5", "--scale 0.5"}, {"-d 48", "--dpi 48"}};
  for (const auto& [s, l] : pairs) {
    ASSERT_EQ(run_command(cli() + " render " + in + " " + s + " -o " + quote((dir / "s.png").string()), &out), 0) << out;
    ASSERT_EQ(run_command(cli() + " render " + in + " " + l + " -o " + quote((dir / "l.png").string()), &out), 0) << out;
    EXPECT_EQ(bytes(dir / "s.png"), bytes(dir / "l.png")) << s;
  }
  auto img = read_image((dir / "l.png").string());
  ASSERT_TRUE(img) << img.error().to_string();
  EXPECT_EQ(img->width, 100);  // 48 dpi: half the 96-dpi canvas size
  EXPECT_EQ(img->height, 50);
}

// --dpi sizes a canvas in physical units as rsvg-convert does, and is stored
// in the file: PNG pHYs in pixels per metre, JPEG JFIF density in dpi.
TEST(CliFiles, DpiSizesAndIsStored) {
  const fs::path dir = temp_dir();
  write_text(dir / "mm.svg", R"(<svg xmlns="http://www.w3.org/2000/svg" xmlns:q="urn:dcurves:diffusion-curves"
     width="50mm" height="20mm" viewBox="0 0 50 20">
  <path d="M 5 10 L 45 10" q:left="0 #ff0000" q:right="0 #0000ff"/>
</svg>
)");
  std::string out;
  ASSERT_EQ(run_command(cli() + " render " + quote((dir / "mm.svg").string()) + " --dpi 300 -o " +
                            quote((dir / "a.png").string()), &out), 0) << out;
  const std::string png = bytes(dir / "a.png");
  EXPECT_EQ(be32(png, 16), 591u);  // 50 mm at 300 dpi = 590.55 px, rounded up
  EXPECT_EQ(be32(png, 20), 237u);  // 20 mm: 236.2 px, rounded up as the canvas size is
  const std::string phys = png_chunk(png, "pHYs");
  ASSERT_EQ(phys.size(), 9u);
  EXPECT_EQ(be32(phys, 0), 11811u);  // 300 / 0.0254 = 11811.02 px per metre
  EXPECT_EQ(be32(phys, 4), 11811u);
  EXPECT_EQ(phys[8], 1);
  if (have_program("rsvg-convert")) {
    // The same size from rsvg-convert at 300 dpi.
    ASSERT_EQ(run_command("rsvg-convert -d 300 -p 300 -o " + quote((dir / "r.png").string()) + " " +
                              quote((dir / "mm.svg").string()), &out), 0) << out;
    const std::string r = bytes(dir / "r.png");
    EXPECT_EQ(be32(r, 16), be32(png, 16));
    EXPECT_EQ(be32(r, 20), be32(png, 20));
  }
  ASSERT_EQ(run_command(cli() + " render " + quote((dir / "mm.svg").string()) + " --dpi 300 -o " +
                            quote((dir / "a.jpg").string()), &out), 0) << out;
  const std::string jpg = bytes(dir / "a.jpg");
  ASSERT_GT(jpg.size(), 20u);
  ASSERT_EQ(jpg.compare(6, 5, std::string("JFIF\0", 5)), 0);
  EXPECT_EQ(jpg[13], 1);  // units: dots per inch
  EXPECT_EQ((std::uint8_t(jpg[14]) << 8 | std::uint8_t(jpg[15])), 300);
  EXPECT_EQ((std::uint8_t(jpg[16]) << 8 | std::uint8_t(jpg[17])), 300);
  // Without --dpi nothing is stored.
  ASSERT_EQ(run_command(cli() + " render " + quote((dir / "mm.svg").string()) + " -o " + quote((dir / "b.png").string()), &out), 0) << out;
  EXPECT_EQ(png_chunk(bytes(dir / "b.png"), "pHYs"), "");
}

// --background colours an image no curve reaches; every SVG colour keyword
// and the other syntaxes give rsvg-convert's colour for the same words.
TEST(CliFiles, BackgroundColoursLikeRsvg) {
  const fs::path dir = temp_dir();
  write_text(dir / "empty.svg", "<svg xmlns='http://www.w3.org/2000/svg' width='4' height='3'/>");
  std::string out;
  ASSERT_EQ(run_command(cli() + " render " + quote((dir / "empty.svg").string()) + " -o " + quote((dir / "black.png").string()), &out), 0) << out;
  auto black = read_image((dir / "black.png").string());
  ASSERT_TRUE(black);
  for (float v : black->rgb) EXPECT_EQ(v, 0.f);
  if (!have_program("rsvg-convert")) GTEST_SKIP() << "rsvg-convert is not installed (scripts/setup installs it)";
  const char* words[] = {"cornflowerblue", "WhiteSmoke", "lightgoldenrodyellow", "rebeccapurple_is_not_svg11",
                         "#1a2b3c", "#abc", "rgb(10, 20, 30)", "rgb(10%, 50%, 100%)", "grey", "darkslategray"};
  for (const char* w : words) {
    const bool valid = std::strstr(w, "rebecca") == nullptr;
    const int rc = run_command(cli() + " render " + quote((dir / "empty.svg").string()) + " -b " + quote(w) + " -o " +
                                   quote((dir / "ours.png").string()), &out);
    if (!valid) {
      EXPECT_EQ(rc, 1) << w;
      EXPECT_NE(out.find("not a colour"), std::string::npos) << out;
      continue;
    }
    ASSERT_EQ(rc, 0) << w << ": " << out;
    write_text(dir / "rect.svg", std::string("<svg xmlns='http://www.w3.org/2000/svg' width='4' height='3'>"
                                             "<rect width='4' height='3' fill='") + w + "'/></svg>");
    ASSERT_EQ(run_command("rsvg-convert -o " + quote((dir / "theirs.png").string()) + " " + quote((dir / "rect.svg").string()), &out), 0) << out;
    auto ours = read_image((dir / "ours.png").string());
    auto theirs = read_image((dir / "theirs.png").string());
    ASSERT_TRUE(ours && theirs);
    for (int c = 0; c < 3; ++c) EXPECT_EQ(ours->rgb[c], theirs->rgb[c]) << w << " channel " << c;
    EXPECT_EQ(ours->rgb[3 * 5 + 1], ours->rgb[1]) << w;  // every pixel
  }
}

// Every keyword of the table against rsvg-convert in one picture: a column
// of one-pixel rects, one per name, as `dcurves render -b NAME` colours it.
TEST(CliFiles, EveryColourKeywordMatchesRsvg) {
  if (!have_program("rsvg-convert")) GTEST_SKIP() << "rsvg-convert is not installed (scripts/setup installs it)";
  const fs::path dir = temp_dir();
  std::string out;
  // The 147 names as SVG 1.1 §4.4 lists them, typed apart from the CLI's table.
  const char* names =
      "aliceblue antiquewhite aqua aquamarine azure beige bisque black blanchedalmond blue blueviolet brown "
      "burlywood cadetblue chartreuse chocolate coral cornflowerblue cornsilk crimson cyan darkblue darkcyan "
      "darkgoldenrod darkgray darkgreen darkgrey darkkhaki darkmagenta darkolivegreen darkorange darkorchid "
      "darkred darksalmon darkseagreen darkslateblue darkslategray darkslategrey darkturquoise darkviolet "
      "deeppink deepskyblue dimgray dimgrey dodgerblue firebrick floralwhite forestgreen fuchsia gainsboro "
      "ghostwhite gold goldenrod gray grey green greenyellow honeydew hotpink indianred indigo ivory khaki "
      "lavender lavenderblush lawngreen lemonchiffon lightblue lightcoral lightcyan lightgoldenrodyellow "
      "lightgray lightgreen lightgrey lightpink lightsalmon lightseagreen lightskyblue lightslategray "
      "lightslategrey lightsteelblue lightyellow lime limegreen linen magenta maroon mediumaquamarine "
      "mediumblue mediumorchid mediumpurple mediumseagreen mediumslateblue mediumspringgreen mediumturquoise "
      "mediumvioletred midnightblue mintcream mistyrose moccasin navajowhite navy oldlace olive olivedrab "
      "orange orangered orchid palegoldenrod palegreen paleturquoise palevioletred papayawhip peachpuff peru "
      "pink plum powderblue purple red rosybrown royalblue saddlebrown salmon sandybrown seagreen seashell "
      "sienna silver skyblue slateblue slategray slategrey snow springgreen steelblue tan teal thistle tomato "
      "turquoise violet wheat white whitesmoke yellow yellowgreen";
  std::vector<std::string> list;
  for (const char* p = names; *p;) {
    const char* e = std::strchr(p, ' ');
    if (!e) e = p + std::strlen(p);
    list.emplace_back(p, e);
    p = *e ? e + 1 : e;
  }
  ASSERT_EQ(list.size(), 147u);
  std::string svg = "<svg xmlns='http://www.w3.org/2000/svg' width='1' height='" + std::to_string(list.size()) + "'>";
  for (std::size_t i = 0; i < list.size(); ++i)
    svg += "<rect y='" + std::to_string(i) + "' width='1' height='1' fill='" + list[i] + "'/>";
  write_text(dir / "all.svg", svg + "</svg>");
  ASSERT_EQ(run_command("rsvg-convert -o " + quote((dir / "all.png").string()) + " " + quote((dir / "all.svg").string()), &out), 0) << out;
  auto theirs = read_image((dir / "all.png").string());
  ASSERT_TRUE(theirs);
  write_text(dir / "empty.svg", "<svg xmlns='http://www.w3.org/2000/svg' width='1' height='1'/>");
  for (std::size_t i = 0; i < list.size(); ++i) {
    ASSERT_EQ(run_command(cli() + " render " + quote((dir / "empty.svg").string()) + " -b " + list[i] + " -o " +
                              quote((dir / "one.png").string()), &out), 0) << list[i] << ": " << out;
    auto ours = read_image((dir / "one.png").string());
    ASSERT_TRUE(ours);
    for (int c = 0; c < 3; ++c) EXPECT_EQ(ours->rgb[c], theirs->pixel(int(i), 0)[c]) << list[i] << " channel " << c;
  }
}

// --background of the photo commands: the colour under transparent pixels
// of the input (the library's ImageReadOptions::background), checked on a
// half-transparent PNG that rsvg-convert writes.
TEST(CliFiles, BackgroundUnderTransparentInput) {
  if (!have_program("rsvg-convert")) GTEST_SKIP() << "rsvg-convert is not installed (scripts/setup installs it)";
  const fs::path dir = temp_dir();
  write_text(dir / "half.svg", "<svg xmlns='http://www.w3.org/2000/svg' width='8' height='8'>"
                               "<rect width='4' height='8' fill='#ff0000'/></svg>");
  std::string out;
  ASSERT_EQ(run_command("rsvg-convert -o " + quote((dir / "half.png").string()) + " " + quote((dir / "half.svg").string()), &out), 0) << out;
  ImageReadOptions o;
  auto white = read_image((dir / "half.png").string(), o);
  ASSERT_TRUE(white);
  EXPECT_EQ(white->pixel(0, 7)[0], 1.f);  // transparent: white by default
  EXPECT_EQ(white->pixel(0, 7)[2], 1.f);
  o.background[0] = 0, o.background[1] = 0, o.background[2] = 1;
  auto blue = read_image((dir / "half.png").string(), o);
  ASSERT_TRUE(blue);
  EXPECT_EQ(blue->pixel(0, 7)[0], 0.f);
  EXPECT_EQ(blue->pixel(0, 7)[2], 1.f);
  EXPECT_EQ(blue->pixel(0, 0)[0], 1.f);  // opaque red stays
  EXPECT_EQ(blue->pixel(0, 0)[2], 0.f);
  // The commands refuse a bad or transparent colour before reading anything.
  EXPECT_EQ(run_command(cli() + " vectorize " + quote((dir / "half.png").string()) + " -b transparent -o " +
                            quote((dir / "v.svg").string()), &out), 1);
  EXPECT_NE(out.find("must be an opaque colour"), std::string::npos) << out;
  EXPECT_EQ(run_command(cli() + " abstract " + quote((dir / "half.png").string()) + " -b whit -o " +
                            quote((dir / "a.png").string()), &out), 1);
  EXPECT_NE(out.find("did you mean 'white'"), std::string::npos) << out;
}

// vectorize reads a photo from standard input and writes SVG to standard
// output: the same document as from and to files.
TEST(CliFiles, VectorizeThroughPipes) {
  const fs::path dir = temp_dir();
  write_text(dir / "a.svg", kSimple);
  std::string out;
  ASSERT_EQ(run_command(cli() + " render " + quote((dir / "a.svg").string()) + " -w 100 -o " + quote((dir / "a.png").string()), &out), 0) << out;
  ASSERT_EQ(run_command(cli() + " vectorize -q --color-fit 0 --scales 4 " + quote((dir / "a.png").string()) + " -o " +
                            quote((dir / "file.svg").string()), &out), 0) << out;
  ASSERT_EQ(run_to_file("cat " + quote((dir / "a.png").string()) + " | " + cli() +
                            " vectorize -q --color-fit 0 --scales 4 - -o - --format svg",
                        dir / "pipe.svg", &out), 0) << out;
  EXPECT_EQ(bytes(dir / "pipe.svg"), bytes(dir / "file.svg"));
  EXPECT_FALSE(bytes(dir / "pipe.svg").empty());
}

// A batch's progress counts files: with --progress=json the last "file"
// line says 2 of 2, with one job or two (parsed by Python's json module).
TEST(CliFiles, BatchProgressCountsFiles) {
  const fs::path dir = temp_dir();
  write_text(dir / "a.svg", kSimple);
  write_text(dir / "b.svg", kOther);
  const std::string py =
      "import json,sys; ls=[json.loads(l) for l in open(sys.argv[1]) if l.strip()]; "
      "f=[l for l in ls if l['stage']=='file']; "
      "assert f and f[-1]['done']==2 and f[-1]['total']==2 and f[-1]['fraction']==1, ls; print('ok')";
  for (const char* jobs : {"1", "2"}) {
    std::string out;
    ASSERT_EQ(run_command("(" + cli() + " render -j " + jobs + " " + quote((dir / "a.svg").string()) + " " +
                              quote((dir / "b.svg").string()) + " -o " + quote((dir / "out").string() + "/") +
                              " --progress=json 2> " + quote((dir / "p.json").string()) + ")", &out), 0) << out;
    ASSERT_EQ(run_command("/usr/bin/python3 -c " + quote(py) + " " + quote((dir / "p.json").string()), &out), 0)
        << jobs << ": " << out << read_text(dir / "p.json");
  }
}

// keyframe and animate through pipes: a keyframe from stdin, the animation
// to stdout (the same bytes as to a file), and its video to stdout.
TEST(CliFiles, KeyframeAndAnimateThroughPipes) {
  const fs::path dir = temp_dir();
  write_text(dir / "a.svg", kSimple);
  const std::string a = quote((dir / "a.svg").string());
  std::string out;
  ASSERT_EQ(run_command(cli() + " keyframe " + a + " " + a + " -o " + quote((dir / "file.svg").string()), &out), 0) << out;
  ASSERT_EQ(run_to_file("cat " + a + " | " + cli() + " keyframe - " + a + " -o - -f svg", dir / "pipe.svg", &out), 0) << out;
  EXPECT_EQ(bytes(dir / "pipe.svg"), bytes(dir / "file.svg"));
  ASSERT_EQ(run_to_file(cli() + " animate -q -w 64 --fps 4 - -o - -f avi < " + quote((dir / "file.svg").string()),
                        dir / "pipe.avi", &out), 0) << out;
  const std::string avi = bytes(dir / "pipe.avi");
  ASSERT_GT(avi.size(), 12u);
  EXPECT_EQ(avi.substr(0, 4), "RIFF");
  EXPECT_EQ(avi.substr(8, 4), "AVI ");
}

// convert --preview -b: the embedded preview of a file without curves has
// the background colour (read back from the file and decoded).
TEST(CliFiles, PreviewBackground) {
  const fs::path dir = temp_dir();
  write_text(dir / "empty.svg", "<svg xmlns='http://www.w3.org/2000/svg' width='6' height='4'/>");
  std::string out;
  ASSERT_EQ(run_command(cli() + " convert " + quote((dir / "empty.svg").string()) + " --preview -b '#ff8000' -o " +
                            quote((dir / "p.svg").string()), &out), 0) << out;
  auto doc = load_document((dir / "p.svg").string());
  ASSERT_TRUE(doc) << doc.error().to_string();
  ASSERT_TRUE(doc->preview);
  auto img = decode_image(doc->preview->data.data(), doc->preview->data.size());
  ASSERT_TRUE(img) << img.error().to_string();
  EXPECT_EQ(img->width, 6);
  EXPECT_EQ(img->rgb[0], 1.f);
  EXPECT_EQ(img->rgb[1], 128 / 255.f);
  EXPECT_EQ(img->rgb[2], 0.f);
}
