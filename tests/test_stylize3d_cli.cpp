// SPDX-License-Identifier: GPL-3.0-or-later
// `dcurves stylize-3d` (thesis Part III ch. 5): frames and videos of a mesh or
// a scene file along the built-in and file camera paths, the output equal to
// the library's Stylizer, and bad input refused with nothing at the output.
#include <dcurves/image/frames.h>
#include <dcurves/image/image_io.h>
#include <dcurves/scene/stylize.h>

#include "frames_testing.h"
#include "testing.h"

#include <gtest/gtest.h>

#include <glm/gtc/matrix_transform.hpp>

#include <cstdio>
#include <fstream>
#include <string>

namespace dcurves {
namespace {

namespace fs = std::filesystem;
using testing::listing;
using testing::quote;

int cli(const std::string& args, std::string* out) {
  return testing::run_command(quote(testing::cli_path().string()) + " stylize-3d " + args, out);
}
bool has(const std::string& text, const std::string& what) { return text.find(what) != std::string::npos; }

// An ASCII PLY of a mesh.
void write_ply(const fs::path& p, const scene::TriangleMesh& m) {
  std::ofstream o(p);
  o << "ply\nformat ascii 1.0\nelement vertex " << m.positions.size()
    << "\nproperty float x\nproperty float y\nproperty float z\nelement face " << m.triangles.size()
    << "\nproperty list uchar int vertex_indices\nend_header\n";
  for (const auto& v : m.positions) o << v.x << ' ' << v.y << ' ' << v.z << '\n';
  for (const auto& t : m.triangles) o << "3 " << t.x << ' ' << t.y << ' ' << t.z << '\n';
}

TEST(Stylize3dCli, FramesEqualTheLibrary) {
  const fs::path dir = testing::temp_dir();
  write_ply(dir / "ball.ply", scene::make_sphere(1.0f, 24, 48));
  fs::create_directories(dir / "out");
  std::string out;
  ASSERT_EQ(cli(quote((dir / "ball.ply").string()) + " -o " + quote((dir / "out/%02d.png").string()) +
                    " --frames 3 --width 96 --height 64 --style binary -q",
                &out),
            0)
      << out;
  EXPECT_EQ(listing(dir / "out"), (std::vector<std::string>{"00.png", "01.png", "02.png"}));
  // The library on the mesh as the CLI read it.
  auto mesh = scene::read_mesh((dir / "ball.ply").string());
  ASSERT_TRUE(mesh);
  scene::Scene sc;
  scene::Object ob;
  ob.mesh = *mesh;
  sc.objects.push_back(ob);
  const scene::CameraPath path = scene::orbit_path(scene::bounds(sc), 3);
  scene::StylizeOptions so;
  so.style.style = scene::Style::Binary;
  scene::Stylizer st(so);
  for (int f = 0; f < 3; ++f) {
    Image want;
    ASSERT_TRUE(st.render(sc, path.at(f), 96, 64, want));
    char name[16];
    std::snprintf(name, sizeof name, "out/%02d.png", f);
    auto got = read_image((dir / name).string());
    ASSERT_TRUE(got);
    long diff = 0;
    for (std::size_t i = 0; i < want.rgb.size(); ++i) diff += testing::byte(want.rgb[i]) != testing::byte(got->rgb[i]);
    EXPECT_EQ(diff, 0) << "frame " << f;
  }
}

TEST(Stylize3dCli, VideoOfASceneFileAlongACameraFile) {
  const fs::path dir = testing::temp_dir();
  write_ply(dir / "cube.ply", scene::make_cube(1.0f));
  write_ply(dir / "ball.ply", scene::make_sphere(0.6f, 16, 32));
  testing::write_text(dir / "two.scene",
                      "# a cube and a ball\nobject cube.ply style collage color #cc6633\n"
                      "object ball.ply translate 1.5 0 0 style watercolor\n");
  testing::write_text(dir / "cam.txt",
                      "key 0 eye 0 1 6 target 0.5 0 0\nkey 9 eye 3 1 5 target 0.5 0 0 fov 35\n");
  std::string out;
  ASSERT_EQ(cli(quote((dir / "two.scene").string()) + " -o " + quote((dir / "v.avi").string()) + " --camera " +
                    quote((dir / "cam.txt").string()) + " --width 64 --height 48 -q",
                &out),
            0)
      << out;
  const testing::Clip c = testing::read_all((dir / "v.avi").string());
  EXPECT_EQ(c.frames.size(), 10u);  // the path's keys 0..9
  EXPECT_EQ(c.info.width, 64);
  EXPECT_EQ(c.info.height, 48);
}

TEST(Stylize3dCli, BadInputLeavesNothing) {
  const fs::path dir = testing::temp_dir();
  fs::create_directories(dir / "out");
  const std::string o = " -o " + quote((dir / "out/%02d.png").string()) + " --frames 2 --width 32 --height 32 -q";
  std::string out;
  // Missing, truncated, NaN mesh.
  EXPECT_EQ(cli(quote((dir / "none.ply").string()) + o, &out), 1);
  EXPECT_TRUE(has(out, "none.ply")) << out;
  testing::write_text(dir / "cut.ply",
                      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
                      "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n");
  EXPECT_EQ(cli(quote((dir / "cut.ply").string()) + o, &out), 1);
  EXPECT_TRUE(has(out, "cut.ply")) << out;
  testing::write_text(dir / "nan.obj", "v 0 0 0\nv nan 0 0\nv 0 1 0\nf 1 2 3\n");
  EXPECT_EQ(cli(quote((dir / "nan.obj").string()) + o, &out), 1);
  // An empty scene file, a bad camera file.
  testing::write_text(dir / "empty.scene", "# nothing\n");
  EXPECT_EQ(cli(quote((dir / "empty.scene").string()) + o, &out), 1);
  write_ply(dir / "ball.ply", scene::make_sphere(1.0f, 8, 16));
  testing::write_text(dir / "cam.txt", "key 0 eye 0 0 5 target 0 0 5\n");
  EXPECT_EQ(cli(quote((dir / "ball.ply").string()) + o + " --camera " + quote((dir / "cam.txt").string()), &out), 1);
  EXPECT_TRUE(has(out, "cam.txt")) << out;
  // Zero size, an unknown style: usage errors.
  EXPECT_EQ(cli(quote((dir / "ball.ply").string()) + " -o " + quote((dir / "out/%02d.png").string()) + " --width 0", &out), 2);
  EXPECT_EQ(cli(quote((dir / "ball.ply").string()) + o + " --style pastel", &out), 2);
  // A texture volume that is not there: fails at the first frame, nothing written.
  EXPECT_EQ(cli(quote((dir / "ball.ply").string()) + o + " --texture " + quote((dir / "vol%03d.png").string()), &out), 1);
  EXPECT_TRUE(listing(dir / "out").empty());
}

// A camera inside the mesh sees its inside: defined output, no error. One
// frame may go to a single image.
TEST(Stylize3dCli, CameraInsideTheMeshToOneImage) {
  const fs::path dir = testing::temp_dir();
  write_ply(dir / "cube.ply", scene::make_cube(4.0f));
  testing::write_text(dir / "cam.txt", "key 0 eye 0 0 0.5 target 0 0 -1\n");
  std::string out;
  ASSERT_EQ(cli(quote((dir / "cube.ply").string()) + " -o " + quote((dir / "in.png").string()) +
                    " --camera " + quote((dir / "cam.txt").string()) + " --width 40 --height 30 --style lambert -q",
                &out),
            0)
      << out;
  auto img = read_image((dir / "in.png").string());
  ASSERT_TRUE(img);
  EXPECT_EQ(img->width, 40);
  for (std::size_t i = 0; i < img->rgb.size(); i += 3) ASSERT_LT(img->rgb[i], 0.99f);  // no background
  // More than one frame needs a pattern or a video.
  EXPECT_EQ(cli(quote((dir / "cube.ply").string()) + " -o " + quote((dir / "two.png").string()) + " --frames 2 -q", &out), 1);
  EXPECT_TRUE(has(out, "pattern")) << out;
  EXPECT_FALSE(fs::exists(dir / "two.png"));
}

TEST(Stylize3dCli, HelpExplains) {
  std::string out;
  ASSERT_EQ(cli("--help", &out), 0);
  for (const char* w : {"infinite zoom", "--style", "watercolor", "binary", "collage", "--camera", "orbit", "dolly",
                        "--texture", "hatching", "spec/scene.md"})
    EXPECT_TRUE(has(out, w)) << w;
}

}  // namespace
}  // namespace dcurves
