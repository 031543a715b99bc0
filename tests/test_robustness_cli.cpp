// SPDX-License-Identifier: GPL-3.0-or-later
// Failure behaviour of the writers and commands (docs/LIMITS.md): in-place
// writes keep mode, owner, group and links; read-only outputs need --force;
// outputs are checked before any work; temporary files go on SIGTERM;
// memory is estimated before allocating; messages print numbers briefly.
#include <dcurves/image/image_io.h>
#include <dcurves/format/io.h>
#include <dcurves/format/memory.h>
#include <dcurves/raster/render.h>

#include "testing.h"

#include <gtest/gtest.h>

#include <chrono>
#include <csignal>
#include <fstream>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

using namespace dcurves;
using namespace dcurves::testing;

namespace {

std::string cli() { return quote(cli_path().string()); }

// AddressSanitizer reserves terabytes of address space for its shadow
// memory, so an instrumented binary cannot start under `ulimit -v`: the
// address-space tests run in the Release pass only.
#if defined(__SANITIZE_ADDRESS__)
constexpr bool kAsan = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
constexpr bool kAsan = true;
#else
constexpr bool kAsan = false;
#endif
#else
constexpr bool kAsan = false;
#endif
#define SKIP_UNDER_ASAN() \
  if (kAsan) GTEST_SKIP() << "ulimit -v cannot be combined with AddressSanitizer (Release pass only)"

const char* kSimple = R"(<svg xmlns="http://www.w3.org/2000/svg" xmlns:q="urn:dcurves:diffusion-curves"
     width="200" height="100">
  <path d="M 10 50 C 60 0 140 100 190 50" q:id="wave" q:left="0 #ff0000;1 #ffff00"
        q:right="0 #0000ff" q:blur="0 0;1 4"/>
</svg>
)";

fs::path simple_file(const fs::path& dir, const std::string& name = "simple.svg") {
  fs::path p = dir / name;
  write_text(p, kSimple);
  return p;
}

unsigned mode_of(const fs::path& p) {
  struct stat st {};
  EXPECT_EQ(::stat(p.c_str(), &st), 0) << p;
  return st.st_mode & 07777;
}

// Entries of `dir` other than `keep` (temporary files left behind).
int others(const fs::path& dir, std::initializer_list<fs::path> keep) {
  int n = 0;
  for (auto& e : fs::directory_iterator(dir)) {
    bool k = false;
    for (const fs::path& p : keep) k = k || e.path() == p;
    n += !k;
  }
  return n;
}

std::string run(const std::string& args, int* rc) {
  std::string out;
  *rc = run_command(cli() + " " + args, &out);
  return out;
}

fs::path portrait() { return source_dir() / "samples" / "portrait.svg"; }

}  // namespace

// ---- Atomic replacement: mode, owner, group, links, read-only ------------------

TEST(AtomicWrite, KeepsModeOfReplacedFile) {
  const fs::path p = temp_dir() / "a.txt";
  write_text(p, "old");
  ::chmod(p.c_str(), 0640);
  ASSERT_TRUE(write_file_atomic(p.string(), "new"));
  EXPECT_EQ(read_text(p), "new");
  EXPECT_EQ(mode_of(p), 0640u);
  EXPECT_EQ(others(p.parent_path(), {p}), 0);
}

TEST(AtomicWrite, NewFileGetsUmaskMode) {
  const fs::path p = temp_dir() / "new.txt";
  const mode_t old = ::umask(027);
  Status st = write_file_atomic(p.string(), "x");
  ::umask(old);
  ASSERT_TRUE(st);
  EXPECT_EQ(mode_of(p), 0640u);
}

TEST(AtomicWrite, ReadOnlyRefusedUnlessForced) {
  const fs::path p = temp_dir() / "ro.txt";
  write_text(p, "old");
  ::chmod(p.c_str(), 0444);
  Status st = write_file_atomic(p.string(), "new");
  ASSERT_FALSE(st);
  EXPECT_EQ(st.error().code, ErrorCode::Io);
  EXPECT_NE(st.error().message.find("read-only"), std::string::npos) << st.error().message;
  EXPECT_EQ(read_text(p), "old");
  FileWriteOptions fo;
  fo.force = true;
  ASSERT_TRUE(write_file_atomic(p.string(), "new", fo));
  EXPECT_EQ(read_text(p), "new");
  EXPECT_EQ(mode_of(p), 0444u);
  EXPECT_EQ(others(p.parent_path(), {p}), 0);
}

TEST(AtomicWrite, WritesThroughSymlinks) {
  const fs::path dir = temp_dir();
  fs::create_directory(dir / "real");
  const fs::path target = dir / "real" / "t.txt";
  write_text(target, "old");
  // A chain of two links, the first relative.
  fs::create_symlink(fs::path("real") / "t.txt", dir / "l1");
  fs::create_symlink(dir / "l1", dir / "l2");
  ASSERT_TRUE(write_file_atomic((dir / "l2").string(), "new"));
  EXPECT_TRUE(fs::is_symlink(fs::symlink_status(dir / "l1")));
  EXPECT_TRUE(fs::is_symlink(fs::symlink_status(dir / "l2")));
  EXPECT_EQ(read_text(target), "new");
  EXPECT_EQ(others(dir / "real", {target}), 0);  // the temporary file was in the target's folder
  // A dangling link: its target is created.
  fs::create_symlink(dir / "real" / "later.txt", dir / "dangling");
  ASSERT_TRUE(write_file_atomic((dir / "dangling").string(), "made"));
  EXPECT_TRUE(fs::is_symlink(fs::symlink_status(dir / "dangling")));
  EXPECT_EQ(read_text(dir / "real" / "later.txt"), "made");
}

TEST(AtomicWrite, KeepsOwnerAndGroup) {
  if (::geteuid() != 0) GTEST_SKIP() << "changing a file's owner needs root";
  const fs::path p = temp_dir() / "owned.txt";
  write_text(p, "old");
  ASSERT_EQ(::chown(p.c_str(), 65534, 12345), 0);
  ::chmod(p.c_str(), 0660);
  ASSERT_TRUE(write_file_atomic(p.string(), "new"));
  struct stat st {};
  ASSERT_EQ(::stat(p.c_str(), &st), 0);
  EXPECT_EQ(st.st_uid, 65534u);
  EXPECT_EQ(st.st_gid, 12345u);
  EXPECT_EQ(st.st_mode & 07777, 0660u);
}

TEST(AtomicWrite, OutputPathChecks) {
  const fs::path dir = temp_dir();
  EXPECT_FALSE(check_output_path((dir / "no" / "x.svg").string()));
  Status st = check_output_path(dir.string());
  ASSERT_FALSE(st);
  EXPECT_NE(st.error().message.find("is a directory"), std::string::npos);
  EXPECT_TRUE(check_output_path((dir / "fresh.svg").string()));
  write_text(dir / "a", "1");
  fs::create_symlink(dir / "a", dir / "b");
  EXPECT_TRUE(same_file((dir / "a").string(), (dir / "b").string()));
  write_text(dir / "c", "1");
  EXPECT_FALSE(same_file((dir / "a").string(), (dir / "c").string()));
}

TEST(AtomicWrite, SigtermRemovesRegisteredTemporaryFile) {
  const fs::path dir = temp_dir();
  const fs::path tmp = dir / ".x.svg.tmp-test";
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    install_temp_cleanup_handlers();
    auto f = AtomicFile::create((dir / "x.svg").string());
    if (!f) ::_exit(3);
    write_text(tmp, "partial");
    if (register_temp_path(tmp.string()) < 0) ::_exit(4);
    if (!fs::exists(f->temp_path())) ::_exit(5);
    ::raise(SIGTERM);
    ::_exit(6);  // not reached: the handler re-raises with the default action
  }
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFSIGNALED(status)) << "exit " << WEXITSTATUS(status);
  EXPECT_EQ(WTERMSIG(status), SIGTERM);
  EXPECT_EQ(others(dir, {}), 0) << "a temporary file is left";
}

TEST(CliRobust, ConvertInPlaceKeepsModeAndRefusesReadOnly) {
  const fs::path dir = temp_dir();
  const fs::path f = simple_file(dir, "f.svg");
  ::chmod(f.c_str(), 0600);
  int rc;
  std::string out = run("convert " + quote(f.string()) + " " + quote(f.string()), &rc);
  ASSERT_EQ(rc, 0) << out;
  EXPECT_EQ(mode_of(f), 0600u);
  const std::string before = read_text(f);
  ::chmod(f.c_str(), 0444);
  out = run("convert " + quote(simple_file(dir, "other.svg").string()) + " " + quote(f.string()) +
                " --no-preview",
            &rc);
  EXPECT_EQ(rc, 1) << out;
  EXPECT_NE(out.find("read-only (give --force"), std::string::npos) << out;
  EXPECT_EQ(read_text(f), before);
  out = run("convert " + quote(f.string()) + " " + quote(f.string()) + " --force", &rc);
  EXPECT_EQ(rc, 0) << out;
  EXPECT_EQ(mode_of(f), 0444u);
  EXPECT_EQ(others(dir, {f, dir / "other.svg"}), 0);
}

TEST(CliRobust, UpdatePreviewKeepsSymlinkModeAndBytes) {
  const fs::path dir = temp_dir();
  // A prolog on several lines, CRLF nowhere, a comment, a final newline.
  const std::string head = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<!-- drawn by hand -->\n";
  std::string text = kSimple;
  write_text(dir / "real.svg", head + text);
  ::chmod((dir / "real.svg").c_str(), 0600);
  fs::create_symlink("real.svg", dir / "link.svg");
  int rc;
  std::string out = run("render " + quote((dir / "link.svg").string()) + " --update-preview --preview-size 32", &rc);
  ASSERT_EQ(rc, 0) << out;
  EXPECT_TRUE(fs::is_symlink(fs::symlink_status(dir / "link.svg")));
  EXPECT_EQ(mode_of(dir / "real.svg"), 0600u);
  const std::string once = read_text(dir / "real.svg");
  // Everything before the inserted image and after it is as it was.
  const std::size_t at = once.find("<image");
  ASSERT_NE(at, std::string::npos) << once;
  const std::size_t end = once.find("/>", at) + 2;
  const std::string original = head + text;
  const std::size_t root_gt = original.find('>', original.find("<svg")) + 1;
  EXPECT_EQ(once.substr(0, root_gt - 1), original.substr(0, root_gt - 1));  // up to the root's '>'
  EXPECT_EQ(once.substr(end), original.substr(root_gt));
  EXPECT_EQ(once.back(), '\n');
  // A second update replaces only the data: the bytes around the href value stay.
  out = run("render " + quote((dir / "link.svg").string()) + " --update-preview --preview-size 16", &rc);
  ASSERT_EQ(rc, 0) << out;
  const std::string twice = read_text(dir / "real.svg");
  const std::size_t v = once.find("base64,") + 7;
  EXPECT_EQ(twice.substr(0, v), once.substr(0, v));
  const std::size_t q1 = once.find('"', v), q2 = twice.find('"', v);
  EXPECT_EQ(twice.substr(q2), once.substr(q1));
  EXPECT_EQ(others(dir, {dir / "real.svg", dir / "link.svg"}), 0);
}

TEST(CliRobust, RenderRefusesReadOnlyImageUnlessForced) {
  const fs::path dir = temp_dir();
  const fs::path png = dir / "out.png";
  write_text(png, "old");
  ::chmod(png.c_str(), 0444);
  int rc;
  std::string out = run("render " + quote(simple_file(dir).string()) + " -o " + quote(png.string()), &rc);
  EXPECT_EQ(rc, 1) << out;
  EXPECT_EQ(read_text(png), "old");
  out = run("render " + quote(simple_file(dir).string()) + " -o " + quote(png.string()) + " --force", &rc);
  EXPECT_EQ(rc, 0) << out;
  EXPECT_EQ(mode_of(png), 0444u);
  EXPECT_NE(read_text(png), "old");
}

// ---- Checks before work --------------------------------------------------------

TEST(CliRobust, OutputFolderCheckedBeforeWork) {
  int rc;
  // The missing input is not reached: the output is checked first.
  for (const std::string& args :
       {std::string("render /no/such/in.svg -o /no/such/dir/x.png"),
        std::string("vectorize /no/such/in.png -o /no/such/dir/x.svg"),
        std::string("abstract /no/such/in.png -o /no/such/dir/x.png"),
        std::string("convert /no/such/in.svg /no/such/dir/x.svg")}) {
    std::string out = run(args, &rc);
    EXPECT_EQ(rc, 1) << args << "\n" << out;
    EXPECT_NE(out.find("output folder does not exist"), std::string::npos) << args << "\n" << out;
  }
}

TEST(CliRobust, OutputSameAsInputRefused) {
  const fs::path dir = temp_dir();
  const fs::path a = simple_file(dir, "a.svg");
  const std::string before = read_text(a);
  int rc;
  std::string out = run("keyframe " + quote(a.string()) + " -o " + quote(a.string()), &rc);
  EXPECT_EQ(rc, 1) << out;
  EXPECT_NE(out.find("the output is the input file"), std::string::npos) << out;
  EXPECT_EQ(read_text(a), before);
  // Through another name of the same file (device and inode).
  fs::create_hard_link(a, dir / "hard.svg");
  out = run("keyframe " + quote(a.string()) + " -o " + quote((dir / "hard.svg").string()), &rc);
  EXPECT_EQ(rc, 1) << out;
  // abstract of an image onto itself.
  const fs::path p = dir / "p.png";
  ASSERT_EQ(run_command(cli() + " render " + quote(a.string()) + " -o " + quote(p.string())), 0);
  const std::string img = read_text(p);
  out = run("abstract " + quote(p.string()) + " -o " + quote(p.string()) + " -q", &rc);
  EXPECT_EQ(rc, 1) << out;
  EXPECT_NE(out.find("the output is the input file"), std::string::npos) << out;
  EXPECT_EQ(read_text(p), img);
}

TEST(CliRobust, ThreadsAboveCoresAreClamped) {
  const fs::path dir = temp_dir();
  int rc;
  std::string out = run("render " + quote(simple_file(dir).string()) + " -o " + quote((dir / "x.png").string()) +
                            " --threads 1000 -v",
                        &rc);
  ASSERT_EQ(rc, 0) << out;
  EXPECT_NE(out.find("--threads 1000 is more than the"), std::string::npos) << out;
}

TEST(CliRobust, DirectRendererHasASizeLimit) {
  const fs::path dir = temp_dir();
  int rc;
  const auto t0 = std::chrono::steady_clock::now();
  std::string out = run("render " + quote(simple_file(dir).string()) + " -o " + quote((dir / "x.png").string()) +
                            " --renderer direct --width 2048",
                        &rc);
  EXPECT_EQ(rc, 1) << out;
  EXPECT_NE(out.find("the direct solver takes at most 1048576 pixels (2048x1024 asked)"),
            std::string::npos)
      << out;
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 10.0);
  EXPECT_FALSE(fs::exists(dir / "x.png"));
}

// ---- Messages and ranges -------------------------------------------------------

TEST(CliRobust, MessagesPrintNumbersBriefly) {
  const fs::path dir = temp_dir();
  write_text(dir / "w.svg", "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"1e300\" height=\"10\"/>\n");
  int rc;
  std::string out = run("validate " + quote((dir / "w.svg").string()), &rc);
  EXPECT_EQ(rc, 1);
  EXPECT_NE(out.find("canvas 1e+300x10 exceeds the limits (65536 per side, 268435456 pixels)"),
            std::string::npos)
      << out;
  EXPECT_LT(out.size(), 300u) << out;
  out = run("render " + quote(portrait().string()) + " -o " + quote((dir / "x.png").string()) +
                " --viewport 0,0,1e300,1e300",
            &rc);
  EXPECT_EQ(rc, 1);
  EXPECT_EQ(out.find("-9223372036854775808"), std::string::npos) << out;
  EXPECT_NE(out.find("output of 1e+300x1e+300 px exceeds the limit"), std::string::npos) << out;
}

TEST(CliRobust, NanIsRefusedByEveryRangeCheck) {
  const fs::path dir = temp_dir();
  const std::string in = quote(simple_file(dir).string()), png = quote((dir / "x.png").string());
  int rc;
  for (const std::string& args : {"render " + in + " -o " + png + " --scale nan",
                                  "render " + in + " -o " + png + " --tolerance nan",
                                  "render " + in + " -o " + png + " --offset nan",
                                  "animate " + in + " -o " + quote((dir / "x.mp4").string()) + " --fps nan",
                                  "vectorize x.png -o " + quote((dir / "x.svg").string()) + " --sigma0 nan"}) {
    std::string out = run(args, &rc);
    EXPECT_EQ(rc, 2) << args << "\n" << out;
    EXPECT_NE(out.find("Value nan not in range"), std::string::npos) << args << "\n" << out;
  }
  std::string out = run("render " + in + " -o " + png + " --viewport 0,0,nan,10", &rc);
  EXPECT_EQ(rc, 1) << out;
  EXPECT_NE(out.find("--viewport takes X,Y,W,H"), std::string::npos) << out;
}

TEST(CliRobust, ValidateDirectorySaysSo) {
  int rc;
  std::string out = run("validate " + quote(temp_dir().string()), &rc);
  EXPECT_EQ(rc, 1);
  EXPECT_NE(out.find("is a directory"), std::string::npos) << out;
}

// ---- Reader strictness (spec §1, §10) ------------------------------------------

TEST(CliRobust, ValidateRejectsWhatTheSpecCallsErrors) {
  const fs::path dir = temp_dir();
  const std::string open =
      "<svg xmlns=\"http://www.w3.org/2000/svg\" xmlns:dcv=\"urn:dcurves:diffusion-curves\" "
      "width=\"10\" height=\"10\">\n";
  struct Case {
    std::string body, where, message;
  } cases[] = {
      {"  <desc>caf\xe9</desc>\n", ":2:12:", "invalid UTF-8"},
      {"  <desc>\xed\xa0\x80</desc>\n", ":2:9:", "invalid UTF-8"},  // a surrogate
      {"  <desc>a&#x0;b</desc>\n", ":2:10:", "&#x0; is not an XML character"},
      {"  <desc>&#1;</desc>\n", ":2:9:", "&#1; is not an XML character"},
      {"  <desc>&nbsp;</desc>\n", ":2:9:", "undefined entity &nbsp;"},
      {"  <desc>\x01</desc>\n", ":2:9:", "U+0001 is not allowed"},
      {"  <image dcv:role=\"preview\" href=\"data:image/png;base64,AAAA\"/>\n", ":2:3:",
       "the preview data is not a PNG image"},
  };
  for (const Case& c : cases) {
    const fs::path p = dir / "bad.svg";
    write_text(p, open + c.body + "</svg>\n");
    int rc;
    std::string out = run("validate " + quote(p.string()), &rc);
    EXPECT_EQ(rc, 1) << c.message << "\n" << out;
    EXPECT_NE(out.find(p.string() + c.where + " error:"), std::string::npos) << c.message << "\n" << out;
    EXPECT_NE(out.find(c.message), std::string::npos) << out;
  }
  // What stays valid: the five entities, references to XML characters, and
  // anything inside comments and CDATA.
  const fs::path ok = dir / "ok.svg";
  write_text(ok, open + "  <desc>&lt;&amp;&#233;&#x1F600;\xc3\xa9</desc>\n  <!-- &nbsp; -->\n"
                        "  <desc><![CDATA[&nbsp;]]></desc>\n</svg>\n");
  int rc;
  std::string out = run("validate " + quote(ok.string()), &rc);
  EXPECT_EQ(rc, 0) << out;
}

// ---- Memory --------------------------------------------------------------------

TEST(Memory, EstimateAndCheck) {
  EXPECT_EQ(estimate_bytes(kRenderBlurBytesPerPixel, 16384, 16384),
            std::uint64_t(kRenderBlurBytesPerPixel * 16384.0 * 16384.0));
  EXPECT_EQ(estimate_bytes(100, 0, 10), 0u);
  EXPECT_TRUE(check_memory(1000, 10, 10, "render", 2000));
  Status st = check_memory(std::uint64_t(30e9), 16384, 16384, "render", std::uint64_t(8e9));
  ASSERT_FALSE(st);
  EXPECT_EQ(st.error().code, ErrorCode::Memory);
  EXPECT_EQ(st.error().message, "not enough memory for 16384x16384 render (needs ~30.0 GB, 8.0 GB available)");
  EXPECT_EQ(out_of_memory_message(), "not enough memory for 16384x16384 render (needs ~30.0 GB)");
}

TEST(Memory, AvailableIsAtMostMemAvailableAndTheAddressSpaceLimit) {
  std::ifstream f("/proc/meminfo");
  std::string key;
  std::uint64_t kb = 0, mem_available = 0;
  std::string rest;
  while (f >> key >> kb) {
    std::getline(f, rest);
    if (key == "MemAvailable:") mem_available = kb * 1024;
  }
  ASSERT_GT(mem_available, 0u);
  const MemoryAvailable m = available_memory();
  // MemAvailable moves between the two reads; 5% either way.
  EXPECT_NEAR(double(m.meminfo), double(mem_available), 0.05 * double(mem_available));
  EXPECT_LE(m.bytes(), m.meminfo);
  // Under an address-space limit of current use + 1 GiB, about 1 GiB is left.
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    std::ifstream statm("/proc/self/statm");
    std::uint64_t pages = 0;
    statm >> pages;
    const std::uint64_t used = pages * std::uint64_t(::sysconf(_SC_PAGESIZE));
    struct rlimit rl {used + (1ull << 30), used + (1ull << 30)};
    if (::setrlimit(RLIMIT_AS, &rl) != 0) ::_exit(3);
    const std::uint64_t b = available_memory().bytes();
    ::_exit(b <= (1ull << 30) && b > (1ull << 30) - (64ull << 20) ? 0 : 4);
  }
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0);
}

TEST(Memory, RenderRefusedUnderAddressSpaceLimit) {
  SKIP_UNDER_ASAN();
  const fs::path dir = temp_dir();
  std::string out;
  // 16384x16384 with blur in memory (a JPEG: not streamed tile by tile)
  // needs ~31 GB: refused at once under 2 GB (ulimit -v in KiB).
  const std::string big = "ulimit -v 2000000; " + cli() + " render " + quote(portrait().string()) + " -o " +
                          quote((dir / "big.jpg").string()) + " --width 16384";
  EXPECT_EQ(run_command("bash -c " + quote(big), &out), 1) << out;
  EXPECT_NE(out.find("not enough memory for 16384x16384 render (needs ~"), std::string::npos) << out;
  EXPECT_FALSE(fs::exists(dir / "big.jpg"));
  EXPECT_EQ(others(dir, {}), 0);
  // A size that fits still renders under the same limit.
  const std::string small = "ulimit -v 2000000; " + cli() + " render " + quote(portrait().string()) + " -o " +
                            quote((dir / "small.png").string()) + " --width 256";
  EXPECT_EQ(run_command("bash -c " + quote(small), &out), 0) << out;
}

TEST(Memory, VectorizeAndAbstractRefusedUnderAddressSpaceLimit) {
  SKIP_UNDER_ASAN();
  const fs::path dir = temp_dir();
  // A 2048x2048 photo: vectorize needs ~1.7 GB and abstract ~0.8 GB
  // (docs/PERFORMANCE.md, "Memory estimate per job"); 700 MB are given.
  Image img;
  img.width = img.height = 2048;
  img.rgb.resize(std::size_t(2048) * 2048 * 3);
  for (std::size_t k = 0; k < img.rgb.size(); ++k) img.rgb[k] = float((k * 7919) % 255) / 255.f;
  ASSERT_TRUE(write_image(img, (dir / "p.png").string()));
  std::string out;
  for (const std::string& cmd : {std::string(" vectorize ") + quote((dir / "p.png").string()) + " -q -o " +
                                     quote((dir / "v.svg").string()),
                                 std::string(" abstract ") + quote((dir / "p.png").string()) + " -q -o " +
                                     quote((dir / "a.png").string())}) {
    EXPECT_EQ(run_command("bash -c " + quote("ulimit -v 700000; " + cli() + cmd), &out), 1) << cmd << out;
    EXPECT_NE(out.find("not enough memory for 2048x2048"), std::string::npos) << cmd << "\n" << out;
  }
  EXPECT_EQ(others(dir, {dir / "p.png"}), 0);
}

// A document of 10⁶ curves (70 MB) under an address-space limit it does not
// fit: a clear "memory" error and exit status 1, never an abort; with room
// enough the same file reads.
TEST(Memory, MillionCurveInfoUnderALimit) {
  SKIP_UNDER_ASAN();
  const fs::path dir = temp_dir(), p = dir / "million.svg";
  {
    std::ofstream f(p);
    f << "<svg xmlns=\"http://www.w3.org/2000/svg\" xmlns:q=\"urn:dcurves:diffusion-curves\" "
         "width=\"1000\" height=\"1000\">\n";
    for (int k = 0; k < 1000000; ++k)
      f << "<path d=\"M " << k % 1000 << ' ' << k / 1000 << " l 1 0\" q:left=\"0 #ff0000\" "
        << "q:right=\"0 #0000ff\"/>\n";
    f << "</svg>\n";
  }
  std::string out;
  const int rc = run_command("bash -c " + quote("ulimit -v 400000; " + cli() + " info " + quote(p.string())),
                             &out);
  EXPECT_EQ(rc, 1) << out;
  EXPECT_NE(out.find("memory"), std::string::npos) << out;
  EXPECT_EQ(out.find("Abort"), std::string::npos) << out;
  EXPECT_EQ(run_command("bash -c " + quote("ulimit -v 1500000; " + cli() + " info " + quote(p.string())),
                        &out),
            0)
      << out;
  EXPECT_NE(out.find("curves:    1000000"), std::string::npos) << out;
}
