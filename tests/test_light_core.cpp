// SPDX-License-Identifier: GPL-3.0-or-later
// The light core, end to end through the real binary: commands that touch
// only PNG/JPEG and documents load neither OpenImageIO nor OpenCV; the other
// formats load their plugin, and fail clearly where it is missing; a full
// disk never leaves a short file or loses the old one.
#include "testing.h"

#include <gtest/gtest.h>

using namespace dcurves;
using namespace dcurves::testing;

namespace {

std::string cli() { return quote(cli_path().string()); }
std::string sample(const char* name) { return quote((source_dir() / "samples" / name).string()); }

// The shared objects a command loads (LD_DEBUG=libs, dlopen included).
std::string loaded_libraries(const std::string& args) {
  std::string out;
  run_command("LD_DEBUG=libs " + cli() + " " + args + " 2>&1 >/dev/null | grep 'calling init'", &out);
  return out;
}

bool mentions(const std::string& s, const char* what) { return s.find(what) != std::string::npos; }

// Runs `script` in a private mount namespace with a tmpfs of `kib` KiB at
// $D (so a full disk can be made without privileges leaking out); its output.
bool run_on_small_disk(int kib, const std::string& script, std::string* out) {
  const fs::path tmp = temp_dir(), dir = tmp / "disk";
  fs::create_directories(dir);
  write_text(tmp / "script.sh", "set -u\nD=" + quote(dir.string()) + "\nmount -t tmpfs -o size=" +
                                    std::to_string(kib) + "k tmpfs \"$D\" || exit 99\n" + script);
  const int rc = run_command("unshare -rm sh " + quote((tmp / "script.sh").string()), out);
  return rc != 99 && !mentions(*out, "unshare:");
}

}  // namespace

TEST(LightCore, VersionLoadsNeitherOpenImageIoNorOpenCv) {
  const std::string libs = loaded_libraries("--version");
  ASSERT_TRUE(mentions(libs, "libc.so")) << "LD_DEBUG gave nothing: " << libs;
  EXPECT_FALSE(mentions(libs, "OpenImageIO")) << libs;
  EXPECT_FALSE(mentions(libs, "opencv")) << libs;
  EXPECT_FALSE(mentions(libs, "avcodec")) << libs;
}

TEST(LightCore, PngRenderAndDocumentCommandsLoadNoHeavyLibrary) {
  const fs::path dir = temp_dir();
  for (const std::string& args :
       {"render " + sample("portrait.svg") + " -o " + quote((dir / "a.png").string()) + " --width 64",
        "render " + sample("portrait.svg") + " -o " + quote((dir / "a.jpg").string()) + " --width 64",
        "info " + sample("portrait.svg"), "validate " + sample("portrait.svg"),
        "convert " + sample("portrait.svg") + " " + quote((dir / "a.svg").string())}) {
    const std::string libs = loaded_libraries(args);
    EXPECT_FALSE(mentions(libs, "OpenImageIO")) << args << "\n" << libs;
    EXPECT_FALSE(mentions(libs, "opencv")) << args << "\n" << libs;
  }
  EXPECT_TRUE(fs::exists(dir / "a.png"));
  EXPECT_TRUE(fs::exists(dir / "a.jpg"));
}

TEST(LightCore, OtherFormatsLoadThePlugin) {
  const fs::path dir = temp_dir();
  const std::string libs = loaded_libraries("render " + sample("portrait.svg") + " -o " +
                                            quote((dir / "a.exr").string()) + " --width 64");
  EXPECT_TRUE(mentions(libs, "dcurves-oiio.so")) << libs;
  EXPECT_TRUE(mentions(libs, "OpenImageIO")) << libs;
  EXPECT_TRUE(fs::exists(dir / "a.exr"));
}

TEST(LightCore, MissingPluginFailsThatFormatOnly) {
  const fs::path dir = temp_dir();
  const fs::path empty = dir / "no-plugins";
  fs::create_directories(empty);
  const std::string env = "DCURVES_PLUGIN_PATH=" + quote(empty.string()) + " ";
  std::string out;
  EXPECT_EQ(run_command(env + cli() + " render " + sample("portrait.svg") + " -o " +
                            quote((dir / "a.exr").string()) + " --width 32",
                        &out),
            1)
      << out;
  EXPECT_TRUE(mentions(out, "oiio plugin")) << out;
  EXPECT_TRUE(mentions(out, "install")) << out;
  EXPECT_FALSE(fs::exists(dir / "a.exr"));
  EXPECT_EQ(run_command(env + cli() + " render " + sample("portrait.svg") + " -o " +
                            quote((dir / "a.png").string()) + " --width 32",
                        &out),
            0)
      << out;
  EXPECT_TRUE(fs::exists(dir / "a.png"));
  // The photo commands live in the vision plugin.
  EXPECT_EQ(run_command(env + cli() + " vectorize " + quote((dir / "a.png").string()) + " -o " +
                            quote((dir / "v.svg").string()),
                        &out),
            1)
      << out;
  EXPECT_TRUE(mentions(out, "vision plugin")) << out;
  // Listed in the help all the same.
  ASSERT_EQ(run_command(env + cli() + " --help", &out), 0);
  EXPECT_TRUE(mentions(out, "vectorize")) << out;
}

TEST(LightCore, VisionCommandsRunThroughThePlugin) {
  std::string out;
  ASSERT_EQ(run_command(cli() + " vectorize --help", &out), 0) << out;
  EXPECT_TRUE(mentions(out, "--min-lifetime")) << out;
  EXPECT_EQ(run_command(cli() + " vectorize --no-such-option x.png -o y.svg", &out), 2) << out;
}

// A full disk: exit status 1, the previous file intact, no temporary left.
TEST(LightCore, FullDiskKeepsTheOldFile) {
  const std::string script =
      "R=" + cli() + "; S=" + sample("portrait.svg") + "; A=" +
      quote((source_dir() / "samples" / "animation" / "sunrise.svg").string()) + R"SH(
$R render "$S" -o "$D/good.png" --width 32 || { echo "small render failed"; exit 3; }
cp "$D/good.png" "$D/ref.png"
for bits in 8 16; do
  $R render "$S" -o "$D/good.png" --width 1000 --bits $bits; echo "png$bits rc=$?"
  cmp -s "$D/good.png" "$D/ref.png" && echo "png$bits kept"
done
$R render "$S" -o "$D/good.jpg" --width 2000; echo "jpg rc=$?"
mkdir -p "$D/f"
$R animate "$S" -o "$D/f/%03d.png" --width 1000; echo "frames rc=$?"
$R animate "$A" -o "$D/v.avi" --width 320 --fps 8; echo "avi rc=$?"
echo "left: $(ls -A "$D" "$D/f" | grep -c '[.]tmp-')"
)SH";
  std::string out;
  if (!run_on_small_disk(40, script, &out))
    GTEST_SKIP() << "no private mount namespace here (unshare -rm): " << out;
  EXPECT_TRUE(mentions(out, "png8 rc=1")) << out;
  EXPECT_TRUE(mentions(out, "png8 kept")) << out;
  EXPECT_TRUE(mentions(out, "png16 rc=1")) << out;
  EXPECT_TRUE(mentions(out, "png16 kept")) << out;
  EXPECT_TRUE(mentions(out, "jpg rc=1")) << out;
  EXPECT_TRUE(mentions(out, "frames rc=1")) << out;
  EXPECT_TRUE(mentions(out, "avi rc=1")) << out;
  EXPECT_TRUE(mentions(out, "left: 0")) << out;
  EXPECT_TRUE(mentions(out, "No space left") || mentions(out, "disk full")) << out;
}
