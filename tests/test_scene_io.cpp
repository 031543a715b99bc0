// SPDX-License-Identifier: GPL-3.0-or-later
// Scene input (include/dcurves/scene/scene.h, spec/scene.md): read_mesh on
// PLY (ASCII, binary), OBJ and OFF written byte by byte here, its errors;
// camera paths (the file, interpolation, orbit and dolly); scene files.
#include <dcurves/scene/scene.h>

#include "testing.h"

#include <gtest/gtest.h>

#include <glm/geometric.hpp>
#include <glm/trigonometric.hpp>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <numbers>
#include <string>

namespace dcurves::scene {
namespace {

namespace fs = std::filesystem;
using dcurves::testing::temp_dir;
using dcurves::testing::write_text;

fs::path write(const std::string& name, const std::string& bytes) {
  const fs::path p = temp_dir() / name;
  write_text(p, bytes);
  return p;
}

// A unit square in z = 0 as two triangles, counter-clockwise seen from +z.
const char* kSquarePly =
    "ply\nformat ascii 1.0\ncomment a square\nelement vertex 4\nproperty float x\nproperty float y\n"
    "property float z\nelement face 2\nproperty list uchar int vertex_indices\nend_header\n"
    "0 0 0\n1 0 0\n1 1 0\n0 1 0\n3 0 1 2\n3 0 2 3\n";

void put_f32(std::string& s, float v) {
  char b[4];
  std::memcpy(b, &v, 4);  // the test machines are little endian
  s.append(b, 4);
}
void put_i32(std::string& s, std::int32_t v) {
  char b[4];
  std::memcpy(b, &v, 4);
  s.append(b, 4);
}

// Binary little-endian PLY: float x y z, faces as uchar-counted int lists.
std::string binary_ply(const std::vector<glm::vec3>& v, const std::vector<std::vector<int>>& faces) {
  std::string s = "ply\nformat binary_little_endian 1.0\nelement vertex " + std::to_string(v.size()) +
                  "\nproperty float x\nproperty float y\nproperty float z\nelement face " +
                  std::to_string(faces.size()) + "\nproperty list uchar int vertex_indices\nend_header\n";
  for (const glm::vec3& p : v) {
    put_f32(s, p.x);
    put_f32(s, p.y);
    put_f32(s, p.z);
  }
  for (const auto& f : faces) {
    s.push_back(static_cast<char>(f.size()));
    for (int i : f) put_i32(s, i);
  }
  return s;
}

const std::vector<glm::vec3> kSquare = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};

void expect_square(const TriangleMesh& m) {
  ASSERT_EQ(m.positions.size(), 4u);
  ASSERT_EQ(m.triangles.size(), 2u);
  EXPECT_EQ(m.positions[2], glm::vec3(1, 1, 0));
  EXPECT_EQ(m.triangles[0], glm::uvec3(0, 1, 2));
  EXPECT_EQ(m.triangles[1], glm::uvec3(0, 2, 3));
  ASSERT_EQ(m.normals.size(), 4u);
  for (const glm::vec3& n : m.normals) EXPECT_NEAR(glm::distance(n, glm::vec3(0, 0, 1)), 0.0f, 1e-6f);
}

ErrorCode code_of(const std::string& name, const std::string& bytes, const MeshLimits& limits = {}) {
  auto r = read_mesh(write(name, bytes).string(), limits);
  if (r) return ErrorCode::Ok;
  std::printf("%s\n", r.error().to_string().c_str());
  return r.error().code;
}

TEST(SceneMesh, AsciiPly) {
  auto r = read_mesh(write("square.ply", kSquarePly).string());
  ASSERT_TRUE(r) << r.error().to_string();
  expect_square(*r);
}

TEST(SceneMesh, BinaryLittleEndianPly) {
  auto r = read_mesh(write("square.PLY", binary_ply(kSquare, {{0, 1, 2}, {0, 2, 3}})).string());
  ASSERT_TRUE(r) << r.error().to_string();
  expect_square(*r);
}

TEST(SceneMesh, ObjQuadIsAFanOfTwoTriangles) {
  // Absolute indices with texture/normal parts, then one face in negative
  // (relative) indices: -1 is the last vertex read so far.
  auto r = read_mesh(write("quad.obj",
                           "# a quad\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvt 0 0\nvn 0 0 1\n"
                           "f 1/1/1 2/1/1 3/1/1 4/1/1\nv 0 0 1\nf -1 -4 -5\n")
                     .string());
  ASSERT_TRUE(r) << r.error().to_string();
  ASSERT_EQ(r->positions.size(), 5u);
  ASSERT_EQ(r->triangles.size(), 3u);
  EXPECT_EQ(r->triangles[0], glm::uvec3(0, 1, 2));
  EXPECT_EQ(r->triangles[1], glm::uvec3(0, 2, 3));
  EXPECT_EQ(r->triangles[2], glm::uvec3(4, 1, 0));
}

TEST(SceneMesh, Off) {
  auto r = read_mesh(write("square.off", "OFF\n# comment\n4 2 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n3 0 1 2\n3 0 2 3\n")
                         .string());
  ASSERT_TRUE(r) << r.error().to_string();
  expect_square(*r);
}

TEST(SceneMesh, StanfordBunnyCounts) {
  const char* e = std::getenv("DCURVES_DATA");
  const char* h = std::getenv("HOME");
  const fs::path base = e ? fs::path(e) : h ? fs::path(h) / ".cache" / "dcurves" : fs::path();
  const fs::path bunny = base / "opencv" / "viz" / "data" / "bunny.ply";
  if (base.empty() || !fs::exists(bunny)) GTEST_SKIP() << "no " << bunny << " (scripts/setup fetches it)";
  auto r = read_mesh(bunny.string());
  ASSERT_TRUE(r) << r.error().to_string();
  EXPECT_EQ(r->positions.size(), 1889u);
  EXPECT_EQ(r->triangles.size(), 3851u);
  EXPECT_EQ(r->normals.size(), 1889u);
}

TEST(SceneMesh, MissingFileIsIo) {
  auto r = read_mesh((temp_dir() / "none.ply").string());
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, ErrorCode::Io);
  EXPECT_NE(r.error().file.find("none.ply"), std::string::npos);
}

TEST(SceneMesh, TruncatedAsciiPlyIsParse) {
  // Cut inside the face list: after "3 0 1 2\n3 0".
  const std::string full = kSquarePly;
  const std::string cut = full.substr(0, full.rfind("3 0 2 3") + 3);
  EXPECT_EQ(code_of("cut.ply", cut), ErrorCode::Parse);
  // Whole faces missing (the last one).
  EXPECT_EQ(code_of("short.ply", full.substr(0, full.rfind("3 0 2 3"))), ErrorCode::Parse);
}

TEST(SceneMesh, TruncatedBinaryPlyIsParse) {
  const std::string full = binary_ply(kSquare, {{0, 1, 2}, {0, 2, 3}});
  // Half of the last face's indices (1 + 4 + 4 of its 17 bytes)...
  EXPECT_EQ(code_of("cut.ply", full.substr(0, full.size() - 8)), ErrorCode::Parse);
  // ... and the last face entirely.
  EXPECT_EQ(code_of("short.ply", full.substr(0, full.size() - 17)), ErrorCode::Parse);
}

TEST(SceneMesh, GarbageIsParse) {
  std::string junk;
  for (int i = 0; i < 512; ++i) junk.push_back(static_cast<char>((i * 7919 + 13) & 0xff));
  EXPECT_EQ(code_of("junk.ply", junk), ErrorCode::Parse);
  EXPECT_EQ(code_of("junk.obj", junk), ErrorCode::Parse);
  EXPECT_EQ(code_of("junk.off", junk), ErrorCode::Parse);
  // A PLY list longer than the file.
  std::string ply = binary_ply(kSquare, {{0, 1, 2}});
  ply[ply.size() - 13] = static_cast<char>(0xff);  // 255 indices, 12 bytes left
  EXPECT_EQ(code_of("long.ply", ply), ErrorCode::Parse);
}

TEST(SceneMesh, NanVertexIsParseWithItsNumber) {
  std::vector<glm::vec3> v = kSquare;
  v[1].y = std::numeric_limits<float>::quiet_NaN();
  auto r = read_mesh(write("nan.ply", binary_ply(v, {{0, 1, 2}})).string());
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, ErrorCode::Parse);
  EXPECT_NE(r.error().message.find("vertex 1 "), std::string::npos) << r.error().message;
  v[1].y = std::numeric_limits<float>::infinity();
  EXPECT_EQ(code_of("inf.ply", binary_ply(v, {{0, 1, 2}})), ErrorCode::Parse);
}

TEST(SceneMesh, OutOfRangeIndexIsParseWithTheFace) {
  auto r = read_mesh(write("range.ply", binary_ply(kSquare, {{0, 1, 2}, {0, 2, 4}})).string());
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, ErrorCode::Parse);
  EXPECT_NE(r.error().message.find("face 1 "), std::string::npos) << r.error().message;
  EXPECT_EQ(code_of("neg.ply", binary_ply(kSquare, {{0, 1, -1}})), ErrorCode::Parse);
}

TEST(SceneMesh, RepeatedIndexOrShortFaceIsInvalid) {
  EXPECT_EQ(code_of("rep.ply", binary_ply(kSquare, {{0, 1, 2}, {0, 2, 2}})), ErrorCode::Invalid);
  EXPECT_EQ(code_of("two.ply", binary_ply(kSquare, {{0, 1}})), ErrorCode::Invalid);
}

TEST(SceneMesh, EmptyMeshIsInvalid) {
  EXPECT_EQ(code_of("empty.ply", binary_ply(kSquare, {})), ErrorCode::Invalid);
}

TEST(SceneMesh, OtherExtensionIsUnsupported) {
  EXPECT_EQ(code_of("square.stl", kSquarePly), ErrorCode::Unsupported);
  EXPECT_EQ(code_of("square", kSquarePly), ErrorCode::Unsupported);
}

TEST(SceneMesh, OverTheLimitsIsLimit) {
  MeshLimits few;
  few.max_vertices = 3;
  EXPECT_EQ(code_of("v.ply", kSquarePly, few), ErrorCode::Limit);
  few = {};
  few.max_triangles = 1;
  EXPECT_EQ(code_of("t.ply", kSquarePly, few), ErrorCode::Limit);
  EXPECT_EQ(code_of("t.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n", few), ErrorCode::Limit);
  // OFF counts larger than the file can hold: refused before CGAL sizes its arrays.
  EXPECT_EQ(code_of("huge.off", "OFF\n1000000 1 0\n0 0 0\n"), ErrorCode::Parse);
}

TEST(SceneMesh, NonManifoldSoupIsReadAsIs) {
  // Three triangles on the edge 0-1.
  auto r = read_mesh(write("fin.ply", binary_ply({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}},
                                                 {{0, 1, 2}, {1, 0, 3}, {0, 1, 4}}))
                         .string());
  ASSERT_TRUE(r) << r.error().to_string();
  ASSERT_EQ(r->triangles.size(), 3u);
  EXPECT_EQ(r->triangles[1], glm::uvec3(1, 0, 3));
  EXPECT_EQ(r->triangles[2], glm::uvec3(0, 1, 4));
}

// ---- camera paths -------------------------------------------------------------

TEST(CameraPathFile, ParseInterpolateAndClamp) {
  auto p = parse_camera_path(
      "# two keys\nkey 0 eye 0 0 10 target 0 0 0 fov 30 near 1 far 100\n"
      "key 10 target 0 2 0 eye 10 0 10 up 0 1 0 fov 50 near 3 far 300  # the end\n",
      "path.txt");
  ASSERT_TRUE(p) << p.error().to_string();
  ASSERT_EQ(p->keys.size(), 2u);
  EXPECT_FALSE(p->smooth);
  const Camera m = p->at(5);
  EXPECT_NEAR(glm::distance(m.eye, glm::vec3(5, 0, 10)), 0.0f, 1e-5f);
  EXPECT_NEAR(glm::distance(m.target, glm::vec3(0, 1, 0)), 0.0f, 1e-5f);
  EXPECT_FLOAT_EQ(m.fov_y, 40.0f);
  EXPECT_FLOAT_EQ(m.near, 2.0f);
  EXPECT_FLOAT_EQ(m.far, 200.0f);
  EXPECT_EQ(p->at(-3).eye, glm::vec3(0, 0, 10));
  EXPECT_EQ(p->at(0).eye, glm::vec3(0, 0, 10));
  EXPECT_EQ(p->at(10).eye, glm::vec3(10, 0, 10));
  EXPECT_EQ(p->at(1e9).eye, glm::vec3(10, 0, 10));
  EXPECT_FLOAT_EQ(p->at(1e9).fov_y, 50.0f);
}

TEST(CameraPathFile, SmoothIsCatmullRom) {
  auto p = parse_camera_path(
      "smooth\nkey 0 eye 0 0 0 target 0 0 -10\nkey 1 eye 1 1 0 target 0 0 -10\nkey 2 eye 2 0 0 target 0 0 -10\n");
  ASSERT_TRUE(p) << p.error().to_string();
  EXPECT_TRUE(p->smooth);
  // Hermite on [0,1]: tangents (P1 − P0) = (1,1) and (P2 − P0)/2 = (1,0):
  // at u = ½, y = ⅛·1 + ½·1 − ⅛·0 = 0.625 (linear: 0.5).
  const Camera c = p->at(0.5);
  EXPECT_NEAR(c.eye.x, 0.5f, 1e-6f);
  EXPECT_NEAR(c.eye.y, 0.625f, 1e-6f);
  EXPECT_EQ(p->at(1).eye, glm::vec3(1, 1, 0));
  // Keys along a line at even times stay on it, evenly.
  auto line = parse_camera_path(
      "smooth\nkey 0 eye 0 0 0 target 0 0 -10\nkey 1 eye 1 0 0 target 0 0 -10\nkey 2 eye 2 0 0 target 0 0 -10\n"
      "key 3 eye 3 0 0 target 0 0 -10\n");
  ASSERT_TRUE(line);
  EXPECT_NEAR(line->at(1.25).eye.x, 1.25f, 1e-6f);
}

ErrorCode path_code(const std::string& text, int* line = nullptr, int* column = nullptr) {
  auto p = parse_camera_path(text, "p.txt");
  if (p) return ErrorCode::Ok;
  std::printf("%s\n", p.error().to_string().c_str());
  if (line) *line = p.error().line;
  if (column) *column = p.error().column;
  return p.error().code;
}

TEST(CameraPathFile, InvalidKeys) {
  const std::string k0 = "key 0 eye 0 0 5 target 0 0 0\n";
  int line = 0;
  EXPECT_EQ(path_code(k0 + "key 0 eye 0 0 6 target 0 0 0\n", &line), ErrorCode::Invalid);  // time repeated
  EXPECT_EQ(line, 2);
  EXPECT_EQ(path_code(k0 + "key -1 eye 0 0 6 target 0 0 0\n"), ErrorCode::Invalid);  // time decreasing
  EXPECT_EQ(path_code("key 0 eye 1 2 3 target 1 2 3\n"), ErrorCode::Invalid);        // eye == target
  EXPECT_EQ(path_code("key 0 eye 0 5 0 target 0 0 0\n"), ErrorCode::Invalid);        // default up parallel
  EXPECT_EQ(path_code("key 0 eye 0 0 5 target 0 0 0 up 0 0 -2\n"), ErrorCode::Invalid);
  EXPECT_EQ(path_code("key 0 eye 0 0 5 target 0 0 0 up 0 0 0\n"), ErrorCode::Invalid);
  EXPECT_EQ(path_code("key 0 eye 0 0 5 target 0 0 0 fov 0\n"), ErrorCode::Invalid);
  EXPECT_EQ(path_code("key 0 eye 0 0 5 target 0 0 0 fov 180\n"), ErrorCode::Invalid);
  EXPECT_EQ(path_code("key 0 eye 0 0 5 target 0 0 0 near 0\n"), ErrorCode::Invalid);
  EXPECT_EQ(path_code("key 0 eye 0 0 5 target 0 0 0 near 2 far 2\n"), ErrorCode::Invalid);
  EXPECT_EQ(path_code("key 0 eye 0 0 5 target 0 0 0 far 0.001\n"), ErrorCode::Invalid);  // below the default near
  EXPECT_EQ(path_code("# nothing\n\n"), ErrorCode::Invalid);
  EXPECT_EQ(path_code(k0), ErrorCode::Ok);
}

TEST(CameraPathFile, ParseErrorsHaveLineAndColumn) {
  int line = 0, column = 0;
  EXPECT_EQ(path_code("smooth\nkey 0 eye 0 0 x target 0 0 0\n", &line, &column), ErrorCode::Parse);
  EXPECT_EQ(line, 2);
  EXPECT_EQ(column, 15);
  EXPECT_EQ(path_code("key 0 eye 0 0 5 target 0 0 0 zoom 2\n", &line, &column), ErrorCode::Parse);
  EXPECT_EQ(column, 30);
  EXPECT_EQ(path_code("key 0 eye 0 0 5\n", &line, &column), ErrorCode::Parse);         // no target
  EXPECT_EQ(path_code("key 0 eye 0 0 5 target 0 0\n", &line, &column), ErrorCode::Parse);  // short
  EXPECT_EQ(column, 27);
  EXPECT_EQ(path_code("key 0 eye 0 0 5 eye 0 0 4 target 0 0 0\n"), ErrorCode::Parse);  // twice
  EXPECT_EQ(path_code("key nan eye 0 0 5 target 0 0 0\n"), ErrorCode::Parse);
  EXPECT_EQ(path_code("camera 0\n", &line, &column), ErrorCode::Parse);
  EXPECT_EQ(column, 1);
  EXPECT_EQ(path_code("smooth please\n"), ErrorCode::Parse);
}

TEST(CameraPathFile, TooManyKeysIsLimit) {
  std::string s;
  for (int k = 0; k <= 100000; ++k) s += "key " + std::to_string(k) + " eye 0 0 5 target 0 0 0\n";
  int line = 0;
  EXPECT_EQ(path_code(s, &line), ErrorCode::Limit);
  EXPECT_EQ(line, 100001);
}

TEST(CameraPathFile, ReadMissingIsIo) {
  auto p = read_camera_path((temp_dir() / "none.txt").string());
  ASSERT_FALSE(p);
  EXPECT_EQ(p.error().code, ErrorCode::Io);
}

Box test_box() {
  Box b;
  b.lo = {-1, -2, -3};
  b.hi = {3, 2, 1};
  return b;
}

TEST(CameraPaths, OrbitDistanceElevationFirstAndLast) {
  const Box b = test_box();
  const glm::vec3 c(1, 0, -1);
  const double r = std::sqrt(12.0);  // half of |(4,4,4)|
  const double d = 1.05 * r / std::sin(glm::radians(20.0));
  const int n = 36;
  const CameraPath p = orbit_path(b, n);
  ASSERT_EQ(p.keys.size(), std::size_t(n));
  for (int f = 0; f < n; ++f) {
    const Camera& k = p.keys[f].camera;
    EXPECT_EQ(p.keys[f].time, double(f));
    EXPECT_NEAR(glm::distance(k.eye, c), d, 1e-4 * d);
    EXPECT_NEAR((k.eye.y - c.y) / d, std::sin(glm::radians(20.0)), 1e-5);
    EXPECT_EQ(k.target, c);
    EXPECT_FLOAT_EQ(k.fov_y, Camera{}.fov_y);
    EXPECT_NEAR(k.far, d + 2 * r, 1e-4);
    EXPECT_NEAR(k.near, d - 2 * r, 1e-4);
  }
  const double ce = std::cos(glm::radians(20.0)), se = std::sin(glm::radians(20.0));
  EXPECT_NEAR(glm::distance(p.keys[0].camera.eye, c + glm::vec3(glm::dvec3(0, se, ce) * d)), 0, 1e-4);
  const double th = 2 * std::numbers::pi * (n - 1) / n;
  EXPECT_NEAR(glm::distance(p.keys[n - 1].camera.eye,
                            c + glm::vec3(glm::dvec3(ce * std::sin(th), se, ce * std::cos(th)) * d)),
              0, 1e-4);
}

TEST(CameraPaths, DollyDepthIsGeometricFrom8dToD) {
  const Box b = test_box();
  const glm::vec3 c(1, 0, -1);
  const double d = 1.05 * std::sqrt(12.0) / std::sin(glm::radians(20.0));
  const int n = 25;
  const CameraPath p = dolly_path(b, n);
  ASSERT_EQ(p.keys.size(), std::size_t(n));
  const glm::vec3 v0 = glm::normalize(orbit_path(b, 4).keys[0].camera.eye - c);
  for (int f = 0; f < n; ++f) {
    const Camera& k = p.keys[f].camera;
    const double want = 8 * d * std::pow(8.0, -double(f) / (n - 1));
    EXPECT_NEAR(project(k, 64, 48, c).z_cam, want, 1e-4 * want) << f;
    EXPECT_NEAR(glm::distance(glm::normalize(k.eye - c), v0), 0, 1e-5);  // on one fixed line
    EXPECT_NEAR(k.far, want + 2 * std::sqrt(12.0), 1e-3);
    EXPECT_GT(k.near, 0.0f);
  }
  EXPECT_NEAR(project(p.keys.front().camera, 64, 48, c).z_cam, 8 * d, 1e-4 * d);
  EXPECT_NEAR(project(p.keys.back().camera, 64, 48, c).z_cam, d, 1e-4 * d);
}

// ---- scene files ----------------------------------------------------------------

const char* kTriangleObj = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";

TEST(SceneFile, TwoObjectsTransformsAndStyles) {
  const fs::path dir = temp_dir();
  fs::create_directories(dir / "meshes");
  write_text(dir / "meshes" / "tri.obj", kTriangleObj);
  write_text(dir / "scene.txt",
             "# two objects\n"
             "object meshes/tri.obj translate 1 0 0 rotate 90 0 0 1 scale 2\n"
             "\n"
             "object meshes/tri.obj scale 1 2 3 translate 0 0 5 style toon texture checker texture-scale 4 "
             "color #ff8000  # orange\n");
  auto s = read_scene((dir / "scene.txt").string());
  ASSERT_TRUE(s) << s.error().to_string();
  ASSERT_EQ(s->objects.size(), 2u);
  // model = S·R·T: (1,0,0) → (2,0,0) → (0,2,0) → (0,4,0).
  const glm::vec4 a = s->objects[0].model * glm::vec4(1, 0, 0, 1);
  EXPECT_NEAR(glm::distance(glm::vec3(a), glm::vec3(0, 4, 0)), 0, 1e-5);
  // (1,1,1) → (1,2,3) → (1,2,8).
  const glm::vec4 b = s->objects[1].model * glm::vec4(1, 1, 1, 1);
  EXPECT_NEAR(glm::distance(glm::vec3(b), glm::vec3(1, 2, 8)), 0, 1e-5);
  EXPECT_EQ(s->objects[0].name, "tri.obj");
  EXPECT_EQ(s->objects[0].mesh.triangles.size(), 1u);
  const ObjectStyle& st0 = s->objects[0].style;
  EXPECT_TRUE(st0.style.empty());
  EXPECT_LT(st0.texture_scale, 0);
  EXPECT_LT(st0.color.r, 0);
  const ObjectStyle& st = s->objects[1].style;
  EXPECT_EQ(st.style, "toon");
  EXPECT_EQ(st.texture, "checker");
  EXPECT_FLOAT_EQ(st.texture_scale, 4.0f);
  EXPECT_FLOAT_EQ(st.color.r, 1.0f);
  EXPECT_FLOAT_EQ(st.color.g, 128 / 255.0f);
  EXPECT_FLOAT_EQ(st.color.b, 0.0f);
}

TEST(SceneFile, ShortColourAndTextureFile) {
  const fs::path dir = temp_dir();
  write_text(dir / "tri.obj", kTriangleObj);
  auto s = parse_scene("object tri.obj color #f80 texture paper.png\n", dir.string(), "s.txt");
  ASSERT_TRUE(s) << s.error().to_string();
  EXPECT_FLOAT_EQ(s->objects[0].style.color.g, 136 / 255.0f);
  EXPECT_EQ(fs::path(s->objects[0].style.texture), (dir / "paper.png").lexically_normal());
}

TEST(SceneFile, PathsAreRelativeToTheSceneFolder) {
  const fs::path dir = temp_dir();
  fs::create_directories(dir / "scenes");
  write_text(dir / "tri.obj", kTriangleObj);
  write_text(dir / "scenes" / "up.txt", "object ../tri.obj\n");
  write_text(dir / "scenes" / "here.txt", "object tri.obj\n");
  auto up = read_scene((dir / "scenes" / "up.txt").string());
  ASSERT_TRUE(up) << up.error().to_string();
  EXPECT_EQ(up->objects[0].mesh.positions.size(), 3u);
  // tri.obj beside the scene file does not exist: the mesh's Io error, at
  // the scene's line and the path's column.
  auto here = read_scene((dir / "scenes" / "here.txt").string());
  ASSERT_FALSE(here);
  EXPECT_EQ(here.error().code, ErrorCode::Io);
  EXPECT_EQ(here.error().line, 1);
  EXPECT_EQ(here.error().column, 8);
  EXPECT_NE(here.error().file.find("here.txt"), std::string::npos);
  EXPECT_NE(here.error().message.find("tri.obj"), std::string::npos);
  // An absolute path is kept, and a quoted path may hold spaces.
  write_text(dir / "a tri.obj", kTriangleObj);
  auto abs = parse_scene("object \"" + (dir / "a tri.obj").string() + "\"\n", "/nonexistent", "s.txt");
  ASSERT_TRUE(abs) << abs.error().to_string();
  EXPECT_EQ(abs->objects[0].name, "a tri.obj");
}

TEST(SceneFile, BadLinesHaveLineAndColumn) {
  const fs::path dir = temp_dir();
  write_text(dir / "tri.obj", kTriangleObj);
  write_text(dir / "bad.ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nend_header\n0\n");
  struct Case {
    std::string line;
    ErrorCode code;
    int column;
  };
  const Case cases[] = {
      {"objet tri.obj", ErrorCode::Parse, 1},
      {"object", ErrorCode::Parse, 7},
      {"object tri.obj spin 3", ErrorCode::Parse, 16},
      {"object tri.obj translate 1 2", ErrorCode::Parse, 29},
      {"object tri.obj translate 1 2 z", ErrorCode::Parse, 30},
      {"object tri.obj rotate 90 0 0 0", ErrorCode::Invalid, 16},
      {"object tri.obj scale 0", ErrorCode::Invalid, 16},
      {"object tri.obj scale 1 0 1", ErrorCode::Invalid, 16},
      {"object tri.obj scale 1 2", ErrorCode::Parse, 25},
      {"object tri.obj color #12345", ErrorCode::Parse, 22},
      {"object tri.obj color red", ErrorCode::Parse, 22},
      {"object tri.obj style oil", ErrorCode::Invalid, 22},
      {"object tri.obj style toon style toon", ErrorCode::Parse, 27},
      {"object tri.obj texture-scale 0", ErrorCode::Invalid, 30},
      {"object none.obj", ErrorCode::Io, 8},
      {"object tri.stl", ErrorCode::Unsupported, 8},
      {"object bad.ply", ErrorCode::Parse, 8},
      {"object \"tri.obj", ErrorCode::Parse, 8},
  };
  for (const Case& c : cases) {
    auto s = parse_scene("# first\nobject tri.obj\n" + c.line + "\n", dir.string(), "s.txt");
    ASSERT_FALSE(s) << c.line;
    std::printf("%s\n", s.error().to_string().c_str());
    EXPECT_EQ(s.error().code, c.code) << c.line;
    EXPECT_EQ(s.error().file, "s.txt") << c.line;
    EXPECT_EQ(s.error().line, 3) << c.line;
    EXPECT_EQ(s.error().column, c.column) << c.line;
  }
}

TEST(SceneFile, EmptySceneIsInvalid) {
  auto s = parse_scene("# only a comment\n\n   \n", temp_dir().string(), "s.txt");
  ASSERT_FALSE(s);
  EXPECT_EQ(s.error().code, ErrorCode::Invalid);
  auto missing = read_scene((temp_dir() / "none.txt").string());
  ASSERT_FALSE(missing);
  EXPECT_EQ(missing.error().code, ErrorCode::Io);
}

}  // namespace
}  // namespace dcurves::scene
