// SPDX-License-Identifier: GPL-3.0-or-later
// The progress display (cli/progress.h): the line formatter at several
// widths, and the real binary in a pseudo-terminal of 40 and 120 columns,
// on a pipe (nothing without -v) and with --progress=json. Nothing here
// depends on how fast the machine is: every stage is drawn when it begins,
// however short it is.
#include "progress.h"
#include "testing.h"

#include <dcurves/format/io.h>
#include <dcurves/image/image_io.h>
#include <dcurves/raster/render.h>

#include <gtest/gtest.h>

#include <atomic>
#include <cerrno>
#include <cmath>
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <poll.h>
#include <pty.h>
#include <string>
#include <sys/ioctl.h>
#include <sys/wait.h>
#include <termios.h>
#include <unistd.h>
#include <vector>

namespace {

using dcurves::cli::estimate_eta;
using dcurves::cli::format_duration;
using dcurves::cli::format_progress_json;
using dcurves::cli::format_progress_line;
using dcurves::cli::ProgressView;
namespace dt = dcurves::testing;
namespace fs = std::filesystem;

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

ProgressView diffusion_view() {
  ProgressView v;
  v.stage = "diffusion";
  v.fraction = 0.42;
  v.elapsed_s = 3.2;
  v.eta_s = estimate_eta(v.elapsed_s, v.fraction);
  return v;
}

ProgressView animate_view() {
  ProgressView v;
  v.group = "frame";
  v.group_done = 12;
  v.group_total = 73;
  v.stage = "diffusion";
  v.fraction = 0.4;
  v.elapsed_s = 75;
  v.eta_s = 381;
  return v;
}

TEST(ProgressLine, NeverLongerThanWidthMinusOne) {
  for (const ProgressView& v : {diffusion_view(), animate_view()}) {
    for (int width = 0; width <= 200; ++width) {
      const std::string line = format_progress_line(v, width);
      EXPECT_LE(int(line.size()), std::max(0, width - 1)) << width << ": " << line;
      for (char c : line) EXPECT_TRUE(c >= 0x20 && c < 0x7f) << width << ": " << line;
    }
  }
}

TEST(ProgressLine, At120EverythingIsShown) {
  const std::string line = format_progress_line(diffusion_view(), 120);
  EXPECT_TRUE(contains(line, "diffusion 42%")) << line;
  EXPECT_TRUE(contains(line, "[#")) << line;       // the bar
  EXPECT_TRUE(contains(line, "3.2s")) << line;     // elapsed
  EXPECT_TRUE(contains(line, "4.4s left")) << line;  // 3.2·0.58/0.42
  const std::string anim = format_progress_line(animate_view(), 120);
  EXPECT_TRUE(contains(anim, "frame 12/73: diffusion 40%")) << anim;
  EXPECT_TRUE(contains(anim, "[")) << anim;
  EXPECT_TRUE(contains(anim, "1m15s")) << anim;
  EXPECT_TRUE(contains(anim, "6m21s left")) << anim;
  EXPECT_LE(anim.size(), 119u);
}

TEST(ProgressLine, At40TheBarGoesFirstThenTheTimeLeft) {
  const std::string line = format_progress_line(diffusion_view(), 40);
  EXPECT_TRUE(contains(line, "diffusion 42%")) << line;
  EXPECT_LE(line.size(), 39u) << line;
  // 40 columns still hold a short bar here; the animation's longer line does not.
  const std::string anim = format_progress_line(animate_view(), 40);
  EXPECT_TRUE(contains(anim, "frame 12/73: diffusion 40%")) << anim;
  EXPECT_FALSE(contains(anim, "[")) << anim;
  EXPECT_LE(anim.size(), 39u) << anim;
  // Order of what is dropped: the bar, then the time left, then the elapsed time.
  const std::string narrow = format_progress_line(animate_view(), 33);
  EXPECT_EQ(narrow, "frame 12/73: diffusion 40% 1m15s");
  EXPECT_EQ(format_progress_line(animate_view(), 28), "frame 12/73: diffusion 40%");
}

TEST(ProgressLine, At20TheStageNameIsShortenedLast) {
  const std::string line = format_progress_line(animate_view(), 20);
  EXPECT_LE(line.size(), 19u) << line;
  EXPECT_TRUE(contains(line, "frame 12/73")) << line;  // the count is kept
  EXPECT_TRUE(contains(line, "40%")) << line;
  EXPECT_EQ(line, "frame 12/73: di 40%");
  EXPECT_EQ(format_progress_line(animate_view(), 22), "frame 12/73: di.. 40%");
  EXPECT_EQ(format_progress_line(diffusion_view(), 20), "diffusion 42% 3.2s");
  EXPECT_EQ(format_progress_line(diffusion_view(), 14), "diffusion 42%");
  EXPECT_EQ(format_progress_line(diffusion_view(), 10), "dif.. 42%");
}

TEST(ProgressLine, CountedStagesAndDurations) {
  ProgressView v;
  v.stage = "frame";
  v.done = 12;
  v.total = 73;
  v.unit = "frame";
  v.elapsed_s = 3.2;
  const std::string line = format_progress_line(v, 120);
  EXPECT_TRUE(contains(line, "frame 12/73 [")) << line;
  EXPECT_EQ(format_duration(0.04), "0.0s");
  EXPECT_EQ(format_duration(65), "1m05s");
  EXPECT_EQ(format_duration(7380), "2h03m");
  EXPECT_LT(estimate_eta(0.3, 0.5), 0);   // too early
  EXPECT_LT(estimate_eta(10, 0.01), 0);   // too little done
  EXPECT_NEAR(estimate_eta(2, 0.25), 6, 1e-12);
  const std::string json = format_progress_json(v);
  EXPECT_EQ(json, "{\"stage\":\"frame\",\"done\":12,\"total\":73,\"unit\":\"frame\",\"fraction\":0.1644,"
                  "\"elapsed_s\":3.200}");
}

// note(): on a terminal the progress line is cleared, the note printed on a
// line of its own, and the progress line drawn again.
TEST(ProgressReporter, ANoteClearsTheLineAndRedrawsIt) {
  int master = -1, slave = -1;
  winsize ws{};
  ws.ws_row = 24;
  ws.ws_col = 80;
  ASSERT_EQ(::openpty(&master, &slave, nullptr, nullptr, &ws), 0) << std::strerror(errno);
  std::fflush(stderr);
  const int saved = ::dup(STDERR_FILENO);
  ASSERT_GE(saved, 0);
  ::dup2(slave, STDERR_FILENO);
  {
    dcurves::cli::ProgressReporter bar("test", dcurves::cli::ProgressMode::Auto, false, false);
    bar.stage("solve");
    bar.note("level 1: solved");
    bar.finish();
  }
  std::fflush(stderr);
  ::dup2(saved, STDERR_FILENO);
  ::close(saved);
  ::close(slave);
  std::string out;
  char buf[4096];
  for (ssize_t n; (n = ::read(master, buf, sizeof buf)) > 0;) out.append(buf, std::size_t(n));
  ::close(master);
  // The terminal turns "\n" into "\r\n".
  const std::size_t at = out.find("\r\x1b[Klevel 1: solved\r\n");
  ASSERT_NE(at, std::string::npos) << out;
  EXPECT_NE(out.find("\rsolve", at), std::string::npos) << "not drawn again: " << out;
  EXPECT_LT(out.find("solve"), at) << out;  // drawn before the note
}

// --- the raster renderer's callback ------------------------------------

struct Call {
  std::string stage;
  double fraction;
};

// Renders with and without a progress callback: the same image to the bit,
// the stages in order, each from 0 to 1 without going back, the calls
// never concurrent.
std::vector<Call> render_with_progress(const dcurves::RenderOptions& base) {
  auto doc = dcurves::load_document((dt::source_dir() / "samples" / "portrait.svg").string());
  EXPECT_TRUE(doc);
  if (!doc) return {};
  auto plain = dcurves::render(*doc, base);
  EXPECT_TRUE(plain);
  std::vector<Call> calls;
  std::atomic<int> inside{0};
  bool overlap = false;
  dcurves::RenderOptions o = base;
  o.progress = [&](const char* stage, double f) {
    if (inside.fetch_add(1) != 0) overlap = true;
    calls.push_back({stage, f});
    inside.fetch_sub(1);
  };
  auto img = dcurves::render(*doc, o);
  EXPECT_TRUE(img);
  if (!plain || !img) return {};
  EXPECT_TRUE(plain->rgb == img->rgb) << "the callback changed the image";
  EXPECT_FALSE(overlap);
  // Per stage: first 0, last 1, never decreasing.
  for (std::size_t i = 0; i < calls.size(); ++i) {
    const bool first = i == 0 || calls[i - 1].stage != calls[i].stage;
    const bool last = i + 1 == calls.size() || calls[i + 1].stage != calls[i].stage;
    if (first) {
      EXPECT_EQ(calls[i].fraction, 0) << calls[i].stage;
    } else {
      EXPECT_GE(calls[i].fraction, calls[i - 1].fraction) << calls[i].stage;
    }
    if (last) {
      EXPECT_EQ(calls[i].fraction, 1) << calls[i].stage;
    }
  }
  return calls;
}

std::vector<std::string> stage_names(const std::vector<Call>& calls) {
  std::vector<std::string> names;
  for (const Call& c : calls)
    if (names.empty() || names.back() != c.stage) names.push_back(c.stage);
  return names;
}

TEST(RenderProgress, StagesInOrderAndTheImageUnchanged) {
  dcurves::RenderOptions o;
  o.width = 384;
  o.threads = 3;  // the diffusion's estimates come from the workers
  const auto calls = render_with_progress(o);
  EXPECT_EQ(stage_names(calls), (std::vector<std::string>{"constraints", "diffusion", "blur"}));
  int diffusion = 0;
  for (const Call& c : calls) diffusion += c.stage == "diffusion" && c.fraction > 0 && c.fraction < 1;
  EXPECT_GE(diffusion, 1) << "no progress inside the solve";
  o.blur = false;
  o.threads = 1;
  EXPECT_EQ(stage_names(render_with_progress(o)), (std::vector<std::string>{"constraints", "diffusion"}));
  o.preview = true;
  EXPECT_EQ(stage_names(render_with_progress(o)), (std::vector<std::string>{"constraints", "diffusion"}));
}

TEST(RenderProgress, AViewportSolvesTheCoarseCanvasFirst) {
  dcurves::RenderOptions o;
  o.width = 128;
  o.viewport = dcurves::Viewport{100, 100, 200, 200};
  EXPECT_EQ(stage_names(render_with_progress(o)),
            (std::vector<std::string>{"coarse constraints", "coarse diffusion", "constraints", "diffusion", "blur"}));
}

TEST(RenderProgress, TheDirectSolverReportsItsStages) {
  dcurves::RenderOptions o;
  o.width = 64;
  o.solver = dcurves::Solver::Direct;
  EXPECT_EQ(stage_names(render_with_progress(o)), (std::vector<std::string>{"constraints", "diffusion", "blur"}));
}

// --- the binary ---------------------------------------------------------

std::string cli() { return dt::quote(dt::cli_path().string()); }

// Runs a command line with its stderr (only) to the file `err`; its exit status.
int run_stderr_to(const std::string& command, const std::string& err) {
  return dt::run_command("(" + command + " 2>" + dt::quote(err) + ")");
}

fs::path portrait() { return dt::source_dir() / "samples" / "portrait.svg"; }

// Runs argv in a pseudo-terminal `columns` wide; returns what it wrote
// (stdout and stderr) and its exit status. A watchdog (not a speed test)
// kills it after 300 s.
std::string run_in_pty(const std::vector<std::string>& args, int columns, int* status) {
  winsize ws{};
  ws.ws_row = 24;
  ws.ws_col = static_cast<unsigned short>(columns);
  int master = -1;
  const pid_t pid = ::forkpty(&master, nullptr, nullptr, &ws);
  if (pid < 0) {
    *status = -1;
    return "forkpty failed: " + std::string(std::strerror(errno));
  }
  if (pid == 0) {
    std::vector<char*> argv;
    for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    ::unsetenv("COLUMNS");  // the width must come from the terminal
    ::execv(argv[0], argv.data());
    std::_Exit(127);
  }
  std::string out;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(300);
  char buf[4096];
  for (;;) {
    pollfd p{master, POLLIN, 0};
    const int r = ::poll(&p, 1, 1000);
    if (r > 0) {
      const ssize_t n = ::read(master, buf, sizeof buf);
      if (n > 0) {
        out.append(buf, std::size_t(n));
        continue;
      }
      if (n < 0 && errno == EINTR) continue;
      break;  // EIO: the child closed the terminal
    }
    if (r < 0 && errno != EINTR) break;
    if (std::chrono::steady_clock::now() > deadline) {
      ::kill(pid, SIGKILL);
      out += "\n[killed by the test's watchdog]";
      break;
    }
  }
  ::close(master);
  int ws_status = 0;
  ::waitpid(pid, &ws_status, 0);
  *status = WIFEXITED(ws_status) ? WEXITSTATUS(ws_status) : -1;
  return out;
}

// The drawn lines: split on '\r' and '\n', escape sequences removed.
std::vector<std::string> drawn_lines(const std::string& out) {
  std::vector<std::string> lines;
  std::string cur;
  for (std::size_t i = 0; i < out.size(); ++i) {
    const char c = out[i];
    if (c == '\x1b') {
      // CSI: ESC [ parameters, final byte in @..~
      if (i + 1 < out.size() && out[i + 1] == '[') {
        i += 2;
        while (i < out.size() && !(out[i] >= '@' && out[i] <= '~')) ++i;
      } else {
        ++i;
      }
      continue;
    }
    if (c == '\r' || c == '\n') {
      if (!cur.empty()) lines.push_back(cur);
      cur.clear();
      continue;
    }
    cur += c;
  }
  if (!cur.empty()) lines.push_back(cur);
  return lines;
}

void check_render_in_pty(int columns) {
  const fs::path dir = dt::temp_dir();
  const std::string png = (dir / "out.png").string();
  int status = 0;
  const std::string out =
      run_in_pty({dt::cli_path().string(), "render", portrait().string(), "--width", "1024", "-o", png}, columns,
                 &status);
  ASSERT_EQ(status, 0) << out;
  EXPECT_TRUE(fs::exists(png));
  const std::vector<std::string> lines = drawn_lines(out);
  ASSERT_FALSE(lines.empty()) << "nothing drawn";
  bool constraints = false, diffusion = false, blur = false, bar = false;
  for (const std::string& l : lines) {
    EXPECT_LE(int(l.size()), columns - 1) << "'" << l << "'";
    constraints |= contains(l, "constraints");
    diffusion |= contains(l, "diffusion");
    blur |= contains(l, "blur");
    bar |= contains(l, "[");
  }
  EXPECT_TRUE(constraints) << out;
  EXPECT_TRUE(diffusion) << out;
  EXPECT_TRUE(blur) << out;
  if (columns >= 120) {
    EXPECT_TRUE(bar) << out;
  }
  // The line is cleared at the end: the output ends with "\r\x1b[K".
  EXPECT_GE(out.size(), 4u);
  EXPECT_EQ(out.substr(out.size() - 4), "\r\x1b[K") << out;
}

TEST(ProgressCli, RenderInA40ColumnTerminal) { check_render_in_pty(40); }
TEST(ProgressCli, RenderInA120ColumnTerminal) { check_render_in_pty(120); }

TEST(ProgressCli, AnimateInA40ColumnTerminalShowsTheFrameCount) {
  const fs::path dir = dt::temp_dir();
  int status = 0;
  const std::string out = run_in_pty({dt::cli_path().string(), "animate",
                                      (dt::source_dir() / "samples" / "animation" / "sunrise.svg").string(), "--fps",
                                      "4", "--width", "64", "-o", (dir / "f%03d.png").string()},
                                     40, &status);
  ASSERT_EQ(status, 0) << out;
  bool frame = false;
  for (const std::string& l : drawn_lines(out)) {
    EXPECT_LE(l.size(), 39u) << "'" << l << "'";
    frame |= contains(l, "frame ") && contains(l, "/");
  }
  EXPECT_TRUE(frame) << out;
}

TEST(ProgressCli, NothingOnAPipeWithoutVerbose) {
  const fs::path dir = dt::temp_dir();
  const std::string png = dt::quote((dir / "out.png").string());
  const std::string err = (dir / "err.txt").string();
  ASSERT_EQ(run_stderr_to(cli() + " render " + dt::quote(portrait().string()) + " --width 256 -o " + png, err), 0);
  EXPECT_EQ(dt::read_text(err), "");
  // -v: plain lines, one per stage (no carriage returns, no escapes).
  ASSERT_EQ(run_stderr_to(cli() + " render " + dt::quote(portrait().string()) + " --width 256 -v -o " + png, err),
            0);
  const std::string text = dt::read_text(err);
  EXPECT_TRUE(contains(text, "dcurves render: diffusion")) << text;
  EXPECT_FALSE(contains(text, "\r")) << text;
  EXPECT_FALSE(contains(text, "\x1b")) << text;
  // -q and --progress=none: nothing but the -v report.
  ASSERT_EQ(run_stderr_to(cli() + " render " + dt::quote(portrait().string()) + " --width 256 -v -q -o " + png, err),
            0);
  EXPECT_FALSE(contains(dt::read_text(err), "dcurves render: diffusion"));
  ASSERT_EQ(run_stderr_to(cli() + " render " + dt::quote(portrait().string()) +
                            " --width 256 --progress=none -o " + png, err),
            0);
  EXPECT_EQ(dt::read_text(err), "");
}

TEST(ProgressCli, BadProgressModeIsAUsageError) {
  std::string out;
  EXPECT_EQ(dt::run_command(cli() + " render " + dt::quote(portrait().string()) + " -o x.png --progress=fancy", &out),
            2)
      << out;
}

// Checks every line of `path` with Python's json module: an object with
// stage, fraction in [0, 1], elapsed_s; and the last line of each stage
// named in `stages` has fraction 1. Prints "ok" or the problem.
std::string check_json_lines(const std::string& path, const std::string& stages) {
  const std::string script =
      "import json,sys\n"
      "last={}\n"
      "for n,line in enumerate(open(sys.argv[1])):\n"
      "    o=json.loads(line)\n"
      "    assert isinstance(o,dict),n\n"
      "    assert isinstance(o['stage'],str),n\n"
      "    assert 0<=o['fraction']<=1,n\n"
      "    assert o['elapsed_s']>=0,n\n"
      "    if 'eta_s' in o: assert o['eta_s']>=0,n\n"
      "    last[o['stage']]=o['fraction']\n"
      "for s in sys.argv[2].split(','):\n"
      "    assert last.get(s)==1,(s,last)\n"
      "print('ok')\n";
  const fs::path py = fs::path(path).parent_path() / "check.py";
  dt::write_text(py, script);
  std::string out;
  dt::run_command("/usr/bin/python3 " + dt::quote(py.string()) + " " + dt::quote(path) + " " + stages + " 2>&1",
                  &out);
  return out;
}

TEST(ProgressCli, JsonLinesParseAndEndAtOne) {
  if (!fs::exists("/usr/bin/python3")) GTEST_SKIP() << "no /usr/bin/python3 to parse the JSON";
  const fs::path dir = dt::temp_dir();
  const std::string err = (dir / "progress.jsonl").string();
  ASSERT_EQ(run_stderr_to(cli() + " render " + dt::quote(portrait().string()) + " --width 512 --progress=json -o " +
                            dt::quote((dir / "out.png").string()), err),
            0);
  const std::string text = dt::read_text(err);
  EXPECT_TRUE(contains(text, "\"stage\":\"diffusion\"")) << text;
  EXPECT_EQ(check_json_lines(err, "constraints,diffusion,blur"), "ok\n") << text;
  // json wins over -q (a program asked for it); animate: the frame group ends at 1.
  ASSERT_EQ(run_stderr_to(cli() + " animate " +
                            dt::quote((dt::source_dir() / "samples" / "animation" / "sunrise.svg").string()) +
                            " --fps 4 --width 48 -q --progress=json -o " + dt::quote((dir / "f%03d.png").string()), err),
            0);
  const std::string anim = dt::read_text(err);
  EXPECT_TRUE(contains(anim, "\"stage\":\"frame\"")) << anim;
  EXPECT_EQ(check_json_lines(err, "frame"), "ok\n") << anim;
}

TEST(ProgressCli, VisionCommandsWriteJsonLines) {
  if (!fs::exists("/usr/bin/python3")) GTEST_SKIP() << "no /usr/bin/python3 to parse the JSON";
  const fs::path dir = dt::temp_dir();
  dcurves::Image img;
  img.width = 96;
  img.height = 64;
  img.rgb.resize(std::size_t(img.width) * img.height * 3);
  for (int i = 0; i < img.height; ++i)
    for (int j = 0; j < img.width; ++j)
      for (int c = 0; c < 3; ++c)
        img.rgb[(std::size_t(i) * img.width + j) * 3 + c] =
            std::hypot(j - 48.0, i - 32.0) < 20 ? 0.2f + 0.3f * c : 0.9f - 0.2f * c;
  const std::string png = (dir / "in.png").string();
  ASSERT_TRUE(dcurves::write_image(img, png));
  const std::string err = (dir / "progress.jsonl").string();
  std::string out;
  if (dt::run_command(cli() + " vectorize --help", &out) != 0) GTEST_SKIP() << "no vision plugin: " << out;
  ASSERT_EQ(run_stderr_to(cli() + " vectorize " + dt::quote(png) + " --progress=json -o " +
                              dt::quote((dir / "out.svg").string()),
                          err),
            0)
      << dt::read_text(err);
  EXPECT_EQ(check_json_lines(err, "vectorize"), "ok\n") << dt::read_text(err);
  ASSERT_EQ(run_stderr_to(cli() + " abstract " + dt::quote(png) + " --progress=json -o " +
                              dt::quote((dir / "abstract.png").string()),
                          err),
            0)
      << dt::read_text(err);
  EXPECT_EQ(check_json_lines(err, "abstract"), "ok\n") << dt::read_text(err);
  // A pipe without -v: nothing.
  ASSERT_EQ(run_stderr_to(cli() + " abstract " + dt::quote(png) + " -o " + dt::quote((dir / "abstract.png").string()),
                          err),
            0);
  EXPECT_EQ(dt::read_text(err), "");
}

TEST(ProgressCli, AnErrorClearsTheLineAndSkipsTheLastJsonLine) {
  const fs::path dir = dt::temp_dir();
  const std::string err = (dir / "err.txt").string();
  // Offset 0 leaves no colour source: an error after the progress began.
  EXPECT_EQ(run_stderr_to(cli() + " render " + dt::quote(portrait().string()) +
                            " --width 128 --offset 0 --progress=json -o " + dt::quote((dir / "out.png").string()), err),
            1);
  const std::string text = dt::read_text(err);
  EXPECT_TRUE(contains(text, "dcurves render: ")) << text;
  EXPECT_FALSE(contains(text, "\"stage\":\"diffusion\"")) << text;
}

}  // namespace
